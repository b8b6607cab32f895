// The paths of a results folder through the project's independent checker (`mvnplan
// bench-report --verify`, docs/bench.md "Paths"): tools/check_path.py, which shares no code with
// the C++ checks, reads each path file and says valid or not; the harness's own exact check of
// the same run said the same or it is listed as a disagreement.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace mvnplan::harness {

struct VerifyOptions {
  std::filesystem::path results;  ///< a results folder with paths/ (mvnplan bench)
  std::filesystem::path checker;  ///< tools/check_path.py
  uint64_t mc_runs = 0;           ///< the checker's own Monte Carlo per path (0: none)
};

struct VerifiedPath {
  std::string file, map, planner;
  int query = 0, run = 0;
  bool ours_valid = false, checker_valid = false;
  std::string checker_error;
  double ours_mc_rate = std::numeric_limits<double>::quiet_NaN();
  double checker_mc_rate = std::numeric_limits<double>::quiet_NaN();
};

struct VerifySummary {
  std::size_t checked = 0, agreed = 0, skipped_curves = 0;
  std::vector<VerifiedPath> disagreements;
};

/// tools/check_path.py of the source tree this program was built from.
[[nodiscard]] std::filesystem::path default_checker();

/// Throws geometry::InputError for a missing checker, a folder without path files, or checker
/// output that does not answer every path.
[[nodiscard]] VerifySummary verify_results(const VerifyOptions& options);
/// The report's section on it (Markdown).
[[nodiscard]] std::string verify_markdown(const VerifySummary& summary, const std::string& checker);

}  // namespace mvnplan::harness
