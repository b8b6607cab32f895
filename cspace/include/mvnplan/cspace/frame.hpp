// World frame <-> configuration-space cells (CONTRACT.md frames: metres, radians in (-pi, pi]).
#pragma once

#include "mvnplan/core/grid.hpp"

namespace mvnplan::cspace {

using mvnplan::GridFrame;

}  // namespace mvnplan::cspace
