mvnplan_add_test(NAME validation_test SOURCES validation_test.cpp LIBS mvnplan::validation)
mvnplan_add_test(NAME validation_pull_test SOURCES pull_test.cpp
                 LIBS mvnplan::validation mvnplan::planners mvnplan::cspace_geometry)
