// The lower bound of issue 6 item 2: shortest paths of a point on the rasterised map, on the
// 8-connected lattice of cell corners, turned into a bound that no planner's path can beat.
//
// What it bounds, precisely. Let F be the union of the closed free cells of the grid.
// grid_lower_bound(grid, s, g) is at most the length of EVERY curve from s to g inside F. Why: a
// shortest such curve is a polyline bending only at cell corners (F is a polygonal domain with
// lattice vertices); each of its straight pieces between lattice points is matched by a monotone
// 8-connected lattice path along or through the cells the piece runs in, of length
// octile(piece) <= k * |piece| with k = sqrt(4 - 2 sqrt 2) ~= 1.0824 (the worst octile/Euclid
// ratio, at 22.5 degrees); and s, g are joined to a corner of a free cell holding them by a segment
// inside that cell. So with L the lattice distance between those corners, |s - g| and
// L / k - |s - c_s| - |g - c_g| are both lower bounds, and their maximum is returned: in free space
// it is the straight-line distance. It is not the length of a path anyone could drive.
//
// Which robot paths stay in F: when the footprint holds the disc of radius r*sqrt(2) about P (r
// the cell size), P is never in a closed blocked cell (that cell's open interior holds obstacle or
// out-of-bounds points closer than r*sqrt(2) to P, which would overlap the footprint). Then the
// path of P of every collision-free motion, forward or backward, with or without orientation, is a
// curve in F, and its length (length_m of every baseline and of the MVN planners) is at least the
// bound. lower_bound_applies() checks that condition; the wheelchair (disc of 0.25 m about P) meets
// it for cells up to 0.176 m.
#pragma once

#include <cstdint>

#include "mvnplan/geometry/grid.hpp"
#include "mvnplan/geometry/robot.hpp"
#include "mvnplan/geometry/types.hpp"

namespace mvnplan::baselines {

/// sqrt(4 - 2 sqrt(2)): the largest ratio of octile to Euclidean distance.
inline constexpr double kOctileRatio = 1.0823922002923940;

struct LowerBound {
  bool reachable = false;     ///< some curve in F joins s and g (else bound is +infinity)
  double bound = 0;           ///< metres; +infinity when unreachable
  double lattice_length = 0;  ///< L, the 8-connected corner-lattice distance (octile metres)
  double euclidean = 0;       ///< |s - g|
  uint64_t expanded = 0;      ///< A* expansions
};

/// 8-connected A* over the (side+1)^2 cell corners (implicit graph, octile heuristic). An axis
/// edge is usable when one of the two cells beside it is free, a diagonal one when the cell it
/// crosses is free (corner contacts are allowed: the bound must not exclude any curve of F). s and
/// g that lie in no free closed cell give an unreachable result (no valid pose has P there when
/// lower_bound_applies()).
[[nodiscard]] LowerBound grid_lower_bound_detail(const geometry::BlockedGrid& grid, geometry::Vec2 start,
                                                 geometry::Vec2 goal);
/// grid_lower_bound_detail(...).bound.
[[nodiscard]] double grid_lower_bound(const geometry::BlockedGrid& grid, geometry::Vec2 start,
                                      geometry::Vec2 goal);
/// The same for poses (the headings are ignored).
[[nodiscard]] double grid_lower_bound(const geometry::BlockedGrid& grid, const geometry::Pose& start,
                                      const geometry::Pose& goal);

/// The radius of the largest disc about P inside the footprint (negative when P is outside it).
[[nodiscard]] double inscribed_radius_about_p(const geometry::Robot& robot);
/// True when the bound applies to the robot's paths on this grid: the footprint holds the disc of
/// radius resolution * sqrt(2) about P.
[[nodiscard]] bool lower_bound_applies(const geometry::Robot& robot, const geometry::GridSpec& spec);

}  // namespace mvnplan::baselines
