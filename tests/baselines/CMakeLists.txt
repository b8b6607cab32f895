# OMPL baselines (docs/baselines.md): the fast validity checks agree with the exact checker, the
# lower bound is a bound, isolation records crashes, and the planners' paths pass the exact checks.
find_package(Boost REQUIRED)
mvnplan_add_test(NAME baselines_validity_test SOURCES validity_test.cpp LIBS mvnplan::baselines LABELS baselines)
mvnplan_add_test(NAME baselines_lower_bound_test SOURCES lower_bound_test.cpp LIBS mvnplan::baselines Boost::headers
                 LABELS baselines)
mvnplan_add_test(NAME baselines_isolate_test SOURCES isolate_test.cpp LIBS mvnplan::baselines LABELS baselines)
mvnplan_add_test(NAME baselines_ompl_test SOURCES ompl_test.cpp LIBS mvnplan::baselines LABELS baselines)
