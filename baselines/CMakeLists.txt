# mvnplan::baselines — OMPL baselines on the same problems as the MVN planners (issue 6, items 1-2):
# Reeds-Shepp, Dubins and a forward-only turn-in-place SE(2) model with OMPL's geometric planners,
# footprint validity from a clearance field with the exact checker as fallback, an exact
# post-check of every returned path, fork isolation, and the grid lower bound. See docs/baselines.md.
#
# Public headers (include/mvnplan/baselines/) are free of OMPL; the two OMPL translation units are
# src/ompl_plan.cpp and src/ompl_planners.cpp (about 20 s each to compile).
find_package(ompl REQUIRED)
find_package(nlohmann_json REQUIRED)

# OMPL's config lists /usr/include among its include directories (which must not become -isystem:
# it breaks libstdc++'s #include_next) and Boost libraries that libompl.so already depends on,
# one of them missing here (libboost_filesystem.so). Keep OMPL's own and Eigen's directories, and
# link libompl itself.
set(_mvnplan_ompl_includes ${OMPL_INCLUDE_DIRS})
list(REMOVE_ITEM _mvnplan_ompl_includes /usr/include /usr/local/include)
set(_mvnplan_ompl_libs "")
foreach(_lib IN LISTS OMPL_LIBRARIES)
  if(IS_ABSOLUTE "${_lib}" AND EXISTS "${_lib}" AND _lib MATCHES "ompl")
    list(APPEND _mvnplan_ompl_libs "${_lib}")
  endif()
endforeach()
add_library(mvnplan_ompl_thirdparty INTERFACE)
target_include_directories(mvnplan_ompl_thirdparty SYSTEM INTERFACE ${_mvnplan_ompl_includes})
target_link_libraries(mvnplan_ompl_thirdparty INTERFACE ${_mvnplan_ompl_libs})

mvnplan_add_library(baselines
  SOURCES
    # OMPL translation units: keep their number small.
    src/ompl_plan.cpp src/ompl_planners.cpp
    # OMPL-free.
    src/validity.cpp src/turn_in_place.cpp src/lower_bound.cpp src/isolate.cpp src/result_io.cpp src/registry.cpp
  PUBLIC mvnplan::geometry mvnplan::validation mvnplan::planners_refine
  PRIVATE mvnplan_ompl_thirdparty nlohmann_json::nlohmann_json)

# The numbers of docs/baselines.md: a few apartment queries, every space and planner (isolated),
# and the cost of one validity check. Built on demand:
#   cmake --build build --target baselines_report && build/baselines/baselines_report
add_executable(baselines_report EXCLUDE_FROM_ALL tools/baselines_report.cpp)
target_link_libraries(baselines_report PRIVATE mvnplan::baselines mvnplan_warnings)
target_compile_definitions(baselines_report PRIVATE MVNPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
