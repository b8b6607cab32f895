// The paper construction (section 6.2 steps 1-6, on codes) against the dilation and against
// an independent brute force that stamps every blocked cell (and every cell outside the
// grid) with the reflected mask of each sector: voxel (i, j, s) is free iff no blocked
// (i + a, j + b) with (a, b) in D_s.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>

#include "../common/synthetic_masks.hpp"
#include "mvnplan/cspace/cspace.hpp"
#include "mvnplan/cspace/from_geometry.hpp"
#include "mvnplan/geometry/robot_model.hpp"

namespace mvnplan::cspace {
namespace {

// Free voxels by stamping, one byte per voxel, index (s * side + j) * side + i.
std::vector<uint8_t> stamped_free(const BlockedGrid& g, const std::vector<SectorMask>& masks) {
  const int side = g.side();
  const auto plane = static_cast<size_t>(side) * static_cast<size_t>(side);
  std::vector<uint8_t> free(plane * masks.size(), 1);
  for (size_t s = 0; s < masks.size(); ++s) {
    const SectorMask& m = masks[s];
    const int r = m.reach();
    uint8_t* out = free.data() + s * plane;
    for (int bj = -r - 1; bj <= side + r; ++bj) {
      for (int bi = -r - 1; bi <= side + r; ++bi) {
        if (!g.at(bi, bj)) continue;  // outside the grid counts as blocked
        // Blocked cell (bi, bj) blocks every q with q + d = (bi, bj), d in D_s.
        for (int b = m.b_min; b <= m.b_max(); ++b) {
          const int j = bj - b;
          if (j < 0 || j >= side) continue;
          const auto [lo, hi] = m.rows[static_cast<size_t>(b - m.b_min)];
          for (int i = std::max(0, bi - hi); i <= std::min(side - 1, bi - lo); ++i) {
            out[static_cast<size_t>(j) * side + i] = 0;
          }
        }
      }
    }
  }
  return free;
}

std::vector<uint8_t> voxels_of(const Model& m) {
  const int side = static_cast<int>(m.space.size(0));
  const auto plane = static_cast<size_t>(side) * static_cast<size_t>(side);
  std::vector<uint8_t> v(plane * m.space.size(2), 0);
  for (const mvn::Code& c : m.codes) {
    for (uint32_t s = c.min(2); s <= c.max(2); ++s) {
      for (uint32_t j = c.min(1); j <= c.max(1); ++j) {
        for (uint32_t i = c.min(0); i <= c.max(0); ++i) {
          uint8_t& cell = v[s * plane + static_cast<size_t>(j) * side + i];
          EXPECT_EQ(cell, 0) << "codes overlap at " << i << ", " << j << ", " << s;
          cell = 1;
        }
      }
    }
  }
  return v;
}

std::vector<mvn::Code> sorted(std::vector<mvn::Code> codes) {
  std::sort(codes.begin(), codes.end(), mvn::trie_less);
  return codes;
}

std::string method_of(const Model& m, const std::string& step) {
  for (const auto& s : m.stats.steps) {
    if (s.step == step) return s.method;
  }
  return "(none)";
}

BlockedGrid random_map(std::mt19937& rng, int log2_side) {
  BlockedGrid g;
  g.spec.log2_side = log2_side;
  const int side = g.side();
  g.cells.assign(static_cast<size_t>(side) * static_cast<size_t>(side), 0);
  std::uniform_int_distribution<int> cell(0, side - 1);
  const int rects = 4 + side / 16;
  for (int r = 0; r < rects; ++r) {
    const int x = cell(rng), y = cell(rng), w = cell(rng) / 6 + 1, h = cell(rng) / 6 + 1;
    for (int j = y; j < std::min(side, y + h); ++j) {
      for (int i = x; i < std::min(side, x + w); ++i) g.cells[static_cast<size_t>(j) * side + i] = 1;
    }
  }
  for (int r = 0; r < side; ++r) g.cells[static_cast<size_t>(cell(rng)) * side + cell(rng)] = 1;
  return g;
}

void expect_same(const BlockedGrid& grid, const std::vector<SectorMask>& masks, const std::string& label) {
  const Model dilation = build(grid, masks, {.construction = Construction::Dilation});
  const Model paper = build(grid, masks, {.construction = Construction::Paper});
  const auto want = stamped_free(grid, masks);
  ASSERT_EQ(voxels_of(dilation), want) << label << ": dilation";
  ASSERT_EQ(voxels_of(paper), want) << label << ": paper";
  // Fusion recodes theta, then y, then x first, as the dilation's bitmap coding does: the
  // same codes, not only the same cells.
  EXPECT_EQ(sorted(paper.codes), sorted(dilation.codes)) << label;
  EXPECT_EQ(paper.stats.codes_after_fusion, paper.codes.size());
  EXPECT_GE(paper.stats.codes_before_fusion, paper.stats.codes_after_fusion);
  for (const char* step : {"c_space", "contour", "robot_model", "track", "complement", "fusion"}) {
    EXPECT_EQ(method_of(paper, step), "codes") << label << ": step " << step;
  }
}

TEST(PaperOnCodes, RandomMapsMatchDilationAndBruteForce) {
  std::mt19937 rng(20261217);
  // Sides 8 to 256 and 1 to 64 sectors, unrelated random convex masks per sector.
  const struct {
    int log2_side, log2_sectors, trials;
    double scale;
  } cases[] = {{3, 0, 6, 1.5}, {4, 2, 6, 2.5}, {5, 3, 6, 3.5}, {6, 4, 4, 4.0},
               {7, 5, 3, 5.0}, {7, 6, 3, 6.0}, {8, 5, 2, 7.0}, {8, 6, 5, 6.0}};
  for (const auto& c : cases) {
    for (int t = 0; t < c.trials; ++t) {
      const auto grid = random_map(rng, c.log2_side);
      const auto masks = testing::random_masks(rng, 1 << c.log2_sectors, c.scale + t % 3);
      expect_same(grid, masks, "side " + std::to_string(grid.side()) + ", " + std::to_string(masks.size()) +
                                   " sectors, trial " + std::to_string(t));
    }
  }
}

TEST(PaperOnCodes, EmptyAndFullMaps) {
  std::mt19937 rng(5);
  const auto masks = testing::random_masks(rng, 8, 3.0);
  BlockedGrid g;
  g.spec.log2_side = 5;
  g.cells.assign(32 * 32, 0);
  expect_same(g, masks, "empty map");  // only the grid's border blocks
  g.cells.assign(32 * 32, 1);
  expect_same(g, masks, "full map");
  g.cells[5 * 32 + 7] = 0;
  expect_same(g, masks, "one free cell");
}

// Theta fusion has work only when sectors share codes: masks of a rotating rectangle.
TEST(PaperOnCodes, FusionMergesAlongTheta) {
  std::mt19937 rng(9);
  const auto grid = random_map(rng, 7);
  std::vector<SectorMask> masks;
  for (int s = 0; s < 32; ++s) {
    SectorMask m;
    const int half = s < 16 ? 3 : 1;  // two groups of identical sectors
    m.b_min = -2;
    for (int b = -2; b <= 2; ++b) m.rows.emplace_back(-half, half);
    masks.push_back(m);
  }
  expect_same(grid, masks, "two groups of sectors");
  const Model paper = build(grid, masks, {.construction = Construction::Paper});
  EXPECT_LT(paper.stats.codes_after_fusion, paper.stats.codes_before_fusion);
}

struct MapCase {
  const char* name;
  const char* path;
  double cell_size;
  double resolution;
};

class RepositoryMaps : public ::testing::TestWithParam<MapCase> {};

TEST_P(RepositoryMaps, PaperMatchesDilationAndBruteForce) {
  const MapCase& c = GetParam();
  const std::string root = MVNPLAN_SOURCE_DIR;
  geometry::MapLoadOptions load;
  load.cell_size = c.cell_size;
  const auto map = geometry::Map::load(root + "/" + c.path, load);
  const auto robot = geometry::Robot::load(root + "/data/wheelchair.json");
  const int sectors = 16;
  ModelOptions options;
  options.sectors = sectors;
  options.resolution = c.resolution;
  const BuiltModel built = build_model(map, robot, options);
  const BlockedGrid& grid = built.blocked;
  const std::vector<SectorMask> masks = geometry::robot_sector_masks(robot, sectors, built.grid.resolution);
  expect_same(grid, masks, c.name);
  // The command line's path (build_model) gives the same model.
  options.construction = Construction::Paper;
  const BuiltModel paper = build_model(map, robot, options);
  EXPECT_EQ(sorted(paper.model.codes), sorted(built.model.codes)) << c.name;
}

INSTANTIATE_TEST_SUITE_P(
    Maps, RepositoryMaps,
    ::testing::Values(MapCase{"apartment", "data/apartment.json", 1.0, 0.1},
                      MapCase{"tb3_sandbox", "data/maps/nav2/tb3_sandbox.yaml", 1.0, 0.1},
                      MapCase{"depot", "data/maps/nav2/depot.yaml", 1.0, 0.2},
                      MapCase{"map_circular", "data/maps/nav2/map_circular.yaml", 1.0, 0.1},
                      MapCase{"smoothers_world", "data/maps/nav2/smoothers_world.yaml", 1.0, 0.1},
                      MapCase{"office_scan_1", "data/maps/generated/office_scan_1.yaml", 1.0, 0.1},
                      MapCase{"arena2", "data/maps/movingai/arena2.map", 1.2, 0.6},
                      MapCase{"room8", "data/maps/movingai/8room_000.map", 1.2, 0.6},
                      MapCase{"Berlin_0_256", "data/maps/bench-mr/moving_ai_scenarios/Berlin_0_256.map", 0.5, 0.25}),
    [](const ::testing::TestParamInfo<MapCase>& p) { return std::string(p.param.name); });

// The library names the limit by its own name (the command line adds --max-memory).
TEST(BuildModel, TooLargeForTheMemoryLimit) {
  const std::string root = MVNPLAN_SOURCE_DIR;
  const auto map = geometry::Map::load(root + "/data/apartment.json");
  const auto robot = geometry::Robot::load(root + "/data/wheelchair.json");
  try {
    (void)build_model(map, robot, {.sectors = 64, .resolution = 0.05, .max_memory_bytes = std::uint64_t{1} << 20});
    FAIL() << "no ModelTooLarge";
  } catch (const ModelTooLarge& e) {
    EXPECT_EQ(e.place(), "model size");
    EXPECT_EQ(e.side, 256);
    EXPECT_EQ(e.limit_bytes, std::uint64_t{1} << 20);
    EXPECT_NE(e.problem().find("more than the memory limit of 1 MiB; choose a coarser resolution, fewer sectors"),
              std::string::npos)
        << e.problem();
    EXPECT_EQ(e.problem().find("--"), std::string::npos) << e.problem();
  }
}

}  // namespace
}  // namespace mvnplan::cspace
