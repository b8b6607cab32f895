// The project's input-error type (mvnplan/core/input_error.hpp), under the name the geometry
// loaders have always thrown.
#pragma once

#include "mvnplan/core/input_error.hpp"

namespace mvnplan::geometry {
using mvnplan::InputError;
}  // namespace mvnplan::geometry
