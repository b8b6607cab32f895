// `mvnplan plan --planner mvn-robust` (paper section 8.3) and its picture.
#pragma once

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "mvnplan/robust/planner.hpp"
#include "report.hpp"

namespace mvnplan::app {

/// The robust planner's options from the plan verb's flags (--probability, noise, --param).
[[nodiscard]] robust::RobustOptions robust_options(const PlanOptions& o, const geometry::Odometry& odo);
/// Ellipses, tracks (green free, red blocked on the model), risk-touched codes, intermediate
/// points and relocalisation points, over a draw_plan picture.
void draw_robust(Svg& svg, const cspace::GridFrame& frame, const cspace::Model& model, const robust::RobustResult& r);
[[nodiscard]] nlohmann::ordered_json robust_stats_json(const robust::RobustResult& r);
int run_plan_robust(const PlanOptions& o, const geometry::Map& map, const geometry::Robot& robot,
                    const geometry::Pose& start, const geometry::Pose& goal);

}  // namespace mvnplan::app
