# The MVN planners inside OMPL (ompl_adapter/, docs/api.md): solve and ompl::tools::Benchmark on the
# embedded apartment, the paths against the planners library and the turn-in-place validator.
mvnplan_add_test(NAME ompl_adapter_test SOURCES mvn_planner_test.cpp
                 LIBS mvnplan::ompl_adapter mvnplan::baselines mvnplan::planners_refine mvnplan::cspace_geometry
                 LABELS ompl_adapter)
