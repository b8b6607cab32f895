# mvnplan::cspace — the configuration space of paper section 6, on MVN codes. No CGAL here.
add_library(mvnplan_cspace
  src/cspace.cpp
)
add_library(mvnplan::cspace ALIAS mvnplan_cspace)
target_include_directories(mvnplan_cspace PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
find_package(Threads REQUIRED)
target_link_libraries(mvnplan_cspace PUBLIC mvnplan::core mvnplan::mvn PRIVATE Threads::Threads mvnplan_warnings)

# mvnplan::cspace_geometry — the bridge from geometry/ (maps, robots) to cspace/.
add_library(mvnplan_cspace_geometry
  src/from_geometry.cpp
)
add_library(mvnplan::cspace_geometry ALIAS mvnplan_cspace_geometry)
target_link_libraries(mvnplan_cspace_geometry PUBLIC mvnplan::cspace mvnplan::geometry PRIVATE mvnplan_warnings)
