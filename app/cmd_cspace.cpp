// `mvnplan cspace`: the configuration-space model's statistics, and its free boxes.
#include <chrono>
#include <cmath>
#include <iostream>
#include <numbers>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "output.hpp"
#include "mvnplan/validation/exact.hpp"
#include "report.hpp"

namespace mvnplan::app {

nlohmann::ordered_json cspace_statistics(const geometry::Map& map, const geometry::Robot& robot,
                                         const cspace::BuiltModel& built, const std::string& construction) {
  const auto& stats = built.model.stats;
  const auto& space = built.model.space;
  const uint64_t total = space.cell_count();
  const auto t0 = std::chrono::steady_clock::now();
  const uint64_t octree = mvn::ntree_leaves(mvn::rasterize(built.model.codes, space));
  const double octree_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::ordered_json j;
  j["format"] = "mvnplan-cspace-stats/1";
  j["map"] = map.source();
  j["robot"] = robot.source();
  j["grid"] = {{"side", built.grid.side()},
               {"resolution", built.grid.resolution},
               {"origin", {built.grid.x0, built.grid.y0}},
               {"blocked_cells", built.blocked.blocked_count()}};
  j["sectors"] = built.frame.sectors;
  j["construction"] = construction;
  j["codes"] = {{"before_fusion", stats.codes_before_fusion}, {"after_fusion", stats.codes_after_fusion}};
  j["tree_nodes"] = stats.tree_nodes;
  j["octree_leaves"] = octree;
  j["voxels"] = {{"total", total},
                 {"free", stats.free_voxels},
                 {"free_fraction", static_cast<double>(stats.free_voxels) / static_cast<double>(total)}};
  if (construction == "paper") {
    j["paper"] = {{"contour_codes", stats.contour_codes},
                  {"robot_codes", stats.robot_codes},
                  {"track_boxes", stats.track_codes}};
  }
  nlohmann::ordered_json times;
  times["rasterize"] = built.rasterize_ms;
  times["robot_masks"] = built.masks_ms;
  for (const auto& s : stats.stages) times[s.stage] = s.ms;
  times["build_total"] = built.rasterize_ms + built.masks_ms + built.build_ms;
  times["octree_count"] = octree_ms;
  j["time_ms"] = times;
  j["peak_memory_mib"] = cspace::peak_memory_mib();
  return j;
}

std::string cspace_dump(const cspace::BuiltModel& built) {
  const auto& f = built.frame;
  std::string out = "{\"format\": \"mvnplan-cspace/1\", \"boxes\": [\n";
  bool first = true;
  auto box = [&](const mvn::Code& c, double t0, double t1) {
    nlohmann::json b = {f.x_of(c.min(0)), f.x_of(c.max(0) + 1.0), f.y_of(c.min(1)), f.y_of(c.max(1) + 1.0), t0, t1};
    out += (first ? "" : ",\n") + b.dump();
    first = false;
  };
  const double pi = std::numbers::pi;
  for (const auto& c : built.model.codes) {
    double lo = f.sector_lo(static_cast<int>(c.min(2))), hi = f.sector_hi(static_cast<int>(c.max(2)));
    if (lo >= pi) {
      lo -= 2 * pi;
      hi -= 2 * pi;
    }
    if (hi > pi) {
      box(c, lo, pi);  // wraps past pi: split in two
      box(c, -pi, hi - 2 * pi);
    } else {
      box(c, lo, hi);
    }
  }
  return out + "\n]}\n";
}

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
