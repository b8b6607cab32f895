# mvnplan::cspace — the configuration space of paper section 6, on MVN codes. No CGAL here.
find_package(Threads REQUIRED)
mvnplan_add_library(cspace SOURCES src/cspace.cpp PUBLIC mvnplan::core mvnplan::mvn PRIVATE Threads::Threads)

mvnplan_add_library(cspace_geometry NO_INCLUDE SOURCES src/from_geometry.cpp PUBLIC mvnplan::cspace mvnplan::geometry)
