// Create Code (section 5.1): intervals and boxes. Counters: mean codes per input and mean
// n-tree (binary tree / quadtree / octree) leaves of the same cells.
#include <benchmark/benchmark.h>

#include <array>
#include <random>
#include <vector>

#include "mvnplan/mvn/bitmap.hpp"
#include "mvnplan/mvn/create.hpp"

namespace mvnplan::bench {
namespace {

constexpr size_t kInputs = 4096;  // a power of two: the loop index is masked

void BM_CreateIntervals(benchmark::State& state) {
  constexpr int kWidth = 16;
  std::mt19937 rng(1);
  std::uniform_int_distribution<uint32_t> pick(0, (1U << kWidth) - 1);
  std::vector<std::pair<uint32_t, uint32_t>> inputs;
  for (size_t i = 0; i < kInputs; ++i) {
    uint32_t a = pick(rng), b = pick(rng);
    if (a > b) std::swap(a, b);
    inputs.emplace_back(a, b);
  }
  double codes = 0, leaves = 0;
  const mvn::Space line({kWidth});
  for (const auto& [a, b] : inputs) {
    codes += static_cast<double>(mvn::create_intervals(a, b, kWidth).size());
    mvn::Bitmap bitmap(line);
    bitmap.fill(mvn::Box{{a, 0, 0}, {b, 0, 0}});
    leaves += static_cast<double>(mvn::ntree_leaves(bitmap));
  }
  size_t i = 0;
  for (auto _ : state) {
    const auto& [a, b] = inputs[i++ & (kInputs - 1)];
    auto parts = mvn::create_intervals(a, b, kWidth);
    benchmark::DoNotOptimize(parts.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["codes"] = codes / kInputs;
  state.counters["ntree_leaves"] = leaves / kInputs;
}
BENCHMARK(BM_CreateIntervals);

/// Random boxes in a (10, 10) space (arg 2) or an (8, 8, 6) space (arg 3).
void BM_CreateCodes(benchmark::State& state) {
  const mvn::Space space = state.range(0) == 2 ? mvn::Space({10, 10}) : mvn::Space({8, 8, 6});
  std::mt19937 rng(2);
  std::vector<mvn::Box> boxes;
  for (size_t i = 0; i < kInputs; ++i) {
    mvn::Box b;
    for (int d = 0; d < space.dims(); ++d) {
      std::uniform_int_distribution<uint32_t> pick(0, space.size(d) - 1);
      uint32_t x = pick(rng), y = pick(rng);
      if (x > y) std::swap(x, y);
      b.lo[d] = x;
      b.hi[d] = y;
    }
    boxes.push_back(b);
  }
  double codes = 0, leaves = 0;
  for (const mvn::Box& b : boxes) codes += static_cast<double>(mvn::create_codes(space, b).size());
  constexpr size_t kLeafSample = 64;  // n-tree leaves need a bitmap per box: a sample
  for (size_t k = 0; k < kLeafSample; ++k) {
    mvn::Bitmap bitmap(space);
    bitmap.fill(boxes[k]);
    leaves += static_cast<double>(mvn::ntree_leaves(bitmap));
  }
  std::vector<mvn::Code> out;
  size_t i = 0;
  for (auto _ : state) {
    out.clear();
    mvn::append_codes(space, boxes[i++ & (kInputs - 1)], out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["codes"] = codes / kInputs;
  double sample_codes = 0;
  for (size_t k = 0; k < kLeafSample; ++k)
    sample_codes += static_cast<double>(mvn::create_codes(space, boxes[k]).size());
  state.counters["sample_codes"] = sample_codes / kLeafSample;
  state.counters["sample_ntree_leaves"] = leaves / kLeafSample;
}
BENCHMARK(BM_CreateCodes)->Arg(2)->Arg(3);

}  // namespace
}  // namespace mvnplan::bench
