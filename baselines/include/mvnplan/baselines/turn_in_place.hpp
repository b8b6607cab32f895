// The forward-only turn-in-place motion model of the "turn_in_place" baseline: between two
// states a and b the robot turns on the spot to face b, drives straight forward to it, and turns
// to b's heading (a pure rotation when a and b share their position). Its paths are therefore
// CONTRACT.md paths once each motion is written as its (at most three) primitives.
#pragma once

#include <memory>
#include <vector>

#include "mvnplan/baselines/validity.hpp"
#include "mvnplan/geometry/types.hpp"

namespace ompl::base {
class SpaceInformation;
}

namespace mvnplan::baselines {
class BaselineWorld;
}

namespace mvnplan::baselines::tip {

/// Positions closer than this (m) count as equal: the motion is one rotation.
inline constexpr double kSamePosition = 1e-9;

/// The primitives of the motion from a to b.
struct Motion {
  bool rotation_only = false;  ///< a and b share their position
  double first_turn = 0;       ///< signed, wrapped to (-pi, pi]: a.theta -> heading
  double heading = 0;          ///< the driving direction atan2(b - a) (b.theta when rotation_only)
  double drive = 0;            ///< metres (0 when rotation_only)
  double second_turn = 0;      ///< signed, wrapped: heading -> b.theta (0 when rotation_only)
};
[[nodiscard]] Motion decompose(const geometry::Pose& a, const geometry::Pose& b);

/// The cost of the motion: drive + rotation_weight * (|first_turn| + |second_turn|). Not
/// symmetric (the way back needs other turns), so not a metric.
[[nodiscard]] double cost(const geometry::Pose& a, const geometry::Pose& b, double rotation_weight);

/// The pose at fraction t in [0, 1] of the motion's cost (rotations weighted as in cost()):
/// t = 0 gives a, t = 1 gives b exactly, and the motion from a to interpolate(a, b, t) is a
/// prefix of the motion from a to b (so it is free when the whole motion is).
[[nodiscard]] geometry::Pose interpolate(const geometry::Pose& a, const geometry::Pose& b, double t,
                                         double rotation_weight);

/// The motion swept against the map (sound: the checker's field or else the exact checker).
[[nodiscard]] bool motion_free(const FootprintChecker& checker, const geometry::Pose& a,
                               const geometry::Pose& b);

/// The CONTRACT.md poses of the motions through `states`: each motion's primitives, rotations of
/// no angle dropped, and two successive rotations merged into one when their sum stays within
/// [-pi, pi] (then the merged turn sweeps only headings the two swept). Headings are wrapped to
/// (-pi, pi]; positions and final headings are the states' own.
[[nodiscard]] std::vector<geometry::Pose> to_contract(const std::vector<geometry::Pose>& states);

/// The OMPL space of the "turn_in_place" baseline, for code that plans with OMPL itself
/// (ompl_adapter/, examples/ompl_benchmark/): SE(2) bounded by the map, distance and
/// interpolation of this motion model (cost, interpolate), a state valid when its footprint is
/// free, a motion when motion_free holds (both ways with `both_ways`). Set up. `world` must
/// outlive it. Declared without OMPL's headers; include <ompl/base/SpaceInformation.h> to use it.
[[nodiscard]] std::shared_ptr<ompl::base::SpaceInformation> space_information(const BaselineWorld& world,
                                                                             double rotation_weight = 0.1,
                                                                             bool both_ways = false);

}  // namespace mvnplan::baselines::tip
