// The planners of planners/ by name: what each runs, its parameters with their ranges, its
// defaults, and run_planner, which runs one. add_catalog_planners (planner.hpp) makes each a
// planners::Planner of the registry, through which the command line, `mvnplan bench`, the Python
// module and the OMPL adapter reach it, so one name is one planner with one set of defaults.
//
//   mvn                     paper 7.2-7.4 only: PLANNING(S, G), the window search over CONFIG
//                           codes with the image codes in a multivalue tree (nothing voxel-based
//                           in the search; the finished path is checked on the model)
//   mvn+refine              mvn; when it finds nothing, finer window models near the tight spots
//                           of a guide path (refine.hpp), and the proof of no path
//   turn-points             the turn-point layer alone (straight drives between points where every
//                           heading is free, checked on the voxel bitset); not complete
//   turn-points+mvn         the turn-point layer, then the window search with jumps, after the
//                           voxel-graph component split
//   turn-points+mvn+refine  turn-points+mvn, then the refinement (the command line's default)
//   mvn-holonomic           paper 7.1: A* over CONFIG codes, a turn at every crossing
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "mvnplan/cspace/from_geometry.hpp"
#include "mvnplan/planners/cache.hpp"
#include "mvnplan/planners/planners.hpp"
#include "mvnplan/planners/refine.hpp"

namespace mvnplan::planners {

/// Every planner of the catalog, in the order `mvnplan planners` lists them.
[[nodiscard]] const std::vector<PlannerKind>& all_planners();
/// One line: what the planner runs (paper sections, accelerations).
[[nodiscard]] const char* planner_summary(PlannerKind kind);
/// Whether the planner refines (needs the map and the robot, RefineOptions apply).
[[nodiscard]] bool refines(PlannerKind kind);

/// Everything a planner of the catalog can be set to.
struct PlannerSettings {
  MvnOptions mvn{};
  HolonomicOptions holonomic{};
  RefineOptions refine{};
};
/// The defaults of a planner (the same for the command line, the benchmarks and Python).
[[nodiscard]] PlannerSettings default_settings(PlannerKind kind);
/// Its parameters by name and range (`--param`, a suite's "params").
[[nodiscard]] std::vector<ParamInfo> parameters(PlannerKind kind);
/// Sets a parameter of `kind`; false when `kind` has no parameter of that name. Throws
/// std::invalid_argument "planners: NAME must be ..." when the value is out of range.
bool set_parameter(PlannerKind kind, PlannerSettings& settings, std::string_view name, double value);

/// What a query runs on: the model and its cache; the map, the robot and the model's build
/// options too for the refining planners (null otherwise).
struct PlannerInputs {
  const ModelCache* cache = nullptr;
  const geometry::Map* map = nullptr;
  const geometry::Robot* robot = nullptr;
  const cspace::BuiltModel* built = nullptr;
  cspace::ModelOptions model_options{};
  /// The refinement prepared for this model (optional; RefineOptions::prepare).
  const PreparedRefinement* prepared = nullptr;
};

/// Runs `kind` with `settings` under `stop` (replacing the settings' stop condition). The
/// result's stats.planner is the planner's name and stats.method the search that produced the
/// path; `windows`, `spots` and the message of the refinement are filled when it ran. Throws
/// std::invalid_argument when a refining planner gets no map, robot or built model.
[[nodiscard]] RefinedPlan run_planner(PlannerKind kind, const PlannerSettings& settings, const PlannerInputs& inputs,
                                      const Pose& start, const Pose& goal, const StopCondition& stop = {});

}  // namespace mvnplan::planners
