// The planner catalog: planners/catalog.hpp.
#include "mvnplan/planners/catalog.hpp"

#include <chrono>
#include <limits>
#include <stdexcept>

#include "mvnplan/core/lookup.hpp"
#include "mvnplan/planners/planner.hpp"
#include "mvnplan/validation/exact.hpp"
#include "mvnplan/validation/pull.hpp"

namespace mvnplan::planners {

const std::vector<PlannerKind>& all_planners() {
  static const std::vector<PlannerKind> kinds{PlannerKind::Mvn,           PlannerKind::MvnRefine,
                                              PlannerKind::TurnPoints,    PlannerKind::TurnPointsMvn,
                                              PlannerKind::TurnPointsMvnRefine, PlannerKind::MvnHolonomic};
  return kinds;
}

const char* planner_summary(PlannerKind kind) {
  static constexpr std::pair<PlannerKind, const char*> kSummaries[] = {
      {PlannerKind::Mvn, "paper 7.2-7.4 only: the window search over CONFIG codes, image codes in the multivalue tree"},
      {PlannerKind::MvnRefine, "mvn, then finer window models near tight spots when it finds nothing (proves no path)"},
      {PlannerKind::TurnPoints, "the turn-point layer alone: straight drives between full-rotation points (not complete)"},
      {PlannerKind::TurnPointsMvn, "the turn-point layer, then the window search with jumps (an acceleration of mvn)"},
      {PlannerKind::TurnPointsMvnRefine, "turn-points+mvn, then the refinement near tight spots (the command line's default)"},
      {PlannerKind::MvnHolonomic, "paper 7.1: A* over CONFIG codes, a turn at every crossing"},
  };
  return word_of(kSummaries, kind);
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

namespace {

// Which of the options a planner of the catalog has as parameters.
struct Scope {
  bool holonomic = false, turns = false, windows = true, refines = false;
};
Scope scope_of(PlannerKind kind) {
  return {.holonomic = kind == PlannerKind::MvnHolonomic,
          .turns = kind == PlannerKind::TurnPoints || kind == PlannerKind::TurnPointsMvn ||
                   kind == PlannerKind::TurnPointsMvnRefine,
          .windows = kind != PlannerKind::TurnPoints,
          .refines = refines(kind)};
}

void declare_catalog(ParamSet& ps, PlannerKind kind, PlannerSettings& s) {
  const Scope scope = scope_of(kind);
  if (scope.holonomic) {
    declare_parameters(ps, s.holonomic);
  } else {
    declare_parameters(ps, s.mvn, {.turns = scope.turns, .windows = scope.windows, .switches = false});
  }
  if (scope.refines) {
    ps.add_int("refine_levels", "finest refinement level near tight spots", 1, 4,
               [&s] { return static_cast<double>(s.refine.levels); },
               [&s](double v) { s.refine.levels = static_cast<int>(v); });
    ps.add_bool("prepare",
                "1: the guide model and window models at the tight spots joining the base model's components made "
                "with the model, for every query (an acceleration; docs/narrow_passages.md)",
                [&s] { return s.refine.prepare; }, [&s](bool v) { s.refine.prepare = v; });
  }
}

std::vector<ParamInfo> infos(const ParamSet& ps) {
  std::vector<ParamInfo> out;
  for (const auto& p : ps.params()) out.push_back({p.name, p.range(), p.help});
  return out;
}

}  // namespace

std::vector<ParamInfo> parameters(PlannerKind kind) {
  PlannerSettings s = default_settings(kind);
  ParamSet ps;
  declare_catalog(ps, kind, s);
  return infos(ps);
}

bool set_parameter(PlannerKind kind, PlannerSettings& settings, std::string_view name, double value) {
  ParamSet ps;
  declare_catalog(ps, kind, settings);
  return ps.set(name, value);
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
    if (inputs.robot != nullptr) options.robot_diameter_m = inputs.robot->diameter();
    if (refines(kind) && settings.refine.levels > 0) {
      if (inputs.map == nullptr || inputs.robot == nullptr || inputs.built == nullptr) {
        throw std::invalid_argument(std::string("planners: ") + planner_name(kind) + " needs the map, the robot and the model");
      }
      out = plan_refined(*inputs.map, *inputs.robot, *inputs.built, inputs.model_options, *inputs.cache, start, goal,
                         options, settings.refine, settings.refine.prepare ? inputs.prepared : nullptr);
    } else {
      out.result = plan_mvn(*inputs.cache, start, goal, options);
    }
  }
  out.result.stats.planner = planner_name(kind);
  return out;
}

namespace {

// The path file's `stats` of a catalog planner's run (CONTRACT "stats"; docs/formats.md).
nlohmann::ordered_json stats_json(const RefinedPlan& refined, const PlanResult& result, const cspace::BuiltModel& built,
                                  double model_ms, bool shortcut, double shortcut_ms) {
  nlohmann::ordered_json st;
  st["planner"] = result.stats.planner;
  st["outcome"] = to_string(result.status);  // solved, no_path (proven), incomplete, timeout
  st["time_ms"] = result.stats.time_ms;
  st["model_ms"] = model_ms;
  nlohmann::ordered_json stages;
  for (const auto& stage : result.stats.stages) stages[stage.stage] = stage.ms;
  if (shortcut) stages["shortcut"] = shortcut_ms;
  st["stages_ms"] = stages;
  st["expanded"] = result.stats.expanded;
  st["generated"] = result.stats.generated;
  st["codes"] = built.model.codes.size();
  st["codes_visited"] = result.stats.codes_visited;
  st["image_codes"] = result.stats.image_codes;
  if (result.stats.field_guide_steps > 0) st["field_guide_steps"] = result.stats.field_guide_steps;
  if (result.stats.field_guide_radius > 0) st["field_guide_radius_cells"] = result.stats.field_guide_radius;
  st["rotations"] = result.stats.rotations;
  st["rotation_rad"] = result.stats.rotation_rad;
  st["length_m"] = result.stats.length_m;
  st["drives"] = result.stats.drives;
  st["grid"] = {{"side", built.grid.side()}, {"resolution", built.grid.resolution}};
  st["sectors"] = built.frame.sectors;
  st["shortcut"] = shortcut;
  if (!result.stats.method.empty()) st["method"] = result.stats.method;
  st["limits"] = {{"capped_windows", result.stats.capped},
                  {"theta_cut", result.stats.theta_cut},
                  {"expansions_cut", result.stats.expansions_cut}};
  if (!result.stats.limit.empty()) st["limit"] = result.stats.limit;
  if (!refined.windows.empty() || refined.windows_tried > 0) {
    nlohmann::ordered_json windows = nlohmann::ordered_json::array();
    for (const auto& w : refined.windows) {
      windows.push_back({{"bounds", {w.bounds.xmin, w.bounds.ymin, w.bounds.xmax, w.bounds.ymax}},
                         {"resolution", w.resolution},
                         {"sectors", w.sectors},
                         {"codes", w.codes},
                         {"build_ms", w.build_ms},
                         {"prepared", w.prepared},
                         {"entry", {w.entry.x, w.entry.y, w.entry.theta}},
                         {"exit", {w.exit.x, w.exit.y, w.exit.theta}}});
    }
    st["refinement"] = {{"windows", windows},
                        {"windows_built", refined.windows_tried},
                        {"links", refined.links},
                        {"prepared_links", refined.links_used},
                        {"guides", refined.guides}};
    if (!refined.spots.empty()) {
      nlohmann::ordered_json spots = nlohmann::ordered_json::array();
      for (const auto& p : refined.spots) spots.push_back({p.x, p.y});
      st["refinement"]["blocked_at"] = spots;
    }
    if (!refined.message.empty()) st["refinement"]["message"] = refined.message;
  }
  if (!result.message.empty()) st["message"] = result.message;
  return st;
}

/// A planner of the catalog with its defaults and its declared parameters.
class CatalogPlanner final : public Planner {
 public:
  explicit CatalogPlanner(PlannerKind kind) : Planner(planner_name(kind)), kind_(kind), settings_(default_settings(kind)) {
    declare_catalog(params(), kind_, settings_);
    params().add_bool("shortcut", "1: replace runs of motions by rotate-drive-rotate where the model allows (after the planner)",
                      [this] { return shortcut_; }, [this](bool v) { shortcut_ = v; });
    params().add_bool("exact_pull",
                      "1: then pull the path taut under the exact checks (an extension for length: stations moved "
                      "where the exact sweep allows, no turn added; the path may leave the model, it stays exactly free)",
                      [this] { return exact_pull_; }, [this](bool v) { exact_pull_ = v; });
    params().add_bool("pull_cuts",
                      "1: the exact pulling (exact_pull, implied) also cuts corners (an extension of it: a turn split "
                      "in two on its drives where that shortens the path by 0.1 m or more, within the turns the "
                      "planner's path had and pull_cut_turns more)",
                      [this] { return pull_cuts_; }, [this](bool v) { pull_cuts_ = v; });
    params().add_bool("pull_pivots",
                      "1: the exact pulling (exact_pull) also turns a drive between two interior stations about "
                      "its middle (both stations moved together); 0: single stations only",
                      [this] { return pull_pivots_; }, [this](bool v) { pull_pivots_ = v; });
    params().add_int("pull_cut_turns",
                     "pull_cuts: how many turns the cuts may add beyond those the planner's path had (0: none; each "
                     "such cut is tried on a copy pulled again and kept when that is 0.1 m shorter)", 0, 64,
                     [this] { return static_cast<double>(pull_cut_turns_); },
                     [this](double v) { pull_cut_turns_ = static_cast<int>(v); });
  }
  [[nodiscard]] PlannerTraits traits() const override {
    return {.isolate = false, .deterministic = true, .reference = false, .uses_model = true};
  }
  void prepare(Workspace& workspace) const override {
    (void)workspace.model();
    (void)prepared_of(workspace);
    (void)world_of(workspace);
  }
  [[nodiscard]] Result solve(Workspace& workspace, const Query& query, const StopCondition& stop) const override {
    const cspace::BuiltModel& built = workspace.model();
    const ModelCache& cache = workspace.cache();
    const PreparedRefinement* prepared = prepared_of(workspace);
    const validation::WorkspaceWorld* world = world_of(workspace);
    const double model_ms = workspace.model_ms() + (prepared != nullptr ? prepared->prepare_ms : 0.0) +
                            (world != nullptr ? world->build_ms : 0.0);
    const auto t0 = std::chrono::steady_clock::now();
    RefinedPlan refined = run_planner(kind_, settings_,
                                      {.cache = &cache, .map = &workspace.map(), .robot = &workspace.robot(),
                                       .built = &built, .model_options = workspace.model_options(), .prepared = prepared},
                                      query.start, query.goal, stop);
    PlanResult& result = refined.result;
    double shortcut_ms = 0;
    if (result.solved() && shortcut_) {
      const auto t1 = std::chrono::steady_clock::now();
      result.poses = shortcut_path(built.model, built.frame, result.poses);
      shortcut_ms = ms_since(t1);
      measure_path(result.poses, result.stats);
    }
    validation::PullStats pull;
    double pull_ms = 0;
    if (result.solved() && world != nullptr) {
      const auto t2 = std::chrono::steady_clock::now();
      result.poses = validation::pull_taut(*world->world, result.poses, &pull, [&stop] { return stop.reached(); },
                                           {.pivots = pull_pivots_, .cut_corners = pull_cuts_, .cut_added_turns = static_cast<std::size_t>(pull_cut_turns_)});
      pull_ms = ms_since(t2);
      measure_path(result.poses, result.stats);
    }
    Result out;
    out.time_total_s = ms_since(t0) / 1000;
    out.status = result.status;
    out.model_ms = model_ms;
    out.stats = stats_json(refined, result, built, model_ms, shortcut_, shortcut_ms);
    if (world != nullptr) {
      out.stats["exact_pull"] = {{"moves", pull.moves},
                                 {"checks", pull.checks},
                                 {"time_ms", pull_ms},
                                 {"length_before_m", pull.length_before_m},
                                 {"length_after_m", pull.length_after_m},
                                 {"turns_before", pull.turns_before},
                                 {"turns_after", pull.turns_after},
                                 {"pivots", pull.pivots},
                                 {"cuts", pull.cuts},
                                 {"stopped", pull.stopped}};
    }
    if (prepared != nullptr) {
      nlohmann::ordered_json p = {{"prepare_ms", prepared->prepare_ms},
                                  {"guide_ms", prepared->guide_ms},
                                  {"components", prepared->components},
                                  {"guides", prepared->guides},
                                  {"windows", prepared->windows.size()}};
      if (!prepared->message.empty()) p["message"] = prepared->message;
      out.stats["refinement_prepared"] = p;
    }
    out.poses = result.poses;
    // The reason a person reads: the refinement's when it ran, else the search's.
    out.detail = !refined.message.empty() ? refined.message
                 : !result.message.empty() ? result.message
                 : result.solved()         ? result.stats.method
                                           : std::string("no path");
    if (result.solved()) {
      out.time_first_s = out.time_final_s = out.time_total_s;
      out.cost = result.stats.length_m;
      out.progress.emplace_back(out.time_total_s, result.stats.length_m);
    }
    out.plan_stats = result.stats;
    out.extra = std::move(refined);
    return out;
  }

 private:
  // The prepared refinement: made once per workspace, with the model (its time is added to the
  // model's), by the first refining planner that runs on it; null when this planner uses none.
  const PreparedRefinement* prepared_of(Workspace& workspace) const {
    if (!refines(kind_) || settings_.refine.levels <= 0 || !settings_.refine.prepare) return nullptr;
    return &workspace.attached<PreparedRefinement>([&] {
      return std::make_unique<PreparedRefinement>(prepare_refinement(workspace.map(), workspace.robot(), workspace.model(),
                                                                     workspace.model_options(), workspace.cache(),
                                                                     settings_.mvn, settings_.refine));
    });
  }
  // The workspace's exact checker, for the pulling; null without exact_pull (or pull_cuts).
  const validation::WorkspaceWorld* world_of(Workspace& workspace) const {
    return exact_pull_ || pull_cuts_ ? &validation::workspace_world(workspace) : nullptr;
  }

  PlannerKind kind_;
  PlannerSettings settings_;
  bool shortcut_ = false;
  bool exact_pull_ = false;
  bool pull_cuts_ = false;
  int pull_cut_turns_ = 0;
  bool pull_pivots_ = true;
};

}  // namespace

void add_catalog_planners(Registry& registry) {
  for (const PlannerKind kind : all_planners()) {
    registry.add({planner_name(kind), planner_summary(kind), [kind] { return std::make_unique<CatalogPlanner>(kind); }});
  }
}

}  // namespace mvnplan::planners
