#include "mvnplan/core/random.hpp"
#include "mvnplan/validation/monte_carlo.hpp"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cmath>
#include <random>
#include <thread>

#include "mvnplan/core/angle.hpp"

namespace mvnplan::validation {
namespace {

using geometry::Pose;

struct Primitive {
  bool rotate;
  size_t pose;   // index of the pose it starts from
  double amount; // rad (signed) or m
};

std::vector<Primitive> primitives(const std::vector<Pose>& poses) {
  std::vector<Primitive> out;
  for (size_t i = 0; i + 1 < poses.size(); ++i) {
    const double dx = poses[i + 1].x - poses[i].x, dy = poses[i + 1].y - poses[i].y;
    const double d = std::hypot(dx, dy);
    const double dth = wrap_angle(poses[i + 1].theta - poses[i].theta);
    if (d <= 1e-6 && std::abs(dth) <= 1e-6) continue;
    if (d <= 1e-6) {
      out.push_back({true, i, dth});
    } else {
      out.push_back({false, i, dx * std::cos(poses[i].theta) + dy * std::sin(poses[i].theta)});
    }
  }
  return out;
}

uint64_t mix(uint64_t x) { return splitmix64(x); }

}  // namespace

std::array<double, 2> wilson_interval(uint64_t successes, uint64_t runs) {
  if (runs == 0) return {0.0, 1.0};
  const double n = static_cast<double>(runs), p = static_cast<double>(successes) / n, z = 1.959963984540054;
  const double denom = 1 + z * z / n;
  const double centre = (p + z * z / (2 * n)) / denom;
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom;
  // At k = 0 or k = n the interval ends exactly at 0 or 1 (rounding would leave it short).
  return {successes == 0 ? 0.0 : std::max(0.0, centre - half), successes == runs ? 1.0 : std::min(1.0, centre + half)};
}

MonteCarloReport simulate(const ExactWorld& world, const std::vector<Pose>& poses, const std::vector<int>& relocalize,
                          const NoiseModel& noise, uint64_t runs, uint64_t seed, unsigned threads) {
  const std::vector<Primitive> prims = primitives(poses);
  std::vector<uint8_t> reset(poses.size(), 0);
  for (int i : relocalize) {
    if (i > 0 && static_cast<size_t>(i) < poses.size()) reset[static_cast<size_t>(i)] = 1;
  }
  const double step = std::clamp(noise.step, 1e-4, 0.05);
  // Returns the primitive index of the first collision, or prims.size() on success.
  const auto one_run = [&](uint64_t r) -> size_t {
    std::mt19937_64 rng(mix(seed ^ mix(r)));
    std::normal_distribution<double> gauss(0.0, 1.0);
    const auto draw_around = [&](const Pose& p) {
      return Pose{p.x + noise.initial_sigma[0] * gauss(rng), p.y + noise.initial_sigma[1] * gauss(rng),
                  p.theta + noise.initial_sigma[2] * gauss(rng)};
    };
    Pose at = draw_around(poses.front());
    if (!world.pose_free(at)) return prims.empty() ? SIZE_MAX : 0;
    for (size_t k = 0; k < prims.size(); ++k) {
      const Primitive& m = prims[k];
      if (reset[m.pose]) at = draw_around(poses[m.pose]);
      if (m.rotate) {
        // A rotation by dtheta adds N(0, sigma_rot^2 |dtheta|) to the heading.
        const double turn = m.amount + noise.sigma_rot * std::sqrt(std::abs(m.amount)) * gauss(rng);
        if (!world.rotation_free(at.x, at.y, at.theta, turn)) return k;
        at.theta += turn;
        continue;
      }
      // A drive of d in n steps of d/n <= step: each adds N(0, sigma_d^2 d/n) to the distance
      // and N(0, sigma_drift^2 d/n) to the heading; the position advances along the mid-step
      // heading (x_n = x_{n-1} + dD cos(theta_{n-1} + dtheta/2)).
      const int n = std::max(1, static_cast<int>(std::ceil(m.amount / step - 1e-12)));
      const double piece = m.amount / n;
      for (int s = 0; s < n; ++s) {
        const double dd = piece + noise.sigma_d * std::sqrt(piece) * gauss(rng);
        const double dt = noise.sigma_drift * std::sqrt(piece) * gauss(rng);
        const Pose next{at.x + dd * std::cos(at.theta + dt / 2), at.y + dd * std::sin(at.theta + dt / 2), at.theta + dt};
        if (!world.step_free(at, next)) return k;
        at = next;
      }
    }
    return prims.size();
  };
  MonteCarloReport report;
  report.runs = runs;
  report.first_collision_at.assign(prims.size(), 0);
  std::vector<size_t> outcome(runs);
  std::atomic<uint64_t> next{0};
  const auto work = [&] {
    for (uint64_t r = next++; r < runs; r = next++) outcome[r] = one_run(r);
  };
  const unsigned n = threads ? threads : std::clamp(std::thread::hardware_concurrency(), 1U, 16U);
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < n && t < runs; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  for (size_t o : outcome) {
    if (o == prims.size()) {
      ++report.successes;
    } else if (o < prims.size()) {
      ++report.first_collision_at[o];
    }
  }
  report.success_rate = runs ? static_cast<double>(report.successes) / static_cast<double>(runs) : 0.0;
  report.wilson95 = wilson_interval(report.successes, runs);
  return report;
}

}  // namespace mvnplan::validation
