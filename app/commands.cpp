#include "commands.hpp"

#include <memory>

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
};

Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace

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
}

ModelOptions model_options(const CommonOptions& o) {
  return ModelOptions{.sectors = o.angles,
                      .resolution = o.resolution,
                      .construction = o.construction == "paper" ? cspace::Construction::Paper
                                                                : cspace::Construction::Dilation};
}

geometry::Map load_map(const CommonOptions& o) {
  if (!(o.cell_size > 0) || o.cell_size > 1e6) {
    throw geometry::InputError("command line", "--cell-size", "must be a positive number of metres, got " +
                                                                   std::to_string(o.cell_size));
  }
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
}

int run_selected(CLI::App& cli) {
  Registry& r = registry();
  (void)cli;
  if (r.cspace_cmd->parsed()) return run_cspace(r.cspace, r.cspace_dump, r.cspace_check, r.cspace_check_codes);
  if (r.demo_cmd->parsed()) return run_demo(r.demo_data, r.demo_out);
  if (r.reproduce_cmd->parsed()) return run_reproduce();
  return 2;
}

}  // namespace mvnplan::app
