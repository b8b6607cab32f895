#include "commands.hpp"

#include <filesystem>
#include <utility>

#include "path_io.hpp"

namespace mvnplan::app {
namespace {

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
  r.plan_cmd->add_option("--planner", r.plan.planner,
                         "mvn (paper 7.2-7.4 only), mvn+refine, turn-points, turn-points+mvn, turn-points+mvn+refine, "
                         "mvn-holonomic (7.1), mvn-robust-paper (8 as written), mvn-robust (8 extended, certified); "
                         "`mvnplan planners` says what each runs")
      ->capture_default_str();
  r.plan_cmd->add_option("--svg", r.plan.svg, "write a picture of the map, the cells used and the path");
  r.plan_cmd->add_flag("--shortcut", r.plan.shortcut, "post-process: shortcut the path (keeps it exactly collision-free)");
  r.plan_cmd->add_option("--param", r.plan.raw_params, "planner parameter name=value (repeatable)");
  r.plan_cmd->add_option("--refine", r.plan.refine_levels,
                         "refining planners (+refine): finest refinement level near tight spots, 1:4 (default 2)");
  r.plan_cmd->add_option("--time-limit", r.plan.time_limit_s,
                         "seconds the query may take (model build apart); at the limit: no path, reason timeout "
                         "(0: no limit)")
      ->check(CLI::Range(0.0, 86400.0))
      ->capture_default_str();
  r.plan_cmd->add_option("--probability", r.plan.probability, "mvn-robust: whole-path success probability (certified); mvn-robust-paper: per pose")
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
  check_plan_values(o);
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
    for (auto& param : parse_params(r.plan.raw_params)) r.plan.params.push_back(std::move(param));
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
