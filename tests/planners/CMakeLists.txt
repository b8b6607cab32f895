mvnplan_add_test(NAME planners_check_test SOURCES check_test.cpp LIBS mvnplan::planners mvnplan::geometry)
mvnplan_add_test(NAME planners_test SOURCES planner_test.cpp LIBS mvnplan::planners mvnplan::geometry)
mvnplan_add_test(NAME planners_fast_test SOURCES fast_test.cpp LIBS mvnplan::planners mvnplan::geometry)
mvnplan_add_test(NAME planners_best_first_test SOURCES best_first_test.cpp LIBS mvnplan::planners)
# Not a test: query time, expanded nodes, rotations and length on a generated 512 x 512 rooms map
# and the shared maps (docs/planners.md, "Measurements"). Built on demand.
add_executable(planners_perf EXCLUDE_FROM_ALL perf_main.cpp)
target_link_libraries(planners_perf PRIVATE mvnplan::planners mvnplan::cspace_geometry mvnplan::geometry
                      GTest::gtest mvnplan_warnings)
target_compile_definitions(planners_perf PRIVATE
  MVNPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MVNPLAN_MAPS_DIR="${PROJECT_SOURCE_DIR}/data/maps")
mvnplan_add_test(NAME planners_refine_test SOURCES refine_test.cpp
                 LIBS mvnplan::planners_refine mvnplan::validation mvnplan::geometry LABELS planners)
mvnplan_add_test(NAME planners_limits_test SOURCES limits_test.cpp
                 LIBS mvnplan::planners_refine mvnplan::geometry LABELS planners)
find_package(nlohmann_json REQUIRED)
mvnplan_add_test(NAME planners_shorten_test SOURCES shorten_test.cpp
                 LIBS mvnplan::planners mvnplan::cspace_geometry mvnplan::validation mvnplan::geometry
                      nlohmann_json::nlohmann_json LABELS planners)
mvnplan_add_test(NAME planners_field_guide_test SOURCES field_guide_test.cpp
                 LIBS mvnplan::planners_refine mvnplan::planners mvnplan::cspace_geometry mvnplan::validation mvnplan::geometry
                      nlohmann_json::nlohmann_json LABELS planners)
