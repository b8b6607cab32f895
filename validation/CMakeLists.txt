# mvnplan::validation — exact (CGAL) oracles for configuration boxes, motions and paths.
# The public header is CGAL-free; the one CGAL translation unit is src/exact.cpp.
find_package(Threads REQUIRED)
find_package(nlohmann_json REQUIRED)
mvnplan_add_library(validation
  SOURCES src/exact.cpp src/monte_carlo.cpp src/path_file.cpp src/pull.cpp
  PUBLIC mvnplan::geometry mvnplan::cspace nlohmann_json::nlohmann_json
  PRIVATE mvnplan::geometry_exact Threads::Threads)
