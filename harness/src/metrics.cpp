#include "mvnplan/core/random.hpp"
#include "mvnplan/harness/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "mvnplan/core/angle.hpp"

namespace mvnplan::harness {
namespace {

using geometry::Pose;
using geometry::Vec2;

double point_segment(Vec2 p, Vec2 a, Vec2 b) {
  const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

double orient(Vec2 a, Vec2 b, Vec2 c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }

bool segments_cross(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  return ((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0));
}

double segment_segment(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  if (segments_cross(a, b, c, d)) return 0;
  return std::min({point_segment(a, c, d), point_segment(b, c, d), point_segment(c, a, b), point_segment(d, a, b)});
}

// Strictly inside a convex counter-clockwise polygon.
bool inside_convex(const std::vector<Vec2>& poly, Vec2 p) {
  for (size_t i = 0; i < poly.size(); ++i) {
    if (orient(poly[i], poly[(i + 1) % poly.size()], p) <= 0) return false;
  }
  return true;
}

uint64_t mix(uint64_t x) { return splitmix64(x); }

}  // namespace

ClearanceIndex::ClearanceIndex(const geometry::Map& map, const geometry::Robot& robot, double bucket)
    : footprint_(robot.footprint()), bounds_(map.bounds()), bucket_(bucket) {
  nx_ = std::max(1, static_cast<int>(std::ceil(bounds_.width() / bucket_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(bounds_.height() / bucket_)));
  buckets_.assign(static_cast<size_t>(nx_) * static_cast<size_t>(ny_), {});
  const auto cell = [&](double v, double lo, int n) {
    return std::clamp(static_cast<int>(std::floor((v - lo) / bucket_)), 0, n - 1);
  };
  for (const auto& poly : map.obstacles()) {
    for (size_t i = 0; i < poly.size(); ++i) {
      const Vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
      const auto id = static_cast<uint32_t>(segments_.size());
      segments_.push_back({a, b});
      const int i0 = cell(std::min(a.x, b.x), bounds_.xmin, nx_), i1 = cell(std::max(a.x, b.x), bounds_.xmin, nx_);
      const int j0 = cell(std::min(a.y, b.y), bounds_.ymin, ny_), j1 = cell(std::max(a.y, b.y), bounds_.ymin, ny_);
      for (int j = j0; j <= j1; ++j) {
        for (int x = i0; x <= i1; ++x) buckets_[static_cast<size_t>(j) * nx_ + x].push_back(id);
      }
    }
  }
}

double ClearanceIndex::clearance(const Pose& pose) const {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  std::vector<Vec2> fp;
  fp.reserve(footprint_.size());
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& v : footprint_) {
    const Vec2 w{pose.x + c * v.x - s * v.y, pose.y + s * v.x + c * v.y};
    fp.push_back(w);
    x0 = std::min(x0, w.x), x1 = std::max(x1, w.x), y0 = std::min(y0, w.y), y1 = std::max(y1, w.y);
  }
  // The map boundary: everything outside the bounds is blocked.
  double best = std::min({x0 - bounds_.xmin, bounds_.xmax - x1, y0 - bounds_.ymin, bounds_.ymax - y1});
  if (best <= 0) return 0;
  const auto bi = [&](double x) { return static_cast<int>(std::floor((x - bounds_.xmin) / bucket_)); };
  const auto bj = [&](double y) { return static_cast<int>(std::floor((y - bounds_.ymin) / bucket_)); };
  const int i0 = bi(x0), i1 = bi(x1), j0 = bj(y0), j1 = bj(y1);
  // Ring k: buckets within k of the footprint's bucket box. A segment in no bucket of rings < k
  // lies farther than (k - 1) * bucket from the footprint's box, hence from the footprint.
  for (int k = 0;; ++k) {
    if ((k - 1) * bucket_ >= best) break;
    if (i0 - k < 0 && j0 - k < 0 && i1 + k >= nx_ && j1 + k >= ny_ && k > 0) break;
    for (int j = j0 - k; j <= j1 + k; ++j) {
      if (j < 0 || j >= ny_) continue;
      const bool edge_row = (j == j0 - k || j == j1 + k);
      for (int i = i0 - k; i <= i1 + k; ++i) {
        if (i < 0 || i >= nx_) continue;
        if (!edge_row && i != i0 - k && i != i1 + k) continue;
        for (uint32_t id : buckets_[static_cast<size_t>(j) * nx_ + i]) {
          const Segment& g = segments_[id];
          for (size_t e = 0; e < fp.size(); ++e) {
            best = std::min(best, segment_segment(fp[e], fp[(e + 1) % fp.size()], g.a, g.b));
          }
          if (inside_convex(fp, g.a)) return 0;
        }
      }
    }
  }
  if (best > 0) {
    // No edge touches the footprint: it is either clear or wholly inside one obstacle. A ray from
    // one of its vertices to +x crosses an odd number of obstacle edges exactly when it is inside
    // (obstacles have disjoint interiors; edges spanning several buckets are counted once).
    const Vec2 p = fp[0];
    const int row = std::clamp(bj(p.y), 0, ny_ - 1);
    std::vector<uint32_t> crossed;
    for (int i = std::clamp(bi(p.x), 0, nx_ - 1); i < nx_; ++i) {
      for (uint32_t id : buckets_[static_cast<size_t>(row) * nx_ + i]) {
        const Segment& g = segments_[id];
        if ((g.a.y > p.y) != (g.b.y > p.y) && p.x < (g.b.x - g.a.x) * (p.y - g.a.y) / (g.b.y - g.a.y) + g.a.x) {
          crossed.push_back(id);
        }
      }
    }
    std::sort(crossed.begin(), crossed.end());
    const auto distinct = std::unique(crossed.begin(), crossed.end()) - crossed.begin();
    if (distinct % 2 == 1) return 0;
  }
  return best;
}

PathMetrics measure(const std::vector<Pose>& poses, bool contract) {
  PathMetrics m;
  bool in_rotation = false;
  int direction = 0;  // +1 forward, -1 backward
  for (size_t i = 0; i + 1 < poses.size(); ++i) {
    const Pose& a = poses[i];
    const Pose& b = poses[i + 1];
    const double dx = b.x - a.x, dy = b.y - a.y, d = std::hypot(dx, dy);
    const double dth = wrap_angle(b.theta - a.theta);
    m.turned_rad += std::abs(dth);
    if (contract) {
      if (d <= 1e-6) {
        if (std::abs(dth) > 1e-9 && !in_rotation) ++m.rotations;
        in_rotation = std::abs(dth) > 1e-9 || in_rotation;
      } else {
        in_rotation = false;
        m.length_m += d;
      }
      continue;
    }
    m.length_m += d;
    if (d > 1e-9) {
      const double mid = a.theta + dth / 2;
      const int dir = (dx * std::cos(mid) + dy * std::sin(mid)) >= 0 ? 1 : -1;
      if (direction != 0 && dir != direction) ++m.cusps;
      direction = dir;
    }
  }
  return m;
}

void measure_clearance(const ClearanceIndex& index, const std::vector<Pose>& poses, bool contract, PathMetrics& m,
                       double step) {
  if (poses.empty()) return;
  double lo = index.clearance(poses.front());
  double weighted = 0, driven = 0;
  const auto sample = [&](const Pose& p) {
    const double c = index.clearance(p);
    lo = std::min(lo, c);
    return c;
  };
  if (contract) {
    for (size_t i = 0; i + 1 < poses.size(); ++i) {
      const Pose& a = poses[i];
      const Pose& b = poses[i + 1];
      const double d = std::hypot(b.x - a.x, b.y - a.y);
      if (d <= 1e-6) {
        const double dth = wrap_angle(b.theta - a.theta);
        const int n = std::max(1, static_cast<int>(std::ceil(std::abs(dth) / step)));
        for (int k = 1; k <= n; ++k) (void)sample({a.x, a.y, a.theta + dth * k / n});
        continue;
      }
      const int n = std::max(1, static_cast<int>(std::ceil(d / step)));
      double previous = index.clearance(a);
      for (int k = 1; k <= n; ++k) {
        const double t = static_cast<double>(k) / n;
        const double c = sample({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.theta});
        weighted += (previous + c) / 2 * (d / n);  // trapezoid rule per metre driven
        previous = c;
      }
      driven += d;
    }
  } else {
    double previous = lo, since = 0;
    for (size_t i = 1; i < poses.size(); ++i) {
      since += std::hypot(poses[i].x - poses[i - 1].x, poses[i].y - poses[i - 1].y);
      if (since < step && i + 1 < poses.size()) continue;
      const double c = sample(poses[i]);
      weighted += (previous + c) / 2 * since;
      driven += since;
      previous = c;
      since = 0;
    }
  }
  m.clearance_min_m = lo;
  m.clearance_mean_m = driven > 0 ? weighted / driven : lo;
}

validation::MonteCarloReport simulate_curve(const validation::ExactWorld& world, const std::vector<Pose>& samples,
                                            const validation::NoiseModel& noise, uint64_t runs, uint64_t seed) {
  validation::MonteCarloReport report;
  report.runs = runs;
  const size_t steps = samples.empty() ? 0 : samples.size() - 1;
  report.first_collision_at.assign(steps, 0);
  for (uint64_t r = 0; r < runs && !samples.empty(); ++r) {
    std::mt19937_64 rng(mix(seed ^ mix(r)));
    std::normal_distribution<double> gauss(0.0, 1.0);
    Pose at{samples[0].x + noise.initial_sigma[0] * gauss(rng), samples[0].y + noise.initial_sigma[1] * gauss(rng),
            samples[0].theta + noise.initial_sigma[2] * gauss(rng)};
    bool ok = world.pose_free(at);
    size_t k = 0;
    for (; ok && k < steps; ++k) {
      const Pose& a = samples[k];
      const Pose& b = samples[k + 1];
      const double dth = wrap_angle(b.theta - a.theta);
      const double mid = a.theta + dth / 2;
      const double dx = b.x - a.x, dy = b.y - a.y;
      const double d = dx * std::cos(mid) + dy * std::sin(mid);  // signed, along the mid-step heading
      if (std::abs(d) <= 1e-9 && std::abs(dth) <= 1e-9) continue;
      const double dd = d + noise.sigma_d * std::sqrt(std::abs(d)) * gauss(rng);
      const double dt = dth + noise.sigma_drift * std::sqrt(std::abs(d)) * gauss(rng) +
                        noise.sigma_rot * std::sqrt(std::abs(dth)) * gauss(rng);
      const Pose next{at.x + dd * std::cos(at.theta + dt / 2), at.y + dd * std::sin(at.theta + dt / 2), at.theta + dt};
      if (std::abs(d) <= 1e-9) {
        ok = world.rotation_free(at.x, at.y, at.theta, dt);
      } else {
        ok = world.step_free(at, next);
      }
      if (!ok) break;
      at = next;
    }
    if (ok) {
      ++report.successes;
    } else if (k < steps) {
      ++report.first_collision_at[k];
    }
  }
  report.success_rate = runs ? static_cast<double>(report.successes) / static_cast<double>(runs) : 0.0;
  report.wilson95 = validation::wilson_interval(report.successes, runs);
  return report;
}

validation::MonteCarloReport path_monte_carlo(const validation::ExactWorld& world, const std::vector<geometry::Pose>& poses,
                                              const std::vector<int>& relocalize, bool contract,
                                              const validation::NoiseModel& noise, uint64_t runs, uint64_t seed) {
  if (contract) return validation::simulate(world, poses, relocalize, noise, runs, seed, 1);
  if (!relocalize.empty()) throw std::invalid_argument("path_monte_carlo: curve samples cannot relocalise");
  return simulate_curve(world, poses, noise, runs, seed);
}

}  // namespace mvnplan::harness
