// CGAL translation unit 1 of 2: exact numbers, exact maps, grid choice and rasterisation.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "internal.hpp"
#include "map_impl.hpp"
#include "mvnplan/geometry/grid.hpp"

namespace mvnplan::geometry {
namespace detail {

using I64 = std::int64_t;
using ET = FT::ET;

// ---------------------------------------------------------------------------------------
// Exact numbers.

namespace {

ET pow10(int e) {
  ET result(1);
  ET base(10);
  while (e > 0) {
    if ((e & 1) != 0) result = result * base;
    base = base * base;
    e >>= 1;
  }
  return result;
}

}  // namespace

FT exact_decimal(double x) {
  if (!std::isfinite(x)) throw std::invalid_argument("exact_decimal: not a finite number");
  if (x == 0.0) return FT(0);
  if (std::abs(x) < 9007199254740992.0 && x == std::floor(x)) return FT(x);  // integers are exact
  std::array<char, 64> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), x, std::chars_format::scientific);
  // Shortest round trip in the form [-]d[.ddd]e[+-]xx.
  const char* p = buf.data();
  const bool negative = *p == '-';
  if (negative) ++p;
  std::uint64_t mantissa = 0;
  int exponent = 0;
  bool after_point = false;
  for (; p < res.ptr && *p != 'e'; ++p) {
    if (*p == '.') {
      after_point = true;
      continue;
    }
    mantissa = mantissa * 10 + static_cast<std::uint64_t>(*p - '0');
    if (after_point) --exponent;
  }
  if (p < res.ptr && *p == 'e') {
    int e = 0;
    std::from_chars(p + 1 + (p[1] == '+' ? 1 : 0), res.ptr, e);
    exponent += e;
  }
  const ET m = ET(static_cast<int>(mantissa / 1000000000U)) * ET(1000000000) +
               ET(static_cast<int>(mantissa % 1000000000U));
  ET value = exponent >= 0 ? ET(m * pow10(exponent)) : ET(m / pow10(-exponent));
  if (negative) value = -value;
  return FT(value);
}

ExactPoint exact_decimal(const Vec2& p) { return {exact_decimal(p.x), exact_decimal(p.y)}; }

ExactPolygon exact_decimal(const Polygon& polygon) {
  ExactPolygon out;
  for (const Vec2& v : polygon) out.push_back(exact_decimal(v));
  return out;
}

ExactPolygon exact_binary(const Polygon& polygon) {
  ExactPolygon out;
  for (const Vec2& v : polygon) out.push_back(exact_binary(v));
  return out;
}

I64 floor_clamped(const FT& x, I64 lo, I64 hi) {
  const std::pair<double, double> iv = CGAL::to_interval(x);
  if (iv.second < static_cast<double>(lo)) return lo;
  if (iv.first >= static_cast<double>(hi)) return hi;
  const double a = std::max(std::floor(iv.first), static_cast<double>(lo) - 1.0);
  const double b = std::min(std::floor(iv.second), static_cast<double>(hi) + 1.0);
  I64 k = static_cast<I64>(b);
  if (a != b) {
    // The interval straddles an integer: decide exactly.
    while (static_cast<double>(k) > a && x < FT(static_cast<double>(k))) --k;
  }
  return std::clamp(k, lo, hi);
}

I64 ceil_clamped(const FT& x, I64 lo, I64 hi) { return -floor_clamped(-x, -hi, -lo); }

ExactBox exact_cell(const GridSpec& spec, int i, int j) {
  const FT x0 = exact_decimal(spec.x0);
  const FT y0 = exact_decimal(spec.y0);
  const FT r = exact_decimal(spec.resolution);
  return {ExactPoint(x0 + FT(i) * r, y0 + FT(j) * r), ExactPoint(x0 + FT(i + 1) * r, y0 + FT(j + 1) * r)};
}

// ---------------------------------------------------------------------------------------
// Maps.

const std::vector<ExactPolygon>& MapImpl::exact_obstacles() const {
  std::call_once(exact_once, [this] {
    if (!raster || !exact_storage.empty()) return;
    std::vector<FT> xs(static_cast<std::size_t>(raster->width) + 1);
    std::vector<FT> ys(static_cast<std::size_t>(raster->height) + 1);
    for (std::size_t k = 0; k < xs.size(); ++k) xs[k] = origin_x + FT(static_cast<double>(k)) * resolution;
    for (std::size_t k = 0; k < ys.size(); ++k) ys[k] = origin_y + FT(static_cast<double>(k)) * resolution;
    exact_storage.reserve(rects.size());
    for (const auto& r : rects) {
      const FT& x0 = xs[static_cast<std::size_t>(r[0])];
      const FT& y0 = ys[static_cast<std::size_t>(r[1])];
      const FT& x1 = xs[static_cast<std::size_t>(r[2])];
      const FT& y1 = ys[static_cast<std::size_t>(r[3])];
      ExactPolygon p;
      p.push_back(ExactPoint(x0, y0));
      p.push_back(ExactPoint(x1, y0));
      p.push_back(ExactPoint(x1, y1));
      p.push_back(ExactPoint(x0, y1));
      exact_storage.push_back(std::move(p));
    }
  });
  return exact_storage;
}

namespace {

std::string point_text(const Vec2& p) { return "(" + fmt(p.x) + ", " + fmt(p.y) + ")"; }

void check_bounds(const Bounds& b, const std::string& source) {
  for (const double v : {b.xmin, b.ymin, b.xmax, b.ymax}) {
    if (!std::isfinite(v)) throw InputError(source, "key 'bounds'", "must be finite numbers, got " + fmt(v));
  }
  if (!(b.xmin < b.xmax) || !(b.ymin < b.ymax)) {
    throw InputError(source, "key 'bounds'",
                     "must be [xmin, ymin, xmax, ymax] with xmin < xmax and ymin < ymax, got [" +
                         fmt(b.xmin) + ", " + fmt(b.ymin) + ", " + fmt(b.xmax) + ", " + fmt(b.ymax) + "]");
  }
}

}  // namespace

Map build_polygon_map(std::string source, std::string name, const Bounds& bounds,
                      std::vector<Polygon> obstacles) {
  check_bounds(bounds, source);
  auto impl = std::make_shared<MapImpl>();
  impl->exact_bounds =
      ExactBox(exact_decimal(Vec2{bounds.xmin, bounds.ymin}), exact_decimal(Vec2{bounds.xmax, bounds.ymax}));
  impl->exact_storage.reserve(obstacles.size());
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    Polygon& poly = obstacles[k];
    const std::string place = "obstacles[" + std::to_string(k) + "]";
    const std::size_t n = poly.size();
    if (n < 3)
      throw InputError(source, place, "a polygon needs at least 3 vertices, got " + std::to_string(n));
    for (std::size_t v = 0; v < n; ++v) {
      if (!std::isfinite(poly[v].x) || !std::isfinite(poly[v].y)) {
        throw InputError(source, place + "[" + std::to_string(v) + "]", "coordinates must be finite");
      }
    }
    ExactPolygon exact = exact_decimal(poly);
    for (std::size_t v = 0; v < n; ++v) {
      if (exact[v] == exact[(v + 1) % n]) {
        throw InputError(source, place,
                         "vertices " + std::to_string(v) + " and " + std::to_string((v + 1) % n) +
                             " coincide at " + point_text(poly[v]));
      }
    }
    bool collinear = true;
    for (std::size_t v = 2; v < n && collinear; ++v) {
      collinear = CGAL::collinear(exact[0], exact[1], exact[v]);
    }
    if (collinear)
      throw InputError(source, place, "degenerate polygon: all vertices are collinear (zero area)");
    if (!exact.is_simple()) {
      throw InputError(source, place, "polygon is not simple: two of its edges cross, touch or overlap");
    }
    if (exact.orientation() == CGAL::CLOCKWISE) {
      exact.reverse_orientation();
      std::reverse(poly.begin(), poly.end());
    }
    impl->exact_storage.push_back(std::move(exact));
  }
  impl->source = std::move(source);
  impl->name = std::move(name);
  impl->bounds = bounds;
  impl->obstacles = std::move(obstacles);
  return Map(std::move(impl));
}

Map build_grid_map(std::string source, std::string name, Raster raster) {
  auto impl = std::make_shared<MapImpl>();
  const int w = raster.width;
  const int h = raster.height;
  const double res = raster.resolution;
  const Vec2 o = raster.origin;
  impl->origin_x = exact_decimal(o.x);
  impl->origin_y = exact_decimal(o.y);
  impl->resolution = exact_decimal(res);
  impl->exact_bounds = ExactBox(
      ExactPoint(impl->origin_x, impl->origin_y),
      ExactPoint(impl->origin_x + FT(w) * impl->resolution, impl->origin_y + FT(h) * impl->resolution));
  impl->bounds = {o.x, o.y, o.x + w * res, o.y + h * res};
  impl->native_resolution = res;

  // Blocked cells merged into rectangles: the runs of each row, then equal runs of
  // consecutive rows.
  struct Run {
    int i0, i1;
    std::size_t rect;
  };
  std::vector<Run> previous;
  std::vector<Run> current;
  const auto wu = static_cast<std::size_t>(w);
  for (int j = 0; j < h; ++j) {
    current.clear();
    std::size_t p = 0;
    const uint8_t* row = raster.blocked.data() + static_cast<std::size_t>(j) * wu;
    for (int i = 0; i < w;) {
      if (row[i] == 0) {
        ++i;
        continue;
      }
      const int i0 = i;
      while (i < w && row[i] != 0) ++i;
      while (p < previous.size() && previous[p].i0 < i0) ++p;
      if (p < previous.size() && previous[p].i0 == i0 && previous[p].i1 == i) {
        impl->rects[previous[p].rect][3] = j + 1;
        current.push_back({i0, i, previous[p].rect});
      } else {
        impl->rects.push_back({i0, j, i, j + 1});
        current.push_back({i0, i, impl->rects.size() - 1});
      }
    }
    std::swap(previous, current);
  }
  impl->obstacles.reserve(impl->rects.size());
  for (const auto& r : impl->rects) {
    const double x0 = o.x + r[0] * res;
    const double y0 = o.y + r[1] * res;
    const double x1 = o.x + r[2] * res;
    const double y1 = o.y + r[3] * res;
    impl->obstacles.push_back({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}});
  }
  impl->source = std::move(source);
  impl->name = std::move(name);
  impl->raster = std::move(raster);
  return Map(std::move(impl));
}

}  // namespace detail

// ---------------------------------------------------------------------------------------
// Map accessors.

const std::string& Map::source() const { return impl_->source; }
const std::string& Map::name() const { return impl_->name; }
const Bounds& Map::bounds() const { return impl_->bounds; }
std::optional<double> Map::native_resolution() const { return impl_->native_resolution; }
const std::vector<Polygon>& Map::obstacles() const { return impl_->obstacles; }
const Raster* Map::raster() const { return impl_->raster ? &*impl_->raster : nullptr; }

// ---------------------------------------------------------------------------------------
// Grids.

using detail::ceil_clamped;
using detail::exact_decimal;
using detail::floor_clamped;
using detail::FT;
using detail::I64;

GridSpec choose_grid(const Map& map, std::optional<double> resolution, int max_log2_side) {
  if (max_log2_side < 0 || max_log2_side > kMaxLog2Side) {
    throw std::invalid_argument("choose_grid: max_log2_side must be in [0, 16]");
  }
  const double r = resolution ? *resolution : map.native_resolution().value_or(0.05);
  if (!std::isfinite(r) || !(r > 0.0)) {
    throw InputError(map.source(), "resolution",
                     "must be a positive finite number of metres per cell, got " + detail::fmt(r));
  }
  const detail::MapImpl& impl = map.impl();
  const FT R = exact_decimal(r);
  constexpr I64 kCap = I64{1} << 24;
  const I64 nx = ceil_clamped((impl.exact_bounds.xmax() - impl.exact_bounds.xmin()) / R, 1, kCap + 1);
  const I64 ny = ceil_clamped((impl.exact_bounds.ymax() - impl.exact_bounds.ymin()) / R, 1, kCap + 1);
  const I64 n = std::max(nx, ny);
  int log2 = 0;
  while ((I64{1} << log2) < n) ++log2;
  if (log2 > max_log2_side) {
    auto count = [&](I64 v) { return v > kCap ? "more than " + std::to_string(kCap) : std::to_string(v); };
    throw InputError(map.source(), "resolution",
                     "resolution " + detail::fmt(r) + " m needs " + count(nx) + " x " + count(ny) +
                         " cells (a grid side of 2^" + std::to_string(log2) + "), more than the limit of 2^" +
                         std::to_string(max_log2_side) + " = " + std::to_string(I64{1} << max_log2_side) +
                         " cells per side; choose a coarser resolution");
  }
  return {map.bounds().xmin, map.bounds().ymin, r, log2};
}

namespace {

struct Uv {
  FT u;
  FT v;
};

void check_spec(const Map& map, const GridSpec& spec) {
  if (!std::isfinite(spec.resolution) || !(spec.resolution > 0.0)) {
    throw InputError(
        map.source(), "resolution",
        "must be a positive finite number of metres per cell, got " + detail::fmt(spec.resolution));
  }
  if (spec.log2_side < 0 || spec.log2_side > kMaxLog2Side) {
    throw InputError(map.source(), "grid",
                     "log2_side must be in [0, 16], got " + std::to_string(spec.log2_side));
  }
  if (!std::isfinite(spec.x0) || !std::isfinite(spec.y0)) {
    throw InputError(map.source(), "grid", "the grid origin must be finite");
  }
}

class Marker {
 public:
  Marker(std::vector<uint8_t>& cells, I64 side, I64 ilo, I64 ihi)
      : cells_(cells), side_(side), ilo_(ilo), ihi_(ihi) {}
  void row(I64 j, I64 i0, I64 i1) {
    i0 = std::max(i0, ilo_);
    i1 = std::min(i1, ihi_);
    if (i0 > i1) return;
    uint8_t* base = cells_.data() + static_cast<std::size_t>(j * side_);
    std::fill(base + i0, base + i1 + 1, uint8_t{1});
  }

 private:
  std::vector<uint8_t>& cells_;
  I64 side_;
  I64 ilo_;
  I64 ihi_;
};

// Raster source: the cells of the source each grid cell overlaps (openly), per axis.
// Grid cell k covers [X0 + k R, X0 + (k+1) R]; source cell m covers [O + m S, O + (m+1) S].
// They overlap with positive length iff X0 + k R < O + (m+1) S and X0 + (k+1) R > O + m S,
// i.e. floor(t_k) <= m <= ceil(t_{k+1}) - 1 with t_k = (X0 + k R - O) / S.
std::vector<std::pair<I64, I64>> axis_map(const FT& X0, const FT& R, const FT& O, const FT& S, I64 side,
                                          I64 n, bool identity) {
  std::vector<std::pair<I64, I64>> out(static_cast<std::size_t>(side));
  if (identity) {
    for (I64 k = 0; k < side; ++k) out[static_cast<std::size_t>(k)] = {k, std::min(k, n - 1)};
    return out;
  }
  std::vector<I64> fl(static_cast<std::size_t>(side) + 1);
  std::vector<I64> cl(static_cast<std::size_t>(side) + 1);
  for (I64 k = 0; k <= side; ++k) {
    const FT t = (X0 + FT(static_cast<double>(k)) * R - O) / S;
    fl[static_cast<std::size_t>(k)] = floor_clamped(t, -1, n);
    cl[static_cast<std::size_t>(k)] = ceil_clamped(t, 0, n + 1);
  }
  for (I64 k = 0; k < side; ++k) {
    out[static_cast<std::size_t>(k)] = {std::max<I64>(fl[static_cast<std::size_t>(k)], 0),
                                        std::min<I64>(cl[static_cast<std::size_t>(k) + 1] - 1, n - 1)};
  }
  return out;
}

void rasterize_raster(const detail::MapImpl& impl, const GridSpec& spec, const FT& X0, const FT& Y0,
                      const FT& R, I64 ilo, I64 ihi, I64 jlo, I64 jhi, std::vector<uint8_t>& cells) {
  const Raster& src = *impl.raster;
  const I64 side = spec.side();
  const bool same_scale = spec.resolution == src.resolution;
  const auto cols =
      axis_map(X0, R, impl.origin_x, impl.resolution, side, src.width, same_scale && spec.x0 == src.origin.x);
  const auto rows = axis_map(Y0, R, impl.origin_y, impl.resolution, side, src.height,
                             same_scale && spec.y0 == src.origin.y);
  // 2D prefix sums of the source's blocked cells.
  const auto W = static_cast<std::size_t>(src.width);
  const auto H = static_cast<std::size_t>(src.height);
  std::vector<uint32_t> sum((W + 1) * (H + 1), 0);
  for (std::size_t j = 0; j < H; ++j) {
    uint32_t run = 0;
    for (std::size_t i = 0; i < W; ++i) {
      run += src.blocked[j * W + i] != 0 ? 1U : 0U;
      sum[(j + 1) * (W + 1) + i + 1] = sum[j * (W + 1) + i + 1] + run;
    }
  }
  const auto S = [&](I64 i, I64 j) {
    return sum[static_cast<std::size_t>(j) * (W + 1) + static_cast<std::size_t>(i)];
  };
  for (I64 j = jlo; j <= jhi; ++j) {
    const auto [m0, m1] = rows[static_cast<std::size_t>(j)];
    uint8_t* out = cells.data() + static_cast<std::size_t>(j * side);
    for (I64 i = ilo; i <= ihi; ++i) {
      const auto [k0, k1] = cols[static_cast<std::size_t>(i)];
      if (k0 > k1 || m0 > m1) continue;  // no source cell here (cannot happen inside bounds)
      const uint32_t count = S(k1 + 1, m1 + 1) - S(k0, m1 + 1) - S(k1 + 1, m0) + S(k0, m0);
      if (count > 0) out[i] = 1;
    }
  }
}

// One simple polygon, vertices in cell units. Marks every cell of rows [jlo, jhi] (the
// Marker clamps the columns) whose open interior meets the polygon's interior: (1) cells an edge passes
// through (an edge point inside the open cell), (2) cells whose centre lies inside the polygon. A cell
// meeting the interior either meets the boundary inside (1) or lies wholly inside (2); conversely (1) and (2)
// only mark such cells (a centre on the boundary is case 1).
void rasterize_polygon(const std::vector<Uv>& pts, I64 jlo, I64 jhi, Marker& mark) {
  const std::size_t n = pts.size();
  const I64 lo = -2;
  const I64 hi = (I64{1} << 17) + 2;
  const FT half(0.5);

  // (1) Edges, row by row: within row j's closed strip [j, j+1] the edge spans x in
  // [xa, xb]; it meets the open cell (i, i+1) x (j, j+1) iff xa < i+1 and xb > i, i.e.
  // floor(xa) <= i <= ceil(xb) - 1 (an edge lying on the line y = j meets no open cell).
  for (std::size_t k = 0; k < n; ++k) {
    const Uv* a = &pts[k];
    const Uv* b = &pts[(k + 1) % n];
    if (b->v < a->v) std::swap(a, b);
    const I64 ja = floor_clamped(a->v, lo, hi);
    const I64 jb = ceil_clamped(b->v, lo, hi) - 1;
    const I64 j0 = std::max(ja, jlo);
    const I64 j1 = std::min(jb, jhi);
    if (j0 > j1) continue;
    if (a->v == b->v) {  // horizontal, strictly inside row j0
      mark.row(j0, std::min(floor_clamped(a->u, lo, hi), floor_clamped(b->u, lo, hi)),
               std::max(ceil_clamped(a->u, lo, hi), ceil_clamped(b->u, lo, hi)) - 1);
      continue;
    }
    if (a->u == b->u) {  // vertical
      const I64 i0 = floor_clamped(a->u, lo, hi);
      const I64 i1 = ceil_clamped(a->u, lo, hi) - 1;
      for (I64 j = j0; j <= j1; ++j) mark.row(j, i0, i1);
      continue;
    }
    const FT slope = (b->u - a->u) / (b->v - a->v);
    const auto x_at = [&](I64 y) { return a->u + (FT(static_cast<double>(y)) - a->v) * slope; };
    // Bottom of row j0's piece: a itself, or the crossing with y = j0 when clamped.
    FT x = j0 == ja ? a->u : x_at(j0);
    I64 f = floor_clamped(x, lo, hi);
    I64 c = ceil_clamped(x, lo, hi);
    for (I64 j = j0; j <= j1; ++j) {
      x = j == jb ? b->u : x_at(j + 1);  // top of row j's piece
      const I64 f2 = floor_clamped(x, lo, hi);
      const I64 c2 = ceil_clamped(x, lo, hi);
      mark.row(j, std::min(f, f2), std::max(c, c2) - 1);
      f = f2;
      c = c2;
    }
  }

  // (2) Centres, by a scanline along y = j + 1/2 per row. Edge (a, b) crosses it (half-open
  // rule) iff min v <= j + 1/2 < max v, i.e. ceil(min v - 1/2) <= j <= ceil(max v - 1/2) - 1.
  struct Active {
    I64 j0, j1;
    std::size_t edge;
    FT slope;
  };
  std::vector<Active> edges;
  for (std::size_t k = 0; k < n; ++k) {
    const Uv& a = pts[k];
    const Uv& b = pts[(k + 1) % n];
    const FT& vmin = a.v < b.v ? a.v : b.v;
    const FT& vmax = a.v < b.v ? b.v : a.v;
    const I64 j0 = std::max(ceil_clamped(vmin - half, lo, hi), jlo);
    const I64 j1 = std::min(ceil_clamped(vmax - half, lo, hi) - 1, jhi);
    if (j0 > j1) continue;
    edges.push_back({j0, j1, k, (b.u - a.u) / (b.v - a.v)});
  }
  if (edges.empty()) return;
  std::sort(edges.begin(), edges.end(), [](const Active& x, const Active& y) { return x.j0 < y.j0; });
  I64 jmin = edges.front().j0;
  I64 jmax = jmin;
  for (const Active& e : edges) jmax = std::max(jmax, e.j1);
  std::vector<const Active*> active;
  std::vector<FT> xs;
  std::size_t next = 0;
  for (I64 j = jmin; j <= jmax; ++j) {
    while (next < edges.size() && edges[next].j0 == j) active.push_back(&edges[next++]);
    active.erase(std::remove_if(active.begin(), active.end(), [j](const Active* e) { return e->j1 < j; }),
                 active.end());
    if (active.empty()) continue;
    const FT yc = FT(static_cast<double>(j)) + half;
    xs.clear();
    for (const Active* e : active) {
      const Uv& a = pts[e->edge];
      xs.push_back(a.u + (yc - a.v) * e->slope);
    }
    if (xs.size() % 2 != 0) throw std::logic_error("rasterize: odd number of scanline crossings");
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      // centres i + 1/2 in [x_k, x_{k+1}]
      mark.row(j, ceil_clamped(xs[k] - half, lo, hi), floor_clamped(xs[k + 1] - half, lo, hi));
    }
  }
}

}  // namespace

BlockedGrid rasterize(const Map& map, const GridSpec& spec) {
  check_spec(map, spec);
  const detail::MapImpl& impl = map.impl();
  const I64 side = spec.side();
  BlockedGrid grid{spec, std::vector<uint8_t>(static_cast<std::size_t>(side * side), 1)};
  const FT X0 = exact_decimal(spec.x0);
  const FT Y0 = exact_decimal(spec.y0);
  const FT R = exact_decimal(spec.resolution);

  // Cells entirely inside the bounds: X0 + i R >= xmin and X0 + (i+1) R <= xmax.
  const auto& eb = impl.exact_bounds;
  const I64 ilo = ceil_clamped((eb.xmin() - X0) / R, 0, side);
  const I64 ihi = floor_clamped((eb.xmax() - X0) / R, 0, side) - 1;
  const I64 jlo = ceil_clamped((eb.ymin() - Y0) / R, 0, side);
  const I64 jhi = floor_clamped((eb.ymax() - Y0) / R, 0, side) - 1;
  if (ilo > ihi || jlo > jhi) return grid;
  for (I64 j = jlo; j <= jhi; ++j) {
    std::fill(grid.cells.begin() + j * side + ilo, grid.cells.begin() + j * side + ihi + 1, uint8_t{0});
  }

  if (impl.raster) {
    rasterize_raster(impl, spec, X0, Y0, R, ilo, ihi, jlo, jhi, grid.cells);
    return grid;
  }
  Marker mark(grid.cells, side, ilo, ihi);
  std::vector<Uv> pts;
  for (const detail::ExactPolygon& poly : impl.exact_obstacles()) {
    // Quick reject on the double approximation of the bounding box.
    const CGAL::Bbox_2 bb = poly.bbox();
    const double x_lo = (bb.xmin() - spec.x0) / spec.resolution;
    const double x_hi = (bb.xmax() - spec.x0) / spec.resolution;
    const double y_lo = (bb.ymin() - spec.y0) / spec.resolution;
    const double y_hi = (bb.ymax() - spec.y0) / spec.resolution;
    const double slack =
        1e-6 * (1.0 + std::max({std::abs(x_lo), std::abs(x_hi), std::abs(y_lo), std::abs(y_hi)}));
    if (x_hi < static_cast<double>(ilo) - slack || x_lo > static_cast<double>(ihi + 1) + slack ||
        y_hi < static_cast<double>(jlo) - slack || y_lo > static_cast<double>(jhi + 1) + slack) {
      continue;
    }
    pts.clear();
    for (auto v = poly.vertices_begin(); v != poly.vertices_end(); ++v) {
      pts.push_back({(v->x() - X0) / R, (v->y() - Y0) / R});
    }
    rasterize_polygon(pts, jlo, jhi, mark);
  }
  return grid;
}

}  // namespace mvnplan::geometry
