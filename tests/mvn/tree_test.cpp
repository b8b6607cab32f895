// MvnTree (section 4.3, Fig. 3) against a linear scan of a std::vector of entries.
#include "mvnplan/mvn/tree.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include "reference.hpp"

namespace mvnplan::mvn {
namespace {

using ref::kCases;
using Entry = MvnTree::Entry;

using EntryKey = std::tuple<ref::CodeKey, MvnTree::Value>;
std::vector<EntryKey> keys(const std::vector<Entry>& entries) {
  std::vector<EntryKey> k;
  for (const Entry& e : entries) k.emplace_back(ref::key(e.code), e.value);
  std::sort(k.begin(), k.end());
  return k;
}

using NeighbourKey = std::tuple<int, ref::CodeKey, MvnTree::Value>;
std::vector<NeighbourKey> keys(const std::vector<MvnTree::Neighbour>& found) {
  std::vector<NeighbourKey> k;
  for (const auto& n : found) k.emplace_back(static_cast<int>(n.face), ref::key(n.code), n.value);
  std::sort(k.begin(), k.end());
  return k;
}

/// The linear-scan reference.
struct Scan {
  Space space;
  std::vector<Entry> entries;

  template <class Pred>
  [[nodiscard]] std::vector<Entry> where(Pred&& pred) const {
    std::vector<Entry> out;
    for (const Entry& e : entries) {
      if (pred(e)) out.push_back(e);
    }
    return out;
  }
  [[nodiscard]] std::vector<Entry> intersecting(const Code& q) const {
    return where([&](const Entry& e) { return ref::word_overlap(e.code, q); });
  }
  [[nodiscard]] std::vector<Entry> locate(const Point& p) const {
    return where([&](const Entry& e) { return ref::word_contains(e.code, p); });
  }
  [[nodiscard]] std::vector<Entry> stored_inside(const Code& q) const {
    return where([&](const Entry& e) { return ref::word_inside(e.code, q) && !(e.code == q); });
  }
  [[nodiscard]] std::vector<MvnTree::Value> values_at(const Code& q) const {
    std::vector<MvnTree::Value> v;
    for (const Entry& e : entries) {
      if (e.code == q) v.push_back(e.value);
    }
    std::sort(v.begin(), v.end());
    return v;
  }
  /// Entries meeting the one-cell strip just outside each face of q. A code that spans a
  /// dimension has no face along it (along a periodic one the strip would wrap back onto the
  /// code itself).
  [[nodiscard]] std::vector<MvnTree::Neighbour> neighbours(const Code& q) const {
    std::vector<MvnTree::Neighbour> out;
    for (int d = 0; d < space.dims(); ++d) {
      if (ref::word_lo(q, d) == 0 && ref::word_hi(q, d) == space.size(d) - 1) continue;
      for (int high = 0; high < 2; ++high) {
        int64_t v = high ? int64_t{ref::word_hi(q, d)} + 1 : int64_t{ref::word_lo(q, d)} - 1;
        const int64_t size = space.size(d);
        if (v < 0 || v >= size) {
          if (!space.periodic(d)) continue;
          v = (v + size) % size;
        }
        for (const Entry& e : entries) {
          bool meets = true;
          for (int k = 0; k < space.dims(); ++k) {
            const int64_t lo = k == d ? v : ref::word_lo(q, k), hi = k == d ? v : ref::word_hi(q, k);
            meets = meets && ref::word_lo(e.code, k) <= hi && lo <= ref::word_hi(e.code, k);
          }
          if (meets) out.push_back({static_cast<Face>(face_index(d, high != 0)), e.code, e.value});
        }
      }
    }
    return out;
  }
  bool remove(const Code& c, MvnTree::Value v) {
    const auto it = std::find(entries.begin(), entries.end(), Entry{c, v});
    if (it == entries.end()) return false;
    entries.erase(it);
    return true;
  }
};

/// Trie-node bounds for a set of codes. Each dimension's trie has a node for every distinct
/// prefix of its fixed digits (including the empty one, its root), under each distinct code of
/// the earlier dimensions. `separate` counts the root of dimension i + 1's trie as its own
/// node; `merged` lets the last node of dimension i be that root.
struct NodeBounds {
  size_t merged = 0, separate = 0;
};
NodeBounds node_bounds(const std::vector<Entry>& entries) {
  using Key = std::tuple<int, std::array<uint32_t, kMaxDims>, std::array<int, kMaxDims>, uint32_t, int>;
  std::set<Key> nodes, roots;
  for (const Entry& e : entries) {
    std::array<uint32_t, kMaxDims> lo{};
    std::array<int, kMaxDims> fixed{};
    for (int d = 0; d < e.code.dims(); ++d) {
      const int w = e.code.width(d);
      int u = 0;
      while (u < w && ((uint32_t{e.code.validation(d)} >> u) & 1U) == 0) ++u;
      for (int len = 0; len <= w - u; ++len) {
        const Key k{d, lo, fixed, ref::word_lo(e.code, d) >> (w - len), len};
        nodes.insert(k);
        if (d > 0 && len == 0) roots.insert(k);
      }
      lo[d] = ref::word_lo(e.code, d);
      fixed[d] = w - u;
    }
  }
  return {nodes.size() - roots.size(), nodes.size()};
}

// --- Fig. 3 -------------------------------------------------------------------------------------

TEST(MvnTreeFig3, PaperQueries) {
  const Space space({5, 5});
  MvnTree tree(space);
  const Code t1 = Code::parse("(10XXX, 01XXX)");
  const Code t2 = Code::parse("(101XX, 110XX)");
  const Code t3 = Code::parse("(10XXX, 001XX)");
  tree.insert(t1, 1);
  tree.insert(t2, 2);
  tree.insert(t3, 3);
  EXPECT_EQ(tree.size(), 3U);

  // Section 5.2: (10010, 0110X) meets T1 only.
  const auto q1 = tree.intersecting(Code::parse("(10010, 0110X)"));
  ASSERT_EQ(q1.size(), 1U);
  EXPECT_EQ(q1[0], (Entry{t1, 1}));
  // The second query (10XXX, 0XXXX) is x in 16..23, y in 0..15: it meets T1 (y 8..15) and
  // T3 (y 4..7), not T2 (y 24..27). The extracted text's "(01XXX, ...)" codes are garbled.
  EXPECT_EQ(keys(tree.intersecting(Code::parse("(10XXX, 0XXXX)"))), keys({{t1, 1}, {t3, 3}}));
  EXPECT_TRUE(tree.any_intersecting(Code::parse("(10XXX, 0XXXX)")));
  EXPECT_FALSE(tree.any_intersecting(Code::parse("(0XXXX, XXXXX)")));

  // Against brute force on every code of a few shapes.
  Scan scan{space, {{t1, 1}, {t2, 2}, {t3, 3}}};
  std::mt19937 rng(70000);
  for (int i = 0; i < kCases; ++i) {
    const Code q = ref::coin(rng) ? ref::random_code(rng, space) : ref::related_code(rng, i % 2 ? t2 : t3);
    ASSERT_EQ(keys(tree.intersecting(q)), keys(scan.intersecting(q))) << q.to_string();
  }

  // Dimension 0 holds 1, 10, 101 below its root; dimension 1 holds 0, 01, 00, 001 under 10XXX
  // and 1, 11, 110 under 101XX: 13 nodes when each dimension-1 trie has its own root node,
  // 11 when the last x node serves as that root.
  const NodeBounds bounds = node_bounds(tree.entries());
  EXPECT_EQ(bounds.separate, 13U);
  EXPECT_EQ(bounds.merged, 11U);
  EXPECT_GE(tree.node_count(), bounds.merged);
  EXPECT_LE(tree.node_count(), bounds.separate);
}

// --- randomised, against the linear scan --------------------------------------------------------

Space tree_space(std::mt19937& rng, int seed) {
  static const std::array<int, 3> mixed{10, 10, 6};
  static const std::array<bool, 3> theta{false, false, true};
  const int dims = 1 + seed % 3;
  switch (seed % 4) {
    case 0:
    case 1:
      return ref::random_space(rng, dims, 1, 5, 0.3);
    case 2:
      return ref::random_space(rng, dims, 16, 16, 0.3);
    default:
      return ref::make_space(std::span<const int>(mixed.data(), dims),
                             std::span<const bool>(theta.data(), dims));
  }
}

Code query_code(std::mt19937& rng, const Space& space, const Scan& scan) {
  if (!scan.entries.empty() && ref::coin(rng, 0.6)) {
    const Entry& e = scan.entries[static_cast<size_t>(
        ref::uniform_int(rng, 0, static_cast<int>(scan.entries.size()) - 1))];
    return ref::coin(rng, 0.3) ? e.code : ref::related_code(rng, e.code);
  }
  return ref::random_code(rng, space, ref::coin(rng));
}

Point random_point(std::mt19937& rng, const Space& space, const Scan& scan) {
  Point p{};
  if (!scan.entries.empty() && ref::coin(rng, 0.5)) {
    const Code& c =
        scan.entries[static_cast<size_t>(ref::uniform_int(rng, 0, static_cast<int>(scan.entries.size()) - 1))]
            .code;
    for (int d = 0; d < space.dims(); ++d)
      p[d] = ref::uniform_u32(rng, ref::word_lo(c, d), ref::word_hi(c, d));
    return p;
  }
  for (int d = 0; d < space.dims(); ++d) p[d] = ref::uniform_u32(rng, 0, space.size(d) - 1);
  return p;
}

::testing::AssertionResult agrees(const MvnTree& tree, const Scan& scan, std::mt19937& rng) {
  if (tree.size() != scan.entries.size()) {
    return ::testing::AssertionFailure() << "size " << tree.size() << " vs " << scan.entries.size();
  }
  if (tree.empty() != scan.entries.empty()) return ::testing::AssertionFailure() << "empty()";
  const std::vector<Entry> all = tree.entries();
  if (keys(all) != keys(scan.entries)) return ::testing::AssertionFailure() << "entries() differ";
  for (size_t i = 0; i + 1 < all.size(); ++i) {
    if (trie_less(all[i + 1].code, all[i].code)) {
      return ::testing::AssertionFailure() << "entries() not in trie order at " << i;
    }
  }
  std::vector<Entry> visited;
  tree.for_each([&](const Code& c, MvnTree::Value v) { visited.push_back({c, v}); });
  if (visited != all) return ::testing::AssertionFailure() << "for_each() differs from entries()";

  for (int i = 0; i < 12; ++i) {
    const Code q = query_code(rng, scan.space, scan);
    const auto expected = keys(scan.intersecting(q));
    if (keys(tree.intersecting(q)) != expected) {
      return ::testing::AssertionFailure() << "intersecting(" << q.to_string() << ")";
    }
    std::vector<Entry> visits;
    tree.for_each_intersecting(q, [&](const Code& c, MvnTree::Value v) { visits.push_back({c, v}); });
    if (keys(visits) != expected)
      return ::testing::AssertionFailure() << "for_each_intersecting(" << q.to_string() << ")";
    if (tree.any_intersecting(q) != !expected.empty()) {
      return ::testing::AssertionFailure() << "any_intersecting(" << q.to_string() << ")";
    }
    const std::optional<Entry> first = tree.first_intersecting(q);
    if (first.has_value() != !expected.empty() ||
        (first && !std::binary_search(expected.begin(), expected.end(),
                                      EntryKey{ref::key(first->code), first->value}))) {
      return ::testing::AssertionFailure() << "first_intersecting(" << q.to_string() << ")";
    }
    if (keys(tree.neighbours(q)) != keys(scan.neighbours(q))) {
      return ::testing::AssertionFailure()
             << "neighbours(" << q.to_string() << "): " << tree.neighbours(q).size() << " vs "
             << scan.neighbours(q).size();
    }
    if (keys(tree.stored_inside(q)) != keys(scan.stored_inside(q))) {
      return ::testing::AssertionFailure() << "stored_inside(" << q.to_string() << ")";
    }
    auto values = tree.values_at(q);
    std::sort(values.begin(), values.end());
    if (values != scan.values_at(q))
      return ::testing::AssertionFailure() << "values_at(" << q.to_string() << ")";
    const Point p = random_point(rng, scan.space, scan);
    if (keys(tree.locate(p)) != keys(scan.locate(p))) {
      return ::testing::AssertionFailure() << "locate(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
    }
  }

  // The trie's shape depends only on what is stored.
  MvnTree fresh(scan.space);
  for (const Entry& e : scan.entries) fresh.insert(e.code, e.value);
  if (tree.node_count() != fresh.node_count()) {
    return ::testing::AssertionFailure()
           << "node_count " << tree.node_count() << " but a fresh tree of the same entries has "
           << fresh.node_count();
  }
  const NodeBounds bounds = node_bounds(scan.entries);
  // An empty tree may keep its root node.
  if (tree.node_count() < bounds.merged || tree.node_count() > std::max<size_t>(bounds.separate, 1)) {
    return ::testing::AssertionFailure() << "node_count " << tree.node_count() << " outside ["
                                         << bounds.merged << ", " << bounds.separate << "]";
  }
  return ::testing::AssertionSuccess();
}

TEST(MvnTree, AgreesWithLinearScan) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(71000 + seed);
    const Space space = tree_space(rng, seed);
    MvnTree tree(space);
    Scan scan{space, {}};
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    const int rounds = ref::uniform_int(rng, 1, 4);
    for (int round = 0; round < rounds; ++round) {
      // Inserts: random codes, related ones, repeated codes with other values, exact repeats.
      const int inserts = ref::uniform_int(rng, 0, 60);
      for (int i = 0; i < inserts; ++i) {
        Entry e{query_code(rng, space, scan), static_cast<MvnTree::Value>(ref::uniform_int(rng, 0, 3))};
        tree.insert(e.code, e.value);
        scan.entries.push_back(e);
      }
      ASSERT_TRUE(agrees(tree, scan, rng)) << "after inserts, round " << round;
      // Removals: present and absent pairs.
      const int removals = ref::uniform_int(rng, 0, static_cast<int>(scan.entries.size()));
      for (int i = 0; i < removals; ++i) {
        Entry e;
        if (!scan.entries.empty() && ref::coin(rng, 0.8)) {
          e = scan.entries[static_cast<size_t>(
              ref::uniform_int(rng, 0, static_cast<int>(scan.entries.size()) - 1))];
          if (ref::coin(rng, 0.1)) e.value += 7;  // same code, absent value
        } else {
          e = {query_code(rng, space, scan), static_cast<MvnTree::Value>(ref::uniform_int(rng, 0, 3))};
        }
        const bool expected = scan.remove(e.code, e.value);
        ASSERT_EQ(tree.remove(e.code, e.value), expected) << e.code.to_string() << " " << e.value;
      }
      ASSERT_TRUE(agrees(tree, scan, rng)) << "after removals, round " << round;
    }
    // Removing everything leaves a tree like a fresh one.
    for (const Entry& e : std::vector<Entry>(scan.entries)) ASSERT_TRUE(tree.remove(e.code, e.value));
    ASSERT_TRUE(tree.empty());
    ASSERT_EQ(tree.node_count(), MvnTree(space).node_count());
    ASSERT_TRUE(tree.entries().empty());
  }
}

TEST(MvnTree, InsertAllEqualsOneByOne) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(72000 + seed);
    const Space space = tree_space(rng, seed);
    std::vector<Code> codes = ref::random_set(rng, space, ref::uniform_int(rng, 0, 80));
    if (!codes.empty() && ref::coin(rng)) codes.push_back(codes.front());  // a repeated code
    const bool sorted = ref::coin(rng);
    if (sorted) {
      std::vector<Code> copy = codes;
      sort_in_trie_order(codes);
      // A permutation, in trie order.
      ASSERT_EQ(keys([&] {
                  std::vector<Entry> e;
                  for (const Code& c : copy) e.push_back({c, 0});
                  return e;
                }()),
                keys([&] {
                  std::vector<Entry> e;
                  for (const Code& c : codes) e.push_back({c, 0});
                  return e;
                }()));
      for (size_t i = 0; i + 1 < codes.size(); ++i) ASSERT_FALSE(trie_less(codes[i + 1], codes[i]));
    }
    const auto first = static_cast<MvnTree::Value>(ref::uniform_int(rng, 0, 1000));
    MvnTree bulk(space), single(space);
    // Bulk insertion may follow earlier single insertions.
    const Code before = ref::random_code(rng, space);
    bulk.insert(before, 99999);
    single.insert(before, 99999);
    bulk.insert_all(codes, first);
    Scan scan{space, {{before, 99999}}};
    for (size_t i = 0; i < codes.size(); ++i) {
      single.insert(codes[i], first + static_cast<MvnTree::Value>(i));
      scan.entries.push_back({codes[i], first + static_cast<MvnTree::Value>(i)});
    }
    SCOPED_TRACE(testing::Message() << "seed " << seed << (sorted ? " sorted" : " unsorted"));
    ASSERT_EQ(bulk.size(), single.size());
    ASSERT_EQ(bulk.node_count(), single.node_count());
    ASSERT_EQ(keys(bulk.entries()), keys(single.entries()));
    ASSERT_TRUE(agrees(bulk, scan, rng));
  }
}

TEST(MvnTree, NeighboursWrapAroundThetaAxis) {
  const Space space({3, 3, 3}, {false, false, true});
  MvnTree tree(space);
  const Code low = Code::parse("(0XX, 0XX, 000)");     // theta sector 0
  const Code high = Code::parse("(0XX, 0XX, 111)");    // theta sector 7: next to 0 across the seam
  const Code middle = Code::parse("(0XX, 0XX, 01X)");  // sectors 2-3
  const Code west = Code::parse("(0XX, 0XX, XXX)");    // x 0..3: at the grid's west edge
  tree.insert(high, 1);
  tree.insert(middle, 2);
  tree.insert(Code::parse("(1XX, 0XX, 000)"), 3);  // east of `low`
  const auto found = keys(tree.neighbours(low));
  const Scan scan{space, tree.entries()};
  EXPECT_EQ(found, keys(scan.neighbours(low)));
  ASSERT_EQ(found.size(), 2U);
  EXPECT_EQ(std::get<0>(found[0]), static_cast<int>(Face::East));
  EXPECT_EQ(std::get<0>(found[1]), static_cast<int>(Face::ThetaLow));
  EXPECT_EQ(std::get<2>(found[1]), 1U);
  // Nothing lies west of the grid.
  for (const auto& n : tree.neighbours(west)) EXPECT_NE(n.face, Face::West);
}

TEST(MvnTree, ClearAndShapeChecks) {
  const Space space({4, 4});
  MvnTree tree(space);
  EXPECT_TRUE(tree.empty());
  EXPECT_LE(tree.node_count(), 1U);  // at most the root
  tree.reserve(100);
  EXPECT_TRUE(tree.empty());
  EXPECT_FALSE(tree.first_intersecting(Code::whole(space)).has_value());
  EXPECT_FALSE(tree.remove(Code::parse("01XX,1XXX"), 0));
  tree.insert(Code::parse("01XX,1XXX"), 4);
  tree.insert(Code::parse("01XX,1XXX"), 5);
  tree.insert(Code::parse("0101,1000"), 6);
  EXPECT_EQ(tree.size(), 3U);
  auto values = tree.values_at(Code::parse("01XX,1XXX"));
  std::sort(values.begin(), values.end());
  EXPECT_EQ(values, (std::vector<MvnTree::Value>{4, 5}));
  EXPECT_EQ(keys(tree.stored_inside(Code::parse("01XX,1XXX"))), keys({{Code::parse("0101,1000"), 6}}));
  EXPECT_EQ(tree.locate(Point{5, 8, 0}).size(), 3U);
  EXPECT_GT(tree.node_count(), 0U);
  tree.clear();
  EXPECT_TRUE(tree.empty());
  EXPECT_EQ(tree.size(), 0U);
  EXPECT_EQ(tree.node_count(), MvnTree(space).node_count());
  EXPECT_TRUE(tree.intersecting(Code::whole(space)).empty());
  EXPECT_THROW(tree.insert(Code::parse("01XX"), 1), MvnError);
  EXPECT_THROW(tree.insert(Code::parse("01XX,1XXXX"), 1), MvnError);
  EXPECT_THROW((void)tree.intersecting(Code::parse("01XX,1XX")), MvnError);
  EXPECT_THROW((void)tree.any_intersecting(Code::parse("01XX,1XX,1")), MvnError);
  EXPECT_THROW((void)tree.first_intersecting(Code::parse("01XX")), MvnError);
  EXPECT_THROW((void)tree.neighbours(Code::parse("01XXX,1XXX")), MvnError);
}

}  // namespace
}  // namespace mvnplan::mvn
