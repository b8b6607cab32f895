// The planners a suite can name: every planner of the registry (mvnplan::planner_registry,
// planners/planner.hpp; docs/bench.md "Adding a planner"), each turned by one adapter into a
// BenchPlanner that plans one query on a map's context; the harness does everything else
// (isolation, metrics, Monte Carlo, results).
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mvnplan/baselines/baselines.hpp"
#include "mvnplan/cspace/from_geometry.hpp"
#include "mvnplan/geometry/geometry.hpp"
#include "mvnplan/harness/results.hpp"
#include "mvnplan/harness/suite.hpp"
#include "mvnplan/baselines/registry.hpp"
#include "mvnplan/planners/cache.hpp"
#include "mvnplan/planners/planner.hpp"

namespace mvnplan::harness {

struct Query {
  geometry::Pose start, goal;
  std::string label;  ///< e.g. "scen line 123" or "generated 4"
};

/// Everything built once per map and robot in one process: the planners' workspace (the map,
/// the robot, on demand the MVN model with its cache) and the baselines' world (raster,
/// clearance field, exact checkers), built at once.
class MapContext {
 public:
  MapContext(const SuiteMap& spec, geometry::Map map, geometry::Robot robot);
  MapContext(const MapContext&) = delete;
  MapContext& operator=(const MapContext&) = delete;
  ~MapContext();

  [[nodiscard]] const SuiteMap& spec() const { return spec_; }
  [[nodiscard]] const geometry::Map& map() const { return workspace_.map(); }
  [[nodiscard]] const geometry::Robot& robot() const { return workspace_.robot(); }
  [[nodiscard]] const baselines::BaselineWorld& world() const { return *world_; }
  [[nodiscard]] double world_ms() const { return world_ms_; }
  /// The MVN model and its per-model cache, built on first call (model_ms: both builds).
  [[nodiscard]] const cspace::BuiltModel& model() { return workspace_.model(); }
  /// The options the model is built with (the suite map's sectors and resolution).
  [[nodiscard]] const cspace::ModelOptions& model_options() const { return workspace_.model_options(); }
  [[nodiscard]] const planners::ModelCache& cache() { return workspace_.cache(); }
  [[nodiscard]] double model_ms() const { return workspace_.model_ms(); }
  [[nodiscard]] bool model_built() const { return workspace_.model_built(); }
  [[nodiscard]] planners::Workspace& workspace() { return workspace_; }

 private:
  SuiteMap spec_;
  planners::Workspace workspace_;
  const baselines::BaselineWorld* world_ = nullptr;
  double world_ms_ = 0;
};

/// What a robust planner (paper section 8.3) reports besides its path (planners/planner.hpp).
using RobustOutcome = planners::RobustClaim;

/// What one planner run returns to the harness.
struct RunOutcome {
  /// A planners::PlanStatus word (planners::to_string): "solved", "no_path", "incomplete",
  /// "invalid_start", "invalid_goal", "timeout", "approximate", "invalid", "crashed", "error".
  std::string status = "no_path";
  std::string detail;
  /// The path: CONTRACT poses when contract_path, else dense samples along curves.
  std::vector<geometry::Pose> poses;
  /// CONTRACT `relocalize`: pose indices where the pose error returns to initial_sigma (the
  /// Monte Carlo honours them); empty for planners that do not relocalise.
  std::vector<int> relocalize;
  std::optional<RobustOutcome> robust;
  bool contract_path = true;
  /// For non-CONTRACT paths, the planner's own exact post-check (baselines::valid_exact).
  bool valid_exact_claimed = false;
  double time_first_s = std::numeric_limits<double>::quiet_NaN();
  double time_final_s = std::numeric_limits<double>::quiet_NaN();
  double time_total_s = 0;  ///< the whole call (planning, simplification)
  /// (s since the start, best cost so far) when the planner reports intermediate solutions.
  std::vector<std::pair<double, double>> progress;
  /// Set by planners whose paths are not CONTRACT paths (curve length, cusps; turned angle and
  /// rotations as the planner counts them); CONTRACT paths are measured by the harness.
  std::optional<double> length_m;
  std::optional<int> cusps, rotations;
  std::optional<double> turned_rad;
  double cost = std::numeric_limits<double>::quiet_NaN();  ///< the planner's own cost
  int ompl_status = -1;  ///< ompl::base::PlannerStatus code, -1: not an OMPL planner
  double model_ms = 0;   ///< model and cache build of this process (cold time = model_ms + time)
};

struct RunSettings {
  double time_limit_s = 1.0;
  uint64_t seed = 1;
};

struct PlannerTraits {
  bool isolate = false;        ///< run in a forked child (third-party code that may abort)
  bool deterministic = false;  ///< same inputs, same path: one run per query is enough
  bool reference = false;      ///< not a path (the lower bound): left out of best-length and success
  bool uses_model = false;     ///< needs the MVN model (MapContext::model)
  /// Isolated runs: the child is killed after this many seconds (0: the suite's time limit + 6 s).
  double timeout_s = 0;
};

class BenchPlanner {
 public:
  virtual ~BenchPlanner() = default;
  [[nodiscard]] virtual PlannerTraits traits() const = 0;
  /// "key value" settings lines (OMPL's benchmark log "common properties").
  [[nodiscard]] virtual std::vector<std::pair<std::string, std::string>> settings() const = 0;
  /// One run. Throws only for misuse; planning outcomes are in the result.
  [[nodiscard]] virtual RunOutcome run(MapContext& context, const Query& query, const RunSettings& run) const = 0;
};

/// One registry row.
struct PlannerEntry {
  std::string name;
  std::string help;
  /// Builds the planner from a suite configuration; throws geometry::InputError(suite file,
  /// "planners[i].KEY", problem) for bad settings.
  std::function<std::unique_ptr<BenchPlanner>(const SuitePlanner&, const std::string& suite_file,
                                              const std::string& place)>
      make;
};

[[nodiscard]] const std::vector<PlannerEntry>& planner_table();
[[nodiscard]] const PlannerEntry* find_planner(const std::string& name);

}  // namespace mvnplan::harness
