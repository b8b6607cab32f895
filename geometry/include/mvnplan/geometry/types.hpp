// Plain geometric value types shared by the whole project (world frame: x right, y up,
// metres, angles in radians counter-clockwise from +x; see CONTRACT.md "Frames and units").
#pragma once

#include <vector>

namespace mvnplan::geometry {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
  friend bool operator==(const Vec2&, const Vec2&) = default;
};

/// A robot pose: the reference point P at (x, y), heading theta.
struct Pose {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
  friend bool operator==(const Pose&, const Pose&) = default;
};

/// An axis-aligned rectangle [xmin, xmax] x [ymin, ymax].
struct Bounds {
  double xmin = 0.0;
  double ymin = 0.0;
  double xmax = 0.0;
  double ymax = 0.0;
  [[nodiscard]] double width() const { return xmax - xmin; }
  [[nodiscard]] double height() const { return ymax - ymin; }
  friend bool operator==(const Bounds&, const Bounds&) = default;
};

/// A polygon as its vertex list (no repeated closing vertex). Polygons this library hands
/// out are simple and counter-clockwise.
using Polygon = std::vector<Vec2>;

}  // namespace mvnplan::geometry
