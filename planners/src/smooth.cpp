#include "smooth.hpp"

#include <cmath>
#include <numbers>

#include "mvnplan/core/angle.hpp"
#include "mvnplan/planners/check.hpp"

namespace mvnplan::planners::detail {
namespace {

constexpr double kPi = std::numbers::pi;

}  // namespace

std::optional<double> strict_turn(const CacheData& cache, V2 p, double from, double to) {
  const double w = wrap_angle(to - from);
  if (w == 0.0) return 0.0;
  if (cache.strict_rotation(p, from, w)) return w;
  const double other = w > 0 ? w - 2 * kPi : w + 2 * kPi;
  if (cache.strict_rotation(p, from, other)) return other;
  return std::nullopt;
}

void append_rotation(std::vector<Pose>& poses, double delta, double target) {
  if (delta == 0.0) return;
  const Pose at = poses.back();
  const int pieces = std::max(1, static_cast<int>(std::ceil(std::abs(delta) / (kPi - 0.05))));
  for (int k = 1; k < pieces; ++k) poses.push_back({at.x, at.y, wrap_angle(at.theta + delta * k / pieces)});
  poses.push_back({at.x, at.y, target});
}

namespace {

// The heading of the drive a -> b, taken equal to `before` within 1e-12 rad.
double leg_heading(const Station& a, const Station& b, double before) {
  const double f = std::atan2(b.y - a.y, b.x - a.x);
  return std::abs(wrap_angle(f - before)) <= 1e-12 ? before : f;
}

}  // namespace

std::optional<std::vector<Pose>> realise_polyline(const CacheData& cache, const Pose& start, const Pose& goal,
                                                  const std::vector<Station>& pts) {
  const ModelIndex& idx = cache.index();
  std::vector<Pose> out{start};
  double h = start.theta;
  for (size_t k = 0; k + 1 < pts.size(); ++k) {
    const Station& a = pts[k];
    const Station& b = pts[k + 1];
    if (std::hypot(b.x - a.x, b.y - a.y) <= 1e-9) return std::nullopt;
    const double phi = leg_heading(a, b, h);
    const V2 pa = cell_point(idx, a.x, a.y), pb = cell_point(idx, b.x, b.y);
    const auto t = strict_turn(cache, pa, h, phi);
    if (!t || !cache.strict_drive(pa, pb, phi)) return std::nullopt;
    append_rotation(out, *t, phi);
    out.push_back({b.x, b.y, phi});
    h = phi;
  }
  const auto t = strict_turn(cache, cell_point(idx, goal.x, goal.y), h, goal.theta);
  if (!t) return std::nullopt;
  append_rotation(out, *t, goal.theta);
  if (!(out.back() == goal)) {
    if (out.back().x != goal.x || out.back().y != goal.y) return std::nullopt;
    out.back().theta = goal.theta;  // the last drive ends at the goal heading (wrap_angle(difference) = 0)
  }
  return out;
}

size_t straighten_polyline(const CacheData& cache, const Pose& start, const Pose& goal, std::vector<Station>& pts) {
  const ModelIndex& idx = cache.index();
  auto cell = [&](const Station& s) { return cell_point(idx, s.x, s.y); };
  // Arrival heading at station k of the current polyline (the start heading at 0).
  auto arrival = [&](const std::vector<Station>& p, size_t k) {
    double h = start.theta;
    for (size_t i = 0; i < k; ++i) h = leg_heading(p[i], p[i + 1], h);
    return h;
  };
  size_t changes = 0;
  for (int round = 0; round < 8; ++round) {
    bool changed = false;
    // Skips.
    {
      std::vector<Station> out{pts.front()};
      const size_t m = pts.size() - 1;
      size_t i = 0;
      double h = start.theta;
      while (i < m) {
        size_t chosen = i + 1;
        double chosen_phi = leg_heading(pts[i], pts[i + 1], h);
        for (size_t j = m; j >= i + 2; --j) {
          if (std::hypot(pts[j].x - pts[i].x, pts[j].y - pts[i].y) <= 1e-9) continue;
          const double phi = leg_heading(pts[i], pts[j], h);
          if (!strict_turn(cache, cell(pts[i]), h, phi)) continue;
          if (!cache.strict_drive(cell(pts[i]), cell(pts[j]), phi)) continue;
          const double next = j == m ? goal.theta : leg_heading(pts[j], pts[j + 1], phi);
          if (!strict_turn(cache, cell(pts[j]), phi, next)) continue;
          chosen = j;
          chosen_phi = phi;
          break;
        }
        if (chosen > i + 1) changed = true, ++changes;
        out.push_back(pts[chosen]);
        h = chosen_phi;
        i = chosen;
      }
      pts = std::move(out);
    }
    // Corner merges: a, b, c, d -> a, x, d.
    for (size_t k = 1; k + 2 < pts.size(); ++k) {
      const Station a = pts[k - 1], b = pts[k], c = pts[k + 1], d = pts[k + 2];
      const double ux = b.x - a.x, uy = b.y - a.y, vx = c.x - d.x, vy = c.y - d.y;
      const double den = ux * vy - uy * vx;
      if (std::abs(den) <= 1e-12 * std::hypot(ux, uy) * std::hypot(vx, vy)) continue;
      const double wx = d.x - a.x, wy = d.y - a.y;
      const double t = (wx * vy - wy * vx) / den, s = (wx * uy - wy * ux) / den;
      if (!(t > 0) || !(s > 0)) continue;
      const Station x{a.x + t * ux, a.y + t * uy};
      if (std::hypot(x.x - a.x, x.y - a.y) <= 1e-9 || std::hypot(d.x - x.x, d.y - x.y) <= 1e-9) continue;
      const double ha = arrival(pts, k - 1);
      const double p1 = leg_heading(a, x, ha), p2 = leg_heading(x, d, p1);
      const double next = k + 2 == pts.size() - 1 ? goal.theta : leg_heading(d, pts[k + 3], p2);
      if (!strict_turn(cache, cell(a), ha, p1) || !cache.strict_drive(cell(a), cell(x), p1) ||
          !strict_turn(cache, cell(x), p1, p2) || !cache.strict_drive(cell(x), cell(d), p2) ||
          !strict_turn(cache, cell(d), p2, next)) {
        continue;
      }
      pts[k] = x;
      pts.erase(pts.begin() + static_cast<std::ptrdiff_t>(k) + 1);
      changed = true;
      ++changes;
    }
    if (!changed) break;
  }
  return changes;
}

std::vector<Pose> smooth_path(const CacheData& cache, const std::vector<Pose>& poses, size_t& replaced) {
  replaced = 0;
  if (poses.size() < 3) return poses;
  const ModelIndex& idx = cache.index();
  // Stations: the start and the end of every drive; rot[k]: the poses of the rotation steps at
  // station k (indices into poses, after the station's own pose); head[k]: the drive leaving it.
  struct Stop {
    size_t pose = 0;                 ///< index of the pose that arrives there
    std::vector<size_t> rotation;    ///< rotation poses at the station, in order
    double leave = 0.0;              ///< heading of the drive leaving it (none for the last)
    V2 p;
  };
  std::vector<Stop> st(1);
  st[0].pose = 0;
  for (size_t k = 0; k + 1 < poses.size(); ++k) {
    if (classify_motion(poses[k], poses[k + 1]) == MotionKind::Drive) {
      st.back().leave = poses[k].theta;
      Stop s;
      s.pose = k + 1;
      st.push_back(s);
    } else {
      st.back().rotation.push_back(k + 1);
    }
  }
  for (Stop& s : st) s.p = cell_point(idx, poses[s.pose].x, poses[s.pose].y);
  const size_t m = st.size() - 1;
  if (m < 2) return poses;
  const Pose& goal = poses.back();

  std::vector<Pose> out{poses.front()};
  size_t cur = 0;
  double h = poses.front().theta;
  bool orig_in = true;      // arrived at cur by an original motion (or cur is the start)
  double rejoin = 0.0;      // when !orig_in: the rotation at cur onto the original drive
  while (cur < m) {
    size_t chosen = 0;
    double turn = 0, phi = 0, after = 0;
    for (size_t j = m; j >= cur + 2; --j) {
      const Pose& a = out.back();
      const Pose& b = poses[st[j].pose];
      const double dx = b.x - a.x, dy = b.y - a.y;
      if (std::hypot(dx, dy) <= 1e-9) continue;
      double f = std::atan2(dy, dx);
      if (std::abs(wrap_angle(f - h)) <= 1e-12) f = h;
      const auto t = strict_turn(cache, st[cur].p, h, f);
      if (!t) continue;
      if (*t != 0.0 && orig_in && cur != 0 && !cache.strict_pose(st[cur].p, h)) continue;
      if (!cache.strict_drive(st[cur].p, st[j].p, f)) continue;
      std::optional<double> next;
      if (j == m) {
        next = strict_turn(cache, st[j].p, f, goal.theta);
      } else if (cache.strict_pose(st[j].p, st[j].leave)) {
        next = strict_turn(cache, st[j].p, f, st[j].leave);
      }
      if (!next) continue;
      chosen = j, turn = *t, phi = f, after = *next;
      break;
    }
    if (chosen != 0) {
      append_rotation(out, turn, phi);
      const Pose& b = poses[st[chosen].pose];
      out.push_back({b.x, b.y, phi});
      cur = chosen;
      h = phi;
      orig_in = false;
      rejoin = after;
      ++replaced;
      continue;
    }
    // Follow the original drive cur -> cur + 1.
    if (orig_in) {
      for (size_t k : st[cur].rotation) out.push_back(poses[k]);
    } else {
      append_rotation(out, rejoin, st[cur].leave);
    }
    out.push_back(poses[st[cur + 1].pose]);
    h = st[cur].leave;
    ++cur;
    orig_in = true;
  }
  if (orig_in) {
    for (size_t k : st[m].rotation) out.push_back(poses[k]);
  } else {
    append_rotation(out, rejoin, goal.theta);
  }
  if (!(out.back() == goal)) {
    if (out.back().x == goal.x && out.back().y == goal.y &&
        std::abs(wrap_angle(out.back().theta - goal.theta)) <= 1e-12) {
      out.back().theta = goal.theta;
    } else {
      out.push_back(goal);  // (not reached: every branch ends at the goal pose)
    }
  }
  return out;
}

}  // namespace mvnplan::planners::detail
