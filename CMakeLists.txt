cmake_minimum_required(VERSION 3.22)
project(mvnplan VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Multivalue-number path planning for non-holonomic robots (Pruski & Rohmer 1997)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MVNPLAN_WERROR "Treat compiler warnings as errors" OFF)
option(MVNPLAN_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MVNPLAN_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(MVNPLAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MVNPLAN_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang; implies the sanitizers)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# Warnings for every project target (not for third-party headers, which come in as SYSTEM).
add_library(mvnplan_warnings INTERFACE)
target_compile_options(mvnplan_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion $<$<BOOL:${MVNPLAN_WERROR}>:-Werror>)
# Sanitizers (docs/errors.md "Sanitizers and fuzzing"): any report is fatal.
set(MVNPLAN_SANITIZER_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=all)
if(MVNPLAN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MVNPLAN_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
  endif()
  target_compile_options(mvnplan_warnings INTERFACE ${MVNPLAN_SANITIZER_FLAGS} -fsanitize=fuzzer-no-link)
  target_link_options(mvnplan_warnings INTERFACE -fsanitize=address,undefined)
elseif(MVNPLAN_SANITIZE)
  target_compile_options(mvnplan_warnings INTERFACE ${MVNPLAN_SANITIZER_FLAGS})
  target_link_options(mvnplan_warnings INTERFACE -fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(MvnplanTest)

# The pipeline: geometry/ -> mvn/ -> planners/ -> validation/, bench/ and app/ on top.
add_subdirectory(mvn)
add_subdirectory(geometry)
add_subdirectory(cspace)
add_subdirectory(planners)
add_subdirectory(robust)
add_subdirectory(validation)
add_subdirectory(baselines)
add_subdirectory(harness)
add_subdirectory(app)
if(MVNPLAN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(MVNPLAN_FUZZ)
  add_subdirectory(fuzz)
endif()
if(MVNPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
