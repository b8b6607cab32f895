// `mvnplan validate` (the exact check of a path) and `mvnplan simulate` (Monte Carlo under
// the odometry noise model); the reports are core.hpp's.
#include <iostream>

#include "commands.hpp"
#include "path_io.hpp"

namespace mvnplan::app {

int run_validate(const CommonOptions& o, const std::string& path_file) {
  const geometry::Map map = load_map(o);
  const geometry::Robot robot = geometry::Robot::load(o.robot);
  const PathDoc path = read_path(path_file);
  const CheckReport report = validate_report(map, robot, path, path_file);
  std::cout << report.json.dump(2) << "\n";
  return report.status;
}

int run_simulate(const CommonOptions& o, const std::string& path_file, const NoiseFlags& flags, uint64_t runs,
                 uint64_t seed) {
  const geometry::Map map = load_map(o);
  const geometry::Robot robot = geometry::Robot::load(o.robot);
  const PathDoc path = read_path(path_file);
  std::cout << simulate_report(map, robot, path, path_file, flags, runs, seed).dump(2) << "\n";
  return 0;
}

}  // namespace mvnplan::app
