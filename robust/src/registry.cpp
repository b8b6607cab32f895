// The robust planners as planners of the registry (registry.hpp): mvn-robust (the extended
// planner, a certified whole-path claim) and mvn-robust-paper (section 8 as written).
#include "mvnplan/robust/registry.hpp"

#include <charconv>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "mvnplan/robust/paper.hpp"
#include "mvnplan/robust/planner.hpp"
#include "mvnplan/validation/exact.hpp"

namespace mvnplan::robust {
namespace {

using planners::ParamSet;
using planners::PlanStatus;

constexpr double kInf = std::numeric_limits<double>::infinity();

// The probability a robust planner plans for: strictly between 0 and 1.
void declare_probability(ParamSet& ps, const char* help, double& p) {
  ps.add_double("probability", help, 0, 1, [&p] { return p; }, [&p](double v) {
    if (!(v > 0 && v < 1)) {
      throw std::invalid_argument("probability must be strictly between 0 and 1, got " + ParamSet::number_text(v));
    }
    p = v;
  });
}

// The noise model: the robot's (CONTRACT "Odometry noise model") unless a parameter overrides
// a value. NaN: the robot's.
struct NoiseOverrides {
  double sigma_d = std::nan(""), sigma_drift = std::nan(""), sigma_rot = std::nan("");
  std::optional<std::array<double, 3>> initial_sigma;

  [[nodiscard]] geometry::Odometry apply(geometry::Odometry odo) const {
    if (!std::isnan(sigma_d)) odo.sigma_d = sigma_d;
    if (!std::isnan(sigma_drift)) odo.sigma_drift = sigma_drift;
    if (!std::isnan(sigma_rot)) odo.sigma_rot = sigma_rot;
    if (initial_sigma) odo.initial_sigma = *initial_sigma;
    return odo;
  }
};

void declare_noise(ParamSet& ps, NoiseOverrides& n) {
  const auto sigma = [&ps](const char* name, const char* help, double& v) {
    ps.add_double(name, help, 0, kInf, [&v] { return v; }, [&v](double x) { v = x; });
  };
  sigma("sigma_d", "m per sqrt(m) of driving (nan: the robot's)", n.sigma_d);
  sigma("sigma_drift", "rad per sqrt(m) of driving (nan: the robot's)", n.sigma_drift);
  sigma("sigma_rot", "rad per sqrt(rad) of rotation (nan: the robot's)", n.sigma_rot);
  ps.add_text(
      "initial_sigma", "sx,sy,stheta: the pose error at start and at relocalisations (empty: the robot's)",
      [&n] {
        if (!n.initial_sigma) return std::string();
        return ParamSet::number_text((*n.initial_sigma)[0]) + "," + ParamSet::number_text((*n.initial_sigma)[1]) + "," +
               ParamSet::number_text((*n.initial_sigma)[2]);
      },
      [&n](const std::string& text) {
        std::array<double, 3> v{};
        std::size_t start = 0;
        for (std::size_t i = 0; i < 3; ++i) {
          const std::size_t end = i < 2 ? text.find(',', start) : text.size();
          const char* first = text.data() + start;
          const char* last = text.data() + (end == std::string::npos ? text.size() : end);
          const auto res = std::from_chars(first, last, v[i]);
          if (end == std::string::npos || res.ec != std::errc() || res.ptr != last || !std::isfinite(v[i]) || v[i] < 0) {
            throw std::invalid_argument("initial_sigma must be three finite numbers >= 0 (sx,sy,stheta), got " + text);
          }
          start = end + 1;
        }
        n.initial_sigma = v;
      });
}

nlohmann::ordered_json grid_json(const cspace::BuiltModel& built) {
  return {{"side", built.grid.side()}, {"resolution", built.grid.resolution}};
}

// ---- mvn-robust ----

class RobustPlanner final : public planners::Planner {
 public:
  RobustPlanner() : Planner("mvn-robust") {
    ParamSet& ps = params();
    declare_probability(ps, "the whole-path success probability to certify", options_.probability);
    declare_noise(ps, noise_);
    ps.add_int("k_rule", "0: per-pose chi-square k (the paper's), 1: union bound over the tracks", 0, 1,
               [this] { return options_.k_rule == KRule::Paper ? 0.0 : 1.0; },
               [this](double v) { options_.k_rule = v == 0 ? KRule::Paper : KRule::UnionBound; });
    ps.add_bool("certify", "1: certify the claim by Monte Carlo; 0: a path without a claim",
                [this] { return options_.certify; }, [this](bool v) { options_.certify = v; });
    ps.add_int("certificate_runs", "Monte Carlo runs of the certificate (at least)", 100, 100000,
               [this] { return static_cast<double>(options_.certificate_runs); },
               [this](double v) { options_.certificate_runs = static_cast<uint64_t>(v); });
    ps.add_int("seed", "the certificate's seed", 0, 1e15, [this] { return static_cast<double>(options_.seed); },
               [this](double v) { options_.seed = static_cast<uint64_t>(v); });
    ps.add_int("max_rounds", "rounds of the relocalisation step (place, certify); the error is split over 1 + max_rounds tests", 1, 20, [this] { return static_cast<double>(options_.max_rounds); },
               [this](double v) { options_.max_rounds = static_cast<int>(v); });
    ps.add_double("max_piece", "longest drive piece between two ellipses of a track (m)", 0.05, 10,
                  [this] { return options_.max_piece; }, [this](double v) { options_.max_piece = v; });
    ps.add_int("profile_runs", "Monte Carlo runs per segment profile of the relocalisation step (first round)", 16, 100000,
               [this] { return static_cast<double>(options_.profile_runs); },
               [this](double v) { options_.profile_runs = static_cast<uint64_t>(v); });
    ps.add_int("max_profile_runs", "a placement short of its target is made again with up to this many runs per profile", 16, 1000000,
               [this] { return static_cast<double>(options_.max_profile_runs); },
               [this](double v) { options_.max_profile_runs = static_cast<uint64_t>(v); });
    ps.add_int("placement", "how the relocalisation step estimates a segment's failure: 0 Monte Carlo profiles only; 1 the covariance estimate first, the profiles once a certificate refuses its placement or it finds none",
               0, 1, [this] { return options_.placement == Placement::MonteCarloProfiles ? 0.0 : 1.0; },
               [this](double v) { options_.placement = v == 0 ? Placement::MonteCarloProfiles : Placement::CovarianceEstimate; });
    ps.add_bool("centre_positions", "1: move rotation positions with little clearance away from obstacles before placing relocalisations (an extension); 0: off",
                [this] { return options_.centre_positions; }, [this](bool v) { options_.centre_positions = v; });
    ps.add_double("centre_below", "centre_positions moves only positions whose motions keep less clearance than this (m)", 0, 100,
                  [this] { return options_.centre_below; }, [this](double v) { options_.centre_below = v; });
    ps.add_double("step2_horizon", "step 2 checks tracks with the error of at most this much travel (m)", 0.5, 1e6,
                  [this] { return options_.step2_horizon; }, [this](double v) { options_.step2_horizon = v; });
    ps.add_double("split_spacing", "drives longer than twice this (m) offer a relocalisation every split_spacing", 0.2, 1000,
                  [this] { return options_.split_spacing; }, [this](double v) { options_.split_spacing = v; });
    // Step 1 is turn-points+mvn: every parameter of the window search and the turn-point layer.
    planners::declare_parameters(ps, options_.mvn);
  }
  [[nodiscard]] planners::PlannerTraits traits() const override {
    // Isolated with its own time limit (300 s unless the suite sets one): the certificate's cost
    // grows with the route's length. The child is killed only 10 s after it.
    return {.isolate = true, .deterministic = true, .reference = false, .uses_model = true,
            .kill_margin_s = 10, .own_time_limit_s = 300};
  }
  // The model and the exact checker of the certificate (built once per workspace; the command
  // line and the harness call this before the query's clock starts; model time).
  void prepare(planners::Workspace& ws) const override {
    (void)ws.cache();
    (void)validation::workspace_world(ws);
  }
  [[nodiscard]] planners::Result solve(planners::Workspace& ws, const planners::Query& q,
                                       const planners::StopCondition& stop) const override {
    RobustOptions options = options_;
    const geometry::Odometry odo = noise_.apply(ws.robot().odometry());
    options.noise = odo;
    const cspace::BuiltModel& built = ws.model();
    const planners::ModelCache& cache = ws.cache();
    const validation::WorkspaceWorld& world = validation::workspace_world(ws);
    options.mvn.limits.stop = stop;
    const auto t0 = std::chrono::steady_clock::now();
    RobustResult r = plan_robust(cache, *world.world, q.start, q.goal, options);
    planners::Result out;
    out.time_total_s = ms_since(t0) / 1000;
    out.model_ms = ws.model_ms() + world.build_ms;
    // A claim below 0.001 is no claim: no path. certify = 0: a path without a claim. A path the
    // time limit ended keeps the claim it certified (timeout, with the path).
    const bool claim_ok = !options.certify || r.claimed_probability >= 0.001;
    out.status = r.solved() && !claim_ok ? PlanStatus::NoPath : r.status;
    const bool solved = out.status == PlanStatus::Solved;
    out.detail = solved                         ? (r.message.empty() ? (r.certified ? "certified" : "not certified") : r.message)
                 : r.status == PlanStatus::Timeout ? r.message
                 : r.solved()                      ? "no claim: the certified success probability is below 0.001"
                 : r.message.empty()               ? "no path"
                                                   : r.message;
    if ((solved || r.status == PlanStatus::Timeout) && claim_ok && !r.poses.empty()) {
      out.poses = r.poses;
      out.relocalize = r.relocalize;
      out.time_first_s = out.time_final_s = out.time_total_s;
      out.cost = r.stats.length_m;
      out.progress.emplace_back(out.time_total_s, r.stats.length_m);
      if (options.certify) out.claimed_probability = r.claimed_probability;
    }
    planners::RobustClaim claim;
    claim.requested_probability = options.probability;
    claim.claimed_probability = r.claimed_probability;
    claim.certified = r.certified;
    claim.relocalisations_added = r.stats.relocalisations;
    claim.intermediate_points = r.stats.intermediate_points;
    claim.waypoints_added = static_cast<int>(r.poses.size()) - static_cast<int>(r.stats.plain_poses);
    claim.drive_splits = r.stats.drive_splits;
    claim.replans = r.stats.replans;
    claim.risk_nodes = static_cast<int>(r.risk_nodes.size());
    claim.rounds = r.stats.rounds;
    claim.unresolved_tracks = r.stats.unresolved_tracks;
    claim.certificate_runs = r.stats.certificate.runs;
    claim.certificate_successes = r.stats.certificate.successes;
    claim.plain_time_s = r.stats.plain_ms / 1000;
    claim.plain_length_m = r.stats.plain_length_m;
    claim.certificate_s = r.stats.certificate_ms / 1000;
    claim.odometry = odo;
    out.robust = claim;
    auto& st = out.stats;
    st["planner"] = "mvn-robust";
    st["time_ms"] = r.stats.time_ms;
    st["model_ms"] = ws.model_ms();
    st["requested_probability"] = options.probability;
    st["claimed_probability"] = r.claimed_probability;
    st["robust"] = robust_stats_json(r);
    st["rotations"] = r.plain.stats.rotations;
    st["grid"] = grid_json(built);
    st["sectors"] = built.frame.sectors;
    if (!r.message.empty()) st["message"] = r.message;
    if (!solved) st["reason"] = out.detail;
    out.plan_stats = r.plain.stats;
    out.extra = std::move(r);
    return out;
  }

 private:
  RobustOptions options_{};
  NoiseOverrides noise_;
};

// ---- mvn-robust-paper ----

class PaperRobustPlanner final : public planners::Planner {
 public:
  PaperRobustPlanner() : Planner("mvn-robust-paper") {
    ParamSet& ps = params();
    declare_probability(ps, "per pose: the ellipse holds the pose with this probability (nothing claimed for the path)",
                        options_.probability);
    declare_noise(ps, noise_);
    ps.add_int("max_iterations", "iterations of step 2", 1, 1e9,
               [this] { return static_cast<double>(options_.max_iterations); },
               [this](double v) { options_.max_iterations = static_cast<std::size_t>(v); });
    ps.add_int("max_replans", "risk-weighted re-plans (Case 2)", 0, 1000,
               [this] { return static_cast<double>(options_.max_replans); },
               [this](double v) { options_.max_replans = static_cast<int>(v); });
    ps.add_int("max_intermediate_per_motion", "intermediate points tried per motion", 0, 1000,
               [this] { return static_cast<double>(options_.max_intermediate_per_motion); },
               [this](double v) { options_.max_intermediate_per_motion = static_cast<int>(v); });
    // Step 1 is mvn: its declared parameters only.
    planners::declare_parameters(ps, options_.mvn, {.turns = false, .windows = true, .switches = false});
  }
  [[nodiscard]] planners::PlannerTraits traits() const override {
    // Isolated: one track check on a long route can outlast the time limit (it is asked between
    // checks), so the child is killed 10 s after it and the run recorded as a timeout.
    return {.isolate = true, .deterministic = true, .reference = false, .uses_model = true, .kill_margin_s = 10};
  }
  [[nodiscard]] planners::Result solve(planners::Workspace& ws, const planners::Query& q,
                                       const planners::StopCondition& stop) const override {
    PaperRobustOptions options = options_;
    const geometry::Odometry odo = noise_.apply(ws.robot().odometry());
    options.noise = odo;
    options.stop = stop;
    const cspace::BuiltModel& built = ws.model();
    const planners::ModelCache& cache = ws.cache();
    const auto t0 = std::chrono::steady_clock::now();
    PaperRobustResult r = plan_robust_paper(cache, q.start, q.goal, options);
    planners::Result out;
    out.time_total_s = ms_since(t0) / 1000;
    out.model_ms = ws.model_ms();
    out.status = as_plan_status(r.status, r.has_path());
    const bool solved = out.status == PlanStatus::Solved;
    out.detail = solved ? std::string(to_string(r.status)) + (r.message.empty() ? std::string() : ": " + r.message)
                 : r.message.empty() ? std::string("no path")
                                     : r.message;
    planners::RobustClaim claim;
    claim.requested_probability = options.probability;
    claim.claimed_probability = 0;  // nothing claimed
    claim.certified = false;
    claim.intermediate_points = r.stats.intermediate_points;
    claim.waypoints_added = static_cast<int>(r.poses.size()) - static_cast<int>(r.stats.plain_poses);
    claim.replans = r.stats.replans;
    claim.risk_nodes = static_cast<int>(r.risk_nodes.size());
    claim.unresolved_tracks = r.stats.final_blocked_tracks;
    claim.plain_time_s = r.stats.plain_ms / 1000;
    claim.plain_length_m = r.stats.plain_length_m;
    claim.odometry = odo;
    out.robust = claim;
    if (solved) {
      out.poses = r.poses;
      out.relocalize = r.relocalize;
      out.time_first_s = out.time_final_s = out.time_total_s;
      out.cost = r.stats.length_m;
      out.progress.emplace_back(out.time_total_s, r.stats.length_m);
      planners::measure_path(r.poses, out.plan_stats);
    }
    out.plan_stats.planner = "mvn-robust-paper";
    out.plan_stats.time_ms = r.stats.time_ms;
    auto& st = out.stats;
    st["planner"] = "mvn-robust-paper";
    st["outcome"] = planners::to_string(out.status);
    st["time_ms"] = r.stats.time_ms;
    st["model_ms"] = ws.model_ms();
    nlohmann::ordered_json cases;
    for (int c = 0; c < 5; ++c) cases[to_string(static_cast<PaperCase>(c))] = r.stats.cases[c];
    st["robust_paper"] = {{"status", to_string(r.status)},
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
                          {"limit", to_string(r.limit)},
                          {"plain", {{"time_ms", r.stats.plain_ms}, {"length_m", r.stats.plain_length_m}}},
                          {"step2_ms", r.stats.step2_ms}};
    st["grid"] = grid_json(built);
    st["sectors"] = built.frame.sectors;
    if (!r.message.empty()) st["message"] = r.message;
    if (!solved) st["reason"] = out.detail;
    out.extra = std::move(r);
    return out;
  }

 private:
  PaperRobustOptions options_{};
  NoiseOverrides noise_;
};

}  // namespace

nlohmann::ordered_json robust_stats_json(const RobustResult& r) {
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
  j["positions_moved"] = s.positions_moved;
  j["centring_ms"] = s.centring_ms;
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
                      {"lower_bound", s.certificate.lower_bound},
                      {"error", s.certificate.alpha},
                      {"looks", s.certificate.looks},
                      {"look_error", s.certificate.look_error},
                      {"seed", s.certificate.seed},
                      {"rounds", s.rounds},
                      {"tests", s.tests}};
  nlohmann::ordered_json segments = nlohmann::ordered_json::array();
  for (const auto& e : s.segments) segments.push_back({{"from", e.from}, {"to", e.to}, {"estimated_success", e.success}});
  j["relocalisation"] = {{"rounds", s.rounds},
                         {"placed_by", s.rounds == 0 ? "none" : s.placed_by_covariance ? "covariance estimate" : "monte carlo profiles"},
                         {"covariance_estimates", s.covariance_profiles},
                         {"profiles", s.profiles},
                         {"profile_runs", s.profile_runs},
                         {"estimated_success", s.estimated_success},
                         {"one_per_turn_count", s.relocalisations_one_per_turn},
                         {"segments", segments},
                         {"time_ms", s.relocalisation_ms}};
  j["plain"] = {{"time_ms", s.plain_ms}, {"length_m", s.plain_length_m}, {"poses", s.plain_poses}};
  j["robust_length_m"] = s.length_m;
  j["length_overhead"] = s.plain_length_m > 0 ? s.length_m / s.plain_length_m - 1.0 : 0.0;
  j["waypoints_added"] = static_cast<long long>(r.poses.size()) - static_cast<long long>(s.plain_poses);
  j["step2_ms"] = s.robust_ms;
  j["replan_ms"] = s.replan_ms;
  j["relocalisation_ms"] = s.relocalisation_ms;
  j["certificate_ms"] = s.certificate_ms;
  return j;
}

void add_planners(planners::Registry& registry) {
  registry.add({"mvn-robust",
                "extended section 8: tracks checked as in 8.3, then the fewest relocalisations the claim needs, the whole-path "
                "probability certified by Monte Carlo",
                [] { return std::make_unique<RobustPlanner>(); }});
  registry.add({"mvn-robust-paper",
                "paper section 8 as written: relocalise at start and goal only, Cases 1-3, risk-weighted re-plan; "
                "certifies nothing",
                [] { return std::make_unique<PaperRobustPlanner>(); }});
}

}  // namespace mvnplan::robust
