# mvnplan::mvn — multivalue numbers (paper sections 4 and 5). No CGAL, OMPL or CLI here.
add_library(mvnplan_mvn
  src/code.cpp
  src/create.cpp
  src/setops.cpp
  src/bitmap.cpp
  src/tree.cpp
  src/rows.cpp
)
add_library(mvnplan::mvn ALIAS mvnplan_mvn)
target_include_directories(mvnplan_mvn PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(mvnplan_mvn PUBLIC cxx_std_20)
find_package(Threads REQUIRED)
target_link_libraries(mvnplan_mvn PRIVATE Threads::Threads mvnplan_warnings)
