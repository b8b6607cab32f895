// Differential tests against brute force with exact CGAL numbers (the CGAL way): swept
// hulls, robot masks and rasterisation on random inputs, seeded. The oracle for "positive
// overlap" is the exact area of the polygon clipped to the box (Sutherland-Hodgman), an
// algorithm independent of the library's (and free of CGAL's arrangements, whose iterators
// trip UBSan's vptr check).
#include <CGAL/convex_hull_2.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <random>

#include "map_impl.hpp"
#include "mvnplan/geometry/grid.hpp"
#include "mvnplan/geometry/map.hpp"
#include "mvnplan/geometry/robot.hpp"
#include "mvnplan/geometry/robot_model.hpp"
#include "mvnplan/geometry/sectors.hpp"
#include "test_util.hpp"

namespace mvnplan::geometry {
namespace {

using detail::exact_binary;
using detail::exact_decimal;
using detail::ExactBox;
using detail::ExactPoint;
using detail::ExactPolygon;
using detail::FT;
constexpr double kPi = std::numbers::pi;

double round_to(double v, double step) { return std::round(v / step) * step; }

/// Exact area of polygon p (simple, CCW) clipped to the box [x0, x1] x [y0, y1]. For a
/// non-convex p the clipped ring may contain zero-width bridges along the box, which add no
/// area; so the result is the area of the intersection, > 0 iff the interiors overlap.
FT clipped_area(const ExactPolygon& p, const FT& x0, const FT& y0, const FT& x1, const FT& y1) {
  std::vector<ExactPoint> ring(p.vertices_begin(), p.vertices_end());
  // Keeps the side where side(q) >= 0 of the line side(q) = 0; `cut` is the crossing point.
  const auto clip = [&ring](const auto& side, const auto& cut) {
    std::vector<ExactPoint> out;
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const ExactPoint& prev = ring[(k + ring.size() - 1) % ring.size()];
      const ExactPoint& cur = ring[k];
      const bool in_cur = side(cur) >= 0;
      const bool in_prev = side(prev) >= 0;
      if (in_cur != in_prev) out.push_back(cut(prev, cur));
      if (in_cur) out.push_back(cur);
    }
    ring = std::move(out);
  };
  const auto at_x = [](const FT& x) {
    return [x](const ExactPoint& a, const ExactPoint& b) {
      return ExactPoint(x, a.y() + (x - a.x()) * (b.y() - a.y()) / (b.x() - a.x()));
    };
  };
  const auto at_y = [](const FT& y) {
    return [y](const ExactPoint& a, const ExactPoint& b) {
      return ExactPoint(a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y()), y);
    };
  };
  clip([&](const ExactPoint& q) { return q.x() - x0; }, at_x(x0));
  clip([&](const ExactPoint& q) { return x1 - q.x(); }, at_x(x1));
  clip([&](const ExactPoint& q) { return q.y() - y0; }, at_y(y0));
  clip([&](const ExactPoint& q) { return y1 - q.y(); }, at_y(y1));
  FT area2(0);
  for (std::size_t k = 0; k < ring.size(); ++k) {
    const ExactPoint& a = ring[k];
    const ExactPoint& b = ring[(k + 1) % ring.size()];
    area2 += a.x() * b.y() - a.y() * b.x();
  }
  return area2 / 2;
}

bool overlaps(const ExactPolygon& p, const FT& x0, const FT& y0, const FT& x1, const FT& y1) {
  return clipped_area(p, x0, y0, x1, y1) > 0;
}

/// A random convex footprint, coordinates rounded to millimetres; P inside or outside.
Robot random_robot(std::mt19937& rng) {
  std::uniform_real_distribution<double> ux(-0.6, 1.2);
  std::uniform_real_distribution<double> uy(-0.6, 0.6);
  for (;;) {
    const int n = 3 + static_cast<int>(rng() % 8);
    std::vector<ExactPoint> pts;
    const bool shift = rng() % 4 == 0;  // P outside the footprint sometimes
    for (int k = 0; k < n; ++k) {
      const double x = round_to(ux(rng) + (shift ? 1.0 : 0.0), 0.001);
      const double y = round_to(uy(rng), 0.001);
      pts.emplace_back(x, y);
    }
    std::vector<ExactPoint> hull;
    CGAL::convex_hull_2(pts.begin(), pts.end(), std::back_inserter(hull));
    if (hull.size() < 3) continue;
    std::vector<Vec2> fp;
    for (const auto& p : hull) fp.push_back({CGAL::to_double(p.x()), CGAL::to_double(p.y())});
    if (rng() % 2 == 0) std::reverse(fp.begin(), fp.end());  // clockwise input too
    try {
      return Robot::from_footprint("random", fp);
    } catch (const InputError&) {
      continue;  // e.g. collinear after rounding
    }
  }
}

TEST(geometry_exact, DecimalConversion) {
  EXPECT_EQ(exact_decimal(0.05), FT(1) / FT(20));
  EXPECT_EQ(exact_decimal(0.1) * FT(3), exact_decimal(0.3));
  EXPECT_EQ(exact_decimal(-2.5), FT(-2.5));
  EXPECT_EQ(exact_decimal(1e-300) * exact_decimal(1e300), FT(1));
  EXPECT_EQ(exact_decimal(123456789.0), FT(123456789));
  EXPECT_EQ(exact_decimal(0.123), FT(123) / FT(1000));
  EXPECT_EQ(exact_decimal(-7.25e-5), FT(-725) / FT(10000000));
  EXPECT_NE(exact_decimal(0.05), exact_binary(0.05));
  // A wall at x = 1.0 lies exactly on the boundary of cells 19 and 20 of a 0.05 m grid.
  const ExactBox c = detail::exact_cell(GridSpec{0, 0, 0.05, 5}, 19, 0);
  EXPECT_EQ(c.xmax(), FT(1));
  for (const double v : {0.0, 3.0, -1e-7, 6.02e23, 0.7, 1.0 / 3.0}) {
    // The decimal is within half an ulp of v (CGAL's to_double may be off by an ulp).
    EXPECT_LE(std::abs(CGAL::to_double(exact_decimal(v)) - v),
              2 * std::abs(std::nextafter(v, 2 * v + 1) - v));
  }
}

TEST(geometry_exact, FloorAndCeil) {
  EXPECT_EQ(detail::floor_clamped(FT(3), -10, 10), 3);
  EXPECT_EQ(detail::ceil_clamped(FT(3), -10, 10), 3);
  EXPECT_EQ(detail::floor_clamped(exact_decimal(0.3) / exact_decimal(0.1), -10, 10), 3);
  EXPECT_EQ(detail::floor_clamped(FT(0.3) / FT(0.1), -10, 10), 2);  // binary 0.3 / 0.1 < 3
  EXPECT_EQ(detail::ceil_clamped(FT(-2.5), -10, 10), -2);
  EXPECT_EQ(detail::floor_clamped(FT(-2.5), -10, 10), -3);
  EXPECT_EQ(detail::floor_clamped(FT(1e300), -10, 10), 10);
  EXPECT_EQ(detail::ceil_clamped(FT(-1e300), -10, 10), -10);
}

// ---- Swept hulls -------------------------------------------------------------------------

TEST(geometry_exact, SweptHullContainsEveryRotatedFootprintAndP) {
  std::mt19937 rng(1997);
  for (int trial = 0; trial < 12; ++trial) {
    const Robot robot = random_robot(rng);
    for (const int n : {1, 2, 4, 8, 32, 256}) {
      for (int s = 0; s < n; s += std::max(1, n / 4) + (trial % 2)) {
        const ExactPolygon hull = detail::exact_swept_hull(robot, s, n);
        ASSERT_TRUE(hull.is_convex());
        ASSERT_EQ(hull.orientation(), CGAL::COUNTERCLOCKWISE);
        EXPECT_NE(hull.bounded_side(ExactPoint(0, 0)), CGAL::ON_UNBOUNDED_SIDE);
        // Dense sampling of the sector, both end headings included.
        const double lo = sector_lo(s, n);
        const double hi = sector_hi(s, n);
        const int samples = 120;
        for (int k = 0; k <= samples; ++k) {
          const double th = lo + (hi - lo) * k / samples;
          const double c = std::cos(th);
          const double sn = std::sin(th);
          for (const Vec2& v : robot.footprint()) {
            const ExactPoint p(c * v.x - sn * v.y, sn * v.x + c * v.y);
            ASSERT_NE(hull.bounded_side(p), CGAL::ON_UNBOUNDED_SIDE)
                << "n " << n << " s " << s << " theta " << th;
          }
        }
        // Not absurdly loose: every vertex within the tangent cap of the largest circle.
        const double cap = (robot.radius() * (1 + 1e-9) + 1e-12) / std::cos(kPi / 32) * (1 + 1e-8);
        for (const Vec2& v : swept_hull(robot, s, n)) EXPECT_LE(std::hypot(v.x, v.y), cap);
      }
    }
  }
}

// ---- Robot masks ---------------------------------------------------------------------------

// Positive-area overlap of a convex CCW polygon with the open square (a-1, a+1) x (b-1, b+1):
// not separated by any axis of either polygon (non-strict), exact.
bool sat_overlap(const std::vector<ExactPoint>& h, int a, int b) {
  const FT x0(a - 1), x1(a + 1), y0(b - 1), y1(b + 1);
  FT hx0 = h[0].x(), hx1 = h[0].x(), hy0 = h[0].y(), hy1 = h[0].y();
  for (const auto& p : h) {
    hx0 = std::min(hx0, p.x());
    hx1 = std::max(hx1, p.x());
    hy0 = std::min(hy0, p.y());
    hy1 = std::max(hy1, p.y());
  }
  if (hx1 <= x0 || hx0 >= x1 || hy1 <= y0 || hy0 >= y1) return false;
  const ExactPoint corners[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  for (std::size_t k = 0; k < h.size(); ++k) {
    const ExactPoint& p = h[k];
    const ExactPoint& q = h[(k + 1) % h.size()];
    bool all_outside = true;  // every corner on or right of the edge line
    for (const auto& c : corners) all_outside = all_outside && CGAL::orientation(p, q, c) != CGAL::LEFT_TURN;
    if (all_outside) return false;
  }
  return true;
}

TEST(geometry_exact, SectorMaskMatchesBruteForce) {
  std::mt19937 rng(61);
  int checked = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const Robot robot = random_robot(rng);
    const double resolutions[] = {0.05, 0.1, 0.13, 0.25, 0.5};
    const double r = resolutions[trial % 5];
    for (const int n : {1, 4, 16, 128}) {
      const int s = static_cast<int>(rng() % static_cast<unsigned>(n));
      const SectorMask mask = robot_sector_mask(robot, s, n, r);
      std::vector<ExactPoint> h;
      const FT R = exact_decimal(r);
      for (const Vec2& v : swept_hull(robot, s, n)) h.emplace_back(FT(v.x) / R, FT(v.y) / R);
      const int reach = static_cast<int>(std::ceil(robot.radius() * 1.01 / r)) + 3;
      int in_mask = 0;
      for (int b = -reach; b <= reach; ++b) {
        for (int a = -reach; a <= reach; ++a) {
          const bool want = sat_overlap(h, a, b);
          ASSERT_EQ(mask.contains(a, b), want)
              << "a " << a << " b " << b << " n " << n << " s " << s << " r " << r;
          in_mask += want ? 1 : 0;
          // The clipped area agrees with the axis test near the mask's border.
          if (want != sat_overlap(h, a + 1, b) || want != sat_overlap(h, a, b + 1)) {
            const ExactPolygon hp(h.begin(), h.end());
            EXPECT_EQ(overlaps(hp, FT(a - 1), FT(b - 1), FT(a + 1), FT(b + 1)), want);
            ++checked;
          }
        }
      }
      EXPECT_EQ(static_cast<std::size_t>(in_mask), mask.cell_count());
      EXPECT_GT(mask.b_min, -reach);
      EXPECT_LT(mask.b_max(), reach);
    }
  }
  EXPECT_GT(checked, 100);
}

// The mask's meaning: P anywhere in the closed cell (0, 0), heading anywhere in the sector;
// every grid cell the footprint overlaps (positive area) is (a, b) in D_s.
TEST(geometry_exact, SectorMaskCoversEveryConfigurationOfTheCell) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int trial = 0; trial < 6; ++trial) {
    const Robot robot = random_robot(rng);
    const double r = trial % 2 == 0 ? 0.2 : 0.15;
    const FT R = exact_decimal(r);
    for (const int n : {2, 8, 64}) {
      const int s = static_cast<int>(rng() % static_cast<unsigned>(n));
      const SectorMask mask = robot_sector_mask(robot, s, n, r);
      for (int sample = 0; sample < 12; ++sample) {
        // Corners and edges of the cell and of the sector are the worst cases.
        const double px = sample < 4 ? (sample % 2) * r : u01(rng) * r;
        const double py = sample < 4 ? (sample / 2) * r : (sample < 6 ? 0.0 : u01(rng) * r);
        const double th = sample % 3 == 0   ? sector_lo(s, n)
                          : sample % 3 == 1 ? sector_hi(s, n)
                                            : sector_lo(s, n) + u01(rng) * 2 * kPi / n;
        ExactPolygon body;
        const double c = std::cos(th), sn = std::sin(th);
        for (const Vec2& v : robot.footprint())
          body.push_back(exact_binary(Vec2{px + c * v.x - sn * v.y, py + sn * v.x + c * v.y}));
        const CGAL::Bbox_2 bb = body.bbox();
        for (int b = static_cast<int>(std::floor(bb.ymin() / r)) - 1;
             b <= static_cast<int>(std::ceil(bb.ymax() / r)); ++b) {
          for (int a = static_cast<int>(std::floor(bb.xmin() / r)) - 1;
               a <= static_cast<int>(std::ceil(bb.xmax() / r)); ++a) {
            if (mask.contains(a, b)) continue;
            ASSERT_FALSE(overlaps(body, FT(a) * R, FT(b) * R, FT(a + 1) * R, FT(b + 1) * R))
                << "cell " << a << "," << b << " theta " << th;
          }
        }
      }
    }
  }
}

// ---- Rasterisation ---------------------------------------------------------------------------

/// A random simple polygon: star-shaped around a centre, vertices at sorted angles
/// (regenerated until it is still simple after snapping the coordinates).
Polygon random_star(std::mt19937& rng, double cx, double cy, double rmax, double snap) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (;;) {
    const int n = 3 + static_cast<int>(rng() % 9);
    std::vector<double> angles;
    for (int k = 0; k < n; ++k) angles.push_back(u(rng) * 2 * kPi);
    std::sort(angles.begin(), angles.end());
    Polygon p;
    for (const double a : angles) {
      const double rr = rmax * (0.2 + 0.8 * u(rng));
      p.push_back({round_to(cx + rr * std::cos(a), snap), round_to(cy + rr * std::sin(a), snap)});
    }
    try {
      (void)Map::from_polygons("star", {-1e3, -1e3, 1e3, 1e3}, {p});
      return p;
    } catch (const InputError&) {
    }
  }
}

/// Random obstacles: star polygons, grid-aligned rectangles (touching cells exactly) and
/// triangles with vertices on grid lines; some stick out of the bounds.
std::vector<Polygon> random_obstacles(std::mt19937& rng, const Bounds& b, double r) {
  std::uniform_real_distribution<double> ux(b.xmin - 0.2, b.xmax + 0.2);
  std::uniform_real_distribution<double> uy(b.ymin - 0.2, b.ymax + 0.2);
  std::vector<Polygon> out;
  const int count = 2 + static_cast<int>(rng() % 6);
  for (int k = 0; k < count; ++k) {
    const int kind = static_cast<int>(rng() % 3);
    if (kind == 0) {
      out.push_back(random_star(rng, ux(rng), uy(rng), 0.6, 0.001));
    } else if (kind == 1) {
      const double x0 = round_to(ux(rng), r), y0 = round_to(uy(rng), r);
      const double w = r * static_cast<double>(1 + rng() % 6), h = r * static_cast<double>(1 + rng() % 6);
      out.push_back({{x0, y0}, {x0 + w, y0}, {x0 + w, y0 + h}, {x0, y0 + h}});
    } else {
      Polygon t;
      for (int v = 0; v < 3; ++v) t.push_back({round_to(ux(rng), r / 2), round_to(uy(rng), r / 2)});
      out.push_back(t);
    }
  }
  return out;
}

/// Brute force: every cell decided on its own by the exact clipped area.
std::vector<uint8_t> brute_force(const Map& map, const GridSpec& spec) {
  const auto& impl = map.impl();
  const int side = spec.side();
  std::vector<uint8_t> out(static_cast<std::size_t>(side * side), 0);
  const auto& obstacles = impl.exact_obstacles();
  for (int j = 0; j < side; ++j) {
    for (int i = 0; i < side; ++i) {
      const ExactBox c = detail::exact_cell(spec, i, j);
      const ExactBox& bd = impl.exact_bounds;
      bool blocked =
          c.xmin() < bd.xmin() || c.xmax() > bd.xmax() || c.ymin() < bd.ymin() || c.ymax() > bd.ymax();
      for (std::size_t k = 0; k < obstacles.size() && !blocked; ++k) {
        const CGAL::Bbox_2 ob = obstacles[k].bbox();
        if (ob.xmax() < CGAL::to_double(c.xmin()) - 1e-9 || ob.xmin() > CGAL::to_double(c.xmax()) + 1e-9 ||
            ob.ymax() < CGAL::to_double(c.ymin()) - 1e-9 || ob.ymin() > CGAL::to_double(c.ymax()) + 1e-9) {
          continue;
        }
        blocked = overlaps(obstacles[k], c.xmin(), c.ymin(), c.xmax(), c.ymax());
      }
      out[static_cast<std::size_t>(j * side + i)] = blocked ? 1 : 0;
    }
  }
  return out;
}

TEST(geometry_exact, RasterizePolygonMapsMatchesBruteForce) {
  std::mt19937 rng(424242);
  const double resolutions[] = {0.05, 0.1, 0.25, 0.3, 0.07};
  std::size_t blocked_total = 0;
  for (int trial = 0; trial < 16; ++trial) {
    const double r = resolutions[trial % 5];
    const Bounds b{round_to(-1.0 + 0.5 * (trial % 3), 0.01), -0.5, 0.0, 0.0};
    const Bounds bounds{b.xmin, b.ymin,
                        b.xmin + r * (5 + static_cast<int>(rng() % 20)) + (trial % 4 == 0 ? 0.013 : 0.0),
                        b.ymin + r * (5 + static_cast<int>(rng() % 20))};
    const Map map = Map::from_polygons("random", bounds, random_obstacles(rng, bounds, r));
    std::vector<GridSpec> specs = {choose_grid(map, r)};
    // Shifted grids: partial cells at the bounds, obstacles off the cell lines.
    specs.push_back({bounds.xmin - 1.5 * r, bounds.ymin + 0.5 * r, r, specs[0].log2_side + (trial % 2)});
    specs.push_back({bounds.xmin, bounds.ymin, r * 0.7, specs[0].log2_side + 1});
    for (const GridSpec& spec : specs) {
      const BlockedGrid g = rasterize(map, spec);
      const auto want = brute_force(map, spec);
      std::size_t mismatches = 0;
      for (std::size_t k = 0; k < want.size(); ++k) mismatches += g.cells[k] != want[k] ? 1 : 0;
      ASSERT_EQ(mismatches, 0U) << "trial " << trial << " r " << spec.resolution << " x0 " << spec.x0;
      blocked_total += g.blocked_count();
    }
  }
  EXPECT_GT(blocked_total, 1000U);
}

Raster random_raster(std::mt19937& rng, int w, int h, double res, Vec2 origin) {
  Raster r{w, h, res, origin, std::vector<uint8_t>(static_cast<std::size_t>(w * h), 0)};
  for (auto& c : r.blocked) c = rng() % 3 == 0 ? 1 : 0;
  return r;
}

TEST(geometry_exact, RasterizeGridMapsAtOtherResolutionsMatchesBruteForce) {
  std::mt19937 rng(99);
  for (int trial = 0; trial < 12; ++trial) {
    const double res = trial % 2 == 0 ? 0.05 : 1.0;
    const Raster raster =
        random_raster(rng, 9 + trial % 4, 7 + trial % 3, res, {trial % 3 == 0 ? -0.35 : 0.0, 0.1});
    const Map map = Map::from_raster("grid", raster);
    // The exact rectangles cover exactly the blocked cells.
    const auto& rects = map.impl().exact_obstacles();
    ASSERT_EQ(rects.size(), map.obstacles().size());
    FT area(0);
    for (const auto& p : rects) area += p.area();
    EXPECT_EQ(area, FT(static_cast<double>(raster.blocked_count())) * map.impl().resolution *
                        map.impl().resolution);
    const double x0 = raster.origin.x, y0 = raster.origin.y;
    for (const GridSpec& spec :
         {GridSpec{x0, y0, res, 4}, GridSpec{x0, y0, 0.7 * res, 5}, GridSpec{x0, y0, 2.5 * res, 3},
          GridSpec{x0 - 0.5 * res, y0 + 0.25 * res, res, 4}, GridSpec{x0 + 0.3 * res, y0, 1.3 * res, 4}}) {
      const BlockedGrid g = rasterize(map, spec);
      ASSERT_EQ(g.cells, brute_force(map, spec))
          << "trial " << trial << " r " << spec.resolution << " x0 " << spec.x0;
    }
    // The polygon path agrees with the raster path on the same rectangles (exact doubles).
    if (res == 1.0) {
      const Map poly = Map::from_polygons("rects", map.bounds(), map.obstacles());
      for (const GridSpec& spec : {GridSpec{x0, y0, 1.0, 4}, GridSpec{x0 - 0.25, y0, 0.75, 4}}) {
        EXPECT_EQ(rasterize(poly, spec).cells, rasterize(map, spec).cells);
      }
    }
  }
}

TEST(geometry_exact, RasterizeIsFastOnLargeGrids) {
  std::mt19937 rng(5);
  const Bounds bounds{0, 0, 51.2, 51.2};
  std::vector<Polygon> obstacles;
  std::uniform_real_distribution<double> u(0.0, 51.2);
  for (int k = 0; k < 60; ++k) obstacles.push_back(random_star(rng, u(rng), u(rng), 4.0, 0.01));
  for (int k = 0; k < 40; ++k) {
    const double x = round_to(u(rng), 0.05), y = round_to(u(rng), 0.05);
    obstacles.push_back({{x, y}, {x + 2.0, y}, {x + 2.0, y + 0.1}, {x, y + 0.1}});  // walls on cell lines
  }
  const Map map = Map::from_polygons("big", bounds, obstacles);
  const GridSpec spec = choose_grid(map);  // 0.05 m -> 1024 x 1024
  ASSERT_EQ(spec.side(), 1024);
  const auto t0 = std::chrono::steady_clock::now();
  const BlockedGrid g = rasterize(map, spec);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "[ rasterize ] 1024^2 polygon map, 100 obstacles: " << ms << " ms, " << g.blocked_count()
            << " blocked\n";
  EXPECT_LT(ms, 1000.0);
  // Spot check against brute force on a window of cells.
  const auto& obs = map.impl().exact_obstacles();
  for (int j = 500; j < 540; ++j) {
    for (int i = 300; i < 340; ++i) {
      const ExactBox c = detail::exact_cell(spec, i, j);
      bool want = false;
      for (const auto& o : obs) {
        const CGAL::Bbox_2 ob = o.bbox();
        if (ob.xmax() < CGAL::to_double(c.xmin()) - 1e-9 || ob.xmin() > CGAL::to_double(c.xmax()) + 1e-9 ||
            ob.ymax() < CGAL::to_double(c.ymin()) - 1e-9 || ob.ymin() > CGAL::to_double(c.ymax()) + 1e-9) {
          continue;
        }
        want = want || overlaps(o, c.xmin(), c.ymin(), c.xmax(), c.ymax());
      }
      ASSERT_EQ(g.blocked(i, j), want) << i << "," << j;
    }
  }
}

TEST(geometry_exact, RasterizeSharedMapsAtOtherResolutions) {
  // 0.08 / 0.05 = 1.6 / 1 = 8/5 exactly in decimal (0.05 * 1.6 in double is not 0.08).
  for (const auto& [name, r] :
       {std::pair{"nav2/depot.yaml", 0.08}, std::pair{"movingai/8room_000.map", 1.6}}) {
    const Map map = Map::load(test::public_map(name));
    const GridSpec spec = choose_grid(map, r);
    const auto t0 = std::chrono::steady_clock::now();
    const BlockedGrid g = rasterize(map, spec);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "[ rasterize ] " << name << " at " << r << " m (" << spec.side() << "^2): " << ms << " ms\n";
    // Each grid cell is blocked iff one of the source cells it overlaps openly is (checked
    // here with doubles away from cell lines: r/res = 1.6, lines meet every 5 cells).
    const Raster& src = *map.raster();
    std::size_t mismatches = 0;
    for (int j = 0; j < g.side(); ++j) {
      for (int i = 0; i < g.side(); ++i) {
        const int k0 = (i * 8) / 5, k1 = ((i + 1) * 8 + 4) / 5 - 1;  // floor(1.6 i), ceil(1.6 (i+1)) - 1
        const int m0 = (j * 8) / 5, m1 = ((j + 1) * 8 + 4) / 5 - 1;
        bool want = k1 >= src.width || m1 >= src.height;
        for (int m = m0; m <= m1 && !want; ++m) {
          for (int k = k0; k <= k1 && !want; ++k) want = src.is_blocked(k, m);
        }
        mismatches += g.blocked(i, j) != want ? 1 : 0;
      }
    }
    EXPECT_EQ(mismatches, 0U);
    EXPECT_LT(ms, 1000.0);
  }
}

}  // namespace
}  // namespace mvnplan::geometry
