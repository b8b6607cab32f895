#include <cmath>
#include <string>

#include "mvnplan/cspace/frame.hpp"
#include "mvnplan/planners/planners.hpp"

namespace mvnplan::planners {

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::Solved: return "solved";
    case PlanStatus::NoPath: return "no_path";
    case PlanStatus::Incomplete: return "incomplete";
    case PlanStatus::InvalidStart: return "invalid_start";
    case PlanStatus::InvalidGoal: return "invalid_goal";
    case PlanStatus::Timeout: return "timeout";
    case PlanStatus::Approximate: return "approximate";
    case PlanStatus::InvalidPath: return "invalid";
    case PlanStatus::Crashed: return "crashed";
    case PlanStatus::Error: return "error";
  }
  return "?";
}

std::optional<PlanStatus> plan_status_from_string(std::string_view word) {
  for (const PlanStatus s : {PlanStatus::Solved, PlanStatus::NoPath, PlanStatus::Incomplete, PlanStatus::InvalidStart,
                             PlanStatus::InvalidGoal, PlanStatus::Timeout, PlanStatus::Approximate, PlanStatus::InvalidPath, PlanStatus::Crashed,
                             PlanStatus::Error}) {
    if (word == to_string(s)) return s;
  }
  return std::nullopt;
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

}  // namespace mvnplan::planners
