#include "mvnplan/cspace/from_geometry.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace mvnplan::cspace {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

BuiltModel build_model(const geometry::Map& map, const geometry::Robot& robot, const ModelOptions& options) {
  geometry::check_sector_count(options.sectors, "--angles");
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
  auto t0 = std::chrono::steady_clock::now();
  out.blocked = geometry::rasterize(map, out.grid);
  out.rasterize_ms = ms_since(t0);

  t0 = std::chrono::steady_clock::now();
  std::vector<SectorMask> masks;
  for (const auto& m : geometry::robot_sector_masks(robot, options.sectors, out.grid.resolution)) {
    SectorMask mask;
    mask.b_min = m.b_min;
    for (const auto& row : m.rows) mask.rows.emplace_back(row.a_lo, row.a_hi);
    masks.push_back(std::move(mask));
  }
  out.masks_ms = ms_since(t0);

  BlockedGrid grid;
  grid.log2_side = out.grid.log2_side;
  grid.blocked = out.blocked.cells;
  t0 = std::chrono::steady_clock::now();
  out.model = build(grid, masks, {.construction = options.construction});
  out.build_ms = ms_since(t0);

  out.frame = GridFrame{.x0 = out.grid.x0,
                                .y0 = out.grid.y0,
                                .resolution = out.grid.resolution,
                                .log2_side = out.grid.log2_side,
                                .sectors = options.sectors};
  return out;
}

double peak_memory_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

}  // namespace mvnplan::cspace
