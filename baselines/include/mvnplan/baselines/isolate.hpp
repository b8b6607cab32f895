// Running a piece of work in a forked child process, so that an abort, a crash or a hang inside
// a third-party library (OMPL's DubinsStateSpace asserts on some queries) costs that run only.
#pragma once

#include <functional>

#include "mvnplan/baselines/baselines.hpp"

namespace mvnplan::baselines {

/// mvnplan::run_isolated (mvnplan/core/isolate.hpp) for a baseline: the child's result travels
/// through the pipe as JSON (to_json). Outcomes: the child's result; status "error" when `work`
/// threw (detail: the exception's what()); "crashed" when the child died by a signal (detail
/// names it, e.g. "signal 6 (Aborted)"), exited with a non-zero status or without a readable
/// result; "timeout" when it was killed after `timeout_s`. The caveat of core's run_isolated on
/// threads holds.
[[nodiscard]] BaselineResult run_isolated(const std::function<BaselineResult()>& work, double timeout_s);

}  // namespace mvnplan::baselines
