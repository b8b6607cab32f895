// The verbs of the command line. Each registers its options on the CLI11 app; the one the
// user chose runs after parsing. The options and the work shared with the Python module are
// in core.hpp.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "core.hpp"

namespace mvnplan::app {

void register_commands(CLI::App& cli);
/// Runs the chosen verb; returns the exit status.
int run_selected(CLI::App& cli);

void add_common_options(CLI::App& sub, CommonOptions& o);
/// --map, --robot and --cell-size only (verbs that build no model).
void add_map_robot_options(CLI::App& sub, CommonOptions& o);
void add_noise_flags(CLI::App& sub, NoiseFlags& f);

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
