// Plain geometric value types shared by the whole project (world frame: x right, y up,
// metres, angles in radians counter-clockwise from +x; see CONTRACT.md "Frames and units").
#pragma once

#include <vector>

#include "mvnplan/core/pose.hpp"

namespace mvnplan::geometry {

using mvnplan::Bounds;
using mvnplan::Pose;
using mvnplan::Vec2;

/// A polygon as its vertex list (no repeated closing vertex). Polygons this library hands
/// out are simple and counter-clockwise.
using Polygon = std::vector<Vec2>;

}  // namespace mvnplan::geometry
