// Internal: what both planners do before and after their search.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine.hpp"
#include "model_index.hpp"
#include "mvnplan/planners/planners.hpp"

namespace mvnplan::planners::detail {

/// mvnplan::Stopwatch on a query's stages; total() sets its time_ms.
class Stopwatch : public mvnplan::Stopwatch {
 public:
  explicit Stopwatch(PlanStats& stats) : mvnplan::Stopwatch(stats.stages), stats_(stats) {}
  void total() { stats_.time_ms = total_ms(); }

 private:
  PlanStats& stats_;
};

/// Throws std::invalid_argument on non-finite poses.
void require_finite(const Pose& start, const Pose& goal);

/// Start / goal validity and the codes holding them. Returns a finished result when the start or
/// the goal is not in CONFIG.
std::optional<PlanResult> locate(Engine& engine, const Pose& start, const Pose& goal, PlanResult& result,
                                 std::vector<uint32_t>& start_codes);

/// A finished Incomplete result (limit "resolution") when no voxel holding the start shares a
/// component of the 6-connected voxel graph S with a voxel holding the goal: both planners (and
/// the turn-point layer) move between 6-neighbour voxels only, so none can connect them in this
/// model; a finer model may. The components are computed once per ModelCache, on first use.
std::optional<PlanResult> split_components(const Engine& engine, PlanResult& result);

/// locate(), then the lap "locate"; true when locate finished the result (then timed in total).
inline bool finished_by_locate(Engine& engine, const Pose& start, const Pose& goal, PlanResult& result,
                               std::vector<uint32_t>& start_codes, Stopwatch& clock) {
  const bool finished = locate(engine, start, goal, result, start_codes).has_value();
  clock.lap("locate");
  if (finished) clock.total();
  return finished;
}

/// split_components() when `enabled`, then the lap "components"; true when it finished the
/// result (then timed in total).
inline bool finished_by_components(bool enabled, const Engine& engine, PlanResult& result, Stopwatch& clock) {
  if (!enabled) return false;
  const bool finished = split_components(engine, result).has_value();
  clock.lap("components");
  if (finished) clock.total();
  return finished;
}

/// A search that ended without a path: Timeout when `timed_out`, else Incomplete; the message
/// and PlanStats::limit name every limit that cut it (the counters in the stats), or
/// "resolution" when none did (the conservative model was exhausted: no proof).
void report_not_found(PlanResult& result, const std::string& search, bool timed_out, const SearchLimits& limits);

/// Draws the chain, checks it on the model and fills the result (Solved, or NoPath with the
/// reason when drawing or the check fails: a bug, never an invalid path). With `smooth`, the
/// drawn path is straightened first (smooth_path) when that passes the check; with `shorten`,
/// then pulled taut (shorten_path) when that passes the check.
void finish(Engine& engine, const std::vector<const Node*>& chain, Drawing drawing, const cspace::Model& model,
            const cspace::GridFrame& frame, const CheckOptions& check, bool smooth, bool shorten,
            PlanResult& result, Stopwatch& clock);

/// shorten_path on a solved result's poses, kept when it passes the check (stats.shortened).
void shorten_result(const CacheData& cache, const cspace::Model& model, const cspace::GridFrame& frame,
                    const CheckOptions& check, PlanResult& result);

}  // namespace mvnplan::planners::detail
