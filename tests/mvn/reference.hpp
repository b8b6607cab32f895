// Brute-force references for the MVN differential tests (STYLE.md habit 3): explicit cell
// enumeration on small grids, interval arithmetic on large ones, and random generators with
// fixed seeds. Nothing here calls the operation under test; a reference only reads a code's
// raw CODE / VALIDATION words (whose meaning code_test.cpp checks against generated codes).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <random>
#include <span>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "mvnplan/mvn/bitmap.hpp"
#include "mvnplan/mvn/code.hpp"
#include "mvnplan/mvn/setops.hpp"

namespace mvnplan::mvn::ref {

/// Cases per randomised operation (each with its own std::mt19937 seed).
inline constexpr int kCases = 1200;

// ---------------------------------------------------------------------------------------------
// Spaces and cells.

inline Space make_space(std::span<const int> widths, std::span<const bool> periodic = {}) {
  std::array<bool, kMaxDims> per{};
  for (size_t d = 0; d < periodic.size() && d < per.size(); ++d) per[d] = periodic[d];
  return Space(widths, std::span<const bool>(per.data(), widths.size()));
}

inline uint32_t mask(int width) { return (uint32_t{1} << width) - 1; }

/// Cells of the space, index = x + y * sx + theta * sx * sy (the Bitmap layout).
inline uint64_t cell_index(const Space& s, const Point& p) {
  uint64_t index = 0;
  uint64_t stride = 1;
  for (int d = 0; d < s.dims(); ++d) {
    index += p[d] * stride;
    stride <<= s.width(d);
  }
  return index;
}

inline Point cell_point(const Space& s, uint64_t index) {
  Point p{};
  for (int d = 0; d < s.dims(); ++d) {
    p[d] = static_cast<uint32_t>(index & mask(s.width(d)));
    index >>= s.width(d);
  }
  return p;
}

inline uint64_t cell_total(const Space& s) {
  uint64_t n = 1;
  for (int d = 0; d < s.dims(); ++d) n <<= s.width(d);
  return n;
}

/// Closed interval [lo, hi] of a code along d, read from the raw words only.
inline uint32_t word_lo(const Code& c, int d) { return uint32_t{c.code(d)} & uint32_t{c.validation(d)}; }
inline uint32_t word_hi(const Code& c, int d) {
  return (uint32_t{c.code(d)} | ~uint32_t{c.validation(d)}) & mask(c.width(d));
}
inline uint64_t word_card(const Code& c) {
  uint64_t n = 1;
  for (int d = 0; d < c.dims(); ++d) n *= uint64_t{word_hi(c, d)} - word_lo(c, d) + 1;
  return n;
}
inline bool word_contains(const Code& c, const Point& p) {
  for (int d = 0; d < c.dims(); ++d) {
    if (p[d] < word_lo(c, d) || p[d] > word_hi(c, d)) return false;
  }
  return true;
}
/// Box overlap of the two codes' intervals (no use of the dyadic structure).
inline bool word_overlap(const Code& a, const Code& b) {
  for (int d = 0; d < a.dims(); ++d) {
    if (word_hi(a, d) < word_lo(b, d) || word_hi(b, d) < word_lo(a, d)) return false;
  }
  return true;
}
/// Interval containment in every dimension.
inline bool word_inside(const Code& inner, const Code& outer) {
  for (int d = 0; d < inner.dims(); ++d) {
    if (word_lo(inner, d) < word_lo(outer, d) || word_hi(inner, d) > word_hi(outer, d)) return false;
  }
  return true;
}

/// One byte per cell of the space: the brute-force set.
using CellSet = std::vector<uint8_t>;

template <class F>
void for_each_cell_of(const Code& c, F&& f) {
  Point p{};
  const int dims = c.dims();
  const uint32_t z0 = dims > 2 ? word_lo(c, 2) : 0, z1 = dims > 2 ? word_hi(c, 2) : 0;
  const uint32_t y0 = dims > 1 ? word_lo(c, 1) : 0, y1 = dims > 1 ? word_hi(c, 1) : 0;
  for (uint32_t z = z0; z <= z1; ++z) {
    for (uint32_t y = y0; y <= y1; ++y) {
      for (uint32_t x = word_lo(c, 0); x <= word_hi(c, 0); ++x) {
        p[0] = x;
        p[1] = y;
        p[2] = z;
        f(p);
      }
    }
  }
}

inline CellSet cells_of(std::span<const Code> set, const Space& s) {
  CellSet cells(cell_total(s), 0);
  for (const Code& c : set) for_each_cell_of(c, [&](const Point& p) { cells[cell_index(s, p)] = 1; });
  return cells;
}
inline CellSet cells_of(const Code& c, const Space& s) { return cells_of(std::span<const Code>(&c, 1), s); }

inline uint64_t count(const CellSet& cells) {
  return static_cast<uint64_t>(std::count(cells.begin(), cells.end(), uint8_t{1}));
}
inline CellSet set_and(const CellSet& a, const CellSet& b) {
  CellSet r(a.size());
  for (size_t i = 0; i < a.size(); ++i) r[i] = static_cast<uint8_t>(a[i] & b[i]);
  return r;
}
inline CellSet set_or(const CellSet& a, const CellSet& b) {
  CellSet r(a.size());
  for (size_t i = 0; i < a.size(); ++i) r[i] = static_cast<uint8_t>(a[i] | b[i]);
  return r;
}
inline CellSet set_minus(const CellSet& a, const CellSet& b) {
  CellSet r(a.size());
  for (size_t i = 0; i < a.size(); ++i) r[i] = static_cast<uint8_t>(a[i] & (b[i] ^ 1U));
  return r;
}

/// Reports the first differing cell instead of dumping both vectors.
inline ::testing::AssertionResult same_cells(const CellSet& actual, const CellSet& expected, const Space& s) {
  if (actual.size() != expected.size()) {
    return ::testing::AssertionFailure()
           << "cell sets of different size " << actual.size() << " vs " << expected.size();
  }
  for (size_t i = 0; i < actual.size(); ++i) {
    if (actual[i] != expected[i]) {
      const Point p = cell_point(s, i);
      return ::testing::AssertionFailure()
             << "cell (" << p[0] << ", " << p[1] << ", " << p[2] << ") is " << (actual[i] ? "" : "not ")
             << "in the result but " << (expected[i] ? "" : "not ") << "in the expected set ("
             << count(actual) << " vs " << count(expected) << " cells)";
    }
  }
  return ::testing::AssertionSuccess();
}

/// Codes pairwise disjoint (O(n^2) box overlap).
inline ::testing::AssertionResult pairwise_disjoint(std::span<const Code> codes) {
  for (size_t i = 0; i < codes.size(); ++i) {
    for (size_t j = i + 1; j < codes.size(); ++j) {
      if (word_overlap(codes[i], codes[j])) {
        return ::testing::AssertionFailure()
               << "codes " << codes[i].to_string() << " and " << codes[j].to_string() << " overlap";
      }
    }
  }
  return ::testing::AssertionSuccess();
}

/// Disjoint on an enumerable space: the cardinalities add up to the covered cell count.
inline ::testing::AssertionResult disjoint_by_count(std::span<const Code> codes, const Space& s) {
  uint64_t sum = 0;
  for (const Code& c : codes) sum += word_card(c);
  const uint64_t covered = count(cells_of(codes, s));
  if (sum != covered) {
    return ::testing::AssertionFailure()
           << "codes overlap: cardinalities sum to " << sum << " but cover " << covered << " cells";
  }
  return ::testing::AssertionSuccess();
}

inline ::testing::AssertionResult all_fit(std::span<const Code> codes, const Space& s) {
  for (const Code& c : codes) {
    if (c.dims() != s.dims()) return ::testing::AssertionFailure() << c.to_string() << " has wrong dims";
    for (int d = 0; d < s.dims(); ++d) {
      if (c.width(d) != s.width(d))
        return ::testing::AssertionFailure() << c.to_string() << " has wrong width";
    }
  }
  return ::testing::AssertionSuccess();
}

// ---------------------------------------------------------------------------------------------
// Random inputs.

inline int uniform_int(std::mt19937& rng, int lo, int hi) {
  return std::uniform_int_distribution<int>(lo, hi)(rng);
}
inline uint32_t uniform_u32(std::mt19937& rng, uint32_t lo, uint32_t hi) {
  return std::uniform_int_distribution<uint32_t>(lo, hi)(rng);
}
inline bool coin(std::mt19937& rng, double p = 0.5) { return std::bernoulli_distribution(p)(rng); }

/// A random space: `dims` dimensions of widths in [min_width, max_width]; each dimension is
/// periodic with probability p_periodic.
inline Space random_space(std::mt19937& rng, int dims, int min_width, int max_width,
                          double p_periodic = 0.0) {
  std::array<int, kMaxDims> widths{};
  std::array<bool, kMaxDims> periodic{};
  for (int d = 0; d < dims; ++d) {
    widths[d] = uniform_int(rng, min_width, max_width);
    periodic[d] = coin(rng, p_periodic);
  }
  return Space(std::span<const int>(widths.data(), dims), std::span<const bool>(periodic.data(), dims));
}

/// Generated code with its intended intervals known independently of the implementation.
struct RefCode {
  Point lo{};
  std::array<int, kMaxDims> free{};
  std::array<uint16_t, kMaxDims> code_words{};
  std::array<uint16_t, kMaxDims> valid_words{};
  std::array<uint8_t, kMaxDims> widths{};
  int dims = 0;
  [[nodiscard]] uint32_t hi(int d) const { return lo[d] + (uint32_t{1} << free[d]) - 1; }
};

/// A random dyadic box; the number of X digits per dimension is uniform in [0, width] or,
/// with `small`, biased towards few X digits.
inline RefCode random_ref(std::mt19937& rng, const Space& s, bool small = false) {
  RefCode r;
  r.dims = s.dims();
  for (int d = 0; d < s.dims(); ++d) {
    const int w = s.width(d);
    int u = uniform_int(rng, 0, w);
    if (small) u = std::min(u, uniform_int(rng, 0, w));
    const uint32_t k = uniform_u32(rng, 0, (uint32_t{1} << (w - u)) - 1);
    r.lo[d] = k << u;
    r.free[d] = u;
    r.widths[d] = static_cast<uint8_t>(w);
    r.code_words[d] = static_cast<uint16_t>(r.lo[d]);
    r.valid_words[d] = static_cast<uint16_t>(mask(w) & ~mask(u));
  }
  return r;
}

inline Code to_code(const RefCode& r) {
  return Code(std::span<const uint16_t>(r.code_words.data(), r.dims),
              std::span<const uint16_t>(r.valid_words.data(), r.dims),
              std::span<const uint8_t>(r.widths.data(), r.dims));
}

inline Code random_code(std::mt19937& rng, const Space& s, bool small = false) {
  return to_code(random_ref(rng, s, small));
}

/// A code related to `a`: per dimension the same interval, an ancestor, a descendant, a
/// sibling or a random one, so that intersecting and nested pairs are common.
inline Code related_code(std::mt19937& rng, const Code& a) {
  RefCode r;
  r.dims = a.dims();
  for (int d = 0; d < a.dims(); ++d) {
    const int w = a.width(d);
    const uint32_t lo = word_lo(a, d);
    int u = 0;
    while (u < w && ((uint32_t{a.validation(d)} >> u) & 1U) == 0) ++u;
    uint32_t new_lo = lo;
    int new_u = u;
    switch (uniform_int(rng, 0, 4)) {
      case 0:
        break;
      case 1:  // ancestor
        new_u = uniform_int(rng, u, w);
        new_lo = lo & ~mask(new_u);
        break;
      case 2:  // descendant
        new_u = uniform_int(rng, 0, u);
        new_lo = lo + (uniform_u32(rng, 0, (uint32_t{1} << (u - new_u)) - 1) << new_u);
        break;
      case 3:  // sibling (or itself at the root)
        new_lo = u < w ? (lo ^ (uint32_t{1} << u)) : lo;
        break;
      default:
        new_u = uniform_int(rng, 0, w);
        new_lo = uniform_u32(rng, 0, (uint32_t{1} << (w - new_u)) - 1) << new_u;
        break;
    }
    r.lo[d] = new_lo;
    r.free[d] = new_u;
    r.widths[d] = static_cast<uint8_t>(w);
    r.code_words[d] = static_cast<uint16_t>(new_lo);
    r.valid_words[d] = static_cast<uint16_t>(mask(w) & ~mask(new_u));
  }
  return to_code(r);
}

/// A code set of `n` random codes (overlaps allowed), mixing small codes and related ones.
inline std::vector<Code> random_set(std::mt19937& rng, const Space& s, int n) {
  std::vector<Code> set;
  for (int i = 0; i < n; ++i) {
    if (!set.empty() && coin(rng, 0.3)) {
      set.push_back(
          related_code(rng, set[static_cast<size_t>(uniform_int(rng, 0, static_cast<int>(set.size()) - 1))]));
    } else {
      set.push_back(random_code(rng, s, true));
    }
  }
  return set;
}

/// A random non-empty box inside the space.
inline Box random_box(std::mt19937& rng, const Space& s) {
  Box b;
  for (int d = 0; d < s.dims(); ++d) {
    uint32_t x = uniform_u32(rng, 0, s.size(d) - 1), y = uniform_u32(rng, 0, s.size(d) - 1);
    if (x > y) std::swap(x, y);
    b.lo[d] = x;
    b.hi[d] = y;
  }
  return b;
}

inline CellSet cells_of_box(const Box& b, const Space& s) {
  CellSet cells(cell_total(s), 0);
  for (uint64_t i = 0; i < cells.size(); ++i) {
    const Point p = cell_point(s, i);
    bool in = true;
    for (int d = 0; d < s.dims(); ++d) in = in && p[d] >= b.lo[d] && p[d] <= b.hi[d];
    cells[i] = in ? 1 : 0;
  }
  return cells;
}

// ---------------------------------------------------------------------------------------------
// One-dimensional references.

/// Fewest dyadic intervals whose union is exactly [lo, hi], by exhaustive dynamic programming
/// over every choice of first interval (not the greedy rule). O((hi - lo) * width).
inline int min_dyadic_count(uint32_t lo, uint32_t hi) {
  const uint32_t n = hi - lo + 1;
  std::vector<int> best(n + 1, 0);  // best[i]: fewest intervals for [lo + i, hi]
  for (uint32_t i = n; i-- > 0;) {
    const uint32_t a = lo + i;
    int b = 1 << 30;
    for (int level = 0; level <= 16; ++level) {
      const uint32_t len = uint32_t{1} << level;
      if ((a & (len - 1)) != 0 || i + len > n) break;
      b = std::min(b, 1 + best[i + len]);
    }
    best[i] = b;
  }
  return best[0];
}

/// floor(log2(n)) for n >= 1.
inline int floor_log2(uint64_t n) {
  int l = 0;
  while (n > 1) {
    n >>= 1;
    ++l;
  }
  return l;
}

/// A union of disjoint, non-touching intervals per dimension: the exact shape of a translated
/// or clipped box, for checks that need no enumeration.
struct IntervalUnion {
  std::vector<std::pair<int64_t, int64_t>> parts;  // sorted, merged
  [[nodiscard]] int64_t length() const {
    int64_t n = 0;
    for (auto [a, b] : parts) n += b - a + 1;
    return n;
  }
  [[nodiscard]] bool covers(int64_t a, int64_t b) const {
    for (auto [x, y] : parts) {
      if (a >= x && b <= y) return true;
    }
    return false;
  }
};

/// The cells [lo, hi] (signed) land on along a dimension of `size` cells: clipped when not
/// periodic, wrapped modulo size when periodic.
inline IntervalUnion place_interval(int64_t lo, int64_t hi, int64_t size, bool periodic) {
  IntervalUnion u;
  if (lo > hi) return u;
  if (!periodic) {
    const int64_t a = std::max<int64_t>(lo, 0), b = std::min<int64_t>(hi, size - 1);
    if (a <= b) u.parts.emplace_back(a, b);
    return u;
  }
  if (hi - lo + 1 >= size) {
    u.parts.emplace_back(0, size - 1);
    return u;
  }
  const int64_t a = ((lo % size) + size) % size;
  const int64_t b = a + (hi - lo);
  if (b < size) {
    u.parts.emplace_back(a, b);
  } else {
    u.parts.emplace_back(0, b - size);
    if (b - size + 1 == a) {
      u.parts.back().second = size - 1;  // touching pieces: one interval
    } else {
      u.parts.emplace_back(a, size - 1);
    }
  }
  return u;
}

/// Checks that `codes` cover exactly the product of the per-dimension unions: every code lies
/// inside, the codes are pairwise disjoint, and their cardinalities add up to the volume.
inline ::testing::AssertionResult exact_product_cover(std::span<const Code> codes,
                                                      const std::array<IntervalUnion, kMaxDims>& dims_union,
                                                      int dims) {
  uint64_t volume = 1;
  for (int d = 0; d < dims; ++d) volume *= static_cast<uint64_t>(dims_union[d].length());
  uint64_t sum = 0;
  for (const Code& c : codes) {
    for (int d = 0; d < dims; ++d) {
      if (!dims_union[d].covers(word_lo(c, d), word_hi(c, d))) {
        return ::testing::AssertionFailure()
               << c.to_string() << " leaves the expected set along dimension " << d;
      }
    }
    sum += word_card(c);
  }
  if (auto r = pairwise_disjoint(codes); !r) return r;
  if (sum != volume) {
    return ::testing::AssertionFailure() << "codes hold " << sum << " cells, expected " << volume;
  }
  return ::testing::AssertionSuccess();
}

// ---------------------------------------------------------------------------------------------
// Set references.

/// The cell across face (d, high) of p; false when it leaves a non-periodic dimension.
inline bool neighbour_cell(const Space& s, Point p, int d, bool high, Point& out) {
  const int64_t size = s.size(d);
  int64_t v = int64_t{p[d]} + (high ? 1 : -1);
  if (v < 0 || v >= size) {
    if (!s.periodic(d)) return false;
    v = (v + size) % size;
  }
  p[d] = static_cast<uint32_t>(v);
  out = p;
  return true;
}

/// Edge cells per face: the cells of the set whose neighbour across the face is not in it.
inline std::array<CellSet, 2 * kMaxDims> edge_cells(const CellSet& set, const Space& s) {
  std::array<CellSet, 2 * kMaxDims> faces;
  for (auto& f : faces) f.assign(set.size(), 0);
  for (uint64_t i = 0; i < set.size(); ++i) {
    if (!set[i]) continue;
    const Point p = cell_point(s, i);
    for (int d = 0; d < s.dims(); ++d) {
      for (int high = 0; high < 2; ++high) {
        Point q{};
        const bool inside = neighbour_cell(s, p, d, high != 0, q);
        if (!inside || !set[cell_index(s, q)]) faces[face_index(d, high != 0)][i] = 1;
      }
    }
  }
  return faces;
}

/// Black leaves of the region n-tree, by plain recursion: a node is a leaf when uniform;
/// otherwise every dimension longer than one cell is halved.
inline uint64_t ntree_leaves_brute(const CellSet& set, const Space& s, const Point& lo, const Point& hi) {
  bool any = false, all = true;
  Point p{};
  const int dims = s.dims();
  for (p[2] = dims > 2 ? lo[2] : 0; p[2] <= (dims > 2 ? hi[2] : 0); ++p[2]) {
    for (p[1] = dims > 1 ? lo[1] : 0; p[1] <= (dims > 1 ? hi[1] : 0); ++p[1]) {
      for (p[0] = lo[0]; p[0] <= hi[0]; ++p[0]) {
        const bool v = set[cell_index(s, p)] != 0;
        any = any || v;
        all = all && v;
      }
    }
  }
  if (!any) return 0;
  if (all) return 1;
  uint64_t total = 0;
  const int children = 1 << dims;
  for (int child = 0; child < children; ++child) {
    Point clo = lo, chi = hi;
    bool valid = true;
    for (int d = 0; d < dims; ++d) {
      const uint32_t len = hi[d] - lo[d] + 1;
      const bool upper = ((child >> d) & 1) != 0;
      if (len == 1) {
        valid = valid && !upper;  // not split: only the lower "half" exists
        continue;
      }
      const uint32_t mid = lo[d] + len / 2;
      if (upper) {
        clo[d] = mid;
      } else {
        chi[d] = mid - 1;
      }
    }
    if (valid) total += ntree_leaves_brute(set, s, clo, chi);
  }
  return total;
}

inline uint64_t ntree_leaves_brute(const CellSet& set, const Space& s) {
  Point lo{}, hi{};
  for (int d = 0; d < s.dims(); ++d) hi[d] = s.size(d) - 1;
  return ntree_leaves_brute(set, s, lo, hi);
}

// ---------------------------------------------------------------------------------------------
// Ordering keys for comparing result multisets.

using CodeKey = std::tuple<int, std::array<uint8_t, kMaxDims>, std::array<uint32_t, kMaxDims>,
                           std::array<uint32_t, kMaxDims>>;
inline CodeKey key(const Code& c) {
  std::array<uint8_t, kMaxDims> w{};
  std::array<uint32_t, kMaxDims> lo{}, hi{};
  for (int d = 0; d < c.dims(); ++d) {
    w[d] = static_cast<uint8_t>(c.width(d));
    lo[d] = word_lo(c, d);
    hi[d] = word_hi(c, d);
  }
  return {c.dims(), w, lo, hi};
}

inline std::string describe(std::span<const Code> codes) {
  std::ostringstream os;
  os << "{";
  for (size_t i = 0; i < codes.size(); ++i) os << (i ? ", " : "") << codes[i].to_string();
  os << "}";
  return os.str();
}

}  // namespace mvnplan::mvn::ref
