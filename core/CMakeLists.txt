# mvnplan::core — the value types and services every other library shares: the input-error
# type, poses, angle wrapping, the grid frame, blocked grid and sector masks, the odometry noise
# model, stage times and stopwatch, the one atomic writer (atomic_file.hpp) and the one fork
# isolator (isolate.hpp). The standard library only: no CGAL, OMPL, Boost or CLI here.
add_library(mvnplan_core
  src/atomic_file.cpp
  src/grid.cpp
  src/input_error.cpp
  src/isolate.cpp
)
add_library(mvnplan::core ALIAS mvnplan_core)
target_include_directories(mvnplan_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(mvnplan_core PUBLIC cxx_std_20)
target_link_libraries(mvnplan_core PRIVATE mvnplan_warnings)
set_target_properties(mvnplan_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
