# The `mvnplan` Python module (docs/python.md): pybind11 bindings over the project's libraries,
# built for Debian's /usr/bin/python3 as python/mvnplan.cpython-*.so in the build folder
# (PYTHONPATH=build/python python3 -c "import mvnplan"). Its tests: tests/python/.
option(MVNPLAN_BUILD_PYTHON "Build the mvnplan Python module (needs pybind11-dev and python3-dev)" ON)
if(NOT MVNPLAN_BUILD_PYTHON)
  return()
endif()
if(MVNPLAN_SANITIZE OR MVNPLAN_FUZZ)
  # An instrumented extension module cannot be loaded into the uninstrumented interpreter.
  message(STATUS "mvnplan: the Python module is not built with the sanitizers")
  return()
endif()

# Debian's interpreter, not whichever python3 comes first on PATH (-DPython3_EXECUTABLE=...
# chooses another).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter the module is built for")
endif()
find_package(Python3 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)  # after Python3: it builds for that interpreter
find_package(nlohmann_json REQUIRED)
set(MVNPLAN_PYTHON_EXECUTABLE "${Python3_EXECUTABLE}" CACHE INTERNAL "The interpreter of the Python module's tests")

# A shared object cannot hold position-dependent code: the static libraries the module links
# are built as position-independent code (geometry/ always is). -fno-semantic-interposition
# keeps their code as it is under the executables' default -fPIE (calls within a library may
# still be inlined).
set(_mvnplan_module_libs mvnplan_mvn mvnplan_cspace mvnplan_cspace_geometry mvnplan_planners
    mvnplan_planners_refine mvnplan_robust mvnplan_validation mvnplan_baselines mvnplan_harness
    mvnplan_app_core)
set_target_properties(${_mvnplan_module_libs} PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  foreach(_lib IN LISTS _mvnplan_module_libs)
    set_property(TARGET ${_lib} APPEND PROPERTY COMPILE_OPTIONS -fno-semantic-interposition)
  endforeach()
endif()

# NO_EXTRAS: no link-time optimisation and no stripping (the libraries are compiled once, for
# the program and the module alike).
pybind11_add_module(mvnplan_python MODULE NO_EXTRAS mvnplan_module.cpp)
set_target_properties(mvnplan_python PROPERTIES OUTPUT_NAME mvnplan
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_compile_definitions(mvnplan_python PRIVATE MVNPLAN_VERSION="${PROJECT_VERSION}")
target_link_libraries(mvnplan_python PRIVATE mvnplan::app_core mvnplan::harness nlohmann_json::nlohmann_json
                      mvnplan_warnings)
# The module exports PyInit_mvnplan only; the static libraries' symbols stay inside it.
target_link_options(mvnplan_python PRIVATE -Wl,--exclude-libs,ALL)
