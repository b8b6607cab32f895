// planners_perf: query times on a generated 512 x 512 rooms map, 64 sectors, a 1.1 m x 0.66 m
// wheelchair at 0.05 m per cell (not a test; built on demand: `--target planners_perf`).
// Usage: planners_perf [queries] [seed]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "helpers.hpp"

using namespace mvnplan;
using namespace mvnplan::planners;
using namespace mvnplan::planners::testing;

int main(int argc, char** argv) {
  const int queries = argc > 1 ? std::atoi(argv[1]) : 40;
  const unsigned seed = argc > 2 ? static_cast<unsigned>(std::atoi(argv[2])) : 1;
  const double weight = argc > 3 ? std::atof(argv[3]) : 1.0;
  const size_t cap = argc > 4 ? static_cast<size_t>(std::atoi(argv[4])) : 64;
  const SearchLimits limits{.max_windows_per_code = cap, .heuristic_weight = weight};
  std::printf("heuristic_weight %.2f, max_windows_per_code %zu\n", weight, cap);
  std::mt19937 rng(seed);
  const double r = 0.05;
  const auto grid = rooms_grid(rng, 9, 4, 4, 26, 40);
  const auto masks = rectangle_masks(64, 0.2 / r, 0.9 / r, 0.33 / r);
  const auto t0 = std::chrono::steady_clock::now();
  const cspace::Model model = cspace::build(grid, masks);
  const auto t1 = std::chrono::steady_clock::now();
  std::printf("model: %zu codes, %zu tree nodes, %llu free voxels, build %.0f ms\n", model.codes.size(),
              model.tree.node_count(), static_cast<unsigned long long>(model.stats.free_voxels),
              std::chrono::duration<double, std::milli>(t1 - t0).count());
  const auto frame = frame_for(9, 64, 0.0, 0.0, r);
  const Voxels vox = brute_voxels(grid, masks);
  for (int p = 0; p < 2; ++p) {
    std::vector<double> ms;
    size_t solved = 0, expanded = 0, turns = 0, codes = 0, images = 0, fallbacks = 0;
    double length = 0, rad = 0;
    std::mt19937 qrng(seed + 17);
    for (int q = 0; q < queries; ++q) {
      const Pose s = random_free_pose(qrng, vox, frame), g = random_free_pose(qrng, vox, frame);
      const PlanResult res = p == 0 ? plan_mvn(model, frame, s, g, {.limits = limits}) : plan_holonomic(model, frame, s, g, {.limits = limits});
      ms.push_back(res.stats.time_ms);
      expanded += res.stats.expanded;
      codes += res.stats.codes_visited;
      images += res.stats.image_codes;
      if (res.solved()) {
        ++solved;
        turns += res.stats.rotations;
        length += res.stats.length_m;
        rad += res.stats.rotation_rad;
        fallbacks += res.stats.drawing_fallback ? 1 : 0;
      } else if (res.message.find("internal") != std::string::npos) {
        std::printf("  query %d: %s\n", q, res.message.c_str());
      }
    }
    std::sort(ms.begin(), ms.end());
    double mean = 0;
    for (double m : ms) mean += m;
    mean /= static_cast<double>(ms.size());
    const double n = static_cast<double>(std::max<size_t>(solved, 1));
    std::printf("%-14s %zu/%d solved; time ms: mean %.2f median %.2f p90 %.2f max %.2f; expanded mean %.0f; "
                "codes visited mean %.0f; image codes mean %.0f; per solved path: turns %.2f, rotation %.2f rad, "
                "length %.2f m; drawing fallbacks %zu\n",
                p == 0 ? "mvn" : "mvn-holonomic", solved, queries, mean, ms[ms.size() / 2], ms[ms.size() * 9 / 10],
                ms.back(), static_cast<double>(expanded) / queries, static_cast<double>(codes) / queries,
                static_cast<double>(images) / queries, static_cast<double>(turns) / n, rad / n, length / n, fallbacks);
  }
  return 0;
}
