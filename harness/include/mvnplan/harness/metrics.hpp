// Metrics of one path (issue 6 item 4; Bench-MR's metrics where they apply): length, rotations,
// total turned angle, cusps, exact clearance, exact validity, and the Monte Carlo collision-free
// rate under the CONTRACT.md noise model.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "mvnplan/geometry/map.hpp"
#include "mvnplan/geometry/robot.hpp"
#include "mvnplan/geometry/types.hpp"
#include "mvnplan/validation/exact.hpp"
#include "mvnplan/validation/monte_carlo.hpp"

namespace mvnplan::harness {

/// Distance from the robot's footprint to the nearest obstacle or map boundary, computed on the
/// map's polygons (for grid maps: the blocked cells merged into rectangles), not on a raster.
/// Obstacle edges sit in a bucket grid; a query searches rings of buckets outward until no
/// nearer edge can exist. Double precision; 0 when the footprint overlaps an obstacle or leaves
/// the bounds. Thread-compatible.
class ClearanceIndex {
 public:
  ClearanceIndex(const geometry::Map& map, const geometry::Robot& robot, double bucket = 1.0);
  [[nodiscard]] double clearance(const geometry::Pose& pose) const;

 private:
  struct Segment {
    geometry::Vec2 a, b;
  };
  std::vector<geometry::Vec2> footprint_;
  geometry::Bounds bounds_;
  std::vector<Segment> segments_;
  std::vector<std::vector<uint32_t>> buckets_;
  double bucket_ = 1;
  int nx_ = 0, ny_ = 0;
};

struct PathMetrics {
  double length_m = 0;    ///< P's path: drives (and curves), forward plus backward
  int rotations = 0;      ///< maximal runs of rotation steps (CONTRACT paths)
  double turned_rad = 0;  ///< sum of |heading change|
  int cusps = 0;          ///< switches between forward and backward driving
  double clearance_min_m = std::numeric_limits<double>::quiet_NaN();
  double clearance_mean_m = std::numeric_limits<double>::quiet_NaN();  ///< per metre driven
};

/// Length, rotations, turned angle and cusps of a CONTRACT path, or of dense curve samples
/// (contract = false: every sample step is a short motion; its sign along the heading tells
/// forward from backward).
[[nodiscard]] PathMetrics measure(const std::vector<geometry::Pose>& poses, bool contract);
/// Fills clearance_min_m / clearance_mean_m: poses sampled every `step` metres along drives and
/// every `step` radians along rotations (curve samples: every sample at least `step` from the
/// last one used, and the last).
void measure_clearance(const ClearanceIndex& index, const std::vector<geometry::Pose>& poses, bool contract,
                       PathMetrics& metrics, double step = 0.05);

/// Monte Carlo execution of dense curve samples: each step i -> i+1 (signed length d along the
/// mid-step heading, heading change dt) is executed as x' = x + (d + e_d) cos(theta + dt'/2),
/// theta' = theta + dt', with e_d ~ N(0, sigma_d^2 |d|), dt' = dt + N(0, sigma_drift^2 |d|) +
/// N(0, sigma_rot^2 |dt|): the CONTRACT.md model, which it equals for pure rotations and
/// straight drives, applied to motions that turn while driving or drive backward. Each step is
/// checked with ExactWorld::step_free. Run r draws from a generator seeded by (seed, r).
[[nodiscard]] validation::MonteCarloReport simulate_curve(const validation::ExactWorld& world,
                                                          const std::vector<geometry::Pose>& samples,
                                                          const validation::NoiseModel& noise, uint64_t runs,
                                                          uint64_t seed);

/// The Monte Carlo rate of a returned path, as the harness records it: CONTRACT paths through
/// validation::simulate, which re-draws the pose error from initial_sigma at the `relocalize`
/// indices (CONTRACT.md, as `mvnplan simulate`); curve samples through simulate_curve (they
/// have no relocalisations: a non-empty `relocalize` is std::invalid_argument).
[[nodiscard]] validation::MonteCarloReport path_monte_carlo(const validation::ExactWorld& world,
                                                            const std::vector<geometry::Pose>& poses,
                                                            const std::vector<int>& relocalize, bool contract,
                                                            const validation::NoiseModel& noise, uint64_t runs,
                                                            uint64_t seed);


}  // namespace mvnplan::harness
