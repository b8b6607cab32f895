// The baselines as planners of the registry (registry.hpp).
#include "mvnplan/baselines/registry.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "mvnplan/baselines/lower_bound.hpp"

namespace mvnplan::baselines {
namespace {

using planners::PlanStatus;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

class OmplPlanner final : public planners::Planner {
 public:
  OmplPlanner() : Planner("ompl") {
    planners::ParamSet& ps = params();
    ps.add_enum("space", "the state space", space_names(), [this] { return options_.space; },
                [this](const std::string& v) { options_.space = v; });
    ps.add_enum("algorithm", "OMPL's planner", planner_names(), [this] { return options_.planner; },
                [this](const std::string& v) { options_.planner = v; });
    ps.add_double("turning_radius", "m; reeds_shepp and dubins", 1e-6, 1e6, [this] { return options_.turning_radius; },
                  [this](double v) { options_.turning_radius = v; });
    ps.add_double("rotation_weight", "m per rad; turn_in_place's cost of turning", 1e-9, 1e6,
                  [this] { return options_.rotation_weight; }, [this](double v) { options_.rotation_weight = v; });
    ps.add_enum("motion_check", "swept (sound) or discrete (OMPL's usual states along the curve)", {"swept", "discrete"},
                [this] { return options_.motion_check; }, [this](const std::string& v) { options_.motion_check = v; });
    ps.add_double("motion_resolution", "m; the discrete motion check's resolution", 1e-6, 10,
                  [this] { return options_.motion_resolution; }, [this](double v) { options_.motion_resolution = v; });
    ps.add_bool("simplify", "OMPL's path simplifier afterwards", [this] { return options_.simplify; },
                [this](bool v) { options_.simplify = v; });
    ps.add_double("simplify_time_s", "the simplifier's time budget (s)", 0, 3600, [this] { return options_.simplify_time_s; },
                  [this](double v) { options_.simplify_time_s = v; });
    ps.add_double("post_check_step", "m; largest step of the swept check and the exact post-check", 1e-6, 10,
                  [this] { return options_.post_check_step; }, [this](double v) { options_.post_check_step = v; });
    ps.add_passthrough("any parameter of the chosen OMPL algorithm (range, goal_bias, ...; OMPL checks it)",
                       [this](const std::string& name, const std::string& value) { options_.params[name] = value; });
  }
  [[nodiscard]] planners::PlannerTraits traits() const override {
    return {.isolate = true, .deterministic = false, .reference = false, .uses_model = false};
  }
  /// The options as a whole (throws InputError: an unknown space or algorithm, a value out of range).
  void check_settings() const override { check_options(options_); }
  [[nodiscard]] planners::Result solve(planners::Workspace& ws, const planners::Query& q,
                                       const planners::StopCondition& stop) const override {
    BaselineOptions o = options_;
    // The query's deadline, or OMPL's planning time of BaselineOptions (1 s) when it has none.
    const double left = stop.seconds_left();
    o.time_limit_s = std::isfinite(left) ? std::max(left, 1e-3) : options_.time_limit_s;
    o.seed = q.seed;
    const BaselineResult r = plan_ompl(world_of(ws), q.start, q.goal, o);
    planners::Result out;
    out.detail = r.detail.empty() ? r.check_problem : r.detail;
    if (r.status == "solved" || r.status == "approximate") {
      out.status = r.success() ? PlanStatus::Solved : (r.exact ? PlanStatus::InvalidPath : PlanStatus::Approximate);
      if (r.exact && !r.valid_exact) out.detail = r.check_problem;
    } else if (r.status == "no_solution") {
      out.status = PlanStatus::NoPath;
    } else {
      out.status = planners::plan_status_from_string(r.status).value_or(PlanStatus::Error);
    }
    out.ompl_status = static_cast<int>(r.ompl_status);
    out.contract_path = r.space == "turn_in_place";
    out.valid_exact_claimed = r.valid_exact;
    out.poses = r.poses;
    out.time_first_s = r.time_to_first_s;
    out.time_total_s = r.time_setup_s + r.time_total_s + r.time_simplify_s;
    out.progress = r.progress;
    out.cost = r.cost;
    if (r.solved) {
      // Time of the final solution: when the planner last improved (its timeline), plus the
      // simplification that produced the returned path.
      out.time_final_s = (r.progress.empty() ? r.time_total_s : r.progress.back().first) + r.time_simplify_s;
      if (!r.progress.empty()) {
        // The timeline ends with the returned path's cost; the first time that cost was reached.
        const double last = r.progress.back().second;
        for (const auto& [t, c] : r.progress) {
          if (c <= last) {
            out.time_final_s = t + r.time_simplify_s;
            break;
          }
        }
      }
    }
    if (!out.contract_path && r.solved) {
      out.length_m = r.length_m;
      out.cusps = r.cusps;
      out.rotations = r.rotations;
      out.turned_rad = r.turned_rad;
    }
    out.stats = {{"planner", "ompl"}, {"space", r.space}, {"algorithm", r.planner}, {"status", r.status},
                 {"time_s", out.time_total_s}};
    return out;
  }

 private:
  BaselineOptions options_;
};

class LowerBoundPlanner final : public planners::Planner {
 public:
  LowerBoundPlanner() : Planner("grid-lower-bound") {}
  [[nodiscard]] planners::PlannerTraits traits() const override {
    return {.isolate = false, .deterministic = true, .reference = true, .uses_model = false};
  }
  [[nodiscard]] planners::Result solve(planners::Workspace& ws, const planners::Query& q,
                                       const planners::StopCondition&) const override {
    planners::Result out;
    const auto t0 = std::chrono::steady_clock::now();
    const auto lb = grid_lower_bound_detail(world_of(ws).grid(), {q.start.x, q.start.y}, {q.goal.x, q.goal.y});
    out.time_total_s = seconds_since(t0);
    out.status = lb.reachable ? PlanStatus::Solved : PlanStatus::NoPath;
    if (lb.reachable) {
      out.time_first_s = out.time_final_s = out.time_total_s;
      out.length_m = lb.bound;
      out.cost = lb.bound;
      out.cusps = 0;
      out.rotations = 0;
      out.turned_rad = 0;
    }
    out.contract_path = false;
    out.detail = std::to_string(lb.expanded) + " expansions";
    out.stats = {{"planner", "grid-lower-bound"}, {"bound_m", lb.bound}, {"expanded", lb.expanded}};
    return out;
  }
};

}  // namespace

const BaselineWorld& world_of(planners::Workspace& ws) {
  return ws.attached<BaselineWorld>([&ws] {
    CheckerOptions options;
    options.resolution = ws.model_options().resolution;
    return std::make_unique<BaselineWorld>(ws.map(), ws.robot(), options);
  });
}

void add_planners(planners::Registry& registry) {
  registry.add({"ompl", "an OMPL baseline: space (reeds_shepp, dubins, turn_in_place), algorithm (RRTConnect, ...), params",
                [] { return std::make_unique<OmplPlanner>(); }});
  registry.add({"grid-lower-bound", "8-connected grid A* of a point: a length no path can beat",
                [] { return std::make_unique<LowerBoundPlanner>(); }});
}

}  // namespace mvnplan::baselines
