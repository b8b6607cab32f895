// The square grid the configuration space is built on (paper section 6.2), and the map
// rasterised onto it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "mvnplan/core/grid.hpp"
#include "mvnplan/geometry/map.hpp"

namespace mvnplan::geometry {

using mvnplan::BlockedGrid;
using mvnplan::kMaxLog2Side;
/// The grid (sectors = 1): mvnplan::GridFrame.
using GridSpec = mvnplan::GridFrame;

/// The grid for a map: origin at the map's lower-left bounds corner; resolution as given,
/// else the native resolution of a grid map, else 0.05 m; the smallest power-of-two side
/// whose cells cover the bounds (decided exactly). Throws InputError (naming the map file
/// and "resolution") for a resolution that is not a positive finite number, or when the side
/// needed exceeds 2^max_log2_side.
[[nodiscard]] GridSpec choose_grid(const Map& map, std::optional<double> resolution = std::nullopt,
                                   int max_log2_side = 12);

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
