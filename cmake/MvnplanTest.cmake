# mvnplan_add_test(NAME <name> SOURCES <files...> LIBS <targets...> [LABELS <labels...>])
# The one helper that registers every GoogleTest binary; each test case becomes a CTest test.
include(GoogleTest)
find_package(GTest REQUIRED)

function(mvnplan_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT ARG_NAME OR NOT ARG_SOURCES)
    message(FATAL_ERROR "mvnplan_add_test needs NAME and SOURCES")
  endif()
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main mvnplan_warnings)
  target_compile_definitions(${ARG_NAME} PRIVATE
    MVNPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MVNPLAN_MAPS_DIR="${PROJECT_SOURCE_DIR}/data/maps"
    MVNPLAN_CHECKER="${PROJECT_SOURCE_DIR}/tools/check_path.py"
    MVNPLAN_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # A test that loops forever fails after 10 minutes instead of hanging the suite.
  set(properties TIMEOUT 600)
  if(ARG_LABELS)
    list(APPEND properties LABELS ${ARG_LABELS})
  endif()
  # NO_PRETTY_VALUES: a parametrised test is named by its name generator (PublicMaps/
  # geometry_nav2.MatchesIndependentReadOfThePgm/depot), not by a dump of its parameter.
  gtest_discover_tests(${ARG_NAME} DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES NO_PRETTY_TYPES PROPERTIES ${properties})
endfunction()
