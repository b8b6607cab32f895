// Process helpers of the harness: memory of this process, and running work in a forked child.
#pragma once

#include "mvnplan/core/isolate.hpp"

namespace mvnplan::harness::detail {

/// Resident memory now and its peak (VmRSS, VmHWM of /proc/self/status), MiB; NaN if unknown.
[[nodiscard]] double rss_mib();
[[nodiscard]] double peak_rss_mib();
/// Resets the peak to the current resident size (/proc/self/clear_refs, "5"); false if refused.
bool reset_peak_rss();

/// Work run in a forked child: mvnplan::run_isolated (mvnplan/core/isolate.hpp).
using ChildOutcome = mvnplan::IsolatedOutcome;
using mvnplan::run_isolated;

}  // namespace mvnplan::harness::detail
