# The package others link (docs/api.md): install this build into a prefix inside the build
# folder, configure both examples/ against it with find_package(mvnplan), build them and run
# them on the embedded apartment. Not with the sanitizers or the fuzzers (their flags would have
# to reach the examples' own compiles and links).
if(MVNPLAN_SANITIZE OR MVNPLAN_FUZZ)
  return()
endif()
set(_cxx_flags "")
if(MVNPLAN_WERROR)
  set(_cxx_flags "-Wall -Wextra -Wpedantic -Wshadow -Werror")
endif()
add_test(NAME examples.install_build_run
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}
    -DGENERATOR=${CMAKE_GENERATOR}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DCXX_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
    "-DCXX_FLAGS=${_cxx_flags}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_run.cmake)
set_tests_properties(examples.install_build_run PROPERTIES TIMEOUT 600 LABELS examples)
