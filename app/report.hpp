// Statistics and pictures shared by the verbs.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core.hpp"  // cspace_statistics, cspace_dump
#include "mvnplan/cspace/from_geometry.hpp"
#include "svg.hpp"

namespace mvnplan::app {

/// A drawing of the map: bounds, obstacles.
/// A caption cut at spaces into lines of at most `width` characters.
void caption_wrapped(Svg& svg, const std::string& text, std::size_t width = 95);
void draw_map(Svg& svg, const geometry::Map& map);
/// The outline of a code's x-y rectangle in world units.
void draw_code_xy(Svg& svg, const cspace::GridFrame& frame, const mvn::Code& code, const std::string& style);

/// The free cells of the slices the path's headings lie in, the map, start and goal
/// footprints, the path and its headings.
/// The legend of what draw_plan draws (free cells, obstacles, path, start and goal).
void legend_plan(Svg& svg);
void draw_plan(Svg& svg, const geometry::Map& map, const geometry::Robot& robot, const cspace::BuiltModel& built,
               const std::vector<geometry::Pose>& poses, const geometry::Pose& start, const geometry::Pose& goal);

}  // namespace mvnplan::app
