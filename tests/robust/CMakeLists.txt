mvnplan_add_test(NAME robust_test SOURCES uncertainty_test.cpp LIBS mvnplan::robust)
mvnplan_add_test(NAME robust_track_test SOURCES track_check_test.cpp
                 LIBS mvnplan::robust mvnplan::cspace_geometry mvnplan::validation)
