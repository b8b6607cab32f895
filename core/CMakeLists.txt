# mvnplan::core — the value types and services every other library shares: the input-error
# type, poses, angle wrapping, the grid frame, blocked grid and sector masks, the odometry noise
# model, stage times and stopwatch, the one atomic writer (atomic_file.hpp) and the one fork
# isolator (isolate.hpp). The standard library only: no CGAL, OMPL, Boost or CLI here.
mvnplan_add_library(core PIC SOURCES
  src/atomic_file.cpp
  src/grid.cpp
  src/input_error.cpp
  src/isolate.cpp
)
