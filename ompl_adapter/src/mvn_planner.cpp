// An MVN planner as an ompl::base::Planner (mvn_planner.hpp).
#include "mvnplan/ompl_adapter/mvn_planner.hpp"

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/config.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>
#include <ompl/util/Exception.h>
#include <ompl/util/String.h>

#include <array>
#include <atomic>
#include <charconv>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <system_error>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "mvnplan/cspace/from_geometry.hpp"
#include "mvnplan/geometry/sectors.hpp"
#include "mvnplan/planners/cache.hpp"
#include "mvnplan/planners/catalog.hpp"
#include "mvnplan/planners/types.hpp"

namespace mvnplan::ompl_adapter {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

// ---- The planners library, behind one function (open_planner) -------------------------------

/// The model a planner runs on, built once by setup().
struct Model {
  geometry::Map map;
  geometry::Robot robot;
  cspace::ModelOptions options;
  std::unique_ptr<const cspace::BuiltModel> built;
  std::unique_ptr<const planners::ModelCache> cache;
};

/// A declared parameter of the planner: OMPL type, range ("lo:hi"), getter and setter on text.
struct Param {
  enum class Type { Bool, Int, Double, Enum };
  std::string name;
  Type type = Type::Double;
  std::string range;
  std::function<std::string()> get;
  std::function<void(const std::string&)> set;  ///< throws std::invalid_argument out of range
};

/// One query's outcome in OMPL's terms.
struct Outcome {
  ob::PlannerStatus::StatusType status = ob::PlannerStatus::UNKNOWN;
  std::string text;  ///< the planner's own status name
  std::string message, limit;
  std::vector<geometry::Pose> poses;
  double time_ms = 0;
};

struct Backend {
  std::vector<Param> params;
  std::function<Outcome(const Model&, const geometry::Pose&, const geometry::Pose&, const planners::StopCondition&)>
      run;
};

/// The shortest text that reads back as the same double.
std::string text_of(double value) {
  std::array<char, 32> buffer{};
  const auto [end, error] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return error == std::errc() ? std::string(buffer.data(), end) : ompl::toString(value);
}

/// A number; std::invalid_argument (OMPL's "invalid value") for anything else.
double number_of(const std::string& name, const std::string& text) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) throw std::invalid_argument(name + " must be a number, got '" + text + "'");
  return value;
}

ob::PlannerStatus::StatusType ompl_status(planners::PlanStatus status) {
  switch (status) {
    case planners::PlanStatus::Solved: return ob::PlannerStatus::EXACT_SOLUTION;
    case planners::PlanStatus::Timeout: return ob::PlannerStatus::TIMEOUT;
    case planners::PlanStatus::StartInvalid: return ob::PlannerStatus::INVALID_START;
    case planners::PlanStatus::GoalInvalid: return ob::PlannerStatus::INVALID_GOAL;
#if OMPL_VERSION_VALUE >= 1006000
    case planners::PlanStatus::NoPath: return ob::PlannerStatus::INFEASIBLE;
#else
    case planners::PlanStatus::NoPath: return ob::PlannerStatus::ABORT;
#endif
    case planners::PlanStatus::Incomplete: return ob::PlannerStatus::ABORT;
  }
  return ob::PlannerStatus::UNKNOWN;
}

// The current value of a catalog parameter (the catalog declares setters only).
double catalog_value(planners::PlannerKind kind, const planners::PlannerSettings& s, const std::string& name) {
  const bool holonomic = kind == planners::PlannerKind::MvnHolonomic;
  const planners::SearchLimits& limits = holonomic ? s.holonomic.limits : s.mvn.limits;
  if (name == "rotation_weight") return s.mvn.rotation_weight;
  if (name == "turn_cost") return s.mvn.turn_cost;
  if (name == "turn_radius") return s.mvn.turn_radius;
  if (name == "jumps") return s.mvn.jumps ? 1 : 0;
  if (name == "smooth") return (holonomic ? s.holonomic.smooth : s.mvn.smooth) ? 1 : 0;
  if (name == "max_expansions") return static_cast<double>(limits.max_expansions);
  if (name == "max_windows_per_code") return static_cast<double>(limits.max_windows_per_code);
  if (name == "max_theta_returns") return static_cast<double>(limits.max_theta_returns);
  if (name == "heuristic_weight") return limits.heuristic_weight;
  if (name == "refine_levels") return s.refine.levels;
  throw std::logic_error("ompl_adapter: no value for parameter " + name);
}

/// The planner of that name with its parameters (planners/catalog.hpp); throws
/// std::invalid_argument for an unknown name.
Backend open_planner(const std::string& name) {
  const std::optional<planners::PlannerKind> found = planners::planner_from_name(name);
  if (!found) throw std::invalid_argument("unknown MVN planner '" + name + "'");
  const planners::PlannerKind kind = *found;
  auto settings = std::make_shared<planners::PlannerSettings>(planners::default_settings(kind));
  Backend b;
  for (const planners::ParamInfo& info : planners::parameters(kind)) {
    Param p;
    p.name = info.name;
    p.range = info.range;
    p.get = [kind, settings, n = info.name] { return text_of(catalog_value(kind, *settings, n)); };
    p.set = [kind, settings, n = info.name](const std::string& text) {
      planners::set_parameter(kind, *settings, n, number_of(n, text));
    };
    b.params.push_back(std::move(p));
  }
  b.run = [kind, settings](const Model& m, const geometry::Pose& start, const geometry::Pose& goal,
                           const planners::StopCondition& stop) {
    planners::PlannerInputs inputs;
    inputs.cache = m.cache.get();
    inputs.map = &m.map;
    inputs.robot = &m.robot;
    inputs.built = m.built.get();
    inputs.model_options = m.options;
    const planners::RefinedPlan plan = planners::run_planner(kind, *settings, inputs, {start.x, start.y, start.theta},
                                                             {goal.x, goal.y, goal.theta}, stop);
    const planners::PlanResult& r = plan.result;
    Outcome out;
    out.status = ompl_status(r.status);
    out.text = planners::to_string(r.status);
    out.message = r.message;
    out.limit = r.stats.limit;
    out.time_ms = r.stats.time_ms;
    if (r.solved()) {
      for (const planners::Pose& p : r.poses) out.poses.push_back({p.x, p.y, p.theta});
    }
    return out;
  };
  return b;
}

// ---- OMPL side ------------------------------------------------------------------------------

geometry::Pose pose_of(const ob::State* s) {
  const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
  return {se2->getX(), se2->getY(), geometry::wrap_angle(se2->getYaw())};
}

// OMPL's SO(2) holds [-pi, pi); CONTRACT headings are in (-pi, pi].
void set_pose(ob::State* s, const geometry::Pose& p) {
  auto* se2 = s->as<ob::SE2StateSpace::StateType>();
  se2->setXY(p.x, p.y);
  const double theta = geometry::wrap_angle(p.theta);
  se2->setYaw(theta >= std::numbers::pi ? -std::numbers::pi : theta);
}

/// Sets `cancel` once the termination condition holds: asks it at once, then every millisecond
/// in a thread of its own until the query is over (destructor).
class Watcher {
 public:
  Watcher(const ob::PlannerTerminationCondition& ptc, std::atomic<bool>& cancel) {
    if (ptc()) {
      cancel.store(true, std::memory_order_relaxed);
      return;
    }
    thread_ = std::thread([this, &ptc, &cancel] {
      std::unique_lock lock(mutex_);
      while (!done_) {
        if (ptc()) {
          cancel.store(true, std::memory_order_relaxed);
          return;
        }
        wake_.wait_for(lock, std::chrono::milliseconds(1));
      }
    });
  }
  ~Watcher() {
    if (!thread_.joinable()) return;
    {
      const std::lock_guard lock(mutex_);
      done_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  Watcher(const Watcher&) = delete;
  Watcher& operator=(const Watcher&) = delete;

 private:
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  std::thread thread_;
};

}  // namespace

struct MvnPlanner::Impl {
  Impl(std::string planner, geometry::Map map, geometry::Robot robot)
      : name(std::move(planner)), model{std::move(map), std::move(robot), {}, nullptr, nullptr} {}
  std::string name;
  Model model;
  Backend backend;
  bool built = false;
  double build_ms = 0;
  SolveRecord record;
  std::shared_ptr<og::PathGeometric> path;  ///< the last solution (its states back getPlannerData)
};

MvnPlanner::MvnPlanner(const ob::SpaceInformationPtr& si, geometry::Map map, geometry::Robot robot,
                       const std::string& planner, const ModelSettings& model)
    : ob::Planner(si, planner), impl_(std::make_unique<Impl>(planner, std::move(map), std::move(robot))) {
  if (si == nullptr || dynamic_cast<const ob::SE2StateSpace*>(si->getStateSpace().get()) == nullptr) {
    throw ompl::Exception(planner, "the state space must be ompl::base::SE2StateSpace");
  }
  if (!(model.sectors >= 1)) throw ompl::Exception(planner, "ModelSettings::sectors must be at least 1");
  if (model.resolution && !(*model.resolution > 0)) {
    throw ompl::Exception(planner, "ModelSettings::resolution must be positive");
  }
  impl_->model.options.sectors = model.sectors;
  impl_->model.options.resolution = model.resolution;
  try {
    impl_->backend = open_planner(planner);
  } catch (const std::invalid_argument& e) {
    throw ompl::Exception(planner, e.what());
  }
  specs_.approximateSolutions = false;
  specs_.optimizingPaths = false;
  specs_.directed = true;
  for (const Param& p : impl_->backend.params) {
    // A value out of range or not a number throws std::invalid_argument, which OMPL's
    // SpecificParam::setValue turns into setParam returning false (with a warning).
    const auto set = p.set;
    switch (p.type) {
      case Param::Type::Bool:
        params_.declareParam<bool>(p.name, [set](bool v) { set(v ? "1" : "0"); },
                                   [p] { return p.get() == "1" || p.get() == "true"; });
        break;
      case Param::Type::Int:
        params_.declareParam<long long>(p.name, [set](long long v) { set(std::to_string(v)); },
                                        [p] { return std::stoll(p.get()); });
        break;
      case Param::Type::Double:
        params_.declareParam<double>(p.name, [set](double v) { set(text_of(v)); },
                                     [p] { return std::stod(p.get()); });
        break;
      case Param::Type::Enum:
        params_.declareParam<std::string>(p.name, [set](const std::string& v) { set(v); }, [p] { return p.get(); });
        break;
    }
    if (!p.range.empty()) params_[p.name].setRangeSuggestion(p.range);
  }
}

MvnPlanner::~MvnPlanner() = default;

void MvnPlanner::setup() {
  ob::Planner::setup();
  if (impl_->built) return;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    Model& m = impl_->model;
    m.built = std::make_unique<const cspace::BuiltModel>(cspace::build_model(m.map, m.robot, m.options));
    m.cache = std::make_unique<const planners::ModelCache>(m.built->model, m.built->frame);
  } catch (const std::exception& e) {
    setup_ = false;
    throw ompl::Exception(impl_->name, std::string("the model cannot be built: ") + e.what());
  }
  impl_->build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  impl_->built = true;
}

ob::PlannerStatus MvnPlanner::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  impl_->record = {};
  impl_->path.reset();
  const ob::ProblemDefinitionPtr& pdef = getProblemDefinition();
  if (pdef->getStartStateCount() == 0) return ob::PlannerStatus::INVALID_START;
  const auto* goal = dynamic_cast<const ob::GoalState*>(pdef->getGoal().get());
  if (goal == nullptr) return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  if (ptc()) return ob::PlannerStatus::TIMEOUT;

  std::atomic<bool> cancel{false};
  planners::StopCondition stop;
  stop.cancel = &cancel;
  Outcome out;
  try {
    const Watcher watcher(ptc, cancel);
    out = impl_->backend.run(impl_->model, pose_of(pdef->getStartState(0)), pose_of(goal->getState()), stop);
  } catch (const std::exception& e) {  // e.g. a state that is no finite pose
    OMPL_ERROR("%s: %s", getName().c_str(), e.what());
    out = {};
    out.status = ob::PlannerStatus::ABORT;
    out.text = "error";
    out.message = e.what();
  }
  SolveRecord& rec = impl_->record;
  rec.status = out.text;
  rec.message = out.message;
  rec.limit = out.limit;
  rec.time_ms = out.time_ms;
  rec.poses = std::move(out.poses);
  if (out.status != ob::PlannerStatus::EXACT_SOLUTION) return {out.status};

  auto path = std::make_shared<og::PathGeometric>(si_);
  ob::State* state = si_->allocState();
  for (const geometry::Pose& p : rec.poses) {
    set_pose(state, p);
    path->append(state);
  }
  si_->freeState(state);
  impl_->path = std::make_shared<og::PathGeometric>(*path);  // Benchmark simplifies the posted one
  pdef->addSolutionPath(path, false, 0.0, getName());
  return {ob::PlannerStatus::EXACT_SOLUTION};
}

void MvnPlanner::clear() {
  ob::Planner::clear();
  impl_->record = {};
  impl_->path.reset();
}

void MvnPlanner::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  if (impl_->path != nullptr) {
    const std::vector<ob::State*>& states = impl_->path->getStates();
    unsigned int previous = 0;
    for (std::size_t i = 0; i < states.size(); ++i) {
      const ob::PlannerDataVertex vertex(states[i]);
      const unsigned int index = i == 0                   ? data.addStartVertex(vertex)
                                 : i + 1 == states.size() ? data.addGoalVertex(vertex)
                                                          : data.addVertex(vertex);
      if (i > 0) data.addEdge(previous, index);
      previous = index;
    }
  }
  data.properties["mvn model build time REAL"] = ompl::toString(impl_->build_ms / 1000.0);
  data.properties["mvn query time REAL"] = ompl::toString(impl_->record.time_ms / 1000.0);
}

const std::string& MvnPlanner::mvnPlannerName() const { return impl_->name; }
const SolveRecord& MvnPlanner::lastSolve() const { return impl_->record; }
double MvnPlanner::modelBuildMs() const { return impl_->build_ms; }

}  // namespace mvnplan::ompl_adapter
