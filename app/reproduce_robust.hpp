// The section 8 part of `mvnplan reproduce` (Markdown): Fig. 13 and Fig. 14 rebuilt, plain
// against robust paths under Monte Carlo, and the track-check oracle comparison.
#pragma once

#include <string>

namespace mvnplan::app {

[[nodiscard]] std::string reproduce_robust_section();

}  // namespace mvnplan::app
