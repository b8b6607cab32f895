// Internal: the strict motions' helpers shared by the turn-point layer and the smoothing of the
// planners' output (docs/planners.md, "Strict motions" and "Smoothing").
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "cache_data.hpp"
#include "mvnplan/planners/check.hpp"
#include "mvnplan/planners/types.hpp"

namespace mvnplan::planners::detail {

/// Cell-unit point of a world pose.
inline V2 cell_point(const ModelIndex& idx, double x, double y) { return {idx.u_of(x), idx.v_of(y)}; }

/// The rotation at p from heading `from` to heading `to` that the strict rule allows: the short
/// way, else the long way; nullopt when neither passes. 0 when the headings agree.
[[nodiscard]] std::optional<double> strict_turn(const CacheData& cache, V2 p, double from, double to);

/// Appends the rotation by `delta` from the last pose's heading, ending exactly at heading
/// `target` (pieces below pi, CONTRACT rotations being the wrapped difference). Nothing when
/// delta is 0.
void append_rotation(std::vector<Pose>& poses, double delta, double target);

/// A strict polyline path: stations in world units, the first the start's position, the last the
/// goal's; the robot drives straight from each station to the next and turns (strict rotation,
/// the short way when it passes, else the long way) at each.
struct Station {
  double x = 0, y = 0;
};

/// The CONTRACT poses of a polyline, or nullopt when a motion is not strict. A drive heading
/// within 1e-12 rad of the heading before it is taken equal to it (no turn of rounding size).
[[nodiscard]] std::optional<std::vector<Pose>> realise_polyline(const CacheData& cache, const Pose& start,
                                                                const Pose& goal, const std::vector<Station>& pts);

/// Fewer turns on a strict polyline (it stays strict): skips (the farthest station one strict
/// drive reaches) and corner merges (two consecutive turns b, c replaced by one at the meeting
/// point of the lines a->b and d->c when the motions there are strict), repeated while they
/// change something. Returns the number of changes.
size_t straighten_polyline(const CacheData& cache, const Pose& start, const Pose& goal, std::vector<Station>& pts);

/// Greedy straightening of a path made by the planners (it passes the check and its voxel chain
/// is 6-connected): from each station (the start, the end of every drive) the farthest later
/// station that one strict rotation and one strict drive reach replaces the stations between,
/// provided the junctions keep the voxel chain 6-connected (strict_pose where the new motions
/// meet the old ones). Returns the new poses (start and goal poses unchanged) and, in
/// `replaced`, the number of replacements (0: the input unchanged).
[[nodiscard]] std::vector<Pose> smooth_path(const CacheData& cache, const std::vector<Pose>& poses,
                                            size_t& replaced);

/// Pulls a checked path taut (MvnOptions::shorten, shorten.cpp): each turn station is moved
/// toward the straight line between its neighbours or along one of its drives, or dropped, when
/// strict motions make the change (strict poses where they meet the original motions), the path
/// gets shorter and no turn is added. Returns the new poses (start and goal poses unchanged) and,
/// in `moves`, the changes made (0: the input unchanged). The caller checks the result.
[[nodiscard]] std::vector<Pose> shorten_path(const CacheData& cache, const std::vector<Pose>& poses,
                                             const CheckOptions& check, size_t& moves);

}  // namespace mvnplan::planners::detail
