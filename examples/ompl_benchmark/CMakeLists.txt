# The MVN planner next to OMPL's under ompl::tools::Benchmark, with an installed mvnplan
# (docs/api.md "Examples"):
#   cmake -S examples/ompl_benchmark -B build-bench -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build-bench
#   build-bench/ompl_benchmark MAP ROBOT LOG
cmake_minimum_required(VERSION 3.22)
project(ompl_benchmark LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(mvnplan CONFIG REQUIRED)  # finds OMPL too

add_executable(ompl_benchmark ompl_benchmark.cpp)
target_link_libraries(ompl_benchmark PRIVATE mvnplan::ompl_adapter mvnplan::baselines)
