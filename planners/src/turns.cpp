#include "turns.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include "mvnplan/planners/best_first.hpp"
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

// The lazy weighted A* over turn points: an open-list item is an edge (from -> v) with the g it
// gives v, checked only when popped (the rotation at the tail, the drive, and at the goal the
// last rotation); a node is closed by the first of its edges that passes.
class TurnSearch {
 public:
  struct Item {
    double f, g;
    uint32_t v, from;
    double phi;
    bool operator>(const Item& b) const { return f > b.f; }
  };
  using Open = search::BinaryHeap<Item>;
  using Search = search::BestFirst<TurnSearch>;

  TurnSearch(const CacheData& cache, const Pose& goal, const TurnLayerOptions& o, DistanceField& field,
             TurnLayerStats& stats, std::vector<Point> pts)
      : cache_(cache),
        o_(o),
        field_(field),
        stats_(stats),
        pts_(std::move(pts)),
        base_(static_cast<uint32_t>(pts_.size())),
        tg_(goal.theta),
        r2_(o.radius * o.radius),
        grid_{0, 0, static_cast<double>(cache.side()), static_cast<double>(cache.side())} {
    const size_t total = base_ + cache.turn_points().size();
    heading_.assign(total, 0.0);
    parent_.assign(total, kNone);
    gval_.assign(total, 0.0);
  }

  // The start (point 0) closed with its heading, its edges pushed.
  void seed(double start_theta, Search& search) {
    heading_[0] = wrap(start_theta);
    search.close(0);
    push_edges(0, search);
  }
  [[nodiscard]] uint32_t parent(uint32_t v) const { return parent_[v]; }
  [[nodiscard]] Point point(uint32_t v) const {
    if (v < base_) return pts_[v];
    const TurnPoint& t = cache_.turn_points()[v - base_];
    return {t.x, t.y, t.p, Kind::Turn, 0.0};
  }

  [[nodiscard]] static uint32_t id(const Item& item) { return item.v; }
  // A long search: the distance field guides better than the straight line; re-rank.
  void before_pop(Search& search) {
    if (field_.ready || search.expanded() < o_.field_after) return;
    field_.ensure();
    search.open().rekey([&](Item& x) {
      if (point(x.v).kind != Kind::Goal) x.f = x.g + h(point(x.v).p);
    });
  }
  // Lazy edge check: the rotation at the tail, the drive, and at the goal the last rotation.
  search::Visit visit(const Item& it, Search& search) {
    const Point pu = point(it.from), pv = point(it.v);
    double phi = it.phi;
    if (std::abs(wrap(phi - heading_[it.from])) <= 1e-12) phi = heading_[it.from];
    const auto t = strict_turn(cache_, pu.p, heading_[it.from], phi);
    bool ok = t.has_value() && cache_.strict_drive(pu.p, pv.p, phi);
    if (ok && pv.kind == Kind::Goal) ok = strict_turn(cache_, pv.p, phi, tg_).has_value();
    if (!ok) {
      ++stats_.edges_failed;
      if (it.g == search.best_g(it.v)) search.forget(it.v);
      return search::Visit::Rejected;
    }
    parent_[it.v] = it.from;
    heading_[it.v] = phi;
    gval_[it.v] = it.g;
    return search::Visit::Accepted;
  }
  bool is_goal(const Item& it) const { return point(it.v).kind == Kind::Goal; }
  void expand(const Item& it, Search& search) { push_edges(it.v, search); }

 private:
  [[nodiscard]] double h(V2 p) const { return o_.heuristic_weight * field_.at(p, grid_); }
  [[nodiscard]] double rot_cost(double a) const {
    const double d = abs_turn(a);
    return d <= 1e-12 ? 0.0 : o_.rotation_weight * d + o_.turn_cost;
  }

  // The edge a -> v (a closed) when it improves v (lazy A*: only improvements, reset when the
  // best one fails).
  void push_from(uint32_t a, const Point& pa, uint32_t v, const Point& pv, Search& search) {
    if (search.closed(v) || v == a) return;
    const double dx = pv.x - pa.x, dy = pv.y - pa.y;
    if (dx * dx + dy * dy <= kSame * kSame) return;
    const double length = norm(pv.p - pa.p);
    if (gval_[a] + length >= search.best_g(v)) return;  // (the rest of the cost is >= 0)
    double phi = std::atan2(dy, dx);
    if (pv.kind == Kind::StartRay) {
      if (pa.kind != Kind::Start) return;
      phi = pv.psi;
    } else if (pv.kind == Kind::Goal && pa.kind == Kind::GoalRay) {
      phi = pa.psi;
    }
    double c = length + rot_cost(phi - heading_[a]);
    if (pv.kind == Kind::Goal) c += rot_cost(tg_ - phi);
    const double g = gval_[a] + c;
    if (!search.improve(v, g)) return;
    search.push({g + (pv.kind == Kind::Goal ? 0.0 : h(pv.p)), g, v, a, phi});
    ++stats_.generated;
  }

  // The edges from u (closed) to its candidates; with `via` (u's parent, closed), also the
  // edges from via to them (any-angle: skipping u removes the turn there when the drive from
  // via passes; checked lazily like the others).
  void push_edges(uint32_t u, Search& search) {
    const Point pu = point(u);
    const uint32_t via = parent_[u];
    auto push = [&](uint32_t v) {
      const Point pv = point(v);
      push_from(u, pu, v, pv, search);
      if (via != kNone && pv.kind != Kind::StartRay) push_from(via, point(via), v, pv, search);
    };
    push(1);
    for (uint32_t v = 2; v < base_; ++v) {
      const V2 d = pts_[v].p - pu.p;
      if (pts_[v].kind == Kind::StartRay ? pu.kind == Kind::Start : dot(d, d) <= r2_) push(v);
    }
    cache_.turn_points_near(pu.p, o_.radius, near_);
    for (uint32_t t : near_) push(base_ + t);
  }

  const CacheData& cache_;
  const TurnLayerOptions& o_;
  DistanceField& field_;
  TurnLayerStats& stats_;
  std::vector<Point> pts_;
  uint32_t base_;
  double tg_, r2_;
  Rect grid_;
  std::vector<double> heading_;  // arrival heading of a closed point
  std::vector<uint32_t> parent_;
  std::vector<double> gval_;  // g of a closed point (the search's best_g: of the best edge pushed)
  std::vector<uint32_t> near_;
};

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
  TurnSearch policy(cache, goal, o, field, stats, std::move(pts));
  TurnSearch::Search search(policy, {o.max_expansions, o.stop, search::LimitCheck::BeforePop});
  policy.seed(ts, search);
  const auto outcome = search.run();
  stats.expanded = search.expanded();
  stats.edges_checked = search.checked();
  if (outcome.stop != search::Stop::Goal) return std::nullopt;

  std::vector<Station> out;
  for (uint32_t v = 1; v != kNone; v = policy.parent(v)) out.push_back({policy.point(v).x, policy.point(v).y});
  std::reverse(out.begin(), out.end());
  return out;
}

}  // namespace mvnplan::planners::detail
