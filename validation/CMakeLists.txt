# mvnplan::validation — exact (CGAL) oracles for configuration boxes, motions and paths.
# The public header is CGAL-free; the one CGAL translation unit is src/exact.cpp.
find_package(Threads REQUIRED)
find_package(nlohmann_json REQUIRED)
add_library(mvnplan_validation
  src/exact.cpp
  src/monte_carlo.cpp
  src/path_file.cpp
)
add_library(mvnplan::validation ALIAS mvnplan_validation)
target_include_directories(mvnplan_validation PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(mvnplan_validation PUBLIC mvnplan::geometry mvnplan::cspace nlohmann_json::nlohmann_json
                      PRIVATE mvnplan::geometry_exact Threads::Threads mvnplan_warnings)
