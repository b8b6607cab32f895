// The extended planner's certificate (certify_path, planner.hpp) tested the way a claim must be:
// on a path whose success rate is known (10^5 runs), with the requested probability just above
// that rate, every certification is wrong; over 1000 certificates with their own seeds the
// rate of wrong certifications must not exceed the stated error kCertificateError (2.5 %):
// the test fails when the lower end of the 95 % Wilson interval of that rate is above it. A
// certificate that only asks the upper bound to reach the claim is run beside it and must be
// caught by the same test (it certifies nearly always).
#include "mvnplan/robust/planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "mvnplan/validation/monte_carlo.hpp"

namespace mvnplan::robust {
namespace {

TEST(Certificate, WrongCertificationsAtMostTheStatedError) {
  // A disc of radius 0.1 m driving 1.5 m along a wall, 0.06 m of clearance: about 90 % success
  // under the default noise.
  const auto map = geometry::Map::from_polygons("hall", {0, 0, 3, 1.6}, {geometry::Polygon{{0, 0}, {3, 0}, {3, 0.5}, {0, 0.5}}});
  std::vector<geometry::Vec2> disc;
  for (int i = 0; i < 12; ++i) disc.push_back({0.1 * std::cos(2 * std::numbers::pi * i / 12), 0.1 * std::sin(2 * std::numbers::pi * i / 12)});
  const validation::ExactWorld world(map, geometry::Robot::from_footprint("disc", disc));
  const Noise noise;
  const validation::NoiseModel& model = noise;
  const std::vector<planners::Pose> path{{0.4, 0.66, 0.0}, {1.9, 0.66, 0.0}};
  const std::vector<int> relocalize{0, 1};
  // The true rate from 10^5 runs; the request sits 3.3 standard errors above it, so that the
  // true rate is below the request (one-sided 99.95 %) and every certification is wrong.
  const auto truth = validation::simulate(world, {{0.4, 0.66, 0.0}, {1.9, 0.66, 0.0}}, relocalize, model, 100'000, 424242);
  const double q = truth.success_rate;
  const double p = q + 3.3 * std::sqrt(q * (1 - q) / 1e5);
  ASSERT_GT(q, 0.85);
  ASSERT_LT(q, 0.95);
  constexpr int kCertificates = 1000;
  uint64_t wrong = 0, runs = 0;
  for (int i = 0; i < kCertificates; ++i) {
    const Certificate c = certify_path(world, path, relocalize, noise, p, 1000, 1'000'003ULL * static_cast<uint64_t>(i + 1));
    wrong += c.certified;
    runs += c.runs;
  }
  const auto rate = validation::wilson_interval(wrong, kCertificates);
  std::printf("true rate %.4f (10^5 runs), requested %.4f: %llu of %d certificates certified (%.2f %%, 95 %% [%.2f, %.2f] %%), "
              "%.0f runs each on average; stated error %.1f %%\n",
              q, p, static_cast<unsigned long long>(wrong), kCertificates, 100.0 * static_cast<double>(wrong) / kCertificates,
              100 * rate[0], 100 * rate[1], static_cast<double>(runs) / kCertificates, 100 * kCertificateError);
  EXPECT_LE(rate[0], kCertificateError) << wrong << " wrong certifications of " << kCertificates;

  // The one-sided check the certificate must not be: "certified" when the upper 95 % bound of
  // 300 runs reaches p. The same test catches it.
  constexpr int kNaive = 200;
  uint64_t naive_wrong = 0;
  for (int i = 0; i < kNaive; ++i) {
    const auto r = validation::simulate(world, {{0.4, 0.66, 0.0}, {1.9, 0.66, 0.0}}, relocalize, model, 300, 77 + static_cast<uint64_t>(i));
    naive_wrong += r.wilson95[1] >= p;
  }
  const auto naive = validation::wilson_interval(naive_wrong, kNaive);
  std::printf("upper-bound check: %llu of %d wrong (95 %% lower bound %.1f %%)\n", static_cast<unsigned long long>(naive_wrong), kNaive,
              100 * naive[0]);
  EXPECT_GT(naive[0], kCertificateError);
}

// The union bound over a query's tests: their errors sum to the stated error for any number of
// rounds (plan_robust makes at least one round), each positive.
TEST(Certificate, TestErrorsShareTheStatedError) {
  for (int max_rounds = 0; max_rounds <= 6; ++max_rounds) {
    double sum = 0;
    for (int index = 0; index <= std::max(1, max_rounds); ++index) {
      EXPECT_GT(test_error(index, max_rounds), 0) << "max_rounds " << max_rounds << ", test " << index;
      sum += test_error(index, max_rounds);
    }
    EXPECT_NEAR(sum, kCertificateError, 1e-15) << "max_rounds " << max_rounds;
  }
}

}  // namespace
}  // namespace mvnplan::robust
