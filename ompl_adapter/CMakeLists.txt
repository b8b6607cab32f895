# mvnplan::ompl_adapter — the MVN planners as ompl::base::Planner subclasses for SE(2) with the
# turn-in-place motion model (docs/api.md "The OMPL adapter"). The one library whose public
# header includes OMPL: it exists to be used from OMPL code.
add_library(mvnplan_ompl_adapter
  src/mvn_planner.cpp
)
add_library(mvnplan::ompl_adapter ALIAS mvnplan_ompl_adapter)
target_include_directories(mvnplan_ompl_adapter PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(mvnplan_ompl_adapter PUBLIC cxx_std_20)
find_package(Threads REQUIRED)
# mvnplan_ompl_thirdparty (baselines/CMakeLists.txt): OMPL's headers and library.
target_link_libraries(mvnplan_ompl_adapter
  PUBLIC mvnplan::geometry mvnplan_ompl_thirdparty
  PRIVATE mvnplan::planners_refine mvnplan::cspace_geometry Threads::Threads mvnplan_warnings)
