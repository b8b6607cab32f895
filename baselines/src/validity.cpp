#include "mvnplan/baselines/validity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace mvnplan::baselines {

using geometry::Pose;
using geometry::Vec2;

namespace {

// One pass of the exact 1D squared distance transform (Felzenszwalb & Huttenlocher 2012):
// out[q] = min over p with finite f[p] of (q - p)^2 + f[p]. At least one f[p] must be finite.
void distance_1d(const std::vector<double>& f, std::vector<double>& out, std::vector<int>& v,
                 std::vector<double>& z) {
  const int n = static_cast<int>(f.size());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (!std::isfinite(f[static_cast<size_t>(q)])) continue;
    const double fq = f[static_cast<size_t>(q)] + static_cast<double>(q) * q;
    double s = -kInf;
    while (k >= 0) {
      const int p = v[static_cast<size_t>(k)];
      s = (fq - (f[static_cast<size_t>(p)] + static_cast<double>(p) * p)) / (2.0 * (q - p));
      if (s <= z[static_cast<size_t>(k)]) {
        --k;
        s = -kInf;
      } else {
        break;
      }
    }
    ++k;
    v[static_cast<size_t>(k)] = q;
    z[static_cast<size_t>(k)] = s;
    z[static_cast<size_t>(k) + 1] = kInf;
  }
  if (k < 0) throw std::logic_error("distance_1d: no finite entry");
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[static_cast<size_t>(j) + 1] < q) ++j;
    const int p = v[static_cast<size_t>(j)];
    out[static_cast<size_t>(q)] = static_cast<double>(q - p) * (q - p) + f[static_cast<size_t>(p)];
  }
}

}  // namespace

ClearanceField::ClearanceField(const geometry::BlockedGrid& grid) : spec_(grid.spec) {
  const int side = grid.side();
  const int n = side + 2;  // one ring of blocked cells around the grid
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> column(static_cast<size_t>(n) * static_cast<size_t>(n));
  std::vector<double> f(static_cast<size_t>(n)), out(static_cast<size_t>(n));
  std::vector<int> v(static_cast<size_t>(n));
  std::vector<double> z(static_cast<size_t>(n) + 1);
  const auto blocked = [&](int pi, int pj) {
    if (pi == 0 || pj == 0 || pi == n - 1 || pj == n - 1) return true;
    return grid.blocked(pi - 1, pj - 1);
  };
  // Columns: the border rows are blocked, so every column has a finite entry.
  for (int pi = 0; pi < n; ++pi) {
    for (int pj = 0; pj < n; ++pj) f[static_cast<size_t>(pj)] = blocked(pi, pj) ? 0.0 : kInf;
    distance_1d(f, out, v, z);
    for (int pj = 0; pj < n; ++pj) column[static_cast<size_t>(pj) * n + pi] = out[static_cast<size_t>(pj)];
  }
  squared_.assign(static_cast<size_t>(side) * static_cast<size_t>(side), 0);
  for (int pj = 1; pj < n - 1; ++pj) {
    for (int pi = 0; pi < n; ++pi) f[static_cast<size_t>(pi)] = column[static_cast<size_t>(pj) * n + pi];
    distance_1d(f, out, v, z);
    for (int pi = 1; pi < n - 1; ++pi) {
      squared_[static_cast<size_t>(pj - 1) * side + static_cast<size_t>(pi - 1)] =
          static_cast<int32_t>(out[static_cast<size_t>(pi)]);
    }
  }
}

double ClearanceField::centre_distance(int i, int j) const {
  const int side = spec_.side();
  if (i < 0 || j < 0 || i >= side || j >= side) return 0;
  return std::sqrt(static_cast<double>(squared_[static_cast<size_t>(j) * side + static_cast<size_t>(i)])) *
         spec_.resolution;
}

double ClearanceField::clearance(Vec2 q) const {
  const double r = spec_.resolution;
  const double fx = (q.x - spec_.x0) / r, fy = (q.y - spec_.y0) / r;
  const double side = spec_.side();
  if (!(fx >= 0 && fy >= 0 && fx < side && fy < side)) return 0;  // also catches NaN
  const int i = static_cast<int>(fx), j = static_cast<int>(fy);
  const double d = centre_distance(i, j);
  if (d == 0) return 0;
  // dist(q, blocked) >= dist(q, blocked centres) - r/sqrt(2) >= D(c) - |q - c| - r/sqrt(2), for
  // any cell c (the triangle inequality), so rounding in the choice of c does no harm.
  const double cx = spec_.x0 + (i + 0.5) * r, cy = spec_.y0 + (j + 0.5) * r;
  const double bound = d - std::hypot(q.x - cx, q.y - cy) - r * std::sqrt(0.5) -
                       1e-9 * (1 + std::abs(q.x) + std::abs(q.y));
  return std::max(0.0, bound);
}

Circle bounding_circle(const std::vector<Vec2>& points) {
  if (points.empty()) throw std::invalid_argument("bounding_circle: no points");
  const auto radius_of = [&](Vec2 c) {
    double r = 0;
    for (const Vec2& p : points) r = std::max(r, std::hypot(p.x - c.x, p.y - c.y));
    return r;
  };
  // Brute force over the circles through two points (as diameter) and three points; the
  // footprint has few vertices. Whatever the candidate, the radius is the true largest distance
  // from the chosen centre, so the circle always holds every point.
  Circle best{points.front(), radius_of(points.front())};
  const auto consider = [&](Vec2 c) {
    if (!std::isfinite(c.x) || !std::isfinite(c.y)) return;
    const double r = radius_of(c);
    if (r < best.radius) best = {c, r};
  };
  const size_t n = points.size();
  for (size_t a = 0; a < n; ++a) {
    for (size_t b = a + 1; b < n; ++b) {
      consider({(points[a].x + points[b].x) / 2, (points[a].y + points[b].y) / 2});
      for (size_t c = b + 1; c < n; ++c) {
        const Vec2 p = points[a], q = points[b], s = points[c];
        const double d = 2 * (p.x * (q.y - s.y) + q.x * (s.y - p.y) + s.x * (p.y - q.y));
        if (std::abs(d) < 1e-15) continue;
        const double p2 = p.x * p.x + p.y * p.y, q2 = q.x * q.x + q.y * q.y, s2 = s.x * s.x + s.y * s.y;
        consider({(p2 * (q.y - s.y) + q2 * (s.y - p.y) + s2 * (p.y - q.y)) / d,
                  (p2 * (s.x - q.x) + q2 * (p.x - s.x) + s2 * (q.x - p.x)) / d});
      }
    }
  }
  best.radius = best.radius * (1 + 1e-12) + 1e-12;
  return best;
}

FootprintChecker::FootprintChecker(const geometry::Map& map, const geometry::Robot& robot,
                                   const CheckerOptions& options)
    : options_(options),
      grid_(geometry::rasterize(map, geometry::choose_grid(map, options.resolution))),
      field_(grid_),
      exact_(map, robot),
      circle_(bounding_circle(robot.footprint())) {
  if (!(options_.rotation_piece > 0) || !(options_.drive_piece > 0)) {
    throw std::invalid_argument("FootprintChecker: rotation_piece and drive_piece must be positive");
  }
  for (const Vec2& v : robot.footprint()) p_radius_ = std::max(p_radius_, std::hypot(v.x, v.y));
  p_radius_ = p_radius_ * (1 + 1e-12) + 1e-12;
  margin_ = 1e-9 * (1 + circle_.radius);
}

Vec2 FootprintChecker::circle_centre(double x, double y, double theta) const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {x + c * circle_.centre.x - s * circle_.centre.y, y + s * circle_.centre.x + c * circle_.centre.y};
}

bool FootprintChecker::pose_fast(const Pose& pose) const {
  return field_.clearance(circle_centre(pose.x, pose.y, pose.theta)) > circle_.radius + margin_;
}

bool FootprintChecker::pose_free(const Pose& pose) const {
  poses_.fetch_add(1, std::memory_order_relaxed);
  if (pose_fast(pose)) {
    poses_fast_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }
  return exact_.pose_free(pose);
}

bool FootprintChecker::rotation_free(double x, double y, double theta0, double dtheta) const {
  if (dtheta == 0) return pose_free({x, y, theta0});
  const double offset = std::hypot(circle_.centre.x, circle_.centre.y);
  // The whole turn at once: every footprint point stays within p_radius_ of P.
  if (field_.clearance({x, y}) > p_radius_ + margin_) {
    rotations_.fetch_add(1, std::memory_order_relaxed);
    rotations_fast_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(dtheta) / options_.rotation_piece)));
  const double w = dtheta / n;
  for (int k = 0; k < n; ++k) {
    rotations_.fetch_add(1, std::memory_order_relaxed);
    const double a = theta0 + w * k;
    // Over the piece the circle's centre moves along an arc of length |c| |w|, at most half of
    // it from the middle heading.
    if (field_.clearance(circle_centre(x, y, a + w / 2)) > circle_.radius + offset * std::abs(w) / 2 + margin_) {
      rotations_fast_.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    if (!exact_.rotation_free(x, y, a, w)) return false;
  }
  return true;
}

bool FootprintChecker::drive_piece_fast(const Pose& a, double dx, double dy) const {
  const double len = std::hypot(dx, dy);
  const int m = std::max(1, static_cast<int>(std::ceil(len / grid_.spec.resolution)));
  const double h = len / m;
  const Vec2 c0 = circle_centre(a.x, a.y, a.theta);
  const double need = circle_.radius + h / 2 + margin_;
  for (int k = 0; k <= m; ++k) {
    const double t = static_cast<double>(k) / m;
    if (!(field_.clearance({c0.x + t * dx, c0.y + t * dy}) > need)) return false;
  }
  return true;
}

bool FootprintChecker::drive_free(const Pose& a, const Pose& b) const {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len = std::hypot(dx, dy);
  if (len == 0) return pose_free(a);
  const int n = std::max(1, static_cast<int>(std::ceil(len / options_.drive_piece)));
  Pose from = a;
  for (int k = 1; k <= n; ++k) {
    drives_.fetch_add(1, std::memory_order_relaxed);
    const Pose to = k == n ? Pose{b.x, b.y, a.theta}
                           : Pose{a.x + dx * k / n, a.y + dy * k / n, a.theta};
    if (drive_piece_fast(from, to.x - from.x, to.y - from.y)) {
      drives_fast_.fetch_add(1, std::memory_order_relaxed);
    } else if (!exact_.drive_free(from, to)) {
      return false;
    }
    from = to;
  }
  return true;
}

CheckStats FootprintChecker::stats() const {
  return {poses_.load(), poses_fast_.load(), rotations_.load(), rotations_fast_.load(), drives_.load(),
          drives_fast_.load()};
}

void FootprintChecker::reset_stats() const {
  for (auto* c : {&poses_, &poses_fast_, &rotations_, &rotations_fast_, &drives_, &drives_fast_}) c->store(0);
}

geometry::Robot inflate(const geometry::Robot& robot, double delta) {
  if (!(delta >= 0) || !std::isfinite(delta)) throw std::invalid_argument("inflate: delta must be finite and >= 0");
  const auto& fp = robot.footprint();  // convex, counter-clockwise
  const size_t n = fp.size();
  // Edge i from fp[i] to fp[i+1], outward normal (e.y, -e.x)/|e|, moved line n.p = n.fp[i] + delta.
  std::vector<Vec2> normal(n);
  std::vector<double> offset(n);
  for (size_t i = 0; i < n; ++i) {
    const Vec2 p = fp[i], q = fp[(i + 1) % n];
    const double ex = q.x - p.x, ey = q.y - p.y, len = std::hypot(ex, ey);
    normal[i] = {ey / len, -ex / len};
    offset[i] = normal[i].x * p.x + normal[i].y * p.y + delta;
  }
  std::vector<Vec2> out(n);
  for (size_t i = 0; i < n; ++i) {
    const size_t h = (i + n - 1) % n;  // the edges meeting at vertex i: h and i
    const Vec2 a = normal[h], b = normal[i];
    const double det = a.x * b.y - a.y * b.x;
    out[i] = {(offset[h] * b.y - a.y * offset[i]) / det, (a.x * offset[i] - offset[h] * b.x) / det};
  }
  return geometry::Robot::from_footprint(robot.name() + "+" + std::to_string(delta), std::move(out),
                                         robot.kinematics(), robot.odometry());
}

}  // namespace mvnplan::baselines
