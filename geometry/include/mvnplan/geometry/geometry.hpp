// Umbrella header of mvnplan::geometry.
#pragma once

#include "mvnplan/geometry/convex.hpp"
#include "mvnplan/geometry/error.hpp"
#include "mvnplan/geometry/grid.hpp"
#include "mvnplan/geometry/map.hpp"
#include "mvnplan/geometry/robot.hpp"
#include "mvnplan/geometry/robot_model.hpp"
#include "mvnplan/geometry/scenario.hpp"
#include "mvnplan/geometry/sectors.hpp"
#include "mvnplan/geometry/types.hpp"
