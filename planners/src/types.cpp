#include <cmath>
#include <stdexcept>
#include <string>

#include "mvnplan/cspace/frame.hpp"
#include "mvnplan/planners/planners.hpp"

namespace mvnplan::planners {

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::Solved: return "solved";
    case PlanStatus::NoPath: return "no_path";
    case PlanStatus::Incomplete: return "incomplete";
    case PlanStatus::StartInvalid: return "start_invalid";
    case PlanStatus::GoalInvalid: return "goal_invalid";
    case PlanStatus::Timeout: return "timeout";
  }
  return "?";
}

StopCondition StopCondition::after_seconds(double seconds) {
  StopCondition stop;
  if (seconds > 0 && std::isfinite(seconds)) {
    stop.deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  }
  return stop;
}

const char* planner_name(PlannerKind kind) {
  switch (kind) {
    case PlannerKind::Mvn: return "mvn";
    case PlannerKind::MvnRefine: return "mvn+refine";
    case PlannerKind::TurnPoints: return "turn-points";
    case PlannerKind::TurnPointsMvn: return "turn-points+mvn";
    case PlannerKind::TurnPointsMvnRefine: return "turn-points+mvn+refine";
    case PlannerKind::MvnHolonomic: return "mvn-holonomic";
  }
  return "?";
}

std::optional<PlannerKind> planner_from_name(std::string_view name) {
  for (PlannerKind k : {PlannerKind::Mvn, PlannerKind::MvnRefine, PlannerKind::TurnPoints, PlannerKind::TurnPointsMvn,
                        PlannerKind::TurnPointsMvnRefine, PlannerKind::MvnHolonomic}) {
    if (name == planner_name(k)) return k;
  }
  return std::nullopt;
}

void measure_path(const std::vector<Pose>& poses, PlanStats& stats) {
  stats.rotations = 0;
  stats.rotation_rad = 0;
  stats.length_m = 0;
  stats.drives = 0;
  bool turning = false;
  for (size_t k = 0; k + 1 < poses.size(); ++k) {
    const Pose& a = poses[k];
    const Pose& b = poses[k + 1];
    if (classify_motion(a, b) == MotionKind::Rotation) {
      const double d = std::abs(cspace::GridFrame::wrap(b.theta - a.theta));
      stats.rotation_rad += d;
      if (d > 0 && !turning) ++stats.rotations;
      turning = turning || d > 0;
    } else {
      stats.length_m += std::hypot(b.x - a.x, b.y - a.y);
      ++stats.drives;
      turning = false;
    }
  }
}

namespace {
bool set_limit(SearchLimits& limits, std::string_view name, double value) {
  if (name == "heuristic_weight") {
    if (!(value >= 1) || !(value <= 100)) throw std::invalid_argument("planners: heuristic_weight must be in [1, 100]");
    limits.heuristic_weight = value;
    return true;
  }
  if (name == "max_theta_returns") {
    if (!(value >= 0 && value <= 64) || value != std::floor(value)) {
      throw std::invalid_argument("planners: max_theta_returns must be an integer in [0, 64]");
    }
    limits.max_theta_returns = static_cast<size_t>(value);
    return true;
  }
  if (name != "max_expansions" && name != "max_windows_per_code") return false;
  if (!(value >= 1) || !std::isfinite(value) || value > 1e12) {
    throw std::invalid_argument("planners: " + std::string(name) + " must be at least 1");
  }
  (name == "max_expansions" ? limits.max_expansions : limits.max_windows_per_code) = static_cast<size_t>(value);
  return true;
}
}  // namespace

namespace {
bool set_flag(bool& flag, std::string_view name, double value) {
  if (value != 0 && value != 1) throw std::invalid_argument("planners: " + std::string(name) + " must be 0 or 1");
  flag = value == 1;
  return true;
}
}  // namespace

bool set_parameter(MvnOptions& options, std::string_view name, double value) {
  if (name == "rotation_weight" || name == "turn_cost") {
    if (!(value >= 0) || !std::isfinite(value)) {
      throw std::invalid_argument("planners: " + std::string(name) + " must be a finite number >= 0");
    }
    (name == "rotation_weight" ? options.rotation_weight : options.turn_cost) = value;
    return true;
  }
  if (name == "turn_radius") {
    if (!(value >= 1) || !std::isfinite(value)) throw std::invalid_argument("planners: turn_radius must be >= 1");
    options.turn_radius = value;
    return true;
  }
  if (name == "turn_points") return set_flag(options.turn_points, name, value);
  if (name == "jumps") return set_flag(options.jumps, name, value);
  if (name == "smooth") return set_flag(options.smooth, name, value);
  return set_limit(options.limits, name, value);
}

bool set_parameter(HolonomicOptions& options, std::string_view name, double value) {
  if (name == "smooth") return set_flag(options.smooth, name, value);
  return set_limit(options.limits, name, value);
}

}  // namespace mvnplan::planners
