# mvn_bench: Google Benchmark micro-benchmarks of the MVN core. Inputs are generated with fixed
# seeds (scenes.hpp); results and the command that reproduces them: docs/performance.md.
find_package(benchmark REQUIRED)
add_executable(mvn_bench
  main.cpp
  scenes.cpp
  create_bench.cpp
  tree_bench.cpp
  bitmap_bench.cpp
  fuse_bench.cpp
)
target_link_libraries(mvn_bench PRIVATE mvnplan::mvn benchmark::benchmark mvnplan_warnings)

# cspace_bench: the configuration-space constructions, paper (section 6.2 on codes) beside
# dilation, on the repository's maps (docs/performance.md).
add_executable(cspace_bench main.cpp cspace_bench.cpp)
target_link_libraries(cspace_bench PRIVATE mvnplan::cspace_geometry benchmark::benchmark mvnplan_warnings)
target_compile_definitions(cspace_bench PRIVATE MVNPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
