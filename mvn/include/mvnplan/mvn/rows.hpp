// Code sets held as rows of x intervals: the interval arithmetic the complement (section 5.3)
// and fusion need on large sets, without a bitmap. A code's cells are, row by row (one y,
// one theta), the interval [Xmin, Xmax] of its x dimension (section 4.1: Xmin = CODE AND
// VALIDATION, Xmax = CODE OR NOT VALIDATION); a set of codes is, row by row, the union of
// those intervals.
#pragma once

#include <bit>
#include <cstdint>
#include <span>
#include <vector>

#include "mvnplan/mvn/code.hpp"

namespace mvnplan::mvn {

/// A closed interval of x cells.
struct XInterval {
  uint32_t lo = 0, hi = 0;
  friend bool operator==(const XInterval&, const XInterval&) = default;
};

/// A 2D cell set: for each row y of 2^width_y rows, sorted intervals that neither overlap nor
/// touch (normalised). Stored compactly: row y holds items[start[y], start[y + 1]).
class RowSlice {
 public:
  RowSlice() = default;
  explicit RowSlice(uint32_t rows) { start_.reserve(rows + 1); }

  [[nodiscard]] uint32_t rows() const { return static_cast<uint32_t>(start_.size()) - 1; }
  [[nodiscard]] std::span<const XInterval> row(uint32_t y) const {
    return {items_.data() + start_[y], items_.data() + start_[y + 1]};
  }
  [[nodiscard]] bool empty() const { return items_.empty(); }
  [[nodiscard]] size_t intervals() const { return items_.size(); }
  [[nodiscard]] uint64_t cells() const;
  /// Appends an interval to the row being built (after the previous one, not touching it).
  void push(XInterval iv) { items_.push_back(iv); }
  /// Closes the row being built.
  void end_row() { start_.push_back(static_cast<uint32_t>(items_.size())); }
  friend bool operator==(const RowSlice&, const RowSlice&) = default;

  /// Row by row: union, intersection, difference (this minus other). Same row count.
  [[nodiscard]] RowSlice unite(const RowSlice& other) const;
  [[nodiscard]] RowSlice intersect(const RowSlice& other) const;
  [[nodiscard]] RowSlice subtract(const RowSlice& other) const;

  /// The slice of `rows` rows from unsorted, possibly overlapping intervals tagged by row:
  /// `row_of[i]` is the row of `ivs[i]`. Counting sort by row, then sort and merge per row.
  static RowSlice from_unsorted(uint32_t rows, std::span<const uint32_t> row_of, std::span<const XInterval> ivs);

 private:
  std::vector<uint32_t> start_{0};
  std::vector<XInterval> items_;
};

/// Calls emit(x_lo, x_level, y_lo, y_level) for the codes of a 2D slice, y decomposed first
/// as the multivalue tree does (section 4.3; the order of mvn::code_bitmap): each cell goes to
/// the largest dyadic y interval J such that its row interval lies in every row of J, then
/// the x runs of J are cut by Create Code (section 5.1). The codes are disjoint and no two
/// are buddies.
template <class Emit>
void for_each_slice_code(const RowSlice& slice, int width_y, Emit&& emit);

/// Fusion on codes (step 6 of section 6.2, for sets too large for a bitmap): the same cells
/// as `set`, recoded as mvn::code_bitmap would code them (theta, then y, then x decomposed
/// first in 3D; y then x in 2D), through row intervals: Y(parent) = Y(left child) AND
/// Y(right child) is an intersection of interval lists, and each node keeps what its parent
/// does not hold. Equal, as a set of codes, to code_bitmap(rasterize(set, space)); the work is
/// proportional to the rows of the codes, not to the cells. Needs 2 or 3 dimensions.
/// `threads` workers share the theta nodes of each level (and the theta cells of slices_of);
/// the result does not depend on it.
[[nodiscard]] std::vector<Code> fuse_on_rows(std::span<const Code> set, const Space& space, unsigned threads = 1);

/// The same from per-theta-cell slices (slices[t] = the set's cells with theta = t; in 2D,
/// one slice).
[[nodiscard]] std::vector<Code> code_slices(std::span<const RowSlice> slices, const Space& space, unsigned threads = 1);

/// The slices of a code set: slices[t][y] = the union of the x intervals of the codes that
/// hold row (y, t). One slice in 2D.
[[nodiscard]] std::vector<RowSlice> slices_of(std::span<const Code> set, const Space& space, unsigned threads = 1);

// ---------------------------------------------------------------------------------------
// Implementation of the template.

namespace rows_detail {
void intersect_rows(std::span<const XInterval> a, std::span<const XInterval> b, std::vector<XInterval>& out);
void subtract_rows(std::span<const XInterval> a, std::span<const XInterval> b, std::vector<XInterval>& out);
/// Appends the union of two normalised rows, normalised.
void unite_rows(std::span<const XInterval> a, std::span<const XInterval> b, std::vector<XInterval>& out);
}  // namespace rows_detail

template <class Emit>
void for_each_slice_code(const RowSlice& slice, int width_y, Emit&& emit) {
  // Level l holds, for each dyadic y interval k * 2^l .. (k + 1) * 2^l - 1, the cells every
  // row of it holds: row k is items[start[k], start[k + 1]).
  struct Level {
    std::vector<uint32_t> start{0};
    std::vector<XInterval> items;
    std::span<const XInterval> row(size_t k) const { return {items.data() + start[k], items.data() + start[k + 1]}; }
  };
  Level level, up;
  for (uint32_t y = 0; y < slice.rows(); ++y) {
    const auto r = slice.row(y);
    level.items.insert(level.items.end(), r.begin(), r.end());
    level.start.push_back(static_cast<uint32_t>(level.items.size()));
  }
  std::vector<XInterval> z;
  for (int l = 0; l <= width_y; ++l) {
    const size_t count = size_t{1} << (width_y - l);
    up.start.assign(1, 0);
    up.items.clear();
    if (l < width_y) {
      for (size_t k = 0; k < count; k += 2) {
        rows_detail::intersect_rows(level.row(k), level.row(k + 1), up.items);
        up.start.push_back(static_cast<uint32_t>(up.items.size()));
      }
    }
    for (size_t k = 0; k < count; ++k) {
      std::span<const XInterval> keep = level.row(k);
      if (keep.empty()) continue;
      if (l < width_y && !up.row(k / 2).empty()) {
        z.clear();
        rows_detail::subtract_rows(keep, up.row(k / 2), z);
        keep = z;
      }
      for (const XInterval& iv : keep) {
        uint64_t q = iv.lo;
        while (q <= iv.hi) {  // Create Code (section 5.1) on the run
          int u = q == 0 ? 31 : std::countr_zero(static_cast<uint32_t>(q));
          while (u > 0 && q + (uint64_t{1} << u) - 1 > iv.hi) --u;
          emit(static_cast<uint32_t>(q), u, static_cast<uint32_t>(k << l), l);
          q += uint64_t{1} << u;
        }
      }
    }
    std::swap(level, up);
  }
}

}  // namespace mvnplan::mvn
