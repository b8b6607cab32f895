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

ClearanceField::ClearanceField(const geometry::BlockedGrid& grid)
    : spec_(grid.spec),
      inverse_(1 / grid.spec.resolution),
      half_diagonal_(grid.spec.resolution * std::sqrt(0.5)) {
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

double ClearanceField::centre_distance_above(Vec2 q) const {
  const double r = spec_.resolution;
  const double fx = (q.x - spec_.x0) * inverse_, fy = (q.y - spec_.y0) * inverse_;
  const double side = spec_.side();
  if (!(fx >= 0 && fy >= 0 && fx < side && fy < side)) return 0;
  const int i = static_cast<int>(fx), j = static_cast<int>(fy);
  const double dx = q.x - (spec_.x0 + (i + 0.5) * r), dy = q.y - (spec_.y0 + (j + 0.5) * r);
  const double d = std::sqrt(static_cast<double>(
                       squared_[static_cast<size_t>(j) * spec_.side() + static_cast<size_t>(i)])) *
                   r;
  return d + std::sqrt(dx * dx + dy * dy) + 1e-9 * (1 + std::abs(q.x) + std::abs(q.y));
}

double ClearanceField::clearance(Vec2 q) const {
  const double r = spec_.resolution;
  // The cell's index from a multiplication by 1/r may be off by one at a cell edge; the bound
  // below holds for any cell (the triangle inequality), so that does no harm.
  const double fx = (q.x - spec_.x0) * inverse_, fy = (q.y - spec_.y0) * inverse_;
  const double side = spec_.side();
  if (!(fx >= 0 && fy >= 0 && fx < side && fy < side)) return 0;  // also catches NaN
  const int i = static_cast<int>(fx), j = static_cast<int>(fy);
  const int32_t sq = squared_[static_cast<size_t>(j) * spec_.side() + static_cast<size_t>(i)];
  if (sq == 0) return 0;
  // dist(q, blocked) >= dist(q, blocked centres) - r/sqrt(2) >= D(c) - |q - c| - r/sqrt(2).
  const double dx = q.x - (spec_.x0 + (i + 0.5) * r), dy = q.y - (spec_.y0 + (j + 0.5) * r);
  const double bound = std::sqrt(static_cast<double>(sq)) * r - std::sqrt(dx * dx + dy * dy) -
                       half_diagonal_ - 1e-9 * (1 + std::abs(q.x) + std::abs(q.y));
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

std::vector<Circle> circle_cover(const std::vector<Vec2>& polygon, int k) {
  if (k < 1 || polygon.size() < 3) throw std::invalid_argument("circle_cover: k >= 1 and a polygon needed");
  if (k == 1) return {bounding_circle(polygon)};
  double x0 = polygon[0].x, x1 = x0, y0 = polygon[0].y, y1 = y0;
  for (const Vec2& v : polygon)
    x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
  const bool along_x = x1 - x0 >= y1 - y0;
  const double lo = along_x ? x0 : y0, hi = along_x ? x1 : y1;
  const auto coord = [&](Vec2 v) { return along_x ? v.x : v.y; };
  // Sutherland-Hodgman against coord >= a (keep_above) or coord <= a, exact for a convex polygon
  // up to the rounding of the cut points (absorbed by the radius's extra 1e-12 below). Neighbour
  // slabs share their cut line, so the pieces together are the polygon.
  const auto clip = [&](const std::vector<Vec2>& in, double a, bool keep_above) {
    std::vector<Vec2> out;
    const auto inside = [&](Vec2 v) { return keep_above ? coord(v) >= a : coord(v) <= a; };
    for (size_t i = 0; i < in.size(); ++i) {
      const Vec2 p = in[i], q = in[(i + 1) % in.size()];
      if (inside(p)) out.push_back(p);
      if (inside(p) != inside(q)) {
        const double t = (a - coord(p)) / (coord(q) - coord(p));
        out.push_back({p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)});
      }
    }
    return out;
  };
  std::vector<Circle> circles;
  for (int i = 0; i < k; ++i) {
    const double a = lo + (hi - lo) * i / k, b = i + 1 == k ? hi : lo + (hi - lo) * (i + 1) / k;
    const auto piece = clip(clip(polygon, a, true), b, false);
    if (piece.empty()) continue;
    Circle c = bounding_circle(piece);
    c.radius += 1e-12 * (1 + std::abs(hi) + std::abs(lo));  // the cut points' rounding
    circles.push_back(c);
  }
  return circles;
}

std::vector<Circle> inner_discs(const std::vector<Vec2>& polygon, int k) {
  if (k < 1 || polygon.size() < 3) throw std::invalid_argument("inner_discs: k >= 1 and a polygon needed");
  // Signed distance to the nearest edge's line, positive inside (counter-clockwise polygon).
  const auto depth = [&](Vec2 p) {
    double d = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < polygon.size(); ++i) {
      const Vec2 a = polygon[i], b = polygon[(i + 1) % polygon.size()];
      const double ex = b.x - a.x, ey = b.y - a.y;
      d = std::min(d, (ex * (p.y - a.y) - ey * (p.x - a.x)) / std::hypot(ex, ey));
    }
    return d;
  };
  double x0 = polygon[0].x, x1 = x0, y0 = polygon[0].y, y1 = y0;
  for (const Vec2& v : polygon)
    x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
  const bool along_x = x1 - x0 >= y1 - y0;
  std::vector<Circle> discs;
  constexpr int kSamples = 32;
  const double lo = along_x ? x0 : y0, hi = along_x ? x1 : y1;
  for (int i = 0; i < k; ++i) {
    // The deepest point of the slab (a grid search over it); among equally deep ones the one
    // nearest the slab's middle, so that the discs spread along the footprint.
    Circle best{{0, 0}, 0};
    double best_off = std::numeric_limits<double>::infinity();
    const double mid = lo + (hi - lo) * (i + 0.5) / k;
    for (int a = 0; a <= kSamples; ++a) {
      const double along = lo + (hi - lo) * (i + static_cast<double>(a) / kSamples) / k;
      for (int b = 0; b <= kSamples; ++b) {
        const double u = static_cast<double>(b) / kSamples;
        const Vec2 c = along_x ? Vec2{along, y0 + u * (y1 - y0)} : Vec2{x0 + u * (x1 - x0), along};
        const double d = depth(c);
        const double off = std::abs(along - mid);
        if (d > best.radius + 1e-12 || (d > best.radius - 1e-12 && off < best_off)) {
          best = {c, std::max(d, best.radius)};
          best_off = off;
        }
      }
    }
    best.radius = depth(best.centre);
    best.radius = best.radius * (1 - 1e-9) - 1e-12;
    if (best.radius > 0) discs.push_back(best);
  }
  return discs;
}

geometry::BlockedGrid occupied_centres(const geometry::Map& map, const geometry::GridSpec& spec) {
  geometry::BlockedGrid out;
  out.spec = spec;
  const int side = spec.side();
  out.cells.assign(static_cast<size_t>(side) * static_cast<size_t>(side), 0);
  constexpr double kEps = 1e-9;
  const double r = spec.resolution;
  const geometry::Bounds& b = map.bounds();
  for (int j = 0; j < side; ++j) {
    for (int i = 0; i < side; ++i) {
      const double x = spec.x0 + (i + 0.5) * r, y = spec.y0 + (j + 0.5) * r;
      if (x < b.xmin - kEps || x > b.xmax + kEps || y < b.ymin - kEps || y > b.ymax + kEps) {
        out.cells[static_cast<size_t>(j) * side + i] = 1;
      }
    }
  }
  for (const geometry::Polygon& poly : map.obstacles()) {
    double px0 = poly[0].x, px1 = px0, py0 = poly[0].y, py1 = py0;
    for (const Vec2& v : poly)
      px0 = std::min(px0, v.x), px1 = std::max(px1, v.x), py0 = std::min(py0, v.y), py1 = std::max(py1, v.y);
    const int i0 = std::max(0, static_cast<int>(std::floor((px0 - spec.x0) / r)) - 1);
    const int i1 = std::min(side - 1, static_cast<int>(std::ceil((px1 - spec.x0) / r)) + 1);
    const int j0 = std::max(0, static_cast<int>(std::floor((py0 - spec.y0) / r)) - 1);
    const int j1 = std::min(side - 1, static_cast<int>(std::ceil((py1 - spec.y0) / r)) + 1);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const Vec2 q{spec.x0 + (i + 0.5) * r, spec.y0 + (j + 0.5) * r};
        // Crossing number, and the distance to the boundary: only clear insiders count.
        bool inside = false;
        double near = std::numeric_limits<double>::infinity();
        for (size_t e = 0; e < poly.size(); ++e) {
          const Vec2 a = poly[e], c = poly[(e + 1) % poly.size()];
          if ((a.y > q.y) != (c.y > q.y) && q.x < a.x + (q.y - a.y) * (c.x - a.x) / (c.y - a.y))
            inside = !inside;
          const double ex = c.x - a.x, ey = c.y - a.y, len2 = ex * ex + ey * ey;
          const double t =
              len2 > 0 ? std::clamp(((q.x - a.x) * ex + (q.y - a.y) * ey) / len2, 0.0, 1.0) : 0.0;
          near = std::min(near, std::hypot(q.x - (a.x + t * ex), q.y - (a.y + t * ey)));
        }
        if (inside && near > kEps) out.cells[static_cast<size_t>(j) * side + i] = 1;
      }
    }
  }
  return out;
}

FootprintChecker::FootprintChecker(const geometry::Map& map, const geometry::Robot& robot,
                                   const CheckerOptions& options)
    : options_(options),
      grid_(geometry::rasterize(map, geometry::choose_grid(map, options.resolution))),
      field_(grid_),
      occupied_(occupied_centres(map, grid_.spec)),
      exact_(map, robot),
      inflated_(map, inflate(robot, options.inflation)),
      circles_(circle_cover(robot.footprint(), std::max(1, options.circles))),
      inner_(inner_discs(robot.footprint(), std::max(1, options.circles))) {
  if (!(options_.rotation_piece > 0) || !(options_.drive_piece > 0) || !(options_.inflation > 0) ||
      options_.circles < 1) {
    throw std::invalid_argument(
        "FootprintChecker: rotation_piece, drive_piece, inflation and circles must be positive");
  }
  for (const Vec2& v : robot.footprint()) p_radius_ = std::max(p_radius_, std::hypot(v.x, v.y));
  p_radius_ = p_radius_ * (1 + 1e-12) + 1e-12;
  double largest = 0;
  for (const Circle& c : circles_) {
    circle_offsets_.push_back(std::hypot(c.centre.x, c.centre.y));
    offset_ = std::max(offset_, circle_offsets_.back());
    largest = std::max(largest, c.radius);
  }
  margin_ = 1e-9 * (1 + largest + offset_);
}

double FootprintChecker::slack(const Pose& pose, double spin) const {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  double least = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < circles_.size(); ++i) {
    const Circle& k = circles_[i];
    const Vec2 centre{pose.x + c * k.centre.x - s * k.centre.y, pose.y + s * k.centre.x + c * k.centre.y};
    least = std::min(least, field_.clearance(centre) - k.radius - circle_offsets_[i] * spin);
    if (least <= 0) break;
  }
  return least - margin_;
}

bool FootprintChecker::pose_fast(const Pose& pose, double extra) const { return slack(pose) > extra; }

bool FootprintChecker::pose_surely_blocked(const Pose& pose) const {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  for (const Circle& k : inner_) {
    const Vec2 centre{pose.x + c * k.centre.x - s * k.centre.y, pose.y + s * k.centre.x + c * k.centre.y};
    if (occupied_.centre_distance_above(centre) < k.radius - margin_) return true;
  }
  return false;
}

bool FootprintChecker::curve_step_free(const Pose& a, const Pose& b, double length, double curvature) const {
  steps_.fetch_add(1, std::memory_order_relaxed);
  if (pose_fast(a, length * (1 + offset_ * curvature))) {
    steps_fast_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }
  return inflated_.step_free(a, b);
}

bool FootprintChecker::pose_free(const Pose& pose) const {
  poses_.fetch_add(1, std::memory_order_relaxed);
  if (pose_fast(pose)) {
    poses_fast_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }
  if (pose_surely_blocked(pose)) {
    poses_fast_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  return exact_.pose_free(pose);
}

bool FootprintChecker::rotation_free(double x, double y, double theta0, double dtheta) const {
  if (dtheta == 0) return pose_free({x, y, theta0});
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
    // Over the piece circle k's centre moves along an arc of length |c_k| |w|, at most half of it
    // from the middle heading.
    if (slack({x, y, a + w / 2}, std::abs(w) / 2) > 0) {
      rotations_fast_.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    if (pose_surely_blocked({x, y, a + w})) {
      rotations_fast_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    if (!exact_.rotation_free(x, y, a, w)) return false;
  }
  return true;
}

bool FootprintChecker::drive_piece_fast(const Pose& a, double dx, double dy) const {
  const double len = std::hypot(dx, dy);
  const int m = std::max(1, static_cast<int>(std::ceil(len / grid_.spec.resolution)));
  const double h = len / m;
  for (int k = 0; k <= m; ++k) {
    const double t = static_cast<double>(k) / m;
    if (!(slack({a.x + t * dx, a.y + t * dy, a.theta}) > h / 2)) return false;
  }
  return true;
}

bool FootprintChecker::drive_piece_blocked(const Pose& a, double dx, double dy) const {
  const int m = std::max(1, static_cast<int>(std::ceil(std::hypot(dx, dy) / grid_.spec.resolution)));
  for (int k = 0; k <= m; ++k) {
    const double t = static_cast<double>(k) / m;
    if (pose_surely_blocked({a.x + t * dx, a.y + t * dy, a.theta})) return true;
  }
  return false;
}

bool FootprintChecker::drive_free(const Pose& a, const Pose& b) const {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len = std::hypot(dx, dy);
  if (len == 0) return pose_free(a);
  const int n = std::max(1, static_cast<int>(std::ceil(len / options_.drive_piece)));
  Pose from = a;
  for (int k = 1; k <= n; ++k) {
    drives_.fetch_add(1, std::memory_order_relaxed);
    const Pose to = k == n ? Pose{b.x, b.y, a.theta} : Pose{a.x + dx * k / n, a.y + dy * k / n, a.theta};
    if (drive_piece_fast(from, to.x - from.x, to.y - from.y)) {
      drives_fast_.fetch_add(1, std::memory_order_relaxed);
    } else if (drive_piece_blocked(from, to.x - from.x, to.y - from.y)) {
      drives_fast_.fetch_add(1, std::memory_order_relaxed);
      return false;
    } else if (!exact_.drive_free(from, to)) {
      return false;
    }
    from = to;
  }
  return true;
}

bool CurveSweep::step(const Pose& next, double length) {
  const double travel = length * (1 + checker_.offset_ * curvature_);
  checker_.steps_.fetch_add(1, std::memory_order_relaxed);
  if (!(budget_ > travel)) budget_ = checker_.slack(last_);  // a fresh anchor
  if (budget_ > travel) {
    budget_ -= travel;
    checker_.steps_fast_.fetch_add(1, std::memory_order_relaxed);
    last_ = next;
    return true;
  }
  budget_ = -1;
  if (checker_.pose_surely_blocked(next)) {
    checker_.steps_fast_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  if (!checker_.inflated_.step_free(last_, next)) return false;
  last_ = next;
  return true;
}

CheckStats FootprintChecker::stats() const {
  return {poses_.load(),  poses_fast_.load(),  rotations_.load(), rotations_fast_.load(),
          drives_.load(), drives_fast_.load(), steps_.load(),     steps_fast_.load()};
}

void FootprintChecker::reset_stats() const {
  for (auto* c : {&poses_, &poses_fast_, &rotations_, &rotations_fast_, &drives_, &drives_fast_, &steps_,
                  &steps_fast_}) {
    c->store(0);
  }
}

geometry::Robot inflate(const geometry::Robot& robot, double delta) {
  if (!(delta >= 0) || !std::isfinite(delta))
    throw std::invalid_argument("inflate: delta must be finite and >= 0");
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
