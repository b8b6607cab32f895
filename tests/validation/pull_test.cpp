// validation::pull_taut: a pulled path is exactly free (validation::check_path), no longer, with
// no more turns, and keeps its start and goal; where nothing is in the way it becomes straight.
#include "mvnplan/validation/pull.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "mvnplan/cspace/from_geometry.hpp"
#include "mvnplan/geometry/geometry.hpp"
#include "mvnplan/planners/cache.hpp"
#include "mvnplan/planners/planners.hpp"

namespace mvnplan::validation {
namespace {

using geometry::Pose;

// Turns: maximal runs of rotation steps (as the planners count them).
int turns(const std::vector<Pose>& poses) {
  int n = 0;
  bool turning = false;
  for (std::size_t k = 0; k + 1 < poses.size(); ++k) {
    const bool rotation = std::hypot(poses[k + 1].x - poses[k].x, poses[k + 1].y - poses[k].y) <= 1e-9;
    if (rotation && std::abs(poses[k + 1].theta - poses[k].theta) > 0 && !turning) ++n;
    turning = rotation && (turning || std::abs(poses[k + 1].theta - poses[k].theta) > 0);
  }
  return n;
}

// A forward path through the points: rotate toward each next point, drive, and at the end
// rotate to the goal heading.
std::vector<Pose> through(const std::vector<std::array<double, 2>>& pts, double start_theta, double goal_theta) {
  std::vector<Pose> out{{pts[0][0], pts[0][1], start_theta}};
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const double h = std::atan2(pts[i + 1][1] - pts[i][1], pts[i + 1][0] - pts[i][0]);
    if (h != out.back().theta) out.push_back({pts[i][0], pts[i][1], h});
    out.push_back({pts[i + 1][0], pts[i + 1][1], h});
  }
  if (goal_theta != out.back().theta) out.push_back({pts.back()[0], pts.back()[1], goal_theta});
  return out;
}

geometry::Robot small_robot() {
  return geometry::Robot::from_footprint("small", {{-0.2, -0.2}, {0.3, -0.2}, {0.3, 0.2}, {-0.2, 0.2}});
}

TEST(PullTaut, ZigZagInAnOpenRoomBecomesOneDrive) {
  const auto map = geometry::Map::from_polygons("open", {0, 0, 10, 10}, {});
  const ExactWorld world(map, small_robot());
  const auto path = through({{1, 1}, {3, 4}, {5, 1}, {7, 4}, {9, 1}}, 0.0, 0.0);
  ASSERT_TRUE(check_path(world, path).valid);
  PullStats stats;
  const auto pulled = pull_taut(world, path, &stats);
  EXPECT_TRUE(check_path(world, pulled).valid);
  EXPECT_NEAR(stats.length_after_m, 8.0, 1e-9);
  EXPECT_EQ(stats.turns_after, 0U);  // the start and goal headings are the drive's
  EXPECT_EQ(pulled.front(), path.front());
  EXPECT_EQ(pulled.back(), path.back());
  EXPECT_LE(turns(pulled), turns(path));
}

// Around a block in the middle: the pulled path still goes around it (exactly free), shorter
// than the detour it was given and longer than the straight line through the block.
TEST(PullTaut, GoesAroundWhatIsInTheWay) {
  const geometry::Polygon block{{4, 3}, {6, 3}, {6, 7}, {4, 7}};
  const auto map = geometry::Map::from_polygons("block", {0, 0, 10, 10}, {block});
  const ExactWorld world(map, small_robot());
  const auto path = through({{1, 5}, {1, 9}, {9, 9}, {9, 5}}, 0.0, 0.0);
  ASSERT_TRUE(check_path(world, path).valid);
  PullStats stats;
  const auto pulled = pull_taut(world, path, &stats);
  EXPECT_TRUE(check_path(world, pulled).valid);
  EXPECT_GT(stats.moves, 0U);
  EXPECT_LT(stats.length_after_m, stats.length_before_m - 1.0);
  EXPECT_GT(stats.length_after_m, 8.0);
  EXPECT_LE(stats.turns_after, stats.turns_before);
}

// The embedded apartment with the wheelchair (64 sectors), its model, cache and exact checker,
// and `count` planned paths (mvn) between random poses at least `apart` metres apart.
struct Apartment {
  geometry::Map map = geometry::Map::load(std::string(MVNPLAN_SOURCE_DIR) + "/data/apartment.json");
  geometry::Robot robot = geometry::Robot::load(std::string(MVNPLAN_SOURCE_DIR) + "/data/wheelchair.json");
  cspace::BuiltModel built = cspace::build_model(map, robot, [] {
    cspace::ModelOptions o;
    o.sectors = 64;
    return o;
  }());
  planners::ModelCache cache{built.model, built.frame};
  ExactWorld world{map, robot};

  std::vector<std::vector<Pose>> planned_paths(unsigned seed, int count, double apart) const {
    std::mt19937 rng(seed);
    const auto b = map.bounds();
    std::uniform_real_distribution<double> ux(b.xmin, b.xmax), uy(b.ymin, b.ymax), ut(-std::numbers::pi, std::numbers::pi);
    std::vector<std::vector<Pose>> out;
    for (int trial = 0; trial < 200 * count && static_cast<int>(out.size()) < count; ++trial) {
      const Pose s{ux(rng), uy(rng), ut(rng)}, g{ux(rng), uy(rng), ut(rng)};
      if (std::hypot(g.x - s.x, g.y - s.y) < apart) continue;
      auto plain = planners::plan_mvn(cache, s, g);
      if (plain.solved()) out.push_back(std::move(plain.poses));
    }
    return out;
  }
};

// Paths planned on the embedded apartment (the wheelchair, 64 sectors): every pulled path
// passes the exact check, is no longer and has no more turns; most get shorter.
TEST(PullTaut, PlannedApartmentPathsStayExactlyFree) {
  const Apartment apt;
  const auto paths = apt.planned_paths(17, 20, 2);
  ASSERT_EQ(paths.size(), 20U);
  int planned = 0, shorter = 0;
  for (const auto& path : paths) {
    ++planned;
    PullStats stats;
    const auto pulled = pull_taut(apt.world, path, &stats);
    const auto report = check_path(apt.world, pulled);
    EXPECT_TRUE(report.valid) << "query " << planned << ": " << report.problem;
    EXPECT_EQ(pulled.front(), path.front());
    EXPECT_EQ(pulled.back(), path.back());
    EXPECT_LE(report.length_m, check_path(apt.world, path).length_m + 1e-9) << "query " << planned;
    EXPECT_LE(turns(pulled), turns(path)) << "query " << planned;
    shorter += stats.length_after_m < stats.length_before_m - 1e-6;
  }
  EXPECT_GE(shorter, 10);
}

// Corner cuts (PullOptions::cut_corners) on planned apartment paths: each result passes the exact
// check, keeps start and goal, is no longer than the planner's path and has no more turns; a
// query gets cuts (1 of these 40), and each query that does ends shorter than the pulling without
// them (each cut brings at least cut_gain).
TEST(PullTaut, CornerCutsStayExactlyFreeWithinTheTurnsTheyCameWith) {
  const Apartment apt;
  const auto paths = apt.planned_paths(31, 40, 3);
  ASSERT_EQ(paths.size(), 40U);
  int planned = 0, cut = 0, shorter = 0;
  for (const auto& path : paths) {
    ++planned;
    PullStats without, with;
    const auto pulled = pull_taut(apt.world, path, &without);
    const auto cutted = pull_taut(apt.world, path, &with, {}, {.cut_corners = true});
    const auto report = check_path(apt.world, cutted);
    EXPECT_TRUE(report.valid) << "query " << planned << ": " << report.problem;
    EXPECT_EQ(cutted.front(), path.front());
    EXPECT_EQ(cutted.back(), path.back());
    EXPECT_LE(report.length_m, check_path(apt.world, path).length_m + 1e-9) << "query " << planned;
    EXPECT_LE(turns(cutted), turns(path)) << "query " << planned;
    EXPECT_EQ(without.cuts, 0U);
    if (with.cuts > 0) {
      ++cut;
      shorter += with.length_after_m < without.length_after_m - 0.05;
    }
  }
  EXPECT_GE(cut, 1);
  EXPECT_EQ(shorter, cut);
}

// The stop condition ends the pulling at once; what it returns is still a valid path.
TEST(PullTaut, StopsWhenAsked) {
  const auto map = geometry::Map::from_polygons("open", {0, 0, 10, 10}, {});
  const ExactWorld world(map, small_robot());
  const auto path = through({{1, 1}, {3, 4}, {5, 1}, {7, 4}, {9, 1}}, 0.0, 0.0);
  PullStats stats;
  const auto pulled = pull_taut(world, path, &stats, [] { return true; });
  EXPECT_TRUE(stats.stopped);
  EXPECT_EQ(pulled, path);
}

}  // namespace
}  // namespace mvnplan::validation
