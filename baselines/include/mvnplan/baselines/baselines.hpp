// OMPL baselines on the same problems as the MVN planners (issue 6, item 1): the same map, robot
// and start/goal poses, three state spaces, OMPL's geometric planners by name, validity by the
// exact footprint (fast), every returned path checked exactly afterwards. OMPL stays behind this
// header (src/ompl_plan.cpp, src/ompl_planners.cpp). docs/baselines.md has the details and numbers.
//
// Spaces:
//  - "reeds_shepp": ompl::base::ReedsSheppStateSpace(turning_radius); forward and backward arcs
//    and straights; every switch between driving forward and backward is a cusp.
//  - "dubins": ompl::base::DubinsStateSpace(turning_radius), forward only.
//  - "turn_in_place": SE(2) whose motions are "turn on the spot to face the next state, drive
//    straight forward, turn to its heading" (turn_in_place.hpp); its paths are CONTRACT.md paths.
//
// Reproducibility: plan_ompl seeds OMPL's random numbers with ompl::RNG::setSeed(seed) before it
// builds anything, so with the same inputs, options and seed, a planner that stops before its time
// limit (RRTConnect, and any planner finding its answer early) returns the same path. That seed is
// PROCESS-GLOBAL in OMPL (one generator seeds every RNG object), so concurrent plan_ompl calls in
// threads of one process are neither reproducible nor independent: use plan_ompl_isolated (one
// child process per run) or one process per worker. Likewise OMPL's log level (options.verbose)
// is process-global. Time-limited planners (RRT*, BIT*, PRM*) depend on the machine's speed.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mvnplan/baselines/validity.hpp"
#include "mvnplan/geometry/map.hpp"
#include "mvnplan/geometry/robot.hpp"
#include "mvnplan/geometry/types.hpp"
#include "mvnplan/validation/exact.hpp"

namespace mvnplan::baselines {

struct BaselineOptions {
  std::string space = "reeds_shepp";   ///< "reeds_shepp" | "dubins" | "turn_in_place"
  std::string planner = "RRTConnect";  ///< see planner_names()
  double turning_radius = 0.3;         ///< m; reeds_shepp and dubins
  /// m per rad: the cost of turning in the turn_in_place space (cost = drive length +
  /// rotation_weight * total turn). Must be positive.
  double rotation_weight = 0.1;
  double time_limit_s = 1.0;  ///< planning time (OMPL's termination condition)
  /// 1 .. 2^32 - 1; handed to ompl::RNG::setSeed (process-global, see above).
  uint64_t seed = 1;
  /// reeds_shepp and dubins: how a motion (one curve between two states) is checked.
  ///  - "swept" (default): sound. The curve is cut at its piece ends and into steps of at most
  ///    post_check_step (arcs: at most sqrt(8 rho inflation), so a step leaves its chord by at most
  ///    the checker's inflation), and every step is checked as a swept motion
  ///    (CurveSweep, FootprintChecker::curve_step_free). Paths then pass the post-check by
  ///    construction.
  ///  - "discrete": OMPL's usual way (ReedsSheppMotionValidator, DubinsMotionValidator): states
  ///    along the curve are checked so that no point of the footprint moves more than
  ///    motion_resolution between two checked states (the spacing along P's curve is
  ///    motion_resolution / (1 + radius / turning_radius)); what happens between them is not seen,
  ///    so paths may fail the post-check where they graze obstacles.
  /// turn_in_place motions are always checked as continuous sweeps (rotation, drive, rotation).
  std::string motion_check = "swept";
  /// m; the "discrete" motion check's resolution (see motion_check).
  double motion_resolution = 0.02;
  bool simplify = true;          ///< ompl::geometric::PathSimplifier::simplify afterwards
  double simplify_time_s = 0.5;  ///< its time budget (not part of time_limit_s)
  /// Stop an optimising planner once its cost is at most this (0: run to the time limit).
  double cost_threshold = 0;
  /// Planner parameters by OMPL name ("range", "goal_bias", "rewire_factor", ...); unknown names
  /// are an error.
  std::map<std::string, std::string> params;
  /// m; reeds_shepp and dubins: the largest step of the swept motion check and of the exact
  /// post-check along a curve.
  double post_check_step = 0.02;
  /// turn_in_place: check each edge both ways. "auto": on for planners whose roadmap edges are
  /// used in both directions (the PRM family); "on", "off".
  std::string symmetric_motions = "auto";
  bool verbose = false;  ///< OMPL's console output (process-global log level)
};

/// ompl::base::PlannerStatus::StatusType by name, for code that does not include OMPL (the
/// values are checked against OMPL's in ompl_plan.cpp).
enum class OmplStatus : int {
  Unknown = 0, InvalidStart, InvalidGoal, UnrecognizedGoalType, Timeout, ApproximateSolution, ExactSolution, Crash,
  Abort
};

/// The outcome of one run. Lengths are of the reference point P's path.
struct BaselineResult {
  std::string space;
  std::string planner;
  /// "solved" (exact solution), "approximate" (OMPL found only an approximate one),
  /// "no_solution" (none within the time limit), "invalid_start", "invalid_goal",
  /// "error" (an exception inside the run; detail says which), and from plan_ompl_isolated also
  /// "crashed" (the child died: a signal, e.g. an abort in OMPL) and "timeout" (the child overran
  /// time limit + margin and was killed).
  std::string status;
  std::string detail;   ///< OMPL's status text, the exception, or the signal
  /// What OMPL's benchmark log records for the run (ABORT when OMPL never answered).
  OmplStatus ompl_status = OmplStatus::Abort;
  bool solved = false;  ///< a path was returned (exact or approximate)
  bool exact = false;   ///< it reaches the goal (OMPL's EXACT_SOLUTION)
  /// The exact post-check passed: turn_in_place: validation::check_path on poses; reeds_shepp and
  /// dubins: ExactWorld::step_free between consecutive dense samples, for the robot grown by the
  /// samples' largest deviation from their chords (FootprintChecker::inflated()). Also requires the
  /// path to start at the start pose and, when exact, to end at the goal.
  bool valid_exact = false;
  std::string check_problem;  ///< why valid_exact is false (empty when true)
  double time_setup_s = 0;    ///< OMPL setup (space, planner)
  /// solve start to the first exact solution (NaN if none)
  double time_to_first_s = std::numeric_limits<double>::quiet_NaN();
  double time_total_s = 0;  ///< the whole solve() call
  double time_simplify_s = 0;
  double time_check_s = 0;  ///< the exact post-check
  /// The planner's cost of the returned path (OMPL's objective; NaN if no path).
  double cost = std::numeric_limits<double>::quiet_NaN();
  /// P's path length before simplification (NaN if no path).
  double length_raw_m = std::numeric_limits<double>::quiet_NaN();
  /// P's path length, forward plus backward (NaN if no path).
  double length_m = std::numeric_limits<double>::quiet_NaN();
  double reverse_m = 0;   ///< the part driven backward (reeds_shepp)
  int cusps = 0;          ///< switches between forward and backward driving
  double turned_rad = 0;  ///< total heading change |dtheta| along the path
  /// turn_in_place: rotations in place; reeds_shepp/dubins: maximal arcs of one turning
  /// direction and one driving direction.
  int rotations = 0;
  int ompl_states = 0;  ///< states of OMPL's (simplified) solution path
  /// reeds_shepp/dubins: dense samples along the curves (every piece end included, steps of at
  /// most post_check_step); turn_in_place: CONTRACT.md poses (rotate, drive, rotate, ...).
  std::vector<geometry::Pose> poses;
  /// (seconds since solve start, best cost) from OMPL's intermediate-solution callback (or from
  /// the solutions the planner posted), ending with the returned path's cost before
  /// simplification; costs are in the planner's objective.
  std::vector<std::pair<double, double>> progress;
  /// Validity checks during planning and simplification (the difference of the world's shared
  /// counters, so runs on one world at the same time in threads mix theirs).
  CheckStats checks;

  /// Solved, reaching the goal, and exactly valid: what a comparison should count.
  [[nodiscard]] bool success() const { return exact && valid_exact; }
};

/// Everything about a map and a robot that is built once and shared by many runs: the rasterised
/// map, the clearance field, the exact checkers (FootprintChecker). Immutable; thread-compatible.
class BaselineWorld {
 public:
  BaselineWorld(const geometry::Map& map, const geometry::Robot& robot, const CheckerOptions& options = {});
  BaselineWorld(const BaselineWorld&) = delete;
  BaselineWorld& operator=(const BaselineWorld&) = delete;
  ~BaselineWorld();

  [[nodiscard]] const geometry::Map& map() const { return map_; }
  [[nodiscard]] const geometry::Robot& robot() const { return robot_; }
  [[nodiscard]] const FootprintChecker& checker() const { return *checker_; }
  [[nodiscard]] const validation::ExactWorld& exact() const { return checker_->exact(); }
  [[nodiscard]] const geometry::BlockedGrid& grid() const { return checker_->grid(); }

 private:
  geometry::Map map_;
  geometry::Robot robot_;
  std::unique_ptr<FootprintChecker> checker_;
};

/// The planner names accepted by BaselineOptions::planner (OMPL's class names).
[[nodiscard]] const std::vector<std::string>& planner_names();
/// "reeds_shepp", "dubins", "turn_in_place".
[[nodiscard]] const std::vector<std::string>& space_names();
/// Throws geometry::InputError (source "baseline options", the option, the problem) for an
/// unknown space or planner, or a value out of range. Parameters are checked when the planner
/// exists (inside plan_ompl).
void check_options(const BaselineOptions& options);

/// One OMPL run. Throws InputError for bad options (check_options, unknown params); planning
/// outcomes are in the result's status. Not isolated: an abort inside OMPL ends the process.
[[nodiscard]] BaselineResult plan_ompl(const BaselineWorld& world, const geometry::Pose& start,
                                       const geometry::Pose& goal, const BaselineOptions& options);
/// The same, building the world for this one run.
[[nodiscard]] BaselineResult plan_ompl(const geometry::Map& map, const geometry::Robot& robot,
                                       const geometry::Pose& start, const geometry::Pose& goal,
                                       const BaselineOptions& options);

struct IsolationOptions {
  /// The child is killed after time_limit_s + simplify_time_s + margin_s (status "timeout").
  double margin_s = 3.0;
};
/// plan_ompl in a forked child process (isolate.hpp): an abort or crash inside OMPL becomes status
/// "crashed", an overrun "timeout", and the caller goes on. Options are checked in the caller
/// first (InputError as for plan_ompl; an unknown planner parameter is reported by the child as
/// status "error"). The world is built before the fork and shared copy-on-write.
[[nodiscard]] BaselineResult plan_ompl_isolated(const BaselineWorld& world, const geometry::Pose& start,
                                                const geometry::Pose& goal, const BaselineOptions& options,
                                                const IsolationOptions& isolation = {});
[[nodiscard]] BaselineResult plan_ompl_isolated(const geometry::Map& map, const geometry::Robot& robot,
                                                const geometry::Pose& start, const geometry::Pose& goal,
                                                const BaselineOptions& options,
                                                const IsolationOptions& isolation = {});

/// A result as one line of JSON (non-finite numbers as null) and back; what the isolated child
/// sends its parent. from_json throws std::runtime_error on malformed text.
[[nodiscard]] std::string to_json(const BaselineResult& result);
[[nodiscard]] BaselineResult result_from_json(const std::string& text);

/// The result as a CONTRACT.md path file ("mvnplan-path/1"; status "solved" when success(),
/// else "no_path" with no poses), with the run's numbers under "stats". Only for turn_in_place
/// results, whose poses are CONTRACT poses: throws std::invalid_argument otherwise.
[[nodiscard]] std::string contract_path_json(const BaselineResult& result);

}  // namespace mvnplan::baselines
