# mvnplan_add_library(<name> SOURCES <files...> [PUBLIC <targets...>] [PRIVATE <targets...>]
#                     [NO_INCLUDE] [PIC])
# The one helper that defines every library of the project: target mvnplan_<name>, alias
# mvnplan::<name>, C++20, the project's warnings (mvnplan_warnings, private), and its public
# headers in <folder>/include (installed as include/; NO_INCLUDE: a library whose headers live
# with another's). PIC: position-independent code also when no shared object links it.
function(mvnplan_add_library name)
  cmake_parse_arguments(ARG "NO_INCLUDE;PIC" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "mvnplan_add_library(${name}) needs SOURCES")
  endif()
  add_library(mvnplan_${name} ${ARG_SOURCES})
  add_library(mvnplan::${name} ALIAS mvnplan_${name})
  if(NOT ARG_NO_INCLUDE)
    target_include_directories(mvnplan_${name} PUBLIC
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
  endif()
  target_compile_features(mvnplan_${name} PUBLIC cxx_std_20)
  target_link_libraries(mvnplan_${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE} mvnplan_warnings)
  if(ARG_PIC)
    set_target_properties(mvnplan_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
endfunction()
