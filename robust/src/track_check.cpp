#include "mvnplan/core/lookup.hpp"
#include "mvnplan/robust/track_check.hpp"

#include <algorithm>
#include <cmath>

#include "mvnplan/mvn/create.hpp"

namespace mvnplan::robust {
namespace {

using geometry::Vec2;

}  // namespace

const char* to_string(TrackCase c) {
  static constexpr std::pair<TrackCase, const char*> kWords[] = {
      {TrackCase::Free, "free"}, {TrackCase::OneSide, "case 1"}, {TrackCase::BothSides, "case 2"},
      {TrackCase::Inside, "case 3"}};
  return word_of(kWords, c);
}

SectorLookup::SectorLookup(const cspace::Model& model, const cspace::GridFrame& frame)
    : model_(model), frame_(frame), words_(static_cast<std::size_t>((frame.sectors + 63) / 64)) {}
SectorLookup::SectorLookup(const planners::ModelCache& cache)
    : model_(cache.model()), frame_(cache.frame()), cache_(&cache),
      words_(static_cast<std::size_t>((cache.frame().sectors + 63) / 64)) {}

const uint64_t* SectorLookup::mask(int i, int j) {
  const uint64_t key = static_cast<uint64_t>(static_cast<uint32_t>(i)) << 32 | static_cast<uint32_t>(j);
  const auto [it, added] = offset_.try_emplace(key, bits_.size());
  if (added) {
    bits_.resize(bits_.size() + words_, 0);
    uint64_t* m = bits_.data() + it->second;
    const auto ui = static_cast<uint32_t>(i), uj = static_cast<uint32_t>(j);
    const auto top = static_cast<uint32_t>(frame_.sectors - 1);
    const mvn::Box column{{ui, uj, 0}, {ui, uj, top}};
    for (const mvn::Code& q : mvn::create_codes(model_.space, column)) {
      model_.tree.for_each_intersecting(q, [&](const mvn::Code& c, mvn::MvnTree::Value) {
        // Codes are dyadic boxes: the common part holds the cell for the sectors of its
        // heading range.
        const auto both = mvn::intersection(c, q);
        if (!both) return;
        for (uint32_t s = both->min(2); s <= std::min(both->max(2), top); ++s) m[s / 64] |= uint64_t{1} << (s % 64);
      });
    }
  }
  return bits_.data() + it->second;
}

std::pair<int64_t, int64_t> SectorLookup::sectors_touching(double theta_lo, double theta_hi) const {
  // Every sector whose closed interval meets [theta_lo, theta_hi] (a boundary heading belongs
  // to both neighbours; the small slack keeps this a superset).
  const double w = frame_.sector_width();
  return {static_cast<int64_t>(std::floor((theta_lo + w / 2) / w - 1e-9)),
          static_cast<int64_t>(std::floor((theta_hi + w / 2) / w + 1e-9))};
}

bool SectorLookup::free_for_headings(int i, int j, double theta_lo, double theta_hi) {
  const auto [s_lo, s_hi] = sectors_touching(theta_lo, theta_hi);
  return free_for_sectors(i, j, s_lo, s_hi);
}

void SectorLookup::blocked_in_row(int j, int i0, int i1, int64_t s_lo, int64_t s_hi,
                                  std::vector<std::pair<int, int>>& blocked) {
  if (cache_) {
    cache_->blocked_in_row(j, i0, i1, s_lo, s_hi, blocked);
    return;
  }
  for (int i = i0; i <= i1; ++i) {
    if (!free_for_sectors(i, j, s_lo, s_hi)) blocked.emplace_back(i, j);
  }
}

bool SectorLookup::free_for_sectors(int i, int j, int64_t s_lo, int64_t s_hi) {
  if (i < 0 || j < 0 || i >= frame_.side() || j >= frame_.side()) return false;
  if (cache_) return cache_->sectors_free(i, j, s_lo, s_hi);
  const int n = frame_.sectors;
  const uint64_t* m = mask(i, j);
  const auto all_set = [&](int64_t a, int64_t b) {
    for (int64_t s = a; s <= b; ++s) {
      if (!(m[s / 64] >> (s % 64) & 1)) return false;
    }
    return true;
  };
  if (s_hi - s_lo + 1 >= n) return all_set(0, n - 1);
  const int64_t a = ((s_lo % n) + n) % n, b = a + (s_hi - s_lo);
  if (b < n) return all_set(a, b);
  return all_set(a, n - 1) && all_set(0, b - n);
}

TrackCheck check_track_on_model(const cspace::Model& model, const cspace::GridFrame& frame,
                                const std::vector<Vec2>& region, const std::array<Vec2, 2>& t1,
                                const std::array<Vec2, 2>& t2, double theta_lo, double theta_hi) {
  SectorLookup lookup(model, frame);
  return check_track_on_model(lookup, region, t1, t2, theta_lo, theta_hi);
}

TrackCheck check_track_on_model(SectorLookup& lookup, const std::vector<Vec2>& region, const std::array<Vec2, 2>& t1,
                                const std::array<Vec2, 2>& t2, double theta_lo, double theta_hi) {
  const cspace::GridFrame& frame = lookup.frame();
  TrackCheck out;
  const auto [s_lo, s_hi] = lookup.sectors_touching(theta_lo, theta_hi);
  std::vector<Vec2> cells;
  cells.reserve(region.size());
  for (Vec2 p : region) cells.push_back(frame.to_cells(p));
  double y0 = 1e300, y1 = -1e300;
  for (Vec2 v : cells) y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
  // Row by row: the closed cells of row j that meet the convex region are those whose x-range
  // meets the x-extent of the region's part in the row's strip [j, j + 1] (each cell spans the
  // strip's height): the extent of the vertices inside the strip and of the edges' crossings
  // of its two lines, gathered edge by edge over the rows each edge spans. Near-touching counts
  // as meeting (the slack eps), as a superset.
  constexpr double eps = 1e-9;
  const int row0 = static_cast<int>(std::floor(y0 - eps)), row1 = static_cast<int>(std::floor(y1 + eps));
  std::vector<std::pair<double, double>> extent(static_cast<std::size_t>(row1 - row0 + 1), {1e300, -1e300});
  const auto extend = [&](int j, double x) {
    if (j < row0 || j > row1) return;
    auto& [lo, hi] = extent[static_cast<std::size_t>(j - row0)];
    lo = std::min(lo, x), hi = std::max(hi, x);
  };
  const std::size_t n = cells.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 a = cells[k], b = cells[(k + 1) % n];
    // Vertex a is in the strips [j - eps, j + 1 + eps] holding its y.
    for (int j = static_cast<int>(std::floor(a.y - 1 - eps)); j <= static_cast<int>(std::floor(a.y + eps)); ++j) {
      if (a.y >= j - eps && a.y <= j + 1 + eps) extend(j, a.x);
    }
    // The edge's crossings of the lines y = j - eps (row j's lower line) and y = j + 1 + eps
    // (its upper line).
    const double ylo = std::min(a.y, b.y), yhi = std::max(a.y, b.y);
    for (int j = static_cast<int>(std::floor(ylo - 1 - eps)); j <= static_cast<int>(std::floor(yhi + eps)) + 1; ++j) {
      for (const double bound : {j - eps, j + 1 + eps}) {
        if ((a.y < bound) != (b.y < bound)) extend(j, a.x + (bound - a.y) / (b.y - a.y) * (b.x - a.x));
      }
    }
  }
  for (int j = row0; j <= row1; ++j) {
    const auto [x0, x1] = extent[static_cast<std::size_t>(j - row0)];
    if (x0 > x1) continue;
    lookup.blocked_in_row(j, static_cast<int>(std::ceil(x0 - eps - 1)), static_cast<int>(std::floor(x1 + eps)), s_lo, s_hi,
                          out.blocked_cells);
  }
  out.region_free = out.blocked_cells.empty();
  // Ray tracing of T1 and T2 (sampled at a quarter cell: every cell the segment crosses is met;
  // each cell asked once).
  const auto trace = [&](const std::array<Vec2, 2>& t, bool& hit, double& first, Vec2& point) {
    const Vec2 a = frame.to_cells(t[0]), b = frame.to_cells(t[1]);
    const int steps = std::max(1, static_cast<int>(std::ceil(4 * std::hypot(b.x - a.x, b.y - a.y))));
    int last_i = 0, last_j = 0;
    for (int s = 0; s <= steps; ++s) {
      const double u = static_cast<double>(s) / steps;
      const int i = static_cast<int>(std::floor(a.x + u * (b.x - a.x))), j = static_cast<int>(std::floor(a.y + u * (b.y - a.y)));
      if (s > 0 && i == last_i && j == last_j) continue;
      last_i = i, last_j = j;
      if (!lookup.free_for_sectors(i, j, s_lo, s_hi)) {
        hit = true;
        first = u;
        point = {frame.x_of(i + 0.5), frame.y_of(j + 0.5)};
        return;
      }
    }
  };
  trace(t1, out.t1_hit, out.t1_first, out.t1_point);
  trace(t2, out.t2_hit, out.t2_first, out.t2_point);
  if (out.t1_hit && out.t2_hit) {
    out.result = TrackCase::BothSides;
  } else if (out.t1_hit || out.t2_hit) {
    out.result = TrackCase::OneSide;
  } else if (!out.region_free) {
    out.result = TrackCase::Inside;
  }
  return out;
}

bool cell_free_for_headings(const cspace::Model& model, const cspace::GridFrame& frame, int i, int j, double theta_lo,
                            double theta_hi) {
  SectorLookup lookup(model, frame);
  return lookup.free_for_headings(i, j, theta_lo, theta_hi);
}

}  // namespace mvnplan::robust
