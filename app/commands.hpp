// The verbs of the command line. Each registers its options on the CLI11 app; the one the
// user chose runs after parsing.
#pragma once

#include <CLI/CLI.hpp>

#include <filesystem>
#include <optional>
#include <string>

#include "model.hpp"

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
};
void add_common_options(CLI::App& sub, CommonOptions& o);
[[nodiscard]] ModelOptions model_options(const CommonOptions& o);
[[nodiscard]] geometry::Map load_map(const CommonOptions& o);

int run_cspace(const CommonOptions& o, const std::string& dump, bool check, uint64_t check_codes);
int run_reproduce();
int run_demo(const std::filesystem::path& data, const std::filesystem::path& out_dir);

}  // namespace mvnplan::app
