#include "mvnplan/robust/uncertainty.hpp"

#include "mvnplan/geometry/convex.hpp"

#include <Eigen/Eigenvalues>
#include <boost/math/distributions/chi_squared.hpp>

#include <algorithm>
#include <tuple>
#include <utility>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace mvnplan::robust {
namespace {

using geometry::Vec2;

using geometry::cross;

// The intersection of the lines a + s u and b + t v (not parallel).
Vec2 meet(Vec2 a, Vec2 u, Vec2 b, Vec2 v) {
  const double den = u.x * v.y - u.y * v.x;
  const double s = ((b.x - a.x) * v.y - (b.y - a.y) * v.x) / den;
  return {a.x + s * u.x, a.y + s * u.y};
}

}  // namespace


Covariance initial_covariance(const Noise& noise) {
  Covariance c = Covariance::Zero();
  for (int i = 0; i < 3; ++i) c(i, i) = noise.initial_sigma[static_cast<size_t>(i)] * noise.initial_sigma[static_cast<size_t>(i)];
  return c;
}

Covariance after_rotation(const Covariance& c, double dtheta, const Noise& noise) {
  Covariance out = c;
  out(2, 2) += noise.sigma_rot * noise.sigma_rot * std::abs(dtheta);
  return out;
}

Covariance after_drive(const Covariance& c, double theta, double distance, const Noise& noise,
                       std::vector<Covariance>* per_step) {
  const double step = std::clamp(noise.step, 1e-4, 0.05);
  const int n = std::max(1, static_cast<int>(std::ceil(distance / step - 1e-12)));
  const double delta = distance / n;
  const double ct = std::cos(theta), st = std::sin(theta);
  Eigen::Matrix3d jx = Eigen::Matrix3d::Identity();
  jx(0, 2) = -delta * st;
  jx(1, 2) = delta * ct;
  Eigen::Matrix<double, 3, 2> ju;
  ju << ct, -delta / 2 * st, st, delta / 2 * ct, 0, 1;
  Eigen::Matrix2d q = Eigen::Matrix2d::Zero();
  q(0, 0) = noise.sigma_d * noise.sigma_d * delta;
  q(1, 1) = noise.sigma_drift * noise.sigma_drift * delta;
  const Eigen::Matrix3d added = ju * q * ju.transpose();
  Covariance out = c;
  for (int i = 0; i < n; ++i) {
    out = jx * out * jx.transpose() + added;
    if (per_step) per_step->push_back(out);
  }
  return out;
}

double chi_square_quantile(double p, int dof) {
  if (!(p > 0 && p < 1) || dof < 1) throw std::invalid_argument("chi_square_quantile: p must be in (0, 1)");
  return boost::math::quantile(boost::math::chi_squared_distribution<double>(dof), p);
}

Ellipse position_ellipse(const Covariance& c, Vec2 centre, double k) {
  const Eigen::Matrix2d m = c.topLeftCorner<2, 2>();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(m);
  const Eigen::Vector2d values = eig.eigenvalues().cwiseMax(0.0);
  const Eigen::Vector2d major = eig.eigenvectors().col(1);
  return Ellipse{centre, k * std::sqrt(values(1)), k * std::sqrt(values(0)), std::atan2(major(1), major(0))};
}

std::vector<Vec2> Ellipse::outer_polygon(int n) const {
  // The vertices of a regular n-gon circumscribed about the unit circle (radius 1/cos(pi/n)),
  // mapped by the ellipse's affine map: the image circumscribes the ellipse.
  std::vector<Vec2> out;
  out.reserve(static_cast<std::size_t>(std::max(n, 0)));
  const double r = 1.0 / std::cos(std::numbers::pi / n) * (1 + 1e-12);
  const double ca = std::cos(angle), sa = std::sin(angle);
  const double a = std::max(semi_major, 1e-12), b = std::max(semi_minor, 1e-12);
  // The unit polygon's cosines and sines, made once for the default n (the same values).
  static const std::vector<std::pair<double, double>> kDefault = [] {
    std::vector<std::pair<double, double>> cs;
    for (int i = 0; i < 24; ++i) {
      const double t = 2 * std::numbers::pi * (i + 0.5) / 24;
      cs.emplace_back(std::cos(t), std::sin(t));
    }
    return cs;
  }();
  for (int i = 0; i < n; ++i) {
    double ct = 0, st = 0;
    if (n == 24) {
      std::tie(ct, st) = kDefault[static_cast<std::size_t>(i)];
    } else {
      const double t = 2 * std::numbers::pi * (i + 0.5) / n;
      ct = std::cos(t), st = std::sin(t);
    }
    const double u = a * r * ct, v = b * r * st;
    out.push_back({centre.x + ca * u - sa * v, centre.y + sa * u + ca * v});
  }
  return out;
}

Track track_between(const Ellipse& from, const Ellipse& to) {
  Track track;
  const auto p0 = from.outer_polygon(), p1 = to.outer_polygon();
  track.hull = geometry::convex_hull_of_two(p0, p1);
  // The travel axis; for a rotation in place (same centre) the larger ellipse's major axis.
  Vec2 u{to.centre.x - from.centre.x, to.centre.y - from.centre.y};
  double len = std::hypot(u.x, u.y);
  if (len < 1e-12) {
    const Ellipse& big = to.semi_major >= from.semi_major ? to : from;
    u = {std::cos(big.angle), std::sin(big.angle)};
    len = 1;
  }
  u = {u.x / len, u.y / len};
  const Vec2 left{-u.y, u.x};
  // T1, T2: the hull's edges joining the two polygons (the outer common tangents, taken on
  // the circumscribed polygons so that they lie outside the ellipses); when one polygon
  // holds the other there is no such edge, and the support lines parallel to the axis serve.
  auto from_first = [&](Vec2 v) {
    for (const Vec2& w : p0) {
      if (w.x == v.x && w.y == v.y) return true;
    }
    return false;
  };
  bool have_left = false, have_right = false;
  for (size_t i = 0; i < track.hull.size(); ++i) {
    const Vec2 a = track.hull[i], b = track.hull[(i + 1) % track.hull.size()];
    if (from_first(a) == from_first(b)) continue;
    const double side = (a.x + b.x) / 2 - from.centre.x;
    const double side_y = (a.y + b.y) / 2 - from.centre.y;
    if (side * left.x + side_y * left.y > 0) {
      track.t1 = {a, b};
      have_left = true;
    } else {
      track.t2 = {a, b};
      have_right = true;
    }
  }
  double lmin = 1e300, lmax = -1e300, amin = 1e300, amax = -1e300;
  Vec2 at_lmin{}, at_lmax{};
  for (const Vec2& v : track.hull) {
    const double along = (v.x - from.centre.x) * u.x + (v.y - from.centre.y) * u.y;
    const double lateral = (v.x - from.centre.x) * left.x + (v.y - from.centre.y) * left.y;
    amin = std::min(amin, along), amax = std::max(amax, along);
    if (lateral < lmin) lmin = lateral, at_lmin = v;
    if (lateral > lmax) lmax = lateral, at_lmax = v;
  }
  if (!have_left) track.t1 = {at_lmax, Vec2{at_lmax.x + u.x, at_lmax.y + u.y}};
  if (!have_right) track.t2 = {at_lmin, Vec2{at_lmin.x + u.x, at_lmin.y + u.y}};
  // Q1, Q2: support lines perpendicular to the axis, behind the start and beyond the end.
  const Vec2 back{from.centre.x + amin * u.x, from.centre.y + amin * u.y};
  const Vec2 front{from.centre.x + amax * u.x, from.centre.y + amax * u.y};
  const Vec2 d1{track.t1[1].x - track.t1[0].x, track.t1[1].y - track.t1[0].y};
  const Vec2 d2{track.t2[1].x - track.t2[0].x, track.t2[1].y - track.t2[0].y};
  track.quadrilateral = {meet(back, left, track.t2[0], d2), meet(front, left, track.t2[0], d2),
                         meet(front, left, track.t1[0], d1), meet(back, left, track.t1[0], d1)};
  return track;
}

}  // namespace mvnplan::robust
