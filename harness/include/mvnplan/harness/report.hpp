// The report of a results folder (docs/bench.md "Report"): docs/results/ (Markdown tables, SVG
// plots of time to first solution, length, rotations and Monte Carlo success per planner per
// map, where MVN stands against the targets) and the generated section of docs/performance.md.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "mvnplan/harness/verify.hpp"

namespace mvnplan::harness {

struct ReportOptions {
  std::filesystem::path results;           ///< a results folder (meta.json, runs.jsonl)
  std::filesystem::path out_dir;           ///< e.g. docs/results
  std::filesystem::path performance_md;    ///< docs/performance.md (its marked section); empty: skip
  std::string command;                     ///< the command that produced the results (stated)
  /// Run every path through the independent checker (verify.hpp) and report disagreements.
  bool verify = false;
  std::filesystem::path checker;           ///< tools/check_path.py
};

/// Writes the report; with `verify`, returns what the independent check found.
std::optional<VerifySummary> write_report(const ReportOptions& options);

}  // namespace mvnplan::harness
