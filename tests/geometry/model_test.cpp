// Robots, sectors, grid choice and rasterisation of grid maps at their native resolution
// (CGAL-free checks; the exact differential tests are in exact_test.cpp).
#include <gtest/gtest.h>

#include "../common/names.hpp"

#include <bit>
#include <chrono>
#include <cstdint>
#include <cmath>
#include <numbers>
#include <vector>

#include "mvnplan/geometry/grid.hpp"
#include "mvnplan/geometry/map.hpp"
#include "mvnplan/geometry/robot.hpp"
#include "mvnplan/geometry/robot_model.hpp"
#include "mvnplan/geometry/sectors.hpp"
#include "test_util.hpp"

namespace mvnplan::geometry {
namespace {

using test::public_map;
using test::TempDir;
constexpr double kPi = std::numbers::pi;

// ---- Robots -------------------------------------------------------------------------------

TEST(geometry_robot, LoadsEveryKeyAndNormalisesTheFootprint) {
  TempDir dir;
  const auto p = dir.write("wheelchair.json", R"({"format": "mvnplan-robot/1", "name": "wheelchair",
      "footprint": [[-0.2, 0.3], [0.8, 0.3], [0.8, 0.0], [0.8, -0.3], [-0.2, -0.3]],
      "kinematics": {"model": "differential", "forward_only": false},
      "odometry": {"sigma_d": 0.03, "sigma_drift": 0.01, "sigma_rot": 0.02, "initial_sigma": [0.1, 0.2, 0.3]}})");
  const Robot r = Robot::load(p);
  EXPECT_EQ(r.name(), "wheelchair");
  // Clockwise input reversed, the collinear vertex (0.8, 0) dropped.
  EXPECT_EQ(r.footprint(), (std::vector<Vec2>{{-0.2, -0.3}, {0.8, -0.3}, {0.8, 0.3}, {-0.2, 0.3}}));
  EXPECT_EQ(r.kinematics().model, KinematicModel::kDifferential);
  EXPECT_FALSE(r.kinematics().forward_only);
  EXPECT_TRUE(r.odometry_given());
  EXPECT_EQ(r.odometry(), (Odometry{0.03, 0.01, 0.02, {0.1, 0.2, 0.3}}));
  EXPECT_NEAR(r.radius(), std::hypot(0.8, 0.3), 1e-12);
  EXPECT_NEAR(r.min_width(), 0.6, 1e-12);
  EXPECT_NEAR(r.diameter(), std::hypot(1.0, 0.6), 1e-12);
}

TEST(geometry_robot, DefaultsWhenOptionalKeysAreAbsent) {
  TempDir dir;
  const Robot r = Robot::load(
      dir.write("tri.json", R"({"format": "mvnplan-robot/1", "footprint": [[0, 0], [1, 0], [0, 1]]})"));
  EXPECT_EQ(r.name(), "tri");
  EXPECT_EQ(r.kinematics().model, KinematicModel::kDifferential);
  EXPECT_TRUE(r.kinematics().forward_only);
  EXPECT_FALSE(r.odometry_given());
  EXPECT_EQ(r.odometry(), Odometry{});
  EXPECT_EQ(Odometry{}.sigma_d, 0.02);
  EXPECT_EQ(Odometry{}.initial_sigma[2], 0.0175);
  const Robot partial =
      Robot::load(dir.write("p.json", R"({"format": "mvnplan-robot/1", "footprint": [[0, 0], [1, 0], [0, 1]],
      "odometry": {"sigma_rot": 0.5}, "kinematics": {"model": "holonomic"}})"));
  EXPECT_EQ(partial.odometry().sigma_rot, 0.5);
  EXPECT_EQ(partial.odometry().sigma_d, 0.02);
  EXPECT_EQ(partial.kinematics().model, KinematicModel::kHolonomic);
}

TEST(geometry_robot, FitsOnlyWhenSomeOrientationMightFit) {
  const Map room = Map::from_polygons("room", {0, 0, 4, 1}, {});
  // A 3.5 m x 0.5 m robot fits along the room; a 1.2 m wide one cannot (min width > 1 m).
  EXPECT_TRUE(robot_fits(Robot::from_footprint("long", {{0, 0}, {3.5, 0}, {3.5, 0.5}, {0, 0.5}}), room));
  EXPECT_FALSE(robot_fits(Robot::from_footprint("wide", {{0, 0}, {1.2, 0}, {1.2, 1.2}, {0, 1.2}}), room));
  // A 5 m stick is longer than the diagonal.
  EXPECT_FALSE(robot_fits(Robot::from_footprint("stick", {{0, 0}, {5, 0}, {5, 0.1}, {0, 0.1}}), room));
  // Exactly the room: fits (touching is allowed).
  EXPECT_TRUE(robot_fits(Robot::from_footprint("exact", {{0, 0}, {4, 0}, {4, 1}, {0, 1}}), room));
  EXPECT_NO_THROW(check_robot_fits(Robot::from_footprint("exact", {{0, 0}, {4, 0}, {4, 1}, {0, 1}}), room));
}

// ---- Sectors ------------------------------------------------------------------------------

TEST(geometry_sectors, CentredClosedSectors) {
  for (const int n : {1, 2, 4, 8, 16, 64, 256}) {
    const double w = 2 * kPi / n;
    for (int s = 0; s < n; ++s) {
      EXPECT_DOUBLE_EQ(sector_lo(s, n), (s - 0.5) * w);
      EXPECT_DOUBLE_EQ(sector_hi(s, n), (s + 0.5) * w);
      EXPECT_DOUBLE_EQ(sector_center(s, n), s * w);
      EXPECT_EQ(sector_of(s * w, n), s);
      EXPECT_EQ(sector_of(s * w + 0.49 * w, n), s);
      EXPECT_EQ(sector_of(s * w - 0.49 * w, n), s);
      EXPECT_EQ(sector_of(s * w - 0.49 * w - 2 * kPi, n), s);
      EXPECT_EQ(sector_of(s * w + 0.49 * w + 4 * kPi, n), s);
      // The heading returned lies in the closed sector (mod 2 pi).
      const double theta = wrap_angle(s * w + 0.3 * w);
      double d = theta - sector_lo(s, n);
      d -= 2 * kPi * std::floor(d / (2 * kPi));
      EXPECT_LE(d, w + 1e-12);
    }
    EXPECT_EQ(sector_bits(n), static_cast<int>(std::log2(n)));
  }
  EXPECT_EQ(sector_of(kPi / 8, 8), 1);  // boundary: the counter-clockwise sector
  EXPECT_EQ(sector_of(-kPi / 8 + 1e-12, 8), 0);
  EXPECT_EQ(sector_of(kPi, 2), 1);
  EXPECT_EQ(sector_of(-kPi, 2), 1);
  EXPECT_EQ(sector_of(1e3, 1), 0);
  EXPECT_DOUBLE_EQ(wrap_angle(3 * kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(0.5), 0.5);
  EXPECT_THROW((void)sector_of(NAN, 8), InputError);
}

// The one wrap_angle gives what both former ways gave (fmod, then +-2pi; remainder), bit for bit.
TEST(geometry_sectors, WrapAngleMatchesFmodAndRemainder) {
  const double two_pi = 2 * kPi;
  const auto by_fmod = [&](double t) {
    t = std::fmod(t, two_pi);
    if (t > kPi) t -= two_pi;
    if (t <= -kPi) t += two_pi;
    return t;
  };
  const auto by_remainder = [&](double a) {
    a = std::remainder(a, two_pi);
    return a <= -kPi ? a + two_pi : a;
  };
  std::vector<double> angles{0.0, -0.0, kPi, -kPi, two_pi, -two_pi, 3 * kPi, -3 * kPi, 1e9, -1e9, 1e300};
  for (int k = -4000; k <= 4000; ++k) angles.push_back(k * 0.0123456789 + k * k * 1e-7);
  for (int s = -64; s <= 128; ++s) angles.push_back(s * two_pi / 64);
  for (const double a : angles) {
    EXPECT_EQ(std::bit_cast<uint64_t>(wrap_angle(a)), std::bit_cast<uint64_t>(by_fmod(a))) << a;
    EXPECT_EQ(std::bit_cast<uint64_t>(wrap_angle(a)), std::bit_cast<uint64_t>(by_remainder(a))) << a;
  }
  EXPECT_EQ(wrap_angle(INFINITY), INFINITY);  // non-finite: returned as it is
  EXPECT_TRUE(std::isnan(wrap_angle(NAN)));
}

// ---- Grid choice --------------------------------------------------------------------------

TEST(geometry_grid, ChoosesOriginResolutionAndPowerOfTwoSide) {
  const Map poly = Map::from_polygons("poly", {-1, 2, 9, 7}, {});
  const GridSpec g = choose_grid(poly);
  EXPECT_EQ(g, (GridSpec{-1, 2, 0.05, 8}));          // 200 x 100 cells -> 256
  EXPECT_EQ(choose_grid(poly, 0.625).log2_side, 4);  // exactly 16 cells
  EXPECT_EQ(choose_grid(poly, 0.6).log2_side, 5);    // 17 cells
  EXPECT_EQ(choose_grid(poly, 100.0).log2_side, 0);
  EXPECT_EQ(choose_grid(poly, 0.1).log2_side, 7);  // 10 / 0.1 = 100 exactly (decimal)
  const Map depot = Map::load(public_map("nav2/depot.yaml"));
  EXPECT_EQ(choose_grid(depot), (GridSpec{0, 0, 0.05, 10}));  // 604 x 307 -> 1024
  const Map arena = Map::load(public_map("movingai/arena2.map"), {.cell_size = 0.5});
  EXPECT_EQ(choose_grid(arena), (GridSpec{0, 0, 0.5, 9}));  // 281 x 209 -> 512
  EXPECT_EQ(choose_grid(arena, 0.25).log2_side, 10);
  EXPECT_THROW((void)choose_grid(arena, 0.25, 9), InputError);
}

// ---- Rasterisation of grid maps at native resolution --------------------------------------

class geometry_native_raster : public ::testing::TestWithParam<const char*> {};

TEST_P(geometry_native_raster, IsExactlyTheBlockedCells) {
  const Map map = Map::load(public_map(GetParam()));
  const Raster& r = *map.raster();
  const GridSpec spec = choose_grid(map);
  const auto t0 = std::chrono::steady_clock::now();
  const BlockedGrid g = rasterize(map, spec);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "[ rasterize ] " << GetParam() << " " << spec.side() << "^2 native: " << ms << " ms\n";
  std::size_t mismatches = 0;
  for (int j = 0; j < g.side(); ++j) {
    for (int i = 0; i < g.side(); ++i) {
      const bool want = i >= r.width || j >= r.height || r.is_blocked(i, j);
      if (g.blocked(i, j) != want) ++mismatches;
    }
  }
  EXPECT_EQ(mismatches, 0U);
  // At twice the cell size (aligned): a cell is blocked iff one of its 2 x 2 pixels is.
  const BlockedGrid g2 = rasterize(map, GridSpec{spec.x0, spec.y0, 2 * spec.resolution, spec.log2_side - 1});
  mismatches = 0;
  for (int j = 0; j < g2.side(); ++j) {
    for (int i = 0; i < g2.side(); ++i) {
      bool want = 2 * i + 1 >= r.width || 2 * j + 1 >= r.height;
      for (int dj = 0; dj < 2 && !want; ++dj) {
        for (int di = 0; di < 2 && !want; ++di) want = r.is_blocked(2 * i + di, 2 * j + dj);
      }
      if (g2.blocked(i, j) != want) ++mismatches;
    }
  }
  EXPECT_EQ(mismatches, 0U);
  EXPECT_LT(ms, 1000.0);
}

INSTANTIATE_TEST_SUITE_P(PublicMaps, geometry_native_raster,
                         ::testing::Values("nav2/depot.yaml", "nav2/tb3_sandbox.yaml",
                                           "nav2/map_circular.yaml", "nav2/smoothers_world.yaml",
                                           "movingai/arena2.map", "movingai/8room_000.map",
                                           "bench-mr/moving_ai_scenarios/Berlin_0_256.map",
                                           "bench-mr/moving_ai_scenarios/Denver_1_256.map"),
                         mvnplan::testing_names::map_stem);

TEST(geometry_native_raster, TouchingDoesNotBlock) {
  // One blocked pixel in the middle of a 5 x 5 map: exactly one blocked cell at any
  // aligned origin, none of its neighbours.
  Raster r{5, 5, 0.05, {0.1, -0.3}, std::vector<uint8_t>(25, 0)};
  r.blocked[2 * 5 + 2] = 1;
  const Map map = Map::from_raster("one", r);
  const BlockedGrid g = rasterize(map, choose_grid(map));
  EXPECT_EQ(g.side(), 8);
  for (int j = 0; j < 5; ++j) {
    for (int i = 0; i < 5; ++i) EXPECT_EQ(g.blocked(i, j), i == 2 && j == 2) << i << "," << j;
  }
  // A polygon map with the same square: the same cells.
  const Map poly = Map::from_polygons("sq", {0.1, -0.3, 0.35, -0.05},
                                      {{{0.2, -0.2}, {0.25, -0.2}, {0.25, -0.15}, {0.2, -0.15}}});
  const BlockedGrid gp = rasterize(poly, choose_grid(poly));
  EXPECT_EQ(gp.cells, g.cells);
}

TEST(geometry_robot_model, SweptHullAndMaskBasics) {
  const Robot robot = Robot::from_footprint("box", {{-0.2, -0.25}, {0.6, -0.25}, {0.6, 0.25}, {-0.2, 0.25}});
  for (const int n : {1, 4, 16, 64}) {
    for (int s = 0; s < n; s += std::max(1, n / 4)) {
      const auto hull = swept_hull(robot, s, n);
      ASSERT_GE(hull.size(), 3U);
      const SectorMask mask = robot_sector_mask(robot, s, n, 0.1);
      EXPECT_TRUE(mask.contains(0, 0));
      EXPECT_FALSE(mask.contains(1000, 0));
      std::size_t count = 0;
      for (int b = mask.b_min; b <= mask.b_max(); ++b) {
        for (int a = -100; a <= 100; ++a) count += mask.contains(a, b) ? 1 : 0;
      }
      EXPECT_EQ(count, mask.cell_count());
    }
  }
  // Sector 0 of 64 (heading within pi/64 of 0), r = 0.1: in row b = 0 (|y| < 0.1 m) the
  // hull spans x in about [-2.05, 6.05] cells, so a - 1 < 6.05 and a + 1 > -2.05 give
  // a in [-3, 7]. At exactly heading 0 the span would be [-2, 6] and a in [-2, 6].
  const SectorMask m = robot_sector_mask(robot, 0, 64, 0.1);
  EXPECT_EQ(m.rows[static_cast<std::size_t>(-m.b_min)].a_lo, -3);
  EXPECT_EQ(m.rows[static_cast<std::size_t>(-m.b_min)].a_hi, 7);
  const auto all = robot_sector_masks(robot, 8, 0.1);
  EXPECT_EQ(all.size(), 8U);
  EXPECT_EQ(all[3], robot_sector_mask(robot, 3, 8, 0.1));
}

}  // namespace
}  // namespace mvnplan::geometry
