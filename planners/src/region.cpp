#include "region.hpp"

// GCC's middle end reports copies of boost::container::small_vector that may leave the inline
// buffer (when the heap part is used) as reading past it: a known false positive.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wstringop-overread"
#endif

#include <algorithm>
#include <limits>

namespace mvnplan::planners::detail {
namespace {

double mod_2pi(double a) {
  if (a >= 0 && a < kTwoPi) return a;  // fmod's own result there
  if (a < 0 && a > -kTwoPi) return a + kTwoPi;
  a = std::fmod(a, kTwoPi);
  return a < 0 ? a + kTwoPi : a;
}
bool near(V2 a, V2 b, double eps) { return std::abs(a.x - b.x) <= eps && std::abs(a.y - b.y) <= eps; }

double seg_distance(V2 a, V2 b, V2 p) {
  const V2 ab = b - a;
  const double len2 = dot(ab, ab);
  double t = len2 > 0 ? dot(p - a, ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return norm(p - (a + t * ab));
}
V2 seg_nearest(V2 a, V2 b, V2 p) {
  const V2 ab = b - a;
  const double len2 = dot(ab, ab);
  double t = len2 > 0 ? dot(p - a, ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return a + t * ab;
}

}  // namespace

Region hull(Points pts) {
  std::sort(pts.begin(), pts.end(), [](V2 a, V2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  pts.erase(std::unique(pts.begin(), pts.end(), [](V2 a, V2 b) { return near(a, b, 1e-13); }), pts.end());
  if (pts.size() <= 2) return Region(pts.begin(), pts.end());
  boost::container::small_vector<V2, 64> h(2 * pts.size());
  size_t k = 0;
  auto turn = [](V2 o, V2 a, V2 b) { return cross(a - o, b - o); };
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && turn(h[k - 2], h[k - 1], pts[i]) <= 1e-18) --k;
    h[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && turn(h[k - 2], h[k - 1], pts[i]) <= 1e-18) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  if (h.size() == 2 && near(h[0], h[1], 1e-13)) h.resize(1);
  return Region(h.begin(), h.end());
}

Region clip(const Region& r, double a, double b, double c) {
  auto f = [&](V2 p) { return a * p.x + b * p.y - c; };
  auto snap = [&](V2 p) {
    if (b == 0.0) p.x = c / a;
    if (a == 0.0) p.y = c / b;
    return p;
  };
  auto cut = [&](V2 p, V2 q, double fp, double fq) {
    const double t = std::clamp(fp / (fp - fq), 0.0, 1.0);
    return snap(p + t * (q - p));
  };
  const size_t n = r.size();
  if (n == 0) return {};
  if (n == 1) return f(r[0]) <= kEps ? r : Region{};
  Points out;
  if (n == 2) {
    const double f0 = f(r[0]), f1 = f(r[1]);
    const bool i0 = f0 <= kEps, i1 = f1 <= kEps;
    if (i0 && i1) return r;
    if (!i0 && !i1) return {};
    out = {i0 ? r[0] : r[1], cut(r[0], r[1], f0, f1)};
    return hull(out);
  }
  // A polygon wholly inside is its own hull already (a Region is one).
  if (std::all_of(r.begin(), r.end(), [&](V2 p) { return f(p) <= kEps; })) return r;
  for (size_t i = 0; i < n; ++i) {
    const V2 p = r[i], q = r[(i + 1) % n];
    const double fp = f(p), fq = f(q);
    const bool ip = fp <= kEps, iq = fq <= kEps;
    if (ip) out.push_back(p);
    if (ip != iq) out.push_back(cut(p, q, fp, fq));
  }
  return hull(out);
}

Region clip(const Region& r, const Rect& rect) {
  if (r.size() <= 2) {
    Region out = clip(r, -1.0, 0.0, -rect.x0);
    out = clip(out, 1.0, 0.0, rect.x1);
    out = clip(out, 0.0, -1.0, -rect.y0);
    return clip(out, 0.0, 1.0, rect.y1);
  }
  auto inside = [&](V2 p) {  // (the side tests of the passes below)
    return -p.x - -rect.x0 <= kEps && p.x - rect.x1 <= kEps && -p.y - -rect.y0 <= kEps && p.y - rect.y1 <= kEps;
  };
  if (std::all_of(r.begin(), r.end(), inside)) return r;
  // Sutherland-Hodgman against the four sides (the cut points exactly on the sides), one hull
  // at the end: the polygon stays convex between the passes, with at most repeated vertices,
  // and a pass adds one vertex per crossing of the side (two, up to rounding).
  constexpr size_t kMax = 64;
  V2 buf0[2 * kMax], buf1[2 * kMax];
  V2* a = buf0;
  V2* b = buf1;
  size_t n = r.size();
  if (n > kMax) {
    Region out = clip(r, -1.0, 0.0, -rect.x0);
    out = clip(out, 1.0, 0.0, rect.x1);
    out = clip(out, 0.0, -1.0, -rect.y0);
    return clip(out, 0.0, 1.0, rect.y1);
  }
  std::copy(r.begin(), r.end(), a);
  const double lim[4] = {-rect.x0, rect.x1, -rect.y0, rect.y1};
  for (int side = 0; side < 4 && n > 0; ++side) {
    if (n > kMax) {  // (never seen) the general clip for the sides left
      Region out(a, a + n);
      for (int rest = side; rest < 4; ++rest) {
        out = rest < 2 ? clip(out, rest == 0 ? -1.0 : 1.0, 0.0, lim[rest])
                       : clip(out, 0.0, rest == 2 ? -1.0 : 1.0, lim[rest]);
      }
      return out;
    }
    const bool along_x = side < 2;
    const double sign = side % 2 == 0 ? -1.0 : 1.0;
    auto f = [&](V2 p) { return sign * (along_x ? p.x : p.y) - lim[side]; };
    size_t m = 0;
    double fp = f(a[0]);
    for (size_t i = 0; i < n; ++i) {
      const V2 p = a[i], q = a[i + 1 == n ? 0 : i + 1];
      const double fq = f(q);
      const bool ip = fp <= kEps, iq = fq <= kEps;
      if (ip) b[m++] = p;
      if (ip != iq) {
        const double t = std::clamp(fp / (fp - fq), 0.0, 1.0);
        V2 c = p + t * (q - p);
        (along_x ? c.x : c.y) = sign * lim[side];
        b[m++] = c;
      }
      fp = fq;
    }
    std::swap(a, b);
    n = m;
  }
  return hull(Points(a, a + n));
}

bool contains(const Region& r, V2 p, double eps) {
  const size_t n = r.size();
  if (n == 0) return false;
  if (n == 1) return norm(p - r[0]) <= eps;
  if (n == 2) return seg_distance(r[0], r[1], p) <= eps;
  const double e2 = eps * eps;
  for (size_t i = 0; i < n; ++i) {
    const V2 a = r[i], b = r[(i + 1) % n];
    const double c = cross(b - a, p - a);
    if (c < 0 && c * c > e2 * dot(b - a, b - a)) return false;  // c < -eps * |b - a|
  }
  return true;
}

bool contains(const Region& outer, const Region& inner, double eps) {
  if (inner.empty()) return true;
  return std::all_of(inner.begin(), inner.end(), [&](V2 p) { return contains(outer, p, eps); });
}

Region intersect(const Region& p, const Region& q) {
  if (p.empty() || q.empty()) return {};
  if (q.size() >= 3) {
    Region out = p;
    for (size_t i = 0; i < q.size() && !out.empty(); ++i) {
      const V2 a = q[i], b = q[(i + 1) % q.size()];
      const double len = norm(b - a);
      double na = (b.y - a.y) / len, nb = -(b.x - a.x) / len;
      if (a.x == b.x) nb = 0.0, na = b.y > a.y ? 1.0 : -1.0;
      if (a.y == b.y) na = 0.0, nb = b.x > a.x ? -1.0 : 1.0;
      out = clip(out, na, nb, na * a.x + nb * a.y);
    }
    return out;
  }
  if (p.size() >= 3) return intersect(q, p);
  if (p.size() == 1) return contains(q, p[0]) ? p : Region{};
  if (q.size() == 1) return contains(p, q[0]) ? q : Region{};
  // Two segments.
  const V2 a = p[0], b = p[1], c = q[0], d = q[1];
  const V2 ab = b - a, cd = d - c;
  const double den = cross(ab, cd);
  const double lab = norm(ab), lcd = norm(cd);
  if (std::abs(den) <= 1e-12 * lab * lcd) {
    if (std::abs(cross(ab, c - a)) > 1e-9 * lab) return {};
    const double tc = dot(c - a, ab) / (lab * lab), td = dot(d - a, ab) / (lab * lab);
    const double lo = std::max(0.0, std::min(tc, td)), hi = std::min(1.0, std::max(tc, td));
    if (lo > hi + 1e-9 / lab) return {};
    return hull({a + lo * ab, a + std::max(lo, hi) * ab});
  }
  const double t = cross(c - a, cd) / den, s = cross(c - a, ab) / den;
  if (t < -1e-9 / lab || t > 1 + 1e-9 / lab || s < -1e-9 / lcd || s > 1 + 1e-9 / lcd) return {};
  return {a + std::clamp(t, 0.0, 1.0) * ab};
}

V2 nearest(const Region& r, V2 p) {
  if (r.size() == 1) return r[0];
  if (r.size() >= 3 && contains(r, p, 0.0)) return p;
  V2 best = r[0];
  double bd = std::numeric_limits<double>::infinity();
  const size_t edges = r.size() == 2 ? 1 : r.size();
  for (size_t i = 0; i < edges; ++i) {
    const V2 c = seg_nearest(r[i], r[(i + 1) % r.size()], p);
    const double d = norm(c - p);
    if (d < bd) bd = d, best = c;
  }
  return best;
}

V2 centroid(const Region& r) {
  V2 s{};
  for (V2 p : r) s = s + p;
  return (1.0 / static_cast<double>(r.size())) * s;
}

Region reach(const Region& e, const Rect& rect, const Arc& arc, int sectors, int total) {
  if (e.empty()) return {};
  if (2 * sectors > total || arc.full()) return rect.polygon();
  if (2 * sectors == total) {
    const V2 n = dir(arc.lo + arc.width / 2);
    double lo = std::numeric_limits<double>::infinity();
    for (V2 p : e) lo = std::min(lo, dot(n, p));
    return clip(rect.polygon(), -n.x, -n.y, -lo);
  }
  const double len = (rect.diagonal() + 1.0) / std::cos(arc.width / 2);
  const V2 d1 = len * dir(arc.lo), d2 = len * dir(arc.hi());
  Points pts;
  pts.reserve(3 * e.size());
  for (V2 p : e) {
    pts.push_back(p);
    pts.push_back(p + d1);
    pts.push_back(p + d2);
  }
  return clip(hull(std::move(pts)), rect);
}

Arc directions_to(const Region& r, V2 q) {
  if (contains(r, q, 1e-12)) return {0.0, kTwoPi};
  const double base = std::atan2(r[0].y - q.y, r[0].x - q.x);
  double lo = 0, hi = 0;
  for (V2 p : r) {
    const double rel = wrap_angle(std::atan2(p.y - q.y, p.x - q.x) - base);
    lo = std::min(lo, rel);
    hi = std::max(hi, rel);
  }
  return {base + lo, hi - lo};
}

Arcs intersect_arcs(const Arcs& as, const Arcs& bs) {
  Arcs out;
  constexpr double tol = 1e-12;
  for (const Arc& a : as) {
    for (const Arc& b : bs) {
      if (a.full()) {
        out.push_back(b);
        continue;
      }
      if (b.full()) {
        out.push_back(a);
        continue;
      }
      const double d = mod_2pi(b.lo - a.lo);
      const double hi1 = std::min(d + b.width, a.width);
      if (hi1 >= d - tol) out.push_back({a.lo + d, std::max(0.0, hi1 - d)});
      const double hi2 = std::min(d - kTwoPi + b.width, a.width);
      if (hi2 >= -tol && !(d <= tol && hi1 >= d - tol)) out.push_back({a.lo, std::max(0.0, hi2)});
    }
  }
  return out;
}

bool in_arc(const Arc& arc, double t, double eps) {
  if (arc.full()) return true;
  const double d = mod_2pi(t - arc.lo);
  return d <= arc.width + eps || d >= kTwoPi - eps;
}

std::optional<Arc> join_arcs(const Arc& a, const Arc& b) {
  if (a.full() || b.full()) return Arc{a.lo, kTwoPi};
  constexpr double tol = 1e-9;
  const double d = mod_2pi(b.lo - a.lo);
  if (d <= a.width + tol || d >= kTwoPi - tol) {
    const double start = d >= kTwoPi - tol ? d - kTwoPi : d;
    const double lo = std::min(0.0, start);
    const double hi = std::max(a.width, start + b.width);
    return Arc{a.lo + lo, std::min(hi - lo, kTwoPi)};
  }
  const double d2 = mod_2pi(a.lo - b.lo);
  if (d2 <= b.width + tol) return Arc{b.lo, std::min(std::max(b.width, d2 + a.width), kTwoPi)};
  return std::nullopt;
}

std::optional<double> sweep_within(const Arc& u, double a, double b) {
  if (u.full()) return wrap_angle(b - a);
  constexpr double tol = 1e-9;
  auto rel = [&](double t) -> std::optional<double> {
    double r = mod_2pi(t - u.lo);
    if (r <= u.width + tol) return r;
    if (r >= kTwoPi - tol) return r - kTwoPi;
    return std::nullopt;
  };
  const auto ra = rel(a), rb = rel(b);
  if (!ra || !rb) return std::nullopt;
  return *rb - *ra;
}

std::optional<std::pair<double, double>> ray_hit(const Region& r, V2 q, V2 d) {
  constexpr double big = 1e300;
  const double tol = 1e-9;
  if (r.empty()) return std::nullopt;
  if (r.size() == 1) {
    const double t = dot(r[0] - q, d);
    if (t < -tol || norm(q + t * d - r[0]) > tol) return std::nullopt;
    return std::make_pair(std::max(t, 0.0), std::max(t, 0.0));
  }
  if (r.size() == 2) {
    const V2 a = r[0], b = r[1], ab = b - a;
    const double den = cross(d, ab);
    const double lab = norm(ab);
    if (std::abs(den) <= 1e-12 * lab) {
      if (std::abs(cross(d, a - q)) > tol) return std::nullopt;
      double ta = dot(a - q, d), tb = dot(b - q, d);
      if (ta > tb) std::swap(ta, tb);
      if (tb < -tol) return std::nullopt;
      return std::make_pair(std::max(ta, 0.0), std::max(tb, 0.0));
    }
    const double t = cross(a - q, ab) / den, s = cross(a - q, d) / den;
    if (t < -tol || s < -tol / lab || s > 1 + tol / lab) return std::nullopt;
    return std::make_pair(std::max(t, 0.0), std::max(t, 0.0));
  }
  double t0 = 0, t1 = big;
  for (size_t i = 0; i < r.size(); ++i) {
    const V2 a = r[i], b = r[(i + 1) % r.size()];
    const V2 e = b - a;
    const double len = norm(e);
    // inside: cross(e, x - a) >= -tol * len, x = q + t d
    const double num = cross(e, q - a) + tol * len;  // >= -t * cross(e, d)
    const double den = cross(e, d);
    if (std::abs(den) < 1e-15) {
      if (num < 0) return std::nullopt;
      continue;
    }
    const double t = -num / den;
    if (den > 0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t0 > t1) return std::nullopt;
  }
  return std::make_pair(t0, t1);
}

}  // namespace mvnplan::planners::detail
