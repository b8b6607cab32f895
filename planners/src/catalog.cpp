// The planner catalog: planners/catalog.hpp.
#include "mvnplan/planners/catalog.hpp"

#include <stdexcept>

namespace mvnplan::planners {

const std::vector<PlannerKind>& all_planners() {
  static const std::vector<PlannerKind> kinds{PlannerKind::Mvn,           PlannerKind::MvnRefine,
                                              PlannerKind::TurnPoints,    PlannerKind::TurnPointsMvn,
                                              PlannerKind::TurnPointsMvnRefine, PlannerKind::MvnHolonomic};
  return kinds;
}

const char* planner_summary(PlannerKind kind) {
  switch (kind) {
    case PlannerKind::Mvn:
      return "paper 7.2-7.4 only: the window search over CONFIG codes, image codes in the multivalue tree";
    case PlannerKind::MvnRefine:
      return "mvn, then finer window models near tight spots when it finds nothing (proves no path)";
    case PlannerKind::TurnPoints:
      return "the turn-point layer alone: straight drives between full-rotation points (not complete)";
    case PlannerKind::TurnPointsMvn:
      return "the turn-point layer, then the window search with jumps (an acceleration of mvn)";
    case PlannerKind::TurnPointsMvnRefine:
      return "turn-points+mvn, then the refinement near tight spots (the command line's default)";
    case PlannerKind::MvnHolonomic:
      return "paper 7.1: A* over CONFIG codes, a turn at every crossing";
  }
  return "?";
}

bool refines(PlannerKind kind) {
  return kind == PlannerKind::MvnRefine || kind == PlannerKind::TurnPointsMvnRefine;
}

PlannerSettings default_settings(PlannerKind kind) {
  PlannerSettings s;
  switch (kind) {
    case PlannerKind::Mvn:
    case PlannerKind::MvnRefine:
    case PlannerKind::MvnHolonomic: break;  // the paper's options (MvnOptions, HolonomicOptions defaults)
    case PlannerKind::TurnPoints:
      s.mvn = MvnOptions::with_turn_points();
      s.mvn.windows = false;
      s.mvn.jumps = false;
      s.mvn.component_split = false;
      break;
    case PlannerKind::TurnPointsMvn:
    case PlannerKind::TurnPointsMvnRefine: s.mvn = MvnOptions::with_turn_points(); break;
  }
  if (!refines(kind)) s.refine.levels = 0;
  return s;
}

std::vector<ParamInfo> parameters(PlannerKind kind) {
  std::vector<ParamInfo> out;
  const bool holonomic = kind == PlannerKind::MvnHolonomic;
  const bool turns = kind == PlannerKind::TurnPoints || kind == PlannerKind::TurnPointsMvn ||
                     kind == PlannerKind::TurnPointsMvnRefine;
  const bool windows = kind != PlannerKind::TurnPoints;
  if (!holonomic) {
    out.push_back({"rotation_weight", "0:1e6", "cost of turning, cells of length per radian"});
    out.push_back({"turn_cost", "0:1e6", "cost of one turn, cells of length"});
  }
  if (turns) out.push_back({"turn_radius", "1:1e6", "turn-point layer and jumps: longest edge, cells"});
  if (turns && windows) out.push_back({"jumps", "0:1", "1: straight drives between turn points in the window search too"});
  out.push_back({"smooth", "0:1", "1: straighten the path found (checked), 0: the raw drawing"});
  if (windows) {
    out.push_back({"max_expansions", "1:1e12", "search nodes expanded before giving up (incomplete)"});
    out.push_back({"max_windows_per_code", "1:1e9", "windows kept per CONFIG code (dropped ones are counted)"});
    out.push_back({"max_theta_returns", "0:64", "returns to a code in one run of turns on the spot (cut ones are counted)"});
  }
  out.push_back({"heuristic_weight", "1:100", "A* ranks nodes by g + heuristic_weight * h (weighted A* above 1)"});
  if (refines(kind)) out.push_back({"refine_levels", "1:4", "finest refinement level near tight spots"});
  return out;
}

bool set_parameter(PlannerKind kind, PlannerSettings& settings, std::string_view name, double value) {
  bool declared = false;
  for (const ParamInfo& p : parameters(kind)) declared = declared || p.name == name;
  if (!declared) return false;
  if (name == "refine_levels") {
    if (!(value >= 1 && value <= 4) || value != static_cast<double>(static_cast<int>(value))) {
      throw std::invalid_argument("planners: refine_levels must be an integer in 1:4");
    }
    settings.refine.levels = static_cast<int>(value);
    return true;
  }
  return kind == PlannerKind::MvnHolonomic ? set_parameter(settings.holonomic, name, value)
                                           : set_parameter(settings.mvn, name, value);
}

RefinedPlan run_planner(PlannerKind kind, const PlannerSettings& settings, const PlannerInputs& inputs,
                        const Pose& start, const Pose& goal, const StopCondition& stop) {
  if (inputs.cache == nullptr) throw std::invalid_argument("planners: run_planner needs a model cache");
  RefinedPlan out;
  if (kind == PlannerKind::MvnHolonomic) {
    HolonomicOptions options = settings.holonomic;
    options.limits.stop = stop;
    out.result = plan_holonomic(*inputs.cache, start, goal, options);
  } else {
    MvnOptions options = settings.mvn;
    options.limits.stop = stop;
    if (refines(kind) && settings.refine.levels > 0) {
      if (inputs.map == nullptr || inputs.robot == nullptr || inputs.built == nullptr) {
        throw std::invalid_argument(std::string("planners: ") + planner_name(kind) + " needs the map, the robot and the model");
      }
      out = plan_refined(*inputs.map, *inputs.robot, *inputs.built, inputs.model_options, *inputs.cache, start, goal,
                         options, settings.refine);
    } else {
      out.result = plan_mvn(*inputs.cache, start, goal, options);
    }
  }
  out.result.stats.planner = planner_name(kind);
  return out;
}

}  // namespace mvnplan::planners
