# mvnplan::robust — robust planning under odometry error (paper section 8). No CGAL here
# (the certificate uses validation's CGAL-free public header).
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Boost REQUIRED)
add_library(mvnplan_robust
  src/paper.cpp
  src/paper_track.cpp
  src/planner.cpp
  src/registry.cpp
  src/supercover.cpp
  src/track_check.cpp
  src/uncertainty.cpp
)
add_library(mvnplan::robust ALIAS mvnplan_robust)
target_include_directories(mvnplan_robust PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(mvnplan_robust PUBLIC mvnplan::geometry mvnplan::cspace mvnplan::planners mvnplan::planners_refine mvnplan::validation
                      Eigen3::Eigen PRIVATE Boost::boost mvnplan_warnings)
