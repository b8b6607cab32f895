// The grid lower bound: the lattice A* against Boost.Graph on explicit graphs (brute force), the
// bound against known shortest paths, and the condition under which robot paths obey it.
#include "mvnplan/baselines/lower_bound.hpp"

#include <gtest/gtest.h>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/astar_search.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "mvnplan/geometry/geometry.hpp"

namespace mvnplan::baselines {
namespace {

using geometry::Vec2;

geometry::BlockedGrid random_grid(int log2_side, double density, uint64_t seed) {
  geometry::BlockedGrid g;
  g.spec = {.x0 = 1.0, .y0 = -2.0, .resolution = 0.25, .log2_side = log2_side};
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution blocked(density);
  g.cells.resize(static_cast<size_t>(g.side()) * g.side());
  for (auto& c : g.cells) c = blocked(rng) ? 1 : 0;
  return g;
}

bool cell_free(const geometry::BlockedGrid& g, int i, int j) {
  return i >= 0 && j >= 0 && i < g.side() && j < g.side() && !g.blocked(i, j);
}

// The corner lattice as an explicit Boost graph with the documented edge rules, searched with
// boost::astar_search: the reference for the implicit A* of grid_lower_bound_detail.
double boost_lattice_distance(const geometry::BlockedGrid& g, int si, int sj, int gi, int gj) {
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, boost::no_property,
                                      boost::property<boost::edge_weight_t, double>>;
  const int n = g.side() + 1;
  Graph graph(static_cast<size_t>(n) * n);
  const auto id = [n](int i, int j) { return static_cast<size_t>(j) * n + i; };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      if (i + 1 < n && (cell_free(g, i, j) || cell_free(g, i, j - 1)))
        boost::add_edge(id(i, j), id(i + 1, j), 1.0, graph);
      if (j + 1 < n && (cell_free(g, i, j) || cell_free(g, i - 1, j)))
        boost::add_edge(id(i, j), id(i, j + 1), 1.0, graph);
      if (i + 1 < n && j + 1 < n && cell_free(g, i, j)) {
        boost::add_edge(id(i, j), id(i + 1, j + 1), std::numbers::sqrt2, graph);
        boost::add_edge(id(i + 1, j), id(i, j + 1), std::numbers::sqrt2, graph);
      }
    }
  }
  std::vector<double> dist(boost::num_vertices(graph));
  struct Heuristic : boost::astar_heuristic<Graph, double> {
    int n, gi, gj;
    Heuristic(int n_, int gi_, int gj_) : n(n_), gi(gi_), gj(gj_) {}
    double operator()(size_t v) const {
      const int a = std::abs(static_cast<int>(v % static_cast<size_t>(n)) - gi);
      const int b = std::abs(static_cast<int>(v / static_cast<size_t>(n)) - gj);
      return std::max(a, b) + (std::numbers::sqrt2 - 1) * std::min(a, b);
    }
  };
  boost::astar_search(graph, id(si, sj), Heuristic(n, gi, gj),
                      boost::distance_map(dist.data()).visitor(boost::default_astar_visitor()));
  return dist[id(gi, gj)];
}

TEST(LowerBound, LatticeAStarEqualsBoostGraph) {
  std::mt19937_64 rng(1);
  int reachable = 0, unreachable = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const double density[] = {0.15, 0.35, 0.6};
    const auto g = random_grid(trial % 2 ? 4 : 5, density[trial % 3], 100 + trial);
    const int n = g.side() + 1;
    std::uniform_int_distribution<int> corner(0, n - 1);
    // Start and goal at lattice points: then the bound's corners are those points.
    const int si = corner(rng), sj = corner(rng), gi = corner(rng), gj = corner(rng);
    const Vec2 s{g.spec.x0 + si * g.spec.resolution, g.spec.y0 + sj * g.spec.resolution};
    const Vec2 t{g.spec.x0 + gi * g.spec.resolution, g.spec.y0 + gj * g.spec.resolution};
    const LowerBound lb = grid_lower_bound_detail(g, s, t);
    bool touches_free_s = false, touches_free_g = false;
    for (int dj = -1; dj <= 0; ++dj) {
      for (int di = -1; di <= 0; ++di) {
        touches_free_s |= cell_free(g, si + di, sj + dj);
        touches_free_g |= cell_free(g, gi + di, gj + dj);
      }
    }
    if (!touches_free_s || !touches_free_g) {
      EXPECT_FALSE(lb.reachable);
      continue;
    }
    const double ref = boost_lattice_distance(g, si, sj, gi, gj);
    if (!std::isfinite(ref) || ref > 1e300) {
      EXPECT_FALSE(lb.reachable) << trial;
      EXPECT_TRUE(std::isinf(lb.bound));
      ++unreachable;
      continue;
    }
    ASSERT_TRUE(lb.reachable) << trial;
    ++reachable;
    EXPECT_NEAR(lb.lattice_length, ref * g.spec.resolution, 1e-9) << trial;
    EXPECT_NEAR(lb.bound, std::max(lb.euclidean, lb.lattice_length / kOctileRatio), 1e-9);
  }
  EXPECT_GT(reachable, 20);
  EXPECT_GT(unreachable, 0);
}

TEST(LowerBound, StraightLineInFreeSpace) {
  const auto map = geometry::Map::from_polygons("empty", {0, 0, 10, 8}, {});
  const auto grid = geometry::rasterize(map, geometry::choose_grid(map, 0.1));
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> ux(0.05, 9.95), uy(0.05, 7.95);
  for (int k = 0; k < 200; ++k) {
    const Vec2 s{ux(rng), uy(rng)}, g{ux(rng), uy(rng)};
    EXPECT_NEAR(grid_lower_bound(grid, s, g), std::hypot(g.x - s.x, g.y - s.y), 1e-12);
  }
}

TEST(LowerBound, AroundAWallBelowTheShortestPath) {
  // A wall x in [5, 5.2], y in [0, 8] of a 10 x 10 room: the shortest path from (2, 2) to (8, 2)
  // goes over the wall's top corners (5, 8) and (5.2, 8).
  const auto map =
      geometry::Map::from_polygons("wall", {0, 0, 10, 10}, {{{5, 0}, {5.2, 0}, {5.2, 8}, {5, 8}}});
  const auto grid = geometry::rasterize(map, geometry::choose_grid(map, 0.1));
  const Vec2 s{2, 2}, g{8, 2};
  const double shortest = std::hypot(3, 6) + 0.2 + std::hypot(2.8, 6);
  const LowerBound lb = grid_lower_bound_detail(grid, s, g);
  ASSERT_TRUE(lb.reachable);
  EXPECT_LE(lb.bound, shortest);
  EXPECT_GE(lb.bound, 0.9 * shortest);     // far above the straight line (6 m)
  EXPECT_GE(lb.lattice_length, shortest);  // the lattice path itself is longer
  // Closing the gap makes the goal unreachable.
  const auto closed =
      geometry::Map::from_polygons("closed", {0, 0, 10, 10}, {{{5, 0}, {5.2, 0}, {5.2, 10}, {5, 10}}});
  const auto cgrid = geometry::rasterize(closed, geometry::choose_grid(closed, 0.1));
  EXPECT_TRUE(std::isinf(grid_lower_bound(cgrid, s, g)));
  EXPECT_FALSE(grid_lower_bound_detail(cgrid, s, g).reachable);
  // A point inside the wall is in no free cell.
  EXPECT_FALSE(grid_lower_bound_detail(grid, Vec2{5.1, 4}, g).reachable);
}

TEST(LowerBound, AppliesToTheWheelchairOnFineGrids) {
  const auto robot = geometry::Robot::load(MVNPLAN_SOURCE_DIR "/data/wheelchair.json");
  EXPECT_NEAR(inscribed_radius_about_p(robot), 0.25, 1e-12);
  geometry::GridSpec spec;
  spec.resolution = 0.05;
  EXPECT_TRUE(lower_bound_applies(robot, spec));
  spec.resolution = 0.2;
  EXPECT_FALSE(lower_bound_applies(robot, spec));
  // P outside the footprint: never applies.
  const auto ahead =
      geometry::Robot::from_footprint("ahead", {{0.5, -0.2}, {1.0, -0.2}, {1.0, 0.2}, {0.5, 0.2}});
  EXPECT_LT(inscribed_radius_about_p(ahead), 0);
  EXPECT_FALSE(lower_bound_applies(ahead, spec));
}

}  // namespace
}  // namespace mvnplan::baselines
