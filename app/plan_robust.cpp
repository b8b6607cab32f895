// `mvnplan plan --planner mvn-robust` (paper section 8.3): the robust path with its
// `uncertainty` and `relocalize` fields (CONTRACT.md), statistics and picture.
#include "plan_robust.hpp"

#include <chrono>
#include <cmath>
#include <iostream>

#include "mvnplan/validation/exact.hpp"
#include "output.hpp"
#include "path_io.hpp"

namespace mvnplan::app {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::string short_number(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

robust::RobustOptions robust_options(const PlanOptions& o, const geometry::Odometry& odo) {
  if (!(o.probability > 0 && o.probability < 1)) {
    throw geometry::InputError("command line", "--probability",
                               "must be strictly between 0 and 1, got " + std::to_string(o.probability));
  }
  robust::RobustOptions r;
  r.probability = o.probability;
  r.noise.sigma_d = odo.sigma_d;
  r.noise.sigma_drift = odo.sigma_drift;
  r.noise.sigma_rot = odo.sigma_rot;
  r.noise.initial_sigma = odo.initial_sigma;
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
    } else if (!planners::set_parameter(r.mvn, name, value)) {
      throw geometry::InputError("command line", "--param", "unknown parameter '" + name + "' of mvn-robust");
    }
  }
  return r;
}

void draw_robust(Svg& svg, const cspace::GridFrame& frame, const cspace::Model& model, const robust::RobustResult& r) {
  svg.begin_group("robust-tracks");
  for (const auto& t : r.tracks) {
    const bool free = t.result == robust::TrackCase::Free;
    svg.polygon(t.track.hull, free ? "fill:#3a3;fill-opacity:0.10;stroke:#3a3;stroke-width:0.6"
                                   : "fill:#e33;fill-opacity:0.18;stroke:#c00;stroke-width:0.8");
  }
  svg.end_group();
  svg.begin_group("robust-ellipses");
  for (const auto& t : r.tracks) svg.polygon(t.to.outer_polygon(32), "fill:none;stroke:#237;stroke-width:0.8");
  svg.end_group();
  svg.begin_group("risk-nodes");
  for (const auto& n : r.risk_nodes) {
    if (n.code < model.codes.size()) draw_code_xy(svg, frame, model.codes[n.code], "fill:#f80;fill-opacity:0.35;stroke:#c60;stroke-width:1.5");
  }
  svg.end_group();
  svg.begin_group("intermediate-points");
  for (const auto& p : r.intermediate_points) svg.circle(p, 6, "fill:#a0f;stroke:#505;stroke-width:1.5");
  svg.end_group();
  svg.begin_group("relocalisations");
  for (int i : r.relocalize) {
    const auto& p = r.poses[static_cast<std::size_t>(i)];
    svg.circle({p.x, p.y}, 4, "fill:none;stroke:#08c;stroke-width:2");
  }
  svg.end_group();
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
  j["drive_splits"] = s.drive_splits;
  j["unresolved_tracks"] = s.unresolved_tracks;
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

int run_plan_robust(const PlanOptions& o, const geometry::Map& map, const geometry::Robot& robot,
                    const geometry::Pose& start, const geometry::Pose& goal) {
  geometry::Odometry odo = robot.odometry();
  apply_noise_flags(o.noise, odo);
  const robust::RobustOptions options = robust_options(o, odo);
  const auto t0 = std::chrono::steady_clock::now();
  const cspace::BuiltModel built = cspace::build_model(map, robot, model_options(o.common));
  const double model_ms = ms_since(t0);
  const validation::ExactWorld world(map, robot);
  const planners::ModelCache cache(built.model, built.frame);
  const robust::RobustResult r =
      robust::plan_robust(cache, world, {start.x, start.y, start.theta}, {goal.x, goal.y, goal.theta}, options);
  const auto describe = [&](const char* flag, const geometry::Pose& p) {
    return geometry::InputError("command line", flag,
                                "(" + std::to_string(p.x) + ", " + std::to_string(p.y) + ", " + std::to_string(p.theta) +
                                    ") is not inside the free configuration model (the robot there would touch an "
                                    "obstacle or leave the map, at this resolution and sector count)");
  };
  if (r.status == planners::PlanStatus::StartInvalid) throw describe("--start", start);
  if (r.status == planners::PlanStatus::GoalInvalid) throw describe("--goal", goal);
  // A claim below 0.001 is no claim: reported as no path.
  const bool solved = r.solved() && r.claimed_probability >= 0.001;
  PathDoc doc;
  doc.status = solved ? "solved" : "no_path";
  if (solved) {
    for (const auto& p : r.poses) doc.poses.push_back({p.x, p.y, p.theta});
    doc.relocalize = r.relocalize;
    doc.uncertainty = Uncertainty{r.claimed_probability, odo};
  }
  auto& st = doc.stats;
  st["planner"] = "mvn-robust";
  st["time_ms"] = r.stats.time_ms;
  st["model_ms"] = model_ms;
  st["requested_probability"] = o.probability;
  st["claimed_probability"] = r.claimed_probability;
  st["robust"] = robust_stats_json(r);
  st["rotations"] = r.plain.stats.rotations;
  st["grid"] = {{"side", built.grid.side()}, {"resolution", built.grid.resolution}};
  st["sectors"] = built.frame.sectors;
  if (!r.message.empty()) st["message"] = r.message;
  write_file_atomically(o.out, path_json(doc));
  if (!o.svg.empty()) {
    Svg svg(map.bounds());
    std::vector<geometry::Pose> drawn;
    for (const auto& p : r.poses) drawn.push_back({p.x, p.y, p.theta});
    draw_plan(svg, map, robot, built, drawn, start, goal);
    draw_robust(svg, built.frame, built.model, r);
    svg.caption(map.name() + ", " + robot.name() + ", mvn-robust: " + doc.status + ", claimed p = " +
                short_number(r.claimed_probability, 3) + " (requested " + short_number(o.probability, 3) +
                "), certificate " + std::to_string(r.stats.certificate.successes) + "/" +
                std::to_string(r.stats.certificate.runs));
    svg.caption("cases 1/2/3: " + std::to_string(r.stats.cases[1]) + "/" + std::to_string(r.stats.cases[2]) + "/" +
                std::to_string(r.stats.cases[3]) + ", intermediate points " +
                std::to_string(r.stats.intermediate_points) + ", risk nodes " + std::to_string(r.risk_nodes.size()) +
                ", relocalisations " + std::to_string(r.relocalize.size()) + ", k " + short_number(r.stats.k_used, 2) +
                (reproducible_output() ? std::string() : ", " + short_number(r.stats.time_ms, 1) + " ms"));
    write_file_atomically(o.svg, svg.str());
  }
  std::cout << "mvnplan plan: " << doc.status << " with mvn-robust, " << r.poses.size() << " poses, "
            << r.relocalize.size() << " relocalisations, claimed p " << r.claimed_probability << " (certificate "
            << r.stats.certificate.successes << "/" << r.stats.certificate.runs << "), query " << r.stats.time_ms
            << " ms, model " << model_ms << " ms -> " << o.out << "\n";
  if (r.solved() && !r.certified && solved) {
    std::cerr << "mvnplan plan: the requested probability " << o.probability
              << " was not certified; the path claims the certified lower bound " << r.claimed_probability << "\n";
  }
  return solved ? 0 : 3;
}

}  // namespace mvnplan::app
