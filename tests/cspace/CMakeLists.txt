mvnplan_add_test(NAME cspace_test SOURCES cspace_test.cpp LIBS mvnplan::cspace mvnplan::geometry)
mvnplan_add_test(NAME cspace_paper_codes_test SOURCES paper_codes_test.cpp
                 LIBS mvnplan::cspace mvnplan::cspace_geometry mvnplan::geometry)
