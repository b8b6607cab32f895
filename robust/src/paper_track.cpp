// Section 8.3's track check as the paper describes it (paper.hpp): the tangents T1, T2 traced
// through every cell they cross (supercover.hpp), the closing segments Q1, Q2 likewise, and the
// obstacles wholly inside the quadrilateral (Case 3) found from the blocked cells of its
// interior.
#include <algorithm>
#include <cmath>

#include "mvnplan/core/lookup.hpp"
#include "mvnplan/robust/paper.hpp"
#include "mvnplan/robust/track_check.hpp"

namespace mvnplan::robust {
namespace {

using geometry::Vec2;
__extension__ using i128 = __int128;

constexpr int64_t kScale = int64_t{1} << kSupercoverBits;

int64_t floor_cell(int64_t v) { return v >= 0 ? v / kScale : -((-v + kScale - 1) / kScale); }

// The cells of a closed convex quadrilateral over its bounding box: 1 on the boundary (their
// square meets an edge), 2 strictly inside, 0 outside.
struct QuadGrid {
  int64_t i0 = 0, j0 = 0, w = 0, h = 0;
  std::vector<uint8_t> flag;
  std::array<std::vector<GridCell>, 4> edges;  // supercovers of q0 q1 (T2), q1 q2 (Q2), q3 q2 (T1), q3 q0 (Q1)
  [[nodiscard]] bool in(int64_t i, int64_t j) const { return i >= i0 && j >= j0 && i < i0 + w && j < j0 + h; }
  [[nodiscard]] std::size_t at(int64_t i, int64_t j) const {
    return static_cast<std::size_t>((j - j0) * w + (i - i0));
  }
};

QuadGrid quad_grid(const std::array<Vec2, 4>& quad) {
  std::array<FixedPoint, 4> q;
  for (std::size_t k = 0; k < 4; ++k) q[k] = to_fixed(quad[k]);
  QuadGrid g;
  g.edges = {supercover(q[0], q[1]), supercover(q[1], q[2]), supercover(q[3], q[2]), supercover(q[3], q[0])};
  int64_t x0 = q[0].x, x1 = q[0].x, y0 = q[0].y, y1 = q[0].y;
  for (const auto& p : q) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  g.i0 = floor_cell(x0) - 1;
  g.j0 = floor_cell(y0) - 1;
  g.w = floor_cell(x1) + 2 - g.i0;
  g.h = floor_cell(y1) + 2 - g.j0;
  g.flag.assign(static_cast<std::size_t>(g.w * g.h), 0);
  for (const auto& e : g.edges) {
    for (const auto& c : e) {
      if (g.in(c.i, c.j)) g.flag[g.at(c.i, c.j)] = 1;
    }
  }
  // Orientation: counter-clockwise expected; a clockwise one is read backwards.
  i128 area2 = 0;
  for (std::size_t k = 0; k < 4; ++k) {
    const auto& a = q[k];
    const auto& b = q[(k + 1) % 4];
    area2 += static_cast<i128>(a.x) * b.y - static_cast<i128>(b.x) * a.y;
  }
  if (area2 == 0) return g;  // degenerate: no interior
  const int sign = area2 > 0 ? 1 : -1;
  // A cell not on the boundary is wholly inside or wholly outside: its centre decides
  // (doubled coordinates keep the centre on the integer grid).
  for (int64_t j = g.j0; j < g.j0 + g.h; ++j) {
    for (int64_t i = g.i0; i < g.i0 + g.w; ++i) {
      if (g.flag[g.at(i, j)] != 0) continue;
      const i128 cx = static_cast<i128>(2 * i + 1) * kScale, cy = static_cast<i128>(2 * j + 1) * kScale;
      bool inside = true;
      for (std::size_t k = 0; k < 4 && inside; ++k) {
        const auto& a = q[k];
        const auto& b = q[(k + 1) % 4];
        const i128 cr = (static_cast<i128>(b.x - a.x)) * (cy - 2 * static_cast<i128>(a.y)) -
                        (static_cast<i128>(b.y - a.y)) * (cx - 2 * static_cast<i128>(a.x));
        inside = cr * sign > 0;
      }
      if (inside) g.flag[g.at(i, j)] = 2;
    }
  }
  return g;
}

}  // namespace

const char* to_string(PaperCase c) {
  static constexpr std::pair<PaperCase, const char*> kWords[] = {
      {PaperCase::Free, "free"}, {PaperCase::Case1, "case 1"}, {PaperCase::Case2, "case 2"},
      {PaperCase::Case3, "case 3"}, {PaperCase::Ends, "ends"}};
  return word_of(kWords, c);
}

QuadCells quadrilateral_cells(const std::array<Vec2, 4>& quad) {
  const QuadGrid g = quad_grid(quad);
  QuadCells out;
  for (int64_t j = g.j0; j < g.j0 + g.h; ++j) {
    for (int64_t i = g.i0; i < g.i0 + g.w; ++i) {
      const uint8_t f = g.flag[g.at(i, j)];
      if (f == 1) out.boundary.push_back({i, j});
      if (f == 2) out.interior.push_back({i, j});
    }
  }
  return out;
}

PaperTrackCheck check_track_paper(const cspace::Model& model, const cspace::GridFrame& frame, const Track& track,
                                  double theta_lo, double theta_hi) {
  std::array<Vec2, 4> quad;
  for (std::size_t k = 0; k < 4; ++k) quad[k] = frame.to_cells(track.quadrilateral[k]);
  const QuadGrid g = quad_grid(quad);
  PaperTrackCheck out;
  // Blocked cells of the track, each looked up once (-1: not yet).
  std::vector<int8_t> blocked(g.flag.size(), -1);
  const auto is_blocked = [&](int64_t i, int64_t j) {
    int8_t& b = blocked[g.at(i, j)];
    if (b < 0) {
      ++out.cells;
      b = cell_free_for_headings(model, frame, static_cast<int>(i), static_cast<int>(j), theta_lo, theta_hi) ? 0 : 1;
    }
    return b == 1;
  };
  // T2 = edges[0], Q2 = edges[1], T1 = edges[2], Q1 = edges[3]; T1 and T2 from the track's origin.
  const auto trace = [&](const std::vector<GridCell>& e, bool& hit, GridCell& first) {
    for (const auto& c : e) {
      if (is_blocked(c.i, c.j)) {
        if (!hit) first = c;
        hit = true;
        return;
      }
    }
  };
  trace(g.edges[2], out.t1_hit, out.t1_first);
  trace(g.edges[0], out.t2_hit, out.t2_first);
  GridCell unused{};
  trace(g.edges[1], out.q_hit, unused);
  if (!out.q_hit) trace(g.edges[3], out.q_hit, unused);
  // Every blocked cell of the track, and the 8-connected obstacles among them.
  for (int64_t j = g.j0; j < g.j0 + g.h; ++j) {
    for (int64_t i = g.i0; i < g.i0 + g.w; ++i) {
      if (g.flag[g.at(i, j)] != 0 && is_blocked(i, j)) out.blocked.push_back({i, j});
    }
  }
  std::vector<uint8_t> seen(g.flag.size(), 0);
  for (const auto& start : out.blocked) {
    if (seen[g.at(start.i, start.j)] != 0) continue;
    std::vector<GridCell> comp{start}, stack{start};
    seen[g.at(start.i, start.j)] = 1;
    bool touches_boundary = false;
    while (!stack.empty()) {
      const GridCell c = stack.back();
      stack.pop_back();
      touches_boundary = touches_boundary || g.flag[g.at(c.i, c.j)] == 1;
      for (int64_t dj = -1; dj <= 1; ++dj) {
        for (int64_t di = -1; di <= 1; ++di) {
          const int64_t ni = c.i + di, nj = c.j + dj;
          if (!g.in(ni, nj) || g.flag[g.at(ni, nj)] == 0 || seen[g.at(ni, nj)] != 0 || !is_blocked(ni, nj)) continue;
          seen[g.at(ni, nj)] = 1;
          comp.push_back({ni, nj});
          stack.push_back({ni, nj});
        }
      }
    }
    // Case 3: all of the obstacle's cells (so all its contour cells) strictly inside.
    if (!touches_boundary) out.inside.push_back(std::move(comp));
  }
  if (out.t1_hit && out.t2_hit) {
    out.result = PaperCase::Case2;
  } else if (out.t1_hit || out.t2_hit) {
    out.result = PaperCase::Case1;
  } else if (!out.inside.empty()) {
    out.result = PaperCase::Case3;
  } else if (!out.blocked.empty()) {
    out.result = PaperCase::Ends;
  }
  return out;
}

}  // namespace mvnplan::robust
