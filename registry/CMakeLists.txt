# mvnplan::registry — every planner of the project by name (planners/planner.hpp).
add_library(mvnplan_registry src/registry.cpp)
add_library(mvnplan::registry ALIAS mvnplan_registry)
target_include_directories(mvnplan_registry PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(mvnplan_registry PUBLIC mvnplan::planners_refine mvnplan::robust mvnplan::baselines
  PRIVATE mvnplan_warnings)
set_target_properties(mvnplan_registry PROPERTIES POSITION_INDEPENDENT_CODE ON)
