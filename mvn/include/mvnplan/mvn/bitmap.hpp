// Dense bitmaps over a space, and coding a bitmap into few codes (the paper's reference
// [14] codes a binary grid; section 4.3 compares with n-trees).
#pragma once

#include <cstdint>
#include <array>
#include <span>
#include <vector>

#include "mvnplan/mvn/code.hpp"

namespace mvnplan::mvn {

/// One bit per cell of a Space, x fastest, then y, then theta.
class Bitmap {
 public:
  Bitmap() = default;
  /// Throws MvnError when the space has more than 2^34 cells.
  explicit Bitmap(const Space& space);

  [[nodiscard]] const Space& space() const { return space_; }
  [[nodiscard]] bool test(const Point& p) const { return (words_[index(p) >> 6] >> (index(p) & 63)) & 1U; }
  void set(const Point& p, bool value = true);
  /// Sets every cell of the box (or clears it).
  void fill(const Box& box, bool value = true);
  void fill(const Code& code, bool value = true) { fill(code.box(), value); }
  [[nodiscard]] uint64_t count() const;
  [[nodiscard]] uint64_t index(const Point& p) const;
  [[nodiscard]] std::span<const uint64_t> words() const { return words_; }
  [[nodiscard]] std::span<uint64_t> words() { return words_; }
  friend bool operator==(const Bitmap&, const Bitmap&) = default;

 private:
  Space space_;
  std::vector<uint64_t> words_;
};

/// Codes whose union is exactly the set cells of the bitmap; the codes are disjoint.
/// Dimension by dimension as the multivalue tree decomposes (section 4.3): each cell goes to
/// the largest dyadic x interval I whose whole row I x {rest} is set, and the remaining
/// dimensions of each I are coded recursively. O(cells/64 * width) word operations plus the
/// output.
[[nodiscard]] std::vector<Code> code_bitmap(const Bitmap& bitmap);

/// The same with the axes decomposed in another order: `order[0]` is decomposed first (the
/// bitmap is transposed, coded, and the codes mapped back). The default order is the bitmap's
/// slowest axis first (theta, y, x in 3D; y, x in 2D).
[[nodiscard]] std::vector<Code> code_bitmap(const Bitmap& bitmap, std::span<const int> order);

/// Codes the bitmap in every axis order and keeps the fewest codes (6 orders in 3D).
[[nodiscard]] std::vector<Code> code_bitmap_fewest(const Bitmap& bitmap);

/// The bitmap of a code set.
[[nodiscard]] Bitmap rasterize(std::span<const Code> set, const Space& space);

/// Black leaves of the region quadtree (2D) or octree (3D) of the set cells: the number of
/// codes an n-tree needs for the same set. Where dimensions differ in width, a node splits
/// every dimension that is still longer than one cell.
[[nodiscard]] uint64_t ntree_leaves(const Bitmap& bitmap);

}  // namespace mvnplan::mvn
