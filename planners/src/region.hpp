// Internal: small exact-enough convex geometry in cell units for the window computations.
// A Region is a convex polygon, counter-clockwise, without repeated or collinear vertices;
// one vertex is a point, two a segment. Tolerances are absolute, in cells (kEps).
#pragma once

#include <boost/container/small_vector.hpp>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "mvnplan/core/angle.hpp"

namespace mvnplan::planners::detail {

inline constexpr double kEps = 1e-10;
inline constexpr double kTwoPi = 2 * std::numbers::pi;

struct V2 {
  double x = 0, y = 0;
};
inline V2 operator+(V2 a, V2 b) { return {a.x + b.x, a.y + b.y}; }
inline V2 operator-(V2 a, V2 b) { return {a.x - b.x, a.y - b.y}; }
inline V2 operator*(double k, V2 a) { return {k * a.x, k * a.y}; }
inline double dot(V2 a, V2 b) { return a.x * b.x + a.y * b.y; }
inline double cross(V2 a, V2 b) { return a.x * b.y - a.y * b.x; }
inline double norm(V2 a) { return std::sqrt(a.x * a.x + a.y * a.y); }
inline V2 dir(double a) { return {std::cos(a), std::sin(a)}; }

/// Small inline buffers: the windows, images and arc lists of the searches rarely exceed them,
/// so most of them never touch the heap.
using Region = boost::container::small_vector<V2, 8>;
using Points = boost::container::small_vector<V2, 32>;

/// An axis-aligned rectangle [x0, x1] x [y0, y1].
struct Rect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  [[nodiscard]] Region polygon() const { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }
  [[nodiscard]] double diagonal() const { return std::hypot(x1 - x0, y1 - y0); }
};

/// A closed arc of headings [lo, lo + width], width in [0, 2 pi] (2 pi: every heading).
struct Arc {
  double lo = 0, width = 0;
  [[nodiscard]] double hi() const { return lo + width; }
  [[nodiscard]] bool full() const { return width >= kTwoPi - 1e-12; }
};
using Arcs = boost::container::small_vector<Arc, 4>;

/// Convex hull (counter-clockwise), dropping duplicates and collinear points.
[[nodiscard]] Region hull(Points pts);
/// The part of r with a*x + b*y <= c. Axis-aligned cuts (a or b zero) put the new vertices
/// exactly on the line.
[[nodiscard]] Region clip(const Region& r, double a, double b, double c);
[[nodiscard]] Region clip(const Region& r, const Rect& rect);
/// Intersection of two convex regions (either may be a point or a segment).
[[nodiscard]] Region intersect(const Region& p, const Region& q);
/// True when the point lies in r within eps.
[[nodiscard]] bool contains(const Region& r, V2 p, double eps = 1e-9);
/// True when every vertex of inner lies in outer within eps.
[[nodiscard]] bool contains(const Region& outer, const Region& inner, double eps = 1e-9);
/// The point of r nearest to p.
[[nodiscard]] V2 nearest(const Region& r, V2 p);
[[nodiscard]] V2 centroid(const Region& r);

/// Reach: (e + cone(arc)) clipped to rect: every point a straight drive from a point of e with
/// a heading in the closed arc reaches without leaving the rectangle (rect is convex and holds
/// e). `sectors`, `total`: the arc is `sectors` of `total` equal sectors, which decides the
/// wide cases exactly (half-plane at sectors * 2 == total, everything beyond).
[[nodiscard]] Region reach(const Region& e, const Rect& rect, const Arc& arc, int sectors, int total);

/// An angle wrapped to (-pi, pi].
using mvnplan::wrap_angle;
/// Angles: the directions from q to the points of r (an arc narrower than pi unless q is in r,
/// then the full circle).
[[nodiscard]] Arc directions_to(const Region& r, V2 q);
/// Intersection of arc lists (each list a union of disjoint arcs).
[[nodiscard]] Arcs intersect_arcs(const Arcs& a, const Arcs& b);
/// True when heading t lies in the arc (within eps radians).
[[nodiscard]] bool in_arc(const Arc& arc, double t, double eps = 1e-12);
/// The union of two closed arcs that overlap or touch (nullopt when they do not).
[[nodiscard]] std::optional<Arc> join_arcs(const Arc& a, const Arc& b);
/// The signed rotation from heading a to heading b that stays inside arc u (both must lie in
/// it); the short way when u is the full circle. nullopt when a or b is outside u.
[[nodiscard]] std::optional<double> sweep_within(const Arc& u, double a, double b);
/// The parameter range [t0, t1] (t >= 0) of the ray q + t d inside r; nullopt when it misses.
[[nodiscard]] std::optional<std::pair<double, double>> ray_hit(const Region& r, V2 q, V2 d);

}  // namespace mvnplan::planners::detail
