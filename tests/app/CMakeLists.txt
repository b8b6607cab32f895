find_package(nlohmann_json REQUIRED)
mvnplan_add_test(NAME cli_test SOURCES cli_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(cli_test mvnplan)
# The malformed-input corpus (tests/corpus/): the program must exit 2 with one stderr line.
mvnplan_add_test(NAME corpus_test SOURCES corpus_test.cpp LABELS corpus)
add_dependencies(corpus_test mvnplan)
# Same inputs and seed, byte-identical outputs.
mvnplan_add_test(NAME determinism_test SOURCES determinism_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(determinism_test mvnplan)
# The atomic writer of every output file.
mvnplan_add_test(NAME output_test SOURCES output_test.cpp LIBS mvnplan::core mvnplan::geometry)
target_include_directories(output_test PRIVATE ${PROJECT_SOURCE_DIR}/app)
# The cases are listed at build time (gtest_discover_tests): relink when the manifest changes.
set_property(TARGET corpus_test APPEND PROPERTY LINK_DEPENDS ${PROJECT_SOURCE_DIR}/tests/corpus/manifest.txt)
