// The robot model per orientation sector (paper section 6.1) and its cell mask (6.2).
#pragma once

#include <cstddef>
#include <vector>

#include "mvnplan/geometry/robot.hpp"
#include "mvnplan/geometry/types.hpp"

namespace mvnplan::geometry {

/// A convex polygon (counter-clockwise, robot frame) that CONTAINS the origin P and the
/// whole area the footprint sweeps while the robot turns about P through every heading of
/// sector s of n (sectors.hpp), and a little more: each footprint vertex at radius r sweeps an
/// arc, which is enclosed by its end points and the intersection of the end tangents (the
/// arc is cut into pieces of at most pi/16 first); each such point is computed on the
/// circle of radius r*(1 + 1e-9) + 1e-12 over the sector widened by 1e-9 + 1e-12/r rad on
/// both sides, which outweighs the rounding of cos/sin by orders of magnitude. The result
/// is the convex hull (exact predicates) of these points and the origin. Its vertices are
/// doubles; the exact polygon is those doubles converted exactly (map_impl.hpp).
[[nodiscard]] std::vector<Vec2> swept_hull(const Robot& robot, int s, int n);

/// D_s, the robot's cell mask for sector s at a grid resolution r: the integer offsets
/// (a, b) such that swept_hull(s) meets the OPEN square ((a-1)r, (a+1)r) x ((b-1)r, (b+1)r)
/// (positive-area overlap). Meaning: with P anywhere in the closed cell (i, j) and the
/// heading anywhere in the sector, the robot can overlap (with positive area) only blocked
/// cells (i+a, j+b) with (a, b) in D_s. D_s is the lattice points of an open convex set, so
/// each row b is one interval [a_lo, a_hi].
using mvnplan::SectorMask;

/// D_s, decided exactly (CGAL exact kernel). Throws InputError for a bad sector count, a
/// sector outside [0, n), a resolution that is not a positive finite number, or one so fine
/// that the mask would span more than 65536 cells.
[[nodiscard]] SectorMask robot_sector_mask(const Robot& robot, int s, int n, double resolution);
/// The masks of all n sectors, index = sector.
[[nodiscard]] std::vector<SectorMask> robot_sector_masks(const Robot& robot, int n, double resolution);

}  // namespace mvnplan::geometry
