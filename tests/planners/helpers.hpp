// Test helpers for the planners: synthetic grids and masks (the approach of
// tests/cspace/cspace_test.cpp), a brute-force voxel set, and the two voxel-graph references of
// docs/planners.md: the realisable graph R (a path in R can be driven, so both planners must
// find one) and the 6-connected graph S (both planners only move between 6-neighbour voxels, so
// a plan implies a path in S).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "mvnplan/cspace/cspace.hpp"
#include "mvnplan/cspace/frame.hpp"
#include "mvnplan/planners/planners.hpp"

#include "../common/synthetic_masks.hpp"

namespace mvnplan::planners::testing {

constexpr double kPi = std::numbers::pi;

using mvnplan::testing::mask_of;
using mvnplan::testing::random_mask;
using mvnplan::testing::random_masks;
using V = geometry::Vec2;

// A search that found nothing says why, and only with counted limits: "resolution" (the
// conservative model exhausted) alone, or the limits whose counters show they cut something.
inline bool honest_incomplete(const PlanResult& r) {
  if (r.status != PlanStatus::Incomplete || r.stats.limit.empty()) return false;
  if (r.stats.limit == "resolution") return true;
  size_t at = 0;
  while (at <= r.stats.limit.size()) {
    const size_t end = std::min(r.stats.limit.find(',', at), r.stats.limit.size());
    const std::string name = r.stats.limit.substr(at, end - at);
    const bool counted = (name == "theta_returns" && r.stats.theta_cut > 0) ||
                         (name == "max_windows_per_code" && r.stats.capped > 0) ||
                         (name == "max_expansions" && r.stats.expansions_cut);
    if (!counted) return false;
    at = end + 1;
  }
  return r.message.rfind("incomplete: ", 0) == 0;
}

// A rectangle robot [back, front] x [-half, half] (cells) turning about the origin: the hull of
// its corners over the sector (sampled finely, pushed out a little for the arcs between samples).
inline std::vector<cspace::SectorMask> rectangle_masks(int sectors, double back, double front, double half) {
  std::vector<cspace::SectorMask> masks;
  const double w = 2 * kPi / sectors;
  const V corners[4] = {{-back, -half}, {front, -half}, {front, half}, {-back, half}};
  for (int s = 0; s < sectors; ++s) {
    std::vector<V> pts{{0, 0}};
    const int samples = 16;
    for (int k = 0; k <= samples; ++k) {
      const double t = (s - 0.5) * w + w * k / samples;
      const double grow = 1.0 / std::cos(w / samples / 2) + 1e-9;
      for (V c : corners) {
        pts.push_back({grow * (c.x * std::cos(t) - c.y * std::sin(t)), grow * (c.x * std::sin(t) + c.y * std::cos(t))});
      }
    }
    masks.push_back(mask_of(geometry::convex_hull(pts)));
  }
  return masks;
}

inline void block_rect(cspace::BlockedGrid& g, int x0, int y0, int x1, int y1) {
  for (int j = std::max(0, y0); j <= std::min(g.side() - 1, y1); ++j) {
    for (int i = std::max(0, x0); i <= std::min(g.side() - 1, x1); ++i) g.cells[static_cast<size_t>(j * g.side() + i)] = 1;
  }
}

// Random rectangles and single blocked cells.
inline cspace::BlockedGrid random_grid(std::mt19937& rng, int log2_side, int rects, int cells) {
  cspace::BlockedGrid g;
  g.spec.log2_side = log2_side;
  const int side = g.side();
  g.cells.assign(static_cast<size_t>(side * side), 0);
  std::uniform_int_distribution<int> cell(0, side - 1);
  for (int r = 0; r < rects; ++r) {
    const int x = cell(rng), y = cell(rng);
    block_rect(g, x, y, x + cell(rng) / 4, y + cell(rng) / 4);
  }
  for (int r = 0; r < cells; ++r) g.cells[static_cast<size_t>(cell(rng) * side + cell(rng))] = 1;
  return g;
}

// Rooms: a wall grid of `rooms` x `rooms` rooms with one door per inner wall segment, plus
// furniture boxes.
inline cspace::BlockedGrid rooms_grid(std::mt19937& rng, int log2_side, int rooms, int wall, int door, int furniture) {
  cspace::BlockedGrid g;
  g.spec.log2_side = log2_side;
  const int side = g.side();
  g.cells.assign(static_cast<size_t>(side * side), 0);
  block_rect(g, 0, 0, side - 1, wall - 1);
  block_rect(g, 0, side - wall, side - 1, side - 1);
  block_rect(g, 0, 0, wall - 1, side - 1);
  block_rect(g, side - wall, 0, side - 1, side - 1);
  const int room = side / rooms;
  for (int k = 1; k < rooms; ++k) {
    const int at = k * room;
    block_rect(g, at, 0, at + wall - 1, side - 1);  // vertical wall
    block_rect(g, 0, at, side - 1, at + wall - 1);  // horizontal wall
  }
  std::uniform_int_distribution<int> offset(wall + 1, std::max(wall + 1, room - door - 1));
  for (int k = 1; k < rooms; ++k) {
    const int at = k * room;
    for (int r = 0; r < rooms; ++r) {
      const int d1 = r * room + offset(rng), d2 = r * room + offset(rng);
      // A door may reach past the last room when rooms are small: keep it inside the grid.
      for (int j = d1; j < std::min(d1 + door, side); ++j) {
        for (int i = at; i < std::min(at + wall, side); ++i) g.cells[static_cast<size_t>(j * side + i)] = 0;
      }
      for (int i = d2; i < std::min(d2 + door, side); ++i) {
        for (int j = at; j < std::min(at + wall, side); ++j) g.cells[static_cast<size_t>(j * side + i)] = 0;
      }
    }
  }
  std::uniform_int_distribution<int> cell(0, side - 1);
  for (int f = 0; f < furniture; ++f) {
    const int x = cell(rng), y = cell(rng);
    block_rect(g, x, y, x + 1 + cell(rng) / 24, y + 1 + cell(rng) / 24);
  }
  return g;
}

/// The free voxels by brute force (independent of the model build), x fastest, then y, then s.
struct Voxels {
  int side = 0, sectors = 0;
  std::vector<uint8_t> free;
  [[nodiscard]] bool at(int64_t i, int64_t j, int64_t s) const {
    if (i < 0 || j < 0 || i >= side || j >= side) return false;
    s = ((s % sectors) + sectors) % sectors;
    return free[static_cast<size_t>((s * side + j) * side + i)] != 0;
  }
};

inline Voxels brute_voxels(const cspace::BlockedGrid& g, const std::vector<cspace::SectorMask>& masks) {
  Voxels v;
  v.side = g.side();
  v.sectors = static_cast<int>(masks.size());
  v.free.assign(static_cast<size_t>(v.side) * v.side * v.sectors, 0);
  for (int s = 0; s < v.sectors; ++s) {
    const auto& m = masks[static_cast<size_t>(s)];
    for (int j = 0; j < v.side; ++j) {
      for (int i = 0; i < v.side; ++i) {
        bool ok = true;
        for (int b = m.b_min; b <= m.b_max() && ok; ++b) {
          const auto [lo, hi] = m.rows[static_cast<size_t>(b - m.b_min)];
          for (int a = lo; a <= hi && ok; ++a) ok = !g.at(i + a, j + b);
        }
        v.free[static_cast<size_t>((s * v.side + j) * v.side + i)] = ok ? 1 : 0;
      }
    }
  }
  return v;
}

/// Cell-unit coordinates of a world pose.
struct CellPose {
  double u, v, sigma;  ///< sigma in sector units: sector s is [s, s+1]
};
inline CellPose cell_pose(const cspace::GridFrame& f, const Pose& p) {
  const double t = mvnplan::wrap_angle(p.theta);
  return {(p.x - f.x0) / f.resolution, (p.y - f.y0) / f.resolution, t / f.sector_width() + 0.5};
}

/// The free voxels holding a configuration (closed cells, closed sectors).
inline std::vector<std::array<int, 3>> voxels_holding(const Voxels& vox, const cspace::GridFrame& f, const Pose& p) {
  const CellPose c = cell_pose(f, p);
  std::vector<std::array<int, 3>> out;
  for (auto i = static_cast<int>(std::floor(c.u)) - 1; i <= static_cast<int>(std::floor(c.u)); ++i) {
    for (auto j = static_cast<int>(std::floor(c.v)) - 1; j <= static_cast<int>(std::floor(c.v)); ++j) {
      for (auto s = static_cast<int>(std::floor(c.sigma)) - 1; s <= static_cast<int>(std::floor(c.sigma)); ++s) {
        const int sw = ((s % vox.sectors) + vox.sectors) % vox.sectors;
        if (i <= c.u && c.u <= i + 1 && j <= c.v && c.v <= j + 1 && (vox.sectors == 1 || (s <= c.sigma && c.sigma <= s + 1)) &&
            vox.at(i, j, sw)) {
          out.push_back({i, j, sw});
        }
      }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

/// The realisable voxel graph R (docs/planners.md). A state is a free voxel with, per axis,
/// whether the robot's coordinate is still the start's ("pinned") or can be anywhere in the cell
/// ("free"). Moves: rotate to sector s +- 1 (both voxels free); drive along an axis direction in
/// the open interval of the sector (any direction when N = 1) into the face neighbour (free), which
/// frees that coordinate; in a cell with every sector free, both coordinates become free. Goal:
/// a state whose voxel holds the goal configuration and whose pinned coordinates equal the goal's.
inline bool reachable_R(const Voxels& vox, const cspace::GridFrame& f, const Pose& start, const Pose& goal) {
  const int n = vox.side, ns = vox.sectors;
  const CellPose cs = cell_pose(f, start), cg = cell_pose(f, goal);
  auto key = [&](int i, int j, int s, int px, int py) {
    return ((static_cast<size_t>(s) * n + j) * n + i) * 4 + static_cast<size_t>(px * 2 + py);
  };
  std::vector<uint8_t> seen(static_cast<size_t>(n) * n * ns * 4, 0);
  std::deque<std::array<int, 5>> q;
  for (const auto& v : voxels_holding(vox, f, start)) {
    seen[key(v[0], v[1], v[2], 0, 0)] = 1;
    q.push_back({v[0], v[1], v[2], 0, 0});
  }
  const auto goals = voxels_holding(vox, f, goal);
  auto all_free = [&](int i, int j) {
    for (int s = 0; s < ns; ++s) {
      if (!vox.at(i, j, s)) return false;
    }
    return true;
  };
  auto axis_ok = [&](int s, double theta) {
    if (ns == 1) return true;
    double sg = theta / f.sector_width() + 0.5;
    sg = std::fmod(sg - s, static_cast<double>(ns));
    if (sg < 0) sg += ns;
    return sg > 1e-12 && sg < 1 - 1e-12;
  };
  const int dx[4] = {1, 0, -1, 0}, dy[4] = {0, 1, 0, -1};
  const double dth[4] = {0, kPi / 2, kPi, -kPi / 2};
  while (!q.empty()) {
    auto [i, j, s, px, py] = q.front();
    q.pop_front();
    for (const auto& g : goals) {
      if (g[0] == i && g[1] == j && g[2] == s && (px == 1 || cs.u == cg.u) && (py == 1 || cs.v == cg.v)) return true;
    }
    auto push = [&](int a, int b, int c, int d, int e) {
      if (!vox.at(a, b, c)) return;
      auto& flag = seen[key(a, b, c, d, e)];
      if (flag) return;
      flag = 1;
      q.push_back({a, b, c, d, e});
    };
    if (ns > 1) {
      push(i, j, (s + 1) % ns, px, py);
      push(i, j, (s + ns - 1) % ns, px, py);
    }
    if (all_free(i, j)) push(i, j, s, 1, 1);
    for (int d = 0; d < 4; ++d) {
      if (!axis_ok(s, dth[d])) continue;
      push(i + dx[d], j + dy[d], s, dx[d] != 0 ? 1 : px, dy[d] != 0 ? 1 : py);
    }
  }
  return false;
}

/// The 6-connected voxel graph S: face neighbours in x, y (same sector) and theta (same cell).
inline bool reachable_S(const Voxels& vox, const cspace::GridFrame& f, const Pose& start, const Pose& goal) {
  const int n = vox.side, ns = vox.sectors;
  auto key = [&](int i, int j, int s) { return (static_cast<size_t>(s) * n + j) * n + i; };
  std::vector<uint8_t> seen(static_cast<size_t>(n) * n * ns, 0), target(seen.size(), 0);
  for (const auto& v : voxels_holding(vox, f, goal)) target[key(v[0], v[1], v[2])] = 1;
  std::deque<std::array<int, 3>> q;
  for (const auto& v : voxels_holding(vox, f, start)) {
    seen[key(v[0], v[1], v[2])] = 1;
    q.push_back(v);
  }
  while (!q.empty()) {
    const auto [i, j, s] = q.front();
    q.pop_front();
    if (target[key(i, j, s)]) return true;
    const int nb[6][3] = {{i + 1, j, s}, {i - 1, j, s}, {i, j + 1, s}, {i, j - 1, s}, {i, j, (s + 1) % ns}, {i, j, (s + ns - 1) % ns}};
    for (const auto& c : nb) {
      if (!vox.at(c[0], c[1], c[2])) continue;
      auto& flag = seen[key(c[0], c[1], c[2])];
      if (!flag) flag = 1, q.push_back({c[0], c[1], c[2]});
    }
  }
  return false;
}

/// A random configuration inside a random free voxel (or anywhere when the model is empty).
inline Pose random_free_pose(std::mt19937& rng, const Voxels& vox, const cspace::GridFrame& f) {
  std::vector<size_t> free;
  for (size_t k = 0; k < vox.free.size(); ++k) {
    if (vox.free[k]) free.push_back(k);
  }
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  if (free.empty()) return {f.x0 + u01(rng), f.y0 + u01(rng), 0.0};
  const size_t k = free[std::uniform_int_distribution<size_t>(0, free.size() - 1)(rng)];
  const auto i = static_cast<double>(k % static_cast<size_t>(vox.side));
  const auto j = static_cast<double>((k / static_cast<size_t>(vox.side)) % static_cast<size_t>(vox.side));
  const auto s = static_cast<double>(k / (static_cast<size_t>(vox.side) * vox.side));
  const double w = f.sector_width();
  return {f.x_of(i + u01(rng)), f.y_of(j + u01(rng)), mvnplan::wrap_angle((s - 0.5 + u01(rng)) * w)};
}

/// CONTRACT motion rules, checked independently of the library: every step is a rotation in
/// place or a forward drive along the heading; and the path starts and ends where asked.
inline void expect_contract_path(const std::vector<Pose>& poses, const Pose& start, const Pose& goal,
                                 const std::string& what) {
  ASSERT_FALSE(poses.empty()) << what;
  EXPECT_NEAR(poses.front().x, start.x, 1e-9) << what;
  EXPECT_NEAR(poses.front().y, start.y, 1e-9) << what;
  EXPECT_NEAR(mvnplan::wrap_angle(poses.front().theta - start.theta), 0.0, 1e-9) << what;
  EXPECT_NEAR(poses.back().x, goal.x, 1e-9) << what;
  EXPECT_NEAR(poses.back().y, goal.y, 1e-9) << what;
  EXPECT_NEAR(mvnplan::wrap_angle(poses.back().theta - goal.theta), 0.0, 1e-9) << what;
  for (size_t k = 0; k + 1 < poses.size(); ++k) {
    const Pose& a = poses[k];
    const Pose& b = poses[k + 1];
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double dist = std::hypot(dx, dy);
    if (dist <= 1e-9) continue;  // rotation in place
    EXPECT_LE(std::abs(mvnplan::wrap_angle(b.theta - a.theta)), 1e-9) << what << ": turning while driving at " << k;
    const double along = dx * std::cos(a.theta) + dy * std::sin(a.theta);
    const double side = -dx * std::sin(a.theta) + dy * std::cos(a.theta);
    EXPECT_GT(along, 0.0) << what << ": backward at " << k;
    EXPECT_LE(std::abs(side), 1e-9 * (1 + dist)) << what << ": sideways at " << k;
  }
}

inline cspace::GridFrame frame_for(int log2_side, int sectors, double x0, double y0, double r) {
  cspace::GridFrame f;
  f.x0 = x0;
  f.y0 = y0;
  f.resolution = r;
  f.log2_side = log2_side;
  f.sectors = sectors;
  return f;
}

/// The random model of trial `trial` of the shorten and field-guide tests: 16 to 64 cells a side,
/// 8 to 32 sectors, random rectangles or rooms, random or rectangle masks.
struct RandomTrial {
  cspace::BlockedGrid grid;
  std::vector<cspace::SectorMask> masks;
  cspace::GridFrame frame;
};
inline RandomTrial random_trial(std::mt19937& rng, int trial) {
  const int log2_side = 4 + trial % 3;
  const int sectors = 8 << (trial % 3);
  auto grid = trial % 2 == 0 ? random_grid(rng, log2_side, 3 + trial % 3, (1 << log2_side) / 2)
                             : rooms_grid(rng, log2_side, 3, 1, 3 + trial % 3, trial % 4);
  auto masks = trial % 3 == 0 ? random_masks(rng, sectors, 1.0 + trial % 2)
                              : rectangle_masks(sectors, 0.3, 1.2 + 0.2 * (trial % 3), 0.6);
  const auto frame = frame_for(log2_side, sectors, -0.7 + 0.3 * trial, 0.2, 0.05 + 0.025 * (trial % 3));
  return {std::move(grid), std::move(masks), frame};
}

/// One random query on a random_trial model: start and goal free in the brute-force voxels;
/// `who` names it in messages.
struct RandomQuery {
  const cspace::Model& model;
  const ModelCache& cache;
  const cspace::GridFrame& frame;
  Pose start, goal;
  std::string who;
};

/// Calls fn(const RandomQuery&) on `trials` random_trial models, `queries` random pose pairs
/// each (pairs with a pose in no free voxel skipped), drawing from `rng` in that order; stops at
/// the first fatal failure.
template <class Fn>
void for_each_random_query(std::mt19937& rng, int trials, int queries, Fn&& fn) {
  for (int trial = 0; trial < trials; ++trial) {
    const auto [grid, masks, frame] = random_trial(rng, trial);
    const cspace::Model model = cspace::build(grid, masks);
    const ModelCache cache(model, frame);
    const Voxels vox = brute_voxels(grid, masks);
    for (int q = 0; q < queries; ++q) {
      const Pose start = random_free_pose(rng, vox, frame);
      const Pose goal = random_free_pose(rng, vox, frame);
      if (voxels_holding(vox, frame, start).empty() || voxels_holding(vox, frame, goal).empty()) continue;
      fn(RandomQuery{model, cache, frame, start, goal, "trial " + std::to_string(trial) + " query " + std::to_string(q)});
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
}

}  // namespace mvnplan::planners::testing
