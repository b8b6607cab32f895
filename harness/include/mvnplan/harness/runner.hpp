// Running a suite (docs/bench.md): the task list (map x query x planner x run), a shard of it,
// worker processes on every core, a progress bar, and the records.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "mvnplan/harness/registry.hpp"
#include "mvnplan/harness/results.hpp"
#include "mvnplan/harness/suite.hpp"

namespace mvnplan::harness {

struct BenchOptions {
  int shard_index = 1;  ///< 1-based
  int shard_count = 1;
  int jobs = 0;  ///< worker processes; 0: every core
  std::filesystem::path out = "bench-results";
  bool progress = true;
};

/// The queries of one map: explicit ones, then .scen lines spread evenly over the file (the
/// start faces the goal, the goal keeps that heading; when that pose is not free with a margin of
/// one field cell, the nearest of 64 headings that is), or generated poses (uniform, free with
/// that margin, start and goal at least min_separation of the diagonal apart). Deterministic.
[[nodiscard]] std::vector<Query> make_queries(const MapContext& context);

/// Runs the shard's tasks and writes the results into options.out; returns the records.
/// Throws geometry::InputError for bad input.
std::vector<RunRecord> run_suite(const Suite& suite, const BenchOptions& options);

}  // namespace mvnplan::harness
