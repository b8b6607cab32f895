// The exact oracles: they find nothing wrong with correct models and paths, and they do find
// what is wrong with corrupted ones.
#include "mvnplan/core/random.hpp"
#include "mvnplan/validation/exact.hpp"
#include "mvnplan/validation/monte_carlo.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <tuple>

#include "mvnplan/geometry/geometry.hpp"

namespace mvnplan::validation {
namespace {

using geometry::Pose;

// The separating-axis tests alone: what the fast paths must agree with.
WorldOptions without_fast_paths() {
  WorldOptions o;
  o.clearance_fast_path = false;
  return o;
}

constexpr double kPi = std::numbers::pi;

geometry::Map room_map() {
  // A 6 x 4 m room with a wall (and a 1.2 m door) at x = 3 and a box.
  return geometry::Map::from_polygons(
      "room", {0, 0, 6, 4},
      {{{3.0, 0.0}, {3.1, 0.0}, {3.1, 1.4}, {3.0, 1.4}},
       {{3.0, 2.6}, {3.1, 2.6}, {3.1, 4.0}, {3.0, 4.0}},
       {{4.5, 3.0}, {5.5, 3.0}, {5.5, 3.5}, {4.5, 3.5}}});
}

geometry::Robot small_robot() {
  return geometry::Robot::from_footprint("small", {{-0.2, -0.2}, {0.5, -0.2}, {0.5, 0.2}, {-0.2, 0.2}});
}

cspace::Model build(const geometry::Map& map, const geometry::Robot& robot, int sectors, double resolution,
                    cspace::GridFrame& frame) {
  const auto spec = geometry::choose_grid(map, resolution);
  const auto blocked = geometry::rasterize(map, spec);
  frame = spec;
  frame.sectors = sectors;
  return cspace::build(blocked, geometry::robot_sector_masks(robot, sectors, spec.resolution));
}

TEST(Oracle, FindsNoViolationInTheModel) {
  const auto map = room_map();
  const auto robot = small_robot();
  for (int sectors : {4, 16}) {
    cspace::GridFrame frame;
    const auto model = build(map, robot, sectors, 0.1, frame);
    const ExactWorld world(map, robot);
    const auto report = check_model(world, model, frame, {.blocked_samples = 2000});
    EXPECT_GT(report.codes, 0U);
    EXPECT_EQ(report.codes_checked, report.codes);
    EXPECT_EQ(report.violations, 0U) << (report.examples.empty() ? "" : report.examples[0]);
    EXPECT_GT(report.blocked_sampled, 0U);
  }
}

TEST(Oracle, CatchesACorruptedModel) {
  const auto map = room_map();
  const auto robot = small_robot();
  cspace::GridFrame frame;
  auto model = build(map, robot, 8, 0.1, frame);
  const ExactWorld world(map, robot);
  // Add voxels whose centre configuration collides: the oracle must flag each of them.
  std::mt19937 rng(5);
  int added = 0;
  for (int tries = 0; tries < 100000 && added < 10; ++tries) {
    const mvn::Point p{static_cast<uint32_t>(rng() % model.space.size(0)), static_cast<uint32_t>(rng() % model.space.size(1)),
                       static_cast<uint32_t>(rng() % model.space.size(2))};
    const Pose centre{frame.x_of(p[0] + 0.5), frame.y_of(p[1] + 0.5), frame.sector_centre(static_cast<int>(p[2]))};
    if (centre.x > 6 || centre.y > 4 || world.pose_free(centre)) continue;
    model.codes.push_back(mvn::Code::cell(model.space, p));
    ++added;
  }
  ASSERT_EQ(added, 10);
  const auto report = check_model(world, model, frame, {.blocked_samples = 0});
  EXPECT_EQ(report.violations, 10U);
}

TEST(ExactWorld, PosesRotationsAndDrives) {
  const auto map = room_map();
  const auto robot = small_robot();
  const ExactWorld world(map, robot);
  EXPECT_TRUE(world.pose_free({1.0, 1.0, 0.0}));
  EXPECT_FALSE(world.pose_free({2.7, 0.5, 0.0}));   // nose in the wall
  EXPECT_FALSE(world.pose_free({0.1, 2.0, 0.0}));   // tail out of the map
  EXPECT_TRUE(world.pose_free({2.45, 2.0, 0.0}));   // nose 5 cm from the door frame's line, in the door
  EXPECT_TRUE(world.drive_free({1.0, 2.0, 0.0}, {4.0, 2.0, 0.0}));   // through the door
  EXPECT_FALSE(world.drive_free({1.0, 1.0, 0.0}, {4.0, 1.0, 0.0}));  // through the wall
  EXPECT_TRUE(world.rotation_free(1.0, 2.0, 0.0, 2 * kPi));
  EXPECT_TRUE(world.pose_free({4.6, 2.5, 0.0}));
  EXPECT_FALSE(world.rotation_free(4.6, 2.5, 0.0, kPi / 2));  // a front corner sweeps into the box
  EXPECT_TRUE(world.rotation_free(4.6, 2.5, 0.0, -kPi / 2));  // the other way is clear
  // A micrometre from the wall's face is free, a micrometre into it is not (exact touching
  // is within the enclosure's 1e-9 relative margin and is reported as a collision).
  EXPECT_TRUE(world.pose_free({2.5 - 1e-6, 0.5, 0.0}));
  EXPECT_FALSE(world.pose_free({2.5 + 1e-6, 0.5, 0.0}));
}

TEST(ExactWorld, BoxFreeIsMonotone) {
  const auto map = room_map();
  const auto robot = small_robot();
  const ExactWorld world(map, robot);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> ux(0.0, 6.0), uy(0.0, 4.0), ut(-kPi, kPi), us(0.0, 0.3);
  int free_boxes = 0;
  for (int i = 0; i < 300; ++i) {
    const double x = ux(rng), y = uy(rng), t = ut(rng), w = us(rng), h = us(rng), dt = us(rng);
    if (!world.box_free(x, x + w, y, y + h, t, t + dt)) continue;
    ++free_boxes;
    // Every configuration inside a free box is free.
    for (double fx : {0.0, 0.5, 1.0}) {
      for (double ft : {0.0, 0.5, 1.0}) EXPECT_TRUE(world.pose_free({x + fx * w, y + fx * h, t + ft * dt}));
    }
  }
  EXPECT_GT(free_boxes, 20);
}

// The clearance grid only answers "free" where the separating-axis tests do: the same answers
// with and without it, on random poses, rotations, drives and noisy odometry steps (many near
// the walls and the box, where it must defer), and it decides most of the queries far from them.
// The nearest points (ExactWorld::contacts): a wall 0.2 m ahead and the bounds' side 0.5 m to the
// right, with their normals and arms; and on random free poses, the nearest contact's distance
// is the exact clearance along its normal (the robot moved by a hair less toward it is free, by a
// hair more it is not).
TEST(ExactWorld, ContactsAreTheNearestPoints) {
  const auto map = room_map();
  const auto robot = small_robot();
  const ExactWorld world(map, robot);
  const auto near = world.contacts({2.3, 0.7, 0.0}, 0.6);
  ASSERT_EQ(near.size(), 2U);
  bool wall = false, side = false;
  for (const auto& c : near) {
    if (std::abs(c.normal.x + 1) < 1e-12) {
      wall = true;
      EXPECT_NEAR(c.distance, 0.2, 1e-12);
      EXPECT_NEAR(c.arm.x, 0.5, 1e-12);
    } else {
      side = true;
      EXPECT_NEAR(c.normal.y, 1.0, 1e-12);
      EXPECT_NEAR(c.distance, 0.5, 1e-12);
      EXPECT_NEAR(c.arm.y, -0.2, 1e-12);
    }
  }
  EXPECT_TRUE(wall && side);
  EXPECT_TRUE(world.contacts({1.5, 2.0, 0.3}, 0.1).empty());
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> ux(0.0, 6.0), uy(0.0, 4.0), ut(-kPi, kPi);
  int checked = 0;
  for (int trial = 0; trial < 4000 && checked < 200; ++trial) {
    const Pose p{ux(rng), uy(rng), ut(rng)};
    if (!world.pose_free(p)) continue;
    const auto all = world.contacts(p, 10.0);
    ASSERT_FALSE(all.empty());
    const auto* nearest = &all.front();
    for (const auto& c : all) nearest = c.distance < nearest->distance ? &c : nearest;
    if (nearest->distance < 1e-3) continue;
    ++checked;
    const auto moved = [&](double by) {
      return Pose{p.x - by * nearest->normal.x, p.y - by * nearest->normal.y, p.theta};
    };
    EXPECT_TRUE(world.pose_free(moved(nearest->distance - 1e-4))) << p.x << " " << p.y << " " << p.theta;
    EXPECT_FALSE(world.pose_free(moved(nearest->distance + 1e-4))) << p.x << " " << p.y << " " << p.theta;
  }
  EXPECT_EQ(checked, 200);
}

// contacts_along (the pieces near a whole motion gathered once) gives each pose the contacts
// contacts gives it, as a set.
TEST(ExactWorld, ContactsAlongAMotionAreEachPosesContacts) {
  const auto map = geometry::Map::load(std::string(MVNPLAN_SOURCE_DIR) + "/data/apartment.json");
  const auto robot = geometry::Robot::load(std::string(MVNPLAN_SOURCE_DIR) + "/data/wheelchair.json");
  const ExactWorld world(map, robot);
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> ux(map.bounds().xmin, map.bounds().xmax), uy(map.bounds().ymin, map.bounds().ymax),
      ut(-kPi, kPi), ud(-1.5, 1.5);
  const auto key = [](const ExactWorld::Contact& c) {
    return std::tuple{c.distance, c.normal.x, c.normal.y, c.arm.x, c.arm.y};
  };
  for (int trial = 0; trial < 60; ++trial) {
    const Pose a{ux(rng), uy(rng), ut(rng)};
    const double dx = ud(rng), dy = ud(rng), within = trial % 3 == 0 ? 0.3 : 1.2;
    std::vector<Pose> poses;
    for (int i = 1; i <= 20; ++i) poses.push_back({a.x + dx * i / 20, a.y + dy * i / 20, a.theta + 0.05 * i * (trial % 2)});
    const auto along = world.contacts_along(poses, within);
    ASSERT_EQ(along.size(), poses.size());
    for (std::size_t i = 0; i < poses.size(); ++i) {
      auto one = world.contacts(poses[i], within), got = along[i];
      ASSERT_EQ(got.size(), one.size()) << "trial " << trial << ", pose " << i;
      std::vector<decltype(key(one[0]))> want_keys, got_keys;
      for (const auto& c : one) want_keys.push_back(key(c));
      for (const auto& c : got) got_keys.push_back(key(c));
      std::sort(want_keys.begin(), want_keys.end());
      std::sort(got_keys.begin(), got_keys.end());
      EXPECT_EQ(got_keys, want_keys) << "trial " << trial << ", pose " << i;
    }
  }
}

TEST(ExactWorld, ClearanceFastPathGivesTheSameAnswers) {
  const auto wheelchair = geometry::Robot::load(std::string(MVNPLAN_SOURCE_DIR) + "/data/wheelchair.json");
  for (const auto& [map, robot] :
       {std::pair{room_map(), small_robot()},
        std::pair{geometry::Map::load(std::string(MVNPLAN_SOURCE_DIR) + "/data/apartment.json"), small_robot()},
        std::pair{geometry::Map::load(std::string(MVNPLAN_SOURCE_DIR) + "/data/apartment.json"), wheelchair}}) {
    const ExactWorld fast(map, robot);
    const ExactWorld slow(map, robot, without_fast_paths());
    const auto& b = map.bounds();
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> ux(b.xmin - 0.2, b.xmax + 0.2), uy(b.ymin - 0.2, b.ymax + 0.2), ut(-kPi, kPi),
        step(-0.06, 0.06), turn(-0.05, 0.05), len(0.0, 2.0);
    int free_count = 0, checked = 0;
    for (int i = 0; i < 4000; ++i) {
      const Pose p{ux(rng), uy(rng), ut(rng)};
      const Pose q{p.x + step(rng), p.y + step(rng), p.theta + turn(rng)};
      const double d = len(rng), dt = ut(rng);
      const Pose far{p.x + d * std::cos(p.theta), p.y + d * std::sin(p.theta), p.theta};
      const bool a = fast.pose_free(p), s = slow.pose_free(p);
      ASSERT_EQ(a, s) << "pose " << i;
      ASSERT_EQ(fast.step_free(p, q), slow.step_free(p, q)) << "step " << i;
      // With the heading's cosine and sine given (as the Monte Carlo carries them): the same.
      const double c = std::cos(p.theta), sn = std::sin(p.theta);
      ASSERT_EQ(fast.step_free(p, q, c, sn), slow.step_free(p, q)) << "step " << i;
      ASSERT_EQ(fast.step_margin(p, c, sn), fast.step_margin(p)) << "margin " << i;
      ASSERT_EQ(fast.rotation_free(p.x, p.y, p.theta, dt), slow.rotation_free(p.x, p.y, p.theta, dt)) << "rotation " << i;
      ASSERT_EQ(fast.drive_free(p, far), slow.drive_free(p, far)) << "drive " << i;
      free_count += a ? 1 : 0;
      ++checked;
    }
    // Both outcomes occur often enough for the comparison to mean something.
    EXPECT_GT(free_count, checked / 10) << map.name();
    EXPECT_LT(free_count, checked * 9 / 10) << map.name();
  }
}

// WorldOptions::turned_hulls: the pieces' enclosures turned from one made at heading 0 decide
// every rotation and drive as the enclosures built per piece do, with and without the fast
// paths, on random motions (near walls often: the door frames, the apartment's rooms).
TEST(ExactWorld, TurnedHullsGiveTheSameAnswers) {
  const auto wheelchair = geometry::Robot::load(std::string(MVNPLAN_SOURCE_DIR) + "/data/wheelchair.json");
  const auto apartment = geometry::Map::load(std::string(MVNPLAN_SOURCE_DIR) + "/data/apartment.json");
  for (const auto& [map, robot] : {std::pair{room_map(), small_robot()}, std::pair{apartment, wheelchair}}) {
    for (const bool fast_paths : {true, false}) {
      WorldOptions turned, built;
      turned.clearance_fast_path = built.clearance_fast_path = fast_paths;
      built.turned_hulls = false;
      const ExactWorld a(map, robot, turned), b(map, robot, built);
      const auto& box = map.bounds();
      std::mt19937 rng(23);
      std::uniform_real_distribution<double> ux(box.xmin, box.xmax), uy(box.ymin, box.ymax), ut(-kPi, kPi),
          len(0.0, 3.0);
      int rotations_free = 0, drives_free = 0;
      const int n = fast_paths ? 3000 : 600;
      for (int i = 0; i < n; ++i) {
        const Pose p{ux(rng), uy(rng), ut(rng)};
        const double dt = ut(rng), d = len(rng);
        const Pose far{p.x + d * std::cos(p.theta), p.y + d * std::sin(p.theta), p.theta};
        const bool rotation = a.rotation_free(p.x, p.y, p.theta, dt);
        ASSERT_EQ(rotation, b.rotation_free(p.x, p.y, p.theta, dt)) << "rotation " << i;
        const bool drive = a.drive_free(p, far);
        ASSERT_EQ(drive, b.drive_free(p, far)) << "drive " << i;
        ASSERT_EQ(a.pose_free(p), b.pose_free(p)) << "pose " << i;
        rotations_free += rotation ? 1 : 0;
        drives_free += drive ? 1 : 0;
      }
      // Both outcomes occur often enough for the comparison to mean something.
      EXPECT_GT(rotations_free, n / 20) << map.name();
      EXPECT_LT(rotations_free, n * 19 / 20) << map.name();
      EXPECT_GT(drives_free, n / 20) << map.name();
      EXPECT_LT(drives_free, n * 19 / 20) << map.name();
    }
  }
}

// step_margin: any chain of small motions from a pose whose summed |b - a| + R |turn| stays
// within its margin is free by the separating-axis tests alone (the fast path off), and the margin
// is often positive, so the Monte Carlo skips checks with it.
// On the apartment (a fine clearance grid) and on 8room_000 at 1.6 m cells (819 m wide: a
// coarse grid, the margin then from the obstacle pieces near the footprint).
class StepMargin : public ::testing::TestWithParam<std::pair<const char*, double>> {};

TEST_P(StepMargin, ChainsWithinItAreFree) {
  const auto wheelchair = geometry::Robot::load(std::string(MVNPLAN_SOURCE_DIR) + "/data/wheelchair.json");
  const auto map = geometry::Map::load(std::string(MVNPLAN_SOURCE_DIR) + GetParam().first, {.cell_size = GetParam().second});
  const ExactWorld fast(map, wheelchair);
  const ExactWorld slow(map, wheelchair, without_fast_paths());
  EXPECT_EQ(slow.step_margin({5, 5, 0}), 0.0);
  const double r = fast.footprint_radius();
  const auto& b = map.bounds();
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> ux(b.xmin, b.xmax), uy(b.ymin, b.ymax), ut(-kPi, kPi), unit(-1.0, 1.0);
  int positive = 0, chains = 0;
  for (int i = 0; i < 20000 && chains < 300; ++i) {
    Pose at{ux(rng), uy(rng), ut(rng)};
    const double margin = fast.step_margin(at);
    if (margin <= 0) continue;
    ++positive;
    ASSERT_TRUE(slow.pose_free(at)) << "pose " << i;
    // Steps of about a tenth of the margin, the last ones spending it almost wholly.
    double used = 0;
    for (int k = 0; k < 12; ++k) {
      const double turn = 0.1 * margin / r * unit(rng) * 0.5, len = 0.05 * margin * (1 + unit(rng));
      const double cost = std::abs(len) + r * std::abs(turn);
      if (used + cost >= margin) break;
      used += cost;
      const Pose next{at.x + len * std::cos(at.theta + turn / 2), at.y + len * std::sin(at.theta + turn / 2),
                      at.theta + turn};
      ASSERT_TRUE(slow.step_free(at, next)) << "chain " << i << " step " << k << " margin " << margin;
      at = next;
    }
    ++chains;
  }
  EXPECT_GE(chains, 100);
  EXPECT_GT(positive, 100);
}
INSTANTIATE_TEST_SUITE_P(ExactWorld, StepMargin,
                         ::testing::Values(std::pair{"/data/apartment.json", 1.0},
                                           std::pair{"/data/maps/movingai/8room_000.map", 1.6}));

// The Monte Carlo's generator is splitmix64 as published (Vigna's reference splitmix64.c from
// state 0), and its bits look uniform: each of the 64 bits set in about half the draws.
TEST(MonteCarlo, SplitMix64IsTheReferenceGenerator) {
  SplitMix64 g(0);
  EXPECT_EQ(g(), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(g(), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(g(), 0x06C45D188009454FULL);
  SplitMix64 h(12345);
  std::array<int, 64> ones{};
  constexpr int kDraws = 20000;
  for (int i = 0; i < kDraws; ++i) {
    const uint64_t v = h();
    for (int b = 0; b < 64; ++b) ones[static_cast<size_t>(b)] += static_cast<int>((v >> b) & 1U);
  }
  for (int b = 0; b < 64; ++b) {
    EXPECT_NEAR(ones[static_cast<size_t>(b)], kDraws / 2, 5 * std::sqrt(kDraws / 4.0)) << "bit " << b;
  }
}

// The Monte Carlo makes the same executions with and without the fast paths (the same first
// collision in every run), on random drive-and-turn paths of the wheelchair in the apartment.
TEST(MonteCarlo, SameOutcomesWithoutTheFastPaths) {
  const auto wheelchair = geometry::Robot::load(std::string(MVNPLAN_SOURCE_DIR) + "/data/wheelchair.json");
  const auto map = geometry::Map::load(std::string(MVNPLAN_SOURCE_DIR) + "/data/apartment.json");
  const ExactWorld fast(map, wheelchair);
  const ExactWorld slow(map, wheelchair, without_fast_paths());
  const auto& b = map.bounds();
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> ux(b.xmin, b.xmax), uy(b.ymin, b.ymax), ut(-kPi, kPi), ud(0.2, 1.5);
  int paths = 0, some_fail = 0, some_pass = 0;
  for (int i = 0; i < 500 && paths < 12; ++i) {
    std::vector<Pose> poses{{ux(rng), uy(rng), ut(rng)}};
    if (!slow.pose_free(poses[0])) continue;
    // Nominally free: each drive and turn drawn again until the exact check passes it.
    for (int k = 0, tries = 0; k < 4 && tries < 200; ++tries) {
      const Pose a = poses.back();
      const double d = ud(rng), turn = 0.5 * ut(rng);
      const Pose c{a.x + d * std::cos(a.theta), a.y + d * std::sin(a.theta), a.theta};
      if (!slow.drive_free(a, c) || !slow.rotation_free(c.x, c.y, c.theta, turn)) continue;
      poses.push_back(c);
      poses.push_back({c.x, c.y, c.theta + turn});
      ++k;
    }
    if (poses.size() < 9) continue;
    const auto noise = wheelchair.odometry();
    const auto f = validation::simulate(fast, poses, {2, 5}, noise, 64, 100 + static_cast<uint64_t>(i));
    const auto w = validation::simulate(slow, poses, {2, 5}, noise, 64, 100 + static_cast<uint64_t>(i));
    ASSERT_EQ(f.successes, w.successes) << "path " << i;
    ASSERT_EQ(f.first_collision_at, w.first_collision_at) << "path " << i;
    some_fail += f.successes < f.runs;
    some_pass += f.successes > 0;
    ++paths;
  }
  EXPECT_EQ(paths, 12);
  EXPECT_GT(some_fail, 2);
  EXPECT_GT(some_pass, 2);
}

TEST(CheckPath, FollowsTheMotionRules) {
  const auto map = room_map();
  const auto robot = small_robot();
  const ExactWorld world(map, robot);
  const auto good = check_path(world, {{1.0, 2.0, 0.0}, {4.0, 2.0, 0.0}, {4.0, 2.0, kPi / 2}, {4.0, 2.5, kPi / 2}});
  EXPECT_TRUE(good.valid) << good.problem;
  EXPECT_NEAR(good.length_m, 3.5, 1e-12);
  EXPECT_EQ(good.rotations, 1);
  EXPECT_NEAR(good.rotation_rad, kPi / 2, 1e-12);
  const auto sideways = check_path(world, {{1.0, 2.0, 0.0}, {1.0, 2.5, 0.0}});
  EXPECT_FALSE(sideways.valid);
  EXPECT_EQ(sideways.first_bad_step, 0);
  const auto backward = check_path(world, {{2.0, 2.0, 0.0}, {1.0, 2.0, 0.0}});
  EXPECT_FALSE(backward.valid);
  const auto turning_drive = check_path(world, {{1.0, 2.0, 0.0}, {2.0, 2.2, 0.2}});
  EXPECT_FALSE(turning_drive.valid);
  const auto through_wall = check_path(world, {{1.0, 1.0, 0.0}, {4.0, 1.0, 0.0}});
  EXPECT_FALSE(through_wall.valid);
  EXPECT_EQ(through_wall.first_bad_step, 0);
}

}  // namespace
}  // namespace mvnplan::validation
