#include "mvnplan/mvn/code.hpp"

#include <bit>
#include <sstream>

namespace mvnplan::mvn {
namespace {

uint32_t width_mask(int width) { return (uint32_t{1} << width) - 1; }

// VALIDATION of a dimension with `free_bits` X digits: ones above, zeros below.
uint16_t validation_for(int width, int free_bits) {
  return static_cast<uint16_t>(width_mask(width) & ~width_mask(free_bits));
}

std::string bits(uint32_t v, int width) {
  std::string s;
  for (int b = width - 1; b >= 0; --b) s += ((v >> b) & 1U) ? '1' : '0';
  return s;
}

}  // namespace

Space::Space(std::initializer_list<int> widths, std::initializer_list<bool> periodic)
    : Space(std::span<const int>(widths.begin(), widths.size()),
            std::span<const bool>(periodic.begin(), periodic.size())) {}

Space::Space(std::span<const int> widths, std::span<const bool> periodic) {
  if (widths.empty() || widths.size() > kMaxDims) {
    throw MvnError("mvn::Space: " + std::to_string(widths.size()) + " dimensions, expected 1 to 3");
  }
  if (periodic.size() > widths.size()) {
    throw MvnError("mvn::Space: more periodicity flags than dimensions");
  }
  dims_ = static_cast<uint8_t>(widths.size());
  for (size_t d = 0; d < widths.size(); ++d) {
    if (widths[d] < 0 || widths[d] > kMaxWidth) {
      throw MvnError("mvn::Space: width " + std::to_string(widths[d]) + " of dimension " + std::to_string(d) +
                     " is outside [0, 16]");
    }
    width_[d] = static_cast<uint8_t>(widths[d]);
    periodic_[d] = d < periodic.size() && periodic[d];
  }
}

uint64_t Space::cell_count() const {
  uint64_t n = 1;
  for (int d = 0; d < dims_; ++d) n <<= width_[d];
  return n;
}

bool Space::contains(const Point& p) const {
  for (int d = 0; d < dims_; ++d) {
    if (p[d] >= size(d)) return false;
  }
  return true;
}

bool Space::same_shape(const Space& other) const {
  if (dims_ != other.dims_) return false;
  for (int d = 0; d < dims_; ++d) {
    if (width_[d] != other.width_[d]) return false;
  }
  return true;
}

Code::Code(std::span<const uint16_t> code, std::span<const uint16_t> validation, std::span<const uint8_t> widths) {
  if (widths.empty() || widths.size() > kMaxDims || code.size() != widths.size() ||
      validation.size() != widths.size()) {
    throw MvnError("mvn::Code: expected 1 to 3 dimensions with one CODE, VALIDATION and width each, got " +
                   std::to_string(code.size()) + ", " + std::to_string(validation.size()) + " and " +
                   std::to_string(widths.size()));
  }
  dims_ = static_cast<uint8_t>(widths.size());
  for (int d = 0; d < dims_; ++d) {
    const int w = widths[d];
    if (w > kMaxWidth) {
      throw MvnError("mvn::Code: width " + std::to_string(w) + " of dimension " + std::to_string(d) +
                     " exceeds 16 bits");
    }
    const uint32_t mask = width_mask(w);
    if (code[d] > mask) {
      throw MvnError("mvn::Code: CODE " + std::to_string(code[d]) + " of dimension " + std::to_string(d) +
                     " does not fit in " + std::to_string(w) + " bits");
    }
    if (validation[d] > mask) {
      throw MvnError("mvn::Code: VALIDATION " + std::to_string(validation[d]) + " of dimension " +
                     std::to_string(d) + " does not fit in " + std::to_string(w) + " bits");
    }
    // VALIDATION must be ones above bit u and zeros below: its complement within the width
    // is 2^u - 1.
    const uint32_t x_bits = mask & ~uint32_t{validation[d]};
    if ((x_bits & (x_bits + 1)) != 0) {
      throw MvnError("mvn::Code: VALIDATION " + bits(validation[d], w) + " of dimension " + std::to_string(d) +
                     " is not a run of ones followed by zeros (X digits must be the low digits)");
    }
    width_[d] = static_cast<uint8_t>(w);
    valid_[d] = validation[d];
    code_[d] = static_cast<uint16_t>(code[d] & validation[d]);
  }
}

Code Code::dyadic(const Space& space, const Point& lo, std::span<const int> free_bits) {
  if (static_cast<int>(free_bits.size()) != space.dims()) {
    throw MvnError("mvn::Code::dyadic: " + std::to_string(free_bits.size()) + " levels for a " +
                   std::to_string(space.dims()) + "-dimensional space");
  }
  std::array<uint16_t, kMaxDims> c{}, v{};
  std::array<uint8_t, kMaxDims> w{};
  for (int d = 0; d < space.dims(); ++d) {
    const int u = free_bits[d];
    if (u < 0 || u > space.width(d)) {
      throw MvnError("mvn::Code::dyadic: level " + std::to_string(u) + " of dimension " + std::to_string(d) +
                     " is outside [0, " + std::to_string(space.width(d)) + "]");
    }
    if (lo[d] >= space.size(d) || (lo[d] & width_mask(u)) != 0) {
      throw MvnError("mvn::Code::dyadic: start " + std::to_string(lo[d]) + " of dimension " + std::to_string(d) +
                     " is not a multiple of 2^" + std::to_string(u) + " inside the space");
    }
    c[d] = static_cast<uint16_t>(lo[d]);
    v[d] = validation_for(space.width(d), u);
    w[d] = static_cast<uint8_t>(space.width(d));
  }
  const auto n = static_cast<size_t>(space.dims());
  return Code({c.data(), n}, {v.data(), n}, {w.data(), n});
}

Code Code::cell(const Space& space, const Point& p) {
  const std::array<int, kMaxDims> zero{};
  return dyadic(space, p, {zero.data(), static_cast<size_t>(space.dims())});
}

Code Code::whole(const Space& space) {
  std::array<int, kMaxDims> all{};
  for (int d = 0; d < space.dims(); ++d) all[d] = space.width(d);
  return dyadic(space, Point{}, {all.data(), static_cast<size_t>(space.dims())});
}

Code Code::parse(std::string_view text) {
  std::array<uint16_t, kMaxDims> c{}, v{};
  std::array<uint8_t, kMaxDims> w{};
  size_t dims = 0;
  std::string digits;
  auto flush = [&] {
    if (digits.empty()) return;
    if (dims == kMaxDims) throw MvnError("mvn::Code::parse: more than 3 dimensions in '" + std::string(text) + "'");
    if (digits.size() > kMaxWidth) {
      throw MvnError("mvn::Code::parse: '" + digits + "' is wider than 16 digits");
    }
    uint32_t code = 0, valid = 0;
    for (char ch : digits) {
      code <<= 1;
      valid <<= 1;
      if (ch == '1') code |= 1;
      if (ch != 'X' && ch != 'x') valid |= 1;
    }
    c[dims] = static_cast<uint16_t>(code);
    v[dims] = static_cast<uint16_t>(valid);
    w[dims] = static_cast<uint8_t>(digits.size());
    ++dims;
    digits.clear();
  };
  for (char ch : text) {
    if (ch == '0' || ch == '1' || ch == 'X' || ch == 'x') {
      digits += ch;
    } else if (ch == ',' || ch == ' ' || ch == '(' || ch == ')' || ch == '\t') {
      flush();
    } else {
      throw MvnError("mvn::Code::parse: unexpected character '" + std::string(1, ch) + "' in '" +
                     std::string(text) + "'");
    }
  }
  flush();
  if (dims == 0) throw MvnError("mvn::Code::parse: no digits in '" + std::string(text) + "'");
  return Code({c.data(), dims}, {v.data(), dims}, {w.data(), dims});
}

int Code::free_bits(int d) const {
  // VALIDATION is ones above bit u and zeros below: u is its count of trailing zeros.
  return valid_[d] == 0 ? width_[d] : std::countr_zero(static_cast<unsigned>(valid_[d]));
}

uint32_t Code::max(int d) const { return code_[d] | (width_mask(width_[d]) & ~uint32_t{valid_[d]}); }

uint64_t Code::cardinality() const {
  uint64_t n = 1;
  for (int d = 0; d < dims_; ++d) n <<= free_bits(d);
  return n;
}

Box Code::box() const {
  Box b;
  for (int d = 0; d < dims_; ++d) {
    b.lo[d] = min(d);
    b.hi[d] = max(d);
  }
  return b;
}

bool Code::contains(const Point& p) const {
  for (int d = 0; d < dims_; ++d) {
    if (p[d] > width_mask(width_[d]) || (p[d] & valid_[d]) != code_[d]) return false;
  }
  return true;
}

bool Code::contains(const Code& inner) const {
  require_same_shape(inner, "contains");
  for (int d = 0; d < dims_; ++d) {
    // inner's fixed digits include ours, and agree with ours where we are fixed.
    if ((inner.valid_[d] & valid_[d]) != valid_[d] || (inner.code_[d] & valid_[d]) != code_[d]) return false;
  }
  return true;
}

bool Code::fits(const Space& space) const {
  if (dims_ != space.dims()) return false;
  for (int d = 0; d < dims_; ++d) {
    if (width_[d] != space.width(d)) return false;
  }
  return true;
}

void Code::throw_shape_mismatch(const Code& other, std::string_view operation) const {
  throw MvnError("mvn::" + std::string(operation) + ": codes of different shape, " + to_string() + " and " +
                 other.to_string());
}

std::string Code::to_string() const {
  std::string s = "(";
  for (int d = 0; d < dims_; ++d) {
    if (d) s += ", ";
    for (int b = width_[d] - 1; b >= 0; --b) {
      if (!((valid_[d] >> b) & 1U)) {
        s += 'X';
      } else {
        s += ((code_[d] >> b) & 1U) ? '1' : '0';
      }
    }
  }
  return s + ")";
}

bool intersects(const Code& a, const Code& b) {
  a.require_same_shape(b, "intersects");
  for (int d = 0; d < a.dims(); ++d) {
    if (((a.code(d) ^ b.code(d)) & a.validation(d) & b.validation(d)) != 0) return false;
  }
  return true;
}

std::optional<Code> intersection(const Code& a, const Code& b) {
  if (!intersects(a, b)) return std::nullopt;
  std::array<uint16_t, kMaxDims> c{}, v{};
  std::array<uint8_t, kMaxDims> w{};
  for (int d = 0; d < a.dims(); ++d) {
    c[d] = static_cast<uint16_t>(a.code(d) | b.code(d));
    v[d] = static_cast<uint16_t>(a.validation(d) | b.validation(d));
    w[d] = static_cast<uint8_t>(a.width(d));
  }
  const auto n = static_cast<size_t>(a.dims());
  return Code({c.data(), n}, {v.data(), n}, {w.data(), n});
}

Code enclosing(const Code& a, const Code& b) {
  a.require_same_shape(b, "enclosing");
  std::array<uint16_t, kMaxDims> c{}, v{};
  std::array<uint8_t, kMaxDims> w{};
  for (int d = 0; d < a.dims(); ++d) {
    const uint32_t mask = width_mask(a.width(d));
    // Fixed digits common to both, cut at the first digit where they differ.
    uint32_t common = a.validation(d) & b.validation(d) & ~(uint32_t{a.code(d)} ^ b.code(d)) & mask;
    // Keep only the leading run of ones of `common`.
    uint32_t valid = 0;
    for (int bit = a.width(d) - 1; bit >= 0 && ((common >> bit) & 1U); --bit) valid |= 1U << bit;
    c[d] = static_cast<uint16_t>(a.code(d) & valid);
    v[d] = static_cast<uint16_t>(valid);
    w[d] = static_cast<uint8_t>(a.width(d));
  }
  const auto n = static_cast<size_t>(a.dims());
  return Code({c.data(), n}, {v.data(), n}, {w.data(), n});
}

bool trie_less(const Code& a, const Code& b) {
  a.require_same_shape(b, "trie_less");
  for (int d = 0; d < a.dims(); ++d) {
    if (a.code(d) != b.code(d)) return a.code(d) < b.code(d);
    if (a.validation(d) != b.validation(d)) return a.validation(d) < b.validation(d);
  }
  return false;
}

size_t CodeHash::operator()(const Code& c) const noexcept {
  uint64_t h = 0x9E3779B97F4A7C15ULL ^ static_cast<uint64_t>(c.dims());
  for (int d = 0; d < c.dims(); ++d) {
    h = (h ^ (uint64_t{c.code(d)} | (uint64_t{c.validation(d)} << 16) | (static_cast<uint64_t>(c.width(d)) << 32))) *
        0xBF58476D1CE4E5B9ULL;
    h ^= h >> 31;
  }
  return static_cast<size_t>(h);
}

}  // namespace mvnplan::mvn
