// Sector masks for tests that build configuration spaces without real robots: the cell mask
// D_s (docs/cspace.md) of a convex shape containing the origin, decided in double precision
// (a test input generator; geometry/ decides real masks exactly).
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "mvnplan/cspace/cspace.hpp"
#include "mvnplan/geometry/convex.hpp"

namespace mvnplan::testing {

using geometry::Vec2;

// Positive-area overlap of a convex polygon and an axis-aligned box (separating axes).
inline bool overlaps(const std::vector<Vec2>& poly, double x0, double x1, double y0, double y1) {
  double px0 = 1e300, px1 = -1e300, py0 = 1e300, py1 = -1e300;
  for (Vec2 v : poly) {
    px0 = std::min(px0, v.x), px1 = std::max(px1, v.x), py0 = std::min(py0, v.y), py1 = std::max(py1, v.y);
  }
  if (px1 <= x0 || px0 >= x1 || py1 <= y0 || py0 >= y1) return false;
  const Vec2 box[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
    bool all_outside = true;
    for (Vec2 c : box) all_outside = all_outside && geometry::cross(a, b, c) <= 0;
    if (all_outside) return false;
  }
  return true;
}

// The cell mask of a convex hull containing the origin: the offsets (a, b) whose open 2-cell
// square centred at (a, b) the hull meets.
inline cspace::SectorMask mask_of(const std::vector<Vec2>& h) {
  double reach = 0;
  for (Vec2 v : h) reach = std::max({reach, std::abs(v.x), std::abs(v.y)});
  const int r = static_cast<int>(std::ceil(reach)) + 2;
  cspace::SectorMask m;
  m.b_min = 1 << 30;
  for (int b = -r; b <= r; ++b) {
    int lo = 1 << 30, hi = -(1 << 30);
    for (int a = -r; a <= r; ++a) {
      if (overlaps(h, a - 1.0, a + 1.0, b - 1.0, b + 1.0)) lo = std::min(lo, a), hi = std::max(hi, a);
    }
    if (lo > hi) continue;
    if (m.b_min == (1 << 30)) m.b_min = b;
    m.rows.emplace_back(lo, hi);
  }
  return m;
}

// The mask of a random convex shape containing the origin.
inline cspace::SectorMask random_mask(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  std::vector<Vec2> pts{{0, 0}};
  for (int i = 0; i < 6; ++i) pts.push_back({u(rng), 0.5 * u(rng)});
  return mask_of(geometry::convex_hull(pts));
}

// One random mask per sector (unrelated sectors).
inline std::vector<cspace::SectorMask> random_masks(std::mt19937& rng, int sectors, double scale) {
  std::vector<cspace::SectorMask> masks;
  for (int s = 0; s < sectors; ++s) masks.push_back(random_mask(rng, scale));
  return masks;
}

}  // namespace mvnplan::testing
