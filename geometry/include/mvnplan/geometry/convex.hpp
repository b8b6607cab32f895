// Convex hulls of double points (CGAL-free; for drawing, enclosures and tests). The exact
// decisions use CGAL inside geometry/ and validation/.
#pragma once

#include <vector>

#include "mvnplan/geometry/types.hpp"

namespace mvnplan::geometry {

/// (a - o) x (b - o).
[[nodiscard]] inline double cross(Vec2 o, Vec2 a, Vec2 b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

/// The convex hull, counter-clockwise, without collinear points (Andrew's monotone chain).
/// It keeps only input points, so it holds what they enclose up to rounding.
[[nodiscard]] std::vector<Vec2> convex_hull(std::vector<Vec2> points);

/// convex_hull of the vertices of two convex polygons (each counter-clockwise): the same
/// result, their vertices put in order by merging the polygons' x-monotone chains instead of
/// sorting (sorted after all when rounding has left a chain out of order).
[[nodiscard]] std::vector<Vec2> convex_hull_of_two(const std::vector<Vec2>& a, const std::vector<Vec2>& b);

}  // namespace mvnplan::geometry
