mvnplan_add_test(NAME validation_test SOURCES validation_test.cpp LIBS mvnplan::validation)
