// Benchmark suites ("mvnplan-suite/1" JSON, docs/bench.md): maps, robot, queries (from MovingAI
// .scen files or generated), planners with their parameters by name, time limit, runs, seeds.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mvnplan/geometry/types.hpp"

namespace mvnplan::harness {

/// Where a map's queries come from.
struct QuerySource {
  std::string scen;     ///< a MovingAI .scen file (resolved path), or empty: generated
  int count = 5;        ///< queries taken (scen: lines spread evenly over the file)
  uint64_t seed = 1;    ///< generated queries: the pose sampler's seed
  /// Generated queries: start and goal at least this far apart, as a share of the bounds' diagonal.
  double min_separation = 0.3;
  /// Explicit queries ([[x, y, theta], [x, y, theta]] pairs in the suite), used before the others.
  std::vector<std::pair<geometry::Pose, geometry::Pose>> explicit_queries;
};

struct SuiteMap {
  std::string name;   ///< label in the results
  std::string file;   ///< resolved path
  std::string robot;  ///< resolved robot file (the suite's robot unless the map names its own)
  double cell_size = 1.0;             ///< MovingAI maps: metres per cell
  std::optional<double> resolution;   ///< grid cell (m) for the MVN model and the baselines' field
  int angles = 64;                    ///< MVN orientation sectors
  QuerySource queries;
};

/// One planner configuration: `planner` names a registry entry (registry.hpp); `id` labels the
/// results (unique in the suite); `settings` holds the entry's own keys (params, space, ...).
struct SuitePlanner {
  std::string id;
  std::string planner;
  nlohmann::json settings = nlohmann::json::object();
  /// "maps": run only on these maps (by name; empty: every map); "queries": only the first N
  /// queries of each map (0: all). For planners too slow for the whole suite.
  std::vector<std::string> only_maps;
  int max_queries = 0;
  [[nodiscard]] bool runs_on(const std::string& map, size_t query) const {
    bool map_ok = only_maps.empty();
    for (const auto& m : only_maps) map_ok = map_ok || m == map;
    return map_ok && (max_queries <= 0 || query < static_cast<size_t>(max_queries));
  }
};

struct Suite {
  std::string name;
  std::string file;            ///< the suite file as given
  double time_limit_s = 1.0;   ///< per run (OMPL's termination condition)
  int runs = 1;                ///< runs per (query, planner); deterministic planners run once
  uint64_t seed = 1;           ///< run r of every randomised planner uses seed + r
  uint64_t mc_runs = 100;      ///< Monte Carlo executions per path (0: none)
  uint64_t mc_seed = 1;        ///< Monte Carlo seed (the same for every planner: common random numbers)
  std::vector<SuiteMap> maps;
  std::vector<SuitePlanner> planners;
  nlohmann::json source;       ///< the file's JSON as read (stored with the results)
};

/// Reads a suite. Relative paths resolve against the suite file's folder joined with its "base"
/// key (default "."). Throws geometry::InputError(file, JSON place, problem) on bad input,
/// including unknown planners (checked against the registry) and duplicate ids.
[[nodiscard]] Suite load_suite(const std::filesystem::path& file);

}  // namespace mvnplan::harness
