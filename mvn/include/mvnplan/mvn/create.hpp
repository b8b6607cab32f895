// Create Code (section 5.1) and translation of codes.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <vector>

#include "mvnplan/mvn/code.hpp"

namespace mvnplan::mvn {

/// One dyadic interval of a single dimension: cells [lo, lo + 2^level - 1].
struct DyadicInterval {
  uint32_t lo = 0;
  int level = 0;
  [[nodiscard]] uint32_t hi() const { return lo + (uint32_t{1} << level) - 1; }
  friend bool operator==(const DyadicInterval&, const DyadicInterval&) = default;
};

/// Section 5.1, steps 1-6, calling f(DyadicInterval) for each interval of [lo, hi] in order:
/// from Q = Xmin take the largest 2^u dividing Q whose block stays inside [Q, Xmax], emit it
/// and continue from its end. No allocation; the caller checks lo <= hi.
template <class F>
void for_each_dyadic_interval(uint32_t lo, uint32_t hi, F&& f) {
  uint64_t q = lo;
  while (q <= hi) {
    // u = position of the lowest set bit of Q (step 2); Q = 0 allows any level.
    int level = q == 0 ? 31 : std::countr_zero(static_cast<uint32_t>(q));
    while (level > 0 && q + (uint64_t{1} << level) - 1 > hi) --level;
    f(DyadicInterval{static_cast<uint32_t>(q), level});
    q += uint64_t{1} << level;
  }
}

/// Section 5.1 in one dimension: the fewest dyadic intervals whose union is exactly
/// [lo, hi], in increasing order. Greedy from lo: the largest 2^u with lo a multiple of
/// 2^u and lo + 2^u - 1 <= hi. O(log(hi - lo + 1)); at most 2*width intervals.
/// Throws MvnError unless lo <= hi < 2^width and width <= 16.
[[nodiscard]] std::vector<DyadicInterval> create_intervals(uint32_t lo, uint32_t hi, int width);

/// Section 5.1 for a box: the product over dimensions of the per-dimension intervals.
/// Throws MvnError when the box is empty or leaves the space.
[[nodiscard]] std::vector<Code> create_codes(const Space& space, const Box& box);
/// Appends instead of returning (for hot loops).
void append_codes(const Space& space, const Box& box, std::vector<Code>& out);

/// Translation by a signed offset. Non-periodic dimensions are clipped to the space (cells
/// pushed outside are dropped), periodic ones wrap around; the translated cells are
/// recoded with Create Code. Empty when nothing stays inside.
[[nodiscard]] std::vector<Code> translate(const Code& code, const std::array<int64_t, kMaxDims>& offset,
                                          const Space& space);

/// Create Code on a box given with signed bounds, clipped (non-periodic dimensions) or
/// wrapped (periodic ones, split in two where the box crosses the seam) to the space.
void append_codes_clipped(const Space& space, const std::array<int64_t, kMaxDims>& lo,
                          const std::array<int64_t, kMaxDims>& hi, std::vector<Code>& out);

}  // namespace mvnplan::mvn
