# mvnplan::geometry: loaders on the public maps (data/maps/), ROS/MovingAI semantics, malformed input
# (CGAL-free binary), and differential tests against brute-force exact CGAL checks.
mvnplan_add_test(NAME geometry_io_test
  SOURCES convex_test.cpp loaders_test.cpp malformed_test.cpp model_test.cpp test_util.hpp
  LIBS mvnplan::geometry LABELS geometry)
mvnplan_add_test(NAME geometry_exact_test
  SOURCES exact_test.cpp test_util.hpp
  LIBS mvnplan::geometry mvnplan::geometry_exact LABELS geometry)
