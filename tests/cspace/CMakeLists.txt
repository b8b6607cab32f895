mvnplan_add_test(NAME cspace_test SOURCES cspace_test.cpp LIBS mvnplan::cspace mvnplan::geometry)
