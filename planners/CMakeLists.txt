# mvnplan::planners — the planners of paper section 7 on the coded configuration space.
# No CGAL, OMPL or CLI here: mvn/, cspace/, the standard library and Boost headers only.
find_package(Boost REQUIRED)
add_library(mvnplan_planners
  src/cache.cpp
  src/cache_data.cpp
  src/check.cpp
  src/common.cpp
  src/engine.cpp
  src/holonomic.cpp
  src/model_index.cpp
  src/mvn.cpp
  src/params.cpp
  src/region.cpp
  src/shortcut.cpp
  src/smooth.cpp
  src/turns.cpp
  src/types.cpp
)
add_library(mvnplan::planners ALIAS mvnplan_planners)
target_include_directories(mvnplan_planners PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(mvnplan_planners PUBLIC mvnplan::cspace PRIVATE mvnplan_warnings Boost::headers)

# mvnplan::planners_refine — local refinement near tight spots (window models built from the
# map and robot, so it depends on cspace_geometry; its header stays free of CGAL) and the
# planner catalog (catalog.hpp: names, defaults, parameters, run_planner).
add_library(mvnplan_planners_refine src/refine.cpp src/catalog.cpp src/planner.cpp)
add_library(mvnplan::planners_refine ALIAS mvnplan_planners_refine)
find_package(nlohmann_json REQUIRED)
target_link_libraries(mvnplan_planners_refine PUBLIC mvnplan::planners mvnplan::cspace_geometry nlohmann_json::nlohmann_json
  PRIVATE mvnplan_warnings)
