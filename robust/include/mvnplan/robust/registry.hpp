// The robust planners of section 8 as planners of the registry (planners/planner.hpp):
//   mvn-robust        the extended planner (planner.hpp): a whole-path success probability
//                     certified by Monte Carlo, relocalisations and waypoints added for it
//   mvn-robust-paper  section 8 as the paper describes it (paper.hpp): nothing certified
// Their parameters: probability, the noise model's overrides (sigma_d, sigma_drift, sigma_rot,
// initial_sigma; by default the robot's), their own limits, and step 1's planner parameters.
#pragma once

#include <nlohmann/json.hpp>

#include "mvnplan/planners/planner.hpp"
#include "mvnplan/robust/planner.hpp"

namespace mvnplan::robust {

/// Adds mvn-robust and mvn-robust-paper.
void add_planners(planners::Registry& registry);

/// The extended planner's statistics as its path file writes them (`stats.robust`).
[[nodiscard]] nlohmann::ordered_json robust_stats_json(const RobustResult& r);

}  // namespace mvnplan::robust
