// `mvnplan cspace`: the configuration-space model's statistics, and its free boxes (the
// reports are core.hpp's).
#include <iostream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "output.hpp"
#include "mvnplan/validation/exact.hpp"
#include "report.hpp"

namespace mvnplan::app {

int run_cspace(const CommonOptions& o, const std::string& dump, bool check, uint64_t check_codes) {
  const geometry::Map map = load_map(o);
  const geometry::Robot robot = geometry::Robot::load(o.robot);
  const cspace::BuiltModel built = cspace::build_model(map, robot, model_options(o));
  auto stats = cspace_statistics(map, robot, built, o.construction);
  int status = 0;
  if (check) {
    const validation::ExactWorld world(map, robot);
    const auto report = validation::check_model(world, built.model, built.frame, {.max_codes = check_codes});
    stats["oracle"] = {{"codes", report.codes},
                       {"codes_checked", report.codes_checked},
                       {"violations", report.violations},
                       {"examples", report.examples},
                       {"blocked_voxels_sampled", report.blocked_sampled},
                       {"blocked_with_free_centre", report.blocked_centre_free},
                       {"over_approximation",
                        report.blocked_sampled ? static_cast<double>(report.blocked_centre_free) /
                                                     static_cast<double>(report.blocked_sampled)
                                               : 0.0},
                       {"exact_fallbacks", report.exact_fallbacks},
                       {"time_ms", report.ms}};
    if (report.violations > 0) status = 1;
  }
  if (!dump.empty()) write_file_atomically(dump, cspace_dump(built));
  std::cout << stats.dump(2) << "\n";
  return status;
}

}  // namespace mvnplan::app
