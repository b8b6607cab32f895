// The exact oracles (CGAL). See exact.hpp for what is decided and how.
#include "mvnplan/validation/exact.hpp"

#include "mvnplan/core/angle.hpp"
#include "mvnplan/geometry/convex.hpp"

#include <CGAL/Partition_traits_2.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/partition_2.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>

#include "map_impl.hpp"

namespace mvnplan::validation {

using geometry::Pose;
using geometry::Vec2;
namespace gd = geometry::detail;

namespace {

constexpr double kPushRelative = 1e-9;  // outward push of every enclosing point
constexpr double kPushAbsolute = 1e-12;
constexpr double kTolerance = 1e-7;  // double gaps within this are decided exactly

using geometry::cross;

struct Piece {
  std::vector<Vec2> vertices;  // convex, counter-clockwise
  gd::ExactPolygon exact;
  double x0, y0, x1, y1;  // bounding box
};

enum class Gap { Separated, Overlapping, Unclear };

// |(x, y)| by the square root (std::hypot guards against overflow, which map coordinates never
// reach, at several times the cost; the two differ by an ulp or so, far below the tolerance).
inline double length(double x, double y) { return std::sqrt(x * x + y * y); }

// Separating axes in double precision, with the tolerance scaled to the coordinates.
Gap double_sat(const std::vector<Vec2>& a, const std::vector<Vec2>& b, double scale) {
  bool unclear = false;
  const auto axes = [&](const std::vector<Vec2>& p, const std::vector<Vec2>& q) {
    for (size_t i = 0; i < p.size(); ++i) {
      const Vec2 u = p[i], v = p[(i + 1) % p.size()];
      const double len = length(v.x - u.x, v.y - u.y);
      if (len == 0) continue;
      // Signed distances of q's vertices to the left of edge uv (p's interior side).
      double most_left = -1e300;
      for (const Vec2& w : q) most_left = std::max(most_left, cross(u, v, w) / len);
      if (most_left < -kTolerance * scale) return Gap::Separated;
      if (most_left <= kTolerance * scale) unclear = true;
    }
    return Gap::Overlapping;
  };
  if (axes(a, b) == Gap::Separated || axes(b, a) == Gap::Separated) return Gap::Separated;
  return unclear ? Gap::Unclear : Gap::Overlapping;
}

// Exact: two convex polygons overlap with positive area iff no edge line of either weakly
// separates them.
bool exact_overlap(const gd::ExactPolygon& a, const gd::ExactPolygon& b) {
  const auto separated_by = [](const gd::ExactPolygon& p, const gd::ExactPolygon& q) {
    for (auto e = p.edges_begin(); e != p.edges_end(); ++e) {
      bool all_right = true;
      for (auto v = q.vertices_begin(); v != q.vertices_end() && all_right; ++v) {
        all_right = CGAL::orientation(e->source(), e->target(), *v) != CGAL::LEFT_TURN;
      }
      if (all_right) return true;
    }
    return false;
  };
  return !separated_by(a, b) && !separated_by(b, a);
}

gd::ExactPolygon exact_hull(const std::vector<Vec2>& points) {
  std::vector<gd::ExactPoint> exact;
  exact.reserve(points.size());
  for (const Vec2& p : points) exact.push_back(gd::exact_binary(p));
  std::vector<gd::ExactPoint> hull;
  CGAL::convex_hull_2(exact.begin(), exact.end(), std::back_inserter(hull));
  return gd::ExactPolygon(hull.begin(), hull.end());
}

}  // namespace

struct ExactWorld::Impl {
  WorldOptions options;
  std::vector<Vec2> footprint;
  std::vector<double> radius, phase;  // polar form of the footprint vertices
  double max_radius = 0;
  geometry::Bounds bounds;
  gd::ExactBox exact_bounds;
  std::vector<Piece> pieces;
  // A uniform bucket grid over the bounds, each bucket listing the pieces it meets.
  int buckets = 1;
  double bx = 1, by = 1;
  std::vector<std::vector<uint32_t>> bucket;
  double scale = 1;
  mutable std::atomic<uint64_t> fallbacks{0};
  // The clearance grid, a fast path in front of the separating-axis tests: cells that an
  // obstacle piece's bounding box (grown by the tolerance) or the outside of the bounds touches,
  // as a summed-area table, so that "does any touched cell meet this rectangle" takes O(1).
  double clear_h = 1, clear_x0 = 0, clear_y0 = 0;
  int clear_nx = 0, clear_ny = 0;
  std::vector<uint32_t> touched_sum;  // (nx + 1) x (ny + 1), row-major
  // A lower bound of the distance from any point of a cell to any touched cell (so to every
  // obstacle and to the outside of the bounds): h (d - sqrt 2), d the Euclidean distance in
  // cells between the cell's centre and the nearest touched cell's centre.
  std::vector<float> clear_distance;  // nx x ny, row-major
  // Discs covering the footprint (robot frame): its bounding box cut along the longer side into
  // slabs, one disc of radius disc_radius around each slab's centre.
  std::vector<Vec2> disc_centres;
  double disc_radius = 0;
  double box_x0 = 0, box_x1 = 0, box_y0 = 0, box_y1 = 0;  // the footprint's box (robot frame)
  // Mitre vectors of the footprint (robot frame): vertex i + g mitre[i] is the vertex of the
  // footprint's edges each moved outward by g, a convex polygon holding every point within g of
  // the footprint. Empty when the footprint has no area.
  std::vector<Vec2> mitre;
  bool ccw = true;  // the footprint's vertices counter-clockwise (set with the mitres)
  // Where the clearance grid is coarse (clear_h > kFineAbove): lower bounds of the distance on
  // cells kFinePerCell times finer, each made when first asked (distance_near at the fine cell's
  // centre, less its half-diagonal), in tiles of kFineTile x kFineTile cells allocated on demand.
  // The Monte Carlo's runs pass the same places again and again: each fine cell is measured once.
  // Safe to fill from several threads (a value is made again at worst, always the same one).
  static constexpr double kFineAbove = 0.02;
  static constexpr int kFinePerCell = 8, kFineTile = 32;
  double fine_h = 0;
  int fine_nx = 0, fine_ny = 0, fine_tiles_x = 0;
  mutable std::vector<std::atomic<std::atomic<float>*>> fine_tiles;
  // At most this many tiles (4 KiB each: 64 MiB); beyond, the bound is measured without caching.
  static constexpr int kMaxFineTiles = 16384;
  mutable std::atomic<int> fine_tiles_made{0};

  ~Impl() {
    for (auto& t : fine_tiles) delete[] t.load(std::memory_order_relaxed);
  }

  Impl(const geometry::Map& map, const geometry::Robot& robot, WorldOptions opts) : options(opts) {
    footprint = robot.footprint();
    for (const Vec2& v : footprint) {
      radius.push_back(std::hypot(v.x, v.y));
      max_radius = std::max(max_radius, radius.back());
      phase.push_back(std::atan2(v.y, v.x));
    }
    const gd::MapImpl& m = map.impl();
    bounds = m.bounds;
    exact_bounds = m.exact_bounds;
    scale = std::max({1.0, std::abs(bounds.xmin), std::abs(bounds.xmax), std::abs(bounds.ymin), std::abs(bounds.ymax)});
    using Traits = CGAL::Partition_traits_2<gd::Kernel>;
    for (const gd::ExactPolygon& poly : m.exact_obstacles()) {
      std::vector<gd::ExactPolygon> convex;
      if (poly.is_convex()) {
        convex.push_back(poly);
      } else {
        std::vector<Traits::Polygon_2> parts;
        CGAL::approx_convex_partition_2(poly.vertices_begin(), poly.vertices_end(), std::back_inserter(parts),
                                        Traits());
        for (const auto& part : parts) convex.emplace_back(part.vertices_begin(), part.vertices_end());
      }
      for (auto& c : convex) {
        if (c.orientation() == CGAL::CLOCKWISE) c.reverse_orientation();
        Piece piece;
        piece.exact = c;
        piece.x0 = piece.y0 = 1e300;
        piece.x1 = piece.y1 = -1e300;
        for (auto v = c.vertices_begin(); v != c.vertices_end(); ++v) {
          const Vec2 d{CGAL::to_double(v->x()), CGAL::to_double(v->y())};
          piece.vertices.push_back(d);
          piece.x0 = std::min(piece.x0, d.x), piece.x1 = std::max(piece.x1, d.x);
          piece.y0 = std::min(piece.y0, d.y), piece.y1 = std::max(piece.y1, d.y);
        }
        pieces.push_back(std::move(piece));
      }
    }
    buckets = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(pieces.size()) / 2.0)), 1, 256);
    bx = std::max(bounds.width(), 1e-9) / buckets;
    by = std::max(bounds.height(), 1e-9) / buckets;
    bucket.assign(static_cast<size_t>(buckets * buckets), {});
    for (uint32_t i = 0; i < pieces.size(); ++i) {
      const Piece& p = pieces[i];
      for (int j = bucket_y(p.y0); j <= bucket_y(p.y1); ++j) {
        for (int k = bucket_x(p.x0); k <= bucket_x(p.x1); ++k) bucket[static_cast<size_t>(j * buckets + k)].push_back(i);
      }
    }
    build_clearance();
    build_discs();
    build_mitres();
    piece_hull(0, zero_hull);
  }
  std::vector<Vec2> zero_hull;  // piece_hull(0): the footprint's enclosure at heading 0

  // The hull of the convex polygon q (the footprint's vertex order) and q + (tx, ty), in linear
  // time: q's vertices counter-clockwise, those of its edges facing away from t kept, those of
  // the edges facing t moved by t (both copies of a vertex where the two chains meet).
  void sweep_polygon(const std::vector<Vec2>& q, double tx, double ty, std::vector<Vec2>& out) const {
    sweep_polygon(q, ccw, tx, ty, out);
  }
  static void sweep_polygon(const std::vector<Vec2>& q, bool q_ccw, double tx, double ty, std::vector<Vec2>& out) {
    const std::size_t n = q.size();
    const auto at = [&](std::size_t k) -> const Vec2& { return q[q_ccw ? k % n : n - 1 - k % n]; };
    const auto faces_t = [&](std::size_t k) {  // edge k -> k + 1, its outward normal (ey, -ex)
      const Vec2 &a = at(k), &b = at(k + 1);
      return (b.y - a.y) * tx - (b.x - a.x) * ty > 0;
    };
    out.clear();
    bool in = faces_t(n - 1);
    for (std::size_t k = 0; k < n; ++k) {
      const bool next = faces_t(k);
      const Vec2& v = at(k);
      if (in != next && !in) out.push_back(v);
      out.push_back(in || next ? Vec2{v.x + tx, v.y + ty} : v);
      if (in != next && in) out.push_back(v);
      in = next;
    }
  }

  void build_mitres() {
    const std::size_t n = footprint.size();
    double area2 = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 &p = footprint[i], &q = footprint[(i + 1) % n];
      area2 += p.x * q.y - q.x * p.y;
    }
    if (n < 3 || std::abs(area2) < 1e-12) return;
    const double side = area2 > 0 ? 1.0 : -1.0;  // outward normal of edge e: side * (e.y, -e.x)
    ccw = area2 > 0;
    const auto normal = [&](const Vec2& from, const Vec2& to) {
      const double ex = to.x - from.x, ey = to.y - from.y, len = std::hypot(ex, ey);
      return len > 0 ? Vec2{side * ey / len, -side * ex / len} : Vec2{0, 0};
    };
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 n1 = normal(footprint[(i + n - 1) % n], footprint[i]), n2 = normal(footprint[i], footprint[(i + 1) % n]);
      const double c = 1 + n1.x * n2.x + n1.y * n2.y;
      if ((n1.x == 0 && n1.y == 0) || (n2.x == 0 && n2.y == 0) || c < 1e-3) {
        mitre.clear();
        return;
      }
      // Relative 1e-9 longer: rounding cannot pull the moved edges inward.
      mitre.push_back({(n1.x + n2.x) / c * (1 + 1e-9), (n1.y + n2.y) / c * (1 + 1e-9)});
    }
  }

  void build_discs() {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const Vec2& v : footprint) x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
    box_x0 = x0, box_x1 = x1, box_y0 = y0, box_y1 = y1;
    const double w = x1 - x0, h = y1 - y0;
    const bool along_x = w >= h;
    const double longer = along_x ? w : h, shorter = along_x ? h : w;
    const int slabs = std::clamp(static_cast<int>(std::ceil(2 * longer / std::max(shorter, 1e-9))), 1, 8);
    const double slab = longer / slabs;
    disc_radius = 0.5 * std::hypot(slab, shorter) * (1 + 1e-12) + kPushAbsolute;
    for (int k = 0; k < slabs; ++k) {
      const double c = (along_x ? x0 : y0) + slab * (k + 0.5);
      disc_centres.push_back(along_x ? Vec2{c, (y0 + y1) / 2} : Vec2{(x0 + x1) / 2, c});
    }
  }

  // The distance lower bound at a point (0 outside the grid's inner cells).
  double distance_at(double x, double y) const {
    return clear_distance[static_cast<size_t>(clear_cell_y(y)) * static_cast<size_t>(clear_nx) +
                          static_cast<size_t>(clear_cell_x(x))];
  }

  // A lower bound of the distance from (x, y) to every obstacle piece and to the outside of the
  // bounds, from the pieces themselves (point to convex polygon), capped at `cap`: finer than the
  // clearance grid where its cells are coarse. 0 inside a piece or outside the bounds.
  double distance_near(double x, double y, double cap) const {
    double best = std::min({cap, x - bounds.xmin, bounds.xmax - x, y - bounds.ymin, bounds.ymax - y});
    if (best <= 0) return 0;
    for (int j = bucket_y(y - best); j <= bucket_y(y + best); ++j) {
      for (int i = bucket_x(x - best); i <= bucket_x(x + best); ++i) {
        for (uint32_t id : bucket[static_cast<size_t>(j * buckets + i)]) {
          const Piece& p = pieces[id];
          const double bx0 = std::max({p.x0 - x, 0.0, x - p.x1}), by0 = std::max({p.y0 - y, 0.0, y - p.y1});
          if (bx0 * bx0 + by0 * by0 >= best * best) continue;  // its box is no nearer
          bool inside = true;
          double d2 = 1e300;
          const std::size_t n = p.vertices.size();
          for (std::size_t k = 0; k < n; ++k) {
            const Vec2 a = p.vertices[k], b = p.vertices[(k + 1) % n];
            const double ex = b.x - a.x, ey = b.y - a.y, px = x - a.x, py = y - a.y;
            if (ex * py - ey * px < 0) inside = false;  // right of a counter-clockwise edge
            const double len2 = ex * ex + ey * ey;
            const double t = len2 > 0 ? std::clamp((px * ex + py * ey) / len2, 0.0, 1.0) : 0.0;
            d2 = std::min(d2, (px - t * ex) * (px - t * ex) + (py - t * ey) * (py - t * ey));
          }
          if (inside) return 0;
          best = std::min(best, std::sqrt(d2));
        }
      }
    }
    // Rounding of the double arithmetic, far below the tolerance.
    return std::max(0.0, best - kTolerance * scale);
  }

  // A lower bound of the distance from (x, y) to every obstacle piece and to the outside of the
  // bounds: the clearance grid's, raised where the fine cells' (above) say more.
  double fine_distance(double x, double y) const {
    const double grid = distance_at(x, y);
    const double fx = std::floor((x - clear_x0) / fine_h), fy = std::floor((y - clear_y0) / fine_h);
    if (!(fx >= 0 && fy >= 0 && fx < fine_nx && fy < fine_ny)) return grid;
    const int i = static_cast<int>(fx), j = static_cast<int>(fy);
    std::atomic<std::atomic<float>*>& slot =
        fine_tiles[static_cast<size_t>(j / kFineTile) * static_cast<size_t>(fine_tiles_x) + static_cast<size_t>(i / kFineTile)];
    std::atomic<float>* tile = slot.load(std::memory_order_acquire);
    if (!tile && fine_tiles_made.load(std::memory_order_relaxed) >= kMaxFineTiles) {
      return std::max(grid, distance_near(x, y, grid + 1.0));  // the budget spent: measured here
    }
    if (!tile) {
      auto* made = new std::atomic<float>[kFineTile * kFineTile];
      for (int k = 0; k < kFineTile * kFineTile; ++k) made[k].store(-1.0F, std::memory_order_relaxed);
      if (slot.compare_exchange_strong(tile, made, std::memory_order_acq_rel)) {
        tile = made;
        fine_tiles_made.fetch_add(1, std::memory_order_relaxed);
      } else {
        delete[] made;  // another thread's tile is in place (tile now points to it)
      }
    }
    std::atomic<float>& cell = tile[(j % kFineTile) * kFineTile + i % kFineTile];
    float v = cell.load(std::memory_order_relaxed);
    if (v < 0) {
      const double cx = clear_x0 + (fx + 0.5) * fine_h, cy = clear_y0 + (fy + 0.5) * fine_h;
      // Every point of the cell lies within the half-diagonal of its centre (distances are
      // 1-Lipschitz); rounded down to float.
      const double lb = (distance_near(cx, cy, distance_at(cx, cy) + 1.0) - fine_h * std::numbers::sqrt2 / 2) * (1 - 1e-9);
      v = lb > 0 ? static_cast<float>(lb) : 0.0F;
      if (v > lb) v = std::nextafter(v, 0.0F);
      cell.store(v, std::memory_order_relaxed);
    }
    return std::max(grid, static_cast<double>(v));
  }

  // True only when every point within `grow` of the footprint at `pose` is clear of every
  // obstacle and inside the bounds (each covering disc, grown, clear). False: undecided.
  bool discs_clear(const Pose& pose, double grow) const { return discs_clear(pose, grow, std::cos(pose.theta), std::sin(pose.theta)); }
  bool discs_clear(const Pose& pose, double grow, double c, double s) const {
    const double need = disc_radius + grow + kTolerance * scale;
    for (const Vec2& d : disc_centres) {
      if (distance_at(pose.x + c * d.x - s * d.y, pose.y + s * d.x + c * d.y) <= need) return false;
    }
    return true;
  }

  // True when the footprint's box (robot frame) at `pose`, grown by `grow` on every side, is
  // free: then so is every region within `grow` of the footprint there. False: undecided.
  bool grown_box_free(const Pose& pose, double grow) const {
    return grown_box_free(pose, grow, std::cos(pose.theta), std::sin(pose.theta));
  }
  bool grown_box_free(const Pose& pose, double grow, double c, double s) const {
    const double g = grow + kTolerance * scale;
    std::vector<Vec2> corners;
    corners.reserve(4);
    for (const auto& [u, v] : {std::pair{box_x0 - g, box_y0 - g}, std::pair{box_x1 + g, box_y0 - g},
                               std::pair{box_x1 + g, box_y1 + g}, std::pair{box_x0 - g, box_y1 + g}}) {
      corners.push_back({pose.x + c * u - s * v, pose.y + s * u + c * v});
    }
    return region_free(corners);
  }

  // Felzenszwalb and Huttenlocher's squared distance transform of one row/column (f: 0 at
  // touched cells, a large value elsewhere), in place.
  static void distance_transform_1d(std::vector<double>& f, std::vector<double>& d, std::vector<int>& v,
                                    std::vector<double>& z) {
    const int n = static_cast<int>(f.size());
    int k = 0;
    v[0] = 0;
    z[0] = -1e300;
    z[1] = 1e300;
    for (int q = 1; q < n; ++q) {
      double sq = ((f[q] + q * q) - (f[v[k]] + v[k] * v[k])) / (2.0 * q - 2.0 * v[k]);
      while (sq <= z[k]) {
        --k;
        sq = ((f[q] + q * q) - (f[v[k]] + v[k] * v[k])) / (2.0 * q - 2.0 * v[k]);
      }
      ++k;
      v[k] = q;
      z[k] = sq;
      z[k + 1] = 1e300;
    }
    k = 0;
    for (int q = 0; q < n; ++q) {
      while (z[k + 1] < q) ++k;
      d[q] = (q - v[k]) * (q - v[k]) + f[v[k]];
    }
    f.swap(d);
  }

  void build_distance(const std::vector<uint8_t>& touched) {
    const auto nx = static_cast<size_t>(clear_nx), ny = static_cast<size_t>(clear_ny);
    constexpr double kFar = 1e20;
    std::vector<double> grid(nx * ny);
    for (size_t i = 0; i < nx * ny; ++i) grid[i] = touched[i] ? 0.0 : kFar;
    const size_t longest = std::max(nx, ny);
    std::vector<double> f(longest), d(longest), z(longest + 1);
    std::vector<int> v(longest);
    for (size_t j = 0; j < ny; ++j) {  // rows
      f.resize(nx), d.resize(nx);
      for (size_t i = 0; i < nx; ++i) f[i] = grid[j * nx + i];
      distance_transform_1d(f, d, v, z);
      for (size_t i = 0; i < nx; ++i) grid[j * nx + i] = f[i];
    }
    for (size_t i = 0; i < nx; ++i) {  // columns
      f.resize(ny), d.resize(ny);
      for (size_t j = 0; j < ny; ++j) f[j] = grid[j * nx + i];
      distance_transform_1d(f, d, v, z);
      for (size_t j = 0; j < ny; ++j) grid[j * nx + i] = f[j];
    }
    clear_distance.resize(nx * ny);
    for (size_t i = 0; i < nx * ny; ++i) {
      // Rounded down to float (and by a relative 1e-6) so the bound stays a lower bound.
      const double lb = clear_h * (std::sqrt(grid[i]) - std::numbers::sqrt2) * (1 - 1e-6);
      clear_distance[i] = lb > 0 ? std::nextafter(static_cast<float>(lb), 0.0F) : 0.0F;
    }
  }

  void build_clearance() {
    const double extent = std::max({bounds.width(), bounds.height(), 1e-9});
    // Fine enough to decide most steps near walls, at most 2048 x 2048 cells (about 40 MB).
    clear_h = std::max(extent / 2048, 0.01);
    clear_x0 = bounds.xmin - clear_h;
    clear_y0 = bounds.ymin - clear_h;
    clear_nx = static_cast<int>(std::ceil(bounds.width() / clear_h)) + 2;
    clear_ny = static_cast<int>(std::ceil(bounds.height() / clear_h)) + 2;
    const auto nx = static_cast<size_t>(clear_nx), ny = static_cast<size_t>(clear_ny);
    std::vector<uint8_t> touched(nx * ny, 0);
    const double tol = kTolerance * scale;
    for (const Piece& p : pieces) {
      for (int j = clear_cell_y(p.y0 - tol); j <= clear_cell_y(p.y1 + tol); ++j) {
        for (int i = clear_cell_x(p.x0 - tol); i <= clear_cell_x(p.x1 + tol); ++i) {
          touched[static_cast<size_t>(j) * nx + static_cast<size_t>(i)] = 1;
        }
      }
    }
    // Cells not wholly inside the bounds (shrunk by the tolerance) count as touched.
    for (size_t j = 0; j < ny; ++j) {
      for (size_t i = 0; i < nx; ++i) {
        const double x0 = clear_x0 + static_cast<double>(i) * clear_h, y0 = clear_y0 + static_cast<double>(j) * clear_h;
        if (x0 < bounds.xmin + tol || y0 < bounds.ymin + tol || x0 + clear_h > bounds.xmax - tol ||
            y0 + clear_h > bounds.ymax - tol) {
          touched[j * nx + i] = 1;
        }
      }
    }
    build_distance(touched);
    if (clear_h > kFineAbove) {
      fine_h = clear_h / kFinePerCell;
      fine_nx = clear_nx * kFinePerCell, fine_ny = clear_ny * kFinePerCell;
      fine_tiles_x = (fine_nx + kFineTile - 1) / kFineTile;
      fine_tiles = std::vector<std::atomic<std::atomic<float>*>>(
          static_cast<size_t>(fine_tiles_x) * static_cast<size_t>((fine_ny + kFineTile - 1) / kFineTile));
    }
    touched_sum.assign((nx + 1) * (ny + 1), 0);
    for (size_t j = 0; j < ny; ++j) {
      for (size_t i = 0; i < nx; ++i) {
        touched_sum[(j + 1) * (nx + 1) + i + 1] = touched[j * nx + i] + touched_sum[j * (nx + 1) + i + 1] +
                                                  touched_sum[(j + 1) * (nx + 1) + i] - touched_sum[j * (nx + 1) + i];
      }
    }
  }
  int clear_cell_x(double x) const {
    return std::clamp(static_cast<int>(std::floor((x - clear_x0) / clear_h)), 0, clear_nx - 1);
  }
  int clear_cell_y(double y) const {
    return std::clamp(static_cast<int>(std::floor((y - clear_y0) / clear_h)), 0, clear_ny - 1);
  }

  // True only when no touched cell meets the box [x0, x1] x [y0, y1] grown by the tolerance:
  // then nothing of any obstacle and nothing outside the bounds is in the box. False: undecided.
  bool surely_clear(double x0, double y0, double x1, double y1) const {
    const double tol = kTolerance * scale;
    const auto i0 = static_cast<size_t>(clear_cell_x(x0 - tol)), i1 = static_cast<size_t>(clear_cell_x(x1 + tol)) + 1;
    const auto j0 = static_cast<size_t>(clear_cell_y(y0 - tol)), j1 = static_cast<size_t>(clear_cell_y(y1 + tol)) + 1;
    const auto w = static_cast<size_t>(clear_nx) + 1;
    return touched_sum[j1 * w + i1] + touched_sum[j0 * w + i0] == touched_sum[j0 * w + i1] + touched_sum[j1 * w + i0];
  }

  int bucket_x(double x) const {
    return std::clamp(static_cast<int>(std::floor((x - bounds.xmin) / bx)), 0, buckets - 1);
  }
  int bucket_y(double y) const {
    return std::clamp(static_cast<int>(std::floor((y - bounds.ymin) / by)), 0, buckets - 1);
  }

  // The footprint turned about P through [a, b] (b - a <= max_piece), enclosed. Each vertex
  // at radius r sweeps an arc; the convex polygon of the inner end points at r (1 - d), the
  // outer ones at r (1 + d) and the intersection of the outer end tangents holds the whole
  // annular sector r (1 -/+ d) over the angles widened by w: every point of the true arc is
  // inside it with a margin of d r, far above the rounding of cos and sin.
  void enclose_rotation(double a, double b, std::vector<Vec2>& out) const {
    for (size_t i = 0; i < footprint.size(); ++i) {
      if (radius[i] == 0) {
        out.push_back({0, 0});
        continue;
      }
      const double d = kPushRelative + kPushAbsolute / radius[i];
      const double inner = radius[i] * (1 - d), outer = radius[i] * (1 + d);
      const double lo = phase[i] + a - d, hi = phase[i] + b + d;
      const double half = (hi - lo) / 2;
      out.push_back({inner * std::cos(lo), inner * std::sin(lo)});
      out.push_back({inner * std::cos(hi), inner * std::sin(hi)});
      out.push_back({outer * std::cos(lo), outer * std::sin(lo)});
      out.push_back({outer * std::cos(hi), outer * std::sin(hi)});
      const double t = outer / std::cos(half);
      out.push_back({t * std::cos(lo + half), t * std::sin(lo + half)});
    }
  }

  // The hull of enclose_rotation(0, w) (robot frame, counter-clockwise): turned by a and moved to
  // P it encloses the turn through [a, a + w] as enclose_rotation(a, a + w) does. The turn's
  // rounding (a few 1e-16 of a point's radius) is far inside the enclosure's push (1e-9 of each
  // vertex's radius, plus 1e-12) and its widening by that many radians at each end.
  void piece_hull(double w, std::vector<Vec2>& out) const {
    std::vector<Vec2> pts;
    enclose_rotation(0, w, pts);
    out = geometry::convex_hull(std::move(pts));
  }
  static void turn_hull(const std::vector<Vec2>& hull, double c, double s, double x, double y, std::vector<Vec2>& out) {
    out.resize(hull.size());
    for (size_t i = 0; i < hull.size(); ++i) out[i] = {x + c * hull[i].x - s * hull[i].y, y + s * hull[i].x + c * hull[i].y};
  }

  // Is the convex region (hull of `points`) inside the bounds and off every obstacle?
  bool region_free(const std::vector<Vec2>& points) const {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const Vec2& v : points) x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
    if (options.clearance_fast_path && surely_clear(x0, y0, x1, y1)) return true;
    return convex_region_free(geometry::convex_hull(points));
  }

  // region_free for a convex polygon given counter-clockwise (collinear vertices allowed).
  bool convex_region_free(const std::vector<Vec2>& k) const {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const Vec2& v : k) x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
    if (options.clearance_fast_path && surely_clear(x0, y0, x1, y1)) return true;
    const double tol = kTolerance * scale;
    std::optional<gd::ExactPolygon> exact;
    const auto exact_region = [&]() -> const gd::ExactPolygon& {
      if (!exact) {
        exact = exact_hull(k);
        fallbacks.fetch_add(1, std::memory_order_relaxed);
      }
      return *exact;
    };
    // Inside the bounds: a vertex outside means positive area outside.
    if (x0 < bounds.xmin - tol || x1 > bounds.xmax + tol || y0 < bounds.ymin - tol || y1 > bounds.ymax + tol) return false;
    if (x0 < bounds.xmin + tol || x1 > bounds.xmax - tol || y0 < bounds.ymin + tol || y1 > bounds.ymax - tol) {
      for (auto v = exact_region().vertices_begin(); v != exact_region().vertices_end(); ++v) {
        if (exact_bounds.has_on_unbounded_side(*v)) return false;
      }
    }
    std::vector<uint32_t> seen;
    for (int j = bucket_y(y0); j <= bucket_y(y1); ++j) {
      for (int i = bucket_x(x0); i <= bucket_x(x1); ++i) {
        for (uint32_t id : bucket[static_cast<size_t>(j * buckets + i)]) {
          const Piece& p = pieces[id];
          if (p.x0 >= x1 + tol || p.x1 <= x0 - tol || p.y0 >= y1 + tol || p.y1 <= y0 - tol) continue;
          if (std::find(seen.begin(), seen.end(), id) != seen.end()) continue;
          seen.push_back(id);
          switch (double_sat(k, p.vertices, scale)) {
            case Gap::Separated: break;
            case Gap::Overlapping: return false;
            case Gap::Unclear:
              if (exact_overlap(exact_region(), p.exact)) return false;
          }
        }
      }
    }
    return true;
  }

  // Splits [theta0, theta0 + dtheta] into pieces and calls f(a, b) for each (a < b).
  template <class F>
  bool for_pieces(double theta0, double dtheta, F&& f) const {
    const double lo = std::min(theta0, theta0 + dtheta), hi = std::max(theta0, theta0 + dtheta);
    const int n = std::max(1, static_cast<int>(std::ceil((hi - lo) / options.max_piece)));
    for (int k = 0; k < n; ++k) {
      const double a = lo + (hi - lo) * k / n, b = lo + (hi - lo) * (k + 1) / n;
      if (!f(a, b)) return false;
    }
    return true;
  }

  static void translate(std::vector<Vec2>& pts, size_t from, double x, double y) {
    for (size_t i = from; i < pts.size(); ++i) pts[i].x += x, pts[i].y += y;
  }
};

ExactWorld::ExactWorld(const geometry::Map& map, const geometry::Robot& robot, WorldOptions options)
    : impl_(std::make_unique<Impl>(map, robot, options)) {}
ExactWorld::~ExactWorld() = default;

uint64_t ExactWorld::exact_fallbacks() const { return impl_->fallbacks.load(); }

bool ExactWorld::pose_free(const Pose& pose) const { return rotation_free(pose.x, pose.y, pose.theta, 0.0); }

bool ExactWorld::rotation_free(double x, double y, double theta0, double dtheta) const {
  const Impl& w = *impl_;
  // The enclosure of a piece of at most max_piece reaches out to R (1 + d) / cos(half piece + d)
  // from P (its outer tangent points); `reach` bounds that factor.
  const double reach = (1 + 1e-8) / std::cos(0.5 * w.options.max_piece + 1e-6);
  const double push = w.max_radius * 4 * kPushRelative + 4 * kPushAbsolute + kTolerance * w.scale;
  if (w.options.clearance_fast_path && w.distance_at(x, y) > w.max_radius * reach + push) return true;
  // The pieces' enclosures: the hull of one piece's enclosure at heading 0, turned to each piece
  // (Impl::piece_hull; all pieces of one split have the same width but for rounding).
  struct Hull {
    std::vector<Vec2> points;
    double width = -1;
  } coarse_hull, fine_hull;
  std::vector<Vec2> pts;
  const auto piece_free = [&](Hull& h, double a, double b, double c, double s) {
    if (!w.options.turned_hulls) {
      pts.clear();
      w.enclose_rotation(a, b, pts);
      Impl::translate(pts, 0, x, y);
      return w.region_free(pts);
    }
    // (a piece of no width, pose_free's: the hull made with the world)
    if (b - a > 0 && std::abs((b - a) - h.width) > 1e-12) {
      h.width = b - a;
      w.piece_hull(h.width, h.points);
    }
    Impl::turn_hull(b - a > 0 ? h.points : w.zero_hull, c, s, x, y, pts);
    return w.convex_region_free(pts);
  };
  const auto fine = [&](double lo, double span) {
    return w.for_pieces(lo, span, [&](double a, double b) {
      // Each point of a piece's enclosure lies within R ((b - a) + reach - 1) + push of the
      // footprint at heading a (an arc of b - a, the radial excess), so in its discs grown so.
      const double c = std::cos(a), s = std::sin(a);
      if (w.options.clearance_fast_path &&
          w.discs_clear({x, y, a}, w.max_radius * ((b - a) * (1 + 1e-8) + reach - 1) + push, c, s)) {
        return true;
      }
      return piece_free(fine_hull, a, b, c, s);
    });
  };
  if (!w.options.clearance_fast_path) return fine(theta0, dtheta);
  // Coarse pieces of at most 0.1 rad first: free when the footprint's box grown by what the
  // fine pieces' enclosures reach is free; else the fine pieces of that one.
  const double lo = std::min(theta0, theta0 + dtheta), hi = std::max(theta0, theta0 + dtheta);
  const int n = std::max(1, static_cast<int>(std::ceil((hi - lo) / 0.1)));
  for (int k = 0; k < n; ++k) {
    const double a = lo + (hi - lo) * k / n, b = lo + (hi - lo) * (k + 1) / n;
    const double grow = w.max_radius * ((b - a) * (1 + 1e-8) + reach - 1) + push, c = std::cos(a), s = std::sin(a);
    if (w.discs_clear({x, y, a}, grow, c, s)) continue;
    if (w.grown_box_free({x, y, a}, grow, c, s)) continue;
    // The enclosure of the whole coarse piece (the same construction over [a, b]) holds each
    // fine piece's enclosure: when it is free, so is every fine piece.
    if (piece_free(coarse_hull, a, b, c, s)) continue;
    if (!fine(a, b - a)) return false;
  }
  return true;
}

bool ExactWorld::drive_free(const Pose& a, const Pose& b) const {
  // The translation sweep of a convex set is the hull of its start and end copies: the
  // footprint's enclosure at heading 0 turned to a's heading, swept along b - a in linear time.
  if (impl_->options.turned_hulls && impl_->zero_hull.size() >= 3) {
    std::vector<Vec2> q, pts;
    Impl::turn_hull(impl_->zero_hull, std::cos(a.theta), std::sin(a.theta), a.x, a.y, q);
    Impl::sweep_polygon(q, true, b.x - a.x, b.y - a.y, pts);
    return impl_->convex_region_free(pts);
  }
  std::vector<Vec2> pts;
  impl_->enclose_rotation(a.theta, a.theta, pts);
  const size_t n = pts.size();
  pts.insert(pts.end(), pts.begin(), pts.end());
  Impl::translate(pts, 0, a.x, a.y);
  for (size_t i = n; i < pts.size(); ++i) pts[i].x += b.x - a.x, pts[i].y += b.y - a.y;
  return impl_->region_free(pts);
}

bool ExactWorld::step_free(const Pose& a, const Pose& b) const { return step_free(a, b, std::cos(a.theta), std::sin(a.theta)); }

bool ExactWorld::step_free(const Pose& a, const Pose& b, double cos_a, double sin_a) const {
  const double turn = wrap_angle(b.theta - a.theta);
  if (impl_->options.clearance_fast_path) {
    // Every point of the enclosed sweep lies within R |turn| (R: the footprint's largest
    // radius), plus the enclosure's push, of the footprint at a.theta placed at a or at b: the
    // box around those two, grown by that much, holds the region the exact test would check.
    const double c = cos_a, s = sin_a;
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const Vec2& v : impl_->footprint) {
      const double vx = c * v.x - s * v.y, vy = s * v.x + c * v.y;
      x0 = std::min({x0, a.x + vx, b.x + vx}), x1 = std::max({x1, a.x + vx, b.x + vx});
      y0 = std::min({y0, a.y + vy, b.y + vy}), y1 = std::max({y1, a.y + vy, b.y + vy});
    }
    const double grow = impl_->max_radius * (std::abs(turn) * (1 + 1e-12) + 4 * kPushRelative) + 4 * kPushAbsolute +
                        kTolerance * impl_->scale;
    if (impl_->surely_clear(x0 - grow, y0 - grow, x1 + grow, y1 + grow)) return true;
    // Tighter: the enclosed sweep lies within |b - a| + grow of the footprint at a (the hull of
    // two copies of a convex set is its sweep along the segment), so inside the covering discs
    // grown by that much.
    if (impl_->discs_clear(a, length(b.x - a.x, b.y - a.y) + grow, c, s)) return true;
    // Tighter still: the enclosed sweep lies within `grow` of the translation sweep of the
    // footprint at a.theta from a to b, so inside the hull of that footprint, its edges moved
    // outward by grow, at a and at b.
    if (!impl_->mitre.empty()) {
      const std::vector<Vec2>& f = impl_->footprint;
      std::vector<Vec2> grown(f.size()), pts;
      pts.reserve(2 * f.size() + 2);
      for (std::size_t i = 0; i < f.size(); ++i) {
        const double u = f[i].x + (grow + kTolerance * impl_->scale) * impl_->mitre[i].x;
        const double v = f[i].y + (grow + kTolerance * impl_->scale) * impl_->mitre[i].y;
        grown[i] = {a.x + c * u - s * v, a.y + s * u + c * v};
      }
      impl_->sweep_polygon(grown, b.x - a.x, b.y - a.y, pts);
      if (impl_->convex_region_free(pts)) return true;
    } else if (impl_->grown_box_free(a, length(b.x - a.x, b.y - a.y) + grow)) {
      return true;
    }
  }
  return impl_->for_pieces(a.theta, turn, [&](double lo, double hi) {
    std::vector<Vec2> pts;
    impl_->enclose_rotation(lo, hi, pts);
    const size_t n = pts.size();
    pts.insert(pts.end(), pts.begin(), pts.end());
    for (size_t i = 0; i < pts.size(); ++i) {
      const Pose& at = i < n ? a : b;
      pts[i].x += at.x, pts[i].y += at.y;
    }
    return impl_->region_free(pts);
  });
}

double ExactWorld::step_margin(const Pose& pose) const { return step_margin(pose, std::cos(pose.theta), std::sin(pose.theta)); }

double ExactWorld::step_margin(const Pose& pose, double cos_theta, double sin_theta) const {
  const Impl& w = *impl_;
  if (!w.options.clearance_fast_path) return 0.0;
  // step_free's exact region for a step a -> b lies within |b - a| + R |turn| + push of the
  // footprint at a (its `grow`), and the footprint at a within the chain's earlier moves of the
  // one at `pose`: all inside the discs at `pose` grown by the chain's sum plus push.
  const double push = w.max_radius * 4 * kPushRelative + 4 * kPushAbsolute + kTolerance * w.scale;
  const double c = cos_theta, s = sin_theta;
  double least = 1e300;
  struct Centre {
    double grid, x, y;
  };
  std::array<Centre, 8> centres{};  // build_discs makes at most 8
  if (w.disc_centres.size() > centres.size()) return 0.0;
  const std::size_t n = w.disc_centres.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& d = w.disc_centres[i];
    const double x = pose.x + c * d.x - s * d.y, y = pose.y + s * d.x + c * d.y;
    centres[i] = {w.distance_at(x, y), x, y};
    least = std::min(least, centres[i].grid);
  }
  // Where the clearance grid's cells are coarse (large maps), the fine cells' bound from the
  // pieces near each disc centre (up to a metre beyond the grid's bound): nearest-bound discs
  // first, none whose grid bound already reaches the least distance found.
  if (w.clear_h > Impl::kFineAbove) {
    std::sort(centres.begin(), centres.begin() + static_cast<std::ptrdiff_t>(n),
              [](const Centre& a, const Centre& b) { return a.grid < b.grid; });
    least = 1e300;
    for (std::size_t i = 0; i < n && centres[i].grid < least; ++i) {
      least = std::min(least, w.fine_distance(centres[i].x, centres[i].y));
    }
  }
  // Strictly inside (discs_clear asks distance > need): a relative hair below.
  const double margin = (least - w.disc_radius - kTolerance * w.scale - push) * (1 - 1e-9) - kPushAbsolute;
  return std::max(0.0, margin);
}

std::vector<ExactWorld::Contact> ExactWorld::contacts(const Pose& pose, double within) const {
  return contacts_among(pose, within, nullptr);
}

std::vector<std::vector<ExactWorld::Contact>> ExactWorld::contacts_along(const std::vector<Pose>& poses, double within) const {
  const Impl& w = *impl_;
  std::vector<std::vector<Contact>> out;
  if (poses.empty()) return out;
  // The pieces of the buckets that the poses' footprint boxes, grown by `within`, meet: every
  // piece any of them could find (each pose then looks at these only).
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const Pose& pose : poses) {
    const double c = std::cos(pose.theta), s = std::sin(pose.theta);
    for (const Vec2& v : w.footprint) {
      const double x = pose.x + c * v.x - s * v.y, y = pose.y + s * v.x + c * v.y;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  }
  std::vector<uint32_t> candidates;
  std::vector<uint8_t> listed(w.pieces.size(), 0);
  for (int j = w.bucket_y(y0 - within); j <= w.bucket_y(y1 + within); ++j) {
    for (int i = w.bucket_x(x0 - within); i <= w.bucket_x(x1 + within); ++i) {
      for (uint32_t id : w.bucket[static_cast<size_t>(j * w.buckets + i)]) {
        if (!listed[id]) listed[id] = 1, candidates.push_back(id);
      }
    }
  }
  out.reserve(poses.size());
  for (const Pose& pose : poses) out.push_back(contacts_among(pose, within, &candidates));
  return out;
}

std::vector<ExactWorld::Contact> ExactWorld::contacts_among(const Pose& pose, double within,
                                                            const std::vector<uint32_t>* candidates) const {
  const Impl& w = *impl_;
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  std::vector<Vec2> foot;
  foot.reserve(w.footprint.size());
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const Vec2& v : w.footprint) {
    foot.push_back({pose.x + c * v.x - s * v.y, pose.y + s * v.x + c * v.y});
    x0 = std::min(x0, foot.back().x), x1 = std::max(x1, foot.back().x);
    y0 = std::min(y0, foot.back().y), y1 = std::max(y1, foot.back().y);
  }
  if (!w.ccw) std::reverse(foot.begin(), foot.end());  // double_sat takes counter-clockwise polygons
  std::vector<Contact> out;
  // The sides of the bounds: the footprint's vertex nearest each.
  const auto side = [&](auto distance_of, Vec2 normal) {
    Contact best{1e300, normal, {}};
    for (const Vec2& v : foot) {
      const double d = distance_of(v);
      if (d < best.distance) best.distance = std::max(d, 0.0), best.arm = {v.x - pose.x, v.y - pose.y};
    }
    if (best.distance <= within) out.push_back(best);
  };
  side([&](Vec2 v) { return v.x - w.bounds.xmin; }, {1, 0});
  side([&](Vec2 v) { return w.bounds.xmax - v.x; }, {-1, 0});
  side([&](Vec2 v) { return v.y - w.bounds.ymin; }, {0, 1});
  side([&](Vec2 v) { return w.bounds.ymax - v.y; }, {0, -1});
  // The nearest points of two disjoint convex polygons: a vertex of one and a point of an edge
  // of the other. `robot_first`: p is the footprint.
  // (q's box: a vertex of p farther from it than the best so far has no nearer point on q.)
  const auto nearest = [](const std::vector<Vec2>& p, const std::vector<Vec2>& q, bool robot_first, Contact& best,
                          double qx0, double qx1, double qy0, double qy1) {
    for (const Vec2& v : p) {
      const double bx = std::max({qx0 - v.x, 0.0, v.x - qx1}), by = std::max({qy0 - v.y, 0.0, v.y - qy1});
      if (bx * bx + by * by > best.distance * best.distance * (1 + 1e-9)) continue;
      for (std::size_t k = 0; k < q.size(); ++k) {
        const Vec2 a = q[k], b = q[(k + 1) % q.size()];
        const double ex = b.x - a.x, ey = b.y - a.y, px = v.x - a.x, py = v.y - a.y;
        const double len2 = ex * ex + ey * ey;
        const double t = len2 > 0 ? std::clamp((px * ex + py * ey) / len2, 0.0, 1.0) : 0.0;
        const Vec2 on{a.x + t * ex, a.y + t * ey};
        const double d2 = (v.x - on.x) * (v.x - on.x) + (v.y - on.y) * (v.y - on.y);
        if (d2 < best.distance * best.distance) {
          const double d = std::sqrt(d2);
          best.distance = d;
          const Vec2 robot = robot_first ? v : on, obstacle = robot_first ? on : v;
          best.normal = d > 0 ? Vec2{(robot.x - obstacle.x) / d, (robot.y - obstacle.y) / d} : Vec2{0, 0};
          best.arm = robot;
        }
      }
    }
  };
  // One piece: its contact when within reach.
  const auto piece = [&](uint32_t id) {
    const Piece& p = w.pieces[id];
    // The gap between the boxes bounds the distance from below: none nearer than `within`.
    const double gx = std::max({p.x0 - x1, x0 - p.x1, 0.0}), gy = std::max({p.y0 - y1, y0 - p.y1, 0.0});
    if (gx * gx + gy * gy > within * within) return;
    Contact best{1e300, {}, {}};
    // Boxes apart by more than the tolerance: the polygons are apart (no overlap test).
    const bool apart = std::max(gx, gy) > 4 * kTolerance * w.scale;
    if (!apart && double_sat(foot, p.vertices, w.scale) != Gap::Separated) {
      best.distance = 0;  // overlapping or touching: no direction
    } else {
      nearest(foot, p.vertices, true, best, p.x0, p.x1, p.y0, p.y1);
      nearest(p.vertices, foot, false, best, x0, x1, y0, y1);
    }
    if (best.distance > within) return;
    best.arm = {best.arm.x - pose.x, best.arm.y - pose.y};
    out.push_back(best);
  };
  if (candidates) {
    for (uint32_t id : *candidates) piece(id);
    return out;
  }
  std::vector<uint32_t> seen;
  for (int j = w.bucket_y(y0 - within); j <= w.bucket_y(y1 + within); ++j) {
    for (int i = w.bucket_x(x0 - within); i <= w.bucket_x(x1 + within); ++i) {
      for (uint32_t id : w.bucket[static_cast<size_t>(j * w.buckets + i)]) {
        if (std::find(seen.begin(), seen.end(), id) != seen.end()) continue;
        seen.push_back(id);
        piece(id);
      }
    }
  }
  return out;
}

double ExactWorld::footprint_radius() const { return impl_->max_radius; }

bool ExactWorld::box_free(double x0, double x1, double y0, double y1, double theta0, double theta1) const {
  return region_free({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, theta0, theta1);
}

bool ExactWorld::region_free(const std::vector<Vec2>& positions, double theta0, double theta1) const {
  // The region is positions (+) the footprint turned through each piece: the hull of the
  // pairwise sums of the vertices.
  return impl_->for_pieces(theta0, theta1 - theta0, [&](double a, double b) {
    std::vector<Vec2> piece;
    impl_->enclose_rotation(a, b, piece);
    std::vector<Vec2> pts;
    pts.reserve(positions.size() * piece.size());
    for (const Vec2& v : piece) {
      for (const Vec2& c : positions) pts.push_back({v.x + c.x, v.y + c.y});
    }
    return impl_->region_free(pts);
  });
}

PathReport check_path(const ExactWorld& world, const std::vector<Pose>& poses) {
  PathReport r;
  constexpr double kPos = 1e-6, kAng = 1e-6;
  if (poses.empty()) {
    r.problem = "the path has no poses";
    return r;
  }
  if (!world.pose_free(poses.front())) {
    r.first_bad_step = 0;
    r.problem = "the start pose collides";
    return r;
  }
  for (size_t i = 0; i + 1 < poses.size(); ++i) {
    const Pose& a = poses[i];
    const Pose& b = poses[i + 1];
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double d = std::hypot(dx, dy);
    const double dth = wrap_angle(b.theta - a.theta);
    auto fail = [&](std::string why) {
      r.first_bad_step = static_cast<int>(i);
      r.problem = "step " + std::to_string(i) + ": " + std::move(why);
      return r;
    };
    if (!std::isfinite(a.x + a.y + a.theta + b.x + b.y + b.theta)) return fail("a pose is not finite");
    if (d <= kPos && std::abs(dth) <= kAng) continue;
    if (d <= kPos) {
      if (!world.rotation_free(a.x, a.y, a.theta, dth)) return fail("the rotation in place collides");
      r.rotation_rad += std::abs(dth);
      ++r.rotations;
    } else if (std::abs(dth) <= kAng) {
      const double along = dx * std::cos(a.theta) + dy * std::sin(a.theta);
      const double lateral = -dx * std::sin(a.theta) + dy * std::cos(a.theta);
      if (std::abs(lateral) > std::max(kPos, 1e-6 * d)) return fail("sideways motion of " + std::to_string(lateral) + " m");
      if (along <= 0) return fail("backward motion");
      if (!world.drive_free(a, b)) return fail("the straight drive collides");
      r.length_m += along;
      ++r.drives;
    } else {
      return fail("moves and turns at once");
    }
  }
  r.valid = true;
  return r;
}

OracleReport check_model(const ExactWorld& world, const cspace::Model& model, const cspace::GridFrame& frame,
                         const OracleOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  OracleReport r;
  r.codes = model.codes.size();
  const uint64_t stride = options.max_codes == 0 || options.max_codes >= r.codes ? 1 : r.codes / options.max_codes;
  for (uint64_t i = 0; i < r.codes; i += stride) {
    const mvn::Code& c = model.codes[i];
    ++r.codes_checked;
    const double x0 = frame.x_of(c.min(0)), x1 = frame.x_of(c.max(0) + 1.0);
    const double y0 = frame.y_of(c.min(1)), y1 = frame.y_of(c.max(1) + 1.0);
    const double t0s = frame.sector_lo(static_cast<int>(c.min(2))), t1s = frame.sector_hi(static_cast<int>(c.max(2)));
    if (!world.box_free(x0, x1, y0, y1, t0s, t1s)) {
      ++r.violations;
      if (r.examples.size() < 5) {
        r.examples.push_back("code " + c.to_string() + ": x [" + std::to_string(x0) + ", " + std::to_string(x1) +
                             "], y [" + std::to_string(y0) + ", " + std::to_string(y1) + "], theta [" +
                             std::to_string(t0s) + ", " + std::to_string(t1s) + "] is not free");
      }
    }
  }
  // Over-approximation: blocked voxels whose centre configuration is free.
  std::mt19937_64 rng(options.seed);
  const mvn::Space& space = model.space;
  std::uniform_int_distribution<uint32_t> ux(0, space.size(0) - 1), uy(0, space.size(1) - 1), us(0, space.size(2) - 1);
  const uint64_t blocked_total = space.cell_count() - [&] {
    uint64_t f = 0;
    for (const auto& c : model.codes) f += c.cardinality();
    return f;
  }();
  for (uint64_t tries = 0; r.blocked_sampled < options.blocked_samples && blocked_total > 0 &&
                           tries < 50 * options.blocked_samples;
       ++tries) {
    const mvn::Point p{ux(rng), uy(rng), us(rng)};
    if (model.tree.any_intersecting(mvn::Code::cell(space, p))) continue;
    ++r.blocked_sampled;
    const Pose centre{frame.x_of(p[0] + 0.5), frame.y_of(p[1] + 0.5), frame.sector_centre(static_cast<int>(p[2]))};
    if (world.pose_free(centre)) ++r.blocked_centre_free;
  }
  r.exact_fallbacks = world.exact_fallbacks();
  r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace mvnplan::validation
