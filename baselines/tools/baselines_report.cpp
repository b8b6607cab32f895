// The numbers of docs/baselines.md: the cost of one validity check, and every space x planner on a
// few apartment queries (each run isolated in a child process). Markdown on stdout.
//
//   baselines_report [--time S] [--runs N] [--spaces a,b] [--planners a,b] [--checks N]
//                    [--motion-check swept|discrete] [--map M --robot R]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "mvnplan/baselines/baselines.hpp"
#include "mvnplan/baselines/lower_bound.hpp"
#include "mvnplan/baselines/turn_in_place.hpp"
#include "mvnplan/geometry/geometry.hpp"

namespace {

using mvnplan::geometry::Pose;
namespace bl = mvnplan::baselines;
using Clock = std::chrono::steady_clock;

struct Query {
  std::string name;
  Pose start;
  Pose goal;
};

// Apartment queries between rooms (data/apartment.json, data/wheelchair.json).
const std::vector<Query> kQueries = {
    {"kitchen-living", {1.2, 1.6, 0.0}, {9.5, 4.0, std::numbers::pi / 2}},
    {"bedroom-living", {3.5, 5.8, 0.0}, {6.5, 7.8, 0.0}},
    {"kitchen-bedroom", {1.0, 3.5, std::numbers::pi / 2}, {3.8, 5.6, 0.0}},
    {"bedroom-bathroom", {3.0, 5.6, std::numbers::pi}, {10.45, 6.4, std::numbers::pi / 2}},
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

std::string fmt(double v, const char* f = "%.3f") {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

double us_per(Clock::duration d, size_t n) {
  return std::chrono::duration<double, std::micro>(d).count() / static_cast<double>(std::max<size_t>(1, n));
}

std::string pct(uint64_t part, uint64_t whole) {
  return fmt(100.0 * static_cast<double>(part) / static_cast<double>(std::max<uint64_t>(1, whole)), "%.1f") +
         " %";
}

void measure_checks(const bl::BaselineWorld& world, size_t n) {
  const auto& b = world.map().bounds();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(b.xmin, b.xmax), uy(b.ymin, b.ymax),
      ut(-std::numbers::pi, std::numbers::pi);
  std::vector<Pose> poses(n);
  for (auto& p : poses) p = {ux(rng), uy(rng), ut(rng)};
  size_t free_fast = 0, free_exact = 0, agree = 0;
  world.checker().reset_stats();
  auto t0 = Clock::now();
  for (const auto& p : poses) free_fast += world.checker().pose_free(p);
  const auto fast_time = Clock::now() - t0;
  const auto stats = world.checker().stats();
  t0 = Clock::now();
  std::vector<char> exact(n);
  for (size_t i = 0; i < n; ++i) free_exact += (exact[i] = world.exact().pose_free(poses[i]));
  const auto exact_time = Clock::now() - t0;
  for (size_t i = 0; i < n; ++i) agree += (world.checker().pose_free(poses[i]) == (exact[i] != 0));
  t0 = Clock::now();
  size_t settled = 0;
  for (const auto& p : poses)
    settled += world.checker().pose_fast(p) || world.checker().pose_surely_blocked(p);
  const auto field_time = Clock::now() - t0;
  // Poses sampled only among free ones (what a planner's tree mostly holds).
  std::vector<Pose> free_poses;
  for (size_t i = 0; i < n; ++i) {
    if (exact[i]) free_poses.push_back(poses[i]);
  }
  world.checker().reset_stats();
  t0 = Clock::now();
  for (const auto& p : free_poses) (void)world.checker().pose_free(p);
  const auto fast_free_time = Clock::now() - t0;
  const auto free_stats = world.checker().stats();
  t0 = Clock::now();
  for (const auto& p : free_poses) (void)world.exact().pose_free(p);
  const auto exact_free_time = Clock::now() - t0;
  // turn_in_place motions between random free poses up to 1 m apart.
  std::vector<std::pair<Pose, Pose>> motions;
  std::uniform_real_distribution<double> ud(-1, 1);
  for (size_t i = 0; i < free_poses.size() && motions.size() < 2000; ++i) {
    const Pose& a = free_poses[i];
    motions.push_back({a, {a.x + ud(rng), a.y + ud(rng), ut(rng)}});
  }
  world.checker().reset_stats();
  t0 = Clock::now();
  size_t motions_free = 0;
  for (const auto& [a, c] : motions) motions_free += bl::tip::motion_free(world.checker(), a, c);
  const auto motion_time = Clock::now() - t0;
  const auto mstats = world.checker().stats();

  std::cout << "## Validity checks (" << n << " uniform random poses)\n\n";
  std::cout << "| check | us per call | settled by the field | agrees with exact |\n|---|---|---|---|\n";
  std::cout << "| FootprintChecker::pose_free, uniform poses | " << fmt(us_per(fast_time, n), "%.2f") << " | "
            << pct(stats.poses_fast, stats.poses) << " | " << agree << "/" << n << " |\n";
  std::cout << "| the two fields alone (accept or reject), uniform poses | "
            << fmt(us_per(field_time, n), "%.3f") << " | " << pct(settled, n) << " | - |\n";
  std::cout << "| ExactWorld::pose_free, uniform poses | " << fmt(us_per(exact_time, n), "%.2f")
            << " | - | - |\n";
  std::cout << "| FootprintChecker::pose_free, free poses | "
            << fmt(us_per(fast_free_time, free_poses.size()), "%.2f") << " | "
            << pct(free_stats.poses_fast, free_stats.poses) << " | - |\n";
  std::cout << "| ExactWorld::pose_free, free poses | "
            << fmt(us_per(exact_free_time, free_poses.size()), "%.2f") << " | - | - |\n";
  std::cout << "| tip::motion_free (turn, drive <= 1.4 m, turn) | "
            << fmt(us_per(motion_time, motions.size()), "%.2f") << " | rotation pieces "
            << pct(mstats.rotations_fast, mstats.rotations) << ", drive pieces "
            << pct(mstats.drives_fast, mstats.drives) << " | " << motions_free << "/" << motions.size()
            << " free |\n\n";
  std::cout << "Free share of uniform poses: " << pct(free_exact, n) << ". Field cell "
            << world.grid().spec.resolution << " m, side " << world.grid().side() << ".\n\n";
}

}  // namespace

int main(int argc, char** argv) {
  double time_limit = 1.0;
  int runs = 3;
  size_t checks = 100000;
  std::vector<std::string> spaces = mvnplan::baselines::space_names();
  std::vector<std::string> planners = {"RRTConnect", "RRTstar", "BITstar", "PRMstar", "BFMT"};
  std::string map_path = std::string(MVNPLAN_SOURCE_DIR) + "/data/apartment.json";
  std::string robot_path = std::string(MVNPLAN_SOURCE_DIR) + "/data/wheelchair.json";
  std::string motion_check = "swept";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--time")
      time_limit = std::stod(v);
    else if (k == "--runs")
      runs = std::stoi(v);
    else if (k == "--spaces")
      spaces = split(v);
    else if (k == "--planners")
      planners = split(v);
    else if (k == "--checks")
      checks = static_cast<size_t>(std::stoul(v));
    else if (k == "--map")
      map_path = v;
    else if (k == "--robot")
      robot_path = v;
    else if (k == "--motion-check")
      motion_check = v;
    else {
      std::cerr << "baselines_report: unknown option " << k << "\n";
      return 2;
    }
  }
  const auto map = mvnplan::geometry::Map::load(map_path);
  const auto robot = mvnplan::geometry::Robot::load(robot_path);
  auto t0 = Clock::now();
  const bl::BaselineWorld world(map, robot);
  const double build_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  std::cout << "# OMPL baselines on " << map.name() << " with " << robot.name() << "\n\n";
  std::cout << "World (raster, clearance field, two exact checkers) built in " << fmt(build_ms, "%.1f")
            << " ms.\n\n";
  if (checks > 0) measure_checks(world, checks);

  std::cout << "## Queries\n\n| query | start | goal | lower bound (m) |\n|---|---|---|---|\n";
  std::vector<double> bounds;
  for (const auto& q : kQueries) {
    bounds.push_back(bl::grid_lower_bound(world.grid(), q.start, q.goal));
    std::cout << "| " << q.name << " | " << q.start.x << ", " << q.start.y << ", "
              << fmt(q.start.theta, "%.2f") << " | " << q.goal.x << ", " << q.goal.y << ", "
              << fmt(q.goal.theta, "%.2f") << " | " << fmt(bounds.back()) << " |\n";
  }
  if (runs <= 0) return 0;
  std::cout << "\n## Runs (time limit " << time_limit << " s, seeds 1.." << runs
            << ", isolated, motion check " << motion_check << ")\n\n";
  std::cout
      << "| space | planner | success | other outcomes | first solution (ms, median) | length (m, median) | "
         "length / lower bound | cusps | rotations | turned (rad) "
         "|\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& space : spaces) {
    for (const auto& planner : planners) {
      int ok = 0, total = 0;
      std::vector<double> first, length, ratio, cusps, rotations, turned;
      std::map<std::string, int> statuses;
      for (size_t qi = 0; qi < kQueries.size(); ++qi) {
        for (int seed = 1; seed <= runs; ++seed) {
          bl::BaselineOptions o;
          o.space = space;
          o.planner = planner;
          o.time_limit_s = time_limit;
          o.seed = static_cast<uint64_t>(seed);
          o.motion_check = motion_check;
          const auto r = bl::plan_ompl_isolated(world, kQueries[qi].start, kQueries[qi].goal, o);
          ++total;
          ++statuses[r.exact && !r.valid_exact ? "invalid" : r.status];
          if (!r.success()) continue;
          ++ok;
          first.push_back(r.time_to_first_s * 1000);
          length.push_back(r.length_m);
          ratio.push_back(r.length_m / bounds[qi]);
          cusps.push_back(r.cusps);
          rotations.push_back(r.rotations);
          turned.push_back(r.turned_rad);
        }
      }
      std::string other;
      for (const auto& [s, c] : statuses) {
        if (s != "solved") other += (other.empty() ? "" : ", ") + s + " " + std::to_string(c);
      }
      std::cout << "| " << space << " | " << planner << " | " << ok << "/" << total << " | " << other << " | "
                << fmt(median(first), "%.1f") << " | " << fmt(median(length), "%.2f") << " | "
                << fmt(median(ratio), "%.3f") << " | " << fmt(median(cusps), "%.0f") << " | "
                << fmt(median(rotations), "%.0f") << " | " << fmt(median(turned), "%.2f") << " |\n";
      std::cout.flush();
    }
  }
  return 0;
}
