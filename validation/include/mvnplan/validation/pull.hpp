// Pulling a path taut under the exact checks (an extension for length, not the paper's; issue
// "crossing points chosen for length"). For a robot that turns on the spot the path's length is
// that of the polyline through its stations (the start, the end of every drive, the goal).
// The planners pull their paths taut on the model (planners::MvnOptions::shorten), whose cells
// are conservative; here the stations move under ExactWorld's checks instead: each station is
// dropped when its neighbours see each other, two turns become one where their outer drives
// meet, or it moves toward the straight line between its neighbours or along one of its
// drives, the largest step of 1/2, 1/4, ... 1/128 whose changed motions (the drives in and
// out, the rotations at the three stations) are exactly free; a station tries first 4x the step
// it last moved by, or a quarter of the first step it last tried in vain (a station pressed
// against an obstacle is not tried again at the steps that failed). A move is kept only when it
// shortens the path and adds no turn; the result passes validation::check_path as a whole.
// With PullOptions::pivots (on by default), a station that no shift moves also tries its drive
// to the next station (both interior) turned about the drive's middle by +-1/8, 1/16, ... 1/512
// rad: the two stations move together, as a drive through a door does, where neither can move
// alone.
// With PullOptions::cut_corners (an extension of the pulling, off by default), a station that no
// move shortens may also be cut: replaced by two points on its drives (at 1/2, 1/4, ... 1/64 of
// each), its turn split in two, when that shortens the path by at least `cut_gain` and the path
// then has no more turns than it came with (a rotation too wide for a corner fits as two
// smaller ones further out). PullOptions::cut_added_turns allows that many turns more than the
// path came with: then, after the rounds, each station with a turn is also cut on a copy (the
// first free of the points at 1/2, 1/4, ... 1/64 of its drive in and of its drive out, the
// widest first, of those that alone shorten the path by a quarter of cut_gain), the copy pulled
// again from the stations near the cut (one round; the rest when that round brought half of
// cut_gain), and kept when it is then shorter by cut_gain: a cut that does not pay alone may let
// its neighbours move (a turn made before a door lines the robot up for it).
//
// The result may leave the model (it may pass where the conservative cells say blocked, and
// touch obstacles: CONTRACT.md allows touching); it is exactly free.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "mvnplan/geometry/types.hpp"
#include "mvnplan/validation/exact.hpp"

namespace mvnplan::validation {

struct PullStats {
  std::size_t moves = 0;        ///< accepted moves (drops, merges, shifts)
  std::size_t checks = 0;       ///< exact motion checks made
  double length_before_m = 0, length_after_m = 0;
  std::size_t turns_before = 0, turns_after = 0;  ///< stations where the heading changes
  std::size_t pivots = 0;       ///< accepted pivots of a drive (of the moves; PullOptions::pivots)
  std::size_t cuts = 0;         ///< accepted corner cuts (of the moves; PullOptions::cut_corners)
  bool stopped = false;         ///< `stop` ended the pulling (the moves made so far are kept)
};

struct PullOptions {
  bool pivots = true;        ///< also turn a drive between two interior stations about its middle (above)
  bool cut_corners = false;  ///< also cut corners within the turns the path came with (above)
  double cut_gain = 0.1;     ///< m: the least shortening a cut (one more turn) must bring
  /// cut_corners: how many turns the cuts may add beyond those the path came with (0: none; above)
  std::size_t cut_added_turns = 0;
};

/// The path pulled taut (the same start and goal poses); `poses` itself when nothing shortens it
/// or the result would fail check_path. `stop` (when set) is asked between moves.
[[nodiscard]] std::vector<geometry::Pose> pull_taut(const ExactWorld& world, const std::vector<geometry::Pose>& poses,
                                                    PullStats* stats = nullptr,
                                                    const std::function<bool()>& stop = {},
                                                    const PullOptions& options = {});

}  // namespace mvnplan::validation
