// Local refinement near tight spots (planners/refine.hpp, docs/narrow_passages.md): doors that
// leave the wheelchair a few centimetres each side are passed with the default settings, the
// paths pass the exact CGAL check and the independent checker, the windows stay local, and
// what the base model solves is answered by the base model alone.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "mvnplan/cspace/from_geometry.hpp"
#include "mvnplan/geometry/geometry.hpp"
#include "mvnplan/planners/refine.hpp"
#include "mvnplan/validation/exact.hpp"

namespace {

namespace fs = std::filesystem;
using namespace mvnplan;
using geometry::Vec2;
using Polygon = std::vector<Vec2>;

const std::string kData = std::string(MVNPLAN_SOURCE_DIR) + "/data";
const std::string kChecker = MVNPLAN_CHECKER;  // the project's independent checker (tools/)

Polygon rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

/// A wall at x in [wx, wx + 0.1] across the whole height h, with a door of width w centred at dy.
void wall_with_door(std::vector<Polygon>& obstacles, double wx, double h, double dy, double w) {
  obstacles.push_back(rect(wx, 0, wx + 0.1, dy - w / 2));
  obstacles.push_back(rect(wx, dy + w / 2, wx + 0.1, h));
}

struct Outcome {
  planners::RefinedPlan plan;
  validation::PathReport exact;
  bool independent = false;
  std::string independent_output;
};

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("mvnplan_refine_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The independent checker on a path, writing the map as mvnplan-map/1 JSON.
bool independent_check(const geometry::Map& map, const std::vector<planners::Pose>& poses, const std::string& tag,
                       std::string& output) {
  const fs::path dir = temp_dir();
  const fs::path map_file = dir / (tag + "_map.json"), path_file = dir / (tag + "_path.json"),
                 report = dir / (tag + "_report.txt");
  {
    std::ofstream m(map_file);
    char buf[128];
    m << R"({"format": "mvnplan-map/1", "bounds": [)";
    const auto& b = map.bounds();
    std::snprintf(buf, sizeof buf, "%.17g, %.17g, %.17g, %.17g", b.xmin, b.ymin, b.xmax, b.ymax);
    m << buf << R"(], "obstacles": [)";
    for (size_t k = 0; k < map.obstacles().size(); ++k) {
      m << (k ? ", " : "") << "[";
      const auto& poly = map.obstacles()[k];
      for (size_t v = 0; v < poly.size(); ++v) {
        std::snprintf(buf, sizeof buf, "[%.17g, %.17g]", poly[v].x, poly[v].y);
        m << (v ? ", " : "") << buf;
      }
      m << "]";
    }
    m << "]}\n";
  }
  {
    std::ofstream p(path_file);
    p << R"({"format": "mvnplan-path/1", "status": "solved", "poses": [)";
    char buf[96];
    for (size_t k = 0; k < poses.size(); ++k) {
      std::snprintf(buf, sizeof buf, "[%.17g, %.17g, %.17g]", poses[k].x, poses[k].y, poses[k].theta);
      p << (k ? ", " : "") << buf;
    }
    p << "]}\n";
  }
  const std::string cmd = kChecker + " --map " + map_file.string() + " --robot " + kData +
                          "/wheelchair.json --path " + path_file.string() + " > " + report.string() + " 2>&1";
  const int raw = std::system(cmd.c_str());
  output = slurp(report);
  return WIFEXITED(raw) && WEXITSTATUS(raw) == 0;
}

/// A map with the wheelchair, the base model of the defaults (0.05 m cells, 64 sectors) and its
/// cache (built in place: the cache refers to the model).
struct Scene {
  explicit Scene(geometry::Map m)
      : map(std::move(m)), robot(geometry::Robot::load(kData + "/wheelchair.json")),
        base(cspace::build_model(map, robot, options)), cache(base.model, base.frame) {}
  geometry::Map map;
  geometry::Robot robot;
  cspace::ModelOptions options;
  cspace::BuiltModel base;
  planners::ModelCache cache;
};

/// Plans with the scene's base model (with `prepared`, made by prepare_refinement for it) and
/// checks the path exactly and independently.
Outcome plan_and_check(const Scene& scene, const planners::Pose& start, const planners::Pose& goal,
                       const std::string& tag, bool run_independent = true,
                       const planners::PreparedRefinement* prepared = nullptr) {
  const geometry::Map& map = scene.map;
  const geometry::Robot& robot = scene.robot;
  Outcome out;
  out.plan = planners::plan_refined(map, robot, scene.base, scene.options, scene.cache, start, goal, {}, {}, prepared);
  if (!out.plan.result.solved()) return out;
  const std::vector<geometry::Pose>& poses = out.plan.result.poses;
  const validation::ExactWorld world(map, robot);
  out.exact = validation::check_path(world, poses);
  if (run_independent) out.independent = independent_check(map, out.plan.result.poses, tag, out.independent_output);
  return out;
}

/// Plans with the defaults (0.05 m cells, 64 sectors, refinement to level 2) and checks the
/// path exactly and independently.
Outcome plan_and_check(const geometry::Map& map, const planners::Pose& start, const planners::Pose& goal,
                       const std::string& tag, bool run_independent = true) {
  const Scene scene(map);
  return plan_and_check(scene, start, goal, tag, run_independent);
}

void expect_exact_ends(const std::vector<planners::Pose>& poses, const planners::Pose& s, const planners::Pose& g) {
  ASSERT_FALSE(poses.empty());
  EXPECT_EQ(poses.front(), s);
  EXPECT_EQ(poses.back(), g);
}

TEST(planners_refine, DoorsWithSixCentimetresEachSidePassWithTheDefaults) {
  // 0.66 m wide robot: 0.78 m leaves 6 cm each side, 0.74 m leaves 4 cm (level 2).
  for (const double w : {0.78, 0.80, 0.74}) {
    std::vector<Polygon> obstacles;
    wall_with_door(obstacles, 3.0, 4.0, 2.0, w);
    const geometry::Map map = geometry::Map::from_polygons("door", {0, 0, 6.4, 4.0}, obstacles);
    // Straight at the door, and from an angle with turns on both sides.
    const std::vector<std::pair<planners::Pose, planners::Pose>> queries = {
        {{1.0, 2.0, 0.0}, {5.0, 2.0, 0.0}}, {{1.0, 1.0, 0.4}, {5.3, 3.1, -2.0}}};
    for (size_t q = 0; q < queries.size(); ++q) {
      const auto& [s, g] = queries[q];
      const std::string tag = "door" + std::to_string(static_cast<int>(w * 100)) + "_" + std::to_string(q);
      const Outcome o = plan_and_check(map, s, g, tag);
      ASSERT_TRUE(o.plan.result.solved()) << tag << ": " << o.plan.message << " / " << o.plan.result.message;
      EXPECT_EQ(o.plan.result.stats.method, "refine(windows)") << tag;
      ASSERT_FALSE(o.plan.windows.empty()) << tag;
      expect_exact_ends(o.plan.result.poses, s, g);
      EXPECT_TRUE(o.exact.valid) << tag << ": step " << o.exact.first_bad_step << " " << o.exact.problem;
      EXPECT_TRUE(o.independent) << tag << ": " << o.independent_output;
      for (const auto& win : o.plan.windows) {
        // Local: every window is a fraction of the map (entered a robot's reach before the door,
        // with the reach and 0.3 m around: on this small map up to 4/5 of it), finer than the
        // base model.
        EXPECT_LT(win.bounds.width() * win.bounds.height(), 0.85 * 6.4 * 4.0) << tag;
        EXPECT_LT(win.resolution, 0.05) << tag;
        EXPECT_GT(win.sectors, 64) << tag;
      }
    }
  }
}

TEST(planners_refine, WhatTheBaseModelSolvesNeedsNoWindow) {
  std::vector<Polygon> obstacles;
  wall_with_door(obstacles, 3.0, 4.0, 2.0, 1.0);
  const geometry::Map map = geometry::Map::from_polygons("door", {0, 0, 6.4, 4.0}, obstacles);
  const planners::Pose s{1.0, 2.0, 0.0}, g{5.0, 2.0, 0.0};
  const Outcome o = plan_and_check(map, s, g, "wide", false);
  ASSERT_TRUE(o.plan.result.solved());
  EXPECT_TRUE(o.plan.windows.empty());
  EXPECT_EQ(o.plan.windows_tried, 0U);
  EXPECT_EQ(o.plan.result.stats.method, "windows");
  EXPECT_TRUE(o.exact.valid) << o.exact.problem;
}

TEST(planners_refine, ADoorNarrowerThanTheRobotStaysClosed) {
  std::vector<Polygon> obstacles;
  wall_with_door(obstacles, 3.0, 4.0, 2.0, 0.62);  // the footprint is 0.66 m wide
  const geometry::Map map = geometry::Map::from_polygons("door", {0, 0, 6.4, 4.0}, obstacles);
  const Outcome o = plan_and_check(map, {1.0, 2.0, 0.0}, {5.0, 2.0, 0.0}, "closed", false);
  // No path returned; not a proof either: the optimistic robot fits the door.
  EXPECT_EQ(o.plan.result.status, planners::PlanStatus::Incomplete);
  EXPECT_FALSE(o.plan.proven_no_path);
  EXPECT_EQ(o.plan.message.rfind("incomplete:", 0), 0U) << o.plan.message;
  EXPECT_TRUE(o.plan.result.poses.empty());
}

TEST(planners_refine, TwoTightDoorsInARow) {
  // Two walls, doors of 0.78 m at different heights: two windows, the base model between.
  std::vector<Polygon> obstacles;
  wall_with_door(obstacles, 3.0, 5.0, 1.4, 0.78);
  wall_with_door(obstacles, 6.5, 5.0, 3.6, 0.78);
  const geometry::Map map = geometry::Map::from_polygons("doors", {0, 0, 9.6, 5.0}, obstacles);
  const planners::Pose s{1.0, 1.4, 0.0}, g{8.6, 3.6, 0.0};
  const Outcome o = plan_and_check(map, s, g, "two");
  ASSERT_TRUE(o.plan.result.solved()) << o.plan.message;
  EXPECT_GE(o.plan.windows.size(), 2U);  // one per door at least (a tight turn may add one)
  expect_exact_ends(o.plan.result.poses, s, g);
  EXPECT_TRUE(o.exact.valid) << o.exact.problem;
  EXPECT_TRUE(o.independent) << o.independent_output;
}

TEST(planners_refine, PreparedWindowsServeTheQueriesThroughTheirDoors) {
  // Three rooms joined by two doors of 0.78 m (6 cm each side): three components of the base
  // model, a window prepared at each door with its crossings; queries through them use those
  // models (no window built), and their paths pass the exact check and the independent checker.
  std::vector<Polygon> obstacles;
  wall_with_door(obstacles, 3.0, 5.0, 1.4, 0.78);
  wall_with_door(obstacles, 6.5, 5.0, 3.6, 0.78);
  const Scene scene(geometry::Map::from_polygons("doors", {0, 0, 9.6, 5.0}, obstacles));
  const planners::PreparedRefinement prepared =
      planners::prepare_refinement(scene.map, scene.robot, scene.base, scene.options, scene.cache);
  ASSERT_NE(prepared.guide, nullptr) << prepared.message;
  EXPECT_GE(prepared.components, 3U);
  EXPECT_GE(prepared.windows.size(), 2U) << prepared.message;
  for (const auto& w : prepared.windows) {
    EXPECT_EQ(w.built->frame.resolution, 0.05 / (1 << w.level));
    EXPECT_LE(std::max(w.bounds.width(), w.bounds.height()), planners::PreparedRefinement::max_side_cells * 0.05 + 1e-9);
  }
  // The prepared crossings join different components and are exact-free.
  ASSERT_FALSE(prepared.links.empty());
  const validation::ExactWorld world(scene.map, scene.robot);
  for (const auto& link : prepared.links) {
    EXPECT_NE(link.from_component, link.to_component);
    ASSERT_GE(link.poses.size(), 2U);
    EXPECT_GT(link.length_m, 0.0);
    EXPECT_EQ(link.poses.front(), link.from);
    EXPECT_EQ(link.poses.back(), link.to);
    const validation::PathReport r = validation::check_path(world, link.poses);
    EXPECT_TRUE(r.valid) << "step " << r.first_bad_step << " " << r.problem;
  }
  const std::vector<std::pair<planners::Pose, planners::Pose>> queries = {
      {{1.0, 1.4, 0.0}, {8.6, 3.6, 0.0}}, {{8.6, 3.6, 3.1}, {1.0, 1.4, 0.0}}, {{1.2, 4.0, -1.0}, {5.0, 1.0, 0.5}}};
  size_t prepared_used = 0;
  for (size_t q = 0; q < queries.size(); ++q) {
    const auto& [s, g] = queries[q];
    const std::string tag = "prepared_" + std::to_string(q);
    const Outcome o = plan_and_check(scene, s, g, tag, true, &prepared);
    ASSERT_TRUE(o.plan.result.solved()) << tag << ": " << o.plan.message;
    expect_exact_ends(o.plan.result.poses, s, g);
    EXPECT_TRUE(o.exact.valid) << tag << ": step " << o.exact.first_bad_step << " " << o.exact.problem;
    EXPECT_TRUE(o.independent) << tag << ": " << o.independent_output;
    for (const auto& w : o.plan.windows) prepared_used += w.prepared ? 1 : 0;
    EXPECT_EQ(o.plan.windows_tried, 0U) << tag;
  }
  EXPECT_GE(prepared_used, 2U);
}

TEST(planners_refine, NothingIsPreparedWhenTheBaseModelIsOneComponent) {
  std::vector<Polygon> obstacles;
  wall_with_door(obstacles, 3.0, 4.0, 2.0, 1.0);
  const Scene scene(geometry::Map::from_polygons("door", {0, 0, 6.4, 4.0}, obstacles));
  const planners::PreparedRefinement prepared =
      planners::prepare_refinement(scene.map, scene.robot, scene.base, scene.options, scene.cache);
  EXPECT_EQ(prepared.components, 1U);
  EXPECT_EQ(prepared.guide, nullptr);
  EXPECT_TRUE(prepared.windows.empty());
  // And a query runs as without it.
  const Outcome o = plan_and_check(scene, {1.0, 2.0, 0.0}, {5.0, 2.0, 0.0}, "one", false, &prepared);
  ASSERT_TRUE(o.plan.result.solved());
  EXPECT_TRUE(o.plan.windows.empty());
}

TEST(planners_refine, GeneratedFlatsWithTightDoors) {
  // 3 x 2 rooms of 3-4 m, walls 0.1 m, each with a door of 0.78-0.84 m (6-9 cm each side) at
  // a random place: every room reachable by construction, none with the base model alone.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> room(3.0, 4.0), door(0.78, 0.84), where(0.0, 1.0),
      heading(-std::numbers::pi, std::numbers::pi);
  for (int trial = 0; trial < 2; ++trial) {
    std::vector<double> xs{0}, ys{0};
    for (int i = 0; i < 3; ++i) xs.push_back(xs.back() + room(rng));
    for (int j = 0; j < 2; ++j) ys.push_back(ys.back() + room(rng));
    std::vector<Polygon> obstacles;
    const double t = 0.05;
    for (int i = 1; i < 3; ++i) {
      for (int j = 0; j < 2; ++j) {
        const double y0 = ys[j] + (j > 0 ? t : 0), y1 = ys[j + 1] - (j + 1 < 2 ? t : 0);
        const double w = door(rng), d0 = y0 + 1.0 + where(rng) * (y1 - y0 - 2.0 - w);
        obstacles.push_back(rect(xs[i] - t, y0, xs[i] + t, d0));
        obstacles.push_back(rect(xs[i] - t, d0 + w, xs[i] + t, y1));
      }
    }
    for (int i = 0; i < 3; ++i) {
      const double x0 = xs[i] + (i > 0 ? t : 0), x1 = xs[i + 1] - (i + 1 < 3 ? t : 0);
      const double w = door(rng), d0 = x0 + 1.0 + where(rng) * (x1 - x0 - 2.0 - w);
      obstacles.push_back(rect(x0, ys[1] - t, d0, ys[1] + t));
      obstacles.push_back(rect(d0 + w, ys[1] - t, x1, ys[1] + t));
    }
    for (int i = 1; i < 3; ++i) obstacles.push_back(rect(xs[i] - t, ys[1] - t, xs[i] + t, ys[1] + t));
    const geometry::Map map = geometry::Map::from_polygons("tight-flat", {0, 0, xs.back(), ys.back()}, obstacles);
    // From the first room to the last (at least two doors).
    const planners::Pose s{(xs[0] + xs[1]) / 2, (ys[0] + ys[1]) / 2, heading(rng)};
    const planners::Pose g{(xs[2] + xs[3]) / 2, (ys[1] + ys[2]) / 2, heading(rng)};
    const std::string tag = "flat" + std::to_string(trial);
    const Outcome o = plan_and_check(map, s, g, tag);
    ASSERT_TRUE(o.plan.result.solved()) << tag << ": " << o.plan.message;
    // One window per door, or one for two doors closer than two robot reaches along the guide.
    EXPECT_GE(o.plan.windows.size(), 1U) << tag;
    expect_exact_ends(o.plan.result.poses, s, g);
    EXPECT_TRUE(o.exact.valid) << tag << ": step " << o.exact.first_bad_step << " " << o.exact.problem;
    EXPECT_TRUE(o.independent) << tag << ": " << o.independent_output;
  }
}

}  // namespace

namespace {

/// A wall at x in [wx, wx + 0.1] across the height h with two doors (centres, widths).
void wall_with_two_doors(std::vector<Polygon>& obstacles, double wx, double h, double y1, double w1, double y2,
                         double w2) {
  obstacles.push_back(rect(wx, 0, wx + 0.1, y1 - w1 / 2));
  obstacles.push_back(rect(wx, y1 + w1 / 2, wx + 0.1, y2 - w2 / 2));
  obstacles.push_back(rect(wx, y2 + w2 / 2, wx + 0.1, h));
}

}  // namespace

// The first guide path takes the door in line with the query, which the robot cannot pass
// (0.64 m for a 0.66 m robot; the optimistic footprint fits); its corridor is closed and the
// next guide path takes the other, tight door (0.78 m), which a window crosses.
TEST(planners_refine, AnotherCorridorWhenTheGuidesDoorIsTooNarrow) {
  std::vector<Polygon> obstacles;
  // The doors 8.5 m apart: a window model's grid (a power of two of its cells, 6.4 m a side at
  // level 1 and 2) around the narrow door does not reach the other one.
  wall_with_two_doors(obstacles, 3.0, 12.0, 1.5, 0.64, 10.0, 0.78);
  const geometry::Map map = geometry::Map::from_polygons("two doors", {0, 0, 6.4, 12.0}, obstacles);
  const planners::Pose s{1.0, 1.5, 0.0}, g{5.2, 1.5, 0.0};
  const Outcome o = plan_and_check(map, s, g, "corridors");
  ASSERT_TRUE(o.plan.result.solved()) << o.plan.message;
  EXPECT_GE(o.plan.guides, 2U);
  ASSERT_FALSE(o.plan.spots.empty());
  EXPECT_NEAR(o.plan.spots.front().y, 1.5, 0.8);  // the closed corridor is the narrow door's
  EXPECT_FALSE(o.plan.windows.empty());
  expect_exact_ends(o.plan.result.poses, s, g);
  EXPECT_TRUE(o.exact.valid) << o.exact.problem;
  EXPECT_TRUE(o.independent) << o.independent_output;
  // The path goes through the wide door (y about 10) where it crosses the wall.
  bool through_wide = false;
  const auto& p = o.plan.result.poses;
  for (size_t k = 0; k + 1 < p.size(); ++k) {
    if ((p[k].x - 3.05) * (p[k + 1].x - 3.05) <= 0 && std::hypot(p[k + 1].x - p[k].x, p[k + 1].y - p[k].y) > 0) {
      const double t = (3.05 - p[k].x) / (p[k + 1].x - p[k].x);
      through_wide = through_wide || std::abs(p[k].y + t * (p[k + 1].y - p[k].y) - 10.0) < 0.39;
    }
  }
  EXPECT_TRUE(through_wide);
}

// With the narrow door alone, the corridor is closed and the optimistic model has no other:
// an incomplete answer (the refinement level may be the cause), not a proven no-path. With no
// door at all, the optimistic model itself has no path: proven in that model.
TEST(planners_refine, NoCorridorLeftIsIncompleteNoDoorIsProven) {
  std::vector<Polygon> obstacles;
  wall_with_door(obstacles, 3.0, 4.0, 2.0, 0.64);
  const geometry::Map narrow = geometry::Map::from_polygons("narrow", {0, 0, 6.4, 4.0}, obstacles);
  const Outcome a = plan_and_check(narrow, {1.0, 2.0, 0.0}, {5.0, 2.0, 0.0}, "narrow", false);
  EXPECT_EQ(a.plan.result.status, planners::PlanStatus::Incomplete);
  EXPECT_FALSE(a.plan.proven_no_path);
  EXPECT_EQ(a.plan.message.rfind("incomplete:", 0), 0U) << a.plan.message;
  EXPECT_EQ(a.plan.guides, 2U);

  const geometry::Map closed = geometry::Map::from_polygons("closed", {0, 0, 6.4, 4.0}, {rect(3.0, 0, 3.1, 4.0)});
  const Outcome b = plan_and_check(closed, {1.0, 2.0, 0.0}, {5.0, 2.0, 0.0}, "closed", false);
  EXPECT_EQ(b.plan.result.status, planners::PlanStatus::NoPath);
  EXPECT_TRUE(b.plan.proven_no_path) << b.plan.message;
  EXPECT_EQ(b.plan.message.rfind("no path:", 0), 0U) << b.plan.message;
}

// The stop condition ends every search with Timeout, never a path and never a hang: a deadline
// already past, and a cancellation flag.
TEST(planners_limits, StopConditionEndsTheSearchesWithTimeout) {
  const geometry::Map map = geometry::Map::load(kData + "/apartment.json");
  const geometry::Robot robot = geometry::Robot::load(kData + "/wheelchair.json");
  const cspace::ModelOptions options;
  const cspace::BuiltModel base = cspace::build_model(map, robot, options);
  const planners::ModelCache cache(base.model, base.frame);
  const planners::Pose s{1.5, 3.5, 0.0}, g{3.5, 7.0, std::numbers::pi};
  // Without a limit both searches solve it (the reference).
  planners::MvnOptions windows_only;
  windows_only.turn_points = false;
  ASSERT_TRUE(planners::plan_mvn(cache, s, g, windows_only).solved());
  ASSERT_TRUE(planners::plan_holonomic(cache, s, g).solved());

  planners::StopCondition past;
  past.deadline = planners::StopCondition::Clock::now() - std::chrono::seconds(1);
  std::atomic<bool> cancelled{true};
  planners::StopCondition cancel;
  cancel.cancel = &cancelled;
  for (const auto& stop : {past, cancel}) {
    planners::MvnOptions mvn = windows_only;
    mvn.limits.stop = stop;
    const planners::PlanResult a = planners::plan_mvn(cache, s, g, mvn);
    EXPECT_EQ(a.status, planners::PlanStatus::Timeout) << a.message;
    EXPECT_TRUE(a.poses.empty());
    EXPECT_EQ(a.message.rfind("timeout", 0), 0U) << a.message;
    planners::HolonomicOptions hol;
    hol.limits.stop = stop;
    const planners::PlanResult b = planners::plan_holonomic(cache, s, g, hol);
    EXPECT_EQ(b.status, planners::PlanStatus::Timeout) << b.message;
    EXPECT_TRUE(b.poses.empty());
  }
  // The refinement too: a tight door, a deadline that has passed.
  std::vector<Polygon> obstacles;
  wall_with_door(obstacles, 3.0, 4.0, 2.0, 0.78);
  const geometry::Map door = geometry::Map::from_polygons("door", {0, 0, 6.4, 4.0}, obstacles);
  const cspace::BuiltModel door_model = cspace::build_model(door, robot, options);
  const planners::ModelCache door_cache(door_model.model, door_model.frame);
  planners::MvnOptions mvn;
  mvn.limits.stop = past;
  const planners::RefinedPlan r =
      planners::plan_refined(door, robot, door_model, options, door_cache, {1.0, 2.0, 0.0}, {5.0, 2.0, 0.0}, mvn);
  EXPECT_EQ(r.result.status, planners::PlanStatus::Timeout) << r.message;
  EXPECT_TRUE(r.result.poses.empty());
  // A generous limit changes nothing.
  mvn.limits.stop = planners::StopCondition::after_seconds(60);
  EXPECT_TRUE(planners::plan_refined(door, robot, door_model, options, door_cache, {1.0, 2.0, 0.0}, {5.0, 2.0, 0.0}, mvn)
                  .result.solved());
}

namespace {

// The refinement's own limits end it with Incomplete, named in its message and in the limits.
TEST(planners_limits, RefinementLimitsAreNamed) {
  std::vector<Polygon> obstacles;
  wall_with_door(obstacles, 3.0, 4.0, 2.0, 0.78);
  const geometry::Map map = geometry::Map::from_polygons("door", {0, 0, 6.4, 4.0}, obstacles);
  const geometry::Robot robot = geometry::Robot::load(kData + "/wheelchair.json");
  const cspace::ModelOptions options;
  const cspace::BuiltModel base = cspace::build_model(map, robot, options);
  const planners::ModelCache cache(base.model, base.frame);
  const planners::Pose s{1.0, 2.0, 0.0}, g{5.0, 2.0, 0.0};
  planners::RefineOptions no_links;
  no_links.max_links = 0;
  const planners::RefinedPlan a = planners::plan_refined(map, robot, base, options, cache, s, g, {}, no_links);
  EXPECT_EQ(a.result.status, planners::PlanStatus::Incomplete);
  EXPECT_NE(a.message.find("more than max_links"), std::string::npos) << a.message;
  EXPECT_NE(a.result.stats.limit.find("refinement"), std::string::npos) << a.result.stats.limit;
  planners::RefineOptions one_level;
  one_level.levels = 1;
  one_level.max_guides = 1;
  const planners::RefinedPlan b = planners::plan_refined(map, robot, base, options, cache, s, g, {}, one_level);
  if (!b.result.solved()) {  // level 1 may not cross a door leaving 6 cm each side
    EXPECT_EQ(b.result.status, planners::PlanStatus::Incomplete);
    EXPECT_NE(b.message.find("max_guides (1)"), std::string::npos) << b.message;
  }
  // With the defaults the same query solves (the limits above were what ended it).
  EXPECT_TRUE(planners::plan_refined(map, robot, base, options, cache, s, g).result.solved());
}

}  // namespace
