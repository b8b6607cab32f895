// Process helpers of the harness: memory of this process, and running work in a forked child.
#pragma once

#include <functional>
#include <string>

namespace mvnplan::harness::detail {

/// Resident memory now and its peak (VmRSS, VmHWM of /proc/self/status), MiB; NaN if unknown.
[[nodiscard]] double rss_mib();
[[nodiscard]] double peak_rss_mib();
/// Resets the peak to the current resident size (/proc/self/clear_refs, "5"); false if refused.
bool reset_peak_rss();

struct ChildOutcome {
  std::string status;  ///< "ok", "crashed", "timeout"
  std::string detail;
  std::string payload;  ///< what `work` returned (status "ok")
};
/// Forks; the child runs `work` and sends its result through a pipe, then _exit(0)s. The parent
/// waits at most timeout_s, then kills it (SIGKILL). A child that dies by a signal or exits
/// without a result is "crashed" (detail: the signal).
[[nodiscard]] ChildOutcome run_in_child(const std::function<std::string()>& work, double timeout_s);

}  // namespace mvnplan::harness::detail
