# MVN core (paper sections 4 and 5): differential tests against brute-force cell enumeration
# and a linear scan (reference.hpp), and property tests (set laws). One binary per family.
mvnplan_add_test(NAME mvn_code_test SOURCES code_test.cpp reference.hpp LIBS mvnplan::mvn LABELS mvn)
mvnplan_add_test(NAME mvn_create_test SOURCES create_test.cpp reference.hpp LIBS mvnplan::mvn LABELS mvn)
mvnplan_add_test(NAME mvn_setops_test SOURCES setops_test.cpp reference.hpp LIBS mvnplan::mvn LABELS mvn)
mvnplan_add_test(NAME mvn_edges_test SOURCES edges_test.cpp reference.hpp LIBS mvnplan::mvn LABELS mvn)
mvnplan_add_test(NAME mvn_fusion_test SOURCES fusion_test.cpp reference.hpp LIBS mvnplan::mvn LABELS mvn)
mvnplan_add_test(NAME mvn_bitmap_test SOURCES bitmap_test.cpp reference.hpp LIBS mvnplan::mvn LABELS mvn)
mvnplan_add_test(NAME mvn_tree_test SOURCES tree_test.cpp reference.hpp LIBS mvnplan::mvn LABELS mvn)
mvnplan_add_test(NAME mvn_rows_test SOURCES rows_test.cpp reference.hpp LIBS mvnplan::mvn LABELS mvn)
