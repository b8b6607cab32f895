// Pulling a path taut (MvnOptions::shorten; docs/planners.md, "Smoothing and post-processing").
//
// For a robot that turns on the spot, rotation costs no length: the path's length is that of
// the polyline through its stations (the start, the end of every drive, the goal). Section 7.3
// leaves open where a path crosses each window; the drawing crosses at the middles, and the
// smoothing only drops stations. Here each turn station moves, under strict motions, toward the
// straight line between its neighbours or along one of its own drives (the corner slides toward
// the obstacle it turns around), or is dropped when its neighbours see each other: a discrete
// string pulling on the model, which leaves the windows of the search (hence its own switch).
// Every accepted move shortens the path and adds no turn; the result is checked as a whole.
#include <algorithm>
#include <cmath>
#include <utility>

#include "mvnplan/core/angle.hpp"
#include "mvnplan/planners/check.hpp"
#include "smooth.hpp"

namespace mvnplan::planners::detail {
namespace {

// A station of the path: where a drive ends (or the start). `turn`: the original rotation poses
// there (after the station's own pose); `in`: the heading of its own pose (the drive arriving);
// `leave`: the heading of the drive
// leaving it (none for the last); `strict_leave`: that drive is a strict drive (its voxel chain
// is 6-connected), so a changed neighbour needs no strict junction pose there.
struct Stop {
  double x = 0, y = 0;  // world
  V2 p;                 // cells
  std::vector<Pose> turn;
  double in = 0;
  double leave = 0;
  bool strict_leave = false;
  bool dirty = true;  // it or a neighbour changed since its last try
};

bool has_turn(double from, double to) { return std::abs(wrap_angle(to - from)) > 0.0; }

}  // namespace

std::vector<Pose> shorten_path(const CacheData& cache, const std::vector<Pose>& poses, const CheckOptions& check,
                               size_t& moves) {
  moves = 0;
  if (poses.size() < 3) return poses;
  const ModelIndex& idx = cache.index();
  std::vector<Stop> st(1);
  st[0].x = poses[0].x, st[0].y = poses[0].y, st[0].in = poses[0].theta;
  for (size_t k = 0; k + 1 < poses.size(); ++k) {
    if (classify_motion(poses[k], poses[k + 1], check) == MotionKind::Drive) {
      st.back().leave = poses[k].theta;
      Stop s;
      s.x = poses[k + 1].x, s.y = poses[k + 1].y, s.in = poses[k + 1].theta;
      st.push_back(std::move(s));
    } else {
      st.back().turn.push_back(poses[k + 1]);
    }
  }
  const size_t m0 = st.size() - 1;
  if (m0 < 2) return poses;
  for (Stop& s : st) s.p = cell_point(idx, s.x, s.y);
  for (size_t k = 0; k < m0; ++k) st[k].strict_leave = cache.strict_drive(st[k].p, st[k + 1].p, st[k].leave);
  const Pose& start = poses.front();
  const Pose& goal = poses.back();

  auto arrival = [&](size_t k) { return k == 0 ? start.theta : st[k - 1].leave; };
  auto departure = [&](size_t k) { return k + 1 == st.size() ? goal.theta : st[k].leave; };
  auto length = [&](double ax, double ay, double bx, double by) { return std::hypot(bx - ax, by - ay); };

  // A junction at station k where a strict motion meets an original, maybe not strict one: the
  // pose there must be strict so that the voxel chains meet (as the smoothing requires).
  auto junction_in = [&](size_t k) { return k == 0 || st[k - 1].strict_leave || cache.strict_pose(st[k].p, arrival(k)); };
  auto junction_out = [&](size_t k) {
    return k + 1 == st.size() || st[k].strict_leave || cache.strict_pose(st[k].p, departure(k));
  };

  // Replaces stations a+1..b-1 by the points `mid` (world; at most b-a-1 of them): the strict
  // motions a -> mid... -> b, the rotations at a and b included, and no more turns at a, the
  // new points and b than before. True when applied.
  auto try_replace = [&](size_t a, size_t b, const std::vector<std::pair<double, double>>& mid) {
    const double h_in = arrival(a), h_out = departure(b);
    std::vector<Stop> pts;
    pts.reserve(mid.size());
    for (const auto& [x, y] : mid) {
      Stop s;
      s.x = x, s.y = y;
      s.p = cell_point(idx, x, y);
      pts.push_back(std::move(s));
    }
    // The chain a, pts..., b.
    auto pos = [&](size_t i) -> const Stop& { return i == 0 ? st[a] : i <= pts.size() ? pts[i - 1] : st[b]; };
    const size_t n = pts.size() + 1;  // drives
    double old_len = 0, new_len = 0;
    for (size_t k = a; k < b; ++k) old_len += length(st[k].x, st[k].y, st[k + 1].x, st[k + 1].y);
    std::vector<double> phi(n);
    for (size_t i = 0; i < n; ++i) {
      const Stop& u = pos(i);
      const Stop& v = pos(i + 1);
      const double d = length(u.x, u.y, v.x, v.y);
      if (d <= 1e-9) return false;
      new_len += d;
      phi[i] = std::atan2(v.y - u.y, v.x - u.x);
    }
    if (!(new_len < old_len - 1e-9)) return false;
    // Headings within 1e-12 rad of the one before are taken equal (no turn of rounding size).
    if (std::abs(wrap_angle(phi[0] - h_in)) <= 1e-12) phi[0] = h_in;
    for (size_t i = 1; i < n; ++i) {
      if (std::abs(wrap_angle(phi[i] - phi[i - 1])) <= 1e-12) phi[i] = phi[i - 1];
    }
    const bool last_same = std::abs(wrap_angle(h_out - phi[n - 1])) <= 1e-12;
    int turns_before = 0, turns_after = 0;
    for (size_t k = a; k <= b; ++k) turns_before += has_turn(arrival(k), departure(k)) ? 1 : 0;
    turns_after += has_turn(h_in, phi[0]) ? 1 : 0;
    for (size_t i = 1; i < n; ++i) turns_after += has_turn(phi[i - 1], phi[i]) ? 1 : 0;
    turns_after += last_same ? 0 : 1;
    if (turns_after > turns_before) return false;
    // Strict motions, and strict poses where they meet original ones.
    if (!junction_in(a) || !junction_out(b)) return false;
    std::vector<double> delta(n + 1);
    {
      const auto t = strict_turn(cache, st[a].p, h_in, phi[0]);
      if (!t) return false;
      delta[0] = *t;
    }
    for (size_t i = 0; i < n; ++i) {
      if (!cache.strict_drive(pos(i).p, pos(i + 1).p, phi[i])) return false;
      const double next = i + 1 < n ? phi[i + 1] : h_out;
      const auto t = last_same && i + 1 == n ? std::optional<double>(0.0) : strict_turn(cache, pos(i + 1).p, phi[i], next);
      if (!t) return false;
      delta[i + 1] = *t;
    }
    // Apply: station a's rotation and leaving drive, the new stations, station b's rotation.
    auto rotation_poses = [&](const Stop& s, double from, double d, double to) {
      std::vector<Pose> r{{s.x, s.y, from}};
      append_rotation(r, d, to);
      r.erase(r.begin());
      return r;
    };
    st[a].turn = rotation_poses(st[a], h_in, delta[0], phi[0]);
    st[a].leave = phi[0];
    st[a].strict_leave = true;
    for (size_t i = 0; i < pts.size(); ++i) {
      pts[i].turn = rotation_poses(pts[i], phi[i], delta[i + 1], phi[i + 1]);
      pts[i].leave = phi[i + 1];
      pts[i].strict_leave = true;
      pts[i].in = phi[i];
    }
    st[b].turn = rotation_poses(st[b], phi[n - 1], delta[n], h_out);
    st[b].in = phi[n - 1];
    st[a].dirty = st[b].dirty = true;
    if (a > 0) st[a - 1].dirty = true;
    if (b + 1 < st.size()) st[b + 1].dirty = true;
    st.erase(st.begin() + static_cast<std::ptrdiff_t>(a) + 1, st.begin() + static_cast<std::ptrdiff_t>(b));
    st.insert(st.begin() + static_cast<std::ptrdiff_t>(a) + 1, pts.begin(), pts.end());
    ++moves;
    return true;
  };

  // Rounds of: drop a station whose neighbours see each other; else move it toward the line
  // between them, or along one of its drives, the largest step of 1, 1/2, ... 1/64 that passes.
  const double total0 = [&] {
    double s = 0;
    for (size_t k = 0; k + 1 < st.size(); ++k) s += length(st[k].x, st[k].y, st[k + 1].x, st[k + 1].y);
    return s;
  }();
  for (int round = 0; round < 64; ++round) {
    double before = 0;
    for (size_t k = 0; k + 1 < st.size(); ++k) before += length(st[k].x, st[k].y, st[k + 1].x, st[k + 1].y);
    bool tried = false;
    for (size_t k = 1; k + 1 < st.size(); ++k) {
      if (!st[k].dirty) continue;
      st[k].dirty = false;
      tried = true;
      if (try_replace(k - 1, k + 1, {})) {
        --k;
        continue;
      }
      // Two turns k, k + 1 into one where the drives before and after them meet (a, b, c, d ->
      // a, x, d).
      if (k + 2 < st.size()) {
        const Stop& a = st[k - 1];
        const Stop& b = st[k];
        const Stop& c = st[k + 1];
        const Stop& d = st[k + 2];
        const double ux = b.x - a.x, uy = b.y - a.y, vx = c.x - d.x, vy = c.y - d.y;
        const double den = ux * vy - uy * vx;
        if (std::abs(den) > 1e-12 * std::hypot(ux, uy) * std::hypot(vx, vy)) {
          const double wx = d.x - a.x, wy = d.y - a.y;
          const double t = (wx * vy - wy * vx) / den, r = (wx * uy - wy * ux) / den;
          if (t > 0 && r > 0 && try_replace(k - 1, k + 2, {{a.x + t * ux, a.y + t * uy}})) continue;
        }
      }
      const Stop& a = st[k - 1];
      const Stop& c = st[k];
      const Stop& b = st[k + 1];
      // The nearest point of the segment ab to c, and the two drives' ends.
      const double ux = b.x - a.x, uy = b.y - a.y;
      const double uu = ux * ux + uy * uy;
      const double t = uu > 0 ? std::clamp(((c.x - a.x) * ux + (c.y - a.y) * uy) / uu, 0.0, 1.0) : 0.0;
      const std::pair<double, double> targets[3] = {{a.x + t * ux, a.y + t * uy}, {a.x, a.y}, {b.x, b.y}};
      const double cx = c.x, cy = c.y;
      for (const auto& [tx, ty] : targets) {
        bool moved = false;
        for (double s = 0.5; s >= 1.0 / 128; s *= 0.5) {
          if (try_replace(k - 1, k + 1, {{cx + s * (tx - cx), cy + s * (ty - cy)}})) {
            moved = true;
            break;
          }
        }
        if (moved) break;
      }
    }
    double after = 0;
    for (size_t k = 0; k + 1 < st.size(); ++k) after += length(st[k].x, st[k].y, st[k + 1].x, st[k + 1].y);
    if (!tried || before - after <= 1e-4 * total0) break;
  }
  if (moves == 0) return poses;

  // The poses: each station's pose, its rotation, the drive to the next.
  std::vector<Pose> out{start};
  for (size_t k = 0; k < st.size(); ++k) {
    const Stop& s = st[k];
    if (k > 0) out.push_back({s.x, s.y, s.in});
    out.insert(out.end(), s.turn.begin(), s.turn.end());
  }
  if (!(out.back() == goal)) {
    if (out.back().x == goal.x && out.back().y == goal.y &&
        std::abs(wrap_angle(out.back().theta - goal.theta)) <= 1e-12) {
      out.back().theta = goal.theta;
    } else {
      moves = 0;
      return poses;
    }
  }
  return out;
}

}  // namespace mvnplan::planners::detail
