#include "common.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "smooth.hpp"

namespace mvnplan::planners::detail {

void require_finite(const Pose& start, const Pose& goal) {
  for (const Pose* p : {&start, &goal}) {
    if (!std::isfinite(p->x) || !std::isfinite(p->y) || !std::isfinite(p->theta)) {
      throw std::invalid_argument(std::string("planners: the ") + (p == &start ? "start" : "goal") +
                                  " pose is not finite");
    }
  }
}

std::optional<PlanResult> locate(Engine& engine, const Pose& start, const Pose& goal, PlanResult& result,
                                 std::vector<uint32_t>& start_codes) {
  start_codes = engine.codes_holding(start);
  if (start_codes.empty()) {
    result.status = PlanStatus::InvalidStart;
    result.message = "the start configuration is not inside CONFIG";
    return result;
  }
  const auto goal_codes = engine.codes_holding(goal);
  if (goal_codes.empty()) {
    result.status = PlanStatus::InvalidGoal;
    result.message = "the goal configuration is not inside CONFIG";
    return result;
  }
  engine.set_goal_codes(goal_codes);
  return std::nullopt;
}

std::optional<PlanResult> split_components(const Engine& engine, PlanResult& result) {
  const auto a = engine.components_holding(engine.start()), b = engine.components_holding(engine.goal());
  std::vector<uint32_t> common;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(common));
  if (!common.empty()) return std::nullopt;
  result.status = PlanStatus::Incomplete;
  result.stats.components_differ = true;
  result.stats.limit = "resolution";
  result.message =
      "incomplete: the start and the goal lie in different components of the conservative model's voxel graph "
      "(no path at this resolution and sector count, which proves nothing: a finer model may join them)";
  return result;
}

void report_not_found(PlanResult& result, const std::string& search, bool timed_out, const SearchLimits& limits) {
  PlanStats& st = result.stats;
  std::string names, why;
  auto add = [&](const char* name, const std::string& text) {
    if (!names.empty()) names.append(",");
    names.append(name);
    if (!why.empty()) why.append("; ");
    why.append(text);
  };
  if (timed_out) add("time", "the time limit ended " + search);
  if (st.expansions_cut) add("max_expansions", "max_expansions (" + std::to_string(limits.max_expansions) + ") ended " + search);
  if (st.capped > 0) {
    add("max_windows_per_code", std::to_string(st.capped) + " window(s) dropped at max_windows_per_code (" +
                                    std::to_string(limits.max_windows_per_code) + ")");
  }
  if (st.theta_cut > 0) {
    add("theta_returns", std::to_string(st.theta_cut) + " window(s) dropped by max_theta_returns (" +
                             std::to_string(limits.max_theta_returns) +
                             " returns to a code in one run of turns on the spot)");
  }
  if (names.empty()) {
    add("resolution", search + " exhausted the conservative model: no path at this resolution and sector count, "
                               "which proves nothing (a finer model may hold one; mvn+refine decides)");
  }
  result.status = timed_out ? PlanStatus::Timeout : PlanStatus::Incomplete;
  result.message = (timed_out ? "timeout: " : "incomplete: ") + why;
  st.limit = names;
}

void shorten_result(const CacheData& cache, const cspace::Model& model, const cspace::GridFrame& frame,
                    const CheckOptions& check, PlanResult& result) {
  size_t moves = 0;
  auto taut = shorten_path(cache, result.poses, check, moves);
  if (moves == 0 || !check_path_on_model(model, frame, taut, check)) return;
  // (no turn added: each move counts the turns it touches; checked again on the whole)
  PlanStats before, after;
  measure_path(result.poses, before);
  measure_path(taut, after);
  if (after.rotations > before.rotations || !(after.length_m < before.length_m)) return;
  result.poses = std::move(taut);
  result.stats.shortened = moves;
}

void finish(Engine& engine, const std::vector<const Node*>& chain, Drawing drawing, const cspace::Model& model,
            const cspace::GridFrame& frame, const CheckOptions& check, bool smooth, bool shorten,
            PlanResult& result, Stopwatch& clock) {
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
    if (smooth) {
      size_t replaced = 0;
      auto smoothed = smooth_path(engine.cache(), result.poses, replaced);
      if (replaced > 0 && check_path_on_model(model, frame, smoothed, check)) {
        result.poses = std::move(smoothed);
        result.stats.smoothed = replaced;
      }
    }
    if (shorten) shorten_result(engine.cache(), model, frame, check, result);
    measure_path(result.poses, result.stats);
    clock.lap("realise");
    return;
  }
  clock.lap("realise");
  result.status = PlanStatus::Incomplete;
  result.stats.limit = "check";
  result.message = "incomplete: internal error, no path returned: the search found a corridor but " + problems;
}

}  // namespace mvnplan::planners::detail
