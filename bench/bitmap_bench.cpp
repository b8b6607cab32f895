// Coding a bitmap into codes (the paper's reference [14]; section 4.3 compares with n-trees):
// a 1024 x 1024 floor plan and a 256 x 256 x 64 configuration space (scenes.hpp).
#include <benchmark/benchmark.h>

#include "mvnplan/mvn/bitmap.hpp"
#include "scenes.hpp"

namespace mvnplan::bench {
namespace {

void report(benchmark::State& state, const mvn::Bitmap& bitmap) {
  state.counters["codes"] = static_cast<double>(mvn::code_bitmap(bitmap).size());
  state.counters["ntree_leaves"] = static_cast<double>(mvn::ntree_leaves(bitmap));
  state.counters["set_cells"] = static_cast<double>(bitmap.count());
}

// Coding a bitmap into few codes (paper section 5).
void code_bitmap_loop(benchmark::State& state, const mvn::Bitmap& bitmap) {
  for (auto _ : state) {
    auto codes = mvn::code_bitmap(bitmap);
    benchmark::DoNotOptimize(codes.data());
  }
  report(state, bitmap);
}

void BM_CodeBitmap_FloorPlan1024(benchmark::State& state) { code_bitmap_loop(state, free_space_2d(10)); }
BENCHMARK(BM_CodeBitmap_FloorPlan1024)->Unit(benchmark::kMillisecond);

void BM_CodeBitmap_CSpace256x256x64(benchmark::State& state) { code_bitmap_loop(state, cspace(8, 6)); }
BENCHMARK(BM_CodeBitmap_CSpace256x256x64)->Unit(benchmark::kMillisecond);

void BM_NtreeLeaves_CSpace256x256x64(benchmark::State& state) {
  const mvn::Bitmap& bitmap = cspace(8, 6);
  for (auto _ : state) benchmark::DoNotOptimize(mvn::ntree_leaves(bitmap));
  report(state, bitmap);
}
BENCHMARK(BM_NtreeLeaves_CSpace256x256x64)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mvnplan::bench
