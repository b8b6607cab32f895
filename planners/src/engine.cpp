#include "engine.hpp"

#include <algorithm>
#include <numbers>

namespace mvnplan::planners::detail {
namespace {

constexpr double kPi = std::numbers::pi;
double wrap(double a) { return cspace::GridFrame::wrap(a); }

Arc turned(const Arc& a) { return {a.lo + kPi, a.width}; }

}  // namespace

Engine::Engine(const ModelIndex& index, const Pose& start, const Pose& goal, const CheckOptions& check)
    : idx_(index), start_(start), goal_(goal), check_(check) {
  ps_ = {idx_.u_of(start.x), idx_.v_of(start.y)};
  pg_ = {idx_.u_of(goal.x), idx_.v_of(goal.y)};
}

const CodeInfo& Engine::info(uint32_t code) {
  auto it = info_.find(code);
  if (it != info_.end()) return it->second;
  const mvn::Code& c = idx_.model().codes[code];
  CodeInfo ci;
  ci.rect = {static_cast<double>(c.min(0)), static_cast<double>(c.min(1)), static_cast<double>(c.max(0)) + 1.0,
             static_cast<double>(c.max(1)) + 1.0};
  ci.s_lo = static_cast<int>(c.min(2));
  ci.s_hi = static_cast<int>(c.max(2));
  ci.count = ci.s_hi - ci.s_lo + 1;
  const double w = idx_.sector_width();
  ci.arc = {(ci.s_lo - 0.5) * w, ci.count >= idx_.sectors() ? kTwoPi : ci.count * w};
  return info_.emplace(code, ci).first->second;
}

const std::vector<Adjacent>& Engine::adjacent(uint32_t code) {
  auto it = adjacent_.find(code);
  if (it != adjacent_.end()) return it->second;
  std::vector<Adjacent> out;
  for (const auto& n : idx_.model().tree.neighbours(idx_.model().codes[code])) {
    if (n.value == code) continue;
    const bool theta = mvn::face_dim(n.face) == 2;
    const bool dup = std::any_of(out.begin(), out.end(), [&](const Adjacent& a) {
      return a.code == n.value && (a.face == n.face || (theta && mvn::face_dim(a.face) == 2));
    });
    if (!dup) out.push_back({n.value, n.face});
  }
  return adjacent_.emplace(code, std::move(out)).first->second;
}

std::vector<uint32_t> Engine::codes_holding(const Pose& pose) const {
  std::vector<uint32_t> out;
  const double u = idx_.u_of(pose.x), v = idx_.v_of(pose.y);
  const double e = check_.cell_tolerance;
  const double sg = idx_.sigma(wrap(pose.theta));
  const double es = check_.sector_tolerance;
  const auto base = static_cast<int64_t>(std::floor(sg));
  for (auto i = static_cast<int64_t>(std::ceil(u - 1 - e)); i <= static_cast<int64_t>(std::floor(u + e)); ++i) {
    for (auto j = static_cast<int64_t>(std::ceil(v - 1 - e)); j <= static_cast<int64_t>(std::floor(v + e)); ++j) {
      for (int64_t k = base - 1; k <= base + 1; ++k) {
        const auto kd = static_cast<double>(k);
        if (kd - es <= sg && sg <= kd + 1 + es) idx_.codes_at(i, j, idx_.wrap_sector(k), out);
      }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

Region Engine::start_window(uint32_t code) {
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

Region Engine::reach_of(uint32_t code, const Region& window) {
  const CodeInfo& ci = info(code);
  return reach(window, ci.rect, ci.arc, ci.count, idx_.sectors());
}

bool Engine::meets_goal(uint32_t code, const Region& window) {
  if (!is_goal_code(code)) return false;
  return contains(reach_of(code, window), pg_, 1e-9);
}

void Engine::children(uint32_t code, const Region& window, std::vector<Candidate>& out) {
  out.clear();
  const Region r = reach_of(code, window);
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

std::optional<std::vector<Pose>> Engine::draw(const std::vector<const Node*>& chain, Drawing drawing,
                                              std::string& why) {
  const size_t k = chain.size() - 1;
  std::vector<uint32_t> code(k + 1);
  for (size_t j = 0; j <= k; ++j) code[j] = chain[j]->code;
  // Backward: W[j] = the points of window j from which the rest of the chain can be driven.
  std::vector<Region> w(k + 2);
  w[k + 1] = {pg_};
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
  };
  std::vector<Act> acts;
  V2 q = ps_;
  double th = wrap(start_.theta);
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
    th = wrap(th + *sw);
    return true;
  };
  // Moves from q (in window j) to q2 (in window j + 1 or later) inside code[j]...
  auto move_to = [&](size_t j, V2 q2, bool to_goal) {
    const auto u = arc_at(j);
    if (!u) return fail("windows " + std::to_string(j) + " joins codes with no common heading");
    const Arc& arc = info(code[j]).arc;
    if (norm(q2 - q) > (to_goal ? 1e-12 : 1e-7)) {
      const double phi = std::atan2(q2.y - q.y, q2.x - q.x);
      if (!rotate(*u, phi)) return;
      acts.push_back({true, 0, q2, to_goal});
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
      move_to(j, pg_, true);
      return;
    }
    const Region s = intersect(w[j + 1], reach({q}, ci.rect, ci.arc, ci.count, idx_.sectors()));
    if (s.empty()) return fail("window " + std::to_string(j + 1) + " is out of reach");
    move_to(j, nearest(s, chain[j + 1]->crossing), false);
  };
  auto straight_step = [&](size_t j) -> size_t {
    std::vector<Arc> phi = intersect_arcs({info(code[j]).arc}, {directions_to(w[j + 1], q)});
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
      if (norm(pg_ - q) <= 1e-12) {  // at the goal already: turn code by code
        waypoint_step(j);
        return j + 1;
      }
      move_to(j, pg_, true);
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
    move_to(j, q + t * d, false);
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
  if (!failed) rotate(info(code[k]).arc, wrap(goal_.theta));
  if (failed) return std::nullopt;

  // Actions -> CONTRACT poses in world units; consecutive rotations merged, split below pi.
  std::vector<Pose> poses{start_};
  double heading = start_.theta;
  double pending = 0;
  auto flush = [&](double end_heading, bool exact_end) {
    const double total = pending + wrap(end_heading - (heading + pending));
    pending = 0;
    if (std::abs(total) <= 1e-15 && !exact_end) return;
    const int pieces = std::max(1, static_cast<int>(std::ceil(std::abs(total) / (kPi - 0.05))));
    const Pose at = poses.back();
    for (int p = 1; p <= pieces; ++p) {
      const double h = p == pieces ? (exact_end ? end_heading : wrap(end_heading)) : wrap(heading + total * p / pieces);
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
    const double x = a.to_goal ? goal_.x : idx_.x_of(a.to.x);
    const double y = a.to_goal ? goal_.y : idx_.y_of(a.to.y);
    const Pose& at = poses.back();
    if (std::hypot(x - at.x, y - at.y) <= 1e-12) continue;
    const double phi = std::atan2(y - at.y, x - at.x);
    flush(phi, false);
    poses.push_back({x, y, phi});
    heading = phi;
  }
  if (std::abs(pending + wrap(goal_.theta - (heading + pending))) > 1e-15 || poses.back().theta != goal_.theta) {
    flush(goal_.theta, true);
  }
  if (poses.size() >= 2 && poses.back() == poses[poses.size() - 2]) poses.pop_back();
  if (poses.size() == 1 && !(poses.front() == goal_)) poses.push_back(goal_);
  return poses;
}

}  // namespace mvnplan::planners::detail
