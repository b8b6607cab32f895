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

}  // namespace mvnplan::geometry
