// validation::pull_taut: a pulled path is exactly free (validation::check_path), no longer, with
// no more turns, and keeps its start and goal; where nothing is in the way it becomes straight.
#include "mvnplan/validation/pull.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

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

// Pivots (PullOptions::pivots, on by default): on planned apartment paths the pulling with them
// passes the exact check, keeps start and goal and has no more turns; some paths take pivots,
// none without them, and the pivots shorten the paths in all.
TEST(PullTaut, PivotsStayExactlyFreeAndShortenThePaths) {
  const Apartment apt;
  const auto paths = apt.planned_paths(23, 30, 3);
  ASSERT_EQ(paths.size(), 30U);
  int planned = 0, pivoted = 0;
  double with_m = 0, without_m = 0;
  for (const auto& path : paths) {
    ++planned;
    PullStats with, without;
    const auto pulled = pull_taut(apt.world, path, &with);
    const auto plain = pull_taut(apt.world, path, &without, {}, {.pivots = false});
    const auto report = check_path(apt.world, pulled);
    EXPECT_TRUE(report.valid) << "query " << planned << ": " << report.problem;
    EXPECT_EQ(pulled.front(), path.front());
    EXPECT_EQ(pulled.back(), path.back());
    EXPECT_LE(turns(pulled), turns(path)) << "query " << planned;
    EXPECT_EQ(without.pivots, 0U);
    pivoted += with.pivots > 0 ? 1 : 0;
    with_m += report.length_m;
    without_m += check_path(apt.world, plain).length_m;
  }
  EXPECT_GE(pivoted, 5);
  EXPECT_LT(with_m, without_m);
}

// Cuts that add turns (PullOptions::cut_added_turns = 1): each result passes the exact check,
// keeps start and goal and has at most one turn more than the planner's path; some queries
// take the added turn, and each of them ends at least cut_gain shorter than the pulling without
// cuts; with cut_added_turns = 0 no query has more turns than it came with.
TEST(PullTaut, CutsAddAtMostTheirTurnsAndPayForThem) {
  const Apartment apt;
  const auto paths = apt.planned_paths(31, 40, 3);
  ASSERT_EQ(paths.size(), 40U);
  int planned = 0, added = 0;
  for (const auto& path : paths) {
    ++planned;
    PullStats plain, within, beyond;
    (void)pull_taut(apt.world, path, &plain);
    const auto cut0 = pull_taut(apt.world, path, &within, {}, {.cut_corners = true});
    const auto cut1 = pull_taut(apt.world, path, &beyond, {}, {.cut_corners = true, .cut_added_turns = 1});
    const auto report = check_path(apt.world, cut1);
    EXPECT_TRUE(report.valid) << "query " << planned << ": " << report.problem;
    EXPECT_EQ(cut1.front(), path.front());
    EXPECT_EQ(cut1.back(), path.back());
    EXPECT_LE(turns(cut0), turns(path)) << "query " << planned;
    EXPECT_LE(turns(cut1), turns(path) + 1) << "query " << planned;
    if (beyond.turns_after > beyond.turns_before) {
      ++added;
      EXPECT_LT(beyond.length_after_m, plain.length_after_m - 0.1 + 1e-9) << "query " << planned;
    }
  }
  EXPECT_GE(added, 1);
}

// The motivating case of the added turns: tight_02 (doors leaving the wheelchair 6-10 cm each
// side), query 1 of harness/suites/tight_doors.json, the path of turn-points+mvn+refine with the
// field guide (tests/validation/data/tight_02_query_1.json, 6.30 m). Pulled without cuts it keeps
// its 5 turns and crosses the door lined up with the room; one turn more, made before the door,
// lets the turn after it move into the doorway: at least 0.3 m shorter, exactly free.
TEST(PullTaut, AnAddedTurnLinesTheRobotUpForATightDoor) {
  const std::string data = std::string(MVNPLAN_SOURCE_DIR) + "/data";
  const auto map = geometry::Map::load(data + "/tight_doors/tight_02.json");
  const auto robot = geometry::Robot::load(data + "/wheelchair.json");
  const ExactWorld world(map, robot);
  std::ifstream in(std::string(MVNPLAN_SOURCE_DIR) + "/tests/validation/data/tight_02_query_1.json");
  ASSERT_TRUE(in) << "the fixture path";
  std::vector<Pose> path;
  const auto file = nlohmann::json::parse(in);
  for (const auto& p : file.at("poses")) path.push_back({p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>()});
  ASSERT_TRUE(check_path(world, path).valid) << check_path(world, path).problem;
  PullStats plain, added;
  const auto pulled = pull_taut(world, path, &plain);
  const auto cut = pull_taut(world, path, &added, {}, {.cut_corners = true, .cut_added_turns = 1});
  EXPECT_TRUE(check_path(world, pulled).valid);
  const auto report = check_path(world, cut);
  EXPECT_TRUE(report.valid) << report.problem;
  EXPECT_EQ(turns(pulled), turns(path));
  EXPECT_EQ(turns(cut), turns(path) + 1);
  EXPECT_GE(added.cuts, 1U);
  EXPECT_LT(added.length_after_m, plain.length_after_m - 0.3);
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
