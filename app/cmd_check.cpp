// `mvnplan validate` (the exact check of a path) and `mvnplan simulate` (Monte Carlo under
// the odometry noise model).
#include <cmath>
#include <iostream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "mvnplan/validation/exact.hpp"
#include "mvnplan/validation/monte_carlo.hpp"
#include "path_io.hpp"

namespace mvnplan::app {

int run_validate(const CommonOptions& o, const std::string& path_file) {
  const geometry::Map map = load_map(o);
  const geometry::Robot robot = geometry::Robot::load(o.robot);
  const PathDoc path = read_path(path_file);
  nlohmann::ordered_json j;
  j["path"] = path_file;
  if (path.status != "solved") {
    j["valid"] = false;
    j["problem"] = "status is " + path.status;
    std::cout << j.dump(2) << "\n";
    return 1;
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
  std::cout << j.dump(2) << "\n";
  return r.valid ? 0 : 1;
}

int run_simulate(const CommonOptions& o, const std::string& path_file, const NoiseFlags& flags, uint64_t runs,
                 uint64_t seed) {
  const geometry::Map map = load_map(o);
  const geometry::Robot robot = geometry::Robot::load(o.robot);
  const PathDoc path = read_path(path_file);
  if (runs == 0 || runs > 10'000'000) {
    throw geometry::InputError("command line", "--runs", "must be between 1 and 10000000, got " + std::to_string(runs));
  }
  if (path.status != "solved") throw geometry::InputError(path_file, "status", "only a solved path can be simulated");
  // The noise model: the path's own (robust plans carry it), else the robot's; flags override.
  geometry::Odometry odo = path.uncertainty ? path.uncertainty->odometry : robot.odometry();
  apply_noise_flags(flags, odo);
  const validation::NoiseModel noise{.sigma_d = odo.sigma_d,
                                     .sigma_drift = odo.sigma_drift,
                                     .sigma_rot = odo.sigma_rot,
                                     .initial_sigma = odo.initial_sigma};
  const validation::ExactWorld world(map, robot);
  const auto r = validation::simulate(world, path.poses, path.relocalize, noise, runs, seed);
  nlohmann::ordered_json j;
  j["path"] = path_file;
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
    j["holds"] = r.wilson95[1] >= path.uncertainty->probability;
  }
  std::cout << j.dump(2) << "\n";
  return 0;
}

void apply_noise_flags(const NoiseFlags& f, geometry::Odometry& odo) {
  const auto check = [](std::optional<double> v, const char* flag) {
    if (v && !(std::isfinite(*v) && *v >= 0)) {
      throw geometry::InputError("command line", flag, "must be a non-negative number, got " + std::to_string(*v));
    }
  };
  check(f.sigma_d, "--sigma-d");
  check(f.sigma_drift, "--sigma-drift");
  check(f.sigma_rot, "--sigma-rot");
  if (f.sigma_d) odo.sigma_d = *f.sigma_d;
  if (f.sigma_drift) odo.sigma_drift = *f.sigma_drift;
  if (f.sigma_rot) odo.sigma_rot = *f.sigma_rot;
  if (f.initial_sigma) {
    const auto parts = split_numbers(*f.initial_sigma, "--initial-sigma", 3);
    for (size_t k = 0; k < 3; ++k) {
      if (parts[k] < 0) throw geometry::InputError("command line", "--initial-sigma", "must not be negative");
      odo.initial_sigma[k] = parts[k];
    }
  }
}

}  // namespace mvnplan::app
