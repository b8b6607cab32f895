find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
add_executable(mvnplan
  main.cpp
)
target_link_libraries(mvnplan PRIVATE mvnplan::mvn CLI11::CLI11 nlohmann_json::nlohmann_json mvnplan_warnings)
