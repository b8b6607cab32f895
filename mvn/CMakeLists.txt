# mvnplan::mvn — multivalue numbers (paper sections 4 and 5). No CGAL, OMPL or CLI here.
find_package(Threads REQUIRED)
mvnplan_add_library(mvn
  SOURCES src/code.cpp src/create.cpp src/setops.cpp src/bitmap.cpp src/tree.cpp src/rows.cpp
  PRIVATE Threads::Threads)
