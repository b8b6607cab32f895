// The option checks of the command line and their messages (core.hpp).
#include <array>
#include "mvnplan/core/number_text.hpp"
#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "core.hpp"

namespace mvnplan::app {

namespace {

// The number text begins with (std::stod), and how many characters it took (0: none).
double leading_number(const std::string& text, size_t& used) {
  used = 0;
  try {
    return std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
    return 0;
  }
}

}  // namespace

std::string fixed_decimals(double v, int digits) {
  if (!std::isfinite(v)) return shortest(v);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string shortest(double v) { return shortest_text(v); }

std::vector<double> split_numbers(const std::string& text, const std::string& option, size_t count) {
  std::vector<double> out;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = text.find(',', start);
    const std::string part = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    size_t used = 0;
    double v = leading_number(part, used);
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

std::vector<std::pair<std::string, std::string>> parse_params(const std::vector<std::string>& raw) {
  std::vector<std::pair<std::string, std::string>> params;
  for (const auto& text : raw) {
    const auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw geometry::InputError("command line", "--param", "expected name=value, got '" + text + "'");
    }
    params.emplace_back(text.substr(0, eq), text.substr(eq + 1));
  }
  return params;
}

std::uint64_t parse_memory_size(const std::string& text, const std::string& option) {
  size_t used = 0;
  const double v = leading_number(text, used);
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

void check_common_options(const CommonOptions& o) {
  if (!(o.cell_size > 0) || o.cell_size > 1e6) {
    throw geometry::InputError("command line", "--cell-size", "must be a positive number of metres up to 1e6, got " +
                                                                   shortest(o.cell_size));
  }
  if (o.resolution && !(std::isfinite(*o.resolution) && *o.resolution > 0)) {
    throw geometry::InputError("command line", "--resolution",
                               "must be a positive number of metres per cell, got " + shortest(*o.resolution));
  }
  if (!o.max_memory.empty()) (void)parse_memory_size(o.max_memory, "--max-memory");
}

geometry::Map load_map(const CommonOptions& o) {
  check_common_options(o);
  return geometry::Map::load(o.map, geometry::MapLoadOptions{.cell_size = o.cell_size});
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

geometry::InputError with_flags(const geometry::InputError& e) {
  if (const auto* big = dynamic_cast<const cspace::ModelTooLarge*>(&e)) {
    const cspace::ModelTooLarge::Words flags{
        .limit = "--max-memory", .resolution = "--resolution", .sectors = "--angles", .larger = "--max-memory"};
    return {e.source(), e.place(),
            cspace::ModelTooLarge::describe(big->side, big->sectors, big->need_bytes, big->limit_bytes, flags)};
  }
  const bool command_line = e.source() == "command line";
  if (command_line && e.place() == "sectors") return {e.source(), "--angles", e.problem()};
  if (command_line && e.place() == "shard") return {e.source(), "--shard", e.problem()};
  if (e.place() == "results folder") return {e.source(), "--out", "cannot create the results folder"};
  if (e.place() == "checker") return {e.source(), "file", e.problem() + " (--checker FILE)"};
  return e;
}

void check_plan_values(const PlanOptions& o) {
  if (!(o.probability > 0 && o.probability < 1)) {
    throw geometry::InputError("command line", "--probability",
                               "must be strictly between 0 and 1, got " + shortest(o.probability));
  }
  geometry::Odometry probe;
  apply_noise_flags(o.noise, probe);
}

}  // namespace mvnplan::app
