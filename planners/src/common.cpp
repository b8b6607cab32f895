#include "common.hpp"

#include <cmath>
#include <stdexcept>

namespace mvnplan::planners::detail {

void require_finite(const Pose& start, const Pose& goal) {
  for (const Pose* p : {&start, &goal}) {
    if (!std::isfinite(p->x) || !std::isfinite(p->y) || !std::isfinite(p->theta)) {
      throw std::invalid_argument(std::string("planners: the ") + (p == &start ? "start" : "goal") +
                                  " pose is not finite");
    }
  }
}

std::optional<PlanResult> locate(const ModelIndex& idx, Engine& engine, const Pose& start, const Pose& goal,
                                 const CheckOptions& check, PlanResult& result, std::vector<uint32_t>& start_codes) {
  (void)idx;
  start_codes = engine.codes_holding(start);
  if (start_codes.empty()) {
    result.status = PlanStatus::StartInvalid;
    result.message = "the start configuration is not inside CONFIG";
    return result;
  }
  const auto goal_codes = engine.codes_holding(goal);
  if (goal_codes.empty()) {
    result.status = PlanStatus::GoalInvalid;
    result.message = "the goal configuration is not inside CONFIG";
    return result;
  }
  (void)check;
  engine.set_goal_codes(goal_codes);
  return std::nullopt;
}

void finish(Engine& engine, const std::vector<const Node*>& chain, Drawing drawing, const cspace::Model& model,
            const cspace::GridFrame& frame, const CheckOptions& check, PlanResult& result, Stopwatch& clock) {
  result.stats.corridor_codes = chain.size();
  // The drawing asked for first; the waypoint drawing (a stop at every window) if it fails
  // (never seen in the tests; kept so that rounding cannot turn a found corridor into NoPath).
  std::string problems;
  for (const Drawing d : {drawing, Drawing::Waypoints}) {
    if (d == Drawing::Waypoints && drawing == Drawing::Waypoints && !problems.empty()) break;
    std::string why;
    auto poses = engine.draw(chain, d, why);
    if (!poses) {
      problems += (problems.empty() ? "" : "; ") + std::string("drawing failed: ") + why;
      continue;
    }
    const PathCheck verdict = check_path_on_model(model, frame, *poses, check);
    if (!verdict) {
      problems += (problems.empty() ? "" : "; ") + std::string("model check failed: ") + verdict.reason;
      continue;
    }
    if (d != drawing) result.stats.drawing_fallback = true;
    result.status = PlanStatus::Solved;
    result.poses = std::move(*poses);
    measure_path(result.poses, result.stats);
    clock.lap("realise");
    return;
  }
  clock.lap("realise");
  result.status = PlanStatus::NoPath;
  result.message = "internal error, no path returned: the search found a corridor but " + problems;
}

}  // namespace mvnplan::planners::detail
