#include "engine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "mvnplan/core/angle.hpp"

namespace mvnplan::planners::detail {
namespace {

constexpr double kPi = std::numbers::pi;

Arc turned(const Arc& a) { return {a.lo + kPi, a.width}; }

}  // namespace

Engine::Engine(const CacheData& cache, const Pose& start, const Pose& goal, const CheckOptions& check)
    : cache_(cache), idx_(cache.index()), start_(start), goal_(goal), check_(check) {
  ps_ = {idx_.u_of(start.x), idx_.v_of(start.y)};
  pg_ = {idx_.u_of(goal.x), idx_.v_of(goal.y)};
}

template <class F>
void Engine::for_each_voxel_holding(const Pose& pose, F&& f) const {
  // The voxels whose closed cell holds (x, y) and whose closed sector holds theta, within the
  // check's tolerances: up to 2 x 2 cells and 2 sectors.
  const double u = idx_.u_of(pose.x), v = idx_.v_of(pose.y);
  const double e = check_.cell_tolerance;
  const double sg = idx_.sigma(wrap_angle(pose.theta));
  const double es = check_.sector_tolerance;
  const auto base = static_cast<int64_t>(std::floor(sg));
  for (auto i = static_cast<int64_t>(std::ceil(u - 1 - e)); i <= static_cast<int64_t>(std::floor(u + e)); ++i) {
    for (auto j = static_cast<int64_t>(std::ceil(v - 1 - e)); j <= static_cast<int64_t>(std::floor(v + e)); ++j) {
      for (int64_t k = base - 1; k <= base + 1; ++k) {
        const auto kd = static_cast<double>(k);
        if (kd - es <= sg && sg <= kd + 1 + es) f(i, j, idx_.wrap_sector(k));
      }
    }
  }
}

namespace {

std::vector<uint32_t> sorted_unique(std::vector<uint32_t> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

}  // namespace

std::vector<uint32_t> Engine::components_holding(const Pose& pose) const {
  std::vector<uint32_t> out;
  for_each_voxel_holding(pose, [&](int64_t i, int64_t j, auto sector) {
    const uint32_t c = cache_.component(i, j, sector);
    if (c != CacheData::kNoComponent) out.push_back(c);
  });
  return sorted_unique(std::move(out));
}

std::vector<uint32_t> Engine::codes_holding(const Pose& pose) const {
  std::vector<uint32_t> out;
  for_each_voxel_holding(pose, [&](int64_t i, int64_t j, auto sector) { idx_.codes_at(i, j, sector, out); });
  return sorted_unique(std::move(out));
}

Region Engine::start_window(uint32_t code) const {
  const Rect& r = info(code).rect;
  return {{std::clamp(ps_.x, r.x0, r.x1), std::clamp(ps_.y, r.y0, r.y1)}};
}

void Engine::set_goal_codes(const std::vector<uint32_t>& codes) {
  goal_codes_ = codes;
  std::sort(goal_codes_.begin(), goal_codes_.end());
}

bool Engine::is_goal_code(uint32_t code) const {
  return std::binary_search(goal_codes_.begin(), goal_codes_.end(), code);
}

Region Engine::reach_of(uint32_t code, const Region& window) const {
  const CodeInfo& ci = info(code);
  return reach(window, ci.rect, ci.arc, ci.count, idx_.sectors());
}

bool Engine::meets_goal(uint32_t code, const Region& image) const {
  if (!is_goal_code(code)) return false;
  return contains(image, pg_, 1e-9);
}

void Engine::children(uint32_t code, const Region& image, std::vector<Candidate>& out) const {
  out.clear();
  const Region& r = image;
  if (r.empty()) return;
  const Rect a = info(code).rect;
  for (const Adjacent& adj : adjacent(code)) {
    const Rect b = info(adj.code).rect;
    Candidate c;
    c.code = adj.code;
    if (mvn::face_dim(adj.face) == 2) {
      const Rect common{std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1), std::min(a.y1, b.y1)};
      if (common.x0 >= common.x1 || common.y0 >= common.y1) continue;
      c.window = clip(r, common);
      c.entry = Entry::Theta;
    } else {
      const bool vertical = mvn::face_dim(adj.face) == 0;  // the face is a line x = const
      const bool high = mvn::face_high(adj.face);
      const double line = vertical ? (high ? a.x1 : a.x0) : (high ? a.y1 : a.y0);
      const double lo = vertical ? std::max(a.y0, b.y0) : std::max(a.x0, b.x0);
      const double hi = vertical ? std::min(a.y1, b.y1) : std::min(a.x1, b.x1);
      double wlo = std::numeric_limits<double>::infinity(), whi = -wlo;
      for (V2 p : r) {
        const double across = vertical ? p.x : p.y, along = vertical ? p.y : p.x;
        if (std::abs(across - line) <= 1e-9) wlo = std::min(wlo, along), whi = std::max(whi, along);
      }
      wlo = std::max(wlo, lo);
      whi = std::min(whi, hi);
      if (!(wlo <= whi)) continue;
      c.window = vertical ? hull({{line, wlo}, {line, whi}}) : hull({{wlo, line}, {whi, line}});
      c.entry = vertical ? (high ? Entry::East : Entry::West) : (high ? Entry::North : Entry::South);
    }
    if (!c.window.empty()) out.push_back(std::move(c));
  }
}

std::optional<std::vector<Pose>> Engine::draw_segment(const std::vector<const Node*>& chain, const Pose& from,
                                                      const Pose& to, Drawing drawing, std::string& why) const {
  const V2 ps{idx_.u_of(from.x), idx_.v_of(from.y)}, pg{idx_.u_of(to.x), idx_.v_of(to.y)};
  const size_t k = chain.size() - 1;
  std::vector<uint32_t> code(k + 1);
  for (size_t j = 0; j <= k; ++j) code[j] = chain[j]->code;
  // Backward: W[j] = the points of window j from which the rest of the chain can be driven.
  std::vector<Region> w(k + 2);
  w[k + 1] = {pg};
  for (size_t j = k + 1; j-- > 0;) {
    const CodeInfo& ci = info(code[j]);
    const Region back = reach(w[j + 1], ci.rect, turned(ci.arc), ci.count, idx_.sectors());
    w[j] = intersect(chain[j]->window, back);
    if (w[j].empty()) {
      why = "the feasible part of window " + std::to_string(j) + " of " + std::to_string(k + 1) + " is empty";
      return std::nullopt;
    }
  }
  // Forward: actions in cell units.
  struct Act {
    bool drive = false;
    double delta = 0;
    V2 to;
    bool to_goal = false;
    double heading = 0;  // of a drive: the heading it was planned with
  };
  std::vector<Act> acts;
  V2 q = ps;
  double th = wrap_angle(from.theta);
  auto arc_at = [&](size_t j) -> std::optional<Arc> {  // headings free where window j is
    if (j == 0) return info(code[0]).arc;
    return join_arcs(info(code[j - 1]).arc, info(code[j]).arc);
  };
  bool failed = false;
  auto fail = [&](std::string m) {
    if (!failed) why = std::move(m);
    failed = true;
  };
  auto rotate = [&](const Arc& u, double target) {
    const auto sw = sweep_within(u, th, target);
    if (!sw) {
      fail("a rotation leaves the free headings: from " + std::to_string(th) + " to " + std::to_string(target) +
           " inside [" + std::to_string(u.lo) + ", " + std::to_string(u.hi()) + "]");
      return false;
    }
    if (std::abs(*sw) > 0) acts.push_back({false, *sw, {}, false});
    th = wrap_angle(th + *sw);
    return true;
  };
  // Moves from q (in window j) to q2 (in window j + 1 or later) inside code[j]...
  // `want`: the heading q2 was found along (q2 = q + t dir(want)), exact where the direction of
  // the rounded displacement is not (a short drive); NaN: the direction of q2 - q.
  auto move_to = [&](size_t j, V2 q2, bool to_goal, double want = std::numeric_limits<double>::quiet_NaN()) {
    const auto u = arc_at(j);
    if (!u) return fail("windows " + std::to_string(j) + " joins codes with no common heading");
    const Arc& arc = info(code[j]).arc;
    if (norm(q2 - q) > (to_goal ? 1e-12 : 1e-7)) {
      double phi = std::isnan(want) ? std::atan2(q2.y - q.y, q2.x - q.x) : want;
      // The current heading where the direction differs from it by rounding only (no turn of
      // rounding size; a drive straight on stays straight on).
      if (std::abs(wrap_angle(phi - th)) <= 1e-12) phi = th;
      // Regions are exact up to kEps (1e-10 cells): over a short drive that can turn the
      // direction by more than the arcs' tolerance. Such a direction is taken onto the nearest
      // end of the code's arc; the drive then leaves its line by at most about kEps.
      if (!in_arc(arc, phi, 1e-12)) {
        const double a = std::abs(wrap_angle(phi - arc.lo)), b = std::abs(wrap_angle(phi - arc.hi()));
        if (std::min(a, b) * norm(q2 - q) <= 1e-9) {
          phi = wrap_angle(a <= b ? arc.lo : arc.hi());
        } else if (std::min(a, b) <= 1e-6 && !to_goal) {
          // A direction off the arc by rounding in a thin window: along the arc's end instead,
          // as far (the model check below has the last word).
          phi = wrap_angle(a <= b ? arc.lo : arc.hi());
          q2 = q + norm(q2 - q) * dir(phi);
        }
      }
      if (!rotate(*u, phi)) return;
      acts.push_back({true, 0, q2, to_goal, phi});
      th = phi;
    } else if (!in_arc(arc, th, 1e-9)) {
      const double d = std::min(arc.width / 4, 1e-6);
      const auto s1 = sweep_within(*u, th, arc.lo + d), s2 = sweep_within(*u, th, arc.hi() - d);
      if (!s1 && !s2) return fail("no rotation into code " + std::to_string(code[j]));
      const bool first = s1 && (!s2 || std::abs(*s1) <= std::abs(*s2));
      rotate(*u, first ? arc.lo + d : arc.hi() - d);
    }
    q = q2;
  };
  auto waypoint_step = [&](size_t j) {
    const CodeInfo& ci = info(code[j]);
    if (j + 1 == k + 1) {
      move_to(j, pg, true);
      return;
    }
    const Region s = intersect(w[j + 1], reach({q}, ci.rect, ci.arc, ci.count, idx_.sectors()));
    if (s.empty()) return fail("window " + std::to_string(j + 1) + " is out of reach");
    move_to(j, nearest(s, chain[j + 1]->crossing), false);
  };
  auto straight_step = [&](size_t j) -> size_t {
    Arcs phi = intersect_arcs({info(code[j]).arc}, {directions_to(w[j + 1], q)});
    if (phi.empty()) {
      waypoint_step(j);
      return j + 1;
    }
    size_t m = j + 1;
    for (size_t mm = j + 2; mm <= k + 1; ++mm) {
      auto next = intersect_arcs(intersect_arcs(phi, {info(code[mm - 1]).arc}), {directions_to(w[mm], q)});
      if (next.empty()) break;
      phi = std::move(next);
      m = mm;
    }
    const auto u = arc_at(j);
    if (!u) {
      fail("windows " + std::to_string(j) + " joins codes with no common heading");
      return k + 1;
    }
    std::optional<double> best;
    double best_sweep = 1e300;
    for (const Arc& a : phi) {
      if (in_arc(a, th, 1e-12)) {
        best = th;
        break;
      }
      const double d = std::min(a.width / 2, 1e-6);  // inside the arc, the middle of a narrow one
      for (double cand : {a.lo + d, a.hi() - d}) {
        const auto sw = sweep_within(*u, th, cand);
        if (sw && std::abs(*sw) < best_sweep) best_sweep = std::abs(*sw), best = cand;
      }
    }
    if (!best) {
      waypoint_step(j);
      return j + 1;
    }
    if (m == k + 1) {
      if (norm(pg - q) <= 1e-12) {  // at the goal already: turn code by code
        waypoint_step(j);
        return j + 1;
      }
      move_to(j, pg, true);
      return m;
    }
    const V2 d = dir(*best);
    const auto hit = ray_hit(w[m], q, d);
    if (!hit) {
      waypoint_step(j);
      return j + 1;
    }
    const double t = 0.5 * (hit->first + hit->second);
    if (t <= 1e-7) {
      // Already in window m: only turn (the heading must suit every code passed).
      if (!rotate(*u, *best)) return k + 1;
      return m;
    }
    move_to(j, q + t * d, false, *best);
    return m;
  };
  for (size_t j = 0; j <= k && !failed;) {
    if (drawing == Drawing::Straight) {
      j = straight_step(j);
    } else {
      waypoint_step(j);
      ++j;
    }
  }
  if (!failed) rotate(info(code[k]).arc, wrap_angle(to.theta));
  if (failed) return std::nullopt;

  // Actions -> CONTRACT poses in world units; consecutive rotations merged, split below pi.
  std::vector<Pose> poses{from};
  double heading = from.theta;
  double pending = 0;
  auto flush = [&](double end_heading, bool exact_end) {
    const double total = pending + wrap_angle(end_heading - (heading + pending));
    pending = 0;
    if (std::abs(total) <= 1e-15 && !exact_end) return;
    const int pieces = std::max(1, static_cast<int>(std::ceil(std::abs(total) / (kPi - 0.05))));
    const Pose at = poses.back();
    for (int p = 1; p <= pieces; ++p) {
      const double h = p == pieces ? (exact_end ? end_heading : wrap_angle(end_heading)) : wrap_angle(heading + total * p / pieces);
      if (std::abs(total) <= 1e-15 && poses.size() > 1 && poses[poses.size() - 2].theta == at.theta) {
        poses.back().theta = h;  // the last motion is a drive: its heading moves by rounding only
      } else {
        poses.push_back({at.x, at.y, h});
      }
    }
    heading = end_heading;
  };
  for (const Act& a : acts) {
    if (!a.drive) {
      pending += a.delta;
      continue;
    }
    const double x = a.to_goal ? to.x : idx_.x_of(a.to.x);
    const double y = a.to_goal ? to.y : idx_.y_of(a.to.y);
    const Pose& at = poses.back();
    const double length = std::hypot(x - at.x, y - at.y);
    if (length <= 1e-12) continue;
    // The planned heading: the world displacement's direction differs from it by rounding (or
    // the kEps of the regions) over the length, which for a short drive can exceed the free
    // arc's margin, while the sideways offset it leaves stays at that size.
    const double phi = wrap_angle(a.heading);
    flush(phi, false);
    poses.push_back({x, y, phi});
    heading = phi;
  }
  if (std::abs(pending + wrap_angle(to.theta - (heading + pending))) > 1e-15 || poses.back().theta != to.theta) {
    flush(to.theta, true);
  }
  if (poses.size() >= 2 && poses.back() == poses[poses.size() - 2]) poses.pop_back();
  if (poses.size() == 1 && !(poses.front() == to)) poses.push_back(to);
  return poses;
}

std::optional<std::vector<Pose>> Engine::draw(const std::vector<const Node*>& chain, Drawing drawing,
                                              std::string& why) const {
  // Split at the jumps (straight drives between turn points, docs/planners.md): each piece is a
  // window chain drawn from its first pose to the centre of its last code (a full-rotation
  // code), where the robot turns toward the jump and drives.
  std::vector<Pose> out;
  Pose from = start_;
  size_t first = 0;
  for (size_t j = 1; j <= chain.size(); ++j) {
    const bool jump = j < chain.size() && (chain[j]->entry == Entry::Jump || chain[j]->entry == Entry::JumpGoal);
    if (j < chain.size() && !jump) continue;
    const std::vector<const Node*> piece(chain.begin() + static_cast<std::ptrdiff_t>(first),
                                         chain.begin() + static_cast<std::ptrdiff_t>(j));
    Pose to = goal_;
    if (jump) {
      const Rect& r = info(chain[j - 1]->code).rect;
      to = {idx_.x_of(0.5 * (r.x0 + r.x1)), idx_.y_of(0.5 * (r.y0 + r.y1)), chain[j]->jump_heading};
    }
    auto poses = draw_segment(piece, from, to, drawing, why);
    if (!poses) return std::nullopt;
    out.insert(out.end(), poses->begin() + (out.empty() ? 0 : 1), poses->end());
    if (!jump) break;
    const Node& n = *chain[j];
    from = {n.world.x, n.world.y, n.jump_heading};
    out.push_back(from);
    if (n.entry == Entry::JumpGoal) {
      // The last rotation, checked when the jump was made (strict).
      const double delta = n.goal_turn;
      const int pieces = std::max(1, static_cast<int>(std::ceil(std::abs(delta) / (kPi - 0.05))));
      if (delta != 0.0) {
        for (int k = 1; k < pieces; ++k) out.push_back({goal_.x, goal_.y, wrap_angle(from.theta + delta * k / pieces)});
        out.push_back(goal_);
      }
      out.back() = goal_;
      return out;
    }
    first = j;
  }
  return out;
}

}  // namespace mvnplan::planners::detail
