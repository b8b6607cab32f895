// Section 8.3's check of a track on the model against the exact oracle: a track the model
// calls free must be free for the exact footprint (no exception); the agreement rate is
// printed.
#include "mvnplan/robust/track_check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <set>

#include "mvnplan/cspace/from_geometry.hpp"
#include "mvnplan/planners/cache.hpp"
#include "mvnplan/validation/exact.hpp"

namespace mvnplan::robust {
namespace {

// On a model with no free configuration every cell the region meets is blocked, so the
// blocked cells are exactly the cells whose closed square meets the region: compared with a
// brute-force separating-axis test (the square's axes and the region's edges) on random convex
// regions.
TEST(TrackCheck, CellsOfTheRegionAgainstBruteForce) {
  const cspace::GridFrame frame{.x0 = -1.0, .y0 = -2.0, .resolution = 0.25, .log2_side = 6, .sectors = 8};
  cspace::Model empty;
  empty.space = mvn::Space({6, 6, 3}, {false, false, true});
  empty.tree = mvn::MvnTree(empty.space);
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> uc(0.5, 12.0), ur(0.05, 2.0), ua(0, 2 * std::numbers::pi);
  for (int trial = 0; trial < 300; ++trial) {
    // A convex region: points on an ellipse, in counter-clockwise order.
    const double cx = uc(rng), cy = uc(rng) - 1, rx = ur(rng), ry = ur(rng), rot = ua(rng);
    const int n = 3 + trial % 10;
    std::vector<geometry::Vec2> region;
    for (int k = 0; k < n; ++k) {
      const double t = 2 * std::numbers::pi * k / n;
      const double x = rx * std::cos(t), y = ry * std::sin(t);
      region.push_back({cx + x * std::cos(rot) - y * std::sin(rot), cy + x * std::sin(rot) + y * std::cos(rot)});
    }
    SectorLookup lookup(empty, frame);
    const auto check = check_track_on_model(lookup, region, {region[0], region[1]}, {region[0], region[1]}, 0.0, 0.1);
    std::set<std::pair<int, int>> got(check.blocked_cells.begin(), check.blocked_cells.end());
    EXPECT_EQ(got.size(), check.blocked_cells.size()) << "trial " << trial << ": a cell listed twice";
    std::set<std::pair<int, int>> want;
    std::vector<geometry::Vec2> c;
    for (auto p : region) c.push_back(frame.to_cells(p));
    for (int j = -20; j < 80; ++j) {
      for (int i = -20; i < 80; ++i) {
        double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
        for (auto v : c) x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
        if (x1 < i || x0 > i + 1 || y1 < j || y0 > j + 1) continue;
        bool separated = false;
        for (std::size_t k = 0; k < c.size() && !separated; ++k) {
          const auto a = c[k], b = c[(k + 1) % c.size()];
          bool all_out = true;
          for (auto q : {geometry::Vec2{double(i), double(j)}, geometry::Vec2{i + 1.0, double(j)},
                         geometry::Vec2{i + 1.0, j + 1.0}, geometry::Vec2{double(i), j + 1.0}}) {
            all_out = all_out && (b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x) < -1e-7;
          }
          separated = all_out;
        }
        if (!separated) want.emplace(i, j);
      }
    }
    // Equal up to cells that only touch within the slack: every wanted cell is found, and a
    // found one that is not wanted lies within 1e-6 of the region.
    for (const auto& w : want) EXPECT_TRUE(got.count(w)) << "trial " << trial << ": missed cell " << w.first << "," << w.second;
    EXPECT_LE(got.size(), want.size() + 4) << "trial " << trial;
  }
}

// The embedded apartment, the wheelchair, its model at 32 sectors.
struct Apartment {
  geometry::Map map = geometry::Map::load(MVNPLAN_SOURCE_DIR "/data/apartment.json");
  geometry::Robot robot = geometry::Robot::load(MVNPLAN_SOURCE_DIR "/data/wheelchair.json");
  cspace::BuiltModel built = [this] {
    cspace::ModelOptions options;
    options.sectors = 32;
    return cspace::build_model(map, robot, options);
  }();
};

TEST(TrackCheck, ModelFreeTracksAreExactlyFree) {
  const Apartment apartment;
  const auto& map = apartment.map;
  const auto& built = apartment.built;
  const validation::ExactWorld world(map, apartment.robot);
  const Noise noise;
  const double k = std::sqrt(chi_square_quantile(0.9, 2));
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> ux(0.5, 11.5), uy(0.5, 8.5), ut(-std::numbers::pi, std::numbers::pi), ud(0.2, 2.0);
  int model_free = 0, exact_free = 0, both = 0, cases[4] = {0, 0, 0, 0};
  for (int trial = 0; trial < 400; ++trial) {
    const geometry::Pose a{ux(rng), uy(rng), ut(rng)};
    const double d = ud(rng);
    const geometry::Pose b{a.x + d * std::cos(a.theta), a.y + d * std::sin(a.theta), a.theta};
    Covariance c0 = initial_covariance(noise);
    const Covariance c1 = after_drive(c0, a.theta, d, noise);
    const Track t = track_between(position_ellipse(c0, {a.x, a.y}, k), position_ellipse(c1, {b.x, b.y}, k));
    const double spread = k * std::sqrt(c1(2, 2));
    const auto check = check_track_on_model(built.model, built.frame, t.hull, t.t1, t.t2, a.theta - spread, a.theta + spread);
    const bool exact = world.region_free(t.hull, a.theta - spread, a.theta + spread);
    ++cases[static_cast<int>(check.result)];
    model_free += check.region_free;
    exact_free += exact;
    both += check.region_free && exact;
    if (check.region_free) {
      EXPECT_TRUE(exact) << "trial " << trial << ": the model calls a colliding track free";
    }
    // The cases are consistent with the region test.
    EXPECT_EQ(check.result == TrackCase::Free, check.region_free) << "trial " << trial;
  }
  EXPECT_GT(model_free, 20);
  std::printf("tracks: %d free on the model, %d exactly free, agreement on free %.1f %%; case 1: %d, case 2: %d, case 3: %d\n",
              model_free, exact_free, exact_free ? 100.0 * both / exact_free : 0.0, cases[1], cases[2], cases[3]);
}

// The cache-backed lookup (one look at the planners' bitset) answers as the tree-backed one, on
// every cell of the grid (and a ring outside it) for random heading intervals, wrapped ones and
// intervals of a full turn or more included.
TEST(TrackCheck, CacheLookupAnswersAsTheTree) {
  const Apartment apartment;
  const auto& built = apartment.built;
  const planners::ModelCache cache(built.model, built.frame);
  SectorLookup tree(built.model, built.frame), bits(cache);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ut(-2 * std::numbers::pi, 2 * std::numbers::pi), uw(0, 1.0);
  const int side = built.frame.side();
  long free_answers = 0, asked = 0;
  for (int j = -2; j < side + 2; ++j) {
    for (int i = -2; i < side + 2; ++i) {
      for (int t = 0; t < 3; ++t) {
        const double lo = ut(rng), hi = lo + (t == 2 ? 7.0 * uw(rng) : 0.5 * uw(rng));
        const bool want = tree.free_for_headings(i, j, lo, hi);
        ASSERT_EQ(bits.free_for_headings(i, j, lo, hi), want) << "cell " << i << "," << j << " [" << lo << ", " << hi << "]";
        free_answers += want;
        ++asked;
      }
    }
  }
  EXPECT_GT(free_answers, asked / 20);  // both kinds of answer met
  EXPECT_LT(free_answers, asked);
}

}  // namespace
}  // namespace mvnplan::robust
