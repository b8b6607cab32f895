// The planner interface: every planner of the project (the MVN planners of paper section 7,
// the robust planners of section 8, the OMPL baselines, the grid lower bound) is a Planner
// made by name from a Registry, with its parameters declared once in a ParamSet, solving a
// Query on a Workspace (one map and robot, and what planners build from them once) under a
// StopCondition, and answering with one Result whose status is one PlanStatus.
//
// The command line (`mvnplan plan`, `mvnplan planners`), the benchmark harness
// (`mvnplan bench`), the Python module and the OMPL adapter (ompl_adapter/) all reach planners
// this way and only this way; docs/api.md shows the interface with examples.
//
// Modelled on OMPL: a ParamSet entry is declared with its name, type, range, default, setter and
// getter together (ompl::base::Planner::declareParam), so what `mvnplan planners` advertises is
// what the setter checks.
#pragma once

#include <any>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <typeindex>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "mvnplan/cspace/from_geometry.hpp"
#include "mvnplan/geometry/map.hpp"
#include "mvnplan/geometry/robot.hpp"
#include "mvnplan/planners/cache.hpp"
#include "mvnplan/planners/params.hpp"
#include "mvnplan/planners/types.hpp"

namespace mvnplan::planners {

/// One map and one robot, and what planners build from them once for many queries: the MVN
/// model with its cache (built on first use, or handed in), and by type whatever another layer
/// builds (the baselines' world, an exact checker).
class Workspace {
 public:
  Workspace(geometry::Map map, geometry::Robot robot, cspace::ModelOptions model_options);
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;
  ~Workspace();

  [[nodiscard]] const geometry::Map& map() const { return map_; }
  [[nodiscard]] const geometry::Robot& robot() const { return robot_; }
  [[nodiscard]] const cspace::ModelOptions& model_options() const { return model_options_; }
  /// The MVN model, built on first call (model_ms: its build and its cache's).
  [[nodiscard]] const cspace::BuiltModel& model();
  [[nodiscard]] const ModelCache& cache();
  [[nodiscard]] bool model_built() const { return built_ != nullptr; }
  [[nodiscard]] double model_ms() const { return model_ms_; }
  /// A model built elsewhere, used instead of building one (its options must be model_options).
  void use_model(std::shared_ptr<const cspace::BuiltModel> built, const ModelCache* cache, double model_ms);
  [[nodiscard]] std::shared_ptr<const cspace::BuiltModel> shared_model();

  /// The object of type T attached to this workspace, made by `make` on first call.
  template <class T>
  T& attached(const std::function<std::unique_ptr<T>()>& make) {
    auto& slot = attachments_[std::type_index(typeid(T))];
    if (!slot) slot = std::shared_ptr<void>(make().release(), [](void* p) { delete static_cast<T*>(p); });
    return *static_cast<T*>(slot.get());
  }
  /// Attaches an object owned elsewhere (it must outlive the workspace).
  template <class T>
  void attach(T& object) {
    attachments_[std::type_index(typeid(T))] = std::shared_ptr<void>(&object, [](void*) {});
  }

 private:
  geometry::Map map_;
  geometry::Robot robot_;
  cspace::ModelOptions model_options_;
  std::shared_ptr<const cspace::BuiltModel> built_;
  const ModelCache* cache_ = nullptr;
  std::unique_ptr<ModelCache> own_cache_;
  double model_ms_ = 0;
  std::map<std::type_index, std::shared_ptr<void>> attachments_;
};

/// A query: from start to goal. `seed`: randomised planners' seed (1 .. 2^32 - 1).
struct Query {
  Pose start, goal;
  std::uint64_t seed = 1;
};

/// What a robust planner (paper section 8.3) says besides its path: its claim and how it changed
/// the plain path.
struct RobustClaim {
  double requested_probability = std::numeric_limits<double>::quiet_NaN();
  /// The requested one when certified, else the certified lower bound (0: nothing claimed).
  double claimed_probability = std::numeric_limits<double>::quiet_NaN();
  bool certified = false;
  int relocalisations_added = 0;  ///< relocalisation points besides start and goal
  int intermediate_points = 0;    ///< Case 1/2/3 intermediate points (section 8.3)
  int waypoints_added = 0;        ///< poses beyond the plain (step 1) path's
  int drive_splits = 0, replans = 0, risk_nodes = 0, rounds = 0, unresolved_tracks = 0;
  std::uint64_t certificate_runs = 0, certificate_successes = 0;
  double plain_time_s = std::numeric_limits<double>::quiet_NaN();  ///< step 1 inside the robust call
  double plain_length_m = std::numeric_limits<double>::quiet_NaN();
  double certificate_s = std::numeric_limits<double>::quiet_NaN();
  /// The noise model planned for.
  geometry::Odometry odometry{};
};

/// What a planner answers.
struct Result {
  PlanStatus status = PlanStatus::NoPath;
  /// The planner's words: why there is no path, or how the path was found.
  std::string detail;
  /// The path: CONTRACT poses when contract_path, else dense samples along curves (OMPL's
  /// Reeds-Shepp and Dubins spaces).
  std::vector<Pose> poses;
  bool contract_path = true;
  /// CONTRACT `relocalize`: pose indices where the pose error returns to initial_sigma.
  std::vector<int> relocalize;
  /// CONTRACT `uncertainty`: present when the path claims a success probability.
  std::optional<double> claimed_probability;
  std::optional<RobustClaim> robust;
  /// The path file's `stats` object, as the planner describes its run (CONTRACT "stats").
  nlohmann::ordered_json stats = nlohmann::ordered_json::object();
  /// The MVN planners' statistics (rotations, length, limits).
  PlanStats plan_stats;
  /// For non-CONTRACT paths, the planner's own exact post-check.
  bool valid_exact_claimed = false;
  double time_first_s = std::numeric_limits<double>::quiet_NaN();
  double time_final_s = std::numeric_limits<double>::quiet_NaN();
  double time_total_s = 0;
  /// (s since the start, best cost so far) when the planner reports intermediate solutions.
  std::vector<std::pair<double, double>> progress;
  /// Set by planners whose paths are not CONTRACT paths (CONTRACT paths are measured by whoever
  /// reads them).
  std::optional<double> length_m;
  std::optional<int> cusps, rotations;
  std::optional<double> turned_rad;
  double cost = std::numeric_limits<double>::quiet_NaN();  ///< the planner's own cost
  /// ompl::base::PlannerStatus of an OMPL planner (the benchmark log's status); unset otherwise.
  std::optional<int> ompl_status;
  double model_ms = 0;  ///< the model build of this workspace (cold time = model_ms + time)
  /// The planner's own result for callers that know the planner (the command line draws the
  /// refinement windows of a planners::RefinedPlan and the tracks of a robust::RobustResult).
  std::any extra;
  [[nodiscard]] bool solved() const { return status == PlanStatus::Solved; }
};

/// How a planner must be run.
struct PlannerTraits {
  bool isolate = false;        ///< run in a forked child (third-party code that may abort, or hang)
  bool deterministic = false;  ///< same inputs, same path: one run per query is enough
  bool reference = false;      ///< not a path (the lower bound): left out of best-length and success
  bool uses_model = false;     ///< needs the MVN model (Workspace::model)
  /// Isolated runs: the child is killed this many seconds after the run's time limit.
  double kill_margin_s = 6;
  /// The planner's own time limit, which replaces a benchmark suite's default (0: the suite's).
  double own_time_limit_s = 0;
};

class Planner {
 public:
  explicit Planner(std::string name) : name_(std::move(name)) {}
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;
  virtual ~Planner() = default;

  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] ParamSet& params() { return params_; }
  [[nodiscard]] const ParamSet& params() const { return params_; }
  [[nodiscard]] virtual PlannerTraits traits() const = 0;
  /// Checks the parameters together, once they are set (throws InputError or
  /// std::invalid_argument); most planners check each value as it is set and need nothing here.
  virtual void check_settings() const {}
  /// What the planner builds once per workspace with its current parameters (the catalog's
  /// prepared refinement and exact checker): callers that time queries (the command line, the
  /// harness) call it before a query's clock starts, so the query's time limit is the query's;
  /// solve() makes whatever was not prepared. Its time is reported as model time (Result::model_ms).
  virtual void prepare(Workspace& workspace) const { (void)workspace; }
  /// One query. A start or goal outside the planner's model is a status (InvalidStart,
  /// InvalidGoal), not an exception; throws only for misuse.
  [[nodiscard]] virtual Result solve(Workspace& workspace, const Query& query, const StopCondition& stop) const = 0;

 private:
  std::string name_;
  ParamSet params_;
};

/// Planners by name.
class Registry {
 public:
  struct Entry {
    std::string name;
    std::string summary;  ///< one line: what it runs
    std::function<std::unique_ptr<Planner>()> make;
  };
  void add(Entry entry);
  [[nodiscard]] const Entry* find(std::string_view name) const;
  /// A new planner with its defaults; nullptr when the name is unknown.
  [[nodiscard]] std::unique_ptr<Planner> make(std::string_view name) const;
  [[nodiscard]] const std::vector<Entry>& entries() const { return entries_; }
  /// "a, b, c": every name, for messages.
  [[nodiscard]] std::string names() const;

 private:
  std::vector<Entry> entries_;
};

/// Adds the planners of catalog.hpp (mvn, mvn+refine, turn-points, turn-points+mvn,
/// turn-points+mvn+refine, mvn-holonomic).
void add_catalog_planners(Registry& registry);

}  // namespace mvnplan::planners
