// What the `mvnplan` program and the Python module (python/, docs/python.md) share: the option
// checks and their messages, the plan verb without its output files, the reports of `validate`,
// `simulate` and `cspace`, and path files (path_io.hpp). Target mvnplan::app_core; free of
// CLI11, of the console and of output files.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "mvnplan/cspace/from_geometry.hpp"
#include "mvnplan/planners/cache.hpp"
#include "mvnplan/planners/planners.hpp"
#include "mvnplan/planners/refine.hpp"
#include "mvnplan/robust/planner.hpp"
#include "path_io.hpp"

namespace mvnplan::app {

/// Options shared by verbs that build a model.
struct CommonOptions {
  std::string map;
  std::string robot;
  int angles = 64;
  std::optional<double> resolution;
  double cell_size = 1.0;
  std::string construction = "dilation";
  /// `--max-memory`: a size such as 800MiB or 2GiB (a bare number is MiB); empty: the
  /// default, cspace::default_max_memory_bytes().
  std::string max_memory;
};

/// Noise-model overrides from the command line (CONTRACT.md flags).
struct NoiseFlags {
  std::optional<double> sigma_d, sigma_drift, sigma_rot;
  std::optional<std::string> initial_sigma;
};

struct PlanOptions {
  CommonOptions common;
  /// `--planner`: a name of planners/catalog.hpp or mvn-robust; the default runs the turn-point
  /// layer, the window search and the refinement (README, docs/planners.md).
  std::string start, goal, out, svg, planner = "turn-points+mvn+refine";
  bool shortcut = false;
  std::vector<std::pair<std::string, std::string>> params;  ///< `--param name=value`, as given
  std::vector<std::string> raw_params;
  NoiseFlags noise;
  double probability = 0.9;
  /// `--refine L`: the refining planners' finest level near tight spots (1:4; unset: the
  /// planner's default, 2; docs/narrow_passages.md).
  std::optional<int> refine_levels;
  /// `--time-limit`: seconds the query may take (the model build not included); 0: no limit.
  double time_limit_s = 0;
};

/// Shortest round-trip decimal ("0.05", "-1", "nan"), for messages.
[[nodiscard]] std::string shortest(double v);
/// `digits` decimals, for summaries and captions ("10376.2", never "10376.").
[[nodiscard]] std::string fixed_decimals(double v, int digits);

/// `--cell-size`, `--resolution` and `--max-memory`, checked before any file is read; throws
/// InputError("command line", option, ...).
void check_common_options(const CommonOptions& o);
/// Throws InputError("command line", option, ...) for a malformed `--max-memory` value.
[[nodiscard]] cspace::ModelOptions model_options(const CommonOptions& o);
/// "512MiB", "2GiB", "1.5G", "800" (MiB) into bytes; throws InputError naming `option`.
[[nodiscard]] std::uint64_t parse_memory_size(const std::string& text, const std::string& option);
/// check_common_options, then the map file with the `--cell-size` option.
[[nodiscard]] geometry::Map load_map(const CommonOptions& o);

void apply_noise_flags(const NoiseFlags& f, geometry::Odometry& odo);
/// A library's InputError as the command line says it: the values the user gave by a flag
/// (sectors, shard, the memory limit, the results folder, the checker) named by that flag.
[[nodiscard]] geometry::InputError with_flags(const geometry::InputError& e);
/// "a,b,c" into `count` finite numbers; throws InputError("command line", option, ...).
[[nodiscard]] std::vector<double> split_numbers(const std::string& text, const std::string& option, size_t count);
/// "x,y,theta" with theta in radians or with a "deg" suffix, wrapped to (-pi, pi].
[[nodiscard]] geometry::Pose parse_pose(const std::string& text, const std::string& option);
/// `--param name=value` texts into names and values (InputError for a malformed one; the
/// planner's ParamSet checks the value).
[[nodiscard]] std::vector<std::pair<std::string, std::string>> parse_params(const std::vector<std::string>& raw);
/// The plan flags that are checked before any file is read: `--probability`, the noise flags.
void check_plan_values(const PlanOptions& o);

/// The names `--planner` takes, comma-separated (for messages and help).
[[nodiscard]] std::string known_planners();


/// A model built before the query (the Python module's Model), used instead of building one.
struct GivenModel {
  std::shared_ptr<const cspace::BuiltModel> built;
  cspace::ModelOptions options;           ///< what it was built with (the refinement needs it)
  const planners::ModelCache* cache = nullptr;  ///< its cache, or null: one is built per query
  double model_ms = 0;                    ///< its build time, written as stats.model_ms
};

/// What `mvnplan plan` computes before it writes anything.
struct PlanRun {
  PathDoc doc;                          ///< the path file's contents
  bool solved = false;
  std::vector<geometry::Pose> poses;    ///< the poses to draw (mvn-robust: also when not solved)
  planners::PlanStats stats;            ///< mvn, mvn-holonomic
  std::vector<planners::RefineWindow> windows;  ///< mvn: the refinement windows crossed
  std::optional<robust::RobustResult> robust;   ///< mvn-robust
  geometry::Odometry odometry;          ///< mvn-robust: the noise model planned for
  std::shared_ptr<const cspace::BuiltModel> built;
  double model_ms = 0;
  /// Why there is no path, when there is none: "timeout: ...", "incomplete: ...", "no path: ..."
  /// (the planner's words), and where the search was blocked (tight spots no window crossed).
  std::string reason;
  std::vector<geometry::Vec2> spots;
};

/// The plan verb for `o.planner` (a name of mvnplan::planner_registry) from start to goal, in
/// the order the command line checks things: the planner's name, its parameters, the model.
/// Throws InputError with the command line's messages (unknown planner or parameter, a value
/// out of range, a start or goal outside the free model).
[[nodiscard]] PlanRun plan_query(const PlanOptions& o, const geometry::Map& map, const geometry::Robot& robot,
                                 const geometry::Pose& start, const geometry::Pose& goal,
                                 const GivenModel* model = nullptr);

/// `mvnplan validate`: the report it prints and its exit status (0 valid, 1 not).
struct CheckReport {
  nlohmann::ordered_json json;
  int status = 0;
};
[[nodiscard]] CheckReport validate_report(const geometry::Map& map, const geometry::Robot& robot, const PathDoc& path,
                                          const std::string& path_name);
/// `mvnplan simulate`: the report it prints. Throws InputError for `runs` out of range or a
/// path that is not solved.
[[nodiscard]] nlohmann::ordered_json simulate_report(const geometry::Map& map, const geometry::Robot& robot,
                                                     const PathDoc& path, const std::string& path_name,
                                                     const NoiseFlags& flags, uint64_t runs, uint64_t seed);

/// `mvnplan cspace`: the model's statistics ("mvnplan-cspace-stats/1").
[[nodiscard]] nlohmann::ordered_json cspace_statistics(const geometry::Map& map, const geometry::Robot& robot,
                                                       const cspace::BuiltModel& built, const std::string& construction);
/// The free boxes in world units, [x0, x1, y0, y1, theta0, theta1], one per CONFIG code (two
/// where its heading interval wraps past pi), in the order `cspace --dump` writes them.
void for_each_cspace_box(const cspace::BuiltModel& built, const std::function<void(const std::array<double, 6>&)>& f);
/// The free boxes as "mvnplan-cspace/1" JSON (`cspace --dump`).
[[nodiscard]] std::string cspace_dump(const cspace::BuiltModel& built);

}  // namespace mvnplan::app
