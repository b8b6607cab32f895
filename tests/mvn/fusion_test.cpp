// Fusion: the same cells, never more codes than the input, saved() consistent; buddies and
// contained codes collapse; with bitmap recoding never worse than code_bitmap.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "mvnplan/mvn/bitmap.hpp"
#include "mvnplan/mvn/create.hpp"
#include "mvnplan/mvn/setops.hpp"
#include "reference.hpp"

namespace mvnplan::mvn {
namespace {

using ref::kCases;

/// Inputs that fusion can shrink: random codes, boxes cut by Create Code, single cells.
std::vector<Code> fusion_input(std::mt19937& rng, const Space& space) {
  std::vector<Code> set;
  switch (ref::uniform_int(rng, 0, 3)) {
    case 0:
      set = ref::random_set(rng, space, ref::uniform_int(rng, 0, 12));
      break;
    case 1:
      for (int i = ref::uniform_int(rng, 1, 4); i-- > 0;)
        append_codes(space, ref::random_box(rng, space), set);
      break;
    case 2: {
      const Code c = ref::random_code(rng, space, true);
      ref::for_each_cell_of(c, [&](const Point& p) {
        if (set.size() < 512) set.push_back(Code::cell(space, p));
      });
      break;
    }
    default:
      set = ref::random_set(rng, space, ref::uniform_int(rng, 0, 6));
      for (int i = ref::uniform_int(rng, 0, 2); i-- > 0;)
        append_codes(space, ref::random_box(rng, space), set);
      if (!set.empty()) set.push_back(set.front());  // a duplicate
      break;
  }
  return set;
}

void check_fusion(std::span<const Code> set, const Space& space, FusionOptions options) {
  const FusionResult fused = fuse(set, space, options);
  ASSERT_EQ(fused.input_count, set.size());
  ASSERT_LE(fused.codes.size(), set.size());
  ASSERT_EQ(fused.saved(), set.size() - fused.codes.size());
  ASSERT_TRUE(ref::all_fit(fused.codes, space));
  ASSERT_TRUE(ref::same_cells(ref::cells_of(fused.codes, space), ref::cells_of(set, space), space));
  if (options.max_bitmap_cells >= space.cell_count()) {
    // The bitmap recoding is one of the candidates and the smaller result wins.
    ASSERT_LE(fused.codes.size(), code_bitmap(rasterize(set, space)).size());
  }
}

TEST(Fuse, KeepsTheSetWithBitmapRecoding) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(50000 + seed);
    const Space space = ref::random_space(rng, 1 + seed % 3, 1, 5, 0.3);
    const auto set = fusion_input(rng, space);
    SCOPED_TRACE(testing::Message() << "seed " << seed << " " << ref::describe(set));
    check_fusion(set, space, FusionOptions{});
  }
}

TEST(Fuse, KeepsTheSetWithoutBitmap) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(51000 + seed);
    const Space space = ref::random_space(rng, 1 + seed % 3, 1, 5, 0.3);
    const auto set = fusion_input(rng, space);
    SCOPED_TRACE(testing::Message() << "seed " << seed << " " << ref::describe(set));
    check_fusion(set, space, FusionOptions{.max_bitmap_cells = 0});
  }
}

TEST(Fuse, WideSpacesWithoutBitmap) {
  // 16-bit and (10, 10, 6) spaces: too large to enumerate; sameness via set difference.
  int done = 0;
  for (int seed = 0; done < kCases; ++seed) {
    std::mt19937 rng(52000 + seed);
    static const std::array<int, 3> mixed{10, 10, 6};
    const Space space = seed % 2 ? ref::random_space(rng, 2 + seed % 2, 16, 16)
                                 : ref::make_space(std::span<const int>(mixed.data(), 1 + seed % 3));
    std::vector<Code> set = ref::random_set(rng, space, ref::uniform_int(rng, 0, 10));
    const Code parent = ref::random_code(rng, space, true);
    for (int d = 0; d < space.dims(); ++d) {
      if (parent.free_bits(d) == 0) continue;
      // The two halves of `parent` along d are buddies.
      std::array<int, kMaxDims> free{};
      for (int e = 0; e < space.dims(); ++e) free[e] = parent.free_bits(e);
      free[d] -= 1;
      Point lo{};
      for (int e = 0; e < space.dims(); ++e) lo[e] = parent.min(e);
      set.push_back(Code::dyadic(space, lo, std::span<const int>(free.data(), space.dims())));
      lo[d] += uint32_t{1} << free[d];
      set.push_back(Code::dyadic(space, lo, std::span<const int>(free.data(), space.dims())));
      break;
    }
    const FusionResult fused = fuse(set, space, FusionOptions{.max_bitmap_cells = 0});
    if (fused.codes.size() > 200) continue;
    ++done;
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    ASSERT_EQ(fused.input_count, set.size());
    ASSERT_LE(fused.codes.size(), set.size());
    ASSERT_EQ(fused.saved(), set.size() - fused.codes.size());
    ASSERT_TRUE(difference(fused.codes, set, space).empty());
    ASSERT_TRUE(difference(set, fused.codes, space).empty());
    ASSERT_EQ(covered_cells(fused.codes, space), covered_cells(set, space));
  }
}

TEST(Fuse, CellsOfADyadicBoxBecomeTheBox) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(53000 + seed);
    const Space space = ref::random_space(rng, 1 + seed % 3, 1, 4);
    const Code box = ref::random_code(rng, space, true);
    std::vector<Code> cells;
    ref::for_each_cell_of(box, [&](const Point& p) { cells.push_back(Code::cell(space, p)); });
    std::shuffle(cells.begin(), cells.end(), rng);
    const FusionResult fused = fuse(cells, space);
    ASSERT_EQ(fused.codes, std::vector<Code>{box}) << "seed " << seed << " " << box.to_string();
    ASSERT_EQ(fused.saved(), cells.size() - 1);
  }
}

TEST(Fuse, BuddiesAndContainedCodesCollapse) {
  const Space space({5, 5});
  const FusionOptions no_bitmap{.max_bitmap_cells = 0};
  const std::vector<Code> buddies{Code::parse("(100XX, 01XXX)"), Code::parse("(101XX, 01XXX)")};
  EXPECT_EQ(fuse(buddies, space, no_bitmap).codes, std::vector<Code>{Code::parse("(10XXX, 01XXX)")});
  const std::vector<Code> nested{Code::parse("(10XXX, 01XXX)"), Code::parse("(10110, 0110X)"),
                                 Code::parse("(10XXX, 01XXX)"), Code::parse("(1011X, 01XXX)")};
  const FusionResult f = fuse(nested, space, no_bitmap);
  EXPECT_EQ(f.codes, std::vector<Code>{Code::parse("(10XXX, 01XXX)")});
  EXPECT_EQ(f.saved(), 3U);
  // Not buddies: same size, adjacent, but not halves of one dyadic interval.
  const std::vector<Code> apart{Code::parse("(011XX, 01XXX)"), Code::parse("(100XX, 01XXX)")};
  EXPECT_EQ(fuse(apart, space, no_bitmap).codes.size(), 2U);
  EXPECT_EQ(fuse(apart, space).codes.size(), 2U);
  const FusionResult empty = fuse(std::span<const Code>{}, space);
  EXPECT_TRUE(empty.codes.empty());
  EXPECT_EQ(empty.saved(), 0U);
}

}  // namespace
}  // namespace mvnplan::mvn
