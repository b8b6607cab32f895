# mvnplan::robust — robust planning under odometry error (paper section 8). No CGAL here
# (the certificate uses validation's CGAL-free public header).
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Boost REQUIRED)
mvnplan_add_library(robust
  SOURCES src/paper.cpp src/paper_track.cpp src/planner.cpp src/registry.cpp src/supercover.cpp
          src/track_check.cpp src/uncertainty.cpp
  PUBLIC mvnplan::geometry mvnplan::cspace mvnplan::planners mvnplan::planners_refine mvnplan::validation Eigen3::Eigen
  PRIVATE Boost::boost)
