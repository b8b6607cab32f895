// geometry::convex_hull_of_two against geometry::convex_hull of the two polygons' vertices: the
// same hull, vertex for vertex, on random convex polygons (ellipse-like, thin, tiny, far apart,
// overlapping, sharing vertices).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "mvnplan/geometry/convex.hpp"

namespace mvnplan::geometry {
namespace {

std::vector<Vec2> random_convex(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  const int n = 3 + static_cast<int>(rng() % 30);
  const double a = std::pow(10.0, -6 + 7 * u(rng)), b = a * std::pow(10.0, -4 * u(rng));
  const double angle = 2 * std::numbers::pi * u(rng), phase = 2 * std::numbers::pi * u(rng);
  const Vec2 c{10 * u(rng) - 5, 10 * u(rng) - 5};
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) {
    const double t = phase + 2 * std::numbers::pi * i / n;
    const double x = a * std::cos(t), y = b * std::sin(t);
    p.push_back({c.x + std::cos(angle) * x - std::sin(angle) * y, c.y + std::sin(angle) * x + std::cos(angle) * y});
  }
  return convex_hull(p);  // counter-clockwise, as the function asks
}

TEST(geometry_convex, HullOfTwoEqualsTheHullOfAllVertices) {
  std::mt19937_64 rng(20261218);
  for (int trial = 0; trial < 20000; ++trial) {
    const auto a = random_convex(rng);
    auto b = trial % 7 == 0 ? a : random_convex(rng);  // sometimes the same polygon
    if (trial % 5 == 0 && !a.empty()) b.push_back(a.front()), b = convex_hull(b);  // a shared vertex
    std::vector<Vec2> all = a;
    all.insert(all.end(), b.begin(), b.end());
    const auto want = convex_hull(all), got = convex_hull_of_two(a, b);
    ASSERT_EQ(got.size(), want.size()) << "trial " << trial;
    for (std::size_t i = 0; i < want.size(); ++i) {
      ASSERT_EQ(got[i].x, want[i].x) << "trial " << trial << ", vertex " << i;
      ASSERT_EQ(got[i].y, want[i].y) << "trial " << trial << ", vertex " << i;
    }
  }
}

}  // namespace
}  // namespace mvnplan::geometry
