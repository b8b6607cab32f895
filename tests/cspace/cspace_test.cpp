// The configuration space constructions against brute force: voxel (i, j, s) is free iff no
// blocked cell (i + a, j + b) with (a, b) in the sector's mask (outside the grid is blocked).
#include "mvnplan/cspace/cspace.hpp"

#include "../common/synthetic_masks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace mvnplan::cspace {
namespace {

std::vector<SectorMask> rotating_masks(std::mt19937& rng, int sectors, double scale) {
  return testing::random_masks(rng, sectors, scale);
}

BlockedGrid random_grid(std::mt19937& rng, int log2_side) {
  BlockedGrid g;
  g.spec.log2_side = log2_side;
  const int side = g.side();
  g.cells.assign(static_cast<size_t>(side * side), 0);
  std::uniform_int_distribution<int> cell(0, side - 1);
  for (int r = 0; r < 4; ++r) {
    const int x = cell(rng), y = cell(rng), w = cell(rng) / 3 + 1, h = cell(rng) / 3 + 1;
    for (int j = y; j < std::min(side, y + h); ++j) {
      for (int i = x; i < std::min(side, x + w); ++i) g.cells[static_cast<size_t>(j * side + i)] = 1;
    }
  }
  for (int r = 0; r < side / 2; ++r) g.cells[static_cast<size_t>(cell(rng) * side + cell(rng))] = 1;
  return g;
}

bool brute_free(const BlockedGrid& g, const SectorMask& m, int i, int j) {
  for (int b = m.b_min; b <= m.b_max(); ++b) {
    const auto [lo, hi] = m.rows[static_cast<size_t>(b - m.b_min)];
    for (int a = lo; a <= hi; ++a) {
      if (g.at(i + a, j + b)) return false;
    }
  }
  return true;
}

mvn::Bitmap brute_voxels(const BlockedGrid& g, const std::vector<SectorMask>& masks, const mvn::Space& space) {
  mvn::Bitmap bits(space);
  for (size_t s = 0; s < masks.size(); ++s) {
    for (int j = 0; j < g.side(); ++j) {
      for (int i = 0; i < g.side(); ++i) {
        if (brute_free(g, masks[s], i, j)) {
          bits.set({static_cast<uint32_t>(i), static_cast<uint32_t>(j), static_cast<uint32_t>(s)});
        }
      }
    }
  }
  return bits;
}

TEST(Cspace, DilationMatchesBruteForce) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 3 + trial % 4;  // sides 8 to 64
    const auto grid = random_grid(rng, n);
    const auto masks = rotating_masks(rng, 1 << (trial % 4), 1.0 + trial % 5);
    const auto got = free_voxels_by_dilation(grid, masks);
    ASSERT_EQ(got, brute_voxels(grid, masks, got.space())) << "trial " << trial;
  }
}

TEST(Cspace, PaperConstructionGivesTheSameVoxelsAsDilation) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 3 + trial % 4;
    const auto grid = random_grid(rng, n);
    const auto masks = rotating_masks(rng, 1 << (trial % 4), 1.0 + trial % 6);
    const Model dilation = build(grid, masks, {.construction = Construction::Dilation});
    const Model paper = build(grid, masks, {.construction = Construction::Paper});
    const auto want = mvn::rasterize(dilation.codes, dilation.space);
    EXPECT_EQ(want, brute_voxels(grid, masks, dilation.space)) << "trial " << trial;
    EXPECT_EQ(mvn::rasterize(paper.codes, paper.space), want) << "trial " << trial;
    EXPECT_GT(paper.stats.track_boxes, 0U);
    EXPECT_EQ(dilation.stats.free_voxels, want.count());
    EXPECT_EQ(dilation.tree.size(), dilation.codes.size());
  }
}

TEST(Cspace, RobotModelPartsSplitAtTheCentre) {
  std::mt19937 rng(3);
  const auto masks = rotating_masks(rng, 8, 5.0);
  const RobotModel robot = robot_model(masks);
  const auto all = mvn::rasterize(robot.codes, robot.space);
  for (const auto* part : {&robot.north, &robot.south, &robot.east, &robot.west}) {
    for (const auto& c : *part) {
      const auto b = c.box();
      if (part == &robot.south) { EXPECT_LT(b.hi[1], static_cast<uint32_t>(robot.centre)); }
      if (part == &robot.north) { EXPECT_GE(b.lo[1], static_cast<uint32_t>(robot.centre)); }
      if (part == &robot.west) { EXPECT_LT(b.hi[0], static_cast<uint32_t>(robot.centre)); }
      if (part == &robot.east) { EXPECT_GE(b.lo[0], static_cast<uint32_t>(robot.centre)); }
    }
  }
  // North and south together cover the robot exactly, and so do east and west.
  std::vector<mvn::Code> ns = robot.north, ew = robot.east;
  ns.insert(ns.end(), robot.south.begin(), robot.south.end());
  ew.insert(ew.end(), robot.west.begin(), robot.west.end());
  EXPECT_EQ(mvn::rasterize(ns, robot.space), all);
  EXPECT_EQ(mvn::rasterize(ew, robot.space), all);
  // The model is the reflected mask: robot cell (centre - a, centre - b) for (a, b) in D_s.
  for (size_t s = 0; s < masks.size(); ++s) {
    for (int v = 0; v < static_cast<int>(robot.space.size(1)); ++v) {
      for (int u = 0; u < static_cast<int>(robot.space.size(0)); ++u) {
        EXPECT_EQ(all.test({static_cast<uint32_t>(u), static_cast<uint32_t>(v), static_cast<uint32_t>(s)}),
                  masks[s].contains(robot.centre - u, robot.centre - v));
      }
    }
  }
}

TEST(Cspace, RefusesMalformedInput) {
  BlockedGrid g;
  g.spec.log2_side = 3;
  g.cells.assign(64, 0);
  SectorMask m;
  m.b_min = 0;
  m.rows = {{0, 0}};
  EXPECT_THROW((void)build(g, {m, m, m}), std::invalid_argument);  // 3 sectors
  SectorMask off;
  off.b_min = 1;
  off.rows = {{0, 0}};
  EXPECT_THROW((void)build(g, {off}), std::invalid_argument);  // no (0, 0)
  g.cells.resize(10);
  EXPECT_THROW((void)build(g, {m}), std::invalid_argument);
}

}  // namespace
}  // namespace mvnplan::cspace
