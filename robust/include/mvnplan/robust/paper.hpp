// The paper's robust planner, section 8, as the paper describes it (`plan_robust_paper`),
// beside the extended planner of planner.hpp (which adds relocalisations and certifies the
// whole path by Monte Carlo). This one certifies nothing.
//
// Step 1: the section 7 path (planners::plan_mvn).
// Step 2 (8.3), motion by motion from the start, the pose covariance propagated from the start
// (8.1; relocalisation at the start and at the goal only), the ellipse at every pose with the
// same k, k^2 the chi-square quantile (2 degrees of freedom) at the requested p; the track of a
// motion (8.2) is the quadrilateral T2, Q2, T1, Q1 of the ellipses at its two ends. Its check
// against the configuration space, on the cells not free for the track's headings:
//   Case 1: T1 or T2 meets an obstacle (each traced through every cell it crosses, an exact
//     supercover, each cell looked up in the tree): slide on the obstacle toward the track axis
//     until it leaves the track; the same motion applied to the axis point of the collision
//     gives the intermediate point P between X_{i-1} and X_i; check again.
//   Case 2: both T1 and T2 meet obstacles (a doorway): the collision closest to the track's
//     origin is treated as Case 1; if the new motions still collide, the risk coefficient
//     R = M*/M at P weighs the code N holding X_i (g(N) = g(N) / R, docs/robust.md) and A*
//     runs again with the codes of the path from the source to N in its open list.
//   Case 3: an obstacle lies wholly inside the track (all its contour cells between T1, T2,
//     Q1, Q2): treated as Case 1 until it leaves the track or Case 2 is met.
// What the cases leave blocked is reported (unresolved tracks), never hidden. Every limit that
// can end or cut the planning is counted in the statistics and named in the message.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "mvnplan/planners/planners.hpp"
#include "mvnplan/robust/supercover.hpp"
#include "mvnplan/robust/uncertainty.hpp"

namespace mvnplan::robust {

/// The outcome of a track's check (section 8.3).
enum class PaperCase {
  Free,   ///< no cell of the quadrilateral is blocked for the track's headings
  Case1,  ///< exactly one of T1, T2 meets a blocked cell
  Case2,  ///< both T1 and T2 meet blocked cells
  Case3,  ///< neither does, and some obstacle lies wholly inside the track
  Ends,   ///< neither, no obstacle wholly inside: an obstacle crosses only Q1 or Q2 (none of the
          ///< paper's cases: the ellipse at X_{i-1} or X_i itself meets it)
};
[[nodiscard]] const char* to_string(PaperCase c);

struct PaperTrackCheck {
  PaperCase result = PaperCase::Free;
  bool t1_hit = false, t2_hit = false, q_hit = false;
  /// The first blocked cell along T1 (from Q1's end to Q2's) and T2, when hit.
  GridCell t1_first{}, t2_first{};
  /// The obstacles wholly inside the track (8-connected blocked cells, none on the boundary).
  std::vector<std::vector<GridCell>> inside;
  /// Every blocked cell of the track (those meeting the closed quadrilateral).
  std::vector<GridCell> blocked;
  std::size_t cells = 0;  ///< cells of the track looked up
};

/// Section 8.3's check of the track (the quadrilateral of `track`: T2 = q0 q1, Q2 = q1 q2,
/// T1 = q2 q3 traced from q3, Q1 = q3 q0) for the headings [theta_lo, theta_hi]: a cell is
/// blocked when some sector meeting the interval is not free in it (track_check.hpp).
[[nodiscard]] PaperTrackCheck check_track_paper(const cspace::Model& model, const cspace::GridFrame& frame,
                                                const Track& track, double theta_lo, double theta_hi);

/// The cells meeting the closed convex quadrilateral (cell units, counter-clockwise), split
/// into those meeting its boundary and those strictly inside (exact, fixed point as supercover).
struct QuadCells {
  std::vector<GridCell> boundary, interior;
};
[[nodiscard]] QuadCells quadrilateral_cells(const std::array<geometry::Vec2, 4>& quad_in_cells);

struct PaperRobustOptions {
  /// The requested probability: each pose's ellipse holds the position with this probability
  /// (k^2 = chi-square quantile, 2 dof). Not a probability for the whole path.
  double probability = 0.9;
  Noise noise{};
  /// Step 1's planner and the drawing of the re-planned corridor (their limits are its own).
  planners::MvnOptions mvn = [] {
    planners::MvnOptions o;
    o.shorten = false;  // the section 7 path as drawn (the taut pulling is beyond the paper)
    return o;
  }();
  /// Time limit and cancellation for the whole query: checked by step 2 at every iteration and
  /// every 256 A* expansions, and handed to step 1 and to the drawing of a re-planned route
  /// unless mvn.limits.stop is set (then step 1 uses that one).
  planners::StopCondition stop{};
  /// Step 2 iterations (one track check and its treatment each). Reaching it ends step 2:
  /// status Incomplete, limit Iterations.
  std::size_t max_iterations = 4000;
  /// Expansions of one risk-weighted A* re-plan. Reaching it ends that re-plan without a path:
  /// status Incomplete, limit Expansions (the path keeps its route through the risk code).
  std::size_t max_expansions = 200'000;
  /// Intermediate points per motion of the path (its sub-motions included). Reaching it leaves
  /// the track unresolved: counted in limits.intermediate, status Incomplete.
  int max_intermediate_per_motion = 6;
  /// Risk-weighted re-plans per query. Reaching it leaves the Case 2 track unresolved: counted
  /// in limits.replans, status Incomplete.
  int max_replans = 8;
  /// A* cost of turning between codes of different sectors, metres per radian.
  double rotation_weight_m = 0.1;
};

/// What ended or cut the planning.
enum class PaperLimit { None, Iterations, Expansions, Intermediate, Replans, Time };
[[nodiscard]] const char* to_string(PaperLimit l);

enum class PaperStatus {
  Robust,        ///< every track of the path is free on the model
  NotRobust,     ///< a path (valid on the model) with tracks the cases could not free (unresolved)
  Incomplete,    ///< a limit (iterations, expansions, intermediate points, re-plans) cut step 2
  Timeout,       ///< the stop condition ended it (the path so far, or none if in step 1)
  NoPath,        ///< step 1 found no path
  StartInvalid,
  GoalInvalid,
};
[[nodiscard]] const char* to_string(PaperStatus s);
/// Solved for Robust, NotRobust and Incomplete with a path; Timeout; else as step 1.
[[nodiscard]] planners::PlanStatus as_plan_status(PaperStatus s, bool has_path);

struct PaperLimitsHit {
  int iterations = 0, expansions = 0, intermediate = 0, replans = 0, time = 0;
};

struct PaperRobustStats {
  double plain_ms = 0, step2_ms = 0, time_ms = 0;
  std::size_t iterations = 0;
  std::size_t tracks_checked = 0;
  int cases[5] = {0, 0, 0, 0, 0};  ///< track checks per PaperCase, over all iterations
  int intermediate_points = 0;
  int intermediate_rejected = 0;  ///< intermediate points whose motions failed the model check
  int replans = 0;                ///< risk-weighted A* runs
  int replans_applied = 0;        ///< ... whose route replaced the rest of the path
  int replans_kept_route = 0;     ///< ... whose best route still went through the risk code
  int replans_no_route = 0;       ///< ... that found no route to the goal (route kept)
  int replans_draw_failed = 0;    ///< ... whose route the section 7 planner could not draw (route kept)
  int replans_drawn_corridor = 0; ///< drawings made on the route's codes and two layers around them
  int replans_drawn_whole = 0;    ///< drawings made on the whole model without the risk codes avoided
  std::size_t expansions = 0;     ///< A* expansions over all re-plans
  int unresolved_tracks = 0;      ///< tracks step 2 moved past while blocked
  int final_blocked_tracks = 0;   ///< tracks of the returned path not free on the model
  double k = 0;
  double plain_length_m = 0, length_m = 0;
  std::size_t plain_poses = 0;
  PaperLimitsHit limits;
};

struct PaperTrack {
  std::size_t motion = 0;  ///< poses[motion] -> poses[motion + 1]
  Ellipse from, to;
  Track track;
  double theta_lo = 0, theta_hi = 0;
  PaperCase result = PaperCase::Free;
};

struct PaperRiskNode {
  std::size_t code = 0;  ///< index into model.codes
  double risk = 1;       ///< R = M*/M (the smallest met for this code)
  geometry::Vec2 at{};   ///< the point P the ellipse was centred on
};

struct PaperRobustResult {
  PaperStatus status = PaperStatus::NoPath;
  PaperLimit limit = PaperLimit::None;  ///< the first limit met (None: none)
  std::vector<planners::Pose> poses;
  std::vector<int> relocalize;  ///< {0, last}: the start and the goal only
  std::vector<double> k;        ///< per pose: the ellipse's Mahalanobis radius
  double requested_probability = 0;  ///< per pose, as asked; nothing is claimed for the path
  bool certified = false;            ///< always false: this planner certifies nothing
  planners::PlanResult plain;        ///< step 1
  std::vector<PaperTrack> tracks;    ///< the returned path's tracks, checked
  std::vector<geometry::Vec2> intermediate_points;
  std::vector<PaperRiskNode> risk_nodes;
  PaperRobustStats stats;
  std::string message;
  [[nodiscard]] bool has_path() const { return !poses.empty(); }
};

/// Section 8 as the paper describes it. Throws std::invalid_argument on a probability outside
/// (0, 1) or non-finite poses.
[[nodiscard]] PaperRobustResult plan_robust_paper(const planners::ModelCache& cache, const planners::Pose& start,
                                                  const planners::Pose& goal, const PaperRobustOptions& options = {});

/// The tracks of a path (one per motion, no relocalisation but at the start) at radius k, as
/// plan_robust_paper checks them.
[[nodiscard]] std::vector<PaperTrack> paper_tracks(const cspace::Model& model, const cspace::GridFrame& frame,
                                                   const std::vector<planners::Pose>& poses, const Noise& noise,
                                                   double k);

}  // namespace mvnplan::robust
