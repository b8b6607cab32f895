// Monte Carlo execution of a path under the odometry noise model of CONTRACT.md (paper
// section 8.1): the commanded rotations and straight drives are executed open loop from a
// noisy start, every motion checked exactly against the map.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "mvnplan/core/noise.hpp"
#include "mvnplan/geometry/types.hpp"
#include "mvnplan/validation/exact.hpp"

namespace mvnplan::validation {

/// The odometry noise model (its step: at most 5 cm).
using NoiseModel = mvnplan::OdometryNoise;

struct MonteCarloReport {
  uint64_t runs = 0;
  uint64_t successes = 0;
  double success_rate = 0;
  std::array<double, 2> wilson95{};  ///< 95 % Wilson score interval of the success rate
  /// For each commanded primitive, how many runs first collided there.
  std::vector<uint64_t> first_collision_at;
};

/// Runs `runs` executions; run r draws from its own generator seeded by (seed, r), so the
/// result does not depend on the number of threads. At a pose index listed in `relocalize`
/// the pose error is drawn afresh from initial_sigma around the nominal pose.
[[nodiscard]] MonteCarloReport simulate(const ExactWorld& world, const std::vector<geometry::Pose>& poses,
                                        const std::vector<int>& relocalize, const NoiseModel& noise, uint64_t runs,
                                        uint64_t seed, unsigned threads = 0);

/// The 95 % Wilson score interval for k successes in n runs.
[[nodiscard]] std::array<double, 2> wilson_interval(uint64_t successes, uint64_t runs);

}  // namespace mvnplan::validation
