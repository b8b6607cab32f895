#include "mvnplan/cspace/from_geometry.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "mvnplan/core/stopwatch.hpp"

namespace mvnplan::cspace {

BuiltModel build_model(const geometry::Map& map, const geometry::Robot& robot, const ModelOptions& options) {
  geometry::check_sector_count(options.sectors);
  geometry::check_robot_fits(robot, map);
  BuiltModel out;
  if (!options.window) {
    out.grid = geometry::choose_grid(map, options.resolution, options.max_log2_side);
  } else {
    const geometry::Bounds& w = *options.window;
    if (!(std::isfinite(w.xmin) && std::isfinite(w.ymin) && std::isfinite(w.xmax) && std::isfinite(w.ymax)) ||
        !(w.xmax > w.xmin && w.ymax > w.ymin)) {
      throw std::invalid_argument("build_model: the window must be a finite rectangle of positive area");
    }
    const double r = options.resolution.value_or(map.native_resolution().value_or(0.05));
    if (!std::isfinite(r) || !(r > 0.0)) {
      throw std::invalid_argument("build_model: the window's resolution must be positive and finite");
    }
    const double cells = std::ceil(std::max(w.width(), w.height()) / r);
    int log2 = 0;
    while (log2 < options.max_log2_side && static_cast<double>(1 << log2) < cells) ++log2;
    out.grid = geometry::GridSpec{w.xmin, w.ymin, r, log2};
  }
  if (options.max_memory_bytes > 0) {
    const double reach = std::ceil(robot.radius() / out.grid.resolution) + 1.0;
    const int reach_cells = static_cast<int>(std::min(reach, 1e9));
    const std::uint64_t need =
        estimate_model_bytes(out.grid.log2_side, options.sectors, options.construction, reach_cells);
    if (need > options.max_memory_bytes) {
      throw ModelTooLarge(map.source(), out.grid.side(), options.sectors, need, options.max_memory_bytes);
    }
  }
  auto t0 = std::chrono::steady_clock::now();
  out.blocked = geometry::rasterize(map, out.grid);
  out.rasterize_ms = ms_since(t0);

  t0 = std::chrono::steady_clock::now();
  const std::vector<SectorMask> masks = geometry::robot_sector_masks(robot, options.sectors, out.grid.resolution);
  out.masks_ms = ms_since(t0);

  t0 = std::chrono::steady_clock::now();
  out.model = build(out.blocked, masks, {.construction = options.construction});
  out.build_ms = ms_since(t0);

  out.frame = out.grid;
  out.frame.sectors = options.sectors;
  return out;
}

ModelTooLarge::ModelTooLarge(const std::string& map, int side_cells, int sector_count, std::uint64_t need,
                             std::uint64_t limit)
    : geometry::InputError(map, "model size", describe(side_cells, sector_count, need, limit, {})),
      side(side_cells),
      sectors(sector_count),
      need_bytes(need),
      limit_bytes(limit) {}

std::string ModelTooLarge::describe(int side, int sectors, std::uint64_t need, std::uint64_t limit, const Words& words) {
  const auto mib = [](std::uint64_t b) { return std::to_string((b + (1U << 20) - 1) >> 20); };
  std::string text = "a ";
  text.append(std::to_string(side)).append(" x ").append(std::to_string(side)).append(" grid with ");
  text.append(std::to_string(sectors)).append(" sectors needs an estimated ").append(mib(need));
  text.append(" MiB, more than the ").append(words.limit).append(" limit of ").append(mib(limit));
  text.append(" MiB; choose a coarser ").append(words.resolution).append(", fewer ").append(words.sectors);
  text.append(" or a larger ").append(words.larger);
  return text;
}

std::uint64_t estimate_model_bytes(int log2_side, int sectors, Construction construction, int reach_cells) {
  const auto side = static_cast<std::uint64_t>(1) << std::clamp(log2_side, 0, 16);
  const auto cells = side * side;
  const auto voxel_bytes = cells * static_cast<std::uint64_t>(std::max(sectors, 1)) / 8 + 8;
  const auto workers = static_cast<std::uint64_t>(std::clamp(std::thread::hardware_concurrency(), 1U, 8U));
  const auto row_bytes = (side + 2 * static_cast<std::uint64_t>(std::max(reach_cells, 0)) + 2) / 8 + 8;
  std::uint64_t bytes = std::uint64_t{16} << 20;           // the program itself (libraries, map, robot)
  bytes += 3 * cells;                                      // blocked grid: rasterised, copied, padded rows
  bytes += (side + 2 * row_bytes * 8) * row_bytes;         // padded source rows
  bytes += workers * side * row_bytes;                     // each worker's dilated rows
  bytes += voxel_bytes * (construction == Construction::Paper ? 2 : 1);  // paper: rows and codes of steps 4-6
  bytes += 2 * voxel_bytes;                                // codes and tree (see docs/errors.md)
  return bytes;
}

std::uint64_t default_max_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGE_SIZE);
  std::uint64_t limit = pages > 0 && page > 0 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page) / 2
                                              : std::uint64_t{4} << 30;
  for (const int resource : {RLIMIT_AS, RLIMIT_DATA}) {
    rlimit rl{};
    if (::getrlimit(resource, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY) {
      limit = std::min<std::uint64_t>(limit, static_cast<std::uint64_t>(rl.rlim_cur));
    }
  }
  return limit;
}

double peak_memory_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

}  // namespace mvnplan::cspace
