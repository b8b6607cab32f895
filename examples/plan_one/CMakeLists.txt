# A program that plans one query with an installed mvnplan (docs/api.md "Examples"):
#   cmake -S examples/plan_one -B build-plan-one -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build-plan-one
#   build-plan-one/plan_one [MAP ROBOT] [--start x,y,theta] [--goal x,y,theta] [--out path.json]
cmake_minimum_required(VERSION 3.22)
project(plan_one LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(mvnplan CONFIG REQUIRED)

add_executable(plan_one plan_one.cpp)
target_link_libraries(plan_one PRIVATE mvnplan::app_core)
# The installed embedded apartment and wheelchair: the defaults of MAP and ROBOT.
target_compile_definitions(plan_one PRIVATE PLAN_ONE_DATA_DIR="${mvnplan_DATA_DIR}")
