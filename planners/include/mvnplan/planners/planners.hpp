// The planners of paper section 7 on the coded configuration space (cspace::Model).
//
// Both search the same structure: a node is a CONFIG code together with a window, the set of
// points of the code the robot can stand on having come from the start (an exact convex
// polygon in cell units: the start point, a segment of a face, or a region where the robot
// rotates into a code of adjacent sectors). Crossing a code, the robot can reach the window
// projected along the headings the code allows: the image window of section 7.3. Every node
// therefore stands for motions that can be executed, and both planners return only paths that
// pass check_path_on_model (checked before returning; a failure would be reported as NoPath
// with a message, never as a path).
//
// - plan_holonomic ("mvn-holonomic", section 7.1): A* over CONFIG codes (the best-first
//   search of best_first.hpp on an implicit graph), neighbours = face-adjacent codes through
//   MvnTree::neighbours (theta wraps), cost = distance between crossing points. The path turns
//   toward the next crossing point at every face it crosses.
// - plan_mvn ("mvn", sections 7.2-7.4): PLANNING(S, G) over image codes stored in a multivalue
//   tree inside the cell codes, labelled by face; cost evaluated at crossing points (window
//   middles) with a rotation term; the path is drawn as straight lines through as many
//   consecutive windows as one heading can cross, so it turns only where it must; after it,
//   smoothing and the taut pulling (MvnOptions::shorten; both checked). Optional accelerations, each only in a planner named for it
//   (catalog.hpp): the turn-point layer before the search, jumps in it, the voxel-graph split.
//
// Neither proves that no path exists: the model is conservative, so a search that exhausts it
// returns Incomplete with limit "resolution" (the refinement, refine.hpp, can prove no path).
// Every limit that cuts a search is counted (PlanStats::capped, theta_cut, expansions_cut) and
// named in PlanStats::limit and the message.
//
// Both accept a ModelCache (cache.hpp) built once per model for many queries. docs/planners.md
// gives the algorithms, the voxel graph both are complete for, and numbers.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "mvnplan/cspace/cspace.hpp"
#include "mvnplan/cspace/frame.hpp"
#include "mvnplan/planners/cache.hpp"
#include "mvnplan/planners/check.hpp"
#include "mvnplan/planners/types.hpp"

namespace mvnplan::planners {

/// Limits shared by both searches.
struct SearchLimits {
  /// Stop (NoPath) after this many expansions.
  std::size_t max_expansions = 5'000'000;
  /// At most this many windows kept per code (a window contained in a stored one is dropped
  /// anyway). Bounds the search on pathological models; see PlanStats::capped.
  std::size_t max_windows_per_code = 64;
  /// At most this many returns to a code within one run of THETA windows (turns on the spot
  /// into codes of adjacent sectors, with drives inside each: manoeuvres). THETA windows that
  /// turn back into a code met in the same run (A -> B -> A, A -> B -> C -> B ...) widen the
  /// window less each time, geometrically toward a corner, until the differences are
  /// rounding-sized and the drawing cannot follow them, so the run must end somewhere. A window
  /// beyond it that no stored image holds is dropped and counted (PlanStats::theta_cut).
  std::size_t max_theta_returns = 4;
  /// A* ranks nodes by g + heuristic_weight * h. 1 is plain A*; above 1 (weighted A*) the
  /// search goes straighter to the goal and expands far fewer nodes, paths may be longer.
  /// Completeness does not depend on it (the search still exhausts the nodes before NoPath).
  double heuristic_weight = 1.0;
  /// Time limit and cancellation (types.hpp); none by default. A query it ends returns Timeout.
  StopCondition stop{};
};

struct HolonomicOptions {
  SearchLimits limits{};
  CheckOptions check{};
  /// An acceleration, not the paper's: the conservative voxel graph's components first (as
  /// MvnOptions::component_split).
  bool component_split = false;
  /// Straighten the path found (as MvnOptions::smooth). Off: 7.1's drawing turns at every
  /// window, which is what this planner is for.
  bool smooth = false;
};

/// The options of plan_mvn. The defaults are the paper's method alone (sections 7.2-7.4, the
/// planner named "mvn"); the accelerations are separately named planners (catalog.hpp) that set
/// turn_points, jumps and component_split.
struct MvnOptions {
  /// Cost of turning, in cells of path length per radian: in the window search at every
  /// crossing point where the straight line through the windows must bend (section 7.4's
  /// cost evaluated at crossing points), in the turn-point layer at every turn point.
  double rotation_weight = 2.0;
  /// Cost of one turn, in cells of path length, added with the rotation term (both stages).
  double turn_cost = 16.0;
  /// An acceleration, not the paper's: the turn-point layer first (docs/planners.md), a lazy
  /// weighted A* over points of the codes where every heading is free, straight drives between
  /// them checked on the voxel bitset. When it finds nothing, the window search runs (if
  /// `windows`), so completeness does not depend on it.
  bool turn_points = false;
  /// The window search (PLANNING(S, G)). false with turn_points: the turn-point layer alone
  /// ("turn-points"), which is not complete: its failure is Incomplete, limit "turn_points".
  bool windows = true;
  /// Turn-point layer and jumps: longest edge between two turn points, in cells.
  double turn_radius = 48.0;
  /// An acceleration, not the paper's: in the window search, from a node in a full-rotation code,
  /// strict straight drives from the code's centre to turn points and into the goal (checked on
  /// the voxel bitset) are children too. false: the paper's children only.
  bool jumps = false;
  /// An acceleration, not the paper's: before the window search, the components of the
  /// conservative voxel graph; start and goal in different ones end the query at once
  /// (Incomplete, limit "resolution": the conservative model proves nothing).
  bool component_split = false;
  /// Straighten the path found (strict rotations and drives replacing runs of motions, only
  /// when the result passes the model check). false: the raw drawing of the stage that found it.
  bool smooth = true;
  /// Beyond the paper (7.3 leaves the crossing points open; this also leaves the windows): after
  /// the smoothing, pull the path taut, each turn station moved toward the straight line between
  /// its neighbours or along its drives, or dropped, by strict motions that shorten the path and
  /// add no turn (docs/planners.md, "Smoothing and post-processing"); kept only when the result
  /// passes the model check. false: the smoothed path as it is.
  bool shorten = true;
  /// The window search's cost of a window without a turn since the last one: the straight line
  /// from where that turn was to the crossing point (the drive the straight drawing makes
  /// through the windows crossed since), instead of the chain of segments between the
  /// crossing points (7.4's cost evaluated at the crossing points). Both lead through the same
  /// windows; the line is the length the path will have, so the search ranks corridors by it.
  bool line_cost = false;
  /// An extension for length, not the paper's (docs/planners.md, "The field guide"): before the window
  /// search, the steepest descent on the distance field from the start (the corridor of a
  /// shortest chain of free cells) and the cells within `field_guide_radius` (and
  /// `field_guide_diameters` robot diameters) of it; the heuristic
  /// adds `field_guide_penalty` outside them, and a face window whose middle lies outside takes as
  /// its crossing point the one of 9 points along it with the least distance plus weighted
  /// heuristic (7.3 leaves the crossing point open). The search stays complete: the guide only
  /// ranks nodes. false: the distance field alone and the windows' middles.
  bool field_guide = false;
  /// The guide's half-width, cells (rounded up to the field's blocks), and at least
  /// `field_guide_diameters` times the robot's diameter (`robot_diameter_m`, on a fine grid: the
  /// robot turns and lines up for a door within it). 0.75: the sweep of docs/comparison.md ("The
  /// field guide", harness/suites/field_guide_widths.json): 0.75 and 1 give the same apartment
  /// paths (0.5 turns once more on one query, 8 cells is slower at doors).
  double field_guide_radius = 8.0;
  double field_guide_diameters = 0.75;
  /// The robot's diameter (geometry::Robot::diameter), m; set by planners::run_planner from the
  /// workspace's robot (0: unknown, no floor on the guide's width).
  double robot_diameter_m = 0.0;
  /// What the heuristic adds outside the guide, cells.
  double field_guide_penalty = 128.0;
  /// heuristic_weight 3 here (both stages): the turn costs are in g but not in h, so plain
  /// A* would widen toward the turns the goal still needs.
  SearchLimits limits{.heuristic_weight = 3.0};
  CheckOptions check{};

  /// The options of "turn-points+mvn": turn points first, then the window search with jumps
  /// and the component split.
  [[nodiscard]] static MvnOptions with_turn_points() {
    MvnOptions o;
    o.turn_points = o.jumps = o.component_split = true;
    return o;
  }
};

/// A parameter of a planner's options, by name (for the command line and the benchmarks).
struct ParamInfo {
  std::string name;
  std::string range;  ///< "lo:hi"
  std::string help;
};
/// Sets a named parameter through its declaration (params.hpp: every switch of the options, the
/// accelerations included); false when the name is unknown. Throws std::invalid_argument
/// "NAME must be ..., got VALUE" when the value is out of range.
bool set_parameter(MvnOptions& options, std::string_view name, double value);
bool set_parameter(HolonomicOptions& options, std::string_view name, double value);

/// Paper 7.1. Throws std::invalid_argument on non-finite poses or a frame that does not
/// match the model. Builds a temporary ModelCache (its time is the stage "cache").
[[nodiscard]] PlanResult plan_holonomic(const cspace::Model& model, const cspace::GridFrame& frame,
                                        const Pose& start, const Pose& goal, const HolonomicOptions& options = {});
/// The same on a cache built once for many queries.
[[nodiscard]] PlanResult plan_holonomic(const ModelCache& cache, const Pose& start, const Pose& goal,
                                        const HolonomicOptions& options = {});

/// Paper 7.2-7.4, PLANNING(S, G) (with the accelerations MvnOptions enables).
/// Throws like plan_holonomic.
[[nodiscard]] PlanResult plan_mvn(const cspace::Model& model, const cspace::GridFrame& frame, const Pose& start,
                                  const Pose& goal, const MvnOptions& options = {});
/// The same on a cache built once for many queries.
[[nodiscard]] PlanResult plan_mvn(const ModelCache& cache, const Pose& start, const Pose& goal,
                                  const MvnOptions& options = {});

struct ShortcutOptions {
  CheckOptions check{};
  /// Longest sub-sequence (in poses) tried at once; 0: the whole path.
  std::size_t max_span = 0;
};

/// Optional post-processing (off unless called): replaces sub-sequences poses[i..j] by
/// "rotate at poses[i] toward poses[j], drive there, rotate to poses[j].theta" whenever
/// check_path_on_model accepts the replacement and it has fewer poses, then merges
/// consecutive rotations where the merged rotation passes. Keeps the first and last pose
/// exactly. Returns the input unchanged when it does not pass the check itself.
[[nodiscard]] std::vector<Pose> shortcut_path(const cspace::Model& model, const cspace::GridFrame& frame,
                                              const std::vector<Pose>& poses, const ShortcutOptions& options = {});

}  // namespace mvnplan::planners
