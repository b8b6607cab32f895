// Multivalue numbers (MVN), Pruski & Rohmer 1997, section 4.
//
// One dimension of width n holds 2^n cells. An MVN digit string of n ternary digits
// (0, 1, X) with all X digits at the right names the dyadic interval
// [k*2^u, (k+1)*2^u - 1]: the top n-u digits are the bits of k, the low u digits are X.
// It is stored as two n-bit words (section 4.3): CODE (the bits) and VALIDATION (1 where
// the digit is 0/1, 0 where it is X). A k-dimensional code is one such interval per
// dimension: a dyadic box.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace mvnplan::mvn {

inline constexpr int kMaxDims = 3;
inline constexpr int kMaxWidth = 16;

/// Misuse of the MVN API: an invalid code, or operands of different shape.
class MvnError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

using Point = std::array<uint32_t, kMaxDims>;

/// The grid a code lives in: 1 to 3 dimensions, each 2^width cells, optionally periodic
/// (the orientation axis wraps around: sector 2^n - 1 is next to sector 0).
class Space {
 public:
  Space() = default;
  /// Throws MvnError unless 1 <= widths.size() <= 3 and every width is in [0, 16].
  Space(std::initializer_list<int> widths, std::initializer_list<bool> periodic = {});
  Space(std::span<const int> widths, std::span<const bool> periodic);

  [[nodiscard]] int dims() const { return dims_; }
  [[nodiscard]] int width(int d) const { return width_[d]; }
  [[nodiscard]] bool periodic(int d) const { return periodic_[d]; }
  /// Number of cells along dimension d: 2^width(d).
  [[nodiscard]] uint32_t size(int d) const { return uint32_t{1} << width_[d]; }
  [[nodiscard]] uint64_t cell_count() const;
  [[nodiscard]] bool contains(const Point& p) const;
  /// True when `dims` and every width agree (periodicity is not part of a code's shape).
  [[nodiscard]] bool same_shape(const Space& other) const;
  friend bool operator==(const Space&, const Space&) = default;

 private:
  uint8_t dims_ = 0;
  std::array<uint8_t, kMaxDims> width_{};
  std::array<bool, kMaxDims> periodic_{};
};

/// A closed integer box [lo[d], hi[d]] per dimension (cell coordinates).
struct Box {
  Point lo{};
  Point hi{};
};

/// A multivalue code: a dyadic box. Immutable; the invariants hold from construction.
///
/// Invariants (checked, MvnError otherwise): 1 <= dims <= 3; width(d) <= 16; VALIDATION(d)
/// is a suffix of ones: all ones above bit u(d), zeros below; CODE(d) < 2^width(d). CODE
/// bits under an X digit are ignored and stored as 0, so CODE(d) == min(d).
class Code {
 public:
  Code() = default;
  /// From the (CODE, VALIDATION) words of each dimension.
  Code(std::span<const uint16_t> code, std::span<const uint16_t> validation,
       std::span<const uint8_t> widths);
  /// The dyadic box whose dimension d starts at cell lo[d] and holds 2^free_bits[d] cells;
  /// lo[d] must be a multiple of 2^free_bits[d].
  static Code dyadic(const Space& space, const Point& lo, std::span<const int> free_bits);
  /// The single cell p.
  static Code cell(const Space& space, const Point& p);
  /// The whole space.
  static Code whole(const Space& space);
  /// Parses the paper's notation, e.g. "(10XXX, 01XXX)" or "10XXX,01XXX": one ternary digit
  /// string per dimension, the width being the string's length.
  static Code parse(std::string_view text);

  [[nodiscard]] int dims() const { return dims_; }
  [[nodiscard]] int width(int d) const { return width_[d]; }
  /// CODE word of dimension d (X bits stored as 0).
  [[nodiscard]] uint16_t code(int d) const { return code_[d]; }
  /// VALIDATION word of dimension d.
  [[nodiscard]] uint16_t validation(int d) const { return valid_[d]; }
  /// Number of X digits of dimension d (the u of section 4.1).
  [[nodiscard]] int free_bits(int d) const;
  /// Number of fixed digits of dimension d: the depth of its trie node (section 4.3).
  [[nodiscard]] int fixed_bits(int d) const { return width_[d] - free_bits(d); }
  /// Xmin = CODE AND VALIDATION.
  [[nodiscard]] uint32_t min(int d) const { return code_[d]; }
  /// Xmax = CODE OR NOT(VALIDATION), within the dimension's width.
  [[nodiscard]] uint32_t max(int d) const;
  /// Cells along dimension d: NOT(VALIDATION) + 1.
  [[nodiscard]] uint32_t extent(int d) const { return max(d) - min(d) + 1; }
  /// Number of cells of the box (product of extents).
  [[nodiscard]] uint64_t cardinality() const;
  [[nodiscard]] Box box() const;

  [[nodiscard]] bool contains(const Point& p) const;
  /// True when `inner` lies inside this code. Throws MvnError on a shape mismatch.
  [[nodiscard]] bool contains(const Code& inner) const;
  [[nodiscard]] bool same_shape(const Code& other) const {
    return dims_ == other.dims_ && width_ == other.width_;
  }
  [[nodiscard]] bool fits(const Space& space) const;
  /// Throws MvnError unless `other` has this code's dimensions and widths.
  void require_same_shape(const Code& other, std::string_view operation) const {
    if (!same_shape(other)) throw_shape_mismatch(other, operation);
  }

  /// "(10XXX, 01XXX)".
  [[nodiscard]] std::string to_string() const;

  friend bool operator==(const Code&, const Code&) = default;

 private:
  [[noreturn]] void throw_shape_mismatch(const Code& other, std::string_view operation) const;

  std::array<uint16_t, kMaxDims> code_{};
  std::array<uint16_t, kMaxDims> valid_{};
  std::array<uint8_t, kMaxDims> width_{};
  uint8_t dims_ = 0;
};

/// Section 5.2: two codes meet iff in every dimension
/// (CODE1 XOR CODE2) AND VALIDATION1 AND VALIDATION2 = 0. Throws on a shape mismatch.
[[nodiscard]] bool intersects(const Code& a, const Code& b);

/// Section 5.2: dyadic intervals are nested or disjoint, so the intersection is empty or,
/// per dimension, the smaller interval: CODE = CODE1 OR CODE2 on the fixed digits,
/// VALIDATION = VALIDATION1 OR VALIDATION2.
[[nodiscard]] std::optional<Code> intersection(const Code& a, const Code& b);

/// The smallest code that contains both a and b (their lowest common trie ancestor per
/// dimension).
[[nodiscard]] Code enclosing(const Code& a, const Code& b);

/// Strict weak order: dimension by dimension, min then coarser first (the tree's order).
[[nodiscard]] bool trie_less(const Code& a, const Code& b);

struct CodeHash {
  size_t operator()(const Code& c) const noexcept;
};

}  // namespace mvnplan::mvn
