# The mvnplan command-line program (CONTRACT.md "The command line").
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

# What the program shares with the Python module (python/): option checks, the plan verb
# without its outputs, the reports of validate, simulate and cspace, path files (core.hpp).
add_library(mvnplan_app_core
  options.cpp
  path_io.cpp
  plan_core.cpp
  reports.cpp
)
add_library(mvnplan::app_core ALIAS mvnplan_app_core)
target_include_directories(mvnplan_app_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>)
target_link_libraries(mvnplan_app_core
  PUBLIC mvnplan::planners mvnplan::planners_refine mvnplan::cspace_geometry mvnplan::geometry mvnplan::validation
         mvnplan::robust mvnplan::registry nlohmann_json::nlohmann_json
  PRIVATE mvnplan_warnings)

add_executable(mvnplan
  main.cpp
  commands.cpp
  cmd_bench.cpp
  cmd_check.cpp
  cmd_cspace.cpp
  cmd_demo.cpp
  cmd_plan.cpp
  cmd_reproduce.cpp
  plan_robust.cpp
  reproduce_robust.cpp
  svg.cpp
)
target_include_directories(mvnplan PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(mvnplan PRIVATE MVNPLAN_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_link_libraries(mvnplan PRIVATE mvnplan::app_core mvnplan::planners mvnplan::planners_refine mvnplan::cspace_geometry mvnplan::geometry mvnplan::validation mvnplan::harness mvnplan::robust CLI11::CLI11 nlohmann_json::nlohmann_json
                      mvnplan_warnings)
