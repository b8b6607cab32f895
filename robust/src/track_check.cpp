#include "mvnplan/core/lookup.hpp"
#include "mvnplan/robust/track_check.hpp"

#include <algorithm>
#include <cmath>

#include "mvnplan/geometry/convex.hpp"
#include "mvnplan/mvn/create.hpp"

namespace mvnplan::robust {
namespace {

using geometry::Vec2;

// The closed unit square of cell (i, j) (in cell coordinates) meets the convex polygon.
bool square_meets(const std::vector<Vec2>& poly, int i, int j) {
  const Vec2 box[4] = {{double(i), double(j)}, {i + 1.0, double(j)}, {i + 1.0, j + 1.0}, {double(i), j + 1.0}};
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (Vec2 v : poly) x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
  constexpr double eps = 1e-9;  // conservative: near-touching counts as meeting
  if (x1 < i - eps || x0 > i + 1 + eps || y1 < j - eps || y0 > j + 1 + eps) return false;
  for (size_t k = 0; k < poly.size(); ++k) {
    const Vec2 a = poly[k], b = poly[(k + 1) % poly.size()];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    if (len == 0) continue;
    bool all_outside = true;
    for (Vec2 c : box) all_outside = all_outside && geometry::cross(a, b, c) / len < -eps;
    if (all_outside) return false;
  }
  return true;
}

}  // namespace

const char* to_string(TrackCase c) {
  static constexpr std::pair<TrackCase, const char*> kWords[] = {
      {TrackCase::Free, "free"}, {TrackCase::OneSide, "case 1"}, {TrackCase::BothSides, "case 2"},
      {TrackCase::Inside, "case 3"}};
  return word_of(kWords, c);
}

bool cell_free_for_headings(const cspace::Model& model, const cspace::GridFrame& frame, int i, int j, double theta_lo,
                            double theta_hi) {
  if (i < 0 || j < 0 || i >= frame.side() || j >= frame.side()) return false;
  const int n = frame.sectors;
  const double w = frame.sector_width();
  // Every sector whose closed interval meets [theta_lo, theta_hi] (a boundary heading belongs
  // to both neighbours; the small slack keeps this a superset).
  const auto s_lo = static_cast<int64_t>(std::floor((theta_lo + w / 2) / w - 1e-9));
  const auto s_hi = static_cast<int64_t>(std::floor((theta_hi + w / 2) / w + 1e-9));
  const auto column = [&](int64_t a, int64_t b) {  // sectors a..b inside [0, n)
    const auto lo = static_cast<uint32_t>(a), hi = static_cast<uint32_t>(b);
    const mvn::Box box{{static_cast<uint32_t>(i), static_cast<uint32_t>(j), lo}, {static_cast<uint32_t>(i), static_cast<uint32_t>(j), hi}};
    uint64_t covered = 0;
    for (const mvn::Code& q : mvn::create_codes(model.space, box)) {
      model.tree.for_each_intersecting(q, [&](const mvn::Code& c, mvn::MvnTree::Value) { covered += mvn::intersection(c, q)->cardinality(); });
    }
    return covered == static_cast<uint64_t>(hi - lo + 1);
  };
  if (s_hi - s_lo + 1 >= n) return column(0, n - 1);
  const int64_t a = ((s_lo % n) + n) % n, b = a + (s_hi - s_lo);
  if (b < n) return column(a, b);
  return column(a, n - 1) && column(0, b - n);
}

SectorLookup::SectorLookup(const cspace::Model& model, const cspace::GridFrame& frame)
    : model_(model), frame_(frame), words_(static_cast<std::size_t>((frame.sectors + 63) / 64)) {}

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
        const auto both = mvn::intersection(c, q);
        if (!both) return;
        for (uint32_t s = 0; s <= top; ++s) {
          if (both->contains({ui, uj, s})) m[s / 64] |= uint64_t{1} << (s % 64);
        }
      });
    }
  }
  return bits_.data() + it->second;
}

bool SectorLookup::free_for_headings(int i, int j, double theta_lo, double theta_hi) {
  if (i < 0 || j < 0 || i >= frame_.side() || j >= frame_.side()) return false;
  const int n = frame_.sectors;
  const double w = frame_.sector_width();
  // Every sector whose closed interval meets [theta_lo, theta_hi], as cell_free_for_headings.
  const auto s_lo = static_cast<int64_t>(std::floor((theta_lo + w / 2) / w - 1e-9));
  const auto s_hi = static_cast<int64_t>(std::floor((theta_hi + w / 2) / w + 1e-9));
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
  std::vector<Vec2> cells;
  for (Vec2 p : region) cells.push_back(frame.to_cells(p));
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (Vec2 v : cells) x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
  for (int j = static_cast<int>(std::floor(y0)) - 1; j <= static_cast<int>(std::floor(y1)) + 1; ++j) {
    for (int i = static_cast<int>(std::floor(x0)) - 1; i <= static_cast<int>(std::floor(x1)) + 1; ++i) {
      if (!square_meets(cells, i, j)) continue;
      if (!lookup.free_for_headings(i, j, theta_lo, theta_hi)) out.blocked_cells.emplace_back(i, j);
    }
  }
  out.region_free = out.blocked_cells.empty();
  // Ray tracing of T1 and T2 (sampled at a quarter cell: every cell the segment crosses is met).
  const auto trace = [&](const std::array<Vec2, 2>& t, bool& hit, double& first, Vec2& point) {
    const Vec2 a = frame.to_cells(t[0]), b = frame.to_cells(t[1]);
    const int steps = std::max(1, static_cast<int>(std::ceil(4 * std::hypot(b.x - a.x, b.y - a.y))));
    for (int s = 0; s <= steps; ++s) {
      const double u = static_cast<double>(s) / steps;
      const int i = static_cast<int>(std::floor(a.x + u * (b.x - a.x))), j = static_cast<int>(std::floor(a.y + u * (b.y - a.y)));
      if (!lookup.free_for_headings(i, j, theta_lo, theta_hi)) {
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

}  // namespace mvnplan::robust
