mvnplan_add_test(NAME planners_check_test SOURCES check_test.cpp LIBS mvnplan::planners)
mvnplan_add_test(NAME planners_test SOURCES planner_test.cpp LIBS mvnplan::planners)
# Not a test: query times on a 512 x 512 rooms map (docs/planners.md). Built on demand.
add_executable(planners_perf EXCLUDE_FROM_ALL perf_main.cpp)
target_link_libraries(planners_perf PRIVATE mvnplan::planners GTest::gtest mvnplan_warnings)
