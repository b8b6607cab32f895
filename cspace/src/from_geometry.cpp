#include "mvnplan/cspace/from_geometry.hpp"

#include <sys/resource.h>

#include <chrono>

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
  out.grid = geometry::choose_grid(map, options.resolution, options.max_log2_side);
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
