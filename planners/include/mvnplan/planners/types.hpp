// Poses, statuses and results shared by the planners of paper section 7 (Pruski & Rohmer 1997).
//
// Frames and units follow CONTRACT.md: world frame, metres, radians counter-clockwise from +x,
// headings wrapped to (-pi, pi]. A path is a list of poses; between two consecutive poses the
// robot does exactly one of: rotate in place (same x, y; by the wrapped difference of the
// headings) or drive straight forward along its heading (same heading, positive distance).
#pragma once

#include <atomic>
#include <algorithm>
#include <chrono>
#include <limits>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mvnplan/core/pose.hpp"
#include "mvnplan/core/stopwatch.hpp"

namespace mvnplan::planners {

using mvnplan::Pose;

/// The outcome of a planning query (a planning outcome, not an error: see STYLE.md habit 6).
enum class PlanStatus {
  Solved,        ///< `poses` is a path from the start to the goal that passes check_path_on_model
  NoPath,        ///< proven: no collision-free path exists (only planners that can prove it say so)
  Incomplete,    ///< no path found, proving nothing: a limit or the model's resolution cut the search
                 ///< (PlanStats::limit names it; or, never expected, the final model check failed)
  InvalidStart,  ///< the start configuration is not inside the planner's model (CONFIG)
  InvalidGoal,   ///< the goal configuration is not inside the planner's model (CONFIG)
  Timeout,       ///< the stop condition (time limit or cancellation) ended the query first
  Approximate,   ///< a path that ends short of the goal (OMPL's approximate solutions only)
  InvalidPath,   ///< the planner returned a path that fails the exact check (OMPL's discrete checks)
  Crashed,       ///< the planner's process died (a signal), isolated runs only
  Error,         ///< the planner threw (its message is the result's detail)
};
/// "solved", "no_path", "incomplete", "invalid_start", "invalid_goal", "timeout",
/// "approximate", "invalid", "crashed", "error".
[[nodiscard]] const char* to_string(PlanStatus status);
[[nodiscard]] std::optional<PlanStatus> plan_status_from_string(std::string_view word);

/// When a query must stop: a deadline on the steady clock and an optional cancellation flag
/// (set by another thread). Every search loop asks `reached()` every few expansions; a query
/// it ends returns PlanStatus::Timeout with what it had (no path for the plain searches).
struct StopCondition {
  using Clock = std::chrono::steady_clock;
  Clock::time_point deadline = Clock::time_point::max();
  const std::atomic<bool>* cancel = nullptr;

  /// No time limit for seconds <= 0 or infinite.
  [[nodiscard]] static StopCondition after_seconds(double seconds);
  [[nodiscard]] bool limited() const { return deadline != Clock::time_point::max() || cancel != nullptr; }
  /// Seconds until the deadline (0 when past it, infinity without one).
  [[nodiscard]] double seconds_left() const {
    if (deadline == Clock::time_point::max()) return std::numeric_limits<double>::infinity();
    return std::max(0.0, std::chrono::duration<double>(deadline - Clock::now()).count());
  }
  [[nodiscard]] bool reached() const {
    if (cancel != nullptr && cancel->load(std::memory_order_relaxed)) return true;
    return deadline != Clock::time_point::max() && Clock::now() >= deadline;
  }
};

using mvnplan::StageTime;

/// What a query did and what the path it returned looks like.
struct PlanStats {
  std::string planner;            ///< "mvn" or "mvn-holonomic"
  double time_ms = 0.0;           ///< the whole query
  std::vector<StageTime> stages;  ///< "locate", "search", "realise" (drawing and the model check)
  std::size_t expanded = 0;       ///< search nodes (window states) taken from the open list
  std::size_t generated = 0;      ///< search nodes created
  std::size_t pruned = 0;         ///< candidate nodes dropped because a stored one contains them
  std::size_t capped = 0;         ///< candidate nodes dropped by max_windows_per_code
  std::size_t theta_cut = 0;      ///< candidate nodes dropped by SearchLimits::max_theta_returns
  bool expansions_cut = false;    ///< max_expansions ended the search
  std::size_t reopened = 0;       ///< closed nodes put back in the open list (mvn)
  std::size_t codes_visited = 0;  ///< distinct CONFIG codes that held a node
  std::size_t image_codes = 0;    ///< image codes stored in the image tree (mvn, paper 7.3)
  std::size_t corridor_codes = 0; ///< codes on the path found by the search
  std::size_t rotations = 0;      ///< turns: maximal runs of consecutive rotation steps
  double rotation_rad = 0.0;      ///< sum of |rotation| over all rotation steps
  double length_m = 0.0;          ///< total driven distance
  std::size_t drives = 0;         ///< straight drive steps
  bool drawing_fallback = false;  ///< mvn: the straight drawing failed, the waypoint drawing was used
  /// The search that produced the path: "windows" (PLANNING(S, G), the window search of 7.2-7.4),
  /// "turn-points" (the turn-point layer), "codes" (7.1, A* over CONFIG codes), "refine(...)"
  /// (the refinement, with the searches of its pieces), or "" (no path).
  std::string method;
  std::size_t turn_layer_expanded = 0;  ///< mvn: turn points closed by the turn-point layer
  std::size_t turn_layer_edges = 0;     ///< mvn: edges the turn-point layer checked (lazily)
  std::size_t field_guide_steps = 0;    ///< mvn, MvnOptions::field_guide: the descent's steps (0: none)
  int field_guide_radius = 0;           ///< mvn, MvnOptions::field_guide: the corridor's half-width, cells
  std::size_t smoothed = 0;             ///< replacements made by the smoothing (0: raw output)
  std::size_t shortened = 0;            ///< moves made by the taut pulling (MvnOptions::shorten; 0: none)
  bool components_differ = false;       ///< the conservative voxel graph separates start and goal
  /// Incomplete or Timeout: every limit that cut the search, comma-separated: "time",
  /// "max_expansions", "max_windows_per_code", "theta_returns", "turn_points" (the turn-point
  /// layer alone is not complete), "resolution" (the conservative model holds no path; a finer
  /// one may), "refinement" (the refinement's own limits, in its message). Empty otherwise.
  std::string limit;
};

struct PlanResult {
  PlanStatus status = PlanStatus::NoPath;
  std::vector<Pose> poses;  ///< CONTRACT path; empty unless Solved
  PlanStats stats;
  std::string message;
  [[nodiscard]] bool solved() const { return status == PlanStatus::Solved; }
};

/// The planners of planners/ by their command-line names (CONTRACT.md `--planner`); catalog.hpp
/// says what each runs and gives its defaults and parameters.
enum class PlannerKind {
  Mvn,                  ///< "mvn": paper 7.2-7.4 only, the window search over image codes
  MvnRefine,            ///< "mvn+refine": mvn, then finer window models near tight spots
  TurnPoints,           ///< "turn-points": the turn-point layer alone (not complete)
  TurnPointsMvn,        ///< "turn-points+mvn": the turn-point layer, then the window search with jumps
  TurnPointsMvnRefine,  ///< "turn-points+mvn+refine": the above, then the refinement
  MvnHolonomic,         ///< "mvn-holonomic": paper 7.1, A* over CONFIG codes, a turn at every crossing
};
[[nodiscard]] const char* planner_name(PlannerKind kind);
[[nodiscard]] std::optional<PlannerKind> planner_from_name(std::string_view name);

/// The poses with consecutive repeats left out (same position within 1e-9 m, same heading
/// within 1e-12 rad): a path whose every step moves.
[[nodiscard]] std::vector<Pose> without_repeats(const std::vector<Pose>& poses);

/// From a through the point (px, py) to b in CONTRACT motions: turn at a to face the point,
/// drive there, turn to face b, drive, turn to b's heading (turns of 1e-12 rad or less left
/// out). `at_point`: the index of the pose reached at the point (the one before it turns).
[[nodiscard]] std::vector<Pose> detour_through(const Pose& a, double px, double py, const Pose& b,
                                               std::size_t* at_point = nullptr);

/// Statistics of a path: turns, total rotation, driven length, drives (fills those fields).
void measure_path(const std::vector<Pose>& poses, PlanStats& stats);

}  // namespace mvnplan::planners
