// cspace_bench: the configuration-space constructions (docs/performance.md, "Paper
// construction on codes (section 6.2)"): cspace::build on a rasterised map with the
// wheelchair's 64 exact sector masks, paper (section 6.2 steps 1-6 on codes) beside
// dilation. Inputs are the repository's maps; rasterisation and masks are not timed.
#include <benchmark/benchmark.h>

#include <map>
#include <string>

#include "mvnplan/cspace/cspace.hpp"
#include "mvnplan/cspace/from_geometry.hpp"
#include "mvnplan/geometry/robot_model.hpp"

namespace mvnplan::bench {
namespace {

struct Input {
  cspace::BlockedGrid grid;
  std::vector<cspace::SectorMask> masks;
};

// Berlin_0_256 (MovingAI, 0.5 m cells) at 256 x 256 (0.5 m), 1024 (0.125 m) or 2048
// (0.0625 m); nav2 depot at its own 0.05 m (1024 x 1024).
const Input& input(const std::string& name, int side) {
  static std::map<std::pair<std::string, int>, Input> cache;
  auto it = cache.find({name, side});
  if (it != cache.end()) return it->second;
  const std::string root = MVNPLAN_SOURCE_DIR;
  geometry::MapLoadOptions load;
  std::optional<double> resolution;
  std::string path;
  if (name == "berlin") {
    path = root + "/data/maps/bench-mr/moving_ai_scenarios/Berlin_0_256.map";
    load.cell_size = 0.5;
    resolution = 128.0 / side;
  } else {
    path = root + "/data/maps/nav2/depot.yaml";
  }
  const auto map = geometry::Map::load(path, load);
  const auto robot = geometry::Robot::load(root + "/data/wheelchair.json");
  const auto spec = geometry::choose_grid(map, resolution);
  Input in;
  in.grid = geometry::rasterize(map, spec);
  in.masks = geometry::robot_sector_masks(robot, 64, spec.resolution);
  return cache.emplace(std::make_pair(name, side), std::move(in)).first->second;
}

void run(benchmark::State& state, const std::string& name, cspace::Construction construction) {
  const Input& in = input(name, static_cast<int>(state.range(0)));
  cspace::BuildOptions options;
  options.construction = construction;
  cspace::BuildStats stats;
  for (auto _ : state) {
    const cspace::Model model = cspace::build(in.grid, in.masks, options);
    stats = model.stats;
    benchmark::DoNotOptimize(model.codes.data());
  }
  state.counters["side"] = static_cast<double>(in.grid.side());
  state.counters["codes"] = static_cast<double>(stats.codes_after_fusion);
  state.counters["codes_before_fusion"] = static_cast<double>(stats.codes_before_fusion);
  // The last build's time per step, in ms.
  for (const auto& s : stats.steps) state.counters[s.step + "_ms"] = s.ms;
  state.counters["peak_MiB"] = cspace::peak_memory_mib();
}

void BM_Paper_Berlin(benchmark::State& state) { run(state, "berlin", cspace::Construction::Paper); }
void BM_Dilation_Berlin(benchmark::State& state) { run(state, "berlin", cspace::Construction::Dilation); }
void BM_Paper_Depot(benchmark::State& state) { run(state, "depot", cspace::Construction::Paper); }
void BM_Dilation_Depot(benchmark::State& state) { run(state, "depot", cspace::Construction::Dilation); }

BENCHMARK(BM_Paper_Berlin)->Arg(256)->Arg(1024)->Arg(2048)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Dilation_Berlin)->Arg(256)->Arg(1024)->Arg(2048)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Paper_Depot)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Dilation_Depot)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace mvnplan::bench
