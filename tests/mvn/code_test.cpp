// Code: invariants at construction, min/max/cardinality/contains, intersects, intersection,
// enclosing and the trie order, against generated intervals and explicit cell enumeration.
#include "mvnplan/mvn/code.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "reference.hpp"

namespace mvnplan::mvn {
namespace {

using ref::kCases;

/// True when the message names v in decimal, hexadecimal or as a binary digit string.
bool names_value(const std::string& message, uint32_t v, int width) {
  std::vector<std::string> forms;
  forms.push_back(std::to_string(v));
  char hex[16];
  std::snprintf(hex, sizeof hex, "%x", v);
  forms.emplace_back(std::string("0x") + hex);
  std::snprintf(hex, sizeof hex, "%X", v);
  forms.emplace_back(std::string("0x") + hex);
  std::string bits;
  for (int i = std::max(width, 1); i-- > 0;) bits += ((v >> i) & 1U) ? '1' : '0';
  forms.push_back(bits);
  std::string minimal;
  for (int i = 16; i-- > 0;) {
    if (!minimal.empty() || ((v >> i) & 1U)) minimal += ((v >> i) & 1U) ? '1' : '0';
  }
  if (!minimal.empty()) forms.push_back(minimal);
  return std::any_of(forms.begin(), forms.end(),
                     [&](const std::string& f) { return message.find(f) != std::string::npos; });
}

template <class F>
std::string error_message(F&& f) {
  try {
    f();
  } catch (const MvnError& e) {
    return e.what();
  } catch (...) {
    return "<other exception>";
  }
  return "<no exception>";
}

std::string expected_digits(const ref::RefCode& r) {
  std::string s = "(";
  for (int d = 0; d < r.dims; ++d) {
    if (d) s += ", ";
    for (int bit = r.widths[d]; bit-- > 0;) {
      s += bit < r.free[d] ? 'X' : (((r.lo[d] >> bit) & 1U) ? '1' : '0');
    }
  }
  return s + ")";
}

// --- Space ---------------------------------------------------------------------------------------

TEST(Space, RejectsBadShapes) {
  EXPECT_THROW((void)Space(std::initializer_list<int>{}), MvnError);
  EXPECT_THROW((void)Space({1, 2, 3, 4}), MvnError);
  EXPECT_THROW((void)Space({17}), MvnError);
  EXPECT_THROW((void)Space({4, -1}), MvnError);
  EXPECT_NO_THROW((void)Space({0}));
  EXPECT_NO_THROW((void)Space({16, 16, 16}));
}

TEST(Space, Accessors) {
  const Space s({3, 4, 2}, {false, false, true});
  EXPECT_EQ(s.dims(), 3);
  EXPECT_EQ(s.width(1), 4);
  EXPECT_EQ(s.size(0), 8U);
  EXPECT_EQ(s.size(1), 16U);
  EXPECT_EQ(s.cell_count(), 8U * 16U * 4U);
  EXPECT_FALSE(s.periodic(0));
  EXPECT_TRUE(s.periodic(2));
  EXPECT_TRUE(s.contains(Point{7, 15, 3}));
  EXPECT_FALSE(s.contains(Point{8, 0, 0}));
  EXPECT_FALSE(s.contains(Point{0, 16, 0}));
  EXPECT_FALSE(s.contains(Point{0, 0, 4}));
  EXPECT_TRUE(s.same_shape(Space({3, 4, 2})));
  EXPECT_FALSE(s.same_shape(Space({3, 4, 3})));
  EXPECT_FALSE(s.same_shape(Space({3, 4})));
}

// --- Construction invariants --------------------------------------------------------------------

TEST(CodeInvariants, GeneratedCodesKeepTheirWordsAndIntervals) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(1000 + seed);
    const int dims = 1 + seed % 3;
    const Space space = ref::random_space(rng, dims, seed % 5 == 4 ? 6 : 1, seed % 5 == 4 ? 16 : 5);
    const ref::RefCode r = ref::random_ref(rng, space);
    const Code c = ref::to_code(r);
    SCOPED_TRACE(testing::Message() << "seed " << seed << " " << expected_digits(r));
    ASSERT_EQ(c.dims(), dims);
    uint64_t card = 1;
    for (int d = 0; d < dims; ++d) {
      EXPECT_EQ(c.width(d), space.width(d));
      EXPECT_EQ(c.code(d), r.code_words[d]);
      EXPECT_EQ(c.validation(d), r.valid_words[d]);
      EXPECT_EQ(c.free_bits(d), r.free[d]);
      EXPECT_EQ(c.fixed_bits(d), space.width(d) - r.free[d]);
      EXPECT_EQ(c.min(d), r.lo[d]);
      EXPECT_EQ(c.max(d), r.hi(d));
      EXPECT_EQ(c.extent(d), uint32_t{1} << r.free[d]);
      EXPECT_EQ(c.box().lo[d], r.lo[d]);
      EXPECT_EQ(c.box().hi[d], r.hi(d));
      card *= uint64_t{1} << r.free[d];
    }
    EXPECT_EQ(c.cardinality(), card);
    EXPECT_TRUE(c.fits(space));
    EXPECT_EQ(Code::dyadic(space, r.lo, std::span<const int>(r.free.data(), dims)), c);
    EXPECT_EQ(Code::parse(expected_digits(r)), c);
    EXPECT_EQ(c.to_string(), expected_digits(r));
    EXPECT_EQ(Code::parse(c.to_string()), c);
  }
}

TEST(CodeInvariants, BitsUnderXAreIgnoredAndStoredAsZero) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(2000 + seed);
    const Space space = ref::random_space(rng, 1 + seed % 3, 1, 16);
    ref::RefCode r = ref::random_ref(rng, space);
    const Code clean = ref::to_code(r);
    for (int d = 0; d < r.dims; ++d) {
      r.code_words[d] =
          static_cast<uint16_t>(r.code_words[d] | (ref::uniform_u32(rng, 0, 0xFFFF) & ref::mask(r.free[d])));
    }
    const Code dirty = ref::to_code(r);
    EXPECT_EQ(dirty, clean) << "seed " << seed;
    for (int d = 0; d < r.dims; ++d) EXPECT_EQ(dirty.code(d), dirty.min(d));
  }
}

TEST(CodeInvariants, CardinalityAndContainsMatchEnumeration) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(3000 + seed);
    const Space space = ref::random_space(rng, 1 + seed % 3, 1, 4);
    const ref::RefCode r = ref::random_ref(rng, space);
    const Code c = ref::to_code(r);
    uint64_t inside = 0;
    for (uint64_t i = 0; i < ref::cell_total(space); ++i) {
      const Point p = ref::cell_point(space, i);
      bool expected = true;
      for (int d = 0; d < r.dims; ++d) expected = expected && p[d] >= r.lo[d] && p[d] <= r.hi(d);
      ASSERT_EQ(c.contains(p), expected) << "seed " << seed << " " << c.to_string() << " cell " << i;
      inside += expected ? 1 : 0;
    }
    EXPECT_EQ(c.cardinality(), inside) << "seed " << seed;
  }
}

TEST(CodeInvariants, InvalidValidationIsRejectedAndNamed) {
  int tested = 0;
  for (int seed = 0; tested < kCases; ++seed) {
    std::mt19937 rng(4000 + seed);
    const int w = ref::uniform_int(rng, 2, 16);
    const uint32_t v = ref::uniform_u32(rng, 0, ref::mask(w));
    // Valid words are the w + 1 patterns "ones then zeros".
    bool valid = false;
    for (int u = 0; u <= w; ++u) valid = valid || v == (ref::mask(w) & ~ref::mask(u));
    if (valid) continue;
    ++tested;
    const std::array<uint16_t, 1> code{0}, validation{static_cast<uint16_t>(v)};
    const std::array<uint8_t, 1> widths{static_cast<uint8_t>(w)};
    const std::string message = error_message([&] { (void)Code(code, validation, widths); });
    ASSERT_TRUE(names_value(message, v, w)) << "validation " << v << " width " << w << ": " << message;
  }
}

TEST(CodeInvariants, ValidationBeyondWidthIsRejected) {
  // VALIDATION is an n-bit word: a one above the width is not "ones above bit u".
  const std::array<uint16_t, 1> code{0}, validation{0b111111};
  const std::array<uint8_t, 1> widths{5};
  EXPECT_THROW((void)Code(code, validation, widths), MvnError);
}

TEST(CodeInvariants, CodeOutOfWidthIsRejectedAndNamed) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(5000 + seed);
    const int w = ref::uniform_int(rng, 0, 15);
    const uint32_t value = ref::uniform_u32(rng, uint32_t{1} << w, 0xFFFF);
    const std::array<uint16_t, 2> code{0, static_cast<uint16_t>(value)};
    const std::array<uint16_t, 2> validation{0b1, static_cast<uint16_t>(ref::mask(w))};
    const std::array<uint8_t, 2> widths{1, static_cast<uint8_t>(w)};
    const std::string message = error_message([&] { (void)Code(code, validation, widths); });
    ASSERT_TRUE(names_value(message, value, 16)) << "code " << value << " width " << w << ": " << message;
  }
}

TEST(CodeInvariants, MismatchedOrBadShapesAreRejected) {
  const std::array<uint16_t, 2> two{0, 0};
  const std::array<uint16_t, 3> three{0, 0, 0};
  const std::array<uint16_t, 4> four{0, 0, 0, 0};
  const std::array<uint8_t, 2> w2{3, 3};
  const std::array<uint8_t, 3> w3{3, 3, 3};
  const std::array<uint8_t, 4> w4{3, 3, 3, 3};
  const std::array<uint8_t, 1> w17{17};
  const std::array<uint16_t, 1> one{0};
  EXPECT_THROW((void)Code(two, three, w3), MvnError);
  EXPECT_THROW((void)Code(three, three, w2), MvnError);
  EXPECT_THROW((void)Code(three, two, w2), MvnError);
  EXPECT_THROW((void)Code(four, four, w4), MvnError);
  EXPECT_THROW(
      (void)Code(std::span<const uint16_t>{}, std::span<const uint16_t>{}, std::span<const uint8_t>{}),
      MvnError);
  EXPECT_THROW((void)Code(one, one, w17), MvnError);
  EXPECT_NO_THROW((void)Code(three, three, w3));
}

TEST(CodeInvariants, FactoriesCheckTheirArguments) {
  const Space s({5, 4});
  const std::array<int, 2> free{2, 0};
  EXPECT_THROW((void)Code::dyadic(s, Point{6, 3, 0}, free), MvnError);   // 6 is not a multiple of 4
  EXPECT_THROW((void)Code::dyadic(s, Point{32, 3, 0}, free), MvnError);  // outside the width
  const std::array<int, 2> too_free{6, 0};
  EXPECT_THROW((void)Code::dyadic(s, Point{0, 0, 0}, too_free), MvnError);
  EXPECT_THROW((void)Code::cell(s, Point{0, 16, 0}), MvnError);
  const Code cell = Code::cell(s, Point{7, 9, 0});
  EXPECT_EQ(cell.cardinality(), 1U);
  EXPECT_TRUE(cell.contains(Point{7, 9, 0}));
  const Code whole = Code::whole(s);
  EXPECT_EQ(whole.cardinality(), s.cell_count());
  EXPECT_EQ(whole.min(0), 0U);
  EXPECT_EQ(whole.max(0), 31U);
  EXPECT_EQ(whole.max(1), 15U);
  EXPECT_TRUE(whole.contains(cell));
  EXPECT_TRUE(whole.fits(s));
  EXPECT_FALSE(whole.fits(Space({5, 5})));
}

// --- The paper's notation -----------------------------------------------------------------------

TEST(CodeParse, PaperExample1010XX) {
  // Section 4: T = 1010XX = 1*2^5 + 0*2^4 + 1*2^3 + 0*2^2 + X*2^1 + X*2^0 = {40, 41, 42, 43}.
  const Code t = Code::parse("1010XX");
  ASSERT_EQ(t.dims(), 1);
  EXPECT_EQ(t.width(0), 6);
  EXPECT_EQ(t.free_bits(0), 2);
  EXPECT_EQ(t.min(0), 40U);  // k * 2^u with u = 2, k = 10
  EXPECT_EQ(t.max(0), 43U);  // (k + 1) * 2^u - 1
  EXPECT_EQ(t.cardinality(), 4U);
  EXPECT_EQ(t.code(0), 0b101000);
  EXPECT_EQ(t.validation(0), 0b111100);
  std::set<uint32_t> cells;
  for (uint32_t x = 0; x < 64; ++x) {
    if (t.contains(Point{x, 0, 0})) cells.insert(x);
  }
  EXPECT_EQ(cells, (std::set<uint32_t>{40, 41, 42, 43}));
}

TEST(CodeParse, BothNotationsAndRoundTrip) {
  const Code a = Code::parse("(10XXX, 01XXX)");
  const Code b = Code::parse("10XXX,01XXX");
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.to_string(), "(10XXX, 01XXX)");
  EXPECT_EQ(a.min(0), 16U);
  EXPECT_EQ(a.max(0), 23U);
  EXPECT_EQ(a.min(1), 8U);
  EXPECT_EQ(a.max(1), 15U);
  const Code mixed = Code::parse("(1X, 0110, 0)");
  EXPECT_EQ(mixed.dims(), 3);
  EXPECT_EQ(mixed.width(0), 2);
  EXPECT_EQ(mixed.width(1), 4);
  EXPECT_EQ(mixed.width(2), 1);
  EXPECT_EQ(mixed.min(1), 6U);
}

TEST(CodeParse, RejectsMalformedText) {
  EXPECT_THROW((void)Code::parse("1X0"), MvnError);  // X not all at the right
  EXPECT_THROW((void)Code::parse("(10XXX, X1XXX)"), MvnError);
  EXPECT_THROW((void)Code::parse("0,0,0,0"), MvnError);
  EXPECT_THROW((void)Code::parse(""), std::invalid_argument);
  EXPECT_THROW((void)Code::parse("10a"), std::invalid_argument);
  EXPECT_THROW((void)Code::parse("10101010101010101"), MvnError);  // 17 digits
}

// --- contains(Code), same_shape -----------------------------------------------------------------

TEST(CodeContains, CodeInCodeMatchesEnumeration) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(6000 + seed);
    const Space space = ref::random_space(rng, 1 + seed % 3, 1, 4);
    const Code a = ref::random_code(rng, space);
    const Code b = ref::related_code(rng, a);
    const ref::CellSet ca = ref::cells_of(a, space), cb = ref::cells_of(b, space);
    const bool subset = ref::set_minus(cb, ca) == ref::CellSet(ca.size(), 0);
    ASSERT_EQ(a.contains(b), subset) << "seed " << seed << " " << a.to_string() << " " << b.to_string();
    EXPECT_TRUE(a.contains(a));
  }
}

TEST(CodeContains, ShapeMismatchThrows) {
  const Code a = Code::parse("10XXX,01XXX");
  const Code b = Code::parse("10XX,01XXX");
  const Code c = Code::parse("10XXX");
  EXPECT_FALSE(a.same_shape(b));
  EXPECT_FALSE(a.same_shape(c));
  EXPECT_TRUE(a.same_shape(Code::parse("0XXXX,11111")));
  EXPECT_THROW((void)a.contains(b), MvnError);
  EXPECT_THROW((void)a.contains(c), MvnError);
  EXPECT_THROW(a.require_same_shape(b, "test"), MvnError);
  EXPECT_NO_THROW(a.require_same_shape(a, "test"));
  EXPECT_THROW((void)intersects(a, b), MvnError);
  EXPECT_THROW((void)intersection(a, c), MvnError);
  EXPECT_THROW((void)enclosing(a, b), MvnError);
}

// --- intersects / intersection ------------------------------------------------------------------

/// Section 5.2's test, evaluated on the raw words.
bool paper_formula(const Code& a, const Code& b) {
  for (int d = 0; d < a.dims(); ++d) {
    if (((a.code(d) ^ b.code(d)) & a.validation(d) & b.validation(d)) != 0) return false;
  }
  return true;
}

TEST(CodeIntersects, MatchesEnumerationAndPaperFormula) {
  int meeting = 0;
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(7000 + seed);
    const Space space = ref::random_space(rng, 1 + seed % 3, 1, 5);
    const Code a = ref::random_code(rng, space);
    const Code b = ref::coin(rng) ? ref::related_code(rng, a) : ref::random_code(rng, space);
    const ref::CellSet common = ref::set_and(ref::cells_of(a, space), ref::cells_of(b, space));
    const bool expected = ref::count(common) > 0;
    SCOPED_TRACE(testing::Message() << "seed " << seed << " " << a.to_string() << " " << b.to_string());
    ASSERT_EQ(intersects(a, b), expected);
    ASSERT_EQ(paper_formula(a, b), expected);
    ASSERT_EQ(intersects(b, a), intersects(a, b));  // commutative
    meeting += expected ? 1 : 0;
  }
  EXPECT_GT(meeting, kCases / 5);  // the generator exercises both outcomes
  EXPECT_LT(meeting, kCases * 4 / 5);
}

TEST(CodeIntersects, WideAndMixedWidths) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(8000 + seed);
    static const std::array<int, 3> mixed{10, 10, 6};
    const Space space = seed % 2 ? ref::random_space(rng, 1 + seed % 3, 16, 16)
                                 : ref::make_space(std::span<const int>(mixed.data(), 1 + seed % 3));
    const Code a = ref::random_code(rng, space, true);
    const Code b = ref::related_code(rng, a);
    SCOPED_TRACE(testing::Message() << "seed " << seed << " " << a.to_string() << " " << b.to_string());
    ASSERT_EQ(intersects(a, b), ref::word_overlap(a, b));
    ASSERT_EQ(paper_formula(a, b), ref::word_overlap(a, b));
    ASSERT_EQ(intersects(b, a), intersects(a, b));
  }
}

void check_intersection(const Code& a, const Code& b, const Space& space, bool enumerate) {
  const std::optional<Code> ab = intersection(a, b);
  const std::optional<Code> ba = intersection(b, a);
  ASSERT_EQ(ab.has_value(), intersects(a, b));
  ASSERT_EQ(ab, ba);  // commutative
  if (!ab) {
    ASSERT_FALSE(ref::word_overlap(a, b));
    return;
  }
  ASSERT_TRUE(ab->same_shape(a));
  for (int d = 0; d < a.dims(); ++d) {
    // Section 5.2: VALIDATION = V1 OR V2; with X bits stored as 0, CODE = C1 OR C2.
    EXPECT_EQ(ab->validation(d), a.validation(d) | b.validation(d));
    EXPECT_EQ(ab->code(d), a.code(d) | b.code(d));
    EXPECT_EQ(ref::word_lo(*ab, d), std::max(ref::word_lo(a, d), ref::word_lo(b, d)));
    EXPECT_EQ(ref::word_hi(*ab, d), std::min(ref::word_hi(a, d), ref::word_hi(b, d)));
  }
  if (enumerate) {
    ASSERT_TRUE(ref::same_cells(ref::cells_of(*ab, space),
                                ref::set_and(ref::cells_of(a, space), ref::cells_of(b, space)), space));
  }
}

TEST(CodeIntersection, MatchesEnumeration) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(9000 + seed);
    const Space space = ref::random_space(rng, 1 + seed % 3, 1, 5);
    const Code a = ref::random_code(rng, space);
    const Code b = ref::related_code(rng, a);
    SCOPED_TRACE(testing::Message() << "seed " << seed << " " << a.to_string() << " " << b.to_string());
    check_intersection(a, b, space, true);
  }
}

TEST(CodeIntersection, WideAndMixedWidths) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(10000 + seed);
    static const std::array<int, 3> mixed{10, 10, 6};
    const Space space = seed % 2 ? ref::random_space(rng, 1 + seed % 3, 16, 16)
                                 : ref::make_space(std::span<const int>(mixed.data(), 1 + seed % 3));
    const Code a = ref::random_code(rng, space, true);
    const Code b = ref::related_code(rng, a);
    SCOPED_TRACE(testing::Message() << "seed " << seed << " " << a.to_string() << " " << b.to_string());
    check_intersection(a, b, space, false);
  }
}

// --- enclosing ----------------------------------------------------------------------------------

/// Every code of a small space (all products of dyadic intervals).
std::vector<Code> all_codes(const Space& space) {
  std::vector<Code> codes;
  std::array<std::vector<std::pair<uint32_t, int>>, kMaxDims> per_dim;
  for (int d = 0; d < space.dims(); ++d) {
    for (int u = 0; u <= space.width(d); ++u) {
      for (uint32_t lo = 0; lo < space.size(d); lo += uint32_t{1} << u) per_dim[d].emplace_back(lo, u);
    }
  }
  for (int d = space.dims(); d < kMaxDims; ++d) per_dim[d].emplace_back(0, 0);
  for (auto [x, ux] : per_dim[0]) {
    for (auto [y, uy] : per_dim[1]) {
      for (auto [z, uz] : per_dim[2]) {
        const std::array<int, 3> free{ux, uy, uz};
        codes.push_back(Code::dyadic(space, Point{x, y, z}, std::span<const int>(free.data(), space.dims())));
      }
    }
  }
  return codes;
}

void check_enclosing_minimal(const Code& a, const Code& b, const Code& e) {
  ASSERT_TRUE(ref::word_inside(a, e)) << e.to_string();
  ASSERT_TRUE(ref::word_inside(b, e)) << e.to_string();
  ASSERT_TRUE(e.contains(a));
  ASSERT_TRUE(e.contains(b));
  // A strictly smaller code holding both would lie in a half of e along some dimension.
  for (int d = 0; d < e.dims(); ++d) {
    const uint32_t lo = ref::word_lo(e, d), hi = ref::word_hi(e, d);
    if (lo == hi) continue;
    const uint32_t mid = lo + (hi - lo + 1) / 2;
    const bool lower = ref::word_hi(a, d) < mid && ref::word_hi(b, d) < mid;
    const bool upper = ref::word_lo(a, d) >= mid && ref::word_lo(b, d) >= mid;
    ASSERT_FALSE(lower || upper) << "a half of " << e.to_string() << " along " << d << " holds both";
  }
}

TEST(CodeEnclosing, SmallestCommonAncestorByEnumeration) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(11000 + seed);
    const Space space = ref::random_space(rng, 1 + seed % 3, 1, seed % 3 == 2 ? 3 : 4);
    const Code a = ref::random_code(rng, space, true);
    const Code b = ref::coin(rng) ? ref::related_code(rng, a) : ref::random_code(rng, space, true);
    SCOPED_TRACE(testing::Message() << "seed " << seed << " " << a.to_string() << " " << b.to_string());
    const Code e = enclosing(a, b);
    ASSERT_EQ(enclosing(b, a), e);
    check_enclosing_minimal(a, b, e);
    uint64_t smallest = UINT64_MAX;
    int count_smallest = 0;
    Code best;
    for (const Code& c : all_codes(space)) {
      if (!ref::word_inside(a, c) || !ref::word_inside(b, c)) continue;
      const uint64_t card = ref::word_card(c);
      if (card < smallest) {
        smallest = card;
        count_smallest = 1;
        best = c;
      } else if (card == smallest) {
        ++count_smallest;
      }
    }
    ASSERT_EQ(count_smallest, 1);
    ASSERT_EQ(e, best);
  }
}

TEST(CodeEnclosing, WideAndMixedWidths) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(12000 + seed);
    static const std::array<int, 3> mixed{10, 10, 6};
    const Space space = seed % 2 ? ref::random_space(rng, 1 + seed % 3, 16, 16)
                                 : ref::make_space(std::span<const int>(mixed.data(), 1 + seed % 3));
    const Code a = ref::random_code(rng, space, true);
    const Code b = ref::coin(rng) ? ref::related_code(rng, a) : ref::random_code(rng, space, true);
    SCOPED_TRACE(testing::Message() << "seed " << seed << " " << a.to_string() << " " << b.to_string());
    check_enclosing_minimal(a, b, enclosing(a, b));
    EXPECT_EQ(enclosing(a, a), a);
  }
}

// --- trie order and hash ------------------------------------------------------------------------

/// The documented order: dimension by dimension, min then coarser (more X digits) first.
bool documented_less(const Code& a, const Code& b) {
  for (int d = 0; d < a.dims(); ++d) {
    if (a.min(d) != b.min(d)) return a.min(d) < b.min(d);
    if (a.free_bits(d) != b.free_bits(d)) return a.free_bits(d) > b.free_bits(d);
  }
  return false;
}

TEST(CodeOrder, TrieLessIsTheDocumentedStrictWeakOrder) {
  for (int seed = 0; seed < kCases; ++seed) {
    std::mt19937 rng(13000 + seed);
    const Space space = ref::random_space(rng, 1 + seed % 3, 1, seed % 2 ? 16 : 4);
    const Code a = ref::random_code(rng, space);
    const Code b = ref::related_code(rng, a);
    const Code c = ref::related_code(rng, b);
    SCOPED_TRACE(testing::Message() << "seed " << seed << " " << a.to_string() << " " << b.to_string());
    ASSERT_FALSE(trie_less(a, a));
    ASSERT_EQ(trie_less(a, b), documented_less(a, b));
    ASSERT_EQ(trie_less(b, a), documented_less(b, a));
    ASSERT_FALSE(trie_less(a, b) && trie_less(b, a));
    ASSERT_EQ(!trie_less(a, b) && !trie_less(b, a), a == b);  // equivalent only when equal
    if (trie_less(a, b) && trie_less(b, c)) {
      ASSERT_TRUE(trie_less(a, c));
    }
    if (a == b) {
      ASSERT_EQ(CodeHash{}(a), CodeHash{}(b));
    }
  }
}

TEST(CodeOrder, HashAgreesWithEquality) {
  std::mt19937 rng(14000);
  const Space space({5, 5, 3});
  for (int i = 0; i < kCases; ++i) {
    const ref::RefCode r = ref::random_ref(rng, space);
    const Code a = ref::to_code(r);
    const Code b = Code::dyadic(space, r.lo, std::span<const int>(r.free.data(), 3));
    ASSERT_EQ(a, b);
    ASSERT_EQ(CodeHash{}(a), CodeHash{}(b));
  }
}

}  // namespace
}  // namespace mvnplan::mvn
