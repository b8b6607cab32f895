// The plain geometric value types every library shares (world frame: x right, y up, metres,
// angles in radians counter-clockwise from +x; see CONTRACT.md "Frames and units").
#pragma once

namespace mvnplan {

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

}  // namespace mvnplan
