mvnplan_add_test(NAME registry_test SOURCES registry_test.cpp LIBS mvnplan::registry mvnplan::geometry mvnplan::validation)
