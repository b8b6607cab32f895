#include "turns.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>

#include "smooth.hpp"

namespace mvnplan::planners::detail {
namespace {

double wrap(double a) { return cspace::GridFrame::wrap(a); }
// |wrap(a)| for the difference of two headings in (-pi, pi] or near it (|a| < 3 pi), cheaply.
double abs_turn(double a) {
  constexpr double pi = std::numbers::pi;
  if (a > pi) a -= 2 * pi;
  if (a <= -pi) a += 2 * pi;
  return std::abs(a);
}

constexpr uint32_t kNone = 0xFFFFFFFFu;
constexpr double kSame = 1e-9;  // m: two points closer than this are one position

enum class Kind : uint8_t { Start, Goal, StartRay, GoalRay, Turn };

struct Point {
  double x = 0, y = 0;  // world
  V2 p;                 // cells
  Kind kind = Kind::Turn;
  double psi = 0;       // rays: the heading of the ray's drive (from the start, into the goal)
};

// Points along a ray from `from` with heading `theta` (driven forward from `from`, or, when
// `back`, driven forward into `from`) that a strict drive along the ray reaches and where every
// cell within the strict tolerance is full (any rotation there): at most `keep` of them, spread
// along the reachable part.
void ray_points(const CacheData& cache, const Pose& from, double theta, bool back, double max_cells, size_t keep,
                Kind kind, std::vector<Point>& out) {
  const ModelIndex& idx = cache.index();
  const double r = idx.frame().resolution;
  const V2 d = back ? -1.0 * dir(theta) : dir(theta);
  V2 prev = cell_point(idx, from.x, from.y);
  std::vector<Point> found;
  const double step = 0.5;
  for (double t = step; t <= max_cells; t += step) {
    const double x = from.x + t * r * d.x, y = from.y + t * r * d.y;
    const V2 q = cell_point(idx, x, y);
    if (!(back ? cache.strict_drive(q, prev, theta) : cache.strict_drive(prev, q, theta))) break;
    prev = q;
    bool all = true;
    for (int64_t i = static_cast<int64_t>(std::floor(q.x - 1e-7)); all && i <= static_cast<int64_t>(std::floor(q.x + 1e-7)); ++i) {
      for (int64_t j = static_cast<int64_t>(std::floor(q.y - 1e-7)); all && j <= static_cast<int64_t>(std::floor(q.y + 1e-7)); ++j) {
        all = cache.full_cell(i, j);
      }
    }
    if (all) found.push_back({x, y, q, kind, theta});
  }
  if (found.size() <= keep) {
    out.insert(out.end(), found.begin(), found.end());
    return;
  }
  for (size_t k = 0; k < keep; ++k) out.push_back(found[k * (found.size() - 1) / (keep - 1)]);
}

// The headings of the rays cast from a pose: its own, and every sector centre a strict rotation
// at the point reaches from it (start) or turns into it (goal).
std::vector<double> ray_headings(const CacheData& cache, V2 p, double theta, bool into) {
  std::vector<double> out{theta};
  const int n = cache.sectors();
  const double w = cache.index().sector_width();
  for (int s = 0; s < n; ++s) {
    const double c = cspace::GridFrame::wrap(s * w);
    if (std::abs(cspace::GridFrame::wrap(c - theta)) < 1e-9) continue;
    if (into ? strict_turn(cache, p, c, theta) : strict_turn(cache, p, theta, c)) out.push_back(c);
  }
  return out;
}

}  // namespace

std::optional<std::vector<Station>> plan_turn_points(const CacheData& cache, const Pose& start, const Pose& goal,
                                                     const TurnLayerOptions& o, DistanceField& field,
                                                     TurnLayerStats& stats) {
  const ModelIndex& idx = cache.index();
  const double ts = start.theta, tg = goal.theta;
  const V2 ps = cell_point(idx, start.x, start.y), pg = cell_point(idx, goal.x, goal.y);

  // A turn on the spot: no station but the start and the goal, at one position.
  if (std::hypot(goal.x - start.x, goal.y - start.y) <= kSame) {
    if (!(goal.x == start.x && goal.y == start.y)) return std::nullopt;
    if (!strict_turn(cache, ps, ts, tg)) return std::nullopt;
    return std::vector<Station>{{start.x, start.y}};
  }

  // The special points: start, goal, the rays.
  std::vector<Point> pts;
  pts.push_back({start.x, start.y, ps, Kind::Start, ts});
  pts.push_back({goal.x, goal.y, pg, Kind::Goal, tg});
  const double ray = 2 * o.radius;
  for (double psi : ray_headings(cache, ps, ts, false)) ray_points(cache, start, psi, false, ray, 3, Kind::StartRay, pts);
  for (double psi : ray_headings(cache, pg, tg, true)) ray_points(cache, goal, psi, true, ray, 3, Kind::GoalRay, pts);
  stats.ray_points = pts.size() - 2;
  const auto base = static_cast<uint32_t>(pts.size());
  const auto& tps = cache.turn_points();
  const size_t total = base + tps.size();
  auto point = [&](uint32_t v) -> Point {
    if (v < base) return pts[v];
    const TurnPoint& t = tps[v - base];
    return {t.x, t.y, t.p, Kind::Turn, 0.0};
  };

  std::vector<double> heading(total, 0.0);    // arrival heading of a closed point
  std::vector<uint32_t> parent(total, kNone);
  std::vector<uint8_t> closed(total, 0);
  std::vector<double> gval(total, 0.0);
  std::vector<double> best(total, std::numeric_limits<double>::infinity());

  struct Item {
    double f, g;
    uint32_t v, from;
    double phi;
    bool operator>(const Item& b) const { return f > b.f; }
  };
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const double hw = o.heuristic_weight;
  const Rect grid{0, 0, static_cast<double>(cache.side()), static_cast<double>(cache.side())};
  auto h = [&](V2 p) { return hw * field.at(p, grid); };
  auto rot_cost = [&](double a) {
    const double d = abs_turn(a);
    return d <= 1e-12 ? 0.0 : o.rotation_weight * d + o.turn_cost;
  };
  const double r2 = o.radius * o.radius;

  std::vector<uint32_t> near;
  // Pushes the edges from u (closed) to its candidates; with `via` (u's parent, closed), also
  // the edges from via to them (any-angle: skipping u removes the turn there when the drive
  // from via passes; checked lazily like the others).
  auto expand = [&](uint32_t u) {
    const Point pu = point(u);
    const uint32_t via = parent[u];
    auto push_from = [&](uint32_t a, const Point& pa, uint32_t v, const Point& pv) {
      if (closed[v] || v == a) return;
      const double dx = pv.x - pa.x, dy = pv.y - pa.y;
      if (dx * dx + dy * dy <= kSame * kSame) return;
      const double length = norm(pv.p - pa.p);
      if (gval[a] + length >= best[v]) return;  // (the rest of the cost is >= 0)
      double phi = std::atan2(dy, dx);
      if (pv.kind == Kind::StartRay) {
        if (pa.kind != Kind::Start) return;
        phi = pv.psi;
      } else if (pv.kind == Kind::Goal && pa.kind == Kind::GoalRay) {
        phi = pa.psi;
      }
      double c = length + rot_cost(phi - heading[a]);
      if (pv.kind == Kind::Goal) c += rot_cost(tg - phi);
      const double g = gval[a] + c;
      if (g >= best[v]) return;  // lazy A*: only improvements (reset when the best one fails)
      best[v] = g;
      open.push({g + (pv.kind == Kind::Goal ? 0.0 : h(pv.p)), g, v, a, phi});
      ++stats.generated;
    };
    auto push = [&](uint32_t v) {
      const Point pv = point(v);
      push_from(u, pu, v, pv);
      if (via != kNone && pv.kind != Kind::StartRay) push_from(via, point(via), v, pv);
    };
    push(1);
    for (uint32_t v = 2; v < base; ++v) {
      const V2 d = pts[v].p - pu.p;
      if (pts[v].kind == Kind::StartRay ? pu.kind == Kind::Start : dot(d, d) <= r2) push(v);
    }
    cache.turn_points_near(pu.p, o.radius, near);
    for (uint32_t t : near) push(base + t);
  };

  heading[0] = wrap(ts);
  closed[0] = 1;
  expand(0);
  bool found = false;
  while (!open.empty() && stats.expanded < o.max_expansions) {
    if ((stats.edges_checked & 63) == 0 && o.stop.reached()) break;
    if (!field.ready && stats.expanded >= o.field_after) {
      // A long search: the distance field guides better than the straight line; re-rank.
      field.ensure();
      std::vector<Item> items;
      items.reserve(open.size());
      while (!open.empty()) {
        Item x = open.top();
        open.pop();
        if (point(x.v).kind != Kind::Goal) x.f = x.g + h(point(x.v).p);
        items.push_back(x);
      }
      open = decltype(open)(std::greater<>(), std::move(items));
    }
    const Item it = open.top();
    open.pop();
    if (closed[it.v]) continue;
    ++stats.edges_checked;
    const Point pu = point(it.from), pv = point(it.v);
    // Lazy edge check: the rotation at the tail, the drive, and at the goal the last rotation.
    double phi = it.phi;
    if (std::abs(wrap(phi - heading[it.from])) <= 1e-12) phi = heading[it.from];
    const auto t = strict_turn(cache, pu.p, heading[it.from], phi);
    bool ok = t.has_value() && cache.strict_drive(pu.p, pv.p, phi);
    std::optional<double> last;
    if (ok && pv.kind == Kind::Goal) {
      last = strict_turn(cache, pv.p, phi, tg);
      ok = last.has_value();
    }
    if (!ok) {
      ++stats.edges_failed;
      if (it.g == best[it.v]) best[it.v] = std::numeric_limits<double>::infinity();
      continue;
    }
    closed[it.v] = 1;
    parent[it.v] = it.from;
    heading[it.v] = phi;
    gval[it.v] = it.g;
    ++stats.expanded;
    if (pv.kind == Kind::Goal) {
      found = true;
      break;
    }
    expand(it.v);
  }
  if (!found) return std::nullopt;

  std::vector<Station> out;
  for (uint32_t v = 1; v != kNone; v = parent[v]) out.push_back({point(v).x, point(v).y});
  std::reverse(out.begin(), out.end());
  return out;
}

}  // namespace mvnplan::planners::detail
