// A reader of OMPL's benchmark log format (OMPL's documentation, "The benchmark logfile format":
// one experiment per file, its preamble, then each planner's common properties, run properties
// with their types, runs and optional progress data), independent of the writer (results.hpp)
// and strict where OMPL's own reader is lenient: a value that is not of its property's declared
// type, a count that does not match, or text after the experiment (which OMPL's reader silently
// ignores) is an error.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace mvnplan::harness {

struct OmplLogProperty {
  std::string name;  ///< may hold spaces ("time to first solution")
  std::string type;  ///< BOOLEAN, INTEGER, REAL, ENUM, STRING or VARCHAR(n)
};

struct OmplLogPlanner {
  std::string name;
  std::vector<std::pair<std::string, std::string>> common;  ///< "key = value" lines
  std::vector<OmplLogProperty> properties;
  std::vector<std::vector<std::string>> runs;  ///< per run, one value per property ("" when missing)
  std::vector<OmplLogProperty> progress_properties;
  /// Per run, its samples, each one value per progress property.
  std::vector<std::vector<std::vector<std::string>>> progress;
};

struct OmplLogExperiment {
  std::string version;  ///< "LIBRARY version X" ("" when the optional line is absent)
  std::string name, host, date, setup, cpuinfo;
  std::vector<std::string> experiment_properties;  ///< "name type = value" lines
  uint64_t seed = 0;
  double time_limit_s = 0, memory_limit_mb = 0, total_time_s = 0;
  int runs_per_planner = -1;  ///< -1 when the optional line is absent
  /// Each enum type: its name, then the descriptions of values 0, 1, ...
  std::vector<std::vector<std::string>> enums;
  std::vector<OmplLogPlanner> planners;

  /// The runs of every planner.
  [[nodiscard]] size_t run_count() const;
};

/// Parses the text of one log file. Throws InputError(file, "line N", problem) on anything the
/// documented format does not allow, with the checks named above.
[[nodiscard]] OmplLogExperiment parse_ompl_log(const std::string& text, const std::string& file);
/// Reads and parses a log file.
[[nodiscard]] OmplLogExperiment read_ompl_log(const std::string& file);

}  // namespace mvnplan::harness
