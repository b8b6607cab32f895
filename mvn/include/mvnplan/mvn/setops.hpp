// Set operations on codes and code sets: complement (5.3), set difference, edge detection
// (5.4) and fusion. A code set is a list of codes whose union is the set; codes of one set
// may overlap unless an operation says it returns disjoint codes.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "mvnplan/mvn/code.hpp"

namespace mvnplan::mvn {

/// Section 5.3: the part of `outer` outside `removed`, as disjoint codes (the slabs of a box
/// minus a box, each recoded by Create Code). Equals {outer} when they do not meet, empty
/// when `removed` contains `outer`.
[[nodiscard]] std::vector<Code> complement(const Code& removed, const Code& outer);

/// Cells of `a` not in any code of `b`, as disjoint codes. Uses a multivalue tree over b.
[[nodiscard]] std::vector<Code> difference(std::span<const Code> a, std::span<const Code> b,
                                           const Space& space);

/// Cells in some code of `a` and some code of `b`, as codes (disjoint when `a` and `b` each
/// are).
[[nodiscard]] std::vector<Code> intersect_sets(std::span<const Code> a, std::span<const Code> b,
                                               const Space& space);

/// The faces of a box: face(d, high) is the side of dimension d at larger (high) or smaller
/// coordinates. In 2D and 3D: West/East (x), South/North (y), the two ends of theta.
enum class Face : int { West = 0, East = 1, South = 2, North = 3, ThetaLow = 4, ThetaHigh = 5 };
inline constexpr int face_index(int dim, bool high) { return 2 * dim + (high ? 1 : 0); }
inline constexpr int face_dim(Face f) { return static_cast<int>(f) / 2; }
inline constexpr bool face_high(Face f) { return (static_cast<int>(f) % 2) != 0; }
[[nodiscard]] const char* face_name(Face f);

/// Section 5.4 (edge detection), defined as section 6.2 uses it: for each face, the cells of
/// the set whose neighbour across that face is not in the set. A neighbour outside the grid
/// along a non-periodic dimension is not in the set; periodic dimensions wrap. Each face's
/// codes are disjoint when the set's codes are. Faces of dimensions the space lacks are empty.
struct EdgeSets {
  std::array<std::vector<Code>, 2 * kMaxDims> faces;
  [[nodiscard]] const std::vector<Code>& operator[](Face f) const { return faces[static_cast<int>(f)]; }
  [[nodiscard]] std::vector<Code>& operator[](Face f) { return faces[static_cast<int>(f)]; }
};
[[nodiscard]] EdgeSets detect_edges(std::span<const Code> set, const Space& space);

/// Fusion: a set of codes covering exactly the same cells, normally fewer. Codes contained
/// in another are dropped, buddies (two codes equal but in one dimension, where they are
/// the two halves of a dyadic interval) are merged repeatedly, and, when the space is small
/// enough to rasterise, the set is also recoded from its bitmap; the smaller result wins.
struct FusionResult {
  std::vector<Code> codes;
  size_t input_count = 0;
  [[nodiscard]] size_t saved() const { return input_count - codes.size(); }
};
struct FusionOptions {
  /// Recode through a bitmap when the space has at most this many cells (0: never), and only
  /// when the bitmap's words (cells / 64) are at most 64 x the input's codes + 4096, so a few
  /// codes in a huge space are not rasterised.
  uint64_t max_bitmap_cells = uint64_t{1} << 28;
};
[[nodiscard]] FusionResult fuse(std::span<const Code> set, const Space& space, FusionOptions options = {});

/// Number of distinct cells covered by a code set (overlaps counted once).
[[nodiscard]] uint64_t covered_cells(std::span<const Code> set, const Space& space);

}  // namespace mvnplan::mvn
