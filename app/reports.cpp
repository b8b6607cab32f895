// The reports of `mvnplan validate`, `simulate` and `cspace` (core.hpp), as they are printed.
#include <chrono>
#include <cmath>
#include <numbers>

#include "core.hpp"
#include "mvnplan/mvn/bitmap.hpp"
#include "mvnplan/validation/exact.hpp"
#include "mvnplan/validation/monte_carlo.hpp"

namespace mvnplan::app {

CheckReport validate_report(const geometry::Map& map, const geometry::Robot& robot, const PathDoc& path,
                            const std::string& path_name) {
  CheckReport report;
  nlohmann::ordered_json& j = report.json;
  j["path"] = path_name;
  if (path.status != "solved") {
    j["valid"] = false;
    j["problem"] = "status is " + path.status;
    report.status = 1;
    return report;
  }
  const validation::ExactWorld world(map, robot);
  const auto r = validation::check_path(world, path.poses);
  j["valid"] = r.valid;
  if (!r.valid) {
    j["first_bad_step"] = r.first_bad_step;
    j["problem"] = r.problem;
  }
  j["length_m"] = r.length_m;
  j["rotation_rad"] = r.rotation_rad;
  j["rotations"] = r.rotations;
  j["drives"] = r.drives;
  j["exact_fallbacks"] = world.exact_fallbacks();
  report.status = r.valid ? 0 : 1;
  return report;
}

nlohmann::ordered_json simulate_report(const geometry::Map& map, const geometry::Robot& robot, const PathDoc& path,
                                       const std::string& path_name, const NoiseFlags& flags, uint64_t runs,
                                       uint64_t seed) {
  if (runs == 0 || runs > 10'000'000) {
    throw geometry::InputError("command line", "--runs", "must be between 1 and 10000000, got " + std::to_string(runs));
  }
  if (path.status != "solved") throw geometry::InputError(path_name, "status", "only a solved path can be simulated");
  // The noise model: the path's own (robust plans carry it), else the robot's; flags override.
  geometry::Odometry odo = path.uncertainty ? path.uncertainty->odometry : robot.odometry();
  apply_noise_flags(flags, odo);
  const validation::ExactWorld world(map, robot);
  const auto r = validation::simulate(world, path.poses, path.relocalize, odo, runs, seed);
  nlohmann::ordered_json j;
  j["path"] = path_name;
  j["runs"] = r.runs;
  j["seed"] = seed;
  j["successes"] = r.successes;
  j["success_rate"] = r.success_rate;
  j["wilson95"] = {r.wilson95[0], r.wilson95[1]};
  j["noise"] = {{"sigma_d", odo.sigma_d}, {"sigma_drift", odo.sigma_drift}, {"sigma_rot", odo.sigma_rot},
                {"initial_sigma", {odo.initial_sigma[0], odo.initial_sigma[1], odo.initial_sigma[2]}}};
  j["first_collision_at_primitive"] = r.first_collision_at;
  if (path.uncertainty) {
    j["claimed"] = path.uncertainty->probability;
    // holds: the 95 % interval reaches the claim (the runs do not refute it); confirmed: its
    // lower end does (the runs support it).
    j["holds"] = r.wilson95[1] >= path.uncertainty->probability;
    j["confirmed"] = r.wilson95[0] >= path.uncertainty->probability;
  }
  return j;
}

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
                  {"contour_row_intervals", stats.contour_runs},
                  {"robot_codes", stats.robot_codes},
                  {"robot_runs", stats.robot_runs},
                  {"track_boxes", stats.track_boxes},
                  {"track_intervals", stats.track_intervals}};
  }
  // How each step ran: on what representation, its time and the codes it produced.
  nlohmann::ordered_json steps;
  for (const auto& s : stats.steps) steps[s.step] = {{"method", s.method}, {"wall_ms", s.ms}, {"cpu_ms", s.cpu_ms}, {"codes", s.codes}};
  j["steps"] = steps;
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

void for_each_cspace_box(const cspace::BuiltModel& built, const std::function<void(const std::array<double, 6>&)>& f) {
  const auto& frame = built.frame;
  const auto box = [&](const mvn::Code& c, double t0, double t1) {
    f({frame.x_of(c.min(0)), frame.x_of(c.max(0) + 1.0), frame.y_of(c.min(1)), frame.y_of(c.max(1) + 1.0), t0, t1});
  };
  const double pi = std::numbers::pi;
  for (const auto& c : built.model.codes) {
    double lo = frame.sector_lo(static_cast<int>(c.min(2))), hi = frame.sector_hi(static_cast<int>(c.max(2)));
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
}

std::string cspace_dump(const cspace::BuiltModel& built) {
  std::string out = "{\"format\": \"mvnplan-cspace/1\", \"boxes\": [\n";
  bool first = true;
  for_each_cspace_box(built, [&](const std::array<double, 6>& b) {
    const nlohmann::json j = {b[0], b[1], b[2], b[3], b[4], b[5]};
    out += (first ? "" : ",\n") + j.dump();
    first = false;
  });
  return out + "\n]}\n";
}

}  // namespace mvnplan::app
