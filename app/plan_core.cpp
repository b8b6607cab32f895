// The plan verb without its outputs (core.hpp): the model, the planner with its parameters,
// the path file's contents. `mvnplan plan` (cmd_plan.cpp, plan_robust.cpp) writes and draws
// what this returns; the Python module returns it.
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "core.hpp"
#include "mvnplan/planners/catalog.hpp"
#include "mvnplan/robust/paper.hpp"
#include "mvnplan/validation/exact.hpp"

namespace mvnplan::app {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// A planner parameter out of its range (planners::set_parameter throws std::invalid_argument
// "planners: NAME must be ..."): bad input, named like the command line's other values.
geometry::InputError out_of_range(const std::string& name, double value, const std::invalid_argument& e) {
  std::string problem = e.what();
  const std::string prefix = "planners: ";
  if (problem.compare(0, prefix.size(), prefix) == 0) problem.erase(0, prefix.size());
  return geometry::InputError("command line", "--param " + name, problem + ", got " + shortest(value));
}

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

PlanRun plan_robust_query(const PlanOptions& o, const geometry::Map& map, const geometry::Robot& robot,
                          const geometry::Pose& start, const geometry::Pose& goal, const GivenModel* given) {
  PlanRun run;
  geometry::Odometry odo = robot.odometry();
  apply_noise_flags(o.noise, odo);
  robust::RobustOptions options = robust_options(o, odo);
  (void)use_model(run, o, map, robot, given);
  options.mvn.limits.stop = planners::StopCondition::after_seconds(o.time_limit_s);  // from here: the query
  const cspace::BuiltModel& built = *run.built;
  const validation::ExactWorld world(map, robot);
  std::optional<planners::ModelCache> own_cache;
  const planners::ModelCache& cache =
      given && given->cache ? *given->cache : own_cache.emplace(built.model, built.frame);
  robust::RobustResult r =
      robust::plan_robust(cache, world, {start.x, start.y, start.theta}, {goal.x, goal.y, goal.theta}, options);
  if (r.status == planners::PlanStatus::StartInvalid) throw not_free("--start", start);
  if (r.status == planners::PlanStatus::GoalInvalid) throw not_free("--goal", goal);
  // A claim below 0.001 is no claim: reported as no path. A path the time limit ended keeps no
  // claim it did not certify: no path, the reason says timeout. certify = 0: a path without a
  // claim (no `uncertainty` block: its probability would be a claim).
  const bool solved = r.solved() && (!options.certify || r.claimed_probability >= 0.001);
  if (!solved) {
    run.reason = r.status == planners::PlanStatus::Timeout ? r.message
                 : r.solved()                             ? "no claim: the certified success probability is below 0.001"
                 : r.message.empty()                       ? "no path"
                                                           : r.message;
  }
  PathDoc& doc = run.doc;
  doc.status = solved ? "solved" : "no_path";
  if (solved) {
    for (const auto& p : r.poses) doc.poses.push_back({p.x, p.y, p.theta});
    doc.relocalize = r.relocalize;
    if (options.certify) doc.uncertainty = Uncertainty{r.claimed_probability, odo};
  }
  auto& st = doc.stats;
  st["planner"] = "mvn-robust";
  st["time_ms"] = r.stats.time_ms;
  st["model_ms"] = run.model_ms;
  st["requested_probability"] = o.probability;
  st["claimed_probability"] = r.claimed_probability;
  st["robust"] = robust_stats_json(r);
  st["rotations"] = r.plain.stats.rotations;
  st["grid"] = {{"side", built.grid.side()}, {"resolution", built.grid.resolution}};
  st["sectors"] = built.frame.sectors;
  if (!r.message.empty()) st["message"] = r.message;
  if (!solved) st["reason"] = run.reason;
  run.solved = solved;
  for (const auto& p : r.poses) run.poses.push_back({p.x, p.y, p.theta});
  run.odometry = odo;
  run.robust = std::move(r);
  return run;
}

// `--planner mvn-robust-paper`: section 8 as the paper describes it (robust/paper.hpp). It
// certifies nothing: the file carries relocalisations at the start and the goal, the requested
// per-pose probability under stats.robust_paper, and no `uncertainty` block (whose probability
// is a claim, CONTRACT.md).
PlanRun plan_robust_paper_query(const PlanOptions& o, const geometry::Map& map, const geometry::Robot& robot,
                                const geometry::Pose& start, const geometry::Pose& goal, const GivenModel* given) {
  PlanRun run;
  geometry::Odometry odo = robot.odometry();
  apply_noise_flags(o.noise, odo);
  if (!(o.probability > 0 && o.probability < 1)) {
    throw geometry::InputError("command line", "--probability",
                               "must be strictly between 0 and 1, got " + std::to_string(o.probability));
  }
  robust::PaperRobustOptions options;
  options.probability = o.probability;
  options.noise = robust::noise_of(odo);
  (void)use_model(run, o, map, robot, given);
  for (const auto& [name, value] : o.params) {
    const auto bad = [&](const std::string& what) {
      return geometry::InputError("command line", "--param " + name, what + ", got " + shortest(value));
    };
    const auto integer = [&](double lo, double hi) {
      if (!(value >= lo && value <= hi) || value != std::floor(value)) {
        throw bad("must be an integer in " + shortest(lo) + ":" + shortest(hi));
      }
      return value;
    };
    if (name == "max_iterations") {
      options.max_iterations = static_cast<std::size_t>(integer(1, 1e9));
    } else if (name == "max_replans") {
      options.max_replans = static_cast<int>(integer(0, 1000));
    } else if (name == "max_intermediate_per_motion") {
      options.max_intermediate_per_motion = static_cast<int>(integer(0, 1000));
    } else {
      bool known = false;
      try {
        // Step 1 is mvn: its declared parameters only.
        planners::PlannerSettings step1;
        step1.mvn = options.mvn;
        known = planners::set_parameter(planners::PlannerKind::Mvn, step1, name, value);
        options.mvn = step1.mvn;
      } catch (const std::invalid_argument& e) {
        throw out_of_range(name, value, e);
      }
      if (!known) {
        throw geometry::InputError("command line", "--param", "unknown parameter '" + name + "' of mvn-robust-paper");
      }
    }
  }
  options.stop = planners::StopCondition::after_seconds(o.time_limit_s);
  const cspace::BuiltModel& built = *run.built;
  std::optional<planners::ModelCache> own_cache;
  const planners::ModelCache& cache =
      given && given->cache ? *given->cache : own_cache.emplace(built.model, built.frame);
  const robust::PaperRobustResult r =
      robust::plan_robust_paper(cache, {start.x, start.y, start.theta}, {goal.x, goal.y, goal.theta}, options);
  if (r.status == robust::PaperStatus::StartInvalid) throw not_free("--start", start);
  if (r.status == robust::PaperStatus::GoalInvalid) throw not_free("--goal", goal);
  const planners::PlanStatus outcome = robust::as_plan_status(r.status, r.has_path());
  const bool solved = outcome == planners::PlanStatus::Solved;
  PathDoc& doc = run.doc;
  doc.status = solved ? "solved" : "no_path";
  if (solved) {
    for (const auto& p : r.poses) doc.poses.push_back({p.x, p.y, p.theta});
    doc.relocalize = r.relocalize;
  }
  auto& st = doc.stats;
  st["planner"] = "mvn-robust-paper";
  st["outcome"] = planners::to_string(outcome);
  st["time_ms"] = r.stats.time_ms;
  st["model_ms"] = run.model_ms;
  nlohmann::ordered_json cases;
  for (int c = 0; c < 5; ++c) cases[robust::to_string(static_cast<robust::PaperCase>(c))] = r.stats.cases[c];
  st["robust_paper"] = {{"status", robust::to_string(r.status)},
                        {"certified", false},
                        {"requested_probability", r.requested_probability},
                        {"k", r.stats.k},
                        {"noise",
                         {{"sigma_d", odo.sigma_d},
                          {"sigma_drift", odo.sigma_drift},
                          {"sigma_rot", odo.sigma_rot},
                          {"initial_sigma", odo.initial_sigma}}},
                        {"cases", cases},
                        {"intermediate_points", r.stats.intermediate_points},
                        {"replans", r.stats.replans},
                        {"replans_applied", r.stats.replans_applied},
                        {"unresolved_tracks", r.stats.unresolved_tracks},
                        {"final_blocked_tracks", r.stats.final_blocked_tracks},
                        {"iterations", r.stats.iterations},
                        {"limit", robust::to_string(r.limit)},
                        {"plain", {{"time_ms", r.stats.plain_ms}, {"length_m", r.stats.plain_length_m}}},
                        {"step2_ms", r.stats.step2_ms}};
  st["grid"] = {{"side", built.grid.side()}, {"resolution", built.grid.resolution}};
  st["sectors"] = built.frame.sectors;
  if (!r.message.empty()) st["message"] = r.message;
  if (!solved) {
    run.reason = r.message.empty() ? std::string("no path") : r.message;
    st["reason"] = run.reason;
  }
  run.solved = solved;
  run.poses = doc.poses;
  run.stats.planner = "mvn-robust-paper";
  run.stats.time_ms = r.stats.time_ms;
  std::vector<planners::Pose> poses(r.poses.begin(), r.poses.end());
  if (solved) planners::measure_path(poses, run.stats);
  run.odometry = odo;
  return run;
}

}  // namespace

std::string known_planners() {
  std::string names;
  for (const planners::PlannerKind k : planners::all_planners()) names.append(planners::planner_name(k)).append(", ");
  return names + "mvn-robust, mvn-robust-paper";
}

robust::RobustOptions robust_options(const PlanOptions& o, const geometry::Odometry& odo) {
  if (!(o.probability > 0 && o.probability < 1)) {
    throw geometry::InputError("command line", "--probability",
                               "must be strictly between 0 and 1, got " + std::to_string(o.probability));
  }
  robust::RobustOptions r;
  r.probability = o.probability;
  r.noise = robust::noise_of(odo);
  for (const auto& [name, value] : o.params) {
    const auto bad = [&](const std::string& what) {
      return geometry::InputError("command line", "--param " + name, what + ", got " + std::to_string(value));
    };
    if (name == "k_rule") {
      if (value != 0 && value != 1) throw bad("must be 0 (paper: per-pose chi-square) or 1 (union bound)");
      r.k_rule = value == 0 ? robust::KRule::Paper : robust::KRule::UnionBound;
    } else if (name == "certify") {
      if (value != 0 && value != 1) throw bad("must be 0 or 1");
      r.certify = value == 1;
    } else if (name == "certificate_runs") {
      if (!(value >= 100 && value <= 100000) || value != std::floor(value)) throw bad("must be an integer in 100:100000");
      r.certificate_runs = static_cast<uint64_t>(value);
    } else if (name == "seed") {
      if (!(value >= 0 && value <= 1e15) || value != std::floor(value)) throw bad("must be a non-negative integer");
      r.seed = static_cast<uint64_t>(value);
    } else if (name == "max_rounds") {
      if (!(value >= 0 && value <= 100) || value != std::floor(value)) throw bad("must be an integer in 0:100");
      r.max_rounds = static_cast<int>(value);
    } else if (name == "max_piece") {
      if (!(value >= 0.05 && value <= 10)) throw bad("must be in 0.05:10 (m)");
      r.max_piece = value;
    } else if (name == "prune") {
      if (value != 0 && value != 1) throw bad("must be 0 or 1");
      r.prune_relocalisations = value == 1;
    } else if (name == "k_growth") {
      if (!(value >= 1 && value <= 3)) throw bad("must be in 1:3");
      r.k_growth = value;
    } else {
      bool known = false;
      try {
        known = planners::set_parameter(r.mvn, name, value);
      } catch (const std::invalid_argument& e) {
        throw out_of_range(name, value, e);
      }
      if (!known) throw geometry::InputError("command line", "--param", "unknown parameter '" + name + "' of mvn-robust");
    }
  }
  return r;
}

nlohmann::ordered_json robust_stats_json(const robust::RobustResult& r) {
  const auto& s = r.stats;
  nlohmann::ordered_json j;
  j["cases"] = {{"free", s.cases[0]}, {"case1", s.cases[1]}, {"case2", s.cases[2]}, {"case3", s.cases[3]}};
  j["intermediate_points"] = s.intermediate_points;
  j["risk_nodes"] = r.risk_nodes.size();
  nlohmann::ordered_json risks = nlohmann::ordered_json::array();
  for (const auto& n : r.risk_nodes) risks.push_back({{"code", n.code}, {"R", n.risk}});
  j["risk"] = risks;
  j["replans"] = s.replans;
  j["relocalisations_added"] = s.relocalisations;
  // Which they are (not in the paper, which relocalises at the start and the goal only): the
  // relocalisation indices besides the first and the last pose, and the poses of the path that
  // are not poses of step 1's plain path (waypoints and intermediate points added).
  nlohmann::ordered_json reloc_at = nlohmann::ordered_json::array(), added_at = nlohmann::ordered_json::array();
  for (const int k : r.relocalize) {
    if (k != 0 && k + 1 != static_cast<int>(r.poses.size())) reloc_at.push_back(k);
  }
  for (size_t k = 0; k < r.poses.size(); ++k) {
    bool plain = false;
    for (const auto& q : r.plain.poses) plain = plain || q == r.poses[k];
    if (!plain) added_at.push_back(k);
  }
  j["relocalisations_added_at"] = reloc_at;
  j["poses_added_at"] = added_at;
  j["drive_splits"] = s.drive_splits;
  j["unresolved_tracks"] = s.unresolved_tracks;
  j["limits_hit"] = {{"step2_iterations", s.limits_hit.step2_iterations},
                     {"replans_skipped_by_size", s.limits_hit.replans_skipped_by_size}};
  j["k_paper"] = s.k_paper;
  j["k_used"] = s.k_used;
  j["certified"] = r.certified;
  j["certificate"] = {{"certified", s.certificate.certified},
                      {"runs", s.certificate.runs},
                      {"successes", s.certificate.successes},
                      {"success_rate", s.certificate.success_rate},
                      {"wilson95", {s.certificate.wilson95[0], s.certificate.wilson95[1]}},
                      {"seed", s.certificate.seed},
                      {"rounds", s.rounds},
                      {"confirmed_with_fresh_seed", s.confirmed}};
  j["pruned_relocalisations"] = s.pruned_relocalisations;
  j["plain"] = {{"time_ms", s.plain_ms}, {"length_m", s.plain_length_m}, {"poses", s.plain_poses}};
  j["robust_length_m"] = s.length_m;
  j["length_overhead"] = s.plain_length_m > 0 ? s.length_m / s.plain_length_m - 1.0 : 0.0;
  j["waypoints_added"] = static_cast<long long>(r.poses.size()) - static_cast<long long>(s.plain_poses);
  j["step2_ms"] = s.robust_ms;
  j["certificate_ms"] = s.certificate_ms;
  return j;
}

PlanRun plan_query(const PlanOptions& o, const geometry::Map& map, const geometry::Robot& robot,
                   const geometry::Pose& start, const geometry::Pose& goal, const GivenModel* given) {
  if (o.planner == "mvn-robust") return plan_robust_query(o, map, robot, start, goal, given);
  if (o.planner == "mvn-robust-paper") return plan_robust_paper_query(o, map, robot, start, goal, given);
  const auto kind = planners::planner_from_name(o.planner);
  if (!kind) {
    throw geometry::InputError("command line", "--planner",
                               "unknown planner '" + o.planner + "' (known: " + known_planners() + ")");
  }
  planners::PlannerSettings settings = planners::default_settings(*kind);
  if (o.refine_levels) {
    if (!planners::refines(*kind)) {
      throw geometry::InputError("command line", "--refine",
                                 "applies to the refining planners (mvn+refine, turn-points+mvn+refine), not " + o.planner);
    }
    if (*o.refine_levels < 1 || *o.refine_levels > 4) {
      throw geometry::InputError("command line", "--refine",
                                 "must be a level in 1:4, got " + std::to_string(*o.refine_levels) +
                                     " (the planner without +refine does not refine)");
    }
    settings.refine.levels = *o.refine_levels;
  }
  PlanRun run;
  const cspace::ModelOptions options_built = use_model(run, o, map, robot, given);
  const cspace::BuiltModel& built = *run.built;
  for (const auto& [name, value] : o.params) {
    bool known = false;
    try {
      known = planners::set_parameter(*kind, settings, name, value);
    } catch (const std::invalid_argument& e) {
      throw out_of_range(name, value, e);
    }
    if (!known) throw geometry::InputError("command line", "--param", "unknown parameter '" + name + "' of " + o.planner);
  }
  const planners::Pose s{start.x, start.y, start.theta}, g{goal.x, goal.y, goal.theta};
  std::optional<planners::ModelCache> own_cache;
  const planners::ModelCache& cache =
      given && given->cache ? *given->cache : own_cache.emplace(built.model, built.frame);
  const planners::StopCondition stop = planners::StopCondition::after_seconds(o.time_limit_s);  // the query's
  const planners::RefinedPlan refined = planners::run_planner(
      *kind, settings, {.cache = &cache, .map = &map, .robot = &robot, .built = &built, .model_options = options_built},
      s, g, stop);
  planners::PlanResult result = refined.result;
  if (result.status == planners::PlanStatus::StartInvalid) throw not_free("--start", start);
  if (result.status == planners::PlanStatus::GoalInvalid) throw not_free("--goal", goal);
  std::vector<planners::Pose> poses = result.poses;
  double shortcut_ms = 0;
  if (result.solved() && o.shortcut) {
    const auto t1 = std::chrono::steady_clock::now();
    poses = planners::shortcut_path(built.model, built.frame, poses);
    shortcut_ms = ms_since(t1);
    planners::measure_path(poses, result.stats);
  }
  PathDoc& doc = run.doc;
  doc.status = result.solved() ? "solved" : "no_path";
  for (const auto& p : poses) doc.poses.push_back({p.x, p.y, p.theta});
  auto& st = doc.stats;
  st["planner"] = result.stats.planner;
  st["outcome"] = planners::to_string(result.status);  // solved, no_path (proven), incomplete, timeout
  st["time_ms"] = result.stats.time_ms;
  st["model_ms"] = run.model_ms;
  nlohmann::ordered_json stages;
  for (const auto& stage : result.stats.stages) stages[stage.stage] = stage.ms;
  if (o.shortcut) stages["shortcut"] = shortcut_ms;
  st["stages_ms"] = stages;
  st["expanded"] = result.stats.expanded;
  st["generated"] = result.stats.generated;
  st["codes"] = built.model.codes.size();
  st["codes_visited"] = result.stats.codes_visited;
  st["image_codes"] = result.stats.image_codes;
  st["rotations"] = result.stats.rotations;
  st["rotation_rad"] = result.stats.rotation_rad;
  st["length_m"] = result.stats.length_m;
  st["drives"] = result.stats.drives;
  st["grid"] = {{"side", built.grid.side()}, {"resolution", built.grid.resolution}};
  st["sectors"] = built.frame.sectors;
  st["shortcut"] = o.shortcut;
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
                         {"entry", {w.entry.x, w.entry.y, w.entry.theta}},
                         {"exit", {w.exit.x, w.exit.y, w.exit.theta}}});
    }
    st["refinement"] = {{"windows", windows},
                        {"windows_built", refined.windows_tried},
                        {"links", refined.links},
                        {"guides", refined.guides}};
    if (!refined.spots.empty()) {
      nlohmann::ordered_json spots = nlohmann::ordered_json::array();
      for (const auto& p : refined.spots) spots.push_back({p.x, p.y});
      st["refinement"]["blocked_at"] = spots;
    }
    if (!refined.message.empty()) st["refinement"]["message"] = refined.message;
  }
  if (!result.message.empty()) st["message"] = result.message;
  if (!result.solved()) {
    // The reason a person reads: the refinement's when it ran, else the search's.
    run.reason = !refined.message.empty() ? refined.message : !result.message.empty() ? result.message : "no path";
    run.spots = refined.spots;
    st["reason"] = run.reason;
    if (o.time_limit_s > 0) st["time_limit_s"] = o.time_limit_s;
  }
  run.solved = result.solved();
  run.poses = doc.poses;
  run.stats = result.stats;
  run.windows = refined.windows;
  return run;
}

}  // namespace mvnplan::app
