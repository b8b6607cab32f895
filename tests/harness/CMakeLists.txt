# The benchmark harness (docs/bench.md): metrics against brute force and known paths, the result
# files in OMPL's formats, suite errors, and the smoke suite run through the program (CI).
find_package(PkgConfig REQUIRED)
pkg_check_modules(SQLITE3_TEST REQUIRED IMPORTED_TARGET sqlite3)
mvnplan_add_test(NAME harness_test SOURCES harness_test.cpp LIBS mvnplan::harness PkgConfig::SQLITE3_TEST LABELS harness)
mvnplan_add_test(NAME harness_smoke_test SOURCES smoke_test.cpp LIBS mvnplan::harness PkgConfig::SQLITE3_TEST
                 LABELS harness)
add_dependencies(harness_smoke_test mvnplan)
mvnplan_add_test(NAME harness_robust_test SOURCES robust_adapter_test.cpp LIBS mvnplan::harness LABELS harness)
