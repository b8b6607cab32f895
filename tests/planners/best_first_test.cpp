// The best-first search shared by the planners (best_first.hpp): shortest paths on random grids
// against a brute-force Dijkstra (fixed seeds), with both open lists and both limit checks; the
// open lists' order of equal keys; the stop condition and the expansion budget reported.
#include <gtest/gtest.h>

#include <atomic>
#include <boost/graph/detail/d_ary_heap.hpp>
#include <boost/graph/property_maps/null_property_map.hpp>
#include <boost/property_map/function_property_map.hpp>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <random>
#include <utility>
#include <vector>

#include "mvnplan/planners/best_first.hpp"

namespace mvnplan::planners {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A w x h grid of cells, some blocked, 8-connected; a move costs its length times the mean of
// the two cells' weights (in [1, 3]).
struct Grid {
  int w = 0, h = 0;
  std::vector<uint8_t> blocked;
  std::vector<double> weight;

  [[nodiscard]] size_t index(int i, int j) const { return static_cast<size_t>(j) * static_cast<size_t>(w) + static_cast<size_t>(i); }
  template <class F>
  void for_each_neighbour(size_t v, F&& f) const {
    const int i = static_cast<int>(v % static_cast<size_t>(w)), j = static_cast<int>(v / static_cast<size_t>(w));
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int ni = i + di, nj = j + dj;
        if ((di == 0 && dj == 0) || ni < 0 || nj < 0 || ni >= w || nj >= h || blocked[index(ni, nj)]) continue;
        const double length = di != 0 && dj != 0 ? std::sqrt(2.0) : 1.0;
        f(index(ni, nj), length * 0.5 * (weight[v] + weight[index(ni, nj)]));
      }
    }
  }
  // Admissible: the octile distance (every cost per unit length is >= 1).
  [[nodiscard]] double octile(size_t a, size_t b) const {
    const double dx = std::abs(static_cast<double>(a % static_cast<size_t>(w)) - static_cast<double>(b % static_cast<size_t>(w)));
    const double dy = std::abs(static_cast<double>(a / static_cast<size_t>(w)) - static_cast<double>(b / static_cast<size_t>(w)));
    return std::max(dx, dy) + (std::sqrt(2.0) - 1) * std::min(dx, dy);
  }
};

Grid random_grid(uint32_t seed, int w, int h, double density) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Grid g;
  g.w = w;
  g.h = h;
  g.blocked.resize(static_cast<size_t>(w) * static_cast<size_t>(h));
  g.weight.resize(g.blocked.size());
  for (size_t k = 0; k < g.blocked.size(); ++k) {
    g.blocked[k] = u(rng) < density ? 1 : 0;
    g.weight[k] = 1.0 + 2.0 * u(rng);
  }
  return g;
}

// Brute force: Dijkstra with a linear scan for the minimum.
std::vector<double> brute_dijkstra(const Grid& g, size_t source) {
  std::vector<double> d(g.blocked.size(), kInf);
  std::vector<uint8_t> done(d.size(), 0);
  d[source] = 0;
  for (;;) {
    size_t best = d.size();
    for (size_t v = 0; v < d.size(); ++v) {
      if (!done[v] && d[v] < kInf && (best == d.size() || d[v] < d[best])) best = v;
    }
    if (best == d.size()) return d;
    done[best] = 1;
    g.for_each_neighbour(best, [&](size_t w, double c) { d[w] = std::min(d[w], d[best] + c); });
  }
}

// A* on the grid (lazy deletion: an item whose f is not its node's current one is stale).
template <class OpenT>
struct GridAStar {
  using Item = std::pair<double, size_t>;  // (f, cell)
  using Open = OpenT;
  using Search = search::BestFirst<GridAStar>;

  const Grid& grid;
  size_t goal;
  bool use_h = true;
  std::vector<size_t> parent = std::vector<size_t>(grid.blocked.size(), SIZE_MAX);
  size_t expansions_seen = 0;

  [[nodiscard]] double heuristic(size_t v) const { return use_h ? grid.octile(v, goal) : 0.0; }
  template <class S>
  void seed(size_t s, S& search) {
    search.improve(s, 0.0);
    search.push({heuristic(s), s});
  }
  static size_t id(const Item& it) { return it.second; }
  template <class S>
  search::Visit visit(const Item& it, S& search) {
    return it.first != search.best_g(it.second) + heuristic(it.second) ? search::Visit::Stale : search::Visit::Accepted;
  }
  [[nodiscard]] bool is_goal(const Item& it) const { return it.second == goal; }
  template <class S>
  void expand(const Item& it, S& search) {
    ++expansions_seen;
    const size_t v = it.second;
    grid.for_each_neighbour(v, [&](size_t w, double c) {
      const double g = search.best_g(v) + c;
      if (search.closed(w) || !search.improve(w, g)) return;
      parent[w] = v;
      search.push({g + heuristic(w), w});
    });
  }
};

using BinaryAStar = GridAStar<search::BinaryHeap<std::pair<double, size_t>>>;
using QuadAStar = GridAStar<search::DAryHeap<std::pair<double, size_t>, search::First, 4>>;

template <class AStar>
void expect_shortest_paths(uint32_t seed, bool use_h) {
  const Grid grid = random_grid(seed, 24, 17, 0.25);
  std::mt19937 rng(seed + 1000);
  std::uniform_int_distribution<size_t> cell(0, grid.blocked.size() - 1);
  for (int q = 0; q < 6; ++q) {
    size_t s = cell(rng), t = cell(rng);
    while (grid.blocked[s]) s = cell(rng);
    while (grid.blocked[t]) t = cell(rng);
    const std::vector<double> truth = brute_dijkstra(grid, s);
    AStar policy{grid, t, use_h};
    typename AStar::Search search(policy, {});
    policy.seed(s, search);
    const auto outcome = search.run();
    SCOPED_TRACE(::testing::Message() << "seed " << seed << " query " << q);
    if (truth[t] == kInf) {
      EXPECT_EQ(outcome.stop, search::Stop::Exhausted);
      EXPECT_FALSE(outcome.goal.has_value());
      continue;
    }
    ASSERT_EQ(outcome.stop, search::Stop::Goal);
    ASSERT_TRUE(outcome.goal.has_value());
    EXPECT_EQ(outcome.goal->second, t);
    EXPECT_NEAR(search.best_g(t), truth[t], 1e-9);
    // The path's cost along the parents is the distance found.
    double along = 0;
    for (size_t v = t; v != s; v = policy.parent[v]) {
      const size_t p = policy.parent[v];
      ASSERT_NE(p, SIZE_MAX);
      grid.for_each_neighbour(p, [&](size_t w, double c) {
        if (w == v) along += c;
      });
    }
    EXPECT_NEAR(along, truth[t], 1e-9);
    // Every accepted node but the goal was expanded once.
    EXPECT_EQ(search.expanded(), policy.expansions_seen + 1);
    EXPECT_EQ(search.checked(), search.expanded());
  }
}

TEST(PlannersBestFirst, AStarMatchesBruteForceDijkstraOnRandomGrids) {
  for (uint32_t seed : {1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u}) {
    expect_shortest_paths<BinaryAStar>(seed, true);
    expect_shortest_paths<QuadAStar>(seed, true);
  }
}

TEST(PlannersBestFirst, DijkstraMatchesBruteForceDijkstraOnRandomGrids) {
  for (uint32_t seed : {11u, 12u, 13u, 14u}) {
    expect_shortest_paths<BinaryAStar>(seed, false);
    expect_shortest_paths<QuadAStar>(seed, false);
  }
}

TEST(PlannersBestFirst, ExhaustsTheReachableCells) {
  Grid grid = random_grid(21, 10, 10, 0.0);
  for (int j = 0; j < 10; ++j) grid.blocked[grid.index(5, j)] = 1;  // a wall: the right half is unreachable
  BinaryAStar policy{grid, grid.index(9, 9), true};
  BinaryAStar::Search search(policy, {});
  policy.seed(grid.index(0, 0), search);
  const auto outcome = search.run();
  EXPECT_EQ(outcome.stop, search::Stop::Exhausted);
  EXPECT_EQ(search.expanded(), 50u);  // the 5 x 10 cells left of the wall
}

// Dijkstra from cell 0 toward `goal` under `limits`.
struct LimitedRun {
  search::Stop stop = search::Stop::Exhausted;
  bool goal_found = false;
  size_t expanded = 0;         // as the search counts them
  size_t expansions_seen = 0;  // the policy's expand() calls
};
LimitedRun run_limited(const Grid& grid, size_t goal, const search::Limits& limits) {
  BinaryAStar policy{grid, goal, false};
  BinaryAStar::Search search(policy, limits);
  policy.seed(0, search);
  const auto outcome = search.run();
  return {outcome.stop, outcome.goal.has_value(), search.expanded(), policy.expansions_seen};
}

TEST(PlannersBestFirst, ReportsTheExpansionBudget) {
  const Grid grid = random_grid(31, 30, 30, 0.0);
  for (search::LimitCheck check : {search::LimitCheck::AfterGoalTest, search::LimitCheck::BeforePop}) {
    search::Limits limits;
    limits.max_expansions = 10;
    limits.check = check;
    const LimitedRun run = run_limited(grid, grid.index(29, 29), limits);
    EXPECT_EQ(run.stop, search::Stop::MaxExpansions);
    EXPECT_STREQ(search::stop_name(run.stop), "max_expansions");
    EXPECT_FALSE(run.goal_found);
    EXPECT_EQ(run.expanded, 10u);
    // After the goal test the 10th node is not expanded; before the pop it was.
    EXPECT_EQ(run.expansions_seen, check == search::LimitCheck::AfterGoalTest ? 9u : 10u);
  }
  // A goal found within the budget wins over it.
  search::Limits one;
  one.max_expansions = 1;
  EXPECT_EQ(run_limited(grid, 0, one).stop, search::Stop::Goal);
}

TEST(PlannersBestFirst, AsksTheStopCondition) {
  const Grid grid = random_grid(41, 40, 40, 0.0);
  const size_t goal = grid.index(39, 39);
  std::atomic<bool> cancel{true};
  for (search::LimitCheck check : {search::LimitCheck::AfterGoalTest, search::LimitCheck::BeforePop}) {
    search::Limits limits;
    limits.stop.cancel = &cancel;
    limits.check = check;
    const LimitedRun run = run_limited(grid, goal, limits);
    EXPECT_EQ(run.stop, search::Stop::Time);
    EXPECT_STREQ(search::stop_name(run.stop), "time");
    // Asked at the first expansion (after the goal test) or before the first pop.
    EXPECT_EQ(run.expanded, check == search::LimitCheck::AfterGoalTest ? 1u : 0u);
  }
  // A deadline in the past.
  search::Limits past;
  past.stop.deadline = StopCondition::Clock::now() - std::chrono::seconds(1);
  const LimitedRun late = run_limited(grid, goal, past);
  EXPECT_EQ(late.stop, search::Stop::Time);
  EXPECT_EQ(late.expanded, 1u);
  // Not limited: the search runs to the goal.
  EXPECT_EQ(run_limited(grid, goal, {}).stop, search::Stop::Goal);
}

// A lazy policy: every third pop fails its check; the failed items are counted as checks, not
// expansions, and their nodes stay open.
TEST(PlannersBestFirst, CountsRejectedChecks) {
  const Grid grid = random_grid(51, 12, 12, 0.0);
  struct Lazy : BinaryAStar {
    size_t pops = 0, rejected = 0;
    std::vector<size_t> rejected_cells = {};
    search::Visit visit(const Item& it, search::BestFirst<Lazy>& s) {
      if (++pops % 3 == 0) {
        ++rejected;
        rejected_cells.push_back(it.second);
        return search::Visit::Rejected;
      }
      return BinaryAStar::visit(it, s);
    }
  };
  Lazy policy{{grid, grid.index(11, 11), false}};
  search::BestFirst<Lazy> search(policy, {});
  policy.seed(0, search);
  const auto outcome = search.run();
  EXPECT_NE(outcome.stop, search::Stop::MaxExpansions);
  EXPECT_GT(policy.rejected, 0u);
  EXPECT_EQ(search.checked(), search.expanded() + policy.rejected);
  for (size_t c : policy.rejected_cells) EXPECT_FALSE(search.closed(c));
}

TEST(PlannersBestFirst, KeepsTheClosedSetAndTheBestG) {
  const Grid grid = random_grid(61, 4, 4, 0.0);
  BinaryAStar policy{grid, 15, false};
  BinaryAStar::Search search(policy, {});
  EXPECT_EQ(search.best_g(7), kInf);
  EXPECT_TRUE(search.improve(7, 2.5));
  EXPECT_FALSE(search.improve(7, 2.5));
  EXPECT_FALSE(search.improve(7, 3.0));
  EXPECT_TRUE(search.improve(7, 1.0));
  EXPECT_EQ(search.best_g(7), 1.0);
  search.forget(7);
  EXPECT_EQ(search.best_g(7), kInf);
  EXPECT_EQ(search.best_g(1u << 20), kInf);
  search.close(3);
  EXPECT_TRUE(search.closed(3));
  EXPECT_FALSE(search.closed(4));
  EXPECT_TRUE(search.reopen(3));
  EXPECT_FALSE(search.reopen(3));
  EXPECT_FALSE(search.closed(3));
  EXPECT_FALSE(search.closed(1u << 20));
}

// The order of equal keys: DAryHeap pops exactly as boost::d_ary_heap_indirect (Boost.Graph's
// A* open list) and BinaryHeap as std::priority_queue, on keys with many ties.
TEST(PlannersBestFirst, OpenListsBreakTiesAsTheirModels) {
  using Item = std::pair<double, uint32_t>;
  struct Key {
    double operator()(const Item& it) const { return it.first; }
  };
  std::mt19937 rng(71);
  std::uniform_int_distribution<int> key(0, 7), op(0, 2);
  using Boost = boost::d_ary_heap_indirect<
      Item, 4, boost::null_property_map<Item, std::size_t>,
      boost::function_property_map<Key, Item, double>, std::less<double>>;
  Boost reference(boost::make_function_property_map<Item, double>(Key{}), boost::null_property_map<Item, std::size_t>());
  search::DAryHeap<Item, search::First, 4> quad;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> std_queue;
  search::BinaryHeap<Item> binary;
  struct ByKey {
    bool operator()(const Item& a, const Item& b) const { return a.first > b.first; }
  };
  std::priority_queue<Item, std::vector<Item>, ByKey> std_by_key;
  search::BinaryHeap<Item, ByKey> binary_by_key;
  for (uint32_t n = 0; n < 5000; ++n) {
    if (op(rng) != 0 || quad.empty()) {
      const Item it{static_cast<double>(key(rng)), n};
      reference.push(it);
      quad.push(it);
      std_queue.push(it);
      binary.push(it);
      std_by_key.push(it);
      binary_by_key.push(it);
    } else {
      ASSERT_EQ(quad.top(), reference.top());
      ASSERT_EQ(binary.top(), std_queue.top());
      ASSERT_EQ(binary_by_key.top(), std_by_key.top());
      quad.pop();
      reference.pop();
      binary.pop();
      std_queue.pop();
      binary_by_key.pop();
      std_by_key.pop();
    }
  }
  while (!quad.empty()) {
    ASSERT_EQ(quad.top(), reference.top());
    quad.pop();
    reference.pop();
  }
  EXPECT_TRUE(reference.empty());
  // rekey: every item popped in order, changed, and the heap rebuilt (make_heap).
  std::vector<Item> items;
  while (!std_by_key.empty()) {
    Item x = std_by_key.top();
    std_by_key.pop();
    x.first = static_cast<double>(x.second % 5);
    items.push_back(x);
  }
  std_by_key = decltype(std_by_key)(ByKey(), std::move(items));
  binary_by_key.rekey([](Item& x) { x.first = static_cast<double>(x.second % 5); });
  ASSERT_EQ(binary_by_key.size(), std_by_key.size());
  while (!std_by_key.empty()) {
    ASSERT_EQ(binary_by_key.top(), std_by_key.top());
    binary_by_key.pop();
    std_by_key.pop();
  }
}

}  // namespace
}  // namespace mvnplan::planners
