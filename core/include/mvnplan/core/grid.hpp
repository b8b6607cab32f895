// The grid the configuration space is built on (paper section 6.2): its frame, its blocked
// cells and the robot's cell mask per orientation sector.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

#include "mvnplan/core/angle.hpp"
#include "mvnplan/core/pose.hpp"

namespace mvnplan {

inline constexpr int kMaxLog2Side = 16;

/// A 2^log2_side x 2^log2_side grid with `sectors` orientation sectors (1 for the plain 2D
/// grid). Cell (i, j) covers [x0 + i*r, x0 + (i+1)*r] x [y0 + j*r, y0 + (j+1)*r] (exactly, see
/// docs/geometry.md "Exact numbers"). Sector s of N covers the closed interval
/// [(s - 1/2) * 2pi/N, (s + 1/2) * 2pi/N]: heading 0 is the centre of sector 0.
struct GridFrame {
  double x0 = 0.0, y0 = 0.0, resolution = 1.0;
  int log2_side = 0;
  int sectors = 1;

  [[nodiscard]] int side() const { return 1 << log2_side; }
  /// Lower-left corner of cell (i, j) (double arithmetic).
  [[nodiscard]] Vec2 cell_min(int i, int j) const { return {x0 + i * resolution, y0 + j * resolution}; }
  [[nodiscard]] double sector_width() const { return 2 * std::numbers::pi / sectors; }
  /// The cell holding x (floor); may be outside [0, side).
  [[nodiscard]] int64_t cell_x(double x) const { return static_cast<int64_t>(std::floor((x - x0) / resolution)); }
  [[nodiscard]] int64_t cell_y(double y) const { return static_cast<int64_t>(std::floor((y - y0) / resolution)); }
  [[nodiscard]] double x_of(double i) const { return x0 + i * resolution; }
  /// A world point in cell units (cell (i, j) spans [i, i + 1) x [j, j + 1)).
  [[nodiscard]] Vec2 to_cells(Vec2 p) const { return {(p.x - x0) / resolution, (p.y - y0) / resolution}; }
  [[nodiscard]] double y_of(double j) const { return y0 + j * resolution; }
  /// The sector whose interval holds theta (ties at a boundary go to the higher sector).
  [[nodiscard]] int sector_of(double theta) const {
    const double w = sector_width();
    const auto s = static_cast<int64_t>(std::floor((theta + w / 2) / w));
    return static_cast<int>(((s % sectors) + sectors) % sectors);
  }
  [[nodiscard]] double sector_lo(int s) const { return (s - 0.5) * sector_width(); }
  [[nodiscard]] double sector_hi(int s) const { return (s + 0.5) * sector_width(); }
  /// The centre of sector s, wrapped to (-pi, pi].
  [[nodiscard]] double sector_centre(int s) const { return wrap_angle(sector_center(s, sectors)); }
  friend bool operator==(const GridFrame&, const GridFrame&) = default;
};

/// One byte per cell, 1 = blocked; cell (i, j) at index j*side + i (j grows with y).
struct BlockedGrid {
  GridFrame spec;
  std::vector<uint8_t> cells;

  [[nodiscard]] int side() const { return spec.side(); }
  [[nodiscard]] bool blocked(int i, int j) const {
    return cells[static_cast<std::size_t>(j) * static_cast<std::size_t>(side()) + static_cast<std::size_t>(i)] != 0;
  }
  /// blocked(i, j), with the cells outside the grid blocked.
  [[nodiscard]] bool at(int i, int j) const { return i < 0 || j < 0 || i >= side() || j >= side() || blocked(i, j); }
  [[nodiscard]] std::size_t blocked_count() const;
};

/// D_s: the offsets (a, b) such that a robot whose reference point lies anywhere in cell
/// (i, j), with a heading anywhere in sector s, can overlap (with positive area) only cells
/// (i+a, j+b). Row b = b_min + k holds the offsets a in [rows[k].a_lo, rows[k].a_hi]; no row
/// is empty.
struct SectorMask {
  struct Row {
    int a_lo = 0;
    int a_hi = 0;
    friend bool operator==(const Row&, const Row&) = default;
  };
  int b_min = 0;
  std::vector<Row> rows;

  [[nodiscard]] int b_max() const { return b_min + static_cast<int>(rows.size()) - 1; }
  [[nodiscard]] bool contains(int a, int b) const;
  [[nodiscard]] std::size_t cell_count() const;
  /// Largest |a| or |b| of the mask.
  [[nodiscard]] int reach() const;
  friend bool operator==(const SectorMask&, const SectorMask&) = default;
};

}  // namespace mvnplan
