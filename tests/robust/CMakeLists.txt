mvnplan_add_test(NAME robust_test SOURCES uncertainty_test.cpp LIBS mvnplan::robust)
