// The square grid the configuration space is built on (paper section 6.2), and the map
// rasterised onto it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "mvnplan/geometry/map.hpp"

namespace mvnplan::geometry {

inline constexpr int kMaxLog2Side = 16;

/// A 2^log2_side x 2^log2_side grid; cell (i, j) covers
/// [x0 + i*resolution, x0 + (i+1)*resolution] x [y0 + j*resolution, y0 + (j+1)*resolution]
/// (exactly, see docs/geometry.md "Exact numbers").
struct GridSpec {
  double x0 = 0.0;
  double y0 = 0.0;
  double resolution = 1.0;
  int log2_side = 0;

  [[nodiscard]] int side() const { return 1 << log2_side; }
  /// Lower-left corner of cell (i, j) (double arithmetic).
  [[nodiscard]] Vec2 cell_min(int i, int j) const { return {x0 + i * resolution, y0 + j * resolution}; }
  friend bool operator==(const GridSpec&, const GridSpec&) = default;
};

/// The grid for a map: origin at the map's lower-left bounds corner; resolution as given,
/// else the native resolution of a grid map, else 0.05 m; the smallest power-of-two side
/// whose cells cover the bounds (decided exactly). Throws InputError (naming the map file
/// and "resolution") for a resolution that is not a positive finite number, or when the side
/// needed exceeds 2^max_log2_side.
[[nodiscard]] GridSpec choose_grid(const Map& map, std::optional<double> resolution = std::nullopt,
                                   int max_log2_side = 12);

/// One byte per cell, 1 = blocked; cell (i, j) at index j*side + i.
struct BlockedGrid {
  GridSpec spec;
  std::vector<uint8_t> cells;

  [[nodiscard]] int side() const { return spec.side(); }
  [[nodiscard]] bool blocked(int i, int j) const {
    return cells[static_cast<std::size_t>(j) * static_cast<std::size_t>(side()) +
                 static_cast<std::size_t>(i)] != 0;
  }
  [[nodiscard]] std::size_t blocked_count() const;
};

/// Cell (i, j) is blocked iff it is not entirely inside the map bounds, or some obstacle's
/// interior overlaps the cell's open interior (positive area). Touching an obstacle along an
/// edge or at a corner does not block. Decided exactly (CGAL exact kernel), never by
/// sampling. Grid maps: per-axis exact mapping of source cells onto grid cells (1:1 when
/// the grid has the map's resolution and origin). Polygon maps: per obstacle, exact
/// row-by-row marking of the cells its edges pass through plus a scanline fill of the cells
/// wholly inside. Throws InputError for an invalid spec (resolution not positive finite,
/// log2_side outside [0, 16], non-finite origin).
[[nodiscard]] BlockedGrid rasterize(const Map& map, const GridSpec& spec);

}  // namespace mvnplan::geometry
