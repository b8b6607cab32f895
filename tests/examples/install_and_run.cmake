# cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DGENERATOR=... -DCXX_COMPILER=...
#       [-DCXX_LAUNCHER=...] [-DCXX_FLAGS=...] -P install_and_run.cmake
# Installs BUILD_DIR into WORK_DIR/prefix, checks the layout, then configures, builds and runs
# examples/plan_one and examples/ompl_benchmark against that prefix. Any failure is fatal.
cmake_minimum_required(VERSION 3.22)
foreach(_var BUILD_DIR SOURCE_DIR WORK_DIR GENERATOR CXX_COMPILER)
  if(NOT DEFINED ${_var})
    message(FATAL_ERROR "install_and_run.cmake needs -D${_var}=...")
  endif()
endforeach()

function(run_step name)
  string(TIMESTAMP _t0 "%s")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
  string(TIMESTAMP _t1 "%s")
  math(EXPR _dt "${_t1} - ${_t0}")
  if(NOT _rc EQUAL 0)
    message("${_out}")
    message("${_err}")
    message(FATAL_ERROR "examples: ${name} failed (exit ${_rc})")
  endif()
  message(STATUS "examples: ${name} done (${_dt} s)")
  set(STEP_OUTPUT "${_out}" PARENT_SCOPE)
endfunction()

set(_prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${_prefix})
run_step("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${_prefix})
foreach(_file bin/mvnplan share/mvnplan/apartment.json share/mvnplan/wheelchair.json
        lib/cmake/mvnplan/mvnplanConfig.cmake lib/cmake/mvnplan/mvnplanConfigVersion.cmake
        lib/cmake/mvnplan/mvnplanTargets.cmake include/mvnplan/ompl_adapter/mvn_planner.hpp
        include/mvnplan/planners/planners.hpp include/mvnplan/app/path_io.hpp)
  if(NOT EXISTS ${_prefix}/${_file})
    message(FATAL_ERROR "examples: the install has no ${_file}")
  endif()
endforeach()

set(_configure_args -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${_prefix}
    -DCMAKE_CXX_COMPILER=${CXX_COMPILER} "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}")
if(CXX_LAUNCHER)
  list(APPEND _configure_args -DCMAKE_CXX_COMPILER_LAUNCHER=${CXX_LAUNCHER})
endif()
foreach(_example plan_one ompl_benchmark)
  set(_build ${WORK_DIR}/${_example})
  file(REMOVE_RECURSE ${_build})
  run_step("configure ${_example}" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/${_example} -B ${_build}
           ${_configure_args})
  run_step("build ${_example}" ${CMAKE_COMMAND} --build ${_build})
endforeach()

# plan_one with its defaults (the installed apartment and wheelchair), then the path it wrote.
set(_path ${WORK_DIR}/plan_one/path.json)
run_step("plan_one" ${WORK_DIR}/plan_one/plan_one --out ${_path})
message(STATUS "${STEP_OUTPUT}")
file(READ ${_path} _doc)
string(JSON _format GET "${_doc}" format)
string(JSON _status GET "${_doc}" status)
string(JSON _poses LENGTH "${_doc}" poses)
if(NOT _format STREQUAL "mvnplan-path/1" OR NOT _status STREQUAL "solved" OR _poses LESS 2)
  message(FATAL_ERROR "examples: plan_one wrote ${_format}, ${_status}, ${_poses} poses")
endif()
# The installed program accepts it.
run_step("mvnplan validate" ${_prefix}/bin/mvnplan validate --map ${_prefix}/share/mvnplan/apartment.json
         --robot ${_prefix}/share/mvnplan/wheelchair.json --path ${_path})

# ompl_benchmark on the installed apartment: OMPL's log.
set(_log ${WORK_DIR}/ompl_benchmark/apartment.log)
run_step("ompl_benchmark" ${WORK_DIR}/ompl_benchmark/ompl_benchmark ${_prefix}/share/mvnplan/apartment.json
         ${_prefix}/share/mvnplan/wheelchair.json ${_log})
message(STATUS "${STEP_OUTPUT}")
file(READ ${_log} _text)
foreach(_expected "geometric_mvn" "geometric_RRTConnect" "geometric_RRTstar")
  string(FIND "${_text}" "${_expected}" _at)
  if(_at LESS 0)
    message(FATAL_ERROR "examples: the benchmark log has no ${_expected}")
  endif()
endforeach()
