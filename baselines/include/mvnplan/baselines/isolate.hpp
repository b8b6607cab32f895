// Running a piece of work in a forked child process, so that an abort, a crash or a hang inside
// a third-party library (OMPL's DubinsStateSpace asserts on some queries) costs that run only.
#pragma once

#include <functional>

#include "mvnplan/baselines/baselines.hpp"

namespace mvnplan::baselines {

/// Forks; the child runs `work`, sends the result through a pipe (to_json) and leaves with
/// _exit(0) (no atexit handlers, no destructors of the parent's objects). The parent reads until
/// the child closes the pipe, waitpid()s it, and kills it (SIGKILL) when `timeout_s` passes first.
/// Outcomes: the child's result; status "crashed" when the child died by a signal (detail names
/// it, e.g. "signal 6 (Aborted)") or exited without a readable result; "timeout" when it was
/// killed; "error" when `work` threw (detail: the exception's what()).
///
/// Caveat: fork() copies only the calling thread. Call it from a process whose other threads hold
/// no locks the child needs (glibc's malloc is fork-safe; a logging mutex held by another thread
/// is not) - e.g. one isolated run at a time per process, or worker processes instead of threads.
/// A child that deadlocks all the same is caught by the timeout.
[[nodiscard]] BaselineResult run_isolated(const std::function<BaselineResult()>& work, double timeout_s);

}  // namespace mvnplan::baselines
