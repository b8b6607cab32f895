// INTERNAL header of mvnplan::geometry: the exact (CGAL) view of maps, robots and grids.
//
// Not part of the public API and not installed. Used by geometry's CGAL translation units
// (exact_map.cpp, exact_robot.cpp) and, privately, by libraries that check geometry
// exactly (validation/): link mvnplan::geometry_exact and #include "map_impl.hpp". Every
// translation unit including it compiles CGAL (~50 s), so keep such units few.
//
// Exact numbers (see docs/geometry.md "Exact numbers"):
//  * Numbers that come from input text or options -- map bounds and obstacle vertices,
//    map_server origin and resolution, MovingAI cell size, footprint vertices, a GridSpec's
//    x0, y0 and resolution -- become the exact rational of their shortest round-trip
//    decimal (exact_decimal): 0.05 is exactly 1/20, so a wall at x = 1.0 lies exactly on
//    the boundary between cells 19 and 20 of a 0.05 m grid.
//  * Numbers the program computes (swept hull vertices from cos/sin, poses of a path)
//    become the exact value of the double (exact_binary; CGAL converts each double
//    exactly).
//  * Grid map cell corners are origin + k * resolution computed exactly from those.
#pragma once

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>

#include <array>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "mvnplan/geometry/grid.hpp"
#include "mvnplan/geometry/map.hpp"
#include "mvnplan/geometry/robot.hpp"
#include "mvnplan/geometry/types.hpp"

namespace mvnplan::geometry::detail {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using FT = Kernel::FT;
using ExactPoint = Kernel::Point_2;
using ExactPolygon = CGAL::Polygon_2<Kernel>;
using ExactBox = Kernel::Iso_rectangle_2;

/// The exact rational of x's shortest round-trip decimal (std::to_chars); x finite.
[[nodiscard]] FT exact_decimal(double x);
/// The exact value of the double x.
[[nodiscard]] inline FT exact_binary(double x) { return FT(x); }
[[nodiscard]] ExactPoint exact_decimal(const Vec2& p);
[[nodiscard]] inline ExactPoint exact_binary(const Vec2& p) { return {FT(p.x), FT(p.y)}; }
[[nodiscard]] ExactPolygon exact_decimal(const Polygon& polygon);
[[nodiscard]] ExactPolygon exact_binary(const Polygon& polygon);

/// floor(x) and ceil(x), clamped to [lo, hi] (so huge values cannot overflow). Decided on
/// CGAL's interval approximation when it is conclusive, exactly otherwise.
[[nodiscard]] std::int64_t floor_clamped(const FT& x, std::int64_t lo, std::int64_t hi);
[[nodiscard]] std::int64_t ceil_clamped(const FT& x, std::int64_t lo, std::int64_t hi);

/// The exact square of cell (i, j): [x0 + i r, x0 + (i+1) r] x [y0 + j r, y0 + (j+1) r] with
/// x0, y0, r converted by exact_decimal.
[[nodiscard]] ExactBox exact_cell(const GridSpec& spec, int i, int j);

/// The data behind a Map. Immutable after construction (the lazily built exact obstacles of
/// grid maps are built once, thread-safely).
struct MapImpl {
  std::string source;
  std::string name;
  Bounds bounds;  ///< double copy, for drawing
  std::optional<double> native_resolution;
  std::optional<Raster> raster;    ///< grid maps only
  std::vector<Polygon> obstacles;  ///< double copies, CCW; grid maps: merged rectangles
  /// Grid maps: obstacles[k] covers cells [r[0], r[2]) x [r[1], r[3]) of the raster.
  std::vector<std::array<int, 4>> rects;

  ExactBox exact_bounds;  ///< everything outside is blocked
  /// Grid maps: exact origin and resolution (exact_decimal of the file's numbers).
  FT origin_x;
  FT origin_y;
  FT resolution;

  /// Exact obstacles, parallel to `obstacles`: simple, counter-clockwise. Polygon maps:
  /// exact_decimal of the file's vertices. Grid maps: the rectangles with exact corners
  /// origin + k * resolution (built on first use).
  [[nodiscard]] const std::vector<ExactPolygon>& exact_obstacles() const;

  // Storage (set by the builders in exact_map.cpp).
  mutable std::once_flag exact_once;
  mutable std::vector<ExactPolygon> exact_storage;
};

/// The footprint as an exact polygon (exact_decimal of its vertices), counter-clockwise.
[[nodiscard]] ExactPolygon exact_footprint(const Robot& robot);
/// swept_hull(robot, s, n) converted exactly (exact_binary), counter-clockwise, convex.
[[nodiscard]] ExactPolygon exact_swept_hull(const Robot& robot, int s, int n);

}  // namespace mvnplan::geometry::detail
