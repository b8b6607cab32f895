// Internal: the turn-point layer of plan_mvn (docs/planners.md, "The turn-point layer").
//
// In open space most CONFIG codes hold every sector: the robot can turn on the spot anywhere in
// them. A path that drives straight between points of such codes and turns only there has few
// turns. The layer is a lazy weighted A* over turn points (the start, the goal, the centres of
// the full-rotation codes, and a few points on the start's heading ray and on the goal's
// backward ray): an edge is a strict rotation at its tail followed by a strict straight drive,
// checked only when A* pops it; its cost is the length plus rotation_weight x the turned angle
// plus turn_cost for a turn. It is an acceleration, not a complete method: when it finds
// nothing, plan_mvn runs the window search (PLANNING(S, G)).
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "cache_data.hpp"
#include "smooth.hpp"
#include "mvnplan/planners/types.hpp"

namespace mvnplan::planners::detail {

struct TurnLayerOptions {
  double radius = 48;             ///< cells: edges join turn points at most this far apart (the goal: any distance)
  double rotation_weight = 8;     ///< cells of length per radian turned
  double turn_cost = 16;          ///< cells of length per turn
  double heuristic_weight = 1.5;  ///< weighted A*
  size_t max_expansions = 200'000;
  /// Expansions with the straight-line heuristic before switching to the distance field.
  size_t field_after = 300;
  StopCondition stop{};  ///< ends the layer early (the caller then reports the timeout)
};

struct TurnLayerStats {
  size_t expanded = 0;       ///< turn points closed
  size_t generated = 0;      ///< edges pushed
  size_t edges_checked = 0;  ///< edges popped and checked
  size_t edges_failed = 0;
  size_t ray_points = 0;
};

/// The stations (smooth.hpp) of a strict path from start to goal through turn points, or nullopt.
[[nodiscard]] std::optional<std::vector<Station>> plan_turn_points(const CacheData& cache, const Pose& start,
                                                                const Pose& goal, const TurnLayerOptions& options,
                                                                DistanceField& field, TurnLayerStats& stats);

}  // namespace mvnplan::planners::detail
