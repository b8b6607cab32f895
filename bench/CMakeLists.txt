# mvn_bench: Google Benchmark micro-benchmarks of the MVN core. Inputs are generated with fixed
# seeds (scenes.hpp); results and the command that reproduces them: docs/performance.md.
find_package(benchmark REQUIRED)
find_package(nlohmann_json REQUIRED)
add_executable(mvn_bench
  main.cpp
  scenes.cpp
  create_bench.cpp
  tree_bench.cpp
  bitmap_bench.cpp
  fuse_bench.cpp
  planner_bench.cpp
)
target_link_libraries(mvn_bench PRIVATE mvnplan::mvn mvnplan::planners mvnplan::cspace_geometry mvnplan::baselines
                                        mvnplan::validation nlohmann_json::nlohmann_json benchmark::benchmark mvnplan_warnings)
# planner_bench.cpp reads data/generated/ (the apartments of scripts/make_apartment.py).
target_compile_definitions(mvn_bench PRIVATE MVNPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# cspace_bench: the configuration-space constructions, paper (section 6.2 on codes) beside
# dilation, on the repository's maps (docs/performance.md).
add_executable(cspace_bench main.cpp cspace_bench.cpp)
target_link_libraries(cspace_bench PRIVATE mvnplan::cspace_geometry benchmark::benchmark mvnplan_warnings)
target_compile_definitions(cspace_bench PRIVATE MVNPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
