// The verbs of the command line. Each registers its options on the CLI11 app; the one the
// user chose runs after parsing.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mvnplan/cspace/from_geometry.hpp"

namespace mvnplan::app {

void register_commands(CLI::App& cli);
/// Runs the chosen verb; returns the exit status.
int run_selected(CLI::App& cli);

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
void add_common_options(CLI::App& sub, CommonOptions& o);
/// --map, --robot and --cell-size only (verbs that build no model).
void add_map_robot_options(CLI::App& sub, CommonOptions& o);
/// Throws InputError("command line", option, ...) for a malformed `--max-memory` value.
[[nodiscard]] cspace::ModelOptions model_options(const CommonOptions& o);
/// "512MiB", "2GiB", "1.5G", "800" (MiB) into bytes; throws InputError naming `option`.
[[nodiscard]] std::uint64_t parse_memory_size(const std::string& text, const std::string& option);
[[nodiscard]] geometry::Map load_map(const CommonOptions& o);

/// Noise-model overrides from the command line (CONTRACT.md flags).
struct NoiseFlags {
  std::optional<double> sigma_d, sigma_drift, sigma_rot;
  std::optional<std::string> initial_sigma;
};
void add_noise_flags(CLI::App& sub, NoiseFlags& f);
void apply_noise_flags(const NoiseFlags& f, geometry::Odometry& odo);
/// "a,b,c" into `count` finite numbers; throws InputError("command line", option, ...).
[[nodiscard]] std::vector<double> split_numbers(const std::string& text, const std::string& option, size_t count);
/// "x,y,theta" with theta in radians or with a "deg" suffix, wrapped to (-pi, pi].
[[nodiscard]] geometry::Pose parse_pose(const std::string& text, const std::string& option);

struct PlanOptions {
  CommonOptions common;
  std::string start, goal, out, svg, planner = "mvn";
  bool shortcut = false;
  std::vector<std::pair<std::string, double>> params;
  std::vector<std::string> raw_params;
  NoiseFlags noise;
  double probability = 0.9;
  /// mvn: finest local refinement level near tight spots (0: none; docs/narrow_passages.md).
  int refine_levels = 2;
};
int run_plan(const PlanOptions& o);

int run_validate(const CommonOptions& o, const std::string& path_file);
int run_simulate(const CommonOptions& o, const std::string& path_file, const NoiseFlags& flags, uint64_t runs,
                 uint64_t seed);
int run_cspace(const CommonOptions& o, const std::string& dump, bool check, uint64_t check_codes);
int run_reproduce();
int run_demo(const std::filesystem::path& data, const std::filesystem::path& out_dir);

/// bench, bench-merge, bench-report (cmd_bench.cpp): registered after the other verbs; the exit
/// status when one of them was chosen.
void register_bench(CLI::App& cli);
[[nodiscard]] std::optional<int> run_bench_if_selected();

}  // namespace mvnplan::app
