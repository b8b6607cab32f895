# mvnplan::harness - the planner comparison behind `mvnplan bench` (docs/bench.md): suites, the
# planner registry (MVN planners, the robust planner, OMPL baselines, the grid lower bound), worker processes, path
# metrics with exact clearance and Monte Carlo, results as CSV, SQLite (OMPL's benchmark
# database layout) and OMPL benchmark logs, and the report (docs/results/).
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)

mvnplan_add_library(harness
  SOURCES src/suite.cpp src/registry.cpp src/metrics.cpp src/process.cpp src/runner.cpp src/record_fields.cpp
          src/ompl_log.cpp src/results.cpp src/report.cpp src/verify.cpp
  PUBLIC mvnplan::registry mvnplan::baselines mvnplan::planners mvnplan::planners_refine mvnplan::robust
         mvnplan::cspace_geometry mvnplan::validation mvnplan::geometry nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::SQLITE3)
# The independent checker `mvnplan bench-report --verify` runs by default (docs/checker.md).
target_compile_definitions(mvnplan_harness PRIVATE MVNPLAN_DEFAULT_CHECKER="${PROJECT_SOURCE_DIR}/tools/check_path.py")
