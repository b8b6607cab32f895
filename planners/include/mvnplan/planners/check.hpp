// Exact check of a CONTRACT path against the coded configuration space (no sampling).
//
// A configuration (x, y, theta) is inside CONFIG when some free voxel (i, j, s) contains it:
// (x, y) in the closed cell (i, j) and theta in the closed sector s (cspace/frame.hpp). A path
// passes when every pose and every motion between two consecutive poses stays inside CONFIG,
// point by point:
// - rotation in place at p from a to b, by the wrapped difference d = wrap(b - a): every
//   heading swept, [a, a + d], lies in a closed sector s that is free in SOME cell containing p
//   (p on a cell face or corner belongs to all 2 or 4 cells; different headings may use
//   different cells);
// - straight forward drive from p to q at heading theta: every point of the closed segment pq
//   lies in some closed cell (i, j) with voxel (i, j, s) free for a sector s whose closed
//   interval holds theta (both sectors when theta is on a sector boundary).
// The rule is decided on cell coordinates u = (x - x0) / r, v = (y - y0) / r by walking the
// cells the segment touches and covering its parameter interval [0, 1] with the closed
// sub-intervals of the free ones (docs/planners.md, "The check rule").
//
// Tolerances: a point counts as inside cell (i, j) when it is within `cell_tolerance` cells of
// it, a heading inside sector s when it is within `sector_tolerance` sector widths of it. The
// defaults, 1e-9, absorb the rounding of world <-> cell conversions (about 1e-16 cells) and are
// far below the contract's collision tolerance (a 1e-9 cell displacement of a robot a metre
// long overlaps an obstacle by well under 1e-9 m^2). With both set to 0 the rule is the exact
// closed-set rule on the doubles given.
#pragma once

#include <cstddef>
#include <span>
#include <string>

#include "mvnplan/cspace/cspace.hpp"
#include "mvnplan/cspace/frame.hpp"
#include "mvnplan/planners/types.hpp"

namespace mvnplan::planners {

struct CheckOptions {
  double cell_tolerance = 1e-9;    ///< cells
  double sector_tolerance = 1e-9;  ///< sector widths
  double same_position = 1e-9;     ///< m: two poses closer than this are a rotation in place
  double same_heading = 1e-9;      ///< rad: a drive keeps its heading within this
  double lateral = 1e-9;           ///< m: sideways offset a drive may have from its heading line
};

/// Which CONTRACT motion joins two poses.
enum class MotionKind {
  Rotation,  ///< same position (within same_position)
  Drive,     ///< same heading, displacement forward along it
  Invalid,   ///< anything else: backward, sideways, turning while driving
};
[[nodiscard]] MotionKind classify_motion(const Pose& from, const Pose& to, const CheckOptions& options = {});

struct PathCheck {
  bool valid = false;
  std::size_t motion = 0;  ///< first failing motion: poses[motion] -> poses[motion + 1] (or pose index)
  std::string reason;
  explicit operator bool() const { return valid; }
};

/// The whole path: at least one pose; every pose inside CONFIG; every motion a CONTRACT
/// motion that stays inside CONFIG. Throws std::invalid_argument when the frame and the
/// model disagree (grid side or sector count).
[[nodiscard]] PathCheck check_path_on_model(const cspace::Model& model, const cspace::GridFrame& frame,
                                            std::span<const Pose> poses, const CheckOptions& options = {});

/// One configuration inside CONFIG.
[[nodiscard]] bool pose_in_model(const cspace::Model& model, const cspace::GridFrame& frame, const Pose& pose,
                                 const CheckOptions& options = {});
/// Rotation in place at (x, y) from heading `from` by the signed angle `delta` (|delta| <= 2 pi;
/// not wrapped: the CONTRACT rotation between two poses is delta = wrap(to - from)).
[[nodiscard]] bool rotation_in_model(const cspace::Model& model, const cspace::GridFrame& frame, double x,
                                     double y, double from, double delta, const CheckOptions& options = {});
/// Straight drive from (x0, y0) to (x1, y1) with the heading held in the closed interval
/// between theta0 and theta1 (the short way): the segment only, whatever its direction.
[[nodiscard]] bool drive_in_model(const cspace::Model& model, const cspace::GridFrame& frame, double x0,
                                  double y0, double x1, double y1, double theta0, double theta1,
                                  const CheckOptions& options = {});

/// Throws std::invalid_argument unless the frame's grid side and sector count match the model.
void require_consistent(const cspace::Model& model, const cspace::GridFrame& frame);

}  // namespace mvnplan::planners
