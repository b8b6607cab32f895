// World frame <-> configuration-space cells (CONTRACT.md frames: metres, radians in (-pi, pi]).
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace mvnplan::cspace {

/// Cell (i, j) covers [x0 + i*r, x0 + (i+1)*r] x [y0 + j*r, y0 + (j+1)*r]; the grid is
/// 2^log2_side cells a side. Sector s of N covers the closed interval
/// [(s - 1/2) * 2pi/N, (s + 1/2) * 2pi/N]: heading 0 is the centre of sector 0.
struct GridFrame {
  double x0 = 0, y0 = 0, resolution = 1;
  int log2_side = 0;
  int sectors = 1;

  [[nodiscard]] int side() const { return 1 << log2_side; }
  [[nodiscard]] double sector_width() const { return 2 * std::numbers::pi / sectors; }
  /// The cell holding x (floor); may be outside [0, side).
  [[nodiscard]] int64_t cell_x(double x) const { return static_cast<int64_t>(std::floor((x - x0) / resolution)); }
  [[nodiscard]] int64_t cell_y(double y) const { return static_cast<int64_t>(std::floor((y - y0) / resolution)); }
  [[nodiscard]] double x_of(double i) const { return x0 + i * resolution; }
  [[nodiscard]] double y_of(double j) const { return y0 + j * resolution; }
  /// The sector whose interval holds theta (ties at a boundary go to the higher sector).
  [[nodiscard]] int sector_of(double theta) const {
    const double w = sector_width();
    const auto s = static_cast<int64_t>(std::floor((theta + w / 2) / w));
    return static_cast<int>(((s % sectors) + sectors) % sectors);
  }
  [[nodiscard]] double sector_lo(int s) const { return (s - 0.5) * sector_width(); }
  [[nodiscard]] double sector_hi(int s) const { return (s + 0.5) * sector_width(); }
  [[nodiscard]] double sector_centre(int s) const { return wrap(s * sector_width()); }
  /// Wraps to (-pi, pi].
  static double wrap(double a) {
    a = std::remainder(a, 2 * std::numbers::pi);
    return a <= -std::numbers::pi ? a + 2 * std::numbers::pi : a;
  }
};

}  // namespace mvnplan::cspace
