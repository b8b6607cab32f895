// The MVN planners inside OMPL (docs/api.md "The OMPL adapter"): an ompl::base::Planner for SE(2)
// with the turn-in-place motion model (baselines/turn_in_place.hpp, tip::space_information), so
// OMPL code (ompl::geometric::SimpleSetup, ompl::tools::Benchmark) runs "mvn" and the other
// planners of planners/ next to its own.
//
//   auto si = baselines::tip::space_information(world);          // or any SE(2) space
//   auto planner = std::make_shared<ompl_adapter::MvnPlanner>(si, map, robot, "mvn");
//   benchmark.addPlanner(planner);
//
// The planner is made by name from the planner registry (planners/planner.hpp) and runs on a
// planners::Workspace of the map and the robot. setup() builds the configuration-space model
// once (sectors and resolution from ModelSettings); every solve() then plans on it from the
// problem definition's first start state to its goal state (an ompl::base::GoalState). The path
// it adds is the planner's CONTRACT path as an ompl::geometric::PathGeometric: consecutive
// states are a rotation in place or a straight forward drive, which the turn-in-place motion
// between them reproduces exactly. The termination condition stops the MVN planner (its
// StopCondition's cancel flag, set by a watcher thread). The planner's declared parameters are
// OMPL parameters (params(), declareParam) with their declared ranges, so ompl::tools::Benchmark
// records them; params().setParam returns false for a value out of range.
//
// OMPL's headers are used here and in ompl_adapter/ only.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/base/PlannerStatus.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>

#include "mvnplan/geometry/map.hpp"
#include "mvnplan/geometry/robot.hpp"
#include "mvnplan/geometry/types.hpp"

namespace mvnplan::ompl_adapter {

/// The model the planner plans on (cspace::ModelOptions): orientation sectors and cell size.
struct ModelSettings {
  int sectors = 64;
  /// Cell size in metres; empty: the default of the map (its native resolution for a grid map).
  std::optional<double> resolution;
};

/// What the last solve() did (for tests and post-run events).
struct SolveRecord {
  /// The MVN planner's status (planners::to_string: "solved", "no_path", "incomplete",
  /// "invalid_start", "invalid_goal", "timeout"; "error" when it threw, e.g. for a state that is
  /// no finite pose) and its words (planners::Result::detail); empty before the first solve.
  std::string status;
  std::string message;
  std::vector<geometry::Pose> poses;  ///< the CONTRACT path (empty unless solved)
  double time_ms = 0;                 ///< the MVN planner's query time
  std::string limit;                  ///< the limits that cut the search (planners::PlanStats::limit)
};

class MvnPlanner : public ompl::base::Planner {
 public:
  /// `si`'s state space must be ompl::base::SE2StateSpace (or derived from it); `planner` the
  /// name of an MVN planner (planners::add_catalog_planners: "mvn", "mvn+refine",
  /// "turn-points", "turn-points+mvn", "turn-points+mvn+refine", "mvn-holonomic"), which is also
  /// this planner's OMPL name. Throws ompl::Exception otherwise, and for model settings out of
  /// range.
  MvnPlanner(const ompl::base::SpaceInformationPtr& si, geometry::Map map, geometry::Robot robot,
             const std::string& planner = "mvn", const ModelSettings& model = {});
  ~MvnPlanner() override;
  MvnPlanner(const MvnPlanner&) = delete;
  MvnPlanner& operator=(const MvnPlanner&) = delete;

  /// Builds the model and its cache (once; later calls do nothing). Throws ompl::Exception when
  /// the model cannot be built (e.g. the robot does not fit the map).
  void setup() override;
  /// Plans from the first start state to the goal. EXACT_SOLUTION (the path was added to the
  /// problem definition), TIMEOUT (the termination condition or the planner's own time limit
  /// ended it), INVALID_START / INVALID_GOAL (outside the free model), UNRECOGNIZED_GOAL_TYPE
  /// (not a GoalState), ABORT (no path found: the search was cut by a limit or the model's
  /// resolution, or the planner threw; the record says which), and for a proven "no path"
  /// INFEASIBLE (OMPL 1.6 and later; ABORT before).
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  /// Forgets the last query (the model stays).
  void clear() override;
  /// The last path's states as vertices, its motions as edges.
  void getPlannerData(ompl::base::PlannerData& data) const override;

  [[nodiscard]] const SolveRecord& lastSolve() const;
  /// Milliseconds setup() took to build the model and its cache (0 before).
  [[nodiscard]] double modelBuildMs() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mvnplan::ompl_adapter
