// Multivalue tree queries (section 5.2 on the tree): for_each_intersecting with random small
// query codes over 10^5 and 10^6 stored codes.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <random>
#include <vector>

#include "mvnplan/mvn/bitmap.hpp"
#include "mvnplan/mvn/tree.hpp"
#include "scenes.hpp"

namespace mvnplan::bench {
namespace {

constexpr int kWidth = 10, kSectors = 6;

struct Stored {
  std::unique_ptr<mvn::MvnTree> tree;
  uint64_t leaves = 0;
  size_t codes = 0;
};

const Stored& stored(size_t count) {
  static std::map<size_t, Stored> cache;
  auto it = cache.find(count);
  if (it != cache.end()) return it->second;
  const std::vector<mvn::Code> codes = stored_codes(kWidth, kSectors, count);
  Stored s;
  s.tree = std::make_unique<mvn::MvnTree>(mvn::Space({kWidth, kWidth, kSectors}, {false, false, true}));
  s.tree->reserve(codes.size());
  for (size_t i = 0; i < codes.size(); ++i) s.tree->insert(codes[i], static_cast<mvn::MvnTree::Value>(i));
  s.codes = codes.size();
  s.leaves = mvn::ntree_leaves(mvn::rasterize(codes, s.tree->space()));
  return cache.emplace(count, std::move(s)).first->second;
}

/// Random small queries: up to 16 x 16 cells and 4 sectors, anywhere.
std::vector<mvn::Code> queries(const mvn::Space& space) {
  std::mt19937 rng(3);
  std::vector<mvn::Code> out;
  for (int i = 0; i < 4096; ++i) {
    std::array<int, 3> free{};
    mvn::Point lo{};
    for (int d = 0; d < 3; ++d) {
      free[d] = std::uniform_int_distribution<int>(0, d == 2 ? 2 : 4)(rng);
      lo[d] = std::uniform_int_distribution<uint32_t>(0, (space.size(d) >> free[d]) - 1)(rng) << free[d];
    }
    out.push_back(mvn::Code::dyadic(space, lo, free));
  }
  return out;
}

void BM_TreeForEachIntersecting(benchmark::State& state) {
  const Stored& s = stored(static_cast<size_t>(state.range(0)));
  const std::vector<mvn::Code> qs = queries(s.tree->space());
  size_t i = 0;
  uint64_t hits = 0;
  for (auto _ : state) {
    s.tree->for_each_intersecting(qs[i++ & 4095], [&](const mvn::Code&, mvn::MvnTree::Value) { ++hits; });
  }
  benchmark::DoNotOptimize(hits);
  state.SetItemsProcessed(state.iterations());
  state.counters["codes"] = static_cast<double>(s.codes);
  state.counters["ntree_leaves"] = static_cast<double>(s.leaves);
  state.counters["tree_nodes"] = static_cast<double>(s.tree->node_count());
  state.counters["hits_per_query"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_TreeForEachIntersecting)->Arg(100000)->Arg(1000000);

}  // namespace
}  // namespace mvnplan::bench
