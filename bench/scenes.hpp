// Seeded, generated inputs for the MVN micro-benchmarks (see docs/performance.md, "MVN").
//
// floor_plan(n): an n x n occupancy grid of a building. Outer walls 4 cells thick; rooms cut by
//   recursive binary space partitioning (walls 3 cells thick, each with one or two doors 5-12% of
//   the wall long) down to rooms of about n/8; 0-3 furniture rectangles per room; 0.2 % of the
//   cells set at random (sensor noise). Occupied cells are 1.
// cspace(n, sectors): the free configurations of a rectangular robot (24 x 12 cells in the
//   1024 x 1024 plan, scaled with n) in the n x n floor plan, for `sectors` heading sectors: per
//   sector the plan's obstacles are dilated by the half extents of the robot's bounding box at
//   the sector's middle heading; positions where that box leaves the map are not free. Set
//   cells are free.
// cluttered(w, s): a (w, w, s)-bit grid, 4000 random boxes (1-48 cells along x and y, 1-16
//   along theta) and 2 % random cells occupied; set cells are free. Many small codes: the
//   stored sets of the tree benchmarks are drawn from its MVN coding.
#pragma once

#include <cstdint>
#include <vector>

#include "mvnplan/mvn/bitmap.hpp"
#include "mvnplan/mvn/code.hpp"

namespace mvnplan::bench {

/// Row-major occupancy grid, 1 = obstacle.
struct Grid {
  int n = 0;
  std::vector<uint8_t> cells;
  [[nodiscard]] uint8_t at(int x, int y) const {
    return cells[static_cast<size_t>(y) * static_cast<size_t>(n) + static_cast<size_t>(x)];
  }
};

/// The generated floor plan (n a power of two, at least 64).
[[nodiscard]] const Grid& floor_plan(int n);

/// Free space of a floor plan as a 2D bitmap (set = free).
[[nodiscard]] const mvn::Bitmap& free_space_2d(int width_bits);

/// The configuration space: widths (width_bits, width_bits, sector_bits), theta periodic, set = free.
[[nodiscard]] const mvn::Bitmap& cspace(int width_bits, int sector_bits);

/// The cluttered grid (set = free).
[[nodiscard]] const mvn::Bitmap& cluttered(int width_bits, int sector_bits);

/// `count` disjoint codes drawn at random (seeded) from the MVN coding of cluttered(w, s).
[[nodiscard]] std::vector<mvn::Code> stored_codes(int width_bits, int sector_bits, size_t count);

/// The free configurations coded sector by sector (codes one sector thick along theta): the
/// raw input that fusion merges along theta.
[[nodiscard]] std::vector<mvn::Code> cspace_by_sector(int width_bits, int sector_bits);

}  // namespace mvnplan::bench
