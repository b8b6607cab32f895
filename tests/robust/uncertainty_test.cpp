// Section 8.1-8.2: the propagated covariance against a Monte Carlo of the noise model, and
// the tracks against the ellipses they must hold.
#include "mvnplan/robust/uncertainty.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace mvnplan::robust {
namespace {

using geometry::Vec2;

TEST(Uncertainty, ChiSquareQuantile) {
  for (double p : {0.5, 0.9, 0.99, 0.999}) EXPECT_NEAR(chi_square_quantile(p, 2), -2 * std::log(1 - p), 1e-9);
  EXPECT_NEAR(chi_square_quantile(0.95, 1), 1.959963984540054 * 1.959963984540054, 1e-9);
  EXPECT_THROW((void)chi_square_quantile(1.0, 2), std::invalid_argument);
}

// The first-order propagation must match the sample covariance of the noise model's own
// equations (CONTRACT.md) for small noise.
TEST(Uncertainty, DriveAndRotationMatchMonteCarlo) {
  const Noise noise;
  std::mt19937_64 rng(4);
  std::normal_distribution<double> g(0.0, 1.0);
  for (double theta : {0.0, 0.7, -2.0}) {
    const double distance = 3.0, turn = 1.2;
    Covariance c = initial_covariance(noise);
    c = after_drive(c, theta, distance, noise);
    c = after_rotation(c, turn, noise);
    const int runs = 40000;
    Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    std::vector<Eigen::Vector3d> samples;
    for (int r = 0; r < runs; ++r) {
      double x = noise.initial_sigma[0] * g(rng), y = noise.initial_sigma[1] * g(rng), t = theta + noise.initial_sigma[2] * g(rng);
      const int n = 60;
      const double delta = distance / n;
      for (int s = 0; s < n; ++s) {
        const double dd = delta + noise.sigma_d * std::sqrt(delta) * g(rng);
        const double dt = noise.sigma_drift * std::sqrt(delta) * g(rng);
        x += dd * std::cos(t + dt / 2);
        y += dd * std::sin(t + dt / 2);
        t += dt;
      }
      t += turn + noise.sigma_rot * std::sqrt(turn) * g(rng);
      samples.emplace_back(x, y, t);
      mean += samples.back();
    }
    mean /= runs;
    for (const auto& s : samples) sum += (s - mean) * (s - mean).transpose();
    const Eigen::Matrix3d sample = sum / (runs - 1);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        EXPECT_NEAR(sample(i, j), c(i, j), 0.05 * std::sqrt(c(i, i) * c(j, j)) + 1e-7) << "theta " << theta << " (" << i << ", " << j << ")";
      }
    }
  }
}

bool inside_convex(const std::vector<Vec2>& poly, Vec2 p) {
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
    if ((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x) < -1e-12) return false;
  }
  return true;
}

TEST(Track, HoldsBothEllipses) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-3, 3), s(0.01, 0.5), a(-std::numbers::pi, std::numbers::pi);
  for (int trial = 0; trial < 300; ++trial) {
    const Ellipse e0{{u(rng), u(rng)}, 0, 0, a(rng)};
    Ellipse from = e0, to{{u(rng), u(rng)}, 0, 0, a(rng)};
    from.semi_major = s(rng), from.semi_minor = from.semi_major * s(rng) * 2;
    to.semi_major = s(rng), to.semi_minor = to.semi_major * s(rng) * 2;
    if (trial % 10 == 0) to.centre = from.centre;  // a rotation in place
    const Track t = track_between(from, to);
    const std::vector<Vec2> quad(t.quadrilateral.begin(), t.quadrilateral.end());
    for (const Ellipse* e : {&from, &to}) {
      for (int k = 0; k < 64; ++k) {
        const double phi = 2 * std::numbers::pi * k / 64;
        const double x = e->semi_major * std::cos(phi), y = e->semi_minor * std::sin(phi);
        const Vec2 p{e->centre.x + std::cos(e->angle) * x - std::sin(e->angle) * y,
                     e->centre.y + std::sin(e->angle) * x + std::cos(e->angle) * y};
        EXPECT_TRUE(inside_convex(t.hull, p)) << "trial " << trial;
        EXPECT_TRUE(inside_convex(quad, p)) << "trial " << trial;
      }
    }
  }
}

}  // namespace
}  // namespace mvnplan::robust
