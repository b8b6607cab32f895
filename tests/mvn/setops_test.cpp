// Complement (section 5.3), set difference, set intersection and covered cells, against cell
// enumeration; and the set laws (complement involution, De Morgan) as properties.
#include "mvnplan/mvn/setops.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "reference.hpp"

namespace mvnplan::mvn {
namespace {

using ref::kCases;

/// A code set whose codes are pairwise disjoint (a random set thinned by the reference).
std::vector<Code> random_disjoint_set(std::mt19937& rng, const Space& space, int n) {
  std::vector<Code> out;
  for (const Code& c : ref::random_set(rng, space, n)) {
    bool clear = true;
    for (const Code& o : out) clear = clear && !ref::word_overlap(c, o);
    if (clear) out.push_back(c);
  }
  return out;
}

Space small_space(std::mt19937& rng, int seed) {
  return ref::random_space(rng, 1 + seed % 3, 1, seed % 3 == 2 ? 4 : 5, 0.3);
}

// --- complement ---------------------------------------------------------------------------------

TEST(Complement, MatchesEnumeration) {
  int disjoint_pairs = 0, swallowed = 0;
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(30000 + seed);
    const Space space = small_space(rng, seed);
    const Code outer = ref::random_code(rng, space);
    const Code removed = ref::related_code(rng, outer);
    const std::vector<Code> rest = complement(removed, outer);
    SCOPED_TRACE(testing::Message() << "seed " << seed << " " << removed.to_string() << " in "
                                    << outer.to_string());
    ASSERT_TRUE(ref::all_fit(rest, space));
    ASSERT_TRUE(ref::same_cells(ref::cells_of(rest, space),
                                ref::set_minus(ref::cells_of(outer, space), ref::cells_of(removed, space)),
                                space));
    ASSERT_TRUE(ref::pairwise_disjoint(rest));
    if (!ref::word_overlap(removed, outer)) {
      ASSERT_EQ(rest, std::vector<Code>{outer});
      ++disjoint_pairs;
    }
    if (ref::word_inside(outer, removed)) {
      ASSERT_TRUE(rest.empty());
      ++swallowed;
    }
  }
  EXPECT_GT(disjoint_pairs, 0);
  EXPECT_GT(swallowed, 0);
}

TEST(Complement, WideAndMixedWidths) {
  int done = 0;
  for (int seed = 0; done < kCases; ++seed) {
    std::mt19937 rng(31000 + seed);
    static const std::array<int, 3> mixed{10, 10, 6};
    const Space space = seed % 2 ? ref::random_space(rng, 1 + seed % 3, 16, 16)
                                 : ref::make_space(std::span<const int>(mixed.data(), 1 + seed % 3));
    const Code outer = ref::random_code(rng, space);
    const Code removed = ref::related_code(rng, outer);
    const std::vector<Code> rest = complement(removed, outer);
    if (rest.size() > 400) continue;  // keeps the O(n^2) check cheap
    ++done;
    SCOPED_TRACE(testing::Message() << "seed " << seed << " " << removed.to_string() << " in "
                                    << outer.to_string());
    uint64_t sum = 0;
    for (const Code& c : rest) {
      ASSERT_TRUE(ref::word_inside(c, outer)) << c.to_string();
      ASSERT_FALSE(ref::word_overlap(c, removed)) << c.to_string();
      sum += ref::word_card(c);
    }
    ASSERT_TRUE(ref::pairwise_disjoint(rest));
    uint64_t common = ref::word_overlap(outer, removed) ? 1 : 0;
    for (int d = 0; d < space.dims() && common; ++d) {
      common *= uint64_t{std::min(ref::word_hi(outer, d), ref::word_hi(removed, d))} -
                std::max(ref::word_lo(outer, d), ref::word_lo(removed, d)) + 1;
    }
    ASSERT_EQ(sum, ref::word_card(outer) - common);
  }
}

TEST(Complement, InvolutionLaw) {
  // complement(c1, c2) and c1 ∩ c2 are disjoint and together make c2.
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(32000 + seed);
    const Space space = small_space(rng, seed);
    const Code c2 = ref::random_code(rng, space);
    const Code c1 = ref::coin(rng) ? ref::related_code(rng, c2) : ref::random_code(rng, space);
    const std::vector<Code> rest = complement(c1, c2);
    const std::optional<Code> common = intersection(c1, c2);
    std::vector<Code> both = rest;
    if (common) both.push_back(*common);
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    ASSERT_TRUE(ref::same_cells(ref::cells_of(both, space), ref::cells_of(c2, space), space));
    ASSERT_TRUE(ref::pairwise_disjoint(both));
    // And the complement of the complement: c2 minus the rest is the intersection.
    const std::vector<Code> back = difference(std::span<const Code>(&c2, 1), rest, space);
    ASSERT_TRUE(ref::same_cells(
        ref::cells_of(back, space),
        common ? ref::cells_of(*common, space) : ref::CellSet(ref::cell_total(space), 0), space));
  }
}

TEST(Complement, ShapeMismatchThrows) {
  EXPECT_THROW((void)complement(Code::parse("10XX"), Code::parse("10XXX")), MvnError);
  EXPECT_THROW((void)complement(Code::parse("10XXX,1"), Code::parse("10XXX")), MvnError);
}

// --- difference / intersect_sets / covered_cells ------------------------------------------------

TEST(Difference, MatchesEnumeration) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(33000 + seed);
    const Space space = small_space(rng, seed);
    const auto a = ref::random_set(rng, space, ref::uniform_int(rng, 0, 8));
    const auto b = ref::random_set(rng, space, ref::uniform_int(rng, 0, 8));
    const std::vector<Code> diff = difference(a, b, space);
    SCOPED_TRACE(testing::Message() << "seed " << seed << " A " << ref::describe(a) << " B "
                                    << ref::describe(b));
    ASSERT_TRUE(ref::all_fit(diff, space));
    ASSERT_TRUE(ref::same_cells(ref::cells_of(diff, space),
                                ref::set_minus(ref::cells_of(a, space), ref::cells_of(b, space)), space));
    ASSERT_TRUE(ref::disjoint_by_count(diff, space));
  }
}

TEST(IntersectSets, MatchesEnumeration) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(34000 + seed);
    const Space space = small_space(rng, seed);
    const auto a = ref::random_set(rng, space, ref::uniform_int(rng, 0, 8));
    const auto b = ref::random_set(rng, space, ref::uniform_int(rng, 0, 8));
    const std::vector<Code> both = intersect_sets(a, b, space);
    SCOPED_TRACE(testing::Message() << "seed " << seed << " A " << ref::describe(a) << " B "
                                    << ref::describe(b));
    ASSERT_TRUE(ref::all_fit(both, space));
    ASSERT_TRUE(ref::same_cells(ref::cells_of(both, space),
                                ref::set_and(ref::cells_of(a, space), ref::cells_of(b, space)), space));
    // Commutative as a set.
    ASSERT_TRUE(ref::same_cells(ref::cells_of(intersect_sets(b, a, space), space), ref::cells_of(both, space),
                                space));
  }
}

TEST(IntersectSets, DisjointInputsGiveDisjointOutput) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(35000 + seed);
    const Space space = small_space(rng, seed);
    const auto a = random_disjoint_set(rng, space, ref::uniform_int(rng, 0, 10));
    const auto b = random_disjoint_set(rng, space, ref::uniform_int(rng, 0, 10));
    const std::vector<Code> both = intersect_sets(a, b, space);
    SCOPED_TRACE(testing::Message() << "seed " << seed << " A " << ref::describe(a) << " B "
                                    << ref::describe(b));
    ASSERT_TRUE(ref::same_cells(ref::cells_of(both, space),
                                ref::set_and(ref::cells_of(a, space), ref::cells_of(b, space)), space));
    ASSERT_TRUE(ref::pairwise_disjoint(both));
  }
}

TEST(CoveredCells, MatchesEnumeration) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(36000 + seed);
    const Space space = small_space(rng, seed);
    const auto set = ref::random_set(rng, space, ref::uniform_int(rng, 0, 10));
    ASSERT_EQ(covered_cells(set, space), ref::count(ref::cells_of(set, space))) << "seed " << seed;
  }
  const Space wide({16, 16, 16});
  const Code whole = Code::whole(wide);
  const std::vector<Code> twice{whole, whole};
  EXPECT_EQ(covered_cells(twice, wide), uint64_t{1} << 48);
  EXPECT_EQ(covered_cells(std::span<const Code>{}, wide), 0U);
}

TEST(SetOps, EmptyOperands) {
  const Space space({4, 4});
  const std::vector<Code> none;
  const std::vector<Code> some{Code::parse("01XX,1XXX"), Code::parse("1111,0000")};
  EXPECT_TRUE(difference(none, some, space).empty());
  EXPECT_TRUE(intersect_sets(some, none, space).empty());
  EXPECT_TRUE(intersect_sets(none, some, space).empty());
  const auto same = difference(some, none, space);
  EXPECT_TRUE(ref::same_cells(ref::cells_of(same, space), ref::cells_of(some, space), space));
  EXPECT_TRUE(difference(some, some, space).empty());
}

// --- laws ---------------------------------------------------------------------------------------

TEST(SetLaws, DeMorgan) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(37000 + seed);
    const Space space = small_space(rng, seed);
    const auto a = ref::random_set(rng, space, ref::uniform_int(rng, 1, 8));
    const auto b = ref::random_set(rng, space, ref::uniform_int(rng, 0, 6));
    const auto c = ref::random_set(rng, space, ref::uniform_int(rng, 0, 6));
    std::vector<Code> b_or_c = b;
    b_or_c.insert(b_or_c.end(), c.begin(), c.end());
    const std::vector<Code> a_minus_b = difference(a, b, space), a_minus_c = difference(a, c, space);
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    // A \ (B ∪ C) == (A \ B) ∩ (A \ C)
    const std::vector<Code> left = difference(a, b_or_c, space);
    const std::vector<Code> right = intersect_sets(a_minus_b, a_minus_c, space);
    ASSERT_TRUE(ref::same_cells(ref::cells_of(left, space), ref::cells_of(right, space), space));
    ASSERT_TRUE(ref::pairwise_disjoint(right));  // both operands are disjoint code sets
    // A \ (B ∩ C) == (A \ B) ∪ (A \ C)
    const std::vector<Code> left2 = difference(a, intersect_sets(b, c, space), space);
    std::vector<Code> right2 = a_minus_b;
    right2.insert(right2.end(), a_minus_c.begin(), a_minus_c.end());
    ASSERT_TRUE(ref::same_cells(ref::cells_of(left2, space), ref::cells_of(right2, space), space));
    // And against the brute-force sets.
    const ref::CellSet ca = ref::cells_of(a, space), cb = ref::cells_of(b, space),
                       cc = ref::cells_of(c, space);
    ASSERT_TRUE(ref::same_cells(ref::cells_of(left, space), ref::set_minus(ca, ref::set_or(cb, cc)), space));
    ASSERT_TRUE(
        ref::same_cells(ref::cells_of(left2, space), ref::set_minus(ca, ref::set_and(cb, cc)), space));
  }
}

TEST(SetLaws, DifferenceAndIntersectionPartitionA) {
  // (A \ B) and (A ∩ B) are disjoint and cover A.
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(38000 + seed);
    const Space space = small_space(rng, seed);
    const auto a = ref::random_set(rng, space, ref::uniform_int(rng, 0, 8));
    const auto b = ref::random_set(rng, space, ref::uniform_int(rng, 0, 8));
    const auto minus = difference(a, b, space);
    const auto both = intersect_sets(a, b, space);
    const ref::CellSet cm = ref::cells_of(minus, space), cb = ref::cells_of(both, space);
    ASSERT_EQ(ref::count(ref::set_and(cm, cb)), 0U) << "seed " << seed;
    ASSERT_TRUE(ref::same_cells(ref::set_or(cm, cb), ref::cells_of(a, space), space)) << "seed " << seed;
  }
}

}  // namespace
}  // namespace mvnplan::mvn
