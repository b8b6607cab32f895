// One row per run, and the files a benchmark writes (docs/bench.md "Results"): runs.jsonl (the
// records, what shards merge from), results.csv, results.db (SQLite in the layout of OMPL's
// benchmark database: experiments, plannerConfigs, enums, runs, progress; Planner Arena reads
// it), results.log and logs/ (OMPL's benchmark log format, which ompl_benchmark_statistics.py
// reads). Every file's per-run fields come from one table (src/record_fields.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace mvnplan::harness {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct RunRecord {
  uint64_t task = 0;  ///< index in the suite's task list (shards merge by it)
  std::string map;
  int query = 0;
  std::string query_label;
  double start[3] = {0, 0, 0}, goal[3] = {0, 0, 0};
  std::string planner;  ///< the suite's id
  std::string kind;     ///< the registry entry
  int run = 0;
  uint64_t seed = 0;
  std::string status;
  std::string detail;
  int ompl_status = -1;
  bool reference = false;    ///< the lower bound: not a path
  bool success = false;      ///< reached the goal with a path valid under the exact check
  bool valid_exact = false;  ///< the exact check of the returned path passed
  double time_first_s = kNaN, time_final_s = kNaN, time_total_s = kNaN;
  double model_ms = 0;  ///< model and cache build in this process (MVN); cold = model + query
  double length_m = kNaN;
  int rotations = 0;
  double turned_rad = kNaN;
  int cusps = 0;
  int poses = 0;
  double clearance_min_m = kNaN, clearance_mean_m = kNaN;
  uint64_t mc_runs = 0, mc_successes = 0;
  double mc_rate = kNaN, mc_lo = kNaN, mc_hi = kNaN;
  double memory_mib = kNaN;  ///< peak resident memory added by the run
  double cost = kNaN;
  std::vector<std::pair<double, double>> progress;  ///< (s, best cost)
  /// CONTRACT `relocalize` of the path (robust planners; the Monte Carlo honoured it).
  std::vector<int> relocalize;
  /// The path the planner returned (x, y, theta): CONTRACT poses when contract_path, else dense
  /// samples along its curves. Written to paths/ of the results folder (path_file_name).
  std::vector<std::array<double, 3>> path;
  bool contract_path = true;
  /// Robust planners (paper section 8.3): the claim, whether it was certified, what was added to
  /// the plain path, and step 1's time and length inside the robust call.
  bool robust = false;
  double requested_probability = kNaN, claimed_probability = kNaN;
  bool certified = false;
  int relocalisations_added = 0, intermediate_points = 0, waypoints_added = 0, drive_splits = 0, replans = 0,
      risk_nodes = 0, certificate_rounds = 0, unresolved_tracks = 0;
  uint64_t certificate_runs = 0, certificate_successes = 0;
  double plain_time_s = kNaN, plain_length_m = kNaN, certificate_s = kNaN;
};

[[nodiscard]] nlohmann::json to_json(const RunRecord& r);
[[nodiscard]] RunRecord record_from_json(const nlohmann::json& j);
/// The record as one flat object under results.csv's column names (start and goal as _x, _y,
/// _theta; the robust planners' fields beside the others, null for the other planners; the
/// lists as arrays), e.g. for a table of runs.
[[nodiscard]] nlohmann::json flat_record(const RunRecord& r);

/// What the results were made with (stored in meta.json and the experiments table).
struct RunMeta {
  std::string suite_name;
  nlohmann::json suite;  ///< the suite file's JSON
  std::string hostname, cpu, date, version = "mvnplan 0.1.0";
  double time_limit_s = 0;
  int runs = 0;
  uint64_t seed = 0;
  uint64_t mc_runs = 0, mc_seed = 0;
  int jobs = 1;
  double total_s = 0;
  uint64_t tasks = 0;  ///< of the whole suite (all shards)
  std::vector<std::string> shards;  ///< "i/n" of each merged part
  nlohmann::json maps = nlohmann::json::array();   ///< per map: name, file, grid, model and world ms
  nlohmann::json planners = nlohmann::json::array();  ///< id, kind, settings lines
};

[[nodiscard]] nlohmann::json to_json(const RunMeta& m);
[[nodiscard]] RunMeta meta_from_json(const nlohmann::json& j);

/// Writes meta.json, runs.jsonl, results.csv, results.log, logs/MAP_qNN.log, results.db and
/// paths/ into `dir` (created), each file atomically. Records are sorted by task.
void write_results(const std::filesystem::path& dir, const RunMeta& meta, std::vector<RunRecord> records);

/// Where write_results puts a run's path, relative to the results folder:
/// paths/MAP/PLANNER/qQUERY-rRUN.json (names with characters other than [A-Za-z0-9._-] replaced).
/// Empty when the run returned no path.
[[nodiscard]] std::string path_file_name(const RunRecord& r);
/// The file itself: mvnplan-path/1 (CONTRACT.md, as `mvnplan plan` writes it) for CONTRACT paths,
/// mvnplan-curve/1 (the same keys, poses sampled densely along the curves) for the others.
/// `noise` is the robot's odometry block for the uncertainty of robust paths (may be null).
[[nodiscard]] std::string path_file_text(const RunRecord& r, const nlohmann::json& noise);
/// Reads meta.json and runs.jsonl of a results folder. Throws geometry::InputError.
void read_results(const std::filesystem::path& dir, RunMeta& meta, std::vector<RunRecord>& records);
/// Merges shard folders of one suite into `out`: the same suite (else InputError), every task
/// once; a task missing from every shard is an error unless `allow_partial`.
void merge_results(const std::vector<std::filesystem::path>& parts, const std::filesystem::path& out,
                   bool allow_partial = false);

/// OMPL's benchmark log format (docs/bench.md "Results"), whose readers read one experiment per
/// file. ompl_log: one experiment per (map, query), one after the other when there are several.
/// ompl_experiment_logs: the same, each as its own file (logs/MAP_qNN.log, relative to the
/// results folder, and its text). ompl_run_log: the whole run as one experiment whose planners
/// are named MAP/qNN/PLANNER (results.log).
[[nodiscard]] std::string ompl_log(const RunMeta& meta, const std::vector<RunRecord>& records);
[[nodiscard]] std::vector<std::pair<std::string, std::string>> ompl_experiment_logs(
    const RunMeta& meta, const std::vector<RunRecord>& records);
[[nodiscard]] std::string ompl_run_log(const RunMeta& meta, const std::vector<RunRecord>& records);
/// The SQLite database and the CSV text (exposed for tests).
void write_sqlite(const std::filesystem::path& file, const RunMeta& meta, const std::vector<RunRecord>& records);
[[nodiscard]] std::string csv(const std::vector<RunRecord>& records);

/// Writes `contents` to `path` with the project's one atomic writer (mvnplan/core/atomic_file.hpp).
void write_atomically(const std::filesystem::path& path, const std::string& contents);

}  // namespace mvnplan::harness
