mvnplan_add_test(NAME robust_test SOURCES uncertainty_test.cpp LIBS mvnplan::robust)
mvnplan_add_test(NAME robust_track_test SOURCES track_check_test.cpp
                 LIBS mvnplan::robust mvnplan::cspace_geometry mvnplan::validation)
mvnplan_add_test(NAME robust_planner_test SOURCES planner_test.cpp
                 LIBS mvnplan::robust mvnplan::cspace_geometry mvnplan::validation)
find_package(nlohmann_json REQUIRED)
mvnplan_add_test(NAME robust_cli_test SOURCES cli_robust_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(robust_cli_test mvnplan)
# Not a test: robust against plain planning on the public maps (data/maps/) (docs/robust.md). Built on demand.
add_executable(robust_bench EXCLUDE_FROM_ALL bench_main.cpp)
target_link_libraries(robust_bench PRIVATE mvnplan::robust mvnplan::cspace_geometry mvnplan::validation mvnplan_warnings)
target_compile_definitions(robust_bench PRIVATE MVNPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           MVNPLAN_MAPS_DIR="${PROJECT_SOURCE_DIR}/data/maps")
mvnplan_add_test(NAME robust_paper_test SOURCES robust_paper_test.cpp LIBS mvnplan::robust mvnplan::cspace_geometry)
# The certificate's rate of wrong certifications (about 11 s in Release).
mvnplan_add_test(NAME robust_certificate_test SOURCES certificate_test.cpp LIBS mvnplan::robust mvnplan::validation)
