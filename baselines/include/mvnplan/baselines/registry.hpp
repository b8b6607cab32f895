// The baselines as planners of the registry (planners/planner.hpp):
//   ompl              an OMPL planner in one of three SE(2) spaces (baselines.hpp), its paths
//                     checked exactly; parameters: space, algorithm, turning_radius, ... and
//                     any parameter of the chosen OMPL algorithm (OMPL checks those)
//   grid-lower-bound  8-connected grid A* of a point: a length no path can beat (not a path)
// Both work on the workspace's BaselineWorld (world_of), built once per workspace.
#pragma once

#include "mvnplan/baselines/baselines.hpp"
#include "mvnplan/planners/planner.hpp"

namespace mvnplan::baselines {

/// Adds "ompl" and "grid-lower-bound".
void add_planners(planners::Registry& registry);

/// The baselines' world of a workspace (raster, clearance field, exact checkers), built on first
/// use with the workspace's model resolution.
[[nodiscard]] const BaselineWorld& world_of(planners::Workspace& workspace);

}  // namespace mvnplan::baselines
