// The odometry noise model of CONTRACT.md "Odometry noise model" (paper section 8.1): what a
// robot file gives, what the robust planners plan for and what the Monte Carlo check draws.
#pragma once

#include <array>

namespace mvnplan {

struct OdometryNoise {
  double sigma_d = 0.02;                                    ///< m per sqrt(m): distance noise of a drive
  double sigma_drift = 0.0349;                              ///< rad per sqrt(m): heading drift of a drive
  double sigma_rot = 0.0349;                                ///< rad per sqrt(rad): heading noise of a rotation
  std::array<double, 3> initial_sigma{0.01, 0.01, 0.0175};  ///< x (m), y (m), theta (rad) at the start and at relocalisations
  double step = 0.05;                                       ///< m, one odometry step of a drive (not in robot files)
  friend bool operator==(const OdometryNoise&, const OdometryNoise&) = default;
};

}  // namespace mvnplan
