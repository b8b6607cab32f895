#include "mvnplan/geometry/convex.hpp"

#include <algorithm>

namespace mvnplan::geometry {

namespace {

bool before(Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); }

// Andrew's monotone chain over points sorted by `before`.
std::vector<Vec2> hull_of_sorted(std::vector<Vec2> p) {
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<Vec2> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

// A convex polygon's vertices (counter-clockwise) in the order of `before`: its lower chain
// (from the first vertex in that order, counter-clockwise, to the last) merged with its upper
// chain taken backwards; both hold the two ends.
void in_order(const std::vector<Vec2>& poly, std::vector<Vec2>& out) {
  const std::size_t n = poly.size();
  std::size_t lo = 0, hi = 0;
  for (std::size_t i = 1; i < n; ++i) {
    if (before(poly[i], poly[lo])) lo = i;
    if (before(poly[hi], poly[i])) hi = i;
  }
  std::vector<Vec2> lower, upper;
  for (std::size_t i = lo;; i = (i + 1) % n) {
    lower.push_back(poly[i]);
    if (i == hi) break;
  }
  for (std::size_t i = lo;; i = (i + n - 1) % n) {
    upper.push_back(poly[i]);
    if (i == hi) break;
  }
  out.resize(lower.size() + upper.size());
  std::merge(lower.begin(), lower.end(), upper.begin(), upper.end(), out.begin(), before);
}

}  // namespace

std::vector<Vec2> convex_hull(std::vector<Vec2> p) {
  std::sort(p.begin(), p.end(), before);
  return hull_of_sorted(std::move(p));
}

std::vector<Vec2> convex_hull_of_two(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  if (a.empty() || b.empty()) {
    std::vector<Vec2> all = a;
    all.insert(all.end(), b.begin(), b.end());
    return convex_hull(std::move(all));
  }
  std::vector<Vec2> sa, sb, all;
  in_order(a, sa);
  in_order(b, sb);
  all.resize(sa.size() + sb.size());
  std::merge(sa.begin(), sa.end(), sb.begin(), sb.end(), all.begin(), before);
  if (!std::is_sorted(all.begin(), all.end(), before)) std::sort(all.begin(), all.end(), before);
  return hull_of_sorted(std::move(all));
}

}  // namespace mvnplan::geometry
