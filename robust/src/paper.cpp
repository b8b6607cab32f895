// The paper's robust planner, section 8 (paper.hpp): step 1, then step 2 with Cases 1-3,
// intermediate points, the risk coefficient and the risk-weighted A* from the path's prefix.
#include "mvnplan/robust/paper.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <queue>
#include <stdexcept>
#include <unordered_map>

#include "mvnplan/core/angle.hpp"
#include "mvnplan/core/stopwatch.hpp"
#include "mvnplan/mvn/code.hpp"
#include "mvnplan/robust/track_check.hpp"

namespace mvnplan::robust {
namespace {

using geometry::Vec2;
using planners::Pose;

bool is_rotation(const Pose& a, const Pose& b) { return std::hypot(b.x - a.x, b.y - a.y) <= 1e-9; }
double path_length(const std::vector<Pose>& p) {
  double s = 0;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) s += std::hypot(p[i + 1].x - p[i].x, p[i + 1].y - p[i].y);
  return s;
}

// One motion's track (8.2) from the covariance c at its first pose; *c_end: at its last.
struct MotionTrack {
  Ellipse e0, e1;
  Track track;
  double lo = 0, hi = 0;
  Covariance c1;
};
MotionTrack motion_track(const Pose& a, const Pose& b, const Covariance& c, const Noise& noise, double k) {
  MotionTrack t;
  if (is_rotation(a, b)) {
    const double d = wrap_angle(b.theta - a.theta);
    t.c1 = after_rotation(c, d, noise);
    t.e0 = t.e1 = position_ellipse(c, {a.x, a.y}, k);
    const double spread = k * std::sqrt(std::max(t.c1(2, 2), 0.0));
    t.lo = std::min(a.theta, a.theta + d) - spread;
    t.hi = std::max(a.theta, a.theta + d) + spread;
  } else {
    t.c1 = after_drive(c, a.theta, std::hypot(b.x - a.x, b.y - a.y), noise);
    t.e0 = position_ellipse(c, {a.x, a.y}, k);
    t.e1 = position_ellipse(t.c1, {b.x, b.y}, k);
    const double spread = k * std::sqrt(std::max(t.c1(2, 2), 0.0));
    t.lo = a.theta - spread;
    t.hi = a.theta + spread;
  }
  t.track = track_between(t.e0, t.e1);
  return t;
}

Covariance propagate(const Pose& a, const Pose& b, const Covariance& c, const Noise& noise) {
  if (is_rotation(a, b)) return after_rotation(c, wrap_angle(b.theta - a.theta), noise);
  return after_drive(c, a.theta, std::hypot(b.x - a.x, b.y - a.y), noise);
}

// The 8-connected component of `cells` holding `seed`.
std::vector<GridCell> component_of(const std::vector<GridCell>& cells, GridCell seed) {
  std::vector<GridCell> out{seed}, stack{seed};
  std::vector<uint8_t> taken(cells.size(), 0);
  while (!stack.empty()) {
    const GridCell c = stack.back();
    stack.pop_back();
    for (std::size_t n = 0; n < cells.size(); ++n) {
      if (taken[n] || cells[n] == seed) continue;
      if (std::abs(cells[n].i - c.i) <= 1 && std::abs(cells[n].j - c.j) <= 1) {
        taken[n] = 1;
        out.push_back(cells[n]);
        stack.push_back(cells[n]);
      }
    }
  }
  return out;
}

struct OriginState {
  int intermediates = 0;
  bool case2 = false;     // Case 2 met: its intermediate point made
  bool risk_done = false; // the risk coefficient computed and A* run again
  Vec2 p{};               // the Case 2 intermediate point (or the axis point of the collision)
};

// The path being made robust; origin[m]: the motion of the step 1 path (or of a re-plan) that
// motion m belongs to (intermediate points split a motion into motions of the same origin).
struct Work {
  std::vector<Pose> poses;
  std::vector<int> origin;
  std::vector<uint8_t> intermediate;
  int next_origin = 0;
  void replace_motion(std::size_t m, const std::vector<Pose>& inner, std::size_t marked) {
    const int o = origin[m];
    poses.insert(poses.begin() + static_cast<std::ptrdiff_t>(m + 1), inner.begin(), inner.end());
    origin.insert(origin.begin() + static_cast<std::ptrdiff_t>(m + 1), inner.size(), o);
    intermediate.insert(intermediate.begin() + static_cast<std::ptrdiff_t>(m + 1), inner.size(), 0);
    if (marked < inner.size()) intermediate[m + 1 + marked] = 1;
  }
  // The pose ending the last motion of origin o at or after m.
  [[nodiscard]] std::size_t end_of_origin(std::size_t m) const {
    std::size_t e = m;
    while (e + 1 < poses.size() && origin[e] == origin[m]) ++e;
    return e;
  }
};

class Step2 {
 public:
  Step2(const planners::ModelCache& cache, const PaperRobustOptions& o, Work& w, PaperRobustResult& r, double k)
      : model_(cache.model()), frame_(cache.frame()), o_(o), w_(w), r_(r), st_(r.stats), k_(k) {}

  void run(const Pose& goal) {
    const Covariance initial = initial_covariance(o_.noise);
    Covariance c = initial;
    std::size_t m = 0;
    while (m + 1 < w_.poses.size()) {
      if (o_.stop.reached()) return hit(PaperLimit::Time);
      if (st_.iterations >= o_.max_iterations) return hit(PaperLimit::Iterations);
      ++st_.iterations;
      const Pose a = w_.poses[m], b = w_.poses[m + 1];
      const MotionTrack t = motion_track(a, b, c, o_.noise, k_);
      const PaperTrackCheck ch = check_track_paper(model_, frame_, t.track, t.lo, t.hi);
      ++st_.tracks_checked;
      ++st_.cases[static_cast<int>(ch.result)];
      if (ch.result == PaperCase::Free) {
        c = t.c1, ++m;
        continue;
      }
      OriginState& os = origins_[w_.origin[m]];
      const bool drive = !is_rotation(a, b);
      std::optional<std::size_t> resume;
      bool treated = false;
      if (os.case2 && !os.risk_done) {
        // Case 2, after its intermediate point: "if the collision occurs again", the risk.
        os.risk_done = true;
        treated = risk_and_replan(m, t, ch, os.p, goal, resume);
      } else if (ch.result == PaperCase::Case2 && !os.case2) {
        os.case2 = true;
        // The collision closest to the origin of T1 or T2, treated as Case 1.
        const int side = closer_side(a, ch);
        std::optional<Vec2> p;
        if (drive) p = intermediate_point(m, t, ch, side, os);
        if (p) {
          os.p = *p;
          treated = true;
        } else {
          // No intermediate point possible: the risk at the axis point of the collision.
          os.risk_done = true;
          os.p = drive ? axis_point(a, b, frame_cell_centre(side > 0 ? ch.t1_first : ch.t2_first)) : Vec2{a.x, a.y};
          treated = risk_and_replan(m, t, ch, os.p, goal, resume);
        }
      } else if ((ch.result == PaperCase::Case1 || ch.result == PaperCase::Case3) && drive && !os.risk_done) {
        if (os.intermediates >= o_.max_intermediate_per_motion) {
          hit(PaperLimit::Intermediate);
        } else {
          const int side = ch.result == PaperCase::Case1 ? (ch.t1_hit ? 1 : -1) : inside_side(a, ch);
          treated = intermediate_point(m, t, ch, side, os).has_value();
        }
      }
      if (resume) {
        m = *resume;
        c = covariance_at(m);
        continue;
      }
      if (treated) continue;  // motion m changed: checked again
      // Left blocked: a rotation in Case 1 or 3, an obstacle across Q1 or Q2 only, a route the
      // risk-weighted A* kept, or a limit.
      ++st_.unresolved_tracks;
      c = t.c1, ++m;
    }
  }

 private:
  void hit(PaperLimit l) {
    switch (l) {
      case PaperLimit::Iterations: ++st_.limits.iterations; break;
      case PaperLimit::Expansions: ++st_.limits.expansions; break;
      case PaperLimit::Intermediate: ++st_.limits.intermediate; break;
      case PaperLimit::Replans: ++st_.limits.replans; break;
      case PaperLimit::Time: ++st_.limits.time; break;
      case PaperLimit::None: break;
    }
    if (r_.limit == PaperLimit::None) r_.limit = l;
  }

  [[nodiscard]] Vec2 frame_cell_centre(GridCell c) const { return {frame_.x_of(static_cast<double>(c.i) + 0.5), frame_.y_of(static_cast<double>(c.j) + 0.5)}; }

  // The local frame of the drive from a: along the heading, lateral (+ left).
  static double along_of(const Pose& a, Vec2 p) { return (p.x - a.x) * std::cos(a.theta) + (p.y - a.y) * std::sin(a.theta); }
  static double lateral_of(const Pose& a, Vec2 p) { return -(p.x - a.x) * std::sin(a.theta) + (p.y - a.y) * std::cos(a.theta); }
  static Vec2 axis_point(const Pose& a, const Pose& b, Vec2 p) {
    const double d = std::hypot(b.x - a.x, b.y - a.y);
    const double s = std::clamp(along_of(a, p), 0.0, d);
    return {a.x + s * std::cos(a.theta), a.y + s * std::sin(a.theta)};
  }

  // Case 2: "the closest collision point on T1 or T2 from their origin".
  int closer_side(const Pose& a, const PaperTrackCheck& ch) const {
    return along_of(a, frame_cell_centre(ch.t1_first)) <= along_of(a, frame_cell_centre(ch.t2_first)) ? 1 : -1;
  }
  // Case 3: the side of the axis the obstacle inside the track lies on.
  int inside_side(const Pose& a, const PaperTrackCheck& ch) const {
    double sum = 0;
    for (const auto& cell : ch.inside.front()) sum += lateral_of(a, frame_cell_centre(cell));
    return sum >= 0 ? 1 : -1;
  }

  // Case 1 (also for Case 2's first treatment and Case 3): slide on the obstacle toward the
  // track axis until it leaves the track; the same lateral motion applied to the axis point of
  // the collision gives P. The slide is the obstacle's depth inside the track measured from the
  // tangent of its side, plus half a cell so that the closed track no longer touches it.
  std::optional<Vec2> intermediate_point(std::size_t m, const MotionTrack& t, const PaperTrackCheck& ch, int side,
                                         OriginState& os) {
    const Pose a = w_.poses[m], b = w_.poses[m + 1];
    const double dist = std::hypot(b.x - a.x, b.y - a.y), res = frame_.resolution;
    if (dist < 5 * res) return std::nullopt;
    std::vector<GridCell> obstacle;
    double along = 0;
    const bool case3 = ch.result == PaperCase::Case3;
    if (!case3) {
      const GridCell first = side > 0 ? ch.t1_first : ch.t2_first;
      obstacle = component_of(ch.blocked, first);
      along = along_of(a, frame_cell_centre(first));
    } else {
      obstacle = ch.inside.front();
    }
    // The tangent of that side in the local frame: lateral as a function of along.
    const auto& q = t.track.quadrilateral;
    const Vec2 ta = side > 0 ? q[3] : q[0], tb = side > 0 ? q[2] : q[1];
    const double a0 = along_of(a, ta), l0 = lateral_of(a, ta), a1 = along_of(a, tb), l1 = lateral_of(a, tb);
    const auto tangent_lateral = [&](double s) { return std::abs(a1 - a0) < 1e-12 ? l0 : l0 + (s - a0) * (l1 - l0) / (a1 - a0); };
    double depth = 0, deepest = 1e300;
    for (const auto& cell : obstacle) {
      for (int corner = 0; corner < 4; ++corner) {
        const Vec2 p{frame_.x_of(static_cast<double>(cell.i) + (corner & 1)), frame_.y_of(static_cast<double>(cell.j) + (corner >> 1))};
        const double s = along_of(a, p), l = lateral_of(a, p);
        const double d = side * (tangent_lateral(s) - l);
        if (d > depth) depth = d;
        if (case3 && side * l < deepest) deepest = side * l, along = s;
      }
    }
    depth += 0.5 * res;
    along = std::clamp(along, 2 * res, dist - 2 * res);
    const Vec2 p{a.x + along * std::cos(a.theta) + side * depth * std::sin(a.theta),
                 a.y + along * std::sin(a.theta) - side * depth * std::cos(a.theta)};
    std::size_t at_p = 0;
    const std::vector<Pose> sub = planners::detour_through(a, p.x, p.y, b, &at_p);
    const std::size_t marked = at_p - 1;  // index in `inner` of the pose at P
    if (!planners::check_path_on_model(model_, frame_, sub)) {
      ++st_.intermediate_rejected;
      return std::nullopt;
    }
    w_.replace_motion(m, std::vector<Pose>(sub.begin() + 1, sub.end() - 1), marked);
    ++os.intermediates;
    ++st_.intermediate_points;
    return p;
  }

  // Case 2 still colliding: R = M*/M at P (M: the major axis of the ellipse centred on P; M*:
  // that of the ellipse of the same orientation and shape centred on P through T, the obstacle
  // point closest to the track axis), so R = (Mahalanobis distance of T from P) / k, at most 1.
  // The code N holding X_i gets g(N) = g(N) / R in A*, which runs again from the prefix.
  // True when the path was re-planned (*resume: where to check again from).
  bool risk_and_replan(std::size_t m, const MotionTrack& t, const PaperTrackCheck& ch, Vec2 p, const Pose& goal,
                       std::optional<std::size_t>& resume) {
    const Pose a = w_.poses[m], b = w_.poses[m + 1];
    // T: of the blocked cells, the point closest to the axis of the colliding track.
    const Vec2 u{b.x - a.x, b.y - a.y};
    const double len2 = u.x * u.x + u.y * u.y;
    const auto axis_distance = [&](Vec2 x) {
      const double s = len2 > 0 ? std::clamp(((x.x - a.x) * u.x + (x.y - a.y) * u.y) / len2, 0.0, 1.0) : 0.0;
      return std::hypot(x.x - (a.x + s * u.x), x.y - (a.y + s * u.y));
    };
    Vec2 tpoint = p;
    double best = 1e300;
    for (const auto& cell : ch.blocked) {
      const double x0 = frame_.x_of(static_cast<double>(cell.i)), y0 = frame_.y_of(static_cast<double>(cell.j));
      // The cell's point closest to the axis: of its corners and of the axis' projections.
      std::vector<Vec2> cand{{x0, y0}, {x0 + frame_.resolution, y0}, {x0, y0 + frame_.resolution},
                             {x0 + frame_.resolution, y0 + frame_.resolution}};
      for (Vec2 e : {Vec2{a.x, a.y}, Vec2{b.x, b.y}}) {
        cand.push_back({std::clamp(e.x, x0, x0 + frame_.resolution), std::clamp(e.y, y0, y0 + frame_.resolution)});
      }
      for (Vec2 x : cand) {
        const double d = axis_distance(x);
        if (d < best) best = d, tpoint = x;
      }
    }
    // The covariance at P: P lies on the path (an intermediate point) or on this motion's axis.
    Covariance cp = t.c1;
    for (std::size_t i = 0; i < w_.poses.size(); ++i) {
      if (std::hypot(w_.poses[i].x - p.x, w_.poses[i].y - p.y) < 1e-9) {
        cp = covariance_at(i);
        break;
      }
    }
    const Eigen::Matrix2d cxy = cp.topLeftCorner<2, 2>();
    const Eigen::Vector2d d(tpoint.x - p.x, tpoint.y - p.y);
    const double maha = cxy.determinant() > 0 ? std::sqrt(std::max(d.dot(cxy.inverse() * d), 0.0)) : 0.0;
    const double risk = std::clamp(maha / k_, 1e-3, 1.0);
    const std::size_t xi = w_.end_of_origin(m);
    const auto n = code_holding(w_.poses[xi]);
    if (!n) return false;
    const auto known = std::find_if(r_.risk_nodes.begin(), r_.risk_nodes.end(), [&](const PaperRiskNode& r) { return r.code == *n; });
    if (known == r_.risk_nodes.end()) {
      r_.risk_nodes.push_back({*n, risk, p});
    } else if (risk < known->risk) {
      known->risk = risk, known->at = p;
    }
    if (st_.replans >= o_.max_replans) {
      hit(PaperLimit::Replans);
      return false;
    }
    ++st_.replans;
    const auto route = astar(xi, *n, goal);
    if (!route) return false;  // counted (failed, limit or timeout)
    resume = route;
    ++st_.replans_applied;
    return true;
  }

  struct Seed {
    uint32_t code = 0;
    Vec2 p{};
    double theta = 0, g = 0;
    std::size_t pose = 0;  // motion poses[pose] -> poses[pose + 1]
    double along = 0;      // distance into that drive
  };

  [[nodiscard]] bool is_risk(uint32_t code) const {
    return std::any_of(r_.risk_nodes.begin(), r_.risk_nodes.end(), [&](const PaperRiskNode& r) { return r.code == code; });
  }
  [[nodiscard]] double risk_of(uint32_t code) const {
    for (const auto& r : r_.risk_nodes) {
      if (r.code == code) return r.risk;
    }
    return 1.0;
  }

  // A* over the CONFIG codes (section 7.1's graph: face-adjacent codes; cost the distance
  // between crossing points plus rotation_weight_m per radian turned), every risk code N
  // weighted g(N) = g(N) / R, with the codes of the path from the source to N in the open list
  // (their g: the path's own cost to them). The route found is drawn by the section 7 planner
  // restricted to its codes, and replaces the path after the seed it starts from. Returns the
  // index to check again from; nothing when the best route still goes through N (the risk is
  // accepted), or on no route, a failed drawing, the expansion limit or the time limit.
  std::optional<std::size_t> astar(std::size_t xi, uint32_t n_code, const Pose& goal) {
    const auto goal_code = code_holding(goal);
    if (!goal_code || *goal_code == n_code) {
      ++st_.replans_kept_route;
      return std::nullopt;
    }
    // The open list's seeds: the codes met along the path from the start to X_i, up to N.
    std::vector<Seed> seeds;
    std::unordered_map<uint32_t, std::size_t> seeded;
    double g = 0, heading = w_.poses[0].theta;
    bool reached_n = false;
    const double h = 0.5 * frame_.resolution;
    for (std::size_t m = 0; m < xi && !reached_n; ++m) {
      const Pose a = w_.poses[m], b = w_.poses[m + 1];
      const double dist = std::hypot(b.x - a.x, b.y - a.y);
      const int steps = is_rotation(a, b) ? 0 : static_cast<int>(std::ceil(dist / h));
      for (int s = 0; s <= std::max(steps - 1, 0) && !reached_n; ++s) {
        const double along = steps == 0 ? 0.0 : dist * s / steps;
        const Pose q{a.x + along * std::cos(a.theta), a.y + along * std::sin(a.theta), a.theta};
        const auto code = code_holding(q);
        if (code && !seeded.contains(*code)) {
          const double cost = seeds.empty() ? 0.0 : path_to(seeds.back(), m, along) + o_.rotation_weight_m * std::abs(wrap_angle(q.theta - heading));
          g = (seeds.empty() ? 0.0 : seeds.back().g + cost) / risk_of(*code);
          seeded[*code] = seeds.size();
          seeds.push_back({*code, {q.x, q.y}, q.theta, g, m, along});
          heading = q.theta;
          reached_n = *code == n_code;
        }
      }
    }
    if (!reached_n) {
      // X_i itself (the end of the prefix).
      const Pose q = w_.poses[xi];
      const auto code = code_holding(q);
      if (code && !seeded.contains(*code)) {
        const double cost = seeds.empty() ? 0.0 : path_to(seeds.back(), xi - 1, std::hypot(q.x - w_.poses[xi - 1].x, q.y - w_.poses[xi - 1].y));
        seeded[*code] = seeds.size();
        seeds.push_back({*code, {q.x, q.y}, q.theta, (seeds.empty() ? 0.0 : seeds.back().g + cost) / risk_of(*code), xi, 0.0});
      }
    }
    (void)g;
    if (seeds.empty()) {
      ++st_.replans_no_route;
      return std::nullopt;
    }
    struct Node {
      double g = 1e300;
      Vec2 p{};
      double theta = 0;
      int64_t parent = -1;  // code, or -1 - seed index
      bool closed = false;
    };
    std::unordered_map<uint32_t, Node> nodes;
    using Entry = std::pair<double, uint32_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
    const auto hcost = [&](Vec2 p) { return std::hypot(goal.x - p.x, goal.y - p.y); };
    for (std::size_t i = 0; i < seeds.size(); ++i) {
      Node& nd = nodes[seeds[i].code];
      if (seeds[i].g < nd.g) {
        nd.g = seeds[i].g, nd.p = seeds[i].p, nd.theta = seeds[i].theta, nd.parent = -1 - static_cast<int64_t>(i);
        open.push({nd.g + hcost(nd.p), seeds[i].code});
      }
    }
    std::size_t expanded = 0;
    bool found = false;
    while (!open.empty()) {
      const auto [f, code] = open.top();
      open.pop();
      Node& nd = nodes[code];
      if (nd.closed) continue;
      if (code == *goal_code) {
        found = true;
        break;
      }
      nd.closed = true;
      if (expanded >= o_.max_expansions) {
        hit(PaperLimit::Expansions);
        st_.expansions += expanded;
        return std::nullopt;
      }
      if ((++expanded & 255) == 0 && o_.stop.reached()) {
        hit(PaperLimit::Time);
        st_.expansions += expanded;
        return std::nullopt;
      }
      const mvn::Code& cc = model_.codes[code];
      const Vec2 p = nd.p;
      const double g0 = nd.g, th0 = nd.theta;
      for (const auto& nb : model_.tree.neighbours(cc)) {
        Node& nn = nodes[nb.value];
        if (nn.closed) continue;
        const mvn::Code& nc = model_.codes[nb.value];
        // Crossing point: the middle of the contact (an x or y face), or of the xy overlap.
        const double ox0 = std::max(cc.min(0), nc.min(0)), ox1 = std::min(cc.max(0), nc.max(0)) + 1.0;
        const double oy0 = std::max(cc.min(1), nc.min(1)), oy1 = std::min(cc.max(1), nc.max(1)) + 1.0;
        Vec2 q{frame_.x_of(0.5 * (ox0 + ox1)), frame_.y_of(0.5 * (oy0 + oy1))};
        const int dim = mvn::face_dim(nb.face);
        if (dim == 0) q.x = frame_.x_of(mvn::face_high(nb.face) ? cc.max(0) + 1.0 : static_cast<double>(cc.min(0)));
        if (dim == 1) q.y = frame_.y_of(mvn::face_high(nb.face) ? cc.max(1) + 1.0 : static_cast<double>(cc.min(1)));
        // The heading: kept when the neighbour's sectors hold it, else the nearest they hold.
        double th = th0, turn = 0;
        const int s0 = static_cast<int>(nc.min(2)), s1 = static_cast<int>(nc.max(2));
        if (s1 - s0 + 1 < frame_.sectors) {
          const double lo = frame_.sector_lo(s0), hi = frame_.sector_hi(s1);
          const double off = wrap_angle(th0 - lo);  // in (-pi, pi]
          const double width = hi - lo;
          const double pos = off < 0 ? off + 2 * std::numbers::pi : off;
          if (pos > width) {
            const double to_lo = 2 * std::numbers::pi - pos, to_hi = pos - width;
            if (to_lo <= to_hi) th = lo, turn = to_lo;
            else th = hi, turn = to_hi;
          }
        }
        const double g1 = (g0 + std::hypot(q.x - p.x, q.y - p.y) + o_.rotation_weight_m * turn) / risk_of(nb.value);
        if (g1 < nn.g) {
          nn.g = g1, nn.p = q, nn.theta = wrap_angle(th), nn.parent = code;
          open.push({g1 + hcost(q), nb.value});
        }
      }
    }
    st_.expansions += expanded;
    if (!found) {
      ++st_.replans_no_route;
      return std::nullopt;
    }
    // The route, from the goal back to its seed.
    std::vector<uint32_t> route;
    int64_t at = *goal_code;
    while (at >= 0) {
      route.push_back(static_cast<uint32_t>(at));
      at = nodes[static_cast<uint32_t>(at)].parent;
    }
    const Seed seed = seeds[static_cast<std::size_t>(-1 - at)];
    if (std::find(route.begin(), route.end(), n_code) != route.end()) {
      ++st_.replans_kept_route;  // the way through N is still the cheapest: the risk is accepted
      return std::nullopt;
    }
    // Drawing: the section 7 planner (window search: drives along the heading, rotations in
    // place), first on the route's codes grown by two layers of face neighbours, else on the
    // whole model without the risk codes the route avoids. Either way the path avoids N.
    const Pose from{seed.p.x, seed.p.y, seed.theta};
    std::vector<uint8_t> in_route(model_.codes.size(), 0);
    for (uint32_t c : route) in_route[c] = 1;
    std::vector<uint8_t> corridor = in_route;
    std::vector<uint32_t> layer(route.begin(), route.end());
    for (int grow = 0; grow < 2; ++grow) {
      std::vector<uint32_t> next;
      for (uint32_t c : layer) {
        for (const auto& nb : model_.tree.neighbours(model_.codes[c])) {
          if (!corridor[nb.value] && !is_risk(nb.value)) corridor[nb.value] = 1, next.push_back(nb.value);
        }
      }
      layer = std::move(next);
    }
    std::vector<uint8_t> whole(model_.codes.size(), 1);
    for (const auto& r : r_.risk_nodes) {
      if (!in_route[r.code]) whole[r.code] = 0;
    }
    planners::PlanResult drawn;
    for (int attempt = 0; attempt < 2 && !drawn.solved(); ++attempt) {
      const auto& keep_code = attempt == 0 ? corridor : whole;
      cspace::Model sub;
      sub.space = model_.space;
      for (std::size_t c = 0; c < model_.codes.size(); ++c) {
        if (keep_code[c]) sub.codes.push_back(model_.codes[c]);
      }
      sub.tree = mvn::MvnTree(sub.space);
      sub.tree.insert_all(sub.codes);
      try {
        const planners::ModelCache cache(sub, frame_);
        planners::MvnOptions mo = o_.mvn;
        if (o_.stop.limited()) mo.limits.stop = o_.stop;
        drawn = planners::plan_mvn(cache, from, goal, mo);
      } catch (const std::invalid_argument&) {
        drawn.status = planners::PlanStatus::NoPath;
      }
      if (drawn.status == planners::PlanStatus::Timeout) {
        hit(PaperLimit::Time);
        return std::nullopt;
      }
      if (drawn.solved()) ++(attempt == 0 ? st_.replans_drawn_corridor : st_.replans_drawn_whole);
    }
    if (!drawn.solved()) {  // the route cannot be drawn: the path keeps its own
      ++st_.replans_draw_failed;
      return std::nullopt;
    }
    // The prefix up to the seed (a drive split there), then the drawn route.
    std::size_t keep = seed.pose;
    std::vector<Pose> poses(w_.poses.begin(), w_.poses.begin() + static_cast<std::ptrdiff_t>(keep + 1));
    std::vector<int> origin(w_.origin.begin(), w_.origin.begin() + static_cast<std::ptrdiff_t>(keep + 1));
    std::vector<uint8_t> inter(w_.intermediate.begin(), w_.intermediate.begin() + static_cast<std::ptrdiff_t>(keep + 1));
    if (seed.along > 1e-9) {
      poses.push_back(from);
      origin.push_back(w_.next_origin++);
      inter.push_back(0);
      ++keep;
    }
    origin.back() = w_.next_origin++;
    for (std::size_t i = 1; i < drawn.poses.size(); ++i) {
      poses.push_back(drawn.poses[i]);
      origin.push_back(w_.next_origin++);
      inter.push_back(0);
    }
    w_.poses = std::move(poses);
    w_.origin = std::move(origin);
    w_.intermediate = std::move(inter);
    return keep;
  }

  // The path's cost from a seed to the point `along` into motion m (drives and turns).
  [[nodiscard]] double path_to(const Seed& s, std::size_t m, double along) const {
    double cost = 0;
    double th = w_.poses[s.pose].theta;
    Vec2 at = s.p;
    for (std::size_t i = s.pose; i <= m; ++i) {
      const Pose a = w_.poses[i];
      const Vec2 end = i < m ? Vec2{w_.poses[i + 1].x, w_.poses[i + 1].y}
                             : Vec2{a.x + along * std::cos(a.theta), a.y + along * std::sin(a.theta)};
      cost += std::hypot(end.x - at.x, end.y - at.y) + o_.rotation_weight_m * std::abs(wrap_angle(a.theta - th));
      th = a.theta;
      at = end;
    }
    return cost;
  }

  [[nodiscard]] Covariance covariance_at(std::size_t m) const {
    Covariance c = initial_covariance(o_.noise);
    for (std::size_t i = 0; i < m; ++i) c = propagate(w_.poses[i], w_.poses[i + 1], c, o_.noise);
    return c;
  }

  [[nodiscard]] std::optional<uint32_t> code_holding(const Pose& p) const {
    const int64_t i = frame_.cell_x(p.x), j = frame_.cell_y(p.y);
    if (i < 0 || j < 0 || i >= frame_.side() || j >= frame_.side()) return std::nullopt;
    const mvn::Code q = mvn::Code::cell(model_.space, {static_cast<uint32_t>(i), static_cast<uint32_t>(j),
                                                       static_cast<uint32_t>(frame_.sector_of(p.theta))});
    const auto e = model_.tree.first_intersecting(q);
    if (!e) return std::nullopt;
    return e->value;
  }

  const cspace::Model& model_;
  const cspace::GridFrame& frame_;
  const PaperRobustOptions& o_;
  Work& w_;
  PaperRobustResult& r_;
  PaperRobustStats& st_;
  double k_;
  std::map<int, OriginState> origins_;
};

}  // namespace

const char* to_string(PaperLimit l) {
  switch (l) {
    case PaperLimit::None: return "none";
    case PaperLimit::Iterations: return "iterations";
    case PaperLimit::Expansions: return "expansions";
    case PaperLimit::Intermediate: return "intermediate points";
    case PaperLimit::Replans: return "re-plans";
    case PaperLimit::Time: return "time";
  }
  return "?";
}

const char* to_string(PaperStatus s) {
  switch (s) {
    case PaperStatus::Robust: return "robust";
    case PaperStatus::NotRobust: return "not_robust";
    case PaperStatus::Incomplete: return "incomplete";
    case PaperStatus::Timeout: return "timeout";
    case PaperStatus::NoPath: return "no_path";
    case PaperStatus::StartInvalid: return "invalid_start";
    case PaperStatus::GoalInvalid: return "invalid_goal";
  }
  return "?";
}

planners::PlanStatus as_plan_status(PaperStatus s, bool has_path) {
  switch (s) {
    case PaperStatus::Robust:
    case PaperStatus::NotRobust:
    case PaperStatus::Incomplete: return has_path ? planners::PlanStatus::Solved : planners::PlanStatus::Incomplete;
    case PaperStatus::Timeout: return planners::PlanStatus::Timeout;
    // Step 1 (mvn, on the conservative model) found nothing: that proves nothing.
    case PaperStatus::NoPath: return planners::PlanStatus::Incomplete;
    case PaperStatus::StartInvalid: return planners::PlanStatus::InvalidStart;
    case PaperStatus::GoalInvalid: return planners::PlanStatus::InvalidGoal;
  }
  return planners::PlanStatus::NoPath;
}

std::vector<PaperTrack> paper_tracks(const cspace::Model& model, const cspace::GridFrame& frame,
                                     const std::vector<Pose>& poses, const Noise& noise, double k) {
  std::vector<PaperTrack> out;
  Covariance c = initial_covariance(noise);
  for (std::size_t m = 0; m + 1 < poses.size(); ++m) {
    const MotionTrack t = motion_track(poses[m], poses[m + 1], c, noise, k);
    const auto ch = check_track_paper(model, frame, t.track, t.lo, t.hi);
    out.push_back({m, t.e0, t.e1, t.track, t.lo, t.hi, ch.result});
    c = t.c1;
  }
  return out;
}

PaperRobustResult plan_robust_paper(const planners::ModelCache& cache, const Pose& start, const Pose& goal,
                                    const PaperRobustOptions& options) {
  if (!(options.probability > 0 && options.probability < 1)) {
    throw std::invalid_argument("plan_robust_paper: the probability must be in (0, 1)");
  }
  const auto t0 = std::chrono::steady_clock::now();
  PaperRobustResult out;
  out.requested_probability = options.probability;
  out.certified = false;
  auto& st = out.stats;
  st.k = std::sqrt(chi_square_quantile(options.probability, 2));
  planners::MvnOptions mvn = options.mvn;
  if (options.stop.limited() && !mvn.limits.stop.limited()) mvn.limits.stop = options.stop;
  out.plain = planners::plan_mvn(cache, start, goal, mvn);
  st.plain_ms = ms_since(t0);
  out.message = out.plain.message;
  if (!out.plain.solved()) {
    switch (out.plain.status) {
      case planners::PlanStatus::InvalidStart: out.status = PaperStatus::StartInvalid; break;
      case planners::PlanStatus::InvalidGoal: out.status = PaperStatus::GoalInvalid; break;
      case planners::PlanStatus::Timeout:
        out.status = PaperStatus::Timeout;
        out.limit = PaperLimit::Time;
        ++st.limits.time;
        break;
      default: out.status = PaperStatus::NoPath; break;
    }
    st.time_ms = ms_since(t0);
    return out;
  }
  Work w;
  w.poses = planners::without_repeats(out.plain.poses);
  for (std::size_t k = 0; k < w.poses.size(); ++k) {
    w.origin.push_back(w.next_origin++);
    w.intermediate.push_back(0);
  }
  st.plain_poses = w.poses.size();
  st.plain_length_m = path_length(w.poses);
  const auto t1 = std::chrono::steady_clock::now();
  Step2 step2(cache, options, w, out, st.k);
  step2.run(goal);
  st.step2_ms = ms_since(t1);
  // Every motion added was checked on the model when it was made; the whole path once more,
  // and that it joins the query's start and goal.
  auto check = planners::check_path_on_model(cache.model(), cache.frame(), w.poses);
  if (check && (w.poses.empty() || !(w.poses.front() == start) || !(w.poses.back() == goal))) {
    check.valid = false;
    check.reason = "it does not join the start and the goal";
  }
  if (!check) {
    out.status = PaperStatus::Incomplete;
    out.message = "robust path failed the model check: " + check.reason;
    st.time_ms = ms_since(t0);
    return out;
  }
  out.poses = w.poses;
  out.relocalize = {0};
  if (out.poses.size() > 1) out.relocalize.push_back(static_cast<int>(out.poses.size()) - 1);
  out.k.assign(out.poses.size(), st.k);
  for (std::size_t i = 0; i < w.poses.size(); ++i) {
    if (w.intermediate[i]) out.intermediate_points.push_back({w.poses[i].x, w.poses[i].y});
  }
  st.length_m = path_length(out.poses);
  out.tracks = paper_tracks(cache.model(), cache.frame(), out.poses, options.noise, st.k);
  for (const auto& t : out.tracks) st.final_blocked_tracks += t.result != PaperCase::Free;
  std::string limits;
  const auto add = [&](int count, const std::string& what) {
    if (count > 0) limits += (limits.empty() ? "" : "; ") + what + " (" + std::to_string(count) + "x)";
  };
  add(st.limits.iterations, "step 2 ended by max_iterations = " + std::to_string(options.max_iterations));
  add(st.limits.expansions, "a re-plan ended by max_expansions = " + std::to_string(options.max_expansions));
  add(st.limits.intermediate,
      "a track left blocked by max_intermediate_per_motion = " + std::to_string(options.max_intermediate_per_motion));
  add(st.limits.replans, "a Case 2 track left blocked by max_replans = " + std::to_string(options.max_replans));
  add(st.limits.time, "the time limit ended it");
  if (st.limits.time > 0) {
    out.status = PaperStatus::Timeout;
  } else if (!limits.empty()) {
    out.status = PaperStatus::Incomplete;
  } else {
    out.status = st.final_blocked_tracks == 0 ? PaperStatus::Robust : PaperStatus::NotRobust;
  }
  out.message = std::string(to_string(out.status)) + ": " + std::to_string(st.final_blocked_tracks) + " of " +
                std::to_string(out.tracks.size()) + " tracks blocked on the model (k = " +
                std::to_string(st.k) + " per pose, p = " + std::to_string(options.probability) +
                " per pose, not certified)" + (limits.empty() ? "" : "; limits: " + limits);
  st.time_ms = ms_since(t0);
  return out;
}

}  // namespace mvnplan::robust
