// Pulling a path taut under the exact checks (pull.hpp).
#include "mvnplan/validation/pull.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <utility>

#include "mvnplan/core/angle.hpp"

namespace mvnplan::validation {
namespace {

using geometry::Pose;

constexpr double kSame = 1e-9;  // positions closer than this are one (a rotation step)

struct Point {
  double x = 0, y = 0;
};

// The path as stations 0..m (start, drive ends, goal), the signed rotation made at each
// (station 0 from the start heading, station m to the goal heading) and the drives' headings.
struct Taut {
  std::vector<Point> at;
  std::vector<double> turn;   // signed, per station
  std::vector<double> phi;    // heading of drive i (station i -> i + 1)
  double start_theta = 0, goal_theta = 0;

  [[nodiscard]] double in(std::size_t i) const { return i == 0 ? start_theta : phi[i - 1]; }
  [[nodiscard]] double out(std::size_t i) const { return i + 1 == at.size() ? goal_theta : phi[i]; }
  [[nodiscard]] double length() const {
    double s = 0;
    for (std::size_t i = 0; i + 1 < at.size(); ++i) s += std::hypot(at[i + 1].x - at[i].x, at[i + 1].y - at[i].y);
    return s;
  }
  [[nodiscard]] std::size_t turns() const {
    return static_cast<std::size_t>(std::count_if(turn.begin(), turn.end(), [](double t) { return t != 0.0; }));
  }
};

std::optional<Taut> stations_of(const std::vector<Pose>& poses) {
  Taut t;
  t.start_theta = poses.front().theta;
  t.goal_theta = poses.back().theta;
  t.at.push_back({poses.front().x, poses.front().y});
  t.turn.push_back(0);
  for (std::size_t k = 0; k + 1 < poses.size(); ++k) {
    const Pose &a = poses[k], &b = poses[k + 1];
    if (std::hypot(b.x - a.x, b.y - a.y) <= kSame) {
      t.turn.back() += wrap_angle(b.theta - a.theta);
      continue;
    }
    t.phi.push_back(std::atan2(b.y - a.y, b.x - a.x));
    t.at.push_back({b.x, b.y});
    t.turn.push_back(0);
  }
  if (t.at.size() < 3) return std::nullopt;  // no interior station to move
  return t;
}

// The poses: each station's rotation in steps of at most a quarter turn (so that every step's
// wrapped difference is the step), ending at the exact drive heading; the last pose is the goal.
std::vector<Pose> poses_of(const Taut& t, const Pose& goal) {
  std::vector<Pose> out;
  for (std::size_t i = 0; i < t.at.size(); ++i) {
    const double from = t.in(i), to = t.out(i), d = t.turn[i];
    out.push_back({t.at[i].x, t.at[i].y, from});
    if (d != 0.0) {
      const int n = std::max(1, static_cast<int>(std::ceil(std::abs(d) / (std::numbers::pi / 2) - 1e-12)));
      for (int s = 1; s < n; ++s) out.push_back({t.at[i].x, t.at[i].y, wrap_angle(from + d * s / n)});
      out.push_back({t.at[i].x, t.at[i].y, to});
    }
  }
  if (!(out.back() == goal)) out.push_back(goal);
  // (a last pose equal to the goal but for its heading's representation: the goal's own)
  if (out.size() >= 2 && out[out.size() - 2].x == goal.x && out[out.size() - 2].y == goal.y &&
      std::abs(wrap_angle(out[out.size() - 2].theta - goal.theta)) <= 1e-12) {
    out.erase(out.end() - 2);
  }
  return out;
}

class Puller {
 public:
  Puller(const ExactWorld& world, Taut& t, PullStats& stats) : world_(world), t_(t), stats_(stats) {}

  // The drive from a to b (at its own heading) exactly free.
  bool drive_free(Point a, Point b) { return drive(a, b, std::atan2(b.y - a.y, b.x - a.x)); }

  // Stations a + 1 .. b - 1 replaced by `mid`: kept when shorter by more than `min_gain`, with at
  // most `extra_turns` more turns at the stations it touches, every changed motion exactly free. The rotations at a and b (and at the new points) take the
  // shorter way round when it is free, else the longer.
  bool try_replace(std::size_t a, std::size_t b, const std::vector<Point>& mid, std::size_t extra_turns = 0,
                   double min_gain = 1e-9) {
    std::vector<Point> chain{t_.at[a]};
    chain.insert(chain.end(), mid.begin(), mid.end());
    chain.push_back(t_.at[b]);
    double old_len = 0, new_len = 0;
    for (std::size_t i = a; i < b; ++i) old_len += std::hypot(t_.at[i + 1].x - t_.at[i].x, t_.at[i + 1].y - t_.at[i].y);
    std::vector<double> phi(chain.size() - 1);
    for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
      const double d = std::hypot(chain[i + 1].x - chain[i].x, chain[i + 1].y - chain[i].y);
      if (d <= kSame) return false;
      new_len += d;
      phi[i] = std::atan2(chain[i + 1].y - chain[i].y, chain[i + 1].x - chain[i].x);
    }
    if (!(new_len < old_len - min_gain)) return false;
    // Headings: the neighbours' kept exactly where the new one differs by rounding only.
    const double h_in = t_.in(a), h_out = t_.out(b);
    if (std::abs(wrap_angle(phi.front() - h_in)) <= 1e-12) phi.front() = h_in;
    for (std::size_t i = 1; i < phi.size(); ++i) {
      if (std::abs(wrap_angle(phi[i] - phi[i - 1])) <= 1e-12) phi[i] = phi[i - 1];
    }
    if (std::abs(wrap_angle(h_out - phi.back())) <= 1e-12) phi.back() = h_out;
    // ... and a new drive along one of the old ones at a or b (a station slid along it) keeps
    // that drive's heading: its rotation there is the one made already.
    if (std::abs(wrap_angle(phi.front() - t_.out(a))) <= 1e-12) phi.front() = t_.out(a);
    if (std::abs(wrap_angle(t_.in(b) - phi.back())) <= 1e-12) phi.back() = t_.in(b);
    // Turns: the stations a..b before, a, the new points and b after.
    std::size_t before = 0, after = 0;
    for (std::size_t i = a; i <= b; ++i) before += t_.turn[i] != 0.0 ? 1 : 0;
    std::vector<double> heads{h_in};
    heads.insert(heads.end(), phi.begin(), phi.end());
    heads.push_back(h_out);
    for (std::size_t i = 0; i + 1 < heads.size(); ++i) after += heads[i + 1] != heads[i] ? 1 : 0;
    if (after > before + extra_turns) return false;
    // The motions: drive i at phi[i], then (the costlier checks, only when every drive passed)
    // the rotation at chain[i] from heads[i] to heads[i + 1].
    for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
      if (!drive(chain[i], chain[i + 1], phi[i])) return false;
    }
    std::vector<double> turn(chain.size());
    for (std::size_t i = 0; i < chain.size(); ++i) {
      // (a rotation at a or b between the headings it had already: the one it made)
      const bool kept = (i == 0 && heads[1] == t_.out(a)) || (i + 1 == chain.size() && heads[i] == t_.in(b));
      const auto d = kept ? std::optional<double>(i == 0 ? t_.turn[a] : t_.turn[b]) : rotation(chain[i], heads[i], heads[i + 1]);
      if (!d) return false;
      turn[i] = *d;
    }
    // Apply.
    t_.at.erase(t_.at.begin() + static_cast<std::ptrdiff_t>(a) + 1, t_.at.begin() + static_cast<std::ptrdiff_t>(b));
    t_.at.insert(t_.at.begin() + static_cast<std::ptrdiff_t>(a) + 1, mid.begin(), mid.end());
    t_.turn.erase(t_.turn.begin() + static_cast<std::ptrdiff_t>(a), t_.turn.begin() + static_cast<std::ptrdiff_t>(b) + 1);
    t_.turn.insert(t_.turn.begin() + static_cast<std::ptrdiff_t>(a), turn.begin(), turn.end());
    t_.phi.erase(t_.phi.begin() + static_cast<std::ptrdiff_t>(a), t_.phi.begin() + static_cast<std::ptrdiff_t>(b));
    t_.phi.insert(t_.phi.begin() + static_cast<std::ptrdiff_t>(a), phi.begin(), phi.end());
    ++stats_.moves;
    return true;
  }

 private:
  // The rotation at p from heading `from` to `to`: 0 when they are the same, else the shorter
  // way when free, else the longer way when free.
  std::optional<double> rotation(Point p, double from, double to) {
    if (to == from) return 0.0;
    const double short_way = wrap_angle(to - from);
    for (const double d : {short_way, short_way > 0 ? short_way - 2 * std::numbers::pi : short_way + 2 * std::numbers::pi}) {
      if (rotation_free(p, from, d)) return d;
    }
    return std::nullopt;
  }

  bool drive(Point a, Point b, double phi) {
    ++stats_.checks;
    return world_.drive_free({a.x, a.y, phi}, {b.x, b.y, phi});
  }

  bool rotation_free(Point p, double from, double d) {
    ++stats_.checks;
    return world_.rotation_free(p.x, p.y, from, d);
  }

  const ExactWorld& world_;
  Taut& t_;
  PullStats& stats_;
};

}  // namespace

// Which stations a round tries (a station is tried again only when it or a neighbour changed)
// and, per station, the largest fraction a shift tries first (1/2; after a shift by f, 4 f;
// after no shift at all, a quarter of it): a station pressed against an obstacle is not tried
// at the large steps that failed again each time a neighbour moves.
struct Rounds {
  std::vector<uint8_t> dirty;
  std::vector<double> first_step;
  Rounds(std::size_t stations, std::size_t first, std::size_t last) : dirty(stations, 0), first_step(stations, 0.5) {
    for (std::size_t i = first; i <= std::min(last, stations - 1); ++i) dirty[i] = 1;
  }
};

// Up to `max_rounds` rounds of drops, merges, shifts, pivots (and cuts, while the path has fewer
// than `turn_cap` turns); true when they ended because a round shortened the path by no more
// than 1e-4 of `scale` (or tried nothing), false when `stop` said so or the rounds ran out.
bool pull_rounds(const ExactWorld& world, Taut& t, PullStats& stats, const std::function<bool()>& stop,
                 const PullOptions& options, std::size_t turn_cap, double scale, Rounds& state, int max_rounds = 64) {
  Puller puller(world, t, stats);
  const double total0 = scale;
  std::vector<uint8_t>& dirty = state.dirty;
  std::vector<double>& first_step = state.first_step;
  for (int round = 0; round < max_rounds; ++round) {
    const double before = t.length();
    bool tried = false;
    for (std::size_t k = 1; k + 1 < t.at.size(); ++k) {
      if (stop && stop()) {
        stats.stopped = true;
        break;
      }
      if (!dirty[k]) continue;
      dirty[k] = 0;
      tried = true;
      const auto changed = [&](std::size_t a, std::size_t b, std::size_t added) {
        // stations a .. a + added + 1 are new or moved: they and their neighbours are tried again
        const std::size_t removed = b - a - 1;
        dirty.erase(dirty.begin() + static_cast<std::ptrdiff_t>(a) + 1, dirty.begin() + static_cast<std::ptrdiff_t>(a + 1 + removed));
        dirty.insert(dirty.begin() + static_cast<std::ptrdiff_t>(a) + 1, added, 1);
        first_step.erase(first_step.begin() + static_cast<std::ptrdiff_t>(a) + 1, first_step.begin() + static_cast<std::ptrdiff_t>(a + 1 + removed));
        first_step.insert(first_step.begin() + static_cast<std::ptrdiff_t>(a) + 1, added, 0.5);
        for (std::size_t i = a > 0 ? a - 1 : 0; i <= std::min(dirty.size() - 1, a + added + 2); ++i) dirty[i] = 1;
      };
      // Dropped, when its neighbours see each other.
      if (puller.try_replace(k - 1, k + 1, {})) {
        changed(k - 1, k + 1, 0);
        --k;
        continue;
      }
      // Two turns k, k + 1 made one where the drives before and after them meet.
      if (k + 2 < t.at.size()) {
        const Point a = t.at[k - 1], b = t.at[k], c = t.at[k + 1], d = t.at[k + 2];
        const double ux = b.x - a.x, uy = b.y - a.y, vx = c.x - d.x, vy = c.y - d.y;
        const double den = ux * vy - uy * vx;
        if (std::abs(den) > 1e-12 * std::hypot(ux, uy) * std::hypot(vx, vy)) {
          const double wx = d.x - a.x, wy = d.y - a.y;
          const double s = (wx * vy - wy * vx) / den, r = (wx * uy - wy * ux) / den;
          if (s > 0 && r > 0 && puller.try_replace(k - 1, k + 2, {{a.x + s * ux, a.y + s * uy}})) {
            changed(k - 1, k + 2, 1);
            continue;
          }
        }
      }
      // Moved toward the nearest point of the segment between its neighbours, else along one of
      // its drives: the largest step that passes.
      const Point a = t.at[k - 1], c = t.at[k], b = t.at[k + 1];
      const double ux = b.x - a.x, uy = b.y - a.y, uu = ux * ux + uy * uy;
      const double s = uu > 0 ? std::clamp(((c.x - a.x) * ux + (c.y - a.y) * uy) / uu, 0.0, 1.0) : 0.0;
      const Point targets[3] = {{a.x + s * ux, a.y + s * uy}, a, b};
      bool shifted = false;
      const double first = first_step[k];
      for (const Point& target : targets) {
        double moved = 0;
        for (double f = first; f >= 1.0 / 128; f *= 0.5) {
          if (puller.try_replace(k - 1, k + 1, {{c.x + f * (target.x - c.x), c.y + f * (target.y - c.y)}})) {
            moved = f;
            break;
          }
        }
        if (moved > 0) {
          changed(k - 1, k + 1, 1);
          first_step[k] = std::min(0.5, 4 * moved);
          shifted = true;
          break;
        }
      }
      if (shifted) continue;
      first_step[k] = std::max(1.0 / 128, first / 4);
      // Its drive to k + 1 (an interior station too) turned about the drive's middle by
      // +-1/8, 1/16, ... 1/512 rad (options.pivots): the two stations move together, as through
      // a door that neither could move through alone.
      if (options.pivots && k + 2 < t.at.size()) {
        const Point d = t.at[k + 1];
        const Point m{0.5 * (c.x + d.x), 0.5 * (c.y + d.y)};
        bool pivoted = false;
        for (double angle = 0.125; angle >= 1.0 / 512 && !pivoted; angle *= 0.5) {
          for (const double sign : {1.0, -1.0}) {
            const double cs = std::cos(sign * angle), sn = std::sin(sign * angle);
            const auto turned = [&](Point p) {
              return Point{m.x + cs * (p.x - m.x) - sn * (p.y - m.y), m.y + sn * (p.x - m.x) + cs * (p.y - m.y)};
            };
            if (puller.try_replace(k - 1, k + 2, {turned(c), turned(d)})) {
              ++stats.pivots;
              changed(k - 1, k + 2, 2);
              pivoted = true;
              break;
            }
          }
        }
        if (pivoted) continue;
      }
      // Its corner cut (options.cut_corners): the station replaced by two on its drives, at the
      // same fraction f of each (1/2, 1/4, ... 1/64 of the drive), one turn split in two, while
      // the path has fewer turns than it came with, for at least cut_gain of length.
      if (options.cut_corners && t.turns() < turn_cap && t.turn[k] != 0.0) {
        for (double f = 0.5; f >= 1.0 / 64; f *= 0.5) {
          const Point p1{c.x + f * (a.x - c.x), c.y + f * (a.y - c.y)}, p2{c.x + f * (b.x - c.x), c.y + f * (b.y - c.y)};
          if (puller.try_replace(k - 1, k + 1, {p1, p2}, 1, options.cut_gain)) {
            ++stats.cuts;
            changed(k - 1, k + 1, 2);
            break;
          }
        }
      }
    }
    if (stats.stopped) return false;
    if (!tried || before - t.length() <= 1e-4 * total0) return true;
  }
  return false;
}

// PullOptions::cut_added_turns: one pass over the stations with a turn, while the path has
// fewer turns than it came with plus cut_added_turns: a cut (below) made on a copy, the copy
// pulled again from the stations near it, and kept when it is then shorter by cut_gain (a cut
// that does not pay alone may let its neighbours move: a turn made early lines the robot up
// for a door).
void try_cuts(const ExactWorld& world, Taut& t, PullStats& stats, const std::function<bool()>& stop,
              const PullOptions& options) {
  const std::size_t cap = stats.turns_before + options.cut_added_turns;
  for (std::size_t k = 1; k + 1 < t.at.size() && t.turns() < cap; ++k) {
    if (t.turn[k] == 0.0) continue;
    if (stop && stop()) {
      stats.stopped = true;
      break;
    }
    const Point a = t.at[k - 1], c = t.at[k], b = t.at[k + 1];
    const double la = std::hypot(a.x - c.x, a.y - c.y), lb = std::hypot(b.x - c.x, b.y - c.y);
    Taut trial = t;
    PullStats trial_stats = stats;
    Puller puller(world, trial, trial_stats);
    // The cut: the first free of the points at 1/2, 1/4, ... 1/64 of the drive in (f1) and of the
    // drive out (f2), the widest first; only those that shorten the path by a quarter of
    // cut_gain alone (no check made for the others), the new drive checked first.
    bool cut = false;
    for (double f1 = 0.5; f1 >= 1.0 / 64 && !cut; f1 *= 0.5) {
      for (double f2 = 0.5; f2 >= 1.0 / 64 && !cut; f2 *= 0.5) {
        const Point p1{c.x + f1 * (a.x - c.x), c.y + f1 * (a.y - c.y)};
        const Point p2{c.x + f2 * (b.x - c.x), c.y + f2 * (b.y - c.y)};
        if (f1 * la + f2 * lb - std::hypot(p2.x - p1.x, p2.y - p1.y) < 0.25 * options.cut_gain) continue;
        cut = puller.drive_free(p1, p2) && puller.try_replace(k - 1, k + 1, {p1, p2}, 1, 0.0);
      }
    }
    // The copy pulled again: one round from the stations near the cut, the rest only when that
    // round has brought half of cut_gain. (A cut that leads somewhere shows it at once: on the
    // apartment suite's paths the cuts kept brought 0.05 to 0.49 m alone and 0.10 to 0.53 m
    // after one round, three quarters of the others under 0.025 m alone.)
    if (cut) {
      Rounds rounds(trial.at.size(), k > 2 ? k - 2 : 0, k + 3);
      const bool done = pull_rounds(world, trial, trial_stats, stop, options, cap, stats.length_before_m, rounds, 1);
      if (!done && t.length() - trial.length() >= 0.5 * options.cut_gain) {
        (void)pull_rounds(world, trial, trial_stats, stop, options, cap, stats.length_before_m, rounds, 63);
      }
    }
    if (cut && trial.length() < t.length() - options.cut_gain) {
      t = std::move(trial);
      stats = trial_stats;
      ++stats.cuts;
      ++k;  // (the cut's second point)
    } else {
      stats.checks = trial_stats.checks;  // the checks were made; the moves are not kept
      stats.stopped = trial_stats.stopped;
    }
  }
}

std::vector<Pose> pull_taut(const ExactWorld& world, const std::vector<Pose>& poses, PullStats* stats_out,
                            const std::function<bool()>& stop, const PullOptions& options) {
  PullStats stats;
  auto finish = [&](std::vector<Pose> out) {
    if (stats_out) *stats_out = stats;
    return out;
  };
  if (poses.size() < 3) return finish(poses);
  auto parsed = stations_of(poses);
  if (!parsed) return finish(poses);
  Taut t = std::move(*parsed);
  stats.length_before_m = stats.length_after_m = t.length();
  stats.turns_before = stats.turns_after = t.turns();
  Rounds rounds(t.at.size(), 0, t.at.size() - 1);
  (void)pull_rounds(world, t, stats, stop, options, stats.turns_before, t.length(), rounds);
  // PullOptions::cut_added_turns: a turn cut although the cut alone does not pay, the path
  // pulled again from there, and kept when the whole is shorter by cut_gain.
  if (options.cut_corners && options.cut_added_turns > 0) try_cuts(world, t, stats, stop, options);
  if (stats.moves == 0) return finish(poses);
  std::vector<Pose> out = poses_of(t, poses.back());
  // The whole path checked again (every motion was checked when it was made).
  const PathReport report = check_path(world, out);
  if (!report.valid || !(t.length() < stats.length_before_m)) {
    stats.moves = 0;
    return finish(poses);
  }
  stats.length_after_m = t.length();
  stats.turns_after = t.turns();
  return finish(out);
}

}  // namespace mvnplan::validation
