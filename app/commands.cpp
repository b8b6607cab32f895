#include "commands.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>

#include "path_io.hpp"

namespace mvnplan::app {
namespace {

// Shortest round-trip decimal ("0.05", "-1", "nan"), for messages.
std::string shortest(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::array<char, 64> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), res.ptr);
}

struct Registry {
  CommonOptions cspace;
  std::string cspace_dump;
  bool cspace_check = false;
  uint64_t cspace_check_codes = 0;
  std::string demo_data = "data";
  std::string demo_out = "out";
  CLI::App* cspace_cmd = nullptr;
  CLI::App* demo_cmd = nullptr;
  CLI::App* reproduce_cmd = nullptr;
  CommonOptions validate;
  std::string validate_path;
  CLI::App* validate_cmd = nullptr;
  CommonOptions simulate;
  std::string simulate_path;
  NoiseFlags simulate_noise;
  uint64_t simulate_runs = 1000;
  uint64_t simulate_seed = 1;
  CLI::App* simulate_cmd = nullptr;
  PlanOptions plan;
  bool plan_reproducible = false;
  CLI::App* plan_cmd = nullptr;
};

Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace

void add_map_robot_options(CLI::App& sub, CommonOptions& o) {
  sub.add_option("--map", o.map, "map file: *.json polygon map, *.yaml ROS map_server, *.map MovingAI")->required();
  sub.add_option("--robot", o.robot, "robot file (mvnplan-robot/1 JSON)")->required();
  sub.add_option("--cell-size", o.cell_size, "metres per cell of a MovingAI map")->capture_default_str();
}

void add_noise_flags(CLI::App& sub, NoiseFlags& f) {
  sub.add_option("--sigma-d", f.sigma_d, "distance noise, m per sqrt(m) (default: the robot's odometry)");
  sub.add_option("--sigma-drift", f.sigma_drift, "heading drift while driving, rad per sqrt(m)");
  sub.add_option("--sigma-rot", f.sigma_rot, "heading noise of a rotation, rad per sqrt(rad)");
  sub.add_option("--initial-sigma", f.initial_sigma, "initial pose sigmas sx,sy,stheta (m, m, rad)");
}

std::vector<double> split_numbers(const std::string& text, const std::string& option, size_t count) {
  std::vector<double> out;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = text.find(',', start);
    const std::string part = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    std::string rest = part.substr(used);
    if (out.size() == 2 && count == 3 && rest == "deg") {
      v = v * std::numbers::pi / 180.0;
      rest.clear();
    }
    if (used == 0 || !rest.empty() || !std::isfinite(v)) {
      throw geometry::InputError("command line", option, "'" + part + "' is not a finite number");
    }
    out.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (out.size() != count) {
    throw geometry::InputError("command line", option, "expected " + std::to_string(count) +
                                                           " comma-separated numbers, got '" + text + "'");
  }
  return out;
}

geometry::Pose parse_pose(const std::string& text, const std::string& option) {
  const auto v = split_numbers(text, option, 3);
  return {v[0], v[1], geometry::wrap_angle(v[2])};
}

void add_common_options(CLI::App& sub, CommonOptions& o) {
  sub.add_option("--map", o.map, "map file: *.json polygon map, *.yaml ROS map_server, *.map MovingAI")->required();
  sub.add_option("--robot", o.robot, "robot file (mvnplan-robot/1 JSON)")->required();
  sub.add_option("--angles", o.angles, "orientation sectors, a power of two up to 256")->capture_default_str();
  sub.add_option("--resolution", o.resolution,
                 "metres per cell (default: the map's own for grid maps, 0.05 for polygon maps)");
  sub.add_option("--cell-size", o.cell_size, "metres per cell of a MovingAI map")->capture_default_str();
  sub.add_option("--construction", o.construction,
                 "configuration-space construction: 'dilation' (direct) or 'paper' (section 6.2 steps 1-6)")
      ->capture_default_str()
      ->check(CLI::IsMember({"dilation", "paper"}));
  sub.add_option("--max-memory", o.max_memory,
                 "refuse a model estimated to need more memory than this, e.g. 800MiB or 2GiB (default: half "
                 "the physical memory)");
}

std::uint64_t parse_memory_size(const std::string& text, const std::string& option) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  const std::string unit = used == 0 ? std::string() : text.substr(used);
  double scale = 0;
  if (unit.empty() || unit == "M" || unit == "MiB" || unit == "MB") scale = 1024.0 * 1024.0;
  if (unit == "K" || unit == "KiB" || unit == "KB") scale = 1024.0;
  if (unit == "G" || unit == "GiB" || unit == "GB") scale = 1024.0 * 1024.0 * 1024.0;
  if (unit == "T" || unit == "TiB" || unit == "TB") scale = 1024.0 * 1024.0 * 1024.0 * 1024.0;
  if (used == 0 || scale == 0 || !std::isfinite(v) || !(v > 0) || v * scale >= 1.8e19 || v * scale < 1.0) {
    throw geometry::InputError("command line", option,
                               "expected a positive size such as 800MiB or 2GiB (a bare number is MiB), got '" +
                                   text + "'");
  }
  return static_cast<std::uint64_t>(v * scale);
}

cspace::ModelOptions model_options(const CommonOptions& o) {
  cspace::ModelOptions options;
  options.sectors = o.angles;
  options.resolution = o.resolution;
  options.construction = o.construction == "paper" ? cspace::Construction::Paper : cspace::Construction::Dilation;
  options.max_memory_bytes =
      o.max_memory.empty() ? cspace::default_max_memory_bytes() : parse_memory_size(o.max_memory, "--max-memory");
  return options;
}

geometry::Map load_map(const CommonOptions& o) {
  if (!(o.cell_size > 0) || o.cell_size > 1e6) {
    throw geometry::InputError("command line", "--cell-size", "must be a positive number of metres up to 1e6, got " +
                                                                   shortest(o.cell_size));
  }
  if (o.resolution && !(std::isfinite(*o.resolution) && *o.resolution > 0)) {
    throw geometry::InputError("command line", "--resolution",
                               "must be a positive number of metres per cell, got " + shortest(*o.resolution));
  }
  if (!o.max_memory.empty()) (void)parse_memory_size(o.max_memory, "--max-memory");
  return geometry::Map::load(o.map, geometry::MapLoadOptions{.cell_size = o.cell_size});
}

void register_commands(CLI::App& cli) {
  Registry& r = registry();
  r.cspace_cmd = cli.add_subcommand("cspace", "build the configuration-space model and print its statistics (JSON)");
  add_common_options(*r.cspace_cmd, r.cspace);
  r.cspace_cmd->add_option("--dump", r.cspace_dump, "write the free boxes (mvnplan-cspace/1 JSON)");
  r.cspace_cmd->add_flag("--check", r.cspace_check,
                         "run the exact oracle: every CONFIG box against the exact obstacles (CGAL)");
  r.cspace_cmd->add_option("--check-codes", r.cspace_check_codes,
                           "with --check: check at most this many codes, evenly spaced (0: all)")
      ->capture_default_str();

  r.demo_cmd = cli.add_subcommand("demo", "the main job on the embedded default map and robot");
  r.demo_cmd->add_option("--data", r.demo_data, "folder holding apartment.json and wheelchair.json")
      ->capture_default_str();
  r.demo_cmd->add_option("--out-dir", r.demo_out, "folder for the outputs")->capture_default_str();

  r.reproduce_cmd = cli.add_subcommand("reproduce", "print the paper's figures rebuilt (Markdown)");

  r.plan_cmd = cli.add_subcommand("plan", "plan a path from start to goal (mvnplan-path/1)");
  add_common_options(*r.plan_cmd, r.plan.common);
  r.plan_cmd->add_option("--start", r.plan.start, "start pose x,y,theta (theta in rad, or with a deg suffix)")->required();
  r.plan_cmd->add_option("--goal", r.plan.goal, "goal pose x,y,theta")->required();
  r.plan_cmd->add_option("--out", r.plan.out, "path file to write (mvnplan-path/1)")->required();
  r.plan_cmd->add_option("--planner", r.plan.planner, "mvn (section 7.2-7.4), mvn-holonomic (7.1), mvn-robust (8)")
      ->capture_default_str();
  r.plan_cmd->add_option("--svg", r.plan.svg, "write a picture of the map, the cells used and the path");
  r.plan_cmd->add_flag("--shortcut", r.plan.shortcut, "post-process: shortcut the path (keeps it exactly collision-free)");
  r.plan_cmd->add_option("--param", r.plan.raw_params, "planner parameter name=value (repeatable)");
  r.plan_cmd->add_option("--refine", r.plan.refine_levels, "mvn: refine near tight spots up to this level (0: off)")
      ->check(CLI::Range(0, 4))
      ->capture_default_str();
  r.plan_cmd->add_option("--probability", r.plan.probability, "mvn-robust: whole-path success probability")
      ->capture_default_str();
  add_noise_flags(*r.plan_cmd, r.plan.noise);
  r.plan_cmd->add_flag("--reproducible", r.plan_reproducible,
                       "leave the wall-clock times (stats keys ending in _ms) out of the path file, so that the "
                       "same inputs give a byte-identical file");

  r.validate_cmd = cli.add_subcommand("validate", "exact check of a path: every rotation and drive against the map");
  add_map_robot_options(*r.validate_cmd, r.validate);
  r.validate_cmd->add_option("--path", r.validate_path, "path file (mvnplan-path/1)")->required();

  r.simulate_cmd = cli.add_subcommand("simulate", "Monte Carlo execution of a path under the odometry noise model");
  add_map_robot_options(*r.simulate_cmd, r.simulate);
  r.simulate_cmd->add_option("--path", r.simulate_path, "path file (mvnplan-path/1)")->required();
  r.simulate_cmd->add_option("--runs", r.simulate_runs, "executions")->capture_default_str();
  r.simulate_cmd->add_option("--seed", r.simulate_seed, "random seed")->capture_default_str();
  add_noise_flags(*r.simulate_cmd, r.simulate_noise);
  register_bench(cli);
}

namespace {

// An output file must be creatable: its folder exists (checked before any work, so a bad
// --svg never leaves the --out file behind).
void check_output_path(const std::string& file, const std::string& option) {
  if (file.empty()) return;
  const std::filesystem::path p(file);
  std::error_code ec;
  if (std::filesystem::is_directory(p, ec)) {
    throw geometry::InputError(file, "output", "is a directory (" + option + " needs a file name)");
  }
  const std::filesystem::path dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(dir, ec)) {
    throw geometry::InputError(file, "output", "cannot be written: folder '" + dir.string() + "' does not exist");
  }
}

// The plan flags that are checked before any file is read.
void check_plan_options(const PlanOptions& o) {
  if (!(o.probability > 0 && o.probability < 1)) {
    throw geometry::InputError("command line", "--probability",
                               "must be strictly between 0 and 1, got " + shortest(o.probability));
  }
  geometry::Odometry probe;
  apply_noise_flags(o.noise, probe);
  check_output_path(o.out, "--out");
  check_output_path(o.svg, "--svg");
  if (!o.svg.empty() && std::filesystem::path(o.svg).lexically_normal() == std::filesystem::path(o.out).lexically_normal()) {
    throw geometry::InputError("command line", "--svg", "names the same file as --out ('" + o.out + "')");
  }
}

}  // namespace

int run_selected(CLI::App& cli) {
  Registry& r = registry();
  (void)cli;
  if (const auto bench = run_bench_if_selected()) return *bench;
  if (r.cspace_cmd->parsed()) {
    check_output_path(r.cspace_dump, "--dump");
    return run_cspace(r.cspace, r.cspace_dump, r.cspace_check, r.cspace_check_codes);
  }
  if (r.demo_cmd->parsed()) return run_demo(r.demo_data, r.demo_out);
  if (r.reproduce_cmd->parsed()) return run_reproduce();
  if (r.validate_cmd->parsed()) return run_validate(r.validate, r.validate_path);
  if (r.plan_cmd->parsed()) {
    for (const auto& raw : r.plan.raw_params) {
      const auto eq = raw.find('=');
      if (eq == std::string::npos || eq == 0) {
        throw geometry::InputError("command line", "--param", "expected name=value, got '" + raw + "'");
      }
      const auto v = split_numbers(raw.substr(eq + 1), "--param " + raw.substr(0, eq), 1);
      r.plan.params.emplace_back(raw.substr(0, eq), v[0]);
    }
    check_plan_options(r.plan);
    set_reproducible_output(r.plan_reproducible);
    return run_plan(r.plan);
  }
  if (r.simulate_cmd->parsed()) {
    return run_simulate(r.simulate, r.simulate_path, r.simulate_noise, r.simulate_runs, r.simulate_seed);
  }
  return 2;
}

}  // namespace mvnplan::app
