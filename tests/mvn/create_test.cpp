// Create Code (section 5.1), boxes, translation and clipped boxes, against exhaustive minimal
// decompositions, cell enumeration and interval arithmetic.
#include "mvnplan/mvn/create.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "reference.hpp"

namespace mvnplan::mvn {
namespace {

using ref::kCases;

/// Exact cover of [lo, hi], increasing, aligned, and within the O(log) bound.
::testing::AssertionResult valid_decomposition(const std::vector<DyadicInterval>& parts, uint32_t lo,
                                               uint32_t hi, int width) {
  uint64_t next = lo;
  for (const DyadicInterval& p : parts) {
    if (p.level < 0 || p.level > width) return ::testing::AssertionFailure() << "level " << p.level;
    if ((p.lo & ref::mask(p.level)) != 0) {
      return ::testing::AssertionFailure()
             << "interval at " << p.lo << " of level " << p.level << " not aligned";
    }
    if (p.lo != next) return ::testing::AssertionFailure() << "gap or overlap at " << next;
    if (p.hi() != p.lo + (uint32_t{1} << p.level) - 1) return ::testing::AssertionFailure() << "hi()";
    next = uint64_t{p.hi()} + 1;
  }
  if (next != uint64_t{hi} + 1)
    return ::testing::AssertionFailure() << "cover ends at " << next << " not " << hi + 1;
  const uint64_t length = uint64_t{hi} - lo + 1;
  const size_t bound = static_cast<size_t>(std::max(1, 2 * ref::floor_log2(length)));
  if (parts.size() > bound || parts.size() > static_cast<size_t>(std::max(1, 2 * width))) {
    return ::testing::AssertionFailure() << parts.size() << " intervals for length " << length;
  }
  // Minimal covers never hold two buddies (they would merge into their parent).
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    const DyadicInterval& a = parts[i];
    const DyadicInterval& b = parts[i + 1];
    if (a.level == b.level && a.level < width && (a.lo >> (a.level + 1)) == (b.lo >> (b.level + 1))) {
      return ::testing::AssertionFailure() << "buddies at " << a.lo << " and " << b.lo;
    }
  }
  return ::testing::AssertionSuccess();
}

/// The documented greedy rule: each interval is the largest admissible one at its start.
::testing::AssertionResult greedy(const std::vector<DyadicInterval>& parts, uint32_t hi, int width) {
  for (const DyadicInterval& p : parts) {
    const int bigger = p.level + 1;
    if (bigger <= width && (p.lo & ref::mask(bigger)) == 0 &&
        uint64_t{p.lo} + (uint64_t{1} << bigger) - 1 <= hi) {
      return ::testing::AssertionFailure() << "a level-" << bigger << " interval fits at " << p.lo;
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(CreateIntervals, ExhaustiveSmallWidthsAreMinimal) {
  int cases = 0;
  for (int width = 0; width <= 7; ++width) {
    for (uint32_t lo = 0; lo < (uint32_t{1} << width); ++lo) {
      for (uint32_t hi = lo; hi < (uint32_t{1} << width); ++hi) {
        const auto parts = create_intervals(lo, hi, width);
        ASSERT_TRUE(valid_decomposition(parts, lo, hi, width)) << lo << ".." << hi << " width " << width;
        ASSERT_EQ(parts.size(), static_cast<size_t>(ref::min_dyadic_count(lo, hi))) << lo << ".." << hi;
        ++cases;
      }
    }
  }
  EXPECT_GT(cases, kCases);
}

TEST(CreateIntervals, RandomWideIntervals) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(20000 + seed);
    const int width = ref::uniform_int(rng, 8, 16);
    uint32_t lo = ref::uniform_u32(rng, 0, ref::mask(width)), hi = ref::uniform_u32(rng, 0, ref::mask(width));
    if (lo > hi) std::swap(lo, hi);
    if (ref::coin(rng, 0.3)) hi = std::min<uint32_t>(ref::mask(width), lo + ref::uniform_u32(rng, 0, 40));
    const auto parts = create_intervals(lo, hi, width);
    SCOPED_TRACE(testing::Message() << "seed " << seed << " [" << lo << ", " << hi << "] width " << width);
    ASSERT_TRUE(valid_decomposition(parts, lo, hi, width));
    ASSERT_TRUE(greedy(parts, hi, width));
    if (seed < 150) {
      ASSERT_EQ(parts.size(), static_cast<size_t>(ref::min_dyadic_count(lo, hi)));
    }
  }
}

TEST(CreateIntervals, CallbackFormAgrees) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(20500 + seed);
    const int width = ref::uniform_int(rng, 0, 16);
    uint32_t lo = ref::uniform_u32(rng, 0, ref::mask(width)), hi = ref::uniform_u32(rng, 0, ref::mask(width));
    if (lo > hi) std::swap(lo, hi);
    std::vector<DyadicInterval> visited;
    for_each_dyadic_interval(lo, hi, [&](DyadicInterval iv) { visited.push_back(iv); });
    ASSERT_EQ(visited, create_intervals(lo, hi, width)) << lo << ".." << hi;
  }
}

TEST(CreateIntervals, WorstCaseBound) {
  // [1, 2^n - 2] needs 2(n - 1) intervals: 1, 2-3, 4-7, ..., then back down.
  for (int width = 2; width <= 16; ++width) {
    const auto parts = create_intervals(1, ref::mask(width) - 1, width);
    EXPECT_EQ(parts.size(), static_cast<size_t>(2 * (width - 1))) << width;
  }
  const auto whole = create_intervals(0, 0xFFFF, 16);
  ASSERT_EQ(whole.size(), 1U);
  EXPECT_EQ(whole[0], (DyadicInterval{0, 16}));
}

TEST(CreateIntervals, RejectsBadArguments) {
  EXPECT_THROW((void)create_intervals(5, 4, 4), MvnError);
  EXPECT_THROW((void)create_intervals(0, 16, 4), MvnError);
  EXPECT_THROW((void)create_intervals(16, 16, 4), MvnError);
  EXPECT_THROW((void)create_intervals(0, 1, 17), MvnError);
  EXPECT_NO_THROW((void)create_intervals(0, 0, 0));
  EXPECT_NO_THROW((void)create_intervals(0, 15, 4));
}

// --- boxes --------------------------------------------------------------------------------------

size_t product_of_interval_counts(const Space& space, const Box& box) {
  size_t n = 1;
  for (int d = 0; d < space.dims(); ++d) n *= create_intervals(box.lo[d], box.hi[d], space.width(d)).size();
  return n;
}

TEST(CreateCodes, BoxesMatchEnumeration) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(21000 + seed);
    const Space space = ref::random_space(rng, 1 + seed % 3, 1, 5);
    const Box box = ref::random_box(rng, space);
    const std::vector<Code> codes = create_codes(space, box);
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    ASSERT_TRUE(ref::all_fit(codes, space));
    ASSERT_TRUE(ref::same_cells(ref::cells_of(codes, space), ref::cells_of_box(box, space), space));
    ASSERT_TRUE(ref::pairwise_disjoint(codes));
    // Section 5.1: the number of codes is the product of the per-dimension counts.
    ASSERT_EQ(codes.size(), product_of_interval_counts(space, box));
  }
}

TEST(CreateCodes, WideAndMixedWidths) {
  int done = 0;
  for (int seed = 0; done < kCases; ++seed) {
    std::mt19937 rng(22000 + seed);
    static const std::array<int, 3> mixed{10, 10, 6};
    const Space space = seed % 2 ? ref::random_space(rng, 1 + seed % 3, 16, 16)
                                 : ref::make_space(std::span<const int>(mixed.data(), 1 + seed % 3));
    const Box box = ref::random_box(rng, space);
    if (product_of_interval_counts(space, box) > 400) continue;  // keeps the O(n^2) check cheap
    ++done;
    const std::vector<Code> codes = create_codes(space, box);
    std::array<ref::IntervalUnion, kMaxDims> expected;
    for (int d = 0; d < space.dims(); ++d)
      expected[d] = ref::place_interval(box.lo[d], box.hi[d], space.size(d), false);
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    ASSERT_TRUE(ref::all_fit(codes, space));
    ASSERT_TRUE(ref::exact_product_cover(codes, expected, space.dims()));
    ASSERT_EQ(codes.size(), product_of_interval_counts(space, box));
  }
}

TEST(CreateCodes, AppendKeepsWhatIsThere) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(23000 + seed);
    const Space space = ref::random_space(rng, 1 + seed % 3, 1, 8);
    const Box box = ref::random_box(rng, space);
    std::vector<Code> out = ref::random_set(rng, space, ref::uniform_int(rng, 0, 3));
    const std::vector<Code> before = out;
    append_codes(space, box, out);
    const std::vector<Code> fresh = create_codes(space, box);
    ASSERT_EQ(out.size(), before.size() + fresh.size());
    ASSERT_TRUE(std::equal(before.begin(), before.end(), out.begin()));
    ASSERT_TRUE(
        std::equal(fresh.begin(), fresh.end(), out.begin() + static_cast<std::ptrdiff_t>(before.size())));
  }
}

TEST(CreateCodes, RejectsEmptyOrOutsideBoxes) {
  const Space space({4, 4});
  EXPECT_THROW((void)create_codes(space, Box{{3, 0, 0}, {2, 5, 0}}), MvnError);
  EXPECT_THROW((void)create_codes(space, Box{{0, 0, 0}, {16, 5, 0}}), MvnError);
  EXPECT_THROW((void)create_codes(space, Box{{0, 0, 0}, {3, 16, 0}}), MvnError);
  std::vector<Code> out;
  EXPECT_THROW(append_codes(space, Box{{0, 7, 0}, {0, 6, 0}}, out), MvnError);
  const auto whole = create_codes(space, Box{{0, 0, 0}, {15, 15, 0}});
  ASSERT_EQ(whole.size(), 1U);
  EXPECT_EQ(whole[0], Code::whole(space));
}

// --- translate ----------------------------------------------------------------------------------

std::array<int64_t, kMaxDims> random_offset(std::mt19937& rng, const Space& space) {
  std::array<int64_t, kMaxDims> offset{};
  for (int d = 0; d < space.dims(); ++d) {
    const int64_t size = space.size(d);
    offset[d] = ref::coin(rng, 0.6) ? ref::uniform_int(rng, -3, 3)
                                    : std::uniform_int_distribution<int64_t>(-2 * size, 2 * size)(rng);
  }
  return offset;
}

TEST(Translate, ClipsAndWrapsLikeEnumeration) {
  int empty = 0;
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(24000 + seed);
    const Space space = ref::random_space(rng, 1 + seed % 3, 1, 5, 0.4);
    const Code code = ref::random_code(rng, space, true);
    const auto offset = random_offset(rng, space);
    const std::vector<Code> moved = translate(code, offset, space);
    ref::CellSet expected(ref::cell_total(space), 0);
    ref::for_each_cell_of(code, [&](const Point& p) {
      Point q{};
      for (int d = 0; d < space.dims(); ++d) {
        const int64_t size = space.size(d);
        int64_t v = int64_t{p[d]} + offset[d];
        if (space.periodic(d)) v = ((v % size) + size) % size;
        if (v < 0 || v >= size) return;  // clipped
        q[d] = static_cast<uint32_t>(v);
      }
      expected[ref::cell_index(space, q)] = 1;
    });
    SCOPED_TRACE(testing::Message() << "seed " << seed << " " << code.to_string() << " by (" << offset[0]
                                    << ", " << offset[1] << ", " << offset[2] << ")");
    ASSERT_TRUE(ref::all_fit(moved, space));
    ASSERT_TRUE(ref::same_cells(ref::cells_of(moved, space), expected, space));
    ASSERT_TRUE(ref::disjoint_by_count(moved, space));
    ASSERT_EQ(moved.empty(), ref::count(expected) == 0);
    empty += moved.empty() ? 1 : 0;
  }
  EXPECT_GT(empty, 0);
  EXPECT_LT(empty, kCases / 2);
}

TEST(Translate, WideAndMixedWidths) {
  int done = 0;
  for (int seed = 0; done < kCases; ++seed) {
    std::mt19937 rng(25000 + seed);
    static const std::array<int, 3> mixed{10, 10, 6};
    static const std::array<bool, 3> theta{false, false, true};
    const int dims = 1 + seed % 3;
    const Space space = seed % 2 ? ref::random_space(rng, dims, 16, 16, 0.4)
                                 : ref::make_space(std::span<const int>(mixed.data(), dims),
                                                   std::span<const bool>(theta.data(), dims));
    const Code code = ref::random_code(rng, space, true);
    const auto offset = random_offset(rng, space);
    const std::vector<Code> moved = translate(code, offset, space);
    if (moved.size() > 500) continue;  // keeps the O(n^2) disjointness check cheap
    ++done;
    std::array<ref::IntervalUnion, kMaxDims> expected;
    bool empty = false;
    for (int d = 0; d < dims; ++d) {
      expected[d] =
          ref::place_interval(int64_t{ref::word_lo(code, d)} + offset[d],
                              int64_t{ref::word_hi(code, d)} + offset[d], space.size(d), space.periodic(d));
      empty = empty || expected[d].parts.empty();
    }
    SCOPED_TRACE(testing::Message() << "seed " << seed << " " << code.to_string());
    ASSERT_TRUE(ref::all_fit(moved, space));
    if (empty) {
      ASSERT_TRUE(moved.empty());
    } else {
      ASSERT_TRUE(ref::exact_product_cover(moved, expected, dims));
    }
  }
}

TEST(Translate, ZeroOffsetIsIdentity) {
  std::mt19937 rng(26000);
  for (int i = 0; i < kCases; ++i) {
    const Space space = ref::random_space(rng, 1 + i % 3, 1, 16, 0.5);
    const Code code = ref::random_code(rng, space);
    const std::vector<Code> moved = translate(code, {0, 0, 0}, space);
    ASSERT_EQ(moved, std::vector<Code>{code}) << code.to_string();
  }
}

// --- append_codes_clipped -----------------------------------------------------------------------

struct SignedBox {
  std::array<int64_t, kMaxDims> lo{}, hi{};
  bool over_full = false;  // wider than a periodic dimension
};

SignedBox random_signed_box(std::mt19937& rng, const Space& space) {
  SignedBox b;
  for (int d = 0; d < space.dims(); ++d) {
    const int64_t size = space.size(d);
    std::uniform_int_distribution<int64_t> pick(-size - 3, 2 * size + 3);
    int64_t x = pick(rng), y = pick(rng);
    if (ref::coin(rng, 0.3)) y = x + ref::uniform_int(rng, 0, 3);
    if (x > y) std::swap(x, y);
    b.lo[d] = x;
    b.hi[d] = y;
    b.over_full = b.over_full || (space.periodic(d) && y - x + 1 > size);
  }
  return b;
}

TEST(AppendCodesClipped, ClipsAndWrapsLikeEnumeration) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(27000 + seed);
    const Space space = ref::random_space(rng, 1 + seed % 3, 1, 5, 0.4);
    const SignedBox box = random_signed_box(rng, space);
    std::vector<Code> out = ref::random_set(rng, space, ref::uniform_int(rng, 0, 2));
    const std::vector<Code> before = out;
    append_codes_clipped(space, box.lo, box.hi, out);
    ASSERT_TRUE(std::equal(before.begin(), before.end(), out.begin()));
    const std::vector<Code> added(out.begin() + static_cast<std::ptrdiff_t>(before.size()), out.end());
    ref::CellSet expected(ref::cell_total(space), 0);
    for (uint64_t i = 0; i < expected.size(); ++i) {
      const Point p = ref::cell_point(space, i);
      bool in = true;
      for (int d = 0; d < space.dims(); ++d) {
        const ref::IntervalUnion u =
            ref::place_interval(box.lo[d], box.hi[d], space.size(d), space.periodic(d));
        in = in && u.covers(p[d], p[d]);
      }
      expected[i] = in ? 1 : 0;
    }
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    ASSERT_TRUE(ref::all_fit(added, space));
    ASSERT_TRUE(ref::same_cells(ref::cells_of(added, space), expected, space));
    if (!box.over_full) {
      ASSERT_TRUE(ref::disjoint_by_count(added, space));
    }
  }
}

TEST(AppendCodesClipped, WideAndMixedWidths) {
  int done = 0;
  for (int seed = 0; done < kCases; ++seed) {
    std::mt19937 rng(28000 + seed);
    static const std::array<int, 3> mixed{10, 10, 6};
    static const std::array<bool, 3> theta{false, false, true};
    const int dims = 1 + seed % 3;
    const Space space = seed % 2 ? ref::random_space(rng, dims, 16, 16, 0.4)
                                 : ref::make_space(std::span<const int>(mixed.data(), dims),
                                                   std::span<const bool>(theta.data(), dims));
    const SignedBox box = random_signed_box(rng, space);
    std::array<ref::IntervalUnion, kMaxDims> expected;
    bool empty = false;
    size_t estimate = 1;
    for (int d = 0; d < dims; ++d) {
      expected[d] = ref::place_interval(box.lo[d], box.hi[d], space.size(d), space.periodic(d));
      empty = empty || expected[d].parts.empty();
      estimate *= 2 * static_cast<size_t>(space.width(d)) * std::max<size_t>(1, expected[d].parts.size());
    }
    if (estimate > 3000 && !empty) {
      // Narrow the box to keep the O(n^2) disjointness check cheap.
      if (ref::coin(rng)) continue;
    }
    std::vector<Code> out;
    append_codes_clipped(space, box.lo, box.hi, out);
    if (out.size() > 500) continue;
    ++done;
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    ASSERT_TRUE(ref::all_fit(out, space));
    if (empty) {
      ASSERT_TRUE(out.empty());
    } else if (!box.over_full) {
      ASSERT_TRUE(ref::exact_product_cover(out, expected, dims));
    }
  }
}

}  // namespace
}  // namespace mvnplan::mvn
