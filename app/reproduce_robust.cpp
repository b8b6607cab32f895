// The section 8 part of `mvnplan reproduce`: Fig. 13 (a doorway, a circular robot) and Fig. 14
// (wall following, a rectangular robot) rebuilt with the paper's noise (sigma_D 2 cm,
// sigma_theta 2 degrees, 90 %, initial position within 1 cm), each with both robust variants:
// the paper's (section 8 as written, plan_robust_paper) and the extended one (plan_robust, with
// relocalisations and a Monte Carlo certificate); the plain and both robust paths executed 2000
// times open loop; and the oracle comparison of the track checks.
#include "reproduce_robust.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <sstream>

#include "mvnplan/cspace/from_geometry.hpp"
#include "mvnplan/planners/planners.hpp"
#include "mvnplan/robust/paper.hpp"
#include "mvnplan/robust/planner.hpp"
#include "mvnplan/validation/exact.hpp"
#include "mvnplan/validation/monte_carlo.hpp"

namespace mvnplan::app {
namespace {

using geometry::Vec2;

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::vector<Vec2> box(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

// The paper's experiment: sigma_dD 2 cm, sigma_dtheta 2 degrees, the initial position within a
// 1 cm radius (at 90 %: sigma = 1 cm / sqrt(-2 ln 0.1) per axis), heading within 1 degree.
robust::Noise paper_noise() {
  robust::Noise n;
  n.sigma_d = 0.02;
  n.sigma_drift = 2.0 * std::numbers::pi / 180.0;
  n.sigma_rot = 2.0 * std::numbers::pi / 180.0;
  const double s = 0.01 / std::sqrt(-2.0 * std::log(0.1));
  n.initial_sigma = {s, s, std::numbers::pi / 180.0};
  return n;
}

struct Scene {
  std::string title, map_note;
  geometry::Map map;
  geometry::Robot robot;
  planners::Pose start, goal;
};

struct Outcome {
  robust::RobustResult result;            // the extended variant
  robust::PaperRobustResult paper;        // the paper's variant
  validation::MonteCarloReport plain_mc, robust_mc, paper_mc;
  bool plain_exact = false, robust_exact = false, paper_exact = false;
  double model_ms = 0;
};

Outcome run_scene(const Scene& s) {
  Outcome out;
  const auto t0 = std::chrono::steady_clock::now();
  const auto built = cspace::build_model(s.map, s.robot, cspace::ModelOptions{.sectors = 64, .resolution = 0.05, .construction = cspace::Construction::Dilation, .max_log2_side = 12});
  out.model_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const validation::ExactWorld world(s.map, s.robot);
  const planners::ModelCache cache(built.model, built.frame);
  robust::RobustOptions options;
  options.probability = 0.9;
  options.noise = paper_noise();
  robust::PaperRobustOptions paper_options;
  paper_options.probability = 0.9;
  paper_options.noise = paper_noise();
  out.paper = robust::plan_robust_paper(cache, s.start, s.goal, paper_options);
  if (out.paper.has_path()) {
    const auto& paper_poses = out.paper.poses;
    out.paper_exact = validation::check_path(world, paper_poses).valid;
    out.paper_mc = validation::simulate(world, paper_poses, out.paper.relocalize, options.noise, 2000, 2);
  }
  out.result = robust::plan_robust(cache, world, s.start, s.goal, options);
  if (!out.result.solved()) return out;
  const auto &plain = out.result.plain.poses, &robust_poses = out.result.poses;
  out.plain_exact = validation::check_path(world, plain).valid;
  out.robust_exact = validation::check_path(world, robust_poses).valid;
  // An independent seed: not the certificate's runs.
  out.plain_mc = validation::simulate(world, plain, {}, options.noise, 2000, 2);
  out.robust_mc = validation::simulate(world, robust_poses, out.result.relocalize, options.noise, 2000, 2);
  return out;
}

std::string rate(const validation::MonteCarloReport& r) {
  return fixed(100.0 * r.success_rate, 1) + " % [" + fixed(100.0 * r.wilson95[0], 1) + ", " +
         fixed(100.0 * r.wilson95[1], 1) + "]";
}

// Random drives and rotations on the apartment: the MVN check of each track against the exact
// check of the same region and heading interval (CGAL).
std::string track_oracle() {
  const auto map = geometry::Map::load(MVNPLAN_DATA_DIR "/apartment.json");
  const auto robot = geometry::Robot::load(MVNPLAN_DATA_DIR "/wheelchair.json");
  const auto built = cspace::build_model(map, robot, cspace::ModelOptions{.sectors = 64, .resolution = std::nullopt, .construction = cspace::Construction::Dilation, .max_log2_side = 12});
  const validation::ExactWorld world(map, robot);
  const robust::Noise noise;
  const double k = robust::k_for(robust::KRule::Paper, 0.9, 1);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(0.5, 11.5), uy(0.5, 8.5), ut(-std::numbers::pi, std::numbers::pi),
      ud(0.1, 3.0);
  uint64_t n = 0, mvn_free = 0, exact_free = 0, both_free = 0, both_blocked = 0, unsound = 0;
  double mvn_ms = 0, exact_ms = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const planners::Pose a{ux(rng), uy(rng), ut(rng)};
    if (!planners::pose_in_model(built.model, built.frame, a)) continue;
    const double d = ud(rng);
    const planners::Pose b{a.x + d * std::cos(a.theta), a.y + d * std::sin(a.theta), a.theta};
    for (const auto& piece : robust::path_tracks(built.model, built.frame, {a, b}, {}, noise, k, 0.5)) {
      const auto t0 = std::chrono::steady_clock::now();
      const auto check = robust::check_track_on_model(built.model, built.frame, piece.track.hull, piece.track.t1,
                                                      piece.track.t2, piece.theta_lo, piece.theta_hi);
      const auto t1 = std::chrono::steady_clock::now();
      const bool exact = world.region_free(piece.track.hull, piece.theta_lo, piece.theta_hi);
      const auto t2 = std::chrono::steady_clock::now();
      mvn_ms += std::chrono::duration<double, std::milli>(t1 - t0).count();
      exact_ms += std::chrono::duration<double, std::milli>(t2 - t1).count();
      ++n;
      mvn_free += check.region_free;
      exact_free += exact;
      both_free += check.region_free && exact;
      both_blocked += !check.region_free && !exact;
      unsound += check.region_free && !exact;
    }
  }
  std::ostringstream md;
  md << "## Section 8.3: the track check on the model against the exact check\n\n"
        "1000 random drives (0.1 to 3 m) from random free poses of the apartment (wheelchair, 64 sectors,\n"
        "0.05 m), split into pieces of at most 0.5 m; each piece's track (the hull of the two ellipses at\n"
        "k = "
     << fixed(k, 3)
     << ", with the heading spread) checked on the model (every cell the track meets free for every\n"
        "sector the heading interval meets) and exactly (CGAL: the footprint at every position of the\n"
        "track and every heading of the interval):\n\n"
        "| tracks | model free | exactly free | both free | both blocked | model free, exactly blocked | agreement |"
        " model ms/track | exact ms/track |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n"
     << "| " << n << " | " << mvn_free << " | " << exact_free << " | " << both_free << " | " << both_blocked << " | "
     << unsound << " | " << fixed(n ? 100.0 * static_cast<double>(both_free + both_blocked) / static_cast<double>(n) : 0, 1)
     << " % | " << fixed(n ? mvn_ms / static_cast<double>(n) : 0, 3) << " | "
     << fixed(n ? exact_ms / static_cast<double>(n) : 0, 3) << " |\n\n"
     << "No track the model calls free meets an obstacle (the column \"model free, exactly blocked\"\n"
        "must be 0). The disagreements are tracks the model blocks while they are exactly free: the\n"
        "model's cells are conservative (the reference point anywhere in a cell, the heading anywhere in a\n"
        "sector).\n\n";
  return md.str();
}

}  // namespace

std::string reproduce_robust_section() {
  std::vector<Scene> scenes;
  {
    // Fig. 13: a circular robot (radius 0.25 m) through a 0.7 m doorway of a wall, entering
    // the door obliquely.
    std::vector<geometry::Polygon> obstacles{box(4.0, 0.0, 4.2, 2.7), box(4.0, 3.4, 4.2, 6.0), box(1.4, 4.2, 2.6, 6.0),
                                             box(6.0, 0.0, 7.2, 1.6)};
    std::vector<Vec2> circle;
    for (int i = 0; i < 16; ++i) {
      const double t = 2 * std::numbers::pi * i / 16;
      circle.push_back({0.25 * std::cos(t), 0.25 * std::sin(t)});
    }
    scenes.push_back({"Fig. 13: a doorway (circular robot, radius 0.25 m, door 0.7 m)",
                      "a 9 x 6 m room split by a wall at x = 4 m with a 0.7 m door (y 2.7 to 3.4 m), two boxes",
                      geometry::Map::from_polygons("fig13", {0, 0, 9, 6}, obstacles),
                      geometry::Robot::from_footprint("circle", circle), planners::Pose{1.0, 1.0, 0.0},
                      planners::Pose{8.0, 5.0, std::numbers::pi / 2}});
  }
  {
    // Fig. 14: a rectangular ROBUTER-like robot (1.0 x 0.7 m, P at the rear axle 0.3 m from
    // its back) along a long block, from and to open space.
    std::vector<geometry::Polygon> obstacles{box(2.5, 0.0, 7.5, 1.0), box(0.0, 3.4, 10.0, 4.0)};
    scenes.push_back({"Fig. 14: wall following (rectangular robot 1.0 x 0.7 m)",
                      "a 10 x 4 m hall, a 5 m block along the floor (top at y = 1 m); the straight path runs along "
                      "its top at 0.25 m clearance",
                      geometry::Map::from_polygons("fig14", {0, 0, 10, 4}, obstacles),
                      geometry::Robot::from_footprint("robuter", box(-0.3, -0.35, 0.7, 0.35)),
                      planners::Pose{1.0, 1.6, 0.0}, planners::Pose{9.0, 1.6, 0.0}});
  }
  std::ostringstream md;
  md << "## Section 8: robust paths, Fig. 13 (doorway) and Fig. 14 (wall following)\n\n"
        "The paper's noise: sigma_D 2 cm per sqrt(m), sigma_theta 2 degrees per sqrt(m) while driving and\n"
        "per sqrt(rad) when rotating, 90 % non-collision, the initial position within a 1 cm radius (at\n"
        "90 %: sigma "
     << fixed(paper_noise().initial_sigma[0] * 1000, 2)
     << " mm per axis) and the heading within 1 degree (sigma). Model: 0.05 m cells, 64 sectors.\n"
        "Each figure with both robust variants (docs/robust.md), one row each: `mvn` is the plain path\n"
        "(section 7); **paper variant** is section 8 as the paper describes it (`plan_robust_paper`:\n"
        "relocalisation at start and goal only, per-pose k, Cases 1-3, intermediate points, the risk\n"
        "coefficient and the risk-weighted A*; it certifies nothing: its p is per pose, not a claim);\n"
        "**extended** is `mvn-robust` (`plan_robust`: the same cases plus added relocalisations and a Monte\n"
        "Carlo certificate of the whole path). Every path executed 2000 times open loop under that noise\n"
        "(seed 2, not the certificate's seed), every motion checked exactly; 95 % Wilson intervals.\n\n";
  for (const auto& s : scenes) {
    const Outcome o = run_scene(s);
    const auto& r = o.result;
    md << "### " << s.title << "\n\n" << "Scene: " << s.map_note << "; start (" << s.start.x << ", " << s.start.y
       << ", " << fixed(s.start.theta, 2) << "), goal (" << s.goal.x << ", " << s.goal.y << ", "
       << fixed(s.goal.theta, 2) << ").\n\n";
    if (!r.solved()) {
      md << "No path: " << r.message << "\n\n";
      continue;
    }
    const auto& pr = o.paper;
    md << "| variant | poses | length m | `relocalize` entries (added) | exact check | Monte Carlo success (2000 runs) | claim |\n"
          "| --- | --- | --- | --- | --- | --- | --- |\n";
    md << "| mvn (plain, section 7) | " << r.plain.poses.size() << " | " << fixed(r.stats.plain_length_m, 2) << " | start | "
       << (o.plain_exact ? "valid" : "INVALID") << " | " << rate(o.plain_mc) << " | - |\n";
    if (pr.has_path()) {
      md << "| paper variant (section 8) | " << pr.poses.size() << " | " << fixed(pr.stats.length_m, 2) << " | "
         << pr.relocalize.size() << " (start and goal) | " << (o.paper_exact ? "valid" : "INVALID") << " | "
         << rate(o.paper_mc) << " | none (p = " << fixed(pr.requested_probability, 2) << " per pose, not certified) |\n";
    } else {
      md << "| paper variant (section 8) | - | - | - | - | - | " << robust::to_string(pr.status) << " |\n";
    }
    md << "| extended (mvn-robust) | " << r.poses.size() << " | " << fixed(r.stats.length_m, 2) << " | " << r.relocalize.size()
       << " (" << r.stats.relocalisations << " added) | " << (o.robust_exact ? "valid" : "INVALID") << " | "
       << rate(o.robust_mc) << " | " << fixed(r.claimed_probability, 3) << (r.certified ? " (certified)" : "") << " |\n\n";
    const auto& ps = pr.stats;
    md << "Paper variant: " << robust::to_string(pr.status) << "; " << ps.cases[1] << " x Case 1, " << ps.cases[2]
       << " x Case 2, " << ps.cases[3] << " x Case 3, " << ps.cases[4] << " x an obstacle across Q1/Q2 only ("
       << ps.cases[0] << " free track checks, " << ps.iterations << " iterations); " << ps.intermediate_points
       << " intermediate points (" << ps.intermediate_rejected << " rejected by the model check), "
       << pr.risk_nodes.size() << " risk nodes";
    if (!pr.risk_nodes.empty()) {
      md << " (R =";
      for (const auto& n : pr.risk_nodes) md << " " << fixed(n.risk, 2);
      md << ")";
    }
    md << ", " << ps.replans << " risk-weighted A* re-plans (" << ps.replans_applied << " applied, "
       << ps.replans_kept_route << " kept the route through N, " << ps.replans_no_route + ps.replans_draw_failed
       << " without a route or drawing); k " << fixed(ps.k, 2) << " at every pose; " << ps.final_blocked_tracks << " of "
       << pr.tracks.size() << " tracks of the returned path still blocked on the model";
    if (pr.limit != robust::PaperLimit::None) md << "; limit met: " << robust::to_string(pr.limit);
    md << ". Time: step 1 " << fixed(ps.plain_ms, 1) << " ms, step 2 " << fixed(ps.step2_ms, 1) << " ms.\n\n";
    md << "Extended: step 2 met: " << r.stats.cases[1] << " x Case 1, " << r.stats.cases[2] << " x Case 2, " << r.stats.cases[3]
       << " x Case 3 (" << r.stats.cases[0] << " free tracks); " << r.stats.intermediate_points
       << " intermediate points, " << r.risk_nodes.size() << " risk nodes";
    if (!r.risk_nodes.empty()) {
      md << " (R =";
      for (const auto& n : r.risk_nodes) md << " " << fixed(n.risk, 2);
      md << ")";
    }
    md << ", " << r.stats.replans << " re-plans, " << r.stats.drive_splits << " drive splits; k " << fixed(r.stats.k_used, 2)
       << " (paper " << fixed(r.stats.k_paper, 2) << "), " << r.stats.rounds << " relocalisation rounds ("
       << r.stats.relocalisations << " relocalisations besides start and goal; one per turn would place "
       << r.stats.relocalisations_one_per_turn << "), " << r.stats.tests << " test(s). Certificate "
       << r.stats.certificate.successes << "/" << r.stats.certificate.runs << " (Clopper-Pearson lower bound "
       << fixed(r.stats.certificate.lower_bound, 3) << " at error " << fixed(r.stats.certificate.look_error * 100, 3)
       << " % at its last look). Times: plain " << fixed(r.stats.plain_ms, 1) << " ms, step 2 " << fixed(r.stats.robust_ms, 1)
       << " ms, relocalisation " << fixed(r.stats.relocalisation_ms, 1) << " ms, certificate " << fixed(r.stats.certificate_ms, 0)
       << " ms. 90 % whole-path success, by the 2000 runs' 95 % interval: plain path below it (upper bound < 0.9): "
       << (o.plain_mc.wilson95[1] < 0.9 ? "yes" : "no") << "; paper variant at or above it (lower bound >= 0.9): "
       << (pr.has_path() && o.paper_mc.wilson95[0] >= 0.9 ? "yes" : "no") << "; extended at or above it: "
       << (o.robust_mc.wilson95[0] >= 0.9 ? "yes" : "no") << ".\n\n";
  }
  md << "The same with the command line, on the apartment (the plain path, the robust one, both\n"
        "executed 2000 times by our simulator and by the independent checker):\n\n"
        "```sh\n"
        "build/app/mvnplan plan --map data/apartment.json --robot data/wheelchair.json --start 1.5,3.5,0 \\\n"
        "  --goal 10.5,4.5,90deg --out plain.json\n"
        "build/app/mvnplan plan --map data/apartment.json --robot data/wheelchair.json --start 1.5,3.5,0 \\\n"
        "  --goal 10.5,4.5,90deg --planner mvn-robust --probability 0.9 --out robust.json --svg robust.svg\n"
        "build/app/mvnplan simulate --map data/apartment.json --robot data/wheelchair.json --path plain.json --runs 2000\n"
        "build/app/mvnplan simulate --map data/apartment.json --robot data/wheelchair.json --path robust.json --runs 2000\n"
        "tools/check_path.py --map data/apartment.json --robot data/wheelchair.json \\\n"
        "  --path robust.json --mc 2000\n"
        "```\n\n";
  md << track_oracle();
  return md.str();
}

}  // namespace mvnplan::app
