#include <cmath>
#include <string>

#include "mvnplan/core/lookup.hpp"
#include "mvnplan/cspace/frame.hpp"
#include "mvnplan/planners/planners.hpp"

namespace mvnplan::planners {

namespace {

// The words of the statuses and the names of the planners, each written once.
constexpr std::pair<PlanStatus, const char*> kStatusWords[] = {
    {PlanStatus::Solved, "solved"},           {PlanStatus::NoPath, "no_path"},
    {PlanStatus::Incomplete, "incomplete"},   {PlanStatus::InvalidStart, "invalid_start"},
    {PlanStatus::InvalidGoal, "invalid_goal"}, {PlanStatus::Timeout, "timeout"},
    {PlanStatus::Approximate, "approximate"}, {PlanStatus::InvalidPath, "invalid"},
    {PlanStatus::Crashed, "crashed"},         {PlanStatus::Error, "error"},
};
constexpr std::pair<PlannerKind, const char*> kPlannerNames[] = {
    {PlannerKind::Mvn, "mvn"},
    {PlannerKind::MvnRefine, "mvn+refine"},
    {PlannerKind::TurnPoints, "turn-points"},
    {PlannerKind::TurnPointsMvn, "turn-points+mvn"},
    {PlannerKind::TurnPointsMvnRefine, "turn-points+mvn+refine"},
    {PlannerKind::MvnHolonomic, "mvn-holonomic"},
};

}  // namespace

const char* to_string(PlanStatus status) { return word_of(kStatusWords, status); }

std::optional<PlanStatus> plan_status_from_string(std::string_view word) { return value_of(kStatusWords, word); }

StopCondition StopCondition::after_seconds(double seconds) {
  StopCondition stop;
  if (seconds > 0 && std::isfinite(seconds)) {
    stop.deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  }
  return stop;
}

const char* planner_name(PlannerKind kind) { return word_of(kPlannerNames, kind); }

std::optional<PlannerKind> planner_from_name(std::string_view name) { return value_of(kPlannerNames, name); }

std::vector<Pose> without_repeats(const std::vector<Pose>& poses) {
  std::vector<Pose> out;
  for (const auto& p : poses) {
    if (!out.empty() && std::hypot(p.x - out.back().x, p.y - out.back().y) <= 1e-9 &&
        std::abs(wrap_angle(p.theta - out.back().theta)) <= 1e-12) {
      continue;
    }
    out.push_back(p);
  }
  return out;
}

std::vector<Pose> detour_through(const Pose& a, double px, double py, const Pose& b, std::size_t* at_point) {
  const double phi1 = std::atan2(py - a.y, px - a.x), phi2 = std::atan2(b.y - py, b.x - px);
  std::vector<Pose> sub{a};
  if (std::abs(wrap_angle(phi1 - a.theta)) > 1e-12) sub.push_back({a.x, a.y, phi1});
  if (at_point != nullptr) *at_point = sub.size();
  sub.push_back({px, py, phi1});
  if (std::abs(wrap_angle(phi2 - phi1)) > 1e-12) sub.push_back({px, py, phi2});
  sub.push_back({b.x, b.y, phi2});
  if (std::abs(wrap_angle(b.theta - phi2)) > 1e-12) {
    sub.push_back(b);
  } else {
    sub.back() = b;
  }
  return sub;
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
      const double d = std::abs(wrap_angle(b.theta - a.theta));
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
