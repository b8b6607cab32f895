// The time of the stages of a computation, lap by lap.
#pragma once

#include <chrono>
#include <string>
#include <vector>

namespace mvnplan {

/// Milliseconds on the steady clock since t0.
[[nodiscard]] inline double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

struct StageTime {
  std::string stage;
  double ms = 0.0;
};

/// Appends a StageTime to `stages` at each lap: the time since the previous lap (or the start).
class Stopwatch {
 public:
  using Clock = std::chrono::steady_clock;
  explicit Stopwatch(std::vector<StageTime>& stages) : stages_(stages), begin_(Clock::now()), last_(begin_) {}
  void lap(const char* stage) {
    const auto now = Clock::now();
    stages_.push_back({stage, std::chrono::duration<double, std::milli>(now - last_).count()});
    last_ = now;
  }
  /// Milliseconds since the start.
  [[nodiscard]] double total_ms() const { return ms_since(begin_); }

 private:
  std::vector<StageTime>& stages_;
  Clock::time_point begin_, last_;
};

}  // namespace mvnplan
