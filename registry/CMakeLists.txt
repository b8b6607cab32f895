# mvnplan::registry — every planner of the project by name (planners/planner.hpp).
mvnplan_add_library(registry PIC SOURCES src/registry.cpp
  PUBLIC mvnplan::planners_refine mvnplan::robust mvnplan::baselines)
