// CGAL translation unit 2 of 2: footprint checks, swept hulls (paper section 6.1) and the
// robot's cell masks (section 6.2).
#include <CGAL/convex_hull_2.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "internal.hpp"
#include "map_impl.hpp"
#include "mvnplan/geometry/robot_model.hpp"
#include "mvnplan/geometry/sectors.hpp"

namespace mvnplan::geometry {
namespace detail {

using I64 = std::int64_t;

std::vector<Vec2> normalise_footprint(const std::vector<Vec2>& footprint, const std::string& source,
                                      const std::string& place) {
  const std::size_t n = footprint.size();
  if (n < 3) throw InputError(source, place, "a polygon needs at least 3 vertices, got " + std::to_string(n));
  std::vector<ExactPoint> pts;
  pts.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2& v = footprint[k];
    if (!std::isfinite(v.x) || !std::isfinite(v.y)) {
      throw InputError(source, place + "[" + std::to_string(k) + "]", "coordinates must be finite");
    }
    pts.push_back(exact_decimal(v));
  }
  // Repeated vertices (anywhere): sort indices by exact coordinates, compare neighbours.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return pts[a] < pts[b]; });
  for (std::size_t k = 0; k + 1 < n; ++k) {
    if (pts[order[k]] == pts[order[k + 1]]) {
      const std::size_t a = std::min(order[k], order[k + 1]);
      const std::size_t b = std::max(order[k], order[k + 1]);
      throw InputError(source, place,
                       "degenerate footprint: vertices " + std::to_string(a) + " and " + std::to_string(b) +
                           " coincide at (" + fmt(footprint[a].x) + ", " + fmt(footprint[a].y) + ")");
    }
  }
  bool collinear = true;
  for (std::size_t k = 2; k < n && collinear; ++k) collinear = CGAL::collinear(pts[0], pts[1], pts[k]);
  if (collinear)
    throw InputError(source, place, "degenerate footprint: all vertices are collinear (zero area)");
  const ExactPolygon poly(pts.begin(), pts.end());
  if (!poly.is_simple()) {
    throw InputError(source, place, "footprint is not a simple polygon: two of its edges cross or touch");
  }
  std::vector<std::size_t> idx(n);
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  if (poly.orientation() == CGAL::CLOCKWISE) std::reverse(idx.begin(), idx.end());
  std::vector<Vec2> out;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t prev = idx[(k + n - 1) % n];
    const std::size_t cur = idx[k];
    const std::size_t next = idx[(k + 1) % n];
    const CGAL::Orientation turn = CGAL::orientation(pts[prev], pts[cur], pts[next]);
    if (turn == CGAL::RIGHT_TURN) {
      throw InputError(source, place,
                       "footprint is not convex: reflex vertex " + std::to_string(cur) + " at (" +
                           fmt(footprint[cur].x) + ", " + fmt(footprint[cur].y) + ")");
    }
    if (turn == CGAL::LEFT_TURN) out.push_back(footprint[cur]);  // collinear middle vertices dropped
  }
  return out;
}

ExactPolygon exact_footprint(const Robot& robot) {
  Polygon fp(robot.footprint().begin(), robot.footprint().end());
  return exact_decimal(fp);
}

ExactPolygon exact_swept_hull(const Robot& robot, int s, int n) {
  return exact_binary(swept_hull(robot, s, n));
}

}  // namespace detail

using detail::ceil_clamped;
using detail::ExactPoint;
using detail::floor_clamped;
using detail::FT;
using detail::I64;

std::vector<Vec2> swept_hull(const Robot& robot, int s, int n) {
  const double lo = sector_lo(s, n);  // validates s and n
  const double hi = sector_hi(s, n);
  // Cut the sector into pieces of at most pi/16 so each arc piece has a tight tangent cap.
  const int pieces = std::max(1, 32 / n);
  std::vector<ExactPoint> pts;
  pts.emplace_back(0, 0);  // P itself
  for (const Vec2& v : robot.footprint()) {
    const double r = std::hypot(v.x, v.y);
    if (r == 0.0) continue;
    if (r < 1e-9) {  // a vertex (almost) at P: enclose its whole circle by a square
      const double q = 2.0 * r + 1e-12;
      for (const double sx : {-q, q}) {
        for (const double sy : {-q, q}) pts.emplace_back(sx, sy);
      }
      continue;
    }
    // Widened circle and sector: outweigh the rounding of hypot, atan2, cos and sin.
    const double rr = r * (1.0 + 1e-9) + 1e-12;
    const double eta = 1e-9 + 1e-12 / r;
    const double phi = std::atan2(v.y, v.x);
    const double a0 = phi + lo - eta;
    const double step = (hi - lo + 2.0 * eta) / pieces;
    const double cap = rr / std::cos(step / 2.0);  // tangent intersection distance
    for (int k = 0; k <= pieces; ++k) {
      const double a = a0 + k * step;
      pts.emplace_back(rr * std::cos(a), rr * std::sin(a));
    }
    for (int k = 0; k < pieces; ++k) {
      const double a = a0 + (k + 0.5) * step;
      pts.emplace_back(cap * std::cos(a), cap * std::sin(a));
    }
  }
  std::vector<ExactPoint> hull;
  CGAL::convex_hull_2(pts.begin(), pts.end(), std::back_inserter(hull));
  std::vector<Vec2> out;
  out.reserve(hull.size());
  // The hull's points are input points, so their doubles are exact.
  for (const ExactPoint& p : hull) out.push_back({CGAL::to_double(p.x()), CGAL::to_double(p.y())});
  return out;
}

SectorMask robot_sector_mask(const Robot& robot, int s, int n, double resolution) {
  if (!std::isfinite(resolution) || !(resolution > 0.0)) {
    throw InputError("command line", "resolution",
                     "must be a positive finite number of metres per cell, got " + detail::fmt(resolution));
  }
  const std::vector<Vec2> hull = swept_hull(robot, s, n);
  double extent = 0.0;
  for (const Vec2& p : hull) extent = std::max({extent, std::abs(p.x), std::abs(p.y)});
  if (extent / resolution > 65536.0) {
    throw InputError(robot.source(), "resolution",
                     "resolution " + detail::fmt(resolution) + " m is too fine for robot " +
                         detail::quote(robot.name()) + " (its swept area spans more than 65536 cells)");
  }
  const FT R = detail::exact_decimal(resolution);
  struct Uv {
    FT u;
    FT v;
  };
  std::vector<Uv> pts;
  pts.reserve(hull.size());
  for (const Vec2& p : hull) pts.push_back({FT(p.x) / R, FT(p.y) / R});
  const std::size_t m = pts.size();
  const FT* vmin = &pts[0].v;
  const FT* vmax = &pts[0].v;
  for (const Uv& p : pts) {
    if (p.v < *vmin) vmin = &p.v;
    if (p.v > *vmax) vmax = &p.v;
  }
  constexpr I64 kLo = -(I64{1} << 20);
  constexpr I64 kHi = I64{1} << 20;
  // Rows b whose open strip (b-1, b+1) meets the hull's open y-range: vmin - 1 < b < vmax + 1.
  const I64 b0 = floor_clamped(*vmin - FT(1), kLo, kHi) + 1;
  const I64 b1 = ceil_clamped(*vmax + FT(1), kLo, kHi) - 1;
  SectorMask mask;
  mask.b_min = static_cast<int>(b0);
  for (I64 b = b0; b <= b1; ++b) {
    // x-extent [U, V] of hull ∩ closed strip [b-1, b+1]; the open square (a-1, a+1) x
    // (b-1, b+1) meets the hull's interior iff a-1 < V and a+1 > U.
    const FT ylo(static_cast<double>(b - 1));
    const FT yhi(static_cast<double>(b + 1));
    const FT* best_lo = nullptr;
    const FT* best_hi = nullptr;
    std::vector<FT> cuts;
    for (std::size_t k = 0; k < m; ++k) {
      const Uv& p = pts[k];
      const Uv& q = pts[(k + 1) % m];
      if (!(p.v < ylo) && !(p.v > yhi)) {
        if (best_lo == nullptr || p.u < *best_lo) best_lo = &p.u;
        if (best_hi == nullptr || p.u > *best_hi) best_hi = &p.u;
      }
      for (const FT* line : {&ylo, &yhi}) {
        if ((p.v < *line && q.v > *line) || (p.v > *line && q.v < *line)) {
          cuts.push_back(p.u + (*line - p.v) * (q.u - p.u) / (q.v - p.v));
        }
      }
    }
    for (const FT& c : cuts) {
      if (best_lo == nullptr || c < *best_lo) best_lo = &c;
      if (best_hi == nullptr || c > *best_hi) best_hi = &c;
    }
    if (best_lo == nullptr) throw std::logic_error("robot_sector_mask: empty strip");
    const I64 a_lo = floor_clamped(*best_lo - FT(1), kLo, kHi) + 1;
    const I64 a_hi = ceil_clamped(*best_hi + FT(1), kLo, kHi) - 1;
    mask.rows.push_back({static_cast<int>(a_lo), static_cast<int>(a_hi)});
  }
  return mask;
}

std::vector<SectorMask> robot_sector_masks(const Robot& robot, int n, double resolution) {
  check_sector_count(n);
  std::vector<SectorMask> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int s = 0; s < n; ++s) out.push_back(robot_sector_mask(robot, s, n, resolution));
  return out;
}

}  // namespace mvnplan::geometry
