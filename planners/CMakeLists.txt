# mvnplan::planners — the planners of paper section 7 on the coded configuration space.
# No CGAL, OMPL or CLI here: mvn/, cspace/, the standard library and Boost headers only.
find_package(Boost REQUIRED)
mvnplan_add_library(planners
  SOURCES src/cache.cpp src/cache_data.cpp src/check.cpp src/common.cpp src/engine.cpp src/holonomic.cpp
          src/model_index.cpp src/mvn.cpp src/params.cpp src/region.cpp src/shortcut.cpp src/shorten.cpp src/smooth.cpp
          src/turns.cpp src/types.cpp
  PUBLIC mvnplan::cspace
  PRIVATE Boost::headers)

# mvnplan::planners_refine — local refinement near tight spots (window models built from the
# map and robot, so it depends on cspace_geometry; its header stays free of CGAL) and the
# planner catalog (catalog.hpp: names, defaults, parameters, run_planner; the exact pulling,
# parameter exact_pull, uses validation's exact checks).
find_package(nlohmann_json REQUIRED)
mvnplan_add_library(planners_refine NO_INCLUDE SOURCES src/refine.cpp src/catalog.cpp src/planner.cpp
  PUBLIC mvnplan::planners mvnplan::cspace_geometry nlohmann_json::nlohmann_json
  PRIVATE mvnplan::validation)
