# mvnplan::ompl_adapter — the MVN planners as ompl::base::Planner subclasses for SE(2) with the
# turn-in-place motion model (docs/api.md "The OMPL adapter"). The one library whose public
# header includes OMPL: it exists to be used from OMPL code.
find_package(Threads REQUIRED)
mvnplan_add_library(ompl_adapter SOURCES src/mvn_planner.cpp
  PUBLIC mvnplan::geometry mvnplan_ompl_thirdparty
  PRIVATE mvnplan::planners_refine mvnplan::cspace_geometry Threads::Threads)
