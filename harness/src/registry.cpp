// The planner registry (registry.hpp) and the built-in adapters: the MVN planners of paper
// section 7, the OMPL baselines (baselines/), and the grid lower bound.
#include "mvnplan/harness/registry.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

#include "mvnplan/baselines/lower_bound.hpp"
#include "mvnplan/geometry/error.hpp"
#include "mvnplan/planners/catalog.hpp"
#include "mvnplan/robust/paper.hpp"
#include "mvnplan/robust/planner.hpp"

namespace mvnplan::harness {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string format_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// Keys a configuration may carry besides its own.
bool common_key(const std::string& key) {
  return key == "id" || key == "planner" || key == "comment" || key == "maps" || key == "queries";
}

void reject_unknown_keys(const SuitePlanner& config, const std::vector<std::string>& known, const std::string& file,
                         const std::string& place) {
  for (const auto& [key, value] : config.settings.items()) {
    if (common_key(key)) continue;
    bool ok = false;
    for (const auto& k : known) ok = ok || k == key;
    if (!ok) throw geometry::InputError(file, place + "." + key, "unknown key for planner '" + config.planner + "'");
  }
}

/// A suite key in seconds, (0, 86400]; nullopt when absent.
std::optional<double> seconds_key(const json& j, const char* key, const std::string& file, const std::string& place) {
  if (!j.contains(key)) return std::nullopt;
  const json& v = j.at(key);
  if (!v.is_number() || !(v.get<double>() > 0 && v.get<double>() <= 86400)) {
    throw geometry::InputError(file, place + "." + key, "must be a number of seconds in (0, 86400]");
  }
  return v.get<double>();
}

/// A suite's "probability", strictly between 0 and 1; `fallback` when absent.
double probability_key(const json& j, double fallback, const std::string& file, const std::string& place) {
  if (!j.contains("probability")) return fallback;
  const json& v = j.at("probability");
  if (!v.is_number() || !(v.get<double>() > 0 && v.get<double>() < 1)) {
    throw geometry::InputError(file, place + ".probability", "must be a number strictly between 0 and 1");
  }
  return v.get<double>();
}

/// The harness's status word of a planner outcome.
const char* status_word(planners::PlanStatus status) {
  switch (status) {
    case planners::PlanStatus::Solved: return "solved";
    case planners::PlanStatus::NoPath: return "no_path";
    case planners::PlanStatus::Incomplete: return "incomplete";
    case planners::PlanStatus::StartInvalid: return "invalid_start";
    case planners::PlanStatus::GoalInvalid: return "invalid_goal";
    case planners::PlanStatus::Timeout: return "timeout";
  }
  return "error";
}

// ---- the planners of planners/catalog.hpp (mvn, mvn+refine, turn-points, ..., mvn-holonomic) ----

/// A catalog planner with the catalog's defaults (the command line's), its parameters by the
/// names of `mvnplan plan --param`, `refine` as `--refine`, and the suite's time limit.
class CatalogPlanner final : public BenchPlanner {
 public:
  CatalogPlanner(planners::PlannerKind kind, const SuitePlanner& config, const std::string& file, const std::string& place)
      : kind_(kind), settings_(planners::default_settings(kind)) {
    const bool refines = planners::refines(kind);
    reject_unknown_keys(config, refines ? std::vector<std::string>{"params", "refine", "time_limit_s"}
                                        : std::vector<std::string>{"params", "time_limit_s"},
                        file, place);
    const json& j = config.settings;
    time_limit_s_ = seconds_key(j, "time_limit_s", file, place);
    if (time_limit_s_) recorded_.emplace_back("time_limit_s", format_number(*time_limit_s_));
    if (refines) {
      // As `mvnplan plan --refine L` (default 2).
      if (j.contains("refine")) {
        const json& v = j.at("refine");
        if (!v.is_number_integer() || v.get<int>() < 1 || v.get<int>() > 4) {
          throw geometry::InputError(file, place + ".refine", "must be an integer level in 1:4");
        }
        settings_.refine.levels = v.get<int>();
      }
      recorded_.emplace_back("refine", std::to_string(settings_.refine.levels));
    }
    if (!config.settings.contains("params")) return;
    const json& params = config.settings.at("params");
    if (!params.is_object()) throw geometry::InputError(file, place + ".params", "must be an object of numbers");
    for (const auto& [name, value] : params.items()) {
      const std::string where = place + ".params." + name;
      if (!value.is_number()) throw geometry::InputError(file, where, "must be a number");
      try {
        if (!planners::set_parameter(kind, settings_, name, value.template get<double>())) {
          throw geometry::InputError(file, where, std::string("unknown parameter of ") + planners::planner_name(kind));
        }
      } catch (const std::invalid_argument& e) {
        throw geometry::InputError(file, where, e.what());
      }
      recorded_.emplace_back(name, format_number(value.template get<double>()));
    }
  }
  [[nodiscard]] PlannerTraits traits() const override {
    return {.isolate = false, .deterministic = true, .reference = false, .uses_model = true};
  }
  [[nodiscard]] std::vector<std::pair<std::string, std::string>> settings() const override { return recorded_; }
  [[nodiscard]] RunOutcome run(MapContext& context, const Query& query, const RunSettings& run) const override {
    RunOutcome out;
    const planners::ModelCache& cache = context.cache();
    out.model_ms = context.model_ms();
    const planners::Pose s{query.start.x, query.start.y, query.start.theta};
    const planners::Pose g{query.goal.x, query.goal.y, query.goal.theta};
    // The suite's time limit (as every planner's), or the configuration's own.
    const auto stop = planners::StopCondition::after_seconds(time_limit_s_.value_or(run.time_limit_s));
    const auto t0 = Clock::now();
    const planners::RefinedPlan refined =
        planners::run_planner(kind_, settings_,
                              {.cache = &cache, .map = &context.map(), .robot = &context.robot(),
                               .built = &context.model(), .model_options = context.model_options()},
                              s, g, stop);
    const planners::PlanResult& result = refined.result;
    out.time_total_s = seconds_since(t0);
    out.status = status_word(result.status);
    out.detail = !refined.message.empty() ? refined.message : result.message.empty() ? result.stats.method : result.message;
    for (const auto& p : result.poses) out.poses.push_back({p.x, p.y, p.theta});
    if (result.solved()) {
      out.time_first_s = out.time_final_s = out.time_total_s;
      out.cost = result.stats.length_m;
      out.progress.emplace_back(out.time_total_s, result.stats.length_m);
    }
    return out;
  }

 private:
  planners::PlannerKind kind_;
  planners::PlannerSettings settings_;
  std::optional<double> time_limit_s_;
  std::vector<std::pair<std::string, std::string>> recorded_;
};

// ---- mvn-robust-paper (section 8 as the paper describes it, robust/paper.hpp) ----

/// The paper's robust planner: relocalisation at the start and the goal only, nothing
/// certified (RobustOutcome::certified false, no claimed probability); the harness's Monte
/// Carlo measures its paths like every other. Keys: probability (per pose), time_limit_s,
/// params (max_iterations, max_replans, max_intermediate_per_motion and mvn's).
class PaperRobustPlanner final : public BenchPlanner {
 public:
  PaperRobustPlanner(const SuitePlanner& config, const std::string& file, const std::string& place) {
    const json& j = config.settings;
    reject_unknown_keys(config, {"probability", "time_limit_s", "params"}, file, place);
    options_.probability = probability_key(j, options_.probability, file, place);
    time_limit_s_ = seconds_key(j, "time_limit_s", file, place);
    if (time_limit_s_) settings_.emplace_back("time_limit_s", format_number(*time_limit_s_));
    settings_.emplace_back("probability", format_number(options_.probability));
    if (!j.contains("params")) return;
    const json& params = j.at("params");
    if (!params.is_object()) throw geometry::InputError(file, place + ".params", "must be an object of numbers");
    for (const auto& [name, value] : params.items()) {
      const std::string where = place + ".params." + name;
      if (!value.is_number()) throw geometry::InputError(file, where, "must be a number");
      const double v = value.get<double>();
      const auto integer = [&](double lo, double hi) {
        if (!(v >= lo && v <= hi) || v != std::floor(v)) {
          throw geometry::InputError(file, where, "must be an integer in " + format_number(lo) + ":" + format_number(hi));
        }
        return v;
      };
      if (name == "max_iterations") {
        options_.max_iterations = static_cast<std::size_t>(integer(1, 1e9));
      } else if (name == "max_replans") {
        options_.max_replans = static_cast<int>(integer(0, 1000));
      } else if (name == "max_intermediate_per_motion") {
        options_.max_intermediate_per_motion = static_cast<int>(integer(0, 1000));
      } else {
        planners::PlannerSettings step1;
        step1.mvn = options_.mvn;
        try {
          if (!planners::set_parameter(planners::PlannerKind::Mvn, step1, name, v)) {
            throw geometry::InputError(file, where, "unknown parameter of mvn-robust-paper");
          }
        } catch (const std::invalid_argument& e) {
          throw geometry::InputError(file, where, e.what());
        }
        options_.mvn = step1.mvn;
      }
      settings_.emplace_back(name, format_number(v));
    }
  }
  [[nodiscard]] PlannerTraits traits() const override {
    // Isolated: one track check on a long route can outlast the time limit (it is asked between
    // checks), so the child is killed 10 s after it and the run recorded as a timeout.
    return {.isolate = true, .deterministic = true, .reference = false, .uses_model = true,
            .timeout_s = time_limit_s_.value_or(60) + 10};
  }
  [[nodiscard]] std::vector<std::pair<std::string, std::string>> settings() const override { return settings_; }
  [[nodiscard]] RunOutcome run(MapContext& context, const Query& query, const RunSettings& run) const override {
    RunOutcome out;
    const planners::ModelCache& cache = context.cache();
    out.model_ms = context.model_ms();
    robust::PaperRobustOptions options = options_;
    const auto& odometry = context.robot().odometry();
    options.noise = robust::noise_of(odometry);
    options.stop = planners::StopCondition::after_seconds(time_limit_s_.value_or(run.time_limit_s));
    const auto t0 = Clock::now();
    const robust::PaperRobustResult r =
        robust::plan_robust_paper(cache, {query.start.x, query.start.y, query.start.theta},
                                  {query.goal.x, query.goal.y, query.goal.theta}, options);
    out.time_total_s = seconds_since(t0);
    const planners::PlanStatus status = robust::as_plan_status(r.status, r.has_path());
    out.status = status_word(status);
    out.detail = std::string(robust::to_string(r.status)) + (r.message.empty() ? std::string() : ": " + r.message);
    RobustOutcome info;
    info.requested_probability = options.probability;
    info.claimed_probability = 0;  // nothing claimed
    info.certified = false;
    info.intermediate_points = r.stats.intermediate_points;
    info.waypoints_added = static_cast<int>(r.poses.size()) - static_cast<int>(r.stats.plain_poses);
    info.replans = r.stats.replans;
    info.risk_nodes = static_cast<int>(r.risk_nodes.size());
    info.unresolved_tracks = r.stats.final_blocked_tracks;
    info.plain_time_s = r.stats.plain_ms / 1000;
    info.plain_length_m = r.stats.plain_length_m;
    out.robust = info;
    if (status == planners::PlanStatus::Solved) {
      for (const auto& p : r.poses) out.poses.push_back({p.x, p.y, p.theta});
      out.relocalize = r.relocalize;
      out.time_first_s = out.time_final_s = out.time_total_s;
      out.cost = r.stats.length_m;
      out.progress.emplace_back(out.time_total_s, r.stats.length_m);
    }
    return out;
  }

 private:
  robust::PaperRobustOptions options_{};
  std::optional<double> time_limit_s_;
  std::vector<std::pair<std::string, std::string>> settings_;
};

// ---- mvn-robust (the extended robust planner, docs/robust.md) ----

/// The robust planner on the worker's model cache and the map's exact world (for its
/// certificate, whose seed stays the planner's own fixed one). Parameters by the names of
/// `mvnplan plan --planner mvn-robust --param`: the robust ones below and every mvn parameter.
class RobustPlanner final : public BenchPlanner {
 public:
  RobustPlanner(const SuitePlanner& config, const std::string& file, const std::string& place) {
    const json& j = config.settings;
    reject_unknown_keys(config, {"probability", "timeout_s", "params"}, file, place);
    options_.probability = probability_key(j, options_.probability, file, place);
    timeout_s_ = seconds_key(j, "timeout_s", file, place).value_or(timeout_s_);
    settings_.emplace_back("probability", format_number(options_.probability));
    settings_.emplace_back("timeout_s", format_number(timeout_s_));
    if (!j.contains("params")) return;
    const json& params = j.at("params");
    if (!params.is_object()) throw geometry::InputError(file, place + ".params", "must be an object of numbers");
    for (const auto& [name, value] : params.items()) {
      const std::string where = place + ".params." + name;
      if (!value.is_number()) throw geometry::InputError(file, where, "must be a number");
      set(name, value.get<double>(), file, where);
      settings_.emplace_back(name, format_number(value.get<double>()));
    }
  }
  [[nodiscard]] PlannerTraits traits() const override {
    // Isolated with its own timeout: the certificate's cost grows with the route's length.
    // timeout_s is the planner's own time limit; the child is killed only 10 s after it.
    return {.isolate = true, .deterministic = true, .reference = false, .uses_model = true, .timeout_s = timeout_s_ + 10};
  }
  [[nodiscard]] std::vector<std::pair<std::string, std::string>> settings() const override { return settings_; }
  [[nodiscard]] RunOutcome run(MapContext& context, const Query& query, const RunSettings&) const override {
    RunOutcome out;
    const planners::ModelCache& cache = context.cache();
    out.model_ms = context.model_ms();
    robust::RobustOptions options = options_;
    const auto& odometry = context.robot().odometry();
    options.noise = robust::noise_of(odometry);
    options.mvn.limits.stop = planners::StopCondition::after_seconds(timeout_s_);
    const auto t0 = Clock::now();
    const robust::RobustResult r =
        robust::plan_robust(cache, context.world().exact(), {query.start.x, query.start.y, query.start.theta},
                            {query.goal.x, query.goal.y, query.goal.theta}, options);
    out.time_total_s = seconds_since(t0);
    // As `mvnplan plan`: a claim below 0.001 is no claim.
    const bool timed_out = r.status == planners::PlanStatus::Timeout;
    // certify = 0: a path without a claim (certified false, nothing claimed).
    const bool solved =
        (r.solved() || timed_out) && (!options.certify || r.claimed_probability >= 0.001) && !r.poses.empty();
    out.status = status_word(r.status);
    if (r.solved() && !solved) out.status = "no_path";
    out.detail = r.message.empty() ? (r.certified ? "certified" : "not certified") : r.message;
    RobustOutcome info;
    info.requested_probability = options.probability;
    info.claimed_probability = r.claimed_probability;
    info.certified = r.certified;
    info.relocalisations_added = r.stats.relocalisations;
    info.intermediate_points = r.stats.intermediate_points;
    info.waypoints_added = static_cast<int>(r.poses.size()) - static_cast<int>(r.stats.plain_poses);
    info.drive_splits = r.stats.drive_splits;
    info.replans = r.stats.replans;
    info.risk_nodes = static_cast<int>(r.risk_nodes.size());
    info.rounds = r.stats.rounds;
    info.unresolved_tracks = r.stats.unresolved_tracks;
    info.certificate_runs = r.stats.certificate.runs;
    info.certificate_successes = r.stats.certificate.successes;
    info.plain_time_s = r.stats.plain_ms / 1000;
    info.plain_length_m = r.stats.plain_length_m;
    info.certificate_s = r.stats.certificate_ms / 1000;
    out.robust = info;
    if (solved) {
      for (const auto& p : r.poses) out.poses.push_back({p.x, p.y, p.theta});
      out.relocalize = r.relocalize;
      out.time_first_s = out.time_final_s = out.time_total_s;
      out.cost = r.stats.length_m;
      out.progress.emplace_back(out.time_total_s, r.stats.length_m);
    }
    return out;
  }

 private:
  /// The names and ranges of `mvnplan plan --planner mvn-robust --param` (docs/robust.md).
  void set(const std::string& name, double value, const std::string& file, const std::string& where) {
    const auto bad = [&](const std::string& what) { return geometry::InputError(file, where, what); };
    const bool integer = value == std::floor(value);
    if (name == "k_rule") {
      if (value != 0 && value != 1) throw bad("must be 0 (paper: per-pose chi-square) or 1 (union bound)");
      options_.k_rule = value == 0 ? robust::KRule::Paper : robust::KRule::UnionBound;
    } else if (name == "certify") {
      if (value != 0 && value != 1) throw bad("must be 0 or 1");
      options_.certify = value == 1;
    } else if (name == "certificate_runs") {
      if (!(value >= 100 && value <= 100000) || !integer) throw bad("must be an integer in 100:100000");
      options_.certificate_runs = static_cast<uint64_t>(value);
    } else if (name == "seed") {
      if (!(value >= 0 && value <= 1e15) || !integer) throw bad("must be a non-negative integer");
      options_.seed = static_cast<uint64_t>(value);
    } else if (name == "max_rounds") {
      if (!(value >= 0 && value <= 100) || !integer) throw bad("must be an integer in 0:100");
      options_.max_rounds = static_cast<int>(value);
    } else if (name == "max_piece") {
      if (!(value >= 0.05 && value <= 10)) throw bad("must be in 0.05:10 (m)");
      options_.max_piece = value;
    } else if (name == "prune") {
      if (value != 0 && value != 1) throw bad("must be 0 or 1");
      options_.prune_relocalisations = value == 1;
    } else if (name == "k_growth") {
      if (!(value >= 1 && value <= 3)) throw bad("must be in 1:3");
      options_.k_growth = value;
    } else {
      try {
        if (!planners::set_parameter(options_.mvn, name, value)) throw bad("unknown parameter of mvn-robust");
      } catch (const std::invalid_argument& e) {
        throw bad(e.what());
      }
    }
  }

  robust::RobustOptions options_{};
  double timeout_s_ = 300;
  std::vector<std::pair<std::string, std::string>> settings_;
};

// ---- OMPL baselines (docs/baselines.md) ----

class OmplPlanner final : public BenchPlanner {
 public:
  OmplPlanner(const SuitePlanner& config, const std::string& file, const std::string& place) {
    const json& j = config.settings;
    reject_unknown_keys(config,
                        {"space", "algorithm", "turning_radius", "rotation_weight", "motion_check",
                         "motion_resolution", "simplify", "simplify_time_s", "params", "post_check_step"},
                        file, place);
    const auto text = [&](const char* key, std::string& into) {
      if (!j.contains(key)) return;
      if (!j.at(key).is_string()) throw geometry::InputError(file, place + "." + key, "must be a string");
      into = j.at(key).get<std::string>();
    };
    const auto number = [&](const char* key, double& into) {
      if (!j.contains(key)) return;
      if (!j.at(key).is_number()) throw geometry::InputError(file, place + "." + key, "must be a number");
      into = j.at(key).get<double>();
    };
    text("space", options_.space);
    text("algorithm", options_.planner);
    text("motion_check", options_.motion_check);
    number("turning_radius", options_.turning_radius);
    number("rotation_weight", options_.rotation_weight);
    number("motion_resolution", options_.motion_resolution);
    number("simplify_time_s", options_.simplify_time_s);
    number("post_check_step", options_.post_check_step);
    if (j.contains("simplify")) {
      if (!j.at("simplify").is_boolean()) throw geometry::InputError(file, place + ".simplify", "must be true or false");
      options_.simplify = j.at("simplify").get<bool>();
    }
    if (j.contains("params")) {
      const json& params = j.at("params");
      if (!params.is_object()) throw geometry::InputError(file, place + ".params", "must be an object");
      for (const auto& [name, value] : params.items()) {
        options_.params[name] = value.is_string() ? value.get<std::string>() : value.dump();
      }
    }
    try {
      baselines::check_options(options_);
    } catch (const geometry::InputError& e) {
      throw geometry::InputError(file, place + " (" + e.place() + ")", e.problem());
    }
  }
  [[nodiscard]] PlannerTraits traits() const override {
    return {.isolate = true, .deterministic = false, .reference = false, .uses_model = false};
  }
  [[nodiscard]] std::vector<std::pair<std::string, std::string>> settings() const override {
    std::vector<std::pair<std::string, std::string>> out = {
        {"space", options_.space},
        {"algorithm", options_.planner},
        {"motion_check", options_.motion_check},
        {"simplify", options_.simplify ? "1" : "0"},
        {"simplify_time_s", format_number(options_.simplify_time_s)}};
    if (options_.space != "turn_in_place") out.emplace_back("turning_radius", format_number(options_.turning_radius));
    if (options_.space == "turn_in_place") out.emplace_back("rotation_weight", format_number(options_.rotation_weight));
    for (const auto& [k, v] : options_.params) out.emplace_back(k, v);
    return out;
  }
  [[nodiscard]] RunOutcome run(MapContext& context, const Query& query, const RunSettings& run) const override {
    baselines::BaselineOptions o = options_;
    o.time_limit_s = run.time_limit_s;
    o.seed = run.seed;
    const baselines::BaselineResult r = baselines::plan_ompl(context.world(), query.start, query.goal, o);
    RunOutcome out;
    out.detail = r.detail.empty() ? r.check_problem : r.detail;
    if (r.status == "solved" || r.status == "approximate") {
      out.status = r.success() ? "solved" : (r.exact ? "invalid" : "approximate");
      if (r.exact && !r.valid_exact) out.detail = r.check_problem;
    } else if (r.status == "no_solution") {
      out.status = "no_path";
    } else {
      out.status = r.status;  // invalid_start, invalid_goal, error
    }
    // ompl::base::PlannerStatus codes (the enum of the benchmark log).
    out.ompl_status = r.status == "solved" ? (r.exact ? 6 : 5)
                      : r.status == "approximate" ? 5
                      : r.status == "no_solution" ? 4
                      : r.status == "invalid_start" ? 1
                      : r.status == "invalid_goal" ? 2
                      : 8;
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
    return out;
  }

 private:
  baselines::BaselineOptions options_;
};

// ---- the lower bound (baselines/lower_bound.hpp) ----

class LowerBoundPlanner final : public BenchPlanner {
 public:
  LowerBoundPlanner(const SuitePlanner& config, const std::string& file, const std::string& place) {
    reject_unknown_keys(config, {}, file, place);
  }
  [[nodiscard]] PlannerTraits traits() const override {
    return {.isolate = false, .deterministic = true, .reference = true, .uses_model = false};
  }
  [[nodiscard]] std::vector<std::pair<std::string, std::string>> settings() const override {
    return {{"lattice", "8-connected cell corners"}};
  }
  [[nodiscard]] RunOutcome run(MapContext& context, const Query& query, const RunSettings&) const override {
    RunOutcome out;
    const auto t0 = Clock::now();
    const auto lb = baselines::grid_lower_bound_detail(context.world().grid(), {query.start.x, query.start.y},
                                                       {query.goal.x, query.goal.y});
    out.time_total_s = seconds_since(t0);
    out.status = lb.reachable ? "solved" : "no_path";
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
    return out;
  }
};

template <class T>
std::function<std::unique_ptr<BenchPlanner>(const SuitePlanner&, const std::string&, const std::string&)> make() {
  return [](const SuitePlanner& c, const std::string& f, const std::string& p) -> std::unique_ptr<BenchPlanner> {
    return std::make_unique<T>(c, f, p);
  };
}

}  // namespace

MapContext::MapContext(const SuiteMap& spec, geometry::Map map, geometry::Robot robot)
    : spec_(spec), map_(std::move(map)), robot_(std::move(robot)) {
  const auto t0 = Clock::now();
  baselines::CheckerOptions options;
  options.resolution = spec_.resolution;
  world_ = std::make_unique<baselines::BaselineWorld>(map_, robot_, options);
  world_ms_ = seconds_since(t0) * 1000;
}

MapContext::~MapContext() = default;

const cspace::BuiltModel& MapContext::model() {
  if (!built_) {
    const auto t0 = Clock::now();
    built_ = std::make_unique<cspace::BuiltModel>(cspace::build_model(map_, robot_, model_options()));
    cache_ = std::make_unique<planners::ModelCache>(built_->model, built_->frame);
    model_ms_ = seconds_since(t0) * 1000;
  }
  return *built_;
}

const planners::ModelCache& MapContext::cache() {
  (void)model();
  return *cache_;
}

const std::vector<PlannerEntry>& planner_table() {
  // One row per planner a suite can name; a new planner is one more row. The catalog's planners
  // (planners/catalog.hpp) come first, under the names and defaults of `mvnplan plan`.
  static const std::vector<PlannerEntry> table = [] {
    std::vector<PlannerEntry> t;
    for (const planners::PlannerKind kind : planners::all_planners()) {
      t.push_back({planners::planner_name(kind), planners::planner_summary(kind),
                   [kind](const SuitePlanner& c, const std::string& f, const std::string& p) -> std::unique_ptr<BenchPlanner> {
                     return std::make_unique<CatalogPlanner>(kind, c, f, p);
                   }});
    }
    t.push_back({"mvn-robust",
                 "extended section 8: tracks checked as in 8.3 plus added relocalisations and waypoints, the whole-path "
                 "probability certified by Monte Carlo (probability, timeout_s, params)",
                 make<RobustPlanner>()});
    t.push_back({"mvn-robust-paper",
                 "paper section 8 as written: relocalise at start and goal only, Cases 1-3, risk-weighted re-plan; "
                 "certifies nothing (probability per pose, time_limit_s, params)",
                 make<PaperRobustPlanner>()});
    t.push_back({"ompl", "an OMPL baseline: space (reeds_shepp, dubins, turn_in_place), algorithm (RRTConnect, ...), params",
                 make<OmplPlanner>()});
    t.push_back({"grid-lower-bound", "8-connected grid A* of a point: a length no path can beat", make<LowerBoundPlanner>()});
    return t;
  }();
  return table;
}

const PlannerEntry* find_planner(const std::string& name) {
  for (const auto& e : planner_table()) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

}  // namespace mvnplan::harness
