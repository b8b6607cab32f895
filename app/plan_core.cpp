// The plan verb without its outputs (core.hpp): the model, the planner with its parameters,
// the path file's contents. `mvnplan plan` (cmd_plan.cpp, plan_robust.cpp) writes and draws
// what this returns; the Python module returns it.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "core.hpp"
#include "mvnplan/planners/catalog.hpp"
#include "mvnplan/registry/registry.hpp"
#include "mvnplan/robust/registry.hpp"

namespace mvnplan::app {
namespace {


geometry::InputError not_free(const char* flag, const geometry::Pose& p) {
  return geometry::InputError("command line", flag,
                              "(" + std::to_string(p.x) + ", " + std::to_string(p.y) + ", " + std::to_string(p.theta) +
                                  ") is not inside the free configuration model (the robot there would touch an "
                                  "obstacle or leave the map, at this resolution and sector count)");
}

// The model of the query: the given one, or built from the options (timed as stats.model_ms).
cspace::ModelOptions use_model(PlanRun& run, const PlanOptions& o, const geometry::Map& map,
                               const geometry::Robot& robot, const GivenModel* given) {
  if (given) {
    run.built = given->built;
    run.model_ms = given->model_ms;
    return given->options;
  }
  const cspace::ModelOptions options = model_options(o.common);
  const auto t0 = std::chrono::steady_clock::now();
  run.built = std::make_shared<const cspace::BuiltModel>(cspace::build_model(map, robot, options));
  run.model_ms = ms_since(t0);
  return options;
}

bool robust_planner(const planners::Planner& p) { return p.params().has("probability") && p.params().has("sigma_d"); }

// The plan verb's flags as the planner's parameters: --refine (refine_levels), --shortcut,
// --probability and the noise flags (the robust planners), then every --param.
void set_parameters(planners::Planner& planner, const PlanOptions& o, const geometry::Robot& robot) {
  planners::ParamSet& ps = planner.params();
  const auto set = [&](const std::string& name, const std::string& value, const std::string& flag) {
    bool known = false;
    try {
      known = ps.set(name, value);
    } catch (const std::invalid_argument& e) {
      throw geometry::InputError("command line", flag, e.what());
    }
    return known;
  };
  if (o.refine_levels) {
    if (!ps.has("refine_levels")) {
      throw geometry::InputError("command line", "--refine",
                                 "applies to the refining planners (mvn+refine, turn-points+mvn+refine), not " + o.planner);
    }
    if (*o.refine_levels < 1 || *o.refine_levels > 4) {
      throw geometry::InputError("command line", "--refine",
                                 "must be a level in 1:4, got " + std::to_string(*o.refine_levels) +
                                     " (the planner without +refine does not refine)");
    }
    (void)set("refine_levels", std::to_string(*o.refine_levels), "--refine");
  }
  if (o.shortcut && ps.has("shortcut")) (void)set("shortcut", "1", "--shortcut");
  if (robust_planner(planner)) {
    (void)set("probability", shortest(o.probability), "--probability");
    // The noise model the robot's file gives, with the command line's overrides.
    geometry::Odometry odo = robot.odometry();
    apply_noise_flags(o.noise, odo);
    if (o.noise.sigma_d) (void)set("sigma_d", shortest(odo.sigma_d), "--sigma-d");
    if (o.noise.sigma_drift) (void)set("sigma_drift", shortest(odo.sigma_drift), "--sigma-drift");
    if (o.noise.sigma_rot) (void)set("sigma_rot", shortest(odo.sigma_rot), "--sigma-rot");
    if (o.noise.initial_sigma) {
      (void)set("initial_sigma",
                shortest(odo.initial_sigma[0]) + "," + shortest(odo.initial_sigma[1]) + "," + shortest(odo.initial_sigma[2]),
                "--initial-sigma");
    }
  }
  for (const auto& [name, value] : o.params) {
    if (!set(name, value, "--param " + name)) {
      throw geometry::InputError("command line", "--param", "unknown parameter '" + name + "' of " + o.planner);
    }
  }
  try {
    planner.check_settings();
  } catch (const geometry::InputError& e) {
    throw geometry::InputError("command line", "--param " + e.place(), e.problem());
  } catch (const std::invalid_argument& e) {
    throw geometry::InputError("command line", "--param", e.what());
  }
}

}  // namespace

std::string known_planners() { return planner_registry().names(); }

PlanRun plan_query(const PlanOptions& o, const geometry::Map& map, const geometry::Robot& robot,
                   const geometry::Pose& start, const geometry::Pose& goal, const GivenModel* given) {
  std::unique_ptr<planners::Planner> planner = planner_registry().make(o.planner);
  if (!planner) {
    throw geometry::InputError("command line", "--planner",
                               "unknown planner '" + o.planner + "' (known: " + known_planners() + ")");
  }
  set_parameters(*planner, o, robot);
  PlanRun run;
  const cspace::ModelOptions options_built = use_model(run, o, map, robot, given);
  planners::Workspace workspace(map, robot, options_built);
  workspace.use_model(run.built, given ? given->cache : nullptr, run.model_ms);
  planner->prepare(workspace);  // once per workspace, outside the query's time (its model time)
  const planners::StopCondition stop = planners::StopCondition::after_seconds(o.time_limit_s);  // the query's
  planners::Result r = planner->solve(workspace, {.start = start, .goal = goal}, stop);
  run.model_ms = std::max(run.model_ms, r.model_ms);  // with what the planner made with the model
  if (r.status == planners::PlanStatus::InvalidStart) throw not_free("--start", start);
  if (r.status == planners::PlanStatus::InvalidGoal) throw not_free("--goal", goal);
  if (!r.contract_path) {
    throw geometry::InputError("command line", "--planner",
                               o.planner + " gives no CONTRACT path (curves or a bound): compare it with `mvnplan bench`");
  }
  const bool solved = r.solved();
  PathDoc& doc = run.doc;
  doc.status = solved ? "solved" : "no_path";
  if (solved) {
    doc.poses = r.poses;
    doc.relocalize = r.relocalize;
    if (r.claimed_probability && r.robust) doc.uncertainty = Uncertainty{*r.claimed_probability, r.robust->odometry};
  }
  doc.stats = std::move(r.stats);
  auto& st = doc.stats;
  run.reason = solved ? std::string() : r.detail;
  if (!solved && !st.contains("reason")) {
    st["reason"] = run.reason;
    if (o.time_limit_s > 0) st["time_limit_s"] = o.time_limit_s;
  }
  run.solved = solved;
  run.poses = doc.poses;
  run.stats = r.plan_stats;
  if (run.stats.planner.empty()) {  // a planner outside section 7 (OMPL): measured here
    run.stats.planner = o.planner;
    run.stats.time_ms = r.time_total_s * 1000;
    if (solved) planners::measure_path(run.poses, run.stats);
  }
  if (r.robust) run.odometry = r.robust->odometry;
  if (const auto* refined = std::any_cast<planners::RefinedPlan>(&r.extra)) {
    run.windows = refined->windows;
    if (!solved) run.spots = refined->spots;
  }
  if (auto* robust = std::any_cast<robust::RobustResult>(&r.extra)) {
    run.poses = robust->poses;
    run.robust = std::move(*robust);
  }
  return run;
}

}  // namespace mvnplan::app
