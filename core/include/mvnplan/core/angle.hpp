// Angles: wrapping to (-pi, pi] (CONTRACT.md) and the centres of orientation sectors.
#pragma once

#include <cmath>
#include <numbers>

namespace mvnplan {

/// theta wrapped to (-pi, pi]: the one angle in that interval that differs from theta by a
/// multiple of 2*pi (computed exactly); a non-finite theta is returned as it is.
[[nodiscard]] inline double wrap_angle(double theta) {
  constexpr double kTwoPi = 2 * std::numbers::pi;
  // Within two turns a -/+ 2 pi is exact (Sterbenz): the same result as remainder's.
  if (theta > -std::numbers::pi && theta <= std::numbers::pi) return theta;
  if (theta > std::numbers::pi && theta < kTwoPi) return theta - kTwoPi;
  if (theta > -kTwoPi && theta <= -std::numbers::pi) return theta + kTwoPi;
  if (!std::isfinite(theta)) return theta;
  const double t = std::remainder(theta, kTwoPi);  // [-pi, pi], exact
  return t <= -std::numbers::pi ? t + kTwoPi : t;
}

/// The centre s*2*pi/n of sector s of n equal sectors, not wrapped and not checked
/// (geometry::sector_center checks s and n).
[[nodiscard]] inline double sector_center(int s, int n) { return s * (2 * std::numbers::pi) / n; }

}  // namespace mvnplan
