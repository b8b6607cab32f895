# mvnplan::harness - the planner comparison behind `mvnplan bench` (docs/bench.md): suites, the
# planner registry (MVN planners, the robust planner, OMPL baselines, the grid lower bound), worker processes, path
# metrics with exact clearance and Monte Carlo, results as CSV, SQLite (OMPL's benchmark
# database layout) and OMPL benchmark logs, and the report (docs/results/).
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)

add_library(mvnplan_harness
  src/suite.cpp
  src/registry.cpp
  src/metrics.cpp
  src/process.cpp
  src/runner.cpp
  src/record_fields.cpp
  src/ompl_log.cpp
  src/results.cpp
  src/report.cpp
  src/verify.cpp
)
add_library(mvnplan::harness ALIAS mvnplan_harness)
target_include_directories(mvnplan_harness PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(mvnplan_harness PUBLIC cxx_std_20)
target_link_libraries(mvnplan_harness
  PUBLIC mvnplan::registry mvnplan::baselines mvnplan::planners mvnplan::planners_refine mvnplan::robust mvnplan::cspace_geometry mvnplan::validation mvnplan::geometry
         nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::SQLITE3 mvnplan_warnings)
# The independent checker `mvnplan bench-report --verify` runs by default (docs/checker.md).
target_compile_definitions(mvnplan_harness PRIVATE MVNPLAN_DEFAULT_CHECKER="${PROJECT_SOURCE_DIR}/tools/check_path.py")
