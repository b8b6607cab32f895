// Every planner of the project by name (planners/planner.hpp): the catalog's MVN planners
// (section 7), the robust planners (section 8), OMPL and the grid lower bound. The command line,
// the benchmark harness, the Python module and the OMPL adapter make their planners here.
#pragma once

#include "mvnplan/planners/planner.hpp"

namespace mvnplan {

/// The registry of every planner, made once.
[[nodiscard]] const planners::Registry& planner_registry();

}  // namespace mvnplan
