// Edge detection (section 5.4, as section 6.2 uses it): per face, the cells of the set whose
// neighbour across that face is not in the set; the grid's outside is not in the set along
// non-periodic dimensions, periodic ones wrap.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "mvnplan/mvn/create.hpp"
#include "mvnplan/mvn/setops.hpp"
#include "mvnplan/mvn/tree.hpp"
#include "reference.hpp"

namespace mvnplan::mvn {
namespace {

using ref::kCases;

::testing::AssertionResult edges_match(std::span<const Code> set, const Space& space) {
  const EdgeSets edges = detect_edges(set, space);
  const auto expected = ref::edge_cells(ref::cells_of(set, space), space);
  const bool disjoint_input = ref::pairwise_disjoint(set);
  for (int f = 0; f < 2 * kMaxDims; ++f) {
    const auto face = static_cast<Face>(f);
    const std::vector<Code>& codes = edges[face];
    if (face_dim(face) >= space.dims()) {
      if (!codes.empty()) return ::testing::AssertionFailure() << face_name(face) << " should be empty";
      continue;
    }
    if (auto r = ref::all_fit(codes, space); !r) return r << " on " << face_name(face);
    if (auto r = ref::same_cells(ref::cells_of(codes, space), expected[f], space); !r) {
      return r << " on face " << face_name(face);
    }
    // Each face's codes are disjoint when the set's codes are.
    if (disjoint_input) {
      if (auto r = ref::disjoint_by_count(codes, space); !r) return r << " on face " << face_name(face);
    }
  }
  return ::testing::AssertionSuccess();
}

/// The codes of `set` that overlap no earlier kept one: a disjoint set.
std::vector<Code> thinned(const std::vector<Code>& set) {
  std::vector<Code> out;
  for (const Code& c : set) {
    bool clear = true;
    for (const Code& o : out) clear = clear && !ref::word_overlap(c, o);
    if (clear) out.push_back(c);
  }
  return out;
}

TEST(DetectEdges, MatchesEnumeration) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(40000 + seed);
    const int dims = 1 + seed % 3;
    const Space space = ref::random_space(rng, dims, 1, dims == 3 ? 4 : 5, 0.35);
    auto set = ref::random_set(rng, space, ref::uniform_int(rng, 0, 10));
    if (seed % 2) set = thinned(set);  // half the cases with disjoint codes
    ASSERT_TRUE(edges_match(set, space)) << "seed " << seed << " " << ref::describe(set);
  }
}

TEST(DetectEdges, ThetaAxisWraps) {
  // 3D spaces whose last axis is periodic (the robot's orientation), sets built from boxes.
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(41000 + seed);
    static const std::array<bool, 3> theta{false, false, true};
    const std::array<int, 3> widths{ref::uniform_int(rng, 1, 4), ref::uniform_int(rng, 1, 4),
                                    ref::uniform_int(rng, 1, 4)};
    const Space space = ref::make_space(widths, theta);
    std::vector<Code> set;
    for (int i = ref::uniform_int(rng, 1, 4); i-- > 0;) append_codes(space, ref::random_box(rng, space), set);
    if (seed % 2) set = thinned(set);
    ASSERT_TRUE(edges_match(set, space)) << "seed " << seed << " " << ref::describe(set);
  }
}

TEST(DetectEdges, LargerTwoDimensionalGrids) {
  for (int seed = 0; seed < 200; ++seed) {
    std::mt19937 rng(42000 + seed);
    const Space space = ref::random_space(rng, 2, 6, 7, 0.2);
    auto set = ref::random_set(rng, space, ref::uniform_int(rng, 1, 30));
    if (seed % 2) set = thinned(set);
    ASSERT_TRUE(edges_match(set, space)) << "seed " << seed;
  }
}

TEST(DetectEdges, WholeSpace) {
  const Space closed({3, 2});
  const Code whole = Code::whole(closed);
  const EdgeSets e = detect_edges(std::span<const Code>(&whole, 1), closed);
  // The outside of the grid is not in the set: each face's edge is the boundary layer.
  EXPECT_EQ(covered_cells(e[Face::West], closed), 4U);
  EXPECT_EQ(covered_cells(e[Face::East], closed), 4U);
  EXPECT_EQ(covered_cells(e[Face::South], closed), 8U);
  EXPECT_EQ(covered_cells(e[Face::North], closed), 8U);
  EXPECT_TRUE(e[Face::ThetaLow].empty());
  EXPECT_TRUE(e[Face::ThetaHigh].empty());

  const Space ring({3, 2, 3}, {false, false, true});
  const Code all = Code::whole(ring);
  const EdgeSets r = detect_edges(std::span<const Code>(&all, 1), ring);
  EXPECT_TRUE(r[Face::ThetaLow].empty());  // every theta neighbour wraps back into the set
  EXPECT_TRUE(r[Face::ThetaHigh].empty());
  EXPECT_EQ(covered_cells(r[Face::West], ring), 4U * 8U);

  const EdgeSets none = detect_edges(std::span<const Code>{}, ring);
  for (const auto& f : none.faces) EXPECT_TRUE(f.empty());
}

TEST(DetectEdges, FaceHelpers) {
  EXPECT_EQ(face_index(0, false), static_cast<int>(Face::West));
  EXPECT_EQ(face_index(0, true), static_cast<int>(Face::East));
  EXPECT_EQ(face_index(1, false), static_cast<int>(Face::South));
  EXPECT_EQ(face_index(1, true), static_cast<int>(Face::North));
  EXPECT_EQ(face_index(2, false), static_cast<int>(Face::ThetaLow));
  EXPECT_EQ(face_index(2, true), static_cast<int>(Face::ThetaHigh));
  for (int f = 0; f < 6; ++f) {
    EXPECT_EQ(face_index(face_dim(static_cast<Face>(f)), face_high(static_cast<Face>(f))), f);
    EXPECT_NE(std::string(face_name(static_cast<Face>(f))), "");
  }
}

// Section 5.4's example: the code (01XXX, 1110X) has the boundary codes (00111, 1110X),
// (10000, 1110X), (01XXX, 11011) and (01XXX, 11110): the one-cell strips just outside its
// west, east, south and north faces.
TEST(DetectEdges, PaperBoundaryCodes) {
  const Space space({5, 5});
  const Code code = Code::parse("(01XXX, 1110X)");
  const std::array<std::pair<Face, Code>, 4> boundaries{{
      {Face::West, Code::parse("(00111, 1110X)")},
      {Face::East, Code::parse("(10000, 1110X)")},
      {Face::South, Code::parse("(01XXX, 11011)")},
      {Face::North, Code::parse("(01XXX, 11110)")},
  }};
  const EdgeSets edges = detect_edges(std::span<const Code>(&code, 1), space);
  for (const auto& [face, boundary] : boundaries) {
    SCOPED_TRACE(face_name(face));
    // The edge cells on a face, pushed one cell across it, are exactly the boundary code.
    std::array<int64_t, kMaxDims> step{};
    step[face_dim(face)] = face_high(face) ? 1 : -1;
    std::vector<Code> outside;
    for (const Code& e : edges[face]) {
      const auto moved = translate(e, step, space);
      outside.insert(outside.end(), moved.begin(), moved.end());
    }
    EXPECT_TRUE(ref::same_cells(ref::cells_of(outside, space), ref::cells_of(boundary, space), space));
    // The strip touches the code but lies outside it.
    EXPECT_FALSE(intersects(boundary, code));
    EXPECT_EQ(complement(code, boundary), std::vector<Code>{boundary});
    EXPECT_EQ(enclosing(boundary, code).cardinality() > code.cardinality(), true);
  }

  // The tree finds the same four codes as the neighbours of (01XXX, 1110X), each on its face.
  MvnTree tree(space);
  for (uint32_t i = 0; i < boundaries.size(); ++i) tree.insert(boundaries[i].second, i);
  tree.insert(Code::parse("(00110, 1110X)"), 10);  // two cells west: not a neighbour
  tree.insert(Code::parse("(01XXX, 11111)"), 11);  // two cells north: not a neighbour
  const auto found = tree.neighbours(code);
  ASSERT_EQ(found.size(), 4U);
  for (const auto& n : found) {
    ASSERT_LT(n.value, 4U);
    EXPECT_EQ(n.face, boundaries[n.value].first);
    EXPECT_EQ(n.code, boundaries[n.value].second);
  }
}

}  // namespace
}  // namespace mvnplan::mvn
