// The fast validity checks of the baselines: the clearance field against brute force, the fast
// checker against the exact one (sound, and equal where it falls back), and the turn-in-place
// motion model against CONTRACT.md's motion rules.
#include "mvnplan/baselines/validity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "mvnplan/baselines/turn_in_place.hpp"
#include "mvnplan/geometry/geometry.hpp"
#include "mvnplan/validation/exact.hpp"

namespace mvnplan::baselines {
namespace {

using geometry::Pose;
using geometry::Vec2;
constexpr double kPi = std::numbers::pi;

geometry::BlockedGrid random_grid(int log2_side, double density, uint64_t seed, double resolution = 0.1) {
  geometry::BlockedGrid g;
  g.spec = {.x0 = -0.3, .y0 = 0.7, .resolution = resolution, .log2_side = log2_side};
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution blocked(density);
  g.cells.resize(static_cast<size_t>(g.side()) * g.side());
  for (auto& c : g.cells) c = blocked(rng) ? 1 : 0;
  return g;
}

// Distance from q to the closed square of cell (i, j).
double distance_to_cell(const geometry::GridSpec& s, Vec2 q, int i, int j) {
  const double x0 = s.x0 + i * s.resolution, y0 = s.y0 + j * s.resolution;
  const double dx = std::max({x0 - q.x, 0.0, q.x - (x0 + s.resolution)});
  const double dy = std::max({y0 - q.y, 0.0, q.y - (y0 + s.resolution)});
  return std::hypot(dx, dy);
}

// Brute force: distance from q to the blocked cells and to everything outside the grid.
double brute_clearance(const geometry::BlockedGrid& g, Vec2 q) {
  const auto& s = g.spec;
  const double w = g.side() * s.resolution;
  double d = std::min({q.x - s.x0, s.x0 + w - q.x, q.y - s.y0, s.y0 + w - q.y});
  if (d <= 0) return 0;
  for (int j = 0; j < g.side(); ++j) {
    for (int i = 0; i < g.side(); ++i) {
      if (g.blocked(i, j)) d = std::min(d, distance_to_cell(s, q, i, j));
    }
  }
  return d;
}

TEST(ClearanceField, CentreDistancesEqualBruteForce) {
  for (const double density : {0.0, 0.02, 0.2, 0.6}) {
    const auto g = random_grid(4, density, 11);
    const ClearanceField field(g);
    const int side = g.side();
    for (int j = 0; j < side; ++j) {
      for (int i = 0; i < side; ++i) {
        // Nearest blocked centre, with a ring of blocked cells around the grid.
        double best = std::numeric_limits<double>::infinity();
        for (int b = -1; b <= side; ++b) {
          for (int a = -1; a <= side; ++a) {
            const bool outside = a < 0 || b < 0 || a >= side || b >= side;
            if (outside || g.blocked(a, b)) best = std::min(best, std::hypot(a - i, b - j));
          }
        }
        ASSERT_NEAR(field.centre_distance(i, j), best * g.spec.resolution, 1e-12) << i << "," << j;
      }
    }
  }
}

TEST(ClearanceField, IsALowerBoundOnTheTrueClearance) {
  std::mt19937_64 rng(3);
  for (const double density : {0.0, 0.05, 0.3}) {
    const auto g = random_grid(5, density, 17);
    const ClearanceField field(g);
    const double w = g.side() * g.spec.resolution;
    std::uniform_real_distribution<double> ux(g.spec.x0 - 0.2, g.spec.x0 + w + 0.2),
        uy(g.spec.y0 - 0.2, g.spec.y0 + w + 0.2);
    int positive = 0;
    for (int k = 0; k < 3000; ++k) {
      const Vec2 q{ux(rng), uy(rng)};
      const double c = field.clearance(q);
      ASSERT_LE(c, brute_clearance(g, q)) << q.x << "," << q.y;
      if (c > 0) ++positive;
    }
    EXPECT_GT(positive, 300) << "the field should accept something at density " << density;
  }
}

TEST(BoundingCircle, HoldsEveryPointAndIsTightForARectangle) {
  const std::vector<Vec2> rect{{-0.25, -0.33}, {0.85, -0.33}, {0.85, 0.33}, {-0.25, 0.33}};
  const Circle c = bounding_circle(rect);
  EXPECT_NEAR(c.centre.x, 0.3, 1e-9);
  EXPECT_NEAR(c.centre.y, 0.0, 1e-9);
  EXPECT_NEAR(c.radius, std::hypot(0.55, 0.33), 1e-9);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Vec2> pts(3 + trial % 6);
    for (auto& p : pts) p = {u(rng), u(rng)};
    const Circle b = bounding_circle(pts);
    for (const auto& p : pts) ASSERT_LE(std::hypot(p.x - b.centre.x, p.y - b.centre.y), b.radius);
  }
}

TEST(Inflate, HoldsTheFootprintGrownByDelta) {
  const auto robot = geometry::Robot::load(MVNPLAN_SOURCE_DIR "/data/wheelchair.json");
  const double delta = 0.01;
  const auto grown = inflate(robot, delta);
  const auto& fp = grown.footprint();
  ASSERT_EQ(fp.size(), robot.footprint().size());
  // Every point within delta of a footprint vertex is inside the grown polygon (convex, CCW).
  for (const Vec2& v : robot.footprint()) {
    for (int k = 0; k < 64; ++k) {
      const Vec2 p{v.x + delta * std::cos(k * kPi / 32), v.y + delta * std::sin(k * kPi / 32)};
      for (size_t i = 0; i < fp.size(); ++i) {
        const Vec2 a = fp[i], b = fp[(i + 1) % fp.size()];
        ASSERT_GE((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x), -1e-12);
      }
    }
  }
  // Each edge moved out by exactly delta.
  EXPECT_NEAR(fp[0].y, -0.33 - delta, 1e-12);
  EXPECT_NEAR(fp[0].x, -0.25 - delta, 1e-12);
}

TEST(InnerDiscs, LieInsideTheFootprint) {
  const auto robot = geometry::Robot::load(MVNPLAN_SOURCE_DIR "/data/wheelchair.json");
  const auto& fp = robot.footprint();
  const auto discs = inner_discs(fp, 3);
  ASSERT_EQ(discs.size(), 3U);
  for (const Circle& d : discs) {
    EXPECT_GT(d.radius, 0.3);  // the chair is 0.66 m wide
    for (int k = 0; k < 64; ++k) {
      const Vec2 p{d.centre.x + d.radius * std::cos(k * kPi / 32),
                   d.centre.y + d.radius * std::sin(k * kPi / 32)};
      for (size_t i = 0; i < fp.size(); ++i) {
        const Vec2 a = fp[i], b = fp[(i + 1) % fp.size()];
        ASSERT_GE((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x), 0);
      }
    }
  }
  // And the covering circles hold every footprint point (vertices and edge points).
  const auto cover = circle_cover(fp, 3);
  for (size_t i = 0; i < fp.size(); ++i) {
    for (int k = 0; k <= 20; ++k) {
      const Vec2 a = fp[i], b = fp[(i + 1) % fp.size()];
      const Vec2 p{a.x + (b.x - a.x) * k / 20, a.y + (b.y - a.y) * k / 20};
      bool held = false;
      for (const Circle& c : cover) held |= std::hypot(p.x - c.centre.x, p.y - c.centre.y) <= c.radius;
      ASSERT_TRUE(held);
    }
  }
}

TEST(OccupiedCentres, AreInsideObstaclesOrOutsideTheMap) {
  // A speck of a robot at each occupied centre collides (exact checker); the grid's blocked cells
  // hold every occupied centre.
  const auto map = geometry::Map::load(MVNPLAN_SOURCE_DIR "/data/apartment.json");
  const auto speck =
      geometry::Robot::from_footprint("speck", {{-1e-7, -1e-7}, {1e-7, -1e-7}, {1e-7, 1e-7}, {-1e-7, 1e-7}});
  const validation::ExactWorld world(map, speck);
  const auto spec = geometry::choose_grid(map, 0.05);
  const auto occupied = occupied_centres(map, spec);
  const auto blocked = geometry::rasterize(map, spec);
  size_t count = 0;
  for (int j = 0; j < occupied.side(); ++j) {
    for (int i = 0; i < occupied.side(); ++i) {
      if (!occupied.blocked(i, j)) continue;
      ++count;
      ASSERT_TRUE(blocked.blocked(i, j));
      const Pose p{spec.x0 + (i + 0.5) * spec.resolution, spec.y0 + (j + 0.5) * spec.resolution, 0};
      ASSERT_FALSE(world.pose_free(p)) << i << "," << j;
    }
  }
  EXPECT_GT(count, 10000U);
}

class ApartmentChecker : public ::testing::Test {
 protected:
  geometry::Map map = geometry::Map::load(MVNPLAN_SOURCE_DIR "/data/apartment.json");
  geometry::Robot robot = geometry::Robot::load(MVNPLAN_SOURCE_DIR "/data/wheelchair.json");
  FootprintChecker checker{map, robot};
  std::mt19937_64 rng{42};
  Pose random_pose() {
    std::uniform_real_distribution<double> ux(0, 12), uy(0, 9), ut(-kPi, kPi);
    return {ux(rng), uy(rng), ut(rng)};
  }
};

TEST_F(ApartmentChecker, PosesEqualTheExactChecker) {
  for (int k = 0; k < 4000; ++k) {
    const Pose p = random_pose();
    ASSERT_EQ(checker.pose_free(p), checker.exact().pose_free(p)) << p.x << " " << p.y << " " << p.theta;
  }
  const CheckStats s = checker.stats();
  EXPECT_EQ(s.poses, 4000U);
  EXPECT_GT(s.poses_fast, 2000U);  // the fields settle most alone (accepted or rejected)
}

TEST_F(ApartmentChecker, RotationsAndDrivesAreSoundAndAgree) {
  std::uniform_real_distribution<double> turn(-2 * kPi, 2 * kPi), step(-1.5, 1.5);
  int rotations = 0, rotations_agree = 0, drives = 0, drives_agree = 0;
  for (int k = 0; k < 400; ++k) {
    const Pose p = random_pose();
    if (!checker.exact().pose_free(p)) continue;
    const double dth = turn(rng);
    const bool fast = checker.rotation_free(p.x, p.y, p.theta, dth);
    const bool exact = checker.exact().rotation_free(p.x, p.y, p.theta, dth);
    ASSERT_TRUE(!fast || exact) << "unsound rotation at " << p.x << " " << p.y << " " << p.theta << " by "
                                << dth;
    ++rotations;
    rotations_agree += fast == exact;
    const Pose q{p.x + step(rng), p.y + step(rng), p.theta};
    const Pose along{p.x + std::cos(p.theta) * std::abs(step(rng)),
                     p.y + std::sin(p.theta) * std::abs(step(rng)), p.theta};
    for (const Pose& b : {q, along}) {
      const bool f = checker.drive_free(p, b);
      const bool e = checker.exact().drive_free(p, b);
      ASSERT_TRUE(!f || e) << "unsound drive";
      ++drives;
      drives_agree += f == e;
    }
  }
  ASSERT_GT(rotations, 50);
  // Pieces are decided exactly where the field cannot: the same answer up to the enclosures'
  // micrometre slack at piece boundaries.
  EXPECT_GE(rotations_agree, rotations * 99 / 100);
  EXPECT_GE(drives_agree, drives * 99 / 100);
  const CheckStats s = checker.stats();
  EXPECT_GT(s.rotations_fast, 0U);
  EXPECT_GT(s.drives_fast, 0U);
}

// A sampled arc of radius rho and length l from a: poses along it.
Pose on_arc(const Pose& a, double rho, double s, int dir) {
  if (dir == 0) return {a.x + s * std::cos(a.theta), a.y + s * std::sin(a.theta), a.theta};
  const double th = a.theta + dir * s / rho;
  return {a.x + dir * rho * (std::sin(th) - std::sin(a.theta)),
          a.y - dir * rho * (std::cos(th) - std::cos(a.theta)), geometry::wrap_angle(th)};
}

TEST_F(ApartmentChecker, CurveStepsAreSound) {
  // A step accepted by curve_step_free has every pose along the true arc free.
  const double rho = 0.3;
  const double len = std::min(0.02, std::sqrt(8 * rho * checker.inflation()) * 0.999);
  int accepted = 0;
  for (int k = 0; k < 3000; ++k) {
    const Pose a = random_pose();
    const int dir = static_cast<int>(k % 3) - 1;
    const Pose b = on_arc(a, rho, len, dir);
    if (!checker.curve_step_free(a, b, len, 1 / rho)) continue;
    ++accepted;
    for (int i = 0; i <= 20; ++i) {
      const Pose m = on_arc(a, rho, len * i / 20, dir);
      ASSERT_TRUE(checker.exact().pose_free(m))
          << "accepted step collides at " << a.x << " " << a.y << " " << a.theta;
    }
  }
  EXPECT_GT(accepted, 500);
}

// ---- The turn-in-place motion model ------------------------------------------------------------

TEST(TurnInPlace, DecomposeInterpolateEnds) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-3, 3), ut(-kPi, kPi), ut01(0, 1);
  for (int k = 0; k < 500; ++k) {
    const Pose a{u(rng), u(rng), ut(rng)};
    const Pose b = k % 10 == 0 ? Pose{a.x, a.y, ut(rng)} : Pose{u(rng), u(rng), ut(rng)};
    const double w = 0.1;
    EXPECT_EQ(tip::interpolate(a, b, 0, w), a);
    EXPECT_EQ(tip::interpolate(a, b, 1, w), b);
    const tip::Motion m = tip::decompose(a, b);
    const double c = tip::cost(a, b, w);
    EXPECT_NEAR(c, m.drive + w * (std::abs(m.first_turn) + std::abs(m.second_turn)), 1e-12);
    // The cost up to interpolate(t) is t times the cost (the motion is parametrised by cost).
    const double t = ut01(rng);
    const Pose p = tip::interpolate(a, b, t, w);
    EXPECT_NEAR(tip::cost(a, p, w), t * c, 1e-7) << k;
  }
}

TEST(TurnInPlace, ToContractFollowsTheMotionRules) {
  // On an empty room any motion is free; check_path then only judges the CONTRACT motion rules.
  const auto map = geometry::Map::from_polygons("empty", {-100, -100, 100, 100}, {});
  const auto robot =
      geometry::Robot::from_footprint("dot", {{-0.01, -0.01}, {0.01, -0.01}, {0.01, 0.01}, {-0.01, 0.01}});
  const validation::ExactWorld world(map, robot);
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-5, 5), ut(-kPi, kPi);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Pose> states;
    for (int k = 0; k < 2 + trial % 7; ++k) {
      if (k > 0 && k % 3 == 0) {
        states.push_back({states.back().x, states.back().y, ut(rng)});  // a pure rotation
      } else {
        states.push_back({u(rng), u(rng), ut(rng)});
      }
    }
    const auto poses = tip::to_contract(states);
    const auto report = validation::check_path(world, poses);
    ASSERT_TRUE(report.valid) << report.problem;
    EXPECT_EQ(poses.front(),
              (Pose{states.front().x, states.front().y, geometry::wrap_angle(states.front().theta)}));
    EXPECT_NEAR(poses.back().x, states.back().x, 1e-12);
    EXPECT_NEAR(poses.back().y, states.back().y, 1e-12);
    EXPECT_NEAR(geometry::wrap_angle(poses.back().theta - states.back().theta), 0, 1e-12);
    double drive = 0;
    for (size_t i = 0; i + 1 < states.size(); ++i) drive += tip::decompose(states[i], states[i + 1]).drive;
    EXPECT_NEAR(report.length_m, drive, 1e-9);
    // Never two rotations in a row that could have been one.
    for (size_t i = 0; i + 2 < poses.size(); ++i) {
      const bool r1 = poses[i].x == poses[i + 1].x && poses[i].y == poses[i + 1].y;
      const bool r2 = poses[i + 1].x == poses[i + 2].x && poses[i + 1].y == poses[i + 2].y;
      if (r1 && r2) {
        const double sum = geometry::wrap_angle(poses[i + 1].theta - poses[i].theta) +
                           geometry::wrap_angle(poses[i + 2].theta - poses[i + 1].theta);
        EXPECT_GE(std::abs(sum), kPi - 1e-6);
      }
    }
  }
}

TEST(TurnInPlace, MergesSuccessiveTurnsIntoOne) {
  // Drive east, stop facing north-east, drive north: the turn to 45 degrees and the turn on to 90
  // degrees become one rotation.
  const std::vector<Pose> states{{0, 0, 0}, {1, 0, kPi / 4}, {1, 1, kPi / 2}};
  const auto poses = tip::to_contract(states);
  ASSERT_EQ(poses.size(), 4U);
  EXPECT_EQ(poses[1], (Pose{1, 0, 0}));
  EXPECT_NEAR(poses[2].theta, kPi / 2, 1e-12);
  EXPECT_EQ(poses[3], (Pose{1, 1, kPi / 2}));
}

TEST_F(ApartmentChecker, MotionFreeIsTheExactSweep) {
  std::uniform_real_distribution<double> d(-1.5, 1.5), ut(-kPi, kPi);
  int tested = 0;
  for (int k = 0; k < 300; ++k) {
    const Pose a = random_pose();
    if (!checker.exact().pose_free(a)) continue;
    const Pose b{a.x + d(rng), a.y + d(rng), ut(rng)};
    const tip::Motion m = tip::decompose(a, b);
    const auto& e = checker.exact();
    const bool exact = e.rotation_free(a.x, a.y, a.theta, m.first_turn) &&
                       e.drive_free({a.x, a.y, m.heading}, {b.x, b.y, m.heading}) &&
                       e.rotation_free(b.x, b.y, m.heading, m.second_turn);
    const bool fast = tip::motion_free(checker, a, b);
    ASSERT_TRUE(!fast || exact);
    ++tested;
  }
  EXPECT_GT(tested, 50);
}

}  // namespace
}  // namespace mvnplan::baselines
