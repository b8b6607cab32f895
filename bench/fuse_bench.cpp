// Fusion: the 256 x 256 x 64 configuration space coded sector by sector (codes one sector
// thick), fused along theta as section 6.1 does for the robot model; with buddy merging only
// (arg 0) and with bitmap recoding allowed (arg 1, the default options).
#include <benchmark/benchmark.h>

#include "mvnplan/mvn/bitmap.hpp"
#include "mvnplan/mvn/setops.hpp"
#include "scenes.hpp"

namespace mvnplan::bench {
namespace {

void BM_Fuse_CSpaceBySector(benchmark::State& state) {
  static const std::vector<mvn::Code> input = cspace_by_sector(8, 6);
  const mvn::Space space = cspace(8, 6).space();
  mvn::FusionOptions options;
  if (state.range(0) == 0) options.max_bitmap_cells = 0;
  size_t out = 0;
  for (auto _ : state) {
    const mvn::FusionResult fused = mvn::fuse(input, space, options);
    out = fused.codes.size();
    benchmark::DoNotOptimize(out);
  }
  state.counters["input_codes"] = static_cast<double>(input.size());
  state.counters["codes"] = static_cast<double>(out);
  state.counters["ntree_leaves"] = static_cast<double>(mvn::ntree_leaves(cspace(8, 6)));
}
BENCHMARK(BM_Fuse_CSpaceBySector)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mvnplan::bench
