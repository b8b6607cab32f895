// Bitmap, code_bitmap, rasterize and ntree_leaves against cell enumeration and a plain
// recursive region quadtree/octree.
#include "mvnplan/mvn/bitmap.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "mvnplan/mvn/create.hpp"
#include "reference.hpp"

namespace mvnplan::mvn {
namespace {

using ref::kCases;

/// A bitmap with structure and noise: a few filled boxes, some cleared boxes, random cells.
ref::CellSet random_cells(std::mt19937& rng, const Space& space) {
  ref::CellSet cells(ref::cell_total(space), 0);
  auto paint = [&](const Box& b, uint8_t v) {
    for (uint64_t i = 0; i < cells.size(); ++i) {
      const Point p = ref::cell_point(space, i);
      bool in = true;
      for (int d = 0; d < space.dims(); ++d) in = in && p[d] >= b.lo[d] && p[d] <= b.hi[d];
      if (in) cells[i] = v;
    }
  };
  for (int i = ref::uniform_int(rng, 0, 4); i-- > 0;) paint(ref::random_box(rng, space), 1);
  for (int i = ref::uniform_int(rng, 0, 2); i-- > 0;) paint(ref::random_box(rng, space), 0);
  const double noise = ref::coin(rng) ? 0.0 : std::uniform_real_distribution<double>(0.0, 0.5)(rng);
  for (auto& c : cells) {
    if (ref::coin(rng, noise)) c ^= 1U;
  }
  return cells;
}

Bitmap to_bitmap(const ref::CellSet& cells, const Space& space) {
  Bitmap bitmap(space);
  for (uint64_t i = 0; i < cells.size(); ++i) {
    if (cells[i]) bitmap.set(ref::cell_point(space, i));
  }
  return bitmap;
}

Space bitmap_space(std::mt19937& rng, int seed) {
  const int dims = 1 + seed % 3;
  return ref::random_space(rng, dims, 1, dims == 1 ? 8 : (dims == 2 ? 6 : 4));
}

TEST(Bitmap, BasicOperationsMatchEnumeration) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(60000 + seed);
    const Space space = bitmap_space(rng, seed);
    Bitmap bitmap(space);
    ASSERT_EQ(bitmap.count(), 0U);
    ASSERT_EQ(bitmap.space(), space);
    ASSERT_GE(bitmap.words().size() * 64, ref::cell_total(space));
    ref::CellSet cells(ref::cell_total(space), 0);
    for (int op = 0; op < 6; ++op) {
      const bool value = ref::coin(rng, 0.7);
      if (ref::coin(rng)) {
        const Box b = ref::random_box(rng, space);
        bitmap.fill(b, value);
        const ref::CellSet in = ref::cells_of_box(b, space);
        for (size_t i = 0; i < cells.size(); ++i) {
          if (in[i]) cells[i] = value ? 1 : 0;
        }
      } else if (ref::coin(rng)) {
        const Code c = ref::random_code(rng, space, true);
        bitmap.fill(c, value);
        ref::for_each_cell_of(c, [&](const Point& p) { cells[ref::cell_index(space, p)] = value ? 1 : 0; });
      } else {
        const uint64_t i = std::uniform_int_distribution<uint64_t>(0, cells.size() - 1)(rng);
        bitmap.set(ref::cell_point(space, i), value);
        cells[i] = value ? 1 : 0;
      }
    }
    ASSERT_EQ(bitmap.count(), ref::count(cells)) << "seed " << seed;
    for (uint64_t i = 0; i < cells.size(); ++i) {
      const Point p = ref::cell_point(space, i);
      ASSERT_EQ(bitmap.index(p), i);  // x fastest, then y, then theta
      ASSERT_EQ(bitmap.test(p), cells[i] != 0) << "seed " << seed << " cell " << i;
    }
    ASSERT_EQ(bitmap, to_bitmap(cells, space));
  }
}

TEST(Bitmap, RejectsHugeSpaces) {
  EXPECT_THROW((void)Bitmap(Space({16, 16, 16})), MvnError);
  EXPECT_THROW((void)Bitmap(Space({16, 16, 3})), MvnError);  // 2^35 cells
  EXPECT_NO_THROW((void)Bitmap(Space({10, 10})));
}

TEST(CodeBitmap, ExactDisjointCover) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(61000 + seed);
    const Space space = bitmap_space(rng, seed);
    const ref::CellSet cells = random_cells(rng, space);
    const std::vector<Code> codes = code_bitmap(to_bitmap(cells, space));
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    ASSERT_TRUE(ref::all_fit(codes, space));
    ASSERT_TRUE(ref::same_cells(ref::cells_of(codes, space), cells, space));
    ASSERT_TRUE(ref::disjoint_by_count(codes, space));
  }
}

TEST(CodeBitmap, LargerGrids) {
  for (int seed = 0; seed < 100; ++seed) {
    std::mt19937 rng(62000 + seed);
    static const std::array<int, 3> mixed{5, 5, 3};
    const Space space = seed % 2 ? ref::random_space(rng, 2, 7, 8) : ref::make_space(mixed);
    const ref::CellSet cells = random_cells(rng, space);
    const std::vector<Code> codes = code_bitmap(to_bitmap(cells, space));
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    ASSERT_TRUE(ref::same_cells(ref::cells_of(codes, space), cells, space));
    ASSERT_TRUE(ref::disjoint_by_count(codes, space));
  }
}

TEST(CodeBitmap, EmptyFullAndOneDimensional) {
  const Space space({4, 3, 2});
  Bitmap bitmap(space);
  EXPECT_TRUE(code_bitmap(bitmap).empty());
  EXPECT_EQ(ntree_leaves(bitmap), 0U);
  bitmap.fill(Code::whole(space));
  EXPECT_EQ(code_bitmap(bitmap), std::vector<Code>{Code::whole(space)});
  EXPECT_EQ(ntree_leaves(bitmap), 1U);
  // In one dimension both the MVN coding and the binary tree keep the maximal dyadic intervals.
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(63000 + seed);
    const Space line = ref::random_space(rng, 1, 1, 10);
    const Bitmap b = to_bitmap(random_cells(rng, line), line);
    ASSERT_EQ(code_bitmap(b).size(), ntree_leaves(b)) << "seed " << seed;
  }
}

TEST(CodeBitmap, EveryAxisOrderIsAnExactDisjointCover) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(66000 + seed);
    const Space space = bitmap_space(rng, seed);
    const ref::CellSet cells = random_cells(rng, space);
    const Bitmap bitmap = to_bitmap(cells, space);
    std::array<int, kMaxDims> order{0, 1, 2};
    const auto n = static_cast<size_t>(space.dims());
    size_t fewest_any = SIZE_MAX;
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    do {
      const std::vector<Code> codes = code_bitmap(bitmap, std::span<const int>(order.data(), n));
      ASSERT_TRUE(ref::all_fit(codes, space));
      ASSERT_TRUE(ref::same_cells(ref::cells_of(codes, space), cells, space));
      ASSERT_TRUE(ref::disjoint_by_count(codes, space));
      fewest_any = std::min(fewest_any, codes.size());
    } while (std::next_permutation(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n)));
    // The documented default order is the slowest axis first.
    std::array<int, kMaxDims> slowest_first{};
    for (size_t d = 0; d < n; ++d) slowest_first[d] = static_cast<int>(n - 1 - d);
    ASSERT_EQ(code_bitmap(bitmap, std::span<const int>(slowest_first.data(), n)), code_bitmap(bitmap));
    const std::vector<Code> fewest = code_bitmap_fewest(bitmap);
    ASSERT_TRUE(ref::same_cells(ref::cells_of(fewest, space), cells, space));
    ASSERT_TRUE(ref::disjoint_by_count(fewest, space));
    ASSERT_EQ(fewest.size(), fewest_any);
  }
}

TEST(CodeBitmap, RejectsBadAxisOrders) {
  const Bitmap bitmap(Space({3, 3, 2}));
  const std::array<int, 3> repeated{0, 0, 1}, outside{0, 1, 3}, negative{-1, 0, 1};
  const std::array<int, 2> short_order{0, 1};
  EXPECT_THROW((void)code_bitmap(bitmap, repeated), MvnError);
  EXPECT_THROW((void)code_bitmap(bitmap, outside), MvnError);
  EXPECT_THROW((void)code_bitmap(bitmap, negative), MvnError);
  EXPECT_THROW((void)code_bitmap(bitmap, short_order), MvnError);
}

TEST(Rasterize, MatchesEnumeration) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(64000 + seed);
    const Space space = bitmap_space(rng, seed);
    const auto set = ref::random_set(rng, space, ref::uniform_int(rng, 0, 10));
    const Bitmap bitmap = rasterize(set, space);
    ASSERT_EQ(bitmap.space(), space);
    ASSERT_EQ(bitmap, to_bitmap(ref::cells_of(set, space), space)) << "seed " << seed;
    // Round trip: the codes of the raster cover the set's cells.
    ASSERT_TRUE(ref::same_cells(ref::cells_of(code_bitmap(bitmap), space), ref::cells_of(set, space), space));
  }
}

TEST(NtreeLeaves, MatchesRecursiveNtree) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(65000 + seed);
    const Space space = bitmap_space(rng, seed);  // widths differ per dimension
    const ref::CellSet cells = random_cells(rng, space);
    ASSERT_EQ(ntree_leaves(to_bitmap(cells, space)), ref::ntree_leaves_brute(cells, space))
        << "seed " << seed;
  }
}

TEST(NtreeLeaves, KnownShapes) {
  // One quadrant of a 4x4 quadtree is one leaf; a lone cell adds one more.
  const Space space({2, 2});
  Bitmap b(space);
  b.fill(Box{{0, 0, 0}, {1, 1, 0}});
  EXPECT_EQ(ntree_leaves(b), 1U);
  b.set(Point{3, 3, 0});
  EXPECT_EQ(ntree_leaves(b), 2U);
  // Unequal widths: the root of an 8x2 space splits both axes into four 4x1 children.
  const Space flat({3, 1});
  Bitmap f(flat);
  f.fill(Box{{0, 0, 0}, {3, 0, 0}});  // one child
  EXPECT_EQ(ntree_leaves(f), 1U);
  f.fill(Box{{0, 1, 0}, {3, 1, 0}});  // a 4x2 block is two children, not one node
  EXPECT_EQ(ntree_leaves(f), 2U);
}

}  // namespace
}  // namespace mvnplan::mvn
