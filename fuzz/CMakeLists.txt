# libFuzzer targets, one per parser (docs/errors.md "Fuzzing"). Opt-in: configure with clang
# and -DMVNPLAN_FUZZ=ON; the whole build then carries -fsanitize=fuzzer-no-link,address,
# undefined (see the top-level CMakeLists.txt), and each target here links libFuzzer's main.
# scripts/fuzz.sh builds and runs them.
find_package(nlohmann_json REQUIRED)

set(MVNPLAN_FUZZ_TARGETS "")
function(mvnplan_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE mvnplan::geometry mvnplan_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set(MVNPLAN_FUZZ_TARGETS ${MVNPLAN_FUZZ_TARGETS} ${name} PARENT_SCOPE)
endfunction()

mvnplan_add_fuzzer(fuzz_map_json fuzz_map_json.cpp)
mvnplan_add_fuzzer(fuzz_map_ros fuzz_map_ros.cpp)
mvnplan_add_fuzzer(fuzz_image fuzz_image.cpp)
mvnplan_add_fuzzer(fuzz_movingai_map fuzz_movingai_map.cpp)
mvnplan_add_fuzzer(fuzz_scen fuzz_scen.cpp)
mvnplan_add_fuzzer(fuzz_robot fuzz_robot.cpp)
# The path reader lives in the program's sources (app/), compiled in here directly.
# The path file reader (app/) and the one path writer it shares with the harness (validation/).
mvnplan_add_fuzzer(fuzz_path fuzz_path.cpp ${PROJECT_SOURCE_DIR}/app/path_io.cpp
                   ${PROJECT_SOURCE_DIR}/validation/src/path_file.cpp)
target_include_directories(fuzz_path PRIVATE ${PROJECT_SOURCE_DIR}/app ${PROJECT_SOURCE_DIR}/validation/include)
target_link_libraries(fuzz_path PRIVATE nlohmann_json::nlohmann_json)

add_custom_target(mvnplan_fuzzers DEPENDS ${MVNPLAN_FUZZ_TARGETS})
