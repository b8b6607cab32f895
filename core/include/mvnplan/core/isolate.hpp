// Running a piece of work in a forked child process, so that an abort, a crash or a hang inside
// a third-party library (OMPL's DubinsStateSpace asserts on some queries) costs that run only.
#pragma once

#include <functional>
#include <string>

namespace mvnplan {

struct IsolatedOutcome {
  std::string status;   ///< "ok", "error", "crashed" or "timeout"
  std::string detail;   ///< the exception's what(), the signal or exit status, the time limit
  std::string payload;  ///< what `work` returned (status "ok")
};

/// Forks; the child runs `work`, sends its string through a pipe and leaves with _exit(0) (no
/// atexit handlers, no destructors of the parent's objects). The parent reads until the child
/// closes the pipe, waitpid()s it, and kills it (SIGKILL) when `timeout_s` passes first.
/// Outcomes: "ok" with the payload; "error" when `work` threw (detail: the exception's what());
/// "crashed" when the child died by a signal (detail names it, e.g. "signal 6 (Aborted)"),
/// exited with a non-zero status ("exit status 3") or without a result; "timeout" when it was
/// killed. Throws std::invalid_argument unless timeout_s > 0, std::runtime_error when the pipe or
/// the fork cannot be made.
///
/// Caveat: fork() copies only the calling thread. Call it from a process whose other threads hold
/// no locks the child needs (glibc's malloc is fork-safe; a logging mutex held by another thread
/// is not) - e.g. one isolated run at a time per process, or worker processes instead of threads.
/// A child that deadlocks all the same is caught by the timeout.
[[nodiscard]] IsolatedOutcome run_isolated(const std::function<std::string()>& work, double timeout_s);

}  // namespace mvnplan
