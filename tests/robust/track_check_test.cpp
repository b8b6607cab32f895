// Section 8.3's check of a track on the model against the exact oracle: a track the model
// calls free must be free for the exact footprint (no exception); the agreement rate is
// printed.
#include "mvnplan/robust/track_check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "mvnplan/cspace/from_geometry.hpp"
#include "mvnplan/validation/exact.hpp"

namespace mvnplan::robust {
namespace {

TEST(TrackCheck, ModelFreeTracksAreExactlyFree) {
  const auto map = geometry::Map::load(MVNPLAN_SOURCE_DIR "/data/apartment.json");
  const auto robot = geometry::Robot::load(MVNPLAN_SOURCE_DIR "/data/wheelchair.json");
  cspace::ModelOptions options;
  options.sectors = 32;
  const auto built = cspace::build_model(map, robot, options);
  const validation::ExactWorld world(map, robot);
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

}  // namespace
}  // namespace mvnplan::robust
