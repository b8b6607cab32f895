// The OMPL side of the baselines: state spaces, validity and motion checkers on the exact
// footprint, one planning run, and the geometry of its path (lengths, cusps, CONTRACT poses,
// dense samples) with the exact post-check. docs/baselines.md explains the choices.
#include <ompl/base/MotionValidator.h>
#include <ompl/base/Planner.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/util/Console.h>
#include <ompl/util/Exception.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "mvnplan/baselines/baselines.hpp"
#include "mvnplan/baselines/isolate.hpp"
#include "mvnplan/baselines/turn_in_place.hpp"
#include "mvnplan/geometry/error.hpp"
#include "mvnplan/geometry/sectors.hpp"
#include "ompl_planners.hpp"

// OmplStatus (baselines.hpp) names OMPL's status values.
static_assert(static_cast<int>(mvnplan::baselines::OmplStatus::InvalidStart) == ompl::base::PlannerStatus::INVALID_START);
static_assert(static_cast<int>(mvnplan::baselines::OmplStatus::Timeout) == ompl::base::PlannerStatus::TIMEOUT);
static_assert(static_cast<int>(mvnplan::baselines::OmplStatus::ExactSolution) == ompl::base::PlannerStatus::EXACT_SOLUTION);
static_assert(static_cast<int>(mvnplan::baselines::OmplStatus::Crash) == ompl::base::PlannerStatus::CRASH);
static_assert(static_cast<int>(mvnplan::baselines::OmplStatus::Abort) == ompl::base::PlannerStatus::ABORT);

namespace mvnplan::baselines {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using geometry::Pose;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kEndTolerance = 1e-6;  // m and rad: "the path ends at the goal"

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

Pose pose_of(const ob::State* s) {
  const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
  return {se2->getX(), se2->getY(), se2->getYaw()};
}

// OMPL's SO(2) holds [-pi, pi); CONTRACT.md headings are in (-pi, pi].
void set_pose(ob::State* s, const Pose& p) {
  auto* se2 = s->as<ob::SE2StateSpace::StateType>();
  se2->setXY(p.x, p.y);
  const double theta = geometry::wrap_angle(p.theta);
  se2->setYaw(theta >= std::numbers::pi ? -std::numbers::pi : theta);
}

// The (x, y) bounds of an SE(2) space on the map.
ob::RealVectorBounds map_bounds(const geometry::Map& map) {
  const geometry::Bounds& b = map.bounds();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, b.xmin);
  bounds.setLow(1, b.ymin);
  bounds.setHigh(0, b.xmax);
  bounds.setHigh(1, b.ymax);
  return bounds;
}

// ---- Spaces and checkers ---------------------------------------------------------------------

/// SE(2) with the turn-in-place motions of turn_in_place.hpp: distance is the motion's cost,
/// interpolation follows the motion (so a prefix of a motion is again a motion).
class TurnInPlaceSpace final : public ob::SE2StateSpace {
 public:
  explicit TurnInPlaceSpace(double rotation_weight) : weight_(rotation_weight) { setName("TurnInPlace"); }
  double distance(const ob::State* a, const ob::State* b) const override {
    return tip::cost(pose_of(a), pose_of(b), weight_);
  }
  void interpolate(const ob::State* from, const ob::State* to, double t, ob::State* out) const override {
    if (t >= 1) {
      copyState(out, to);
      return;
    }
    set_pose(out, tip::interpolate(pose_of(from), pose_of(to), t, weight_));
  }
  bool isMetricSpace() const override { return false; }
  bool hasSymmetricDistance() const override { return false; }
  bool hasSymmetricInterpolate() const override { return false; }
  void sanityChecks() const override {}  // not a metric: the generic checks do not apply
  [[nodiscard]] double weight() const { return weight_; }

 private:
  double weight_;
};

/// A state is valid when its footprint is free (clearance field, else exact).
class FootprintValidity final : public ob::StateValidityChecker {
 public:
  FootprintValidity(const ob::SpaceInformationPtr& si, const FootprintChecker& checker)
      : ob::StateValidityChecker(si), checker_(checker) {}
  bool isValid(const ob::State* s) const override {
    return si_->satisfiesBounds(s) && checker_.pose_free(pose_of(s));
  }

 private:
  const FootprintChecker& checker_;
};

/// turn_in_place motions, checked as continuous sweeps (turn_in_place.hpp motion_free).
class TurnInPlaceMotions final : public ob::MotionValidator {
 public:
  TurnInPlaceMotions(const ob::SpaceInformationPtr& si, const FootprintChecker& checker, double weight,
                     bool both_ways)
      : ob::MotionValidator(si), checker_(checker), weight_(weight), both_ways_(both_ways) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = free(pose_of(s1), pose_of(s2));
    ok ? ++valid_ : ++invalid_;
    return ok;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(s1, s2)) return true;
    // Prefixes of a motion are motions; bisect for the longest free one.
    const Pose a = pose_of(s1), b = pose_of(s2);
    double lo = 0, hi = 1;
    for (int k = 0; k < 10; ++k) {
      const double mid = (lo + hi) / 2;
      (free(a, tip::interpolate(a, b, mid, weight_)) ? lo : hi) = mid;
    }
    if (last_valid.first != nullptr) {
      if (lo == 0) {
        si_->copyState(last_valid.first, s1);
      } else {
        set_pose(last_valid.first, tip::interpolate(a, b, lo, weight_));
      }
    }
    last_valid.second = lo;
    return false;
  }

 private:
  bool free(const Pose& a, const Pose& b) const {
    return tip::motion_free(checker_, a, b) && (!both_ways_ || tip::motion_free(checker_, b, a));
  }
  const FootprintChecker& checker_;
  double weight_;
  bool both_ways_;
};

}  // namespace

std::shared_ptr<ob::SpaceInformation> tip::space_information(const BaselineWorld& world, double rotation_weight,
                                                             bool both_ways) {
  if (!(rotation_weight > 0)) throw std::invalid_argument("turn_in_place: rotation_weight must be positive");
  auto space = std::make_shared<TurnInPlaceSpace>(rotation_weight);
  space->setBounds(map_bounds(world.map()));
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<FootprintValidity>(si, world.checker()));
  si->setMotionValidator(std::make_shared<TurnInPlaceMotions>(si, world.checker(), rotation_weight, both_ways));
  si->setup();
  return si;
}

namespace {

// ---- Progress ---------------------------------------------------------------------------------

/// (time, best cost) of a run, from the intermediate-solution callback, the solutions the planner
/// posts to the problem definition, and its "best cost" progress property (polled). Thread-safe
/// (PRM checks for solutions in a second thread that evaluates the termination condition too).
class Progress {
 public:
  explicit Progress(Clock::time_point t0) : t0_(t0) {}
  void add(double cost) {
    const double t = seconds_since(t0_);
    const std::lock_guard lock(mutex_);
    if (!std::isfinite(cost)) return;
    if (std::isnan(first_)) first_ = t;
    if (points_.empty() || cost < points_.back().second) points_.emplace_back(t, cost);
  }
  void poll(const ob::ProblemDefinition& pdef, const ob::Planner& planner) {
    const double t = seconds_since(t0_);
    {
      const std::lock_guard lock(mutex_);
      if (t - last_poll_ < 1e-3) return;
      last_poll_ = t;
    }
    const size_t count = pdef.getSolutionCount();
    bool fresh = false;
    {
      const std::lock_guard lock(mutex_);
      fresh = count != solutions_seen_;
      solutions_seen_ = count;
    }
    if (fresh && pdef.hasExactSolution()) {
      const auto solutions = pdef.getSolutions();
      if (!solutions.empty() && !solutions.front().approximate_) add(solutions.front().cost_.value());
    }
    const auto& props = planner.getPlannerProgressProperties();
    const auto it = props.find("best cost REAL");
    if (it != props.end()) {
      try {
        add(std::stod(it->second()));
      } catch (const std::exception&) {
        // "inf" before the first solution on some libcs, or no number at all: nothing to record
      }
    }
  }
  [[nodiscard]] double first() const {
    const std::lock_guard lock(mutex_);
    return first_;
  }
  [[nodiscard]] std::vector<std::pair<double, double>> points() const {
    const std::lock_guard lock(mutex_);
    return points_;
  }

 private:
  Clock::time_point t0_;
  mutable std::mutex mutex_;
  std::vector<std::pair<double, double>> points_;
  double first_ = kNaN;
  double last_poll_ = -1;
  size_t solutions_seen_ = 0;
};

// ---- Path geometry ----------------------------------------------------------------------------

/// One piece of a curve: an arc ('L', 'R') or a straight ('S'), signed length (negative:
/// backward), in metres.
struct Piece {
  char type = 'S';
  double length = 0;
};

/// The pieces of the Reeds-Shepp or Dubins curve between two states, and the normalised length
/// that OMPL's interpolate() parametrises by.
struct Curve {
  std::vector<Piece> pieces;
  std::vector<double> normalised;  // |length| / rho per piece
  double total_normalised = 0;
};

Curve curve_between(const ob::StateSpace& space, const std::string& kind, const ob::State* a,
                    const ob::State* b, double rho) {
  Curve c;
  const auto add = [&](char type, double normalised_signed) {
    c.pieces.push_back({type, normalised_signed * rho});
    c.normalised.push_back(std::abs(normalised_signed));
    c.total_normalised += std::abs(normalised_signed);
  };
  if (kind == "reeds_shepp") {
    const auto path = space.as<ob::ReedsSheppStateSpace>()->reedsShepp(a, b);
    for (int k = 0; k < 5; ++k) {
      const auto type = path.type_[k];
      if (type == ob::ReedsSheppStateSpace::RS_NOP) break;
      add(type == ob::ReedsSheppStateSpace::RS_LEFT    ? 'L'
          : type == ob::ReedsSheppStateSpace::RS_RIGHT ? 'R'
                                                       : 'S',
          path.length_[k]);
    }
  } else {
    const auto path = space.as<ob::DubinsStateSpace>()->dubins(a, b);
    for (int k = 0; k < 3; ++k) {
      const auto type = path.type_[k];
      add(type == ob::DubinsStateSpace::DUBINS_LEFT    ? 'L'
          : type == ob::DubinsStateSpace::DUBINS_RIGHT ? 'R'
                                                       : 'S',
          path.length_[k]);
    }
  }
  return c;
}

/// Walks the curve from a to b (a excluded): every piece end, and steps of at most `arc_step` on
/// arcs and `straight_step` on straights. f(t, pose, step_length) sees each sample in order (t the
/// fraction of the curve, the last one b's own state) and may stop the walk by returning false;
/// walk_curve then returns false.
template <class F>
bool walk_curve(const ob::StateSpace& space, const std::string& kind, const ob::State* a, const ob::State* b,
                const Curve& c, double arc_step, double straight_step, ob::State* scratch, F&& f) {
  bool first_time = true;
  ob::ReedsSheppStateSpace::ReedsSheppPath rs_path;
  ob::DubinsStateSpace::DubinsPath dubins_path;
  const auto at = [&](double t) {
    if (kind == "reeds_shepp") {
      space.as<ob::ReedsSheppStateSpace>()->interpolate(a, b, t, first_time, rs_path, scratch);
    } else {
      space.as<ob::DubinsStateSpace>()->interpolate(a, b, t, first_time, dubins_path, scratch);
    }
    Pose p = pose_of(scratch);
    p.theta = geometry::wrap_angle(p.theta);
    return p;
  };
  Pose end = pose_of(b);
  end.theta = geometry::wrap_angle(end.theta);
  size_t last = c.pieces.size();
  while (last > 0 && c.normalised[last - 1] <= 0) --last;
  if (last == 0) return f(1.0, end, 0.0);
  double done = 0;
  for (size_t k = 0; k < last; ++k) {
    if (c.normalised[k] <= 0) continue;
    const double len = std::abs(c.pieces[k].length);
    const double step = c.pieces[k].type == 'S' ? straight_step : arc_step;
    const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
    for (int i = 1; i <= n; ++i) {
      const bool final = k + 1 == last && i == n;
      const double t = final ? 1.0 : std::min(1.0, (done + c.normalised[k] * i / n) / c.total_normalised);
      // The final sample is OMPL's state itself, not the integrated one (they differ by rounding).
      if (!f(t, final ? end : at(t), len / n)) return false;
    }
    done += c.normalised[k];
  }
  return true;
}

/// The arc step of the swept check and the post-check: an arc of radius rho and length l leaves
/// its chord by at most l^2 / (8 rho), which must stay within the checker's inflation.
double arc_step_for(const FootprintChecker& checker, const BaselineOptions& options) {
  return std::min(options.post_check_step,
                  std::sqrt(8 * options.turning_radius * checker.inflation()) * (1 - 1e-9));
}

/// reeds_shepp and dubins motions checked as sweeps (BaselineOptions::motion_check "swept").
class CurveMotions final : public ob::MotionValidator {
 public:
  CurveMotions(const ob::SpaceInformationPtr& si, const FootprintChecker& checker, std::string kind,
               const BaselineOptions& options)
      : ob::MotionValidator(si),
        checker_(checker),
        kind_(std::move(kind)),
        rho_(options.turning_radius),
        arc_step_(arc_step_for(checker, options)),
        straight_step_(options.post_check_step) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    double t = 0;
    const bool ok = check(s1, s2, t);
    ok ? ++valid_ : ++invalid_;
    return ok;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    double t = 0;
    const bool ok = check(s1, s2, t);
    ok ? ++valid_ : ++invalid_;
    if (!ok) {
      if (last_valid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, t, last_valid.first);
      last_valid.second = t;
    }
    return ok;
  }

 private:
  // t: the curve fraction of the last sample reached safely.
  bool check(const ob::State* s1, const ob::State* s2, double& t_ok) const {
    const ob::StateSpace& space = *si_->getStateSpace();
    const Curve c = curve_between(space, kind_, s1, s2, rho_);
    ob::State* scratch = si_->allocState();
    Pose first = pose_of(s1);
    first.theta = geometry::wrap_angle(first.theta);
    CurveSweep sweep(checker_, first, 1 / rho_);
    t_ok = 0;
    const bool ok = walk_curve(space, kind_, s1, s2, c, arc_step_, straight_step_, scratch,
                               [&](double t, const Pose& p, double step) {
                                 if (!sweep.step(p, step)) return false;
                                 t_ok = t;
                                 return true;
                               });
    si_->freeState(scratch);
    return ok;
  }

  const FootprintChecker& checker_;
  std::string kind_;
  double rho_;
  double arc_step_;
  double straight_step_;
};

bool near_pose(const Pose& a, const Pose& b) {
  return std::hypot(a.x - b.x, a.y - b.y) <= kEndTolerance &&
         std::abs(geometry::wrap_angle(a.theta - b.theta)) <= kEndTolerance;
}

std::vector<Pose> states_of(const og::PathGeometric& path) {
  std::vector<Pose> v;
  for (size_t i = 0; i < path.getStateCount(); ++i)
    v.push_back(pose_of(path.getState(static_cast<unsigned>(i))));
  return v;
}

double p_length(const std::string& kind, const ob::StateSpace& space, const og::PathGeometric& path,
                double rho) {
  double len = 0;
  for (size_t i = 0; i + 1 < path.getStateCount(); ++i) {
    if (kind == "turn_in_place") {
      const Pose a = pose_of(path.getState(static_cast<unsigned>(i))),
                 b = pose_of(path.getState(static_cast<unsigned>(i + 1)));
      len += std::hypot(b.x - a.x, b.y - a.y);
    } else {
      for (const Piece& p : curve_between(space, kind, path.getState(static_cast<unsigned>(i)),
                                          path.getState(static_cast<unsigned>(i + 1)), rho)
                                .pieces) {
        len += std::abs(p.length);
      }
    }
  }
  return len;
}

/// Lengths, turns, cusps and the exact post-check of the final path.
void describe_path(const BaselineWorld& world, const std::string& kind, const ob::StateSpace& space,
                   const og::PathGeometric& path, const Pose& start, const Pose& goal,
                   const BaselineOptions& options, BaselineResult& r) {
  const auto t0 = Clock::now();
  r.ompl_states = static_cast<int>(path.getStateCount());
  r.length_m = 0;
  r.reverse_m = 0;
  r.turned_rad = 0;
  r.rotations = 0;
  r.cusps = 0;
  const auto fail = [&](std::string why) {
    r.valid_exact = false;
    if (r.check_problem.empty()) r.check_problem = std::move(why);
  };
  r.valid_exact = true;
  if (kind == "turn_in_place") {
    r.poses = tip::to_contract(states_of(path));
    for (size_t i = 0; i + 1 < r.poses.size(); ++i) {
      const Pose& a = r.poses[i];
      const Pose& b = r.poses[i + 1];
      const double d = std::hypot(b.x - a.x, b.y - a.y);
      if (d > 1e-6) {
        r.length_m += d;
      } else {
        const double turn = std::abs(geometry::wrap_angle(b.theta - a.theta));
        if (turn > 1e-6) {
          r.turned_rad += turn;
          ++r.rotations;
        }
      }
    }
    const validation::PathReport report = validation::check_path(world.exact(), r.poses);
    if (!report.valid) fail("check_path: " + report.problem);
  } else {
    const double rho = options.turning_radius;
    const double arc_step = arc_step_for(world.checker(), options);
    r.poses.clear();
    r.poses.push_back(pose_of(path.getState(0)));
    r.poses.back().theta = geometry::wrap_angle(r.poses.back().theta);
    std::vector<Piece> all;
    ob::State* scratch = space.allocState();
    for (size_t i = 0; i + 1 < path.getStateCount(); ++i) {
      const ob::State* a = path.getState(static_cast<unsigned>(i));
      const ob::State* b = path.getState(static_cast<unsigned>(i + 1));
      const Curve c = curve_between(space, kind, a, b, rho);
      for (const Piece& p : c.pieces) {
        if (std::abs(p.length) > 1e-9) all.push_back(p);
      }
      walk_curve(space, kind, a, b, c, arc_step, options.post_check_step, scratch,
                 [&](double, const Pose& p, double) {
                   r.poses.push_back(p);
                   return true;
                 });
    }
    space.freeState(scratch);
    for (size_t k = 0; k < all.size(); ++k) {
      const Piece& p = all[k];
      r.length_m += std::abs(p.length);
      if (p.length < 0) r.reverse_m += -p.length;
      if (p.type != 'S') {
        r.turned_rad += std::abs(p.length) / rho;
        const bool continues =
            k > 0 && all[k - 1].type == p.type && (all[k - 1].length < 0) == (p.length < 0);
        if (!continues) ++r.rotations;
      }
      if (k > 0 && (all[k - 1].length < 0) != (p.length < 0)) ++r.cusps;
    }
    // The sweep between consecutive samples: each sample step lies on one piece, within the
    // checker's inflation of its chord, so the hull check for the grown robot holds the motion.
    const validation::ExactWorld& grown = world.checker().inflated();
    if (!grown.pose_free(r.poses.front())) fail("the start pose collides");
    for (size_t i = 0; i + 1 < r.poses.size() && r.valid_exact; ++i) {
      if (!grown.step_free(r.poses[i], r.poses[i + 1])) {
        fail("the motion between samples " + std::to_string(i) + " and " + std::to_string(i + 1) +
             " collides");
      }
    }
  }
  if (r.poses.empty() || !near_pose(r.poses.front(), start))
    fail("the path does not start at the start pose");
  if (r.exact && (r.poses.empty() || !near_pose(r.poses.back(), goal)))
    fail("the path does not end at the goal");
  r.time_check_s = seconds_since(t0);
}

CheckStats minus(const CheckStats& a, const CheckStats& b) {
  return {a.poses - b.poses,         a.poses_fast - b.poses_fast,
          a.rotations - b.rotations, a.rotations_fast - b.rotations_fast,
          a.drives - b.drives,       a.drives_fast - b.drives_fast,
          a.steps - b.steps,         a.steps_fast - b.steps_fast};
}

void bad_option(const std::string& place, const std::string& problem) {
  throw geometry::InputError("baseline options", place, problem);
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

// ---- Public functions ---------------------------------------------------------------------------

const std::vector<std::string>& space_names() {
  static const std::vector<std::string> names = {"reeds_shepp", "dubins", "turn_in_place"};
  return names;
}

void check_options(const BaselineOptions& o) {
  const auto& spaces = space_names();
  if (std::find(spaces.begin(), spaces.end(), o.space) == spaces.end()) {
    bad_option("space", "unknown space '" + o.space + "' (known: " + joined(spaces) + ")");
  }
  const auto& planners = planner_names();
  if (std::find(planners.begin(), planners.end(), o.planner) == planners.end()) {
    bad_option("planner", "unknown planner '" + o.planner + "' (known: " + joined(planners) + ")");
  }
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(o.turning_radius)) bad_option("turning_radius", "must be a positive finite number");
  if (!positive(o.rotation_weight)) bad_option("rotation_weight", "must be a positive finite number");
  if (!positive(o.time_limit_s)) bad_option("time_limit_s", "must be a positive finite number");
  if (o.seed < 1 || o.seed > 0xffffffffULL) bad_option("seed", "must be in 1 .. 4294967295");
  if (!positive(o.motion_resolution)) bad_option("motion_resolution", "must be a positive finite number");
  if (!(std::isfinite(o.simplify_time_s) && o.simplify_time_s >= 0))
    bad_option("simplify_time_s", "must be >= 0");
  if (!(std::isfinite(o.cost_threshold) && o.cost_threshold >= 0))
    bad_option("cost_threshold", "must be >= 0");
  if (!positive(o.post_check_step)) bad_option("post_check_step", "must be a positive finite number");
  if (o.motion_check != "swept" && o.motion_check != "discrete") {
    bad_option("motion_check", "must be swept or discrete, got '" + o.motion_check + "'");
  }
  if (o.symmetric_motions != "auto" && o.symmetric_motions != "on" && o.symmetric_motions != "off") {
    bad_option("symmetric_motions", "must be auto, on or off, got '" + o.symmetric_motions + "'");
  }
}

BaselineWorld::BaselineWorld(const geometry::Map& map, const geometry::Robot& robot,
                             const CheckerOptions& options)
    : map_(map), robot_(robot) {
  if (!(std::isfinite(options.inflation) && options.inflation > 0)) {
    throw geometry::InputError("baseline options", "inflation", "must be a positive finite number");
  }
  checker_ = std::make_unique<FootprintChecker>(map, robot, options);
}

BaselineWorld::~BaselineWorld() = default;

BaselineResult plan_ompl(const geometry::Map& map, const geometry::Robot& robot, const Pose& start,
                         const Pose& goal, const BaselineOptions& options) {
  check_options(options);
  const BaselineWorld world(map, robot);
  return plan_ompl(world, start, goal, options);
}

BaselineResult plan_ompl(const BaselineWorld& world, const Pose& start, const Pose& goal,
                         const BaselineOptions& options) {
  check_options(options);
  BaselineResult r;
  r.space = options.space;
  r.planner = options.planner;
  const FootprintChecker& checker = world.checker();
  const CheckStats stats_before = checker.stats();
  if (!checker.pose_free(start)) {
    r.status = "invalid_start";
    r.ompl_status = OmplStatus::InvalidStart;
    r.detail = "the start pose collides";
    return r;
  }
  if (!checker.pose_free(goal)) {
    r.status = "invalid_goal";
    r.ompl_status = OmplStatus::InvalidGoal;
    r.detail = "the goal pose collides";
    return r;
  }

  ompl::msg::setLogLevel(options.verbose ? ompl::msg::LOG_INFO : ompl::msg::LOG_NONE);
  // Before any OMPL object (each RNG takes its seed from the generator this resets).
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(options.seed));

  const auto t_setup = Clock::now();
  const std::string& kind = options.space;
  const double rho = options.turning_radius;
  ob::StateSpacePtr space;
  if (kind == "reeds_shepp") {
    space = std::make_shared<ob::ReedsSheppStateSpace>(rho);
  } else if (kind == "dubins") {
    space = std::make_shared<ob::DubinsStateSpace>(rho, false);
  } else {
    space = std::make_shared<TurnInPlaceSpace>(options.rotation_weight);
  }
  space->as<ob::SE2StateSpace>()->setBounds(map_bounds(world.map()));

  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<FootprintValidity>(si, checker));
  if (kind == "turn_in_place") {
    const bool both_ways = options.symmetric_motions == "on" || (options.symmetric_motions == "auto" &&
                                                                 detail::undirected_planner(options.planner));
    si->setMotionValidator(
        std::make_shared<TurnInPlaceMotions>(si, checker, options.rotation_weight, both_ways));
  } else if (options.motion_check == "swept") {
    si->setMotionValidator(std::make_shared<CurveMotions>(si, checker, kind, options));
  } else {
    if (kind == "reeds_shepp") {
      si->setMotionValidator(std::make_shared<ob::ReedsSheppMotionValidator>(si));
    } else {
      si->setMotionValidator(std::make_shared<ob::DubinsMotionValidator>(si));
    }
    // OMPL checks states every (resolution * maximum extent) of curve length; choose it so that no
    // footprint point moves more than motion_resolution between two checked states: a point at
    // distance d from P moves at most (1 + d / rho) per metre of P's curve.
    const double spacing = options.motion_resolution / (1 + world.robot().radius() / rho);
    si->setStateValidityCheckingResolution(std::min(0.5, spacing / space->getMaximumExtent()));
  }
  si->setup();

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> s(space), g(space);
  set_pose(s.get(), {start.x, start.y, geometry::wrap_angle(start.theta)});
  set_pose(g.get(), {goal.x, goal.y, geometry::wrap_angle(goal.theta)});
  pdef->setStartAndGoalStates(s, g);
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  if (options.cost_threshold > 0) objective->setCostThreshold(ob::Cost(options.cost_threshold));
  pdef->setOptimizationObjective(objective);

  ob::PlannerPtr planner = detail::make_planner(options.planner, si);
  for (const auto& [key, value] : options.params) {
    if (!planner->params().hasParam(key)) {
      std::vector<std::string> known;
      planner->params().getParamNames(known);
      bad_option("params." + key,
                 "not a parameter of " + options.planner + " (known: " + joined(known) + ")");
    }
    bool accepted = false;
    std::string why;
    try {
      accepted = planner->params().setParam(key, value);
    } catch (const std::exception& e) {  // OMPL's conversion of the value throws
      why = std::string(": ") + e.what();
    }
    if (!accepted) bad_option("params." + key, "value '" + value + "' refused by " + options.planner + why);
  }
  planner->setProblemDefinition(pdef);
  planner->setup();
  r.time_setup_s = seconds_since(t_setup);

  // ---- Solve ----
  const auto t0 = Clock::now();
  Progress progress(t0);
  pdef->setIntermediateSolutionCallback([&progress](const ob::Planner*, const std::vector<const ob::State*>&,
                                                    const ob::Cost cost) { progress.add(cost.value()); });
  const double limit = options.time_limit_s;
  const ob::Planner& planner_ref = *planner;
  const ob::PlannerTerminationCondition ptc([&]() {
    progress.poll(*pdef, planner_ref);
    return seconds_since(t0) >= limit;
  });
  ob::PlannerStatus status;
  try {
    status = planner->solve(ptc);
  } catch (const ompl::Exception& e) {
    r.status = "error";
    r.detail = std::string("OMPL: ") + e.what();
    r.time_total_s = seconds_since(t0);
    return r;
  }
  r.time_total_s = seconds_since(t0);
  r.detail = status.asString();

  if (!pdef->hasSolution()) {
    switch (ob::PlannerStatus::StatusType(status)) {
      case ob::PlannerStatus::INVALID_START:
        r.status = "invalid_start";
        r.ompl_status = OmplStatus::InvalidStart;
        break;
      case ob::PlannerStatus::INVALID_GOAL:
        r.status = "invalid_goal";
        r.ompl_status = OmplStatus::InvalidGoal;
        break;
      case ob::PlannerStatus::TIMEOUT:
      case ob::PlannerStatus::APPROXIMATE_SOLUTION:
      case ob::PlannerStatus::EXACT_SOLUTION:
        r.status = "no_solution";
        r.ompl_status = OmplStatus::Timeout;
        break;
      default:
        r.status = "error";
        break;
    }
    r.checks = minus(checker.stats(), stats_before);
    return r;
  }
  r.solved = true;
  r.exact = pdef->hasExactSolution();
  r.status = r.exact ? "solved" : "approximate";
  r.ompl_status = r.exact ? OmplStatus::ExactSolution : OmplStatus::ApproximateSolution;
  og::PathGeometric path(*pdef->getSolutionPath()->as<og::PathGeometric>());
  r.length_raw_m = p_length(kind, *space, path, rho);
  const double raw_cost = path.cost(objective).value();
  r.progress = progress.points();
  if (r.exact) {
    r.time_to_first_s = std::isnan(progress.first()) ? r.time_total_s : progress.first();
    if (r.progress.empty() || raw_cost < r.progress.back().second)
      r.progress.emplace_back(r.time_total_s, raw_cost);
  }

  if (options.simplify && options.simplify_time_s > 0) {
    const auto ts = Clock::now();
    og::PathSimplifier simplifier(si, pdef->getGoal(), objective);
    simplifier.simplify(path, options.simplify_time_s);
    // simplify() shortcuts only in metric spaces; Dubins and turn_in_place are not metric, but
    // shortcutPath checks each shortcut forward (from the earlier to the later state), so it is
    // sound there too.
    if (!space->isMetricSpace()) {
      for (int round = 0; round < 10 && seconds_since(ts) < options.simplify_time_s; ++round) {
        const bool shortened = simplifier.shortcutPath(path);
        const bool reduced = simplifier.reduceVertices(path);
        if (!shortened && !reduced) break;
      }
    }
    r.time_simplify_s = seconds_since(ts);
  }
  r.cost = path.cost(objective).value();
  r.checks = minus(checker.stats(), stats_before);
  describe_path(world, kind, *space, path, start, goal, options, r);
  return r;
}

BaselineResult plan_ompl_isolated(const BaselineWorld& world, const Pose& start, const Pose& goal,
                                  const BaselineOptions& options, const IsolationOptions& isolation) {
  check_options(options);
  const double timeout = options.time_limit_s + options.simplify_time_s + std::max(0.0, isolation.margin_s);
  BaselineResult r = run_isolated([&]() { return plan_ompl(world, start, goal, options); }, timeout);
  if (r.space.empty()) r.space = options.space;
  if (r.planner.empty()) r.planner = options.planner;
  return r;
}

BaselineResult plan_ompl_isolated(const geometry::Map& map, const geometry::Robot& robot, const Pose& start,
                                  const Pose& goal, const BaselineOptions& options,
                                  const IsolationOptions& isolation) {
  check_options(options);
  const BaselineWorld world(map, robot);
  return plan_ompl_isolated(world, start, goal, options, isolation);
}

}  // namespace mvnplan::baselines
