# mvnplan::geometry — maps, robots, orientation sectors, swept hulls, grids and rasterisation
# (the input side of Pruski & Rohmer 1997, sections 6.1-6.2). See docs/geometry.md.
#
# Public headers (include/mvnplan/geometry/) are free of CGAL. The exact data (CGAL Epeck
# polygons) lives behind a pimpl in the internal header src/map_impl.hpp; only the CGAL
# translation units below (exact_map.cpp, exact_robot.cpp) include it. A library that needs
# the exact data (validation/) links mvnplan::geometry_exact, which adds src/ to its include
# path and brings CGAL in.
find_package(CGAL REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(PNG REQUIRED)

mvnplan_add_library(geometry PIC
  SOURCES
    # CGAL-free: parsing, sectors, robot checks on doubles.
    src/convex.cpp src/io.cpp src/json_util.cpp src/map.cpp src/map_json.cpp src/map_ros.cpp
    src/map_movingai.cpp src/robot.cpp src/sectors.cpp
    # CGAL translation units (~50 s each to compile): keep their number small.
    src/exact_map.cpp src/exact_robot.cpp
  PUBLIC mvnplan::core
  # Third-party headers come in as SYSTEM (imported targets), so -Werror only sees our code.
  PRIVATE CGAL::CGAL nlohmann_json::nlohmann_json yaml-cpp PNG::PNG)

# The exact (CGAL) view of maps and robots, for libraries that check geometry exactly.
# Usage: target_link_libraries(mvnplan_validation PRIVATE mvnplan::geometry_exact), then
# #include "map_impl.hpp".
add_library(mvnplan_geometry_exact INTERFACE)
add_library(mvnplan::geometry_exact ALIAS mvnplan_geometry_exact)
target_include_directories(mvnplan_geometry_exact INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>)
target_link_libraries(mvnplan_geometry_exact INTERFACE mvnplan::geometry CGAL::CGAL)
