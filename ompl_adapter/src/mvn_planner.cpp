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

#include <algorithm>
#include <atomic>
#include <cmath>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "mvnplan/cspace/from_geometry.hpp"
#include "mvnplan/geometry/sectors.hpp"
#include "mvnplan/planners/params.hpp"
#include "mvnplan/planners/planner.hpp"
#include "mvnplan/planners/types.hpp"

namespace mvnplan::ompl_adapter {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

// ---- The planners library: the MVN planners of the registry (planners/planner.hpp) ----------

/// The MVN planners (catalog.hpp) by name.
const planners::Registry& mvn_planners() {
  static const planners::Registry registry = [] {
    planners::Registry r;
    planners::add_catalog_planners(r);
    return r;
  }();
  return registry;
}

/// The planner of that name with its defaults; ompl::Exception for an unknown name.
std::unique_ptr<planners::Planner> open_planner(const std::string& name) {
  std::unique_ptr<planners::Planner> planner = mvn_planners().make(name);
  if (planner == nullptr) {
    throw ompl::Exception(name, "not an MVN planner (known: " + mvn_planners().names() + ")");
  }
  return planner;
}

ob::PlannerStatus::StatusType ompl_status(planners::PlanStatus status) {
  switch (status) {
    case planners::PlanStatus::Solved: return ob::PlannerStatus::EXACT_SOLUTION;
    case planners::PlanStatus::Approximate: return ob::PlannerStatus::APPROXIMATE_SOLUTION;
    case planners::PlanStatus::Timeout: return ob::PlannerStatus::TIMEOUT;
    case planners::PlanStatus::InvalidStart: return ob::PlannerStatus::INVALID_START;
    case planners::PlanStatus::InvalidGoal: return ob::PlannerStatus::INVALID_GOAL;
#if OMPL_VERSION_VALUE >= 1006000
    case planners::PlanStatus::NoPath: return ob::PlannerStatus::INFEASIBLE;
#else
    case planners::PlanStatus::NoPath: return ob::PlannerStatus::ABORT;
#endif
    case planners::PlanStatus::Incomplete:
    case planners::PlanStatus::InvalidPath:
    case planners::PlanStatus::Error: return ob::PlannerStatus::ABORT;
    case planners::PlanStatus::Crashed: return ob::PlannerStatus::CRASH;
  }
  return ob::PlannerStatus::UNKNOWN;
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

cspace::ModelOptions model_options(const std::string& planner, const ModelSettings& model) {
  if (!(model.sectors >= 1)) throw ompl::Exception(planner, "ModelSettings::sectors must be at least 1");
  if (model.resolution && !(*model.resolution > 0)) {
    throw ompl::Exception(planner, "ModelSettings::resolution must be positive");
  }
  cspace::ModelOptions options;
  options.sectors = model.sectors;
  options.resolution = model.resolution;
  return options;
}

}  // namespace

struct MvnPlanner::Impl {
  Impl(const std::string& name, geometry::Map map, geometry::Robot robot, const ModelSettings& model)
      : workspace(std::move(map), std::move(robot), model_options(name, model)), planner(open_planner(name)) {}
  planners::Workspace workspace;  ///< the map, the robot and the model, built once by setup()
  std::unique_ptr<planners::Planner> planner;
  SolveRecord record;
  std::shared_ptr<og::PathGeometric> path;  ///< the last solution (its states back getPlannerData)
};

MvnPlanner::MvnPlanner(const ob::SpaceInformationPtr& si, geometry::Map map, geometry::Robot robot,
                       const std::string& planner, const ModelSettings& model)
    : ob::Planner(si, planner), impl_(std::make_unique<Impl>(planner, std::move(map), std::move(robot), model)) {
  if (si == nullptr || dynamic_cast<const ob::SE2StateSpace*>(si->getStateSpace().get()) == nullptr) {
    throw ompl::Exception(planner, "the state space must be ompl::base::SE2StateSpace");
  }
  specs_.approximateSolutions = false;
  specs_.optimizingPaths = false;
  specs_.directed = true;
  // The planner's declared parameters as OMPL parameters. A value the planner refuses (out of
  // range) throws std::invalid_argument, which OMPL's SpecificParam::setValue turns into
  // setParam returning false (with a warning).
  planners::ParamSet& declared = impl_->planner->params();
  for (const planners::ParamSet::Param& p : declared.params()) {
    const std::string n = p.name;
    const auto set = [&declared, n](const std::string& v) { declared.set(n, v); };
    const auto get = [&declared, n] { return declared.get(n); };
    std::string range = p.range();
    switch (p.type) {
      case planners::ParamSet::Type::Bool:
        params_.declareParam<bool>(n, [set](bool v) { set(v ? "1" : "0"); }, [get] { return get() == "1"; });
        break;
      case planners::ParamSet::Type::Int:
        params_.declareParam<long long>(n, [set](long long v) { set(std::to_string(v)); },
                                        [get] { return std::llround(std::stod(get())); });
        break;
      case planners::ParamSet::Type::Double:
        params_.declareParam<double>(n, [set](double v) { set(planners::ParamSet::number_text(v)); },
                                     [get] { return std::stod(get()); });
        break;
      case planners::ParamSet::Type::Enum:  // OMPL writes choices as "a,b,c"
        std::replace(range.begin(), range.end(), '|', ',');
        [[fallthrough]];
      case planners::ParamSet::Type::Text:
        params_.declareParam<std::string>(n, [set](const std::string& v) { set(v); }, get);
        break;
    }
    if (p.type != planners::ParamSet::Type::Text) params_[n].setRangeSuggestion(range);
  }
}

MvnPlanner::~MvnPlanner() = default;

void MvnPlanner::setup() {
  ob::Planner::setup();
  if (impl_->workspace.model_built()) return;
  try {
    (void)impl_->workspace.cache();  // the model and its cache
  } catch (const std::exception& e) {
    setup_ = false;
    throw ompl::Exception(getName(), std::string("the model cannot be built: ") + e.what());
  }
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
  planners::Query query;
  const geometry::Pose start = pose_of(pdef->getStartState(0)), target = pose_of(goal->getState());
  query.start = {start.x, start.y, start.theta};
  query.goal = {target.x, target.y, target.theta};
  planners::Result result;
  try {
    const Watcher watcher(ptc, cancel);
    result = impl_->planner->solve(impl_->workspace, query, stop);
  } catch (const std::exception& e) {  // misuse, e.g. a state that is no finite pose
    OMPL_ERROR("%s: %s", getName().c_str(), e.what());
    result = {};
    result.status = planners::PlanStatus::Error;
    result.detail = e.what();
  }
  SolveRecord& rec = impl_->record;
  rec.status = planners::to_string(result.status);
  rec.message = result.detail;
  rec.limit = result.plan_stats.limit;
  rec.time_ms = result.time_total_s * 1000;
  const ob::PlannerStatus::StatusType status = ompl_status(result.status);
  if (status != ob::PlannerStatus::EXACT_SOLUTION || !result.contract_path) return {status};
  for (const planners::Pose& p : result.poses) rec.poses.push_back({p.x, p.y, p.theta});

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
  data.properties["mvn model build time REAL"] = ompl::toString(impl_->workspace.model_ms() / 1000.0);
  data.properties["mvn query time REAL"] = ompl::toString(impl_->record.time_ms / 1000.0);
}

const SolveRecord& MvnPlanner::lastSolve() const { return impl_->record; }
double MvnPlanner::modelBuildMs() const { return impl_->workspace.model_ms(); }

}  // namespace mvnplan::ompl_adapter
