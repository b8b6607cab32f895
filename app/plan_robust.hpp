// `mvnplan plan --planner mvn-robust` (paper section 8.3) and its picture.
#pragma once

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "mvnplan/robust/planner.hpp"
#include "report.hpp"

namespace mvnplan::app {

/// Ellipses, tracks (green free, red blocked on the model), risk-touched codes, intermediate
/// points and relocalisation points, over a draw_plan picture.
void draw_robust(Svg& svg, const cspace::GridFrame& frame, const cspace::Model& model, const robust::RobustResult& r);
/// Writes the path file and the picture of a plan_query run of mvn-robust, prints its summary;
/// returns the exit status.
int finish_plan_robust(const PlanOptions& o, const geometry::Map& map, const geometry::Robot& robot,
                       const geometry::Pose& start, const geometry::Pose& goal, const PlanRun& run);

}  // namespace mvnplan::app
