find_package(nlohmann_json REQUIRED)
mvnplan_add_test(NAME cli_test SOURCES cli_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(cli_test mvnplan)
