# `cmake --install build --prefix P` (docs/api.md "Install and find_package"): the libraries, their
# public headers and exported targets (mvnplan::core, mvnplan::geometry, ...), the package
# configuration for find_package(mvnplan CONFIG REQUIRED), the mvnplan program and the embedded
# map and robot under share/mvnplan. Included by the top CMakeLists.txt after every library.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(MVNPLAN_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/mvnplan")
set(MVNPLAN_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/mvnplan")

# Exported as mvnplan::<name>. The last three are internal helpers the libraries link
# privately (static libraries carry them into their link interface): the warning flags (link
# options only reach a consumer), the exact geometry view (CGAL's libraries) and OMPL's headers
# and library.
set(_mvnplan_exported
  mvnplan_core:core
  mvnplan_mvn:mvn
  mvnplan_geometry:geometry
  mvnplan_cspace:cspace
  mvnplan_cspace_geometry:cspace_geometry
  mvnplan_planners:planners
  mvnplan_planners_refine:planners_refine
  mvnplan_validation:validation
  mvnplan_robust:robust
  mvnplan_baselines:baselines
  mvnplan_registry:registry
  mvnplan_ompl_adapter:ompl_adapter
  mvnplan_harness:harness
  mvnplan_app_core:app_core
  mvnplan_warnings:warnings
  mvnplan_geometry_exact:geometry_exact
  mvnplan_ompl_thirdparty:ompl_thirdparty
)
set(_mvnplan_targets "")
foreach(_entry IN LISTS _mvnplan_exported)
  string(REPLACE ":" ";" _pair "${_entry}")
  list(GET _pair 0 _target)
  list(GET _pair 1 _name)
  set_target_properties(${_target} PROPERTIES EXPORT_NAME ${_name})
  list(APPEND _mvnplan_targets ${_target})
endforeach()

install(TARGETS ${_mvnplan_targets} EXPORT mvnplanTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(_dir core mvn geometry cspace planners validation robust baselines registry ompl_adapter harness)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${_dir}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
# mvnplan::app_core: the plan verb without its outputs and the path files (CONTRACT format).
install(FILES ${PROJECT_SOURCE_DIR}/app/core.hpp ${PROJECT_SOURCE_DIR}/app/path_io.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mvnplan/app)

# The program, also as the imported executable mvnplan::mvnplan.
install(TARGETS mvnplan EXPORT mvnplanTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/data/apartment.json ${PROJECT_SOURCE_DIR}/data/wheelchair.json
        DESTINATION ${MVNPLAN_INSTALL_DATADIR})

install(EXPORT mvnplanTargets NAMESPACE mvnplan:: DESTINATION ${MVNPLAN_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/mvnplanConfig.cmake.in
  ${PROJECT_BINARY_DIR}/mvnplanConfig.cmake
  INSTALL_DESTINATION ${MVNPLAN_INSTALL_CMAKEDIR}
  PATH_VARS MVNPLAN_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/mvnplanConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/mvnplanConfig.cmake ${PROJECT_BINARY_DIR}/mvnplanConfigVersion.cmake
        DESTINATION ${MVNPLAN_INSTALL_CMAKEDIR})
