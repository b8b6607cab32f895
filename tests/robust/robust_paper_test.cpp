// The paper's robust planner (section 8, paper.hpp): the exact supercover of the ray tracing
// against brute force, the quadrilateral's cells against brute force, each of Cases 1, 2 and
// 3 on a small constructed map, the relocalisations {0, last}, no certificate, the
// risk-weighted A* re-plan, and every limit that can end or cut it.
#include "mvnplan/robust/paper.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <set>

#include "mvnplan/cspace/from_geometry.hpp"

namespace mvnplan::robust {
namespace {

using geometry::Vec2;
__extension__ using i128 = __int128;
constexpr int64_t S = int64_t{1} << kSupercoverBits;

// ---- Supercover against brute force ------------------------------------------------------

// The closed square of cell (i, j) meets the closed segment a b (separating axes, exact).
bool square_meets_segment(int64_t i, int64_t j, FixedPoint a, FixedPoint b) {
  const int64_t x0 = i * S, x1 = (i + 1) * S, y0 = j * S, y1 = (j + 1) * S;
  if (std::max(a.x, b.x) < x0 || std::min(a.x, b.x) > x1 || std::max(a.y, b.y) < y0 || std::min(a.y, b.y) > y1) {
    return false;
  }
  int pos = 0, neg = 0;
  for (const auto& [cx, cy] : {std::pair{x0, y0}, std::pair{x1, y0}, std::pair{x0, y1}, std::pair{x1, y1}}) {
    const i128 cr = static_cast<i128>(b.x - a.x) * (cy - a.y) - static_cast<i128>(b.y - a.y) * (cx - a.x);
    pos += cr > 0;
    neg += cr < 0;
  }
  return !(pos == 4 || neg == 4);
}

int64_t floor_cell(int64_t v) { return v >= 0 ? v / S : -((-v + S - 1) / S); }

std::set<std::pair<int64_t, int64_t>> brute_force(FixedPoint a, FixedPoint b) {
  std::set<std::pair<int64_t, int64_t>> out;
  for (int64_t j = floor_cell(std::min(a.y, b.y)) - 2; j <= floor_cell(std::max(a.y, b.y)) + 2; ++j) {
    for (int64_t i = floor_cell(std::min(a.x, b.x)) - 2; i <= floor_cell(std::max(a.x, b.x)) + 2; ++i) {
      if (square_meets_segment(i, j, a, b)) out.insert({i, j});
    }
  }
  return out;
}

TEST(PaperSupercover, MatchesBruteForceOnRandomSegments) {
  std::mt19937_64 rng(2024);
  std::uniform_int_distribution<int64_t> coord(-6 * S, 18 * S), small(-3, 14), kind(0, 5);
  int through_corners = 0, on_lines = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    FixedPoint a{coord(rng), coord(rng)}, b{coord(rng), coord(rng)};
    switch (kind(rng)) {
      case 0: a = {small(rng) * S, small(rng) * S}, b = {small(rng) * S, small(rng) * S}; break;  // lattice points
      case 1: b.x = a.x; break;                                                                   // vertical
      case 2: b.y = a.y = small(rng) * S; break;                                                  // along a grid line
      case 3: {  // a diagonal through grid corners, from a corner offset by a fraction
        const int64_t d = small(rng) + 4, off = coord(rng) % S;
        a = {small(rng) * S + off, small(rng) * S + off};
        b = {a.x + d * S, a.y + (trial % 2 ? d : -d) * S};
        break;
      }
      case 4: b = a; break;  // a point
      default: break;
    }
    const auto cells = supercover(a, b);
    const auto expected = brute_force(a, b);
    std::set<std::pair<int64_t, int64_t>> got;
    for (const auto& c : cells) got.insert({c.i, c.j});
    ASSERT_EQ(got.size(), cells.size()) << "trial " << trial << ": a cell listed twice";
    ASSERT_EQ(got, expected) << "trial " << trial << ": (" << a.x << ", " << a.y << ") -> (" << b.x << ", " << b.y << ")";
    // In the order of travel: it starts at a cell holding a, ends at one holding b, and each
    // cell touches the one before it.
    ASSERT_TRUE(square_meets_segment(cells.front().i, cells.front().j, a, a)) << "trial " << trial;
    ASSERT_TRUE(square_meets_segment(cells.back().i, cells.back().j, b, b)) << "trial " << trial;
    for (std::size_t k = 1; k < cells.size(); ++k) {
      ASSERT_LE(std::abs(cells[k].i - cells[k - 1].i), 1) << "trial " << trial;
      ASSERT_LE(std::abs(cells[k].j - cells[k - 1].j), 1) << "trial " << trial;
    }
    through_corners += expected.size() > static_cast<std::size_t>(std::max(std::abs(floor_cell(b.x) - floor_cell(a.x)), std::abs(floor_cell(b.y) - floor_cell(a.y))) + 1);
    on_lines += (a.x % S == 0 && b.x == a.x) || (a.y % S == 0 && b.y == a.y);
  }
  EXPECT_GT(through_corners, 100);
  EXPECT_GT(on_lines, 100);
}

TEST(PaperSupercover, DiagonalThroughCornersMeetsEveryTouchedCell) {
  // (0.5, 0.5) -> (2.5, 2.5) passes the corners (1, 1) and (2, 2): 7 cells, where a Bresenham
  // line steps over 4 of them.
  const auto cells = supercover(Vec2{0.5, 0.5}, Vec2{2.5, 2.5});
  const std::vector<GridCell> expected{{0, 0}, {0, 1}, {1, 0}, {1, 1}, {1, 2}, {2, 1}, {2, 2}};
  EXPECT_EQ(cells, expected);
  EXPECT_EQ(supercover(Vec2{0.25, 0.5}, Vec2{0.75, 0.5}).size(), 1U);
  EXPECT_EQ(supercover(Vec2{1.0, 0.5}, Vec2{1.0, 0.5}).size(), 2U);  // a point on a face: both cells
}

// The cells of a convex quadrilateral against brute force: a cell meets it when its square
// meets the closed polygon (separating axes), is on the boundary when its square meets an edge.
TEST(PaperSupercover, QuadrilateralCellsMatchBruteForce) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 12.0), ang(0.0, 2 * std::numbers::pi), len(0.2, 7.0);
  for (int trial = 0; trial < 300; ++trial) {
    // A rotated trapezoid, as tracks are (counter-clockwise).
    const Vec2 c{u(rng), u(rng)};
    const double t = ang(rng), l = len(rng), w0 = len(rng) / 3, w1 = len(rng) / 3;
    const Vec2 d{std::cos(t), std::sin(t)}, n{-std::sin(t), std::cos(t)};
    const std::array<Vec2, 4> q{Vec2{c.x - w0 * n.x, c.y - w0 * n.y}, Vec2{c.x + l * d.x - w1 * n.x, c.y + l * d.y - w1 * n.y},
                                Vec2{c.x + l * d.x + w1 * n.x, c.y + l * d.y + w1 * n.y}, Vec2{c.x + w0 * n.x, c.y + w0 * n.y}};
    const auto cells = quadrilateral_cells(q);
    std::array<FixedPoint, 4> f;
    for (std::size_t k = 0; k < 4; ++k) f[k] = to_fixed(q[k]);
    std::set<std::pair<int64_t, int64_t>> boundary, interior;
    for (int64_t j = -12; j <= 26; ++j) {
      for (int64_t i = -12; i <= 26; ++i) {
        bool on_edge = false;
        for (std::size_t k = 0; k < 4; ++k) on_edge = on_edge || square_meets_segment(i, j, f[k], f[(k + 1) % 4]);
        if (on_edge) {
          boundary.insert({i, j});
          continue;
        }
        // Not on an edge: inside when its centre is strictly inside.
        bool inside = true;
        for (std::size_t k = 0; k < 4; ++k) {
          const auto& a = f[k];
          const auto& b = f[(k + 1) % 4];
          const i128 cr = static_cast<i128>(b.x - a.x) * ((2 * j + 1) * S - 2 * a.y) -
                          static_cast<i128>(b.y - a.y) * ((2 * i + 1) * S - 2 * a.x);
          inside = inside && cr > 0;
        }
        if (inside) interior.insert({i, j});
      }
    }
    std::set<std::pair<int64_t, int64_t>> gb, gi;
    for (const auto& c2 : cells.boundary) gb.insert({c2.i, c2.j});
    for (const auto& c2 : cells.interior) gi.insert({c2.i, c2.j});
    ASSERT_EQ(gb, boundary) << "trial " << trial;
    ASSERT_EQ(gi, interior) << "trial " << trial;
  }
}

// ---- Constructed maps ----------------------------------------------------------------------

geometry::Polygon box(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

// A disc of radius 0.1 m (its configuration space does not depend on the heading), 0.05 m
// cells, 16 sectors.
struct Scene {
  geometry::Map map;
  geometry::Robot robot;
  cspace::BuiltModel built;
  planners::ModelCache cache;
  Scene(const geometry::Bounds& bounds, std::vector<geometry::Polygon> obstacles)
      : map(geometry::Map::from_polygons("scene", bounds, std::move(obstacles))),
        robot(geometry::Robot::from_footprint("disc", disc())),
        built(cspace::build_model(map, robot, cspace::ModelOptions{.sectors = 16, .resolution = 0.05,
                                                                   .construction = cspace::Construction::Dilation,
                                                                   .max_log2_side = 12})),
        cache(built.model, built.frame) {}
  static std::vector<Vec2> disc() {
    std::vector<Vec2> out;
    for (int i = 0; i < 12; ++i) out.push_back({0.1 * std::cos(2 * std::numbers::pi * i / 12), 0.1 * std::sin(2 * std::numbers::pi * i / 12)});
    return out;
  }
};

// Case 1: a block below a straight drive; its track's right tangent T2 meets it.
Scene case1_scene() { return Scene({0, 0, 6, 3}, {box(2.5, 0.0, 3.5, 1.2)}); }
// Case 2: a 0.4 m door in a wall across the drive: both tangents meet the jambs.
Scene case2_scene() { return Scene({0, 0, 6, 3}, {box(3.0, 0.0, 3.2, 1.3), box(3.0, 1.7, 3.2, 3.0)}); }
// Case 3: a 5 cm post beside the axis of a drive whose ellipses are wide (initial sigma 0.25 m).
Scene case3_scene() { return Scene({0, 0, 6, 3}, {box(3.0, 1.8, 3.05, 1.85)}); }
PaperRobustOptions case3_options() {
  PaperRobustOptions o;
  o.noise.initial_sigma = {0.25, 0.25, 0.01};
  o.noise.sigma_drift = 0.01;
  return o;
}
// Two doors, a narrow one on the straight way and a wide one (y 3.4-4.6) up the wall; the goal
// behind a block, so that the drive through the narrow door ends before the goal.
Scene doors_scene() {
  return Scene({0, 0, 7, 5}, {box(3.0, 0.0, 3.2, 1.3), box(3.0, 1.7, 3.2, 3.4), box(3.0, 4.6, 3.2, 5.0), box(5.0, 0.0, 7.0, 1.0)});
}
const planners::Pose kStart{1.0, 1.5, 0.0}, kGoal{5.0, 1.5, 0.0};
const planners::Pose kDoorsGoal{6.0, 2.5, std::numbers::pi / 2};

PaperTrackCheck straight_track(const Scene& s, const PaperRobustOptions& o) {
  const double k = std::sqrt(chi_square_quantile(o.probability, 2));
  const Covariance c0 = initial_covariance(o.noise);
  const Covariance c1 = after_drive(c0, 0.0, 4.0, o.noise);
  const Track t = track_between(position_ellipse(c0, {1.0, 1.5}, k), position_ellipse(c1, {5.0, 1.5}, k));
  const double spread = k * std::sqrt(c1(2, 2));
  return check_track_paper(s.built.model, s.built.frame, t, -spread, spread);
}

// Common to every result: start and goal the only relocalisations, no certificate, the
// requested probability under its own name, the chi-square k at every pose, a valid path.
void expect_paper_result(const Scene& s, const PaperRobustResult& r, const planners::Pose& start,
                         const planners::Pose& goal, double p) {
  ASSERT_TRUE(r.has_path()) << r.message;
  EXPECT_EQ(r.poses.front(), start);
  EXPECT_EQ(r.poses.back(), goal);
  EXPECT_EQ(r.relocalize, (std::vector<int>{0, static_cast<int>(r.poses.size()) - 1}));
  EXPECT_FALSE(r.certified);
  EXPECT_EQ(r.requested_probability, p);
  ASSERT_EQ(r.k.size(), r.poses.size());
  for (double k : r.k) EXPECT_NEAR(k, std::sqrt(-2 * std::log(1 - p)), 1e-9);
  EXPECT_TRUE(planners::check_path_on_model(s.built.model, s.built.frame, r.poses));
  EXPECT_EQ(r.tracks.size(), r.poses.size() - 1);
  int blocked = 0;
  for (const auto& t : r.tracks) blocked += t.result != PaperCase::Free;
  EXPECT_EQ(blocked, r.stats.final_blocked_tracks);
  EXPECT_EQ(r.status == PaperStatus::Robust, blocked == 0 && r.limit == PaperLimit::None) << r.message;
}

TEST(PaperCases, TrackChecksTellTheCasesApart) {
  const PaperRobustOptions o;
  const auto free = straight_track(Scene({0, 0, 6, 3}, {}), o);
  EXPECT_EQ(free.result, PaperCase::Free);
  EXPECT_TRUE(free.blocked.empty());
  const auto c1 = straight_track(case1_scene(), o);
  EXPECT_EQ(c1.result, PaperCase::Case1);
  EXPECT_TRUE(c1.t2_hit);
  EXPECT_FALSE(c1.t1_hit);
  const auto c2 = straight_track(case2_scene(), o);
  EXPECT_EQ(c2.result, PaperCase::Case2);
  EXPECT_TRUE(c2.t1_hit && c2.t2_hit);
  const auto s3 = case3_scene();
  const auto c3 = straight_track(s3, case3_options());
  EXPECT_EQ(c3.result, PaperCase::Case3);
  EXPECT_FALSE(c3.t1_hit || c3.t2_hit || c3.q_hit);
  ASSERT_EQ(c3.inside.size(), 1U);
  // The post's cells are all blocked cells of the track, none on its boundary.
  EXPECT_EQ(c3.inside.front().size(), c3.blocked.size());
}

TEST(PaperCases, Case1GivesAnIntermediatePoint) {
  const auto s = case1_scene();
  const PaperRobustOptions o;
  const auto r = plan_robust_paper(s.cache, kStart, kGoal, o);
  expect_paper_result(s, r, kStart, kGoal, o.probability);
  EXPECT_EQ(r.plain.poses.size(), 2U);
  EXPECT_GE(r.stats.cases[static_cast<int>(PaperCase::Case1)], 1);
  EXPECT_GE(r.stats.intermediate_points, 1);
  EXPECT_FALSE(r.intermediate_points.empty());
  EXPECT_EQ(r.status, PaperStatus::Robust) << r.message;
  // The intermediate points move the path away from the block (above the axis y = 1.5).
  for (const auto& p : r.intermediate_points) EXPECT_GT(p.y, 1.5);
}

TEST(PaperCases, Case2GivesTheRiskCoefficient) {
  const auto s = case2_scene();
  const PaperRobustOptions o;
  const auto r = plan_robust_paper(s.cache, kStart, kGoal, o);
  expect_paper_result(s, r, kStart, kGoal, o.probability);
  EXPECT_GE(r.stats.cases[static_cast<int>(PaperCase::Case2)], 1);
  ASSERT_FALSE(r.risk_nodes.empty());
  for (const auto& n : r.risk_nodes) {
    EXPECT_GT(n.risk, 0.0);
    EXPECT_LE(n.risk, 1.0);
  }
  EXPECT_GE(r.stats.replans, 1);
  // The only way is the door: the path stays, not robust, and says so.
  EXPECT_EQ(r.status, PaperStatus::NotRobust) << r.message;
  EXPECT_GE(r.stats.final_blocked_tracks, 1);
}

TEST(PaperCases, Case3IsTreatedAsCase1) {
  const auto s = case3_scene();
  const auto o = case3_options();
  const auto r = plan_robust_paper(s.cache, kStart, kGoal, o);
  expect_paper_result(s, r, kStart, kGoal, o.probability);
  EXPECT_GE(r.stats.cases[static_cast<int>(PaperCase::Case3)], 1);
  EXPECT_GE(r.stats.intermediate_points, 1);
  // The post is above the axis: the first intermediate point goes below it.
  ASSERT_FALSE(r.intermediate_points.empty());
  EXPECT_LT(r.intermediate_points.front().y, 1.5);
}

// Case 2 on the narrow door: the code N holding X_i weighted by 1/R, A* again with the prefix
// in its open list; its route avoids N and replaces the rest of the path.
TEST(PaperCases, RiskWeightedReplanReplacesTheRest) {
  const auto s = doors_scene();
  const PaperRobustOptions o;
  const auto r = plan_robust_paper(s.cache, kStart, kDoorsGoal, o);
  expect_paper_result(s, r, kStart, kDoorsGoal, o.probability);
  EXPECT_GE(r.stats.cases[static_cast<int>(PaperCase::Case2)], 1);
  ASSERT_FALSE(r.risk_nodes.empty());
  EXPECT_GE(r.stats.replans_applied, 1) << r.message;
  EXPECT_GT(r.stats.expansions, 0U);
  EXPECT_EQ(r.stats.replans_drawn_corridor + r.stats.replans_drawn_whole, r.stats.replans_applied);
  EXPECT_NE(r.poses, r.plain.poses);
  // No point of the returned path lies in the first risk code.
  const auto& frame = s.built.frame;
  const mvn::Code& n = s.built.model.codes[r.risk_nodes.front().code];
  for (std::size_t i = 0; i + 1 < r.poses.size(); ++i) {
    const auto& a = r.poses[i];
    const auto& b = r.poses[i + 1];
    for (int t = 0; t <= 100; ++t) {
      const double x = a.x + (b.x - a.x) * t / 100, y = a.y + (b.y - a.y) * t / 100;
      const mvn::Point cell{static_cast<uint32_t>(frame.cell_x(x)), static_cast<uint32_t>(frame.cell_y(y)),
                            static_cast<uint32_t>(frame.sector_of(a.theta))};
      EXPECT_FALSE(n.contains(cell)) << "motion " << i << " enters the risk code";
    }
  }
}

// ---- Limits: each one forced, counted and named --------------------------------------------

TEST(PaperLimits, IterationsEndStep2) {
  const auto s = case1_scene();
  PaperRobustOptions o;
  o.max_iterations = 1;
  const auto r = plan_robust_paper(s.cache, kStart, kGoal, o);
  EXPECT_EQ(r.status, PaperStatus::Incomplete);
  EXPECT_EQ(r.limit, PaperLimit::Iterations);
  EXPECT_EQ(r.stats.limits.iterations, 1);
  EXPECT_EQ(r.stats.iterations, 1U);
  EXPECT_NE(r.message.find("max_iterations"), std::string::npos) << r.message;
  EXPECT_TRUE(r.has_path());
  EXPECT_FALSE(r.certified);
}

TEST(PaperLimits, ExpansionsEndTheReplan) {
  const auto s = doors_scene();
  PaperRobustOptions o;
  o.max_expansions = 1;
  const auto r = plan_robust_paper(s.cache, kStart, kDoorsGoal, o);
  EXPECT_EQ(r.status, PaperStatus::Incomplete) << r.message;
  EXPECT_EQ(r.limit, PaperLimit::Expansions);
  EXPECT_GE(r.stats.limits.expansions, 1);
  EXPECT_EQ(r.stats.replans_applied, 0);
  EXPECT_NE(r.message.find("max_expansions"), std::string::npos) << r.message;
}

TEST(PaperLimits, IntermediatePointsPerMotion) {
  const auto s = case1_scene();
  PaperRobustOptions o;
  o.max_intermediate_per_motion = 0;
  const auto r = plan_robust_paper(s.cache, kStart, kGoal, o);
  EXPECT_EQ(r.status, PaperStatus::Incomplete);
  EXPECT_EQ(r.limit, PaperLimit::Intermediate);
  EXPECT_GE(r.stats.limits.intermediate, 1);
  EXPECT_EQ(r.stats.intermediate_points, 0);
  EXPECT_GE(r.stats.unresolved_tracks, 1);
  EXPECT_NE(r.message.find("max_intermediate_per_motion"), std::string::npos) << r.message;
}

TEST(PaperLimits, Replans) {
  const auto s = doors_scene();
  PaperRobustOptions o;
  o.max_replans = 0;
  const auto r = plan_robust_paper(s.cache, kStart, kDoorsGoal, o);
  EXPECT_EQ(r.status, PaperStatus::Incomplete);
  EXPECT_EQ(r.limit, PaperLimit::Replans);
  EXPECT_GE(r.stats.limits.replans, 1);
  EXPECT_EQ(r.stats.replans, 0);
  EXPECT_NE(r.message.find("max_replans"), std::string::npos) << r.message;
}

TEST(PaperLimits, StopConditionGivesTimeout) {
  const auto s = doors_scene();
  std::atomic<bool> cancelled{true};
  PaperRobustOptions o;
  o.stop.cancel = &cancelled;
  const auto r = plan_robust_paper(s.cache, kStart, kDoorsGoal, o);
  EXPECT_EQ(r.status, PaperStatus::Timeout);
  EXPECT_EQ(r.limit, PaperLimit::Time);
  EXPECT_EQ(r.stats.limits.time, 1);
  EXPECT_EQ(as_plan_status(r.status, r.has_path()), planners::PlanStatus::Timeout);
  EXPECT_FALSE(r.certified);
  cancelled = false;
  const auto free_run = plan_robust_paper(s.cache, kStart, kDoorsGoal, o);
  EXPECT_NE(free_run.status, PaperStatus::Timeout) << free_run.message;
  EXPECT_EQ(free_run.stats.limits.time, 0);
  // A deadline already past.
  PaperRobustOptions late;
  late.stop = planners::StopCondition::after_seconds(1e-9);
  const auto timed = plan_robust_paper(s.cache, kStart, kDoorsGoal, late);
  EXPECT_EQ(timed.status, PaperStatus::Timeout);
  EXPECT_EQ(timed.limit, PaperLimit::Time);
}

// The stop condition reached after step 1 (step 1 has its own, never reached): step 2 ends at
// once with Timeout and the path it had, step 1's.
TEST(PaperLimits, StopConditionEndsStep2) {
  const auto s = case1_scene();
  std::atomic<bool> step1_cancel{false}, cancelled{true};
  PaperRobustOptions o;
  o.mvn.limits.stop.cancel = &step1_cancel;
  o.stop.cancel = &cancelled;
  const auto r = plan_robust_paper(s.cache, kStart, kGoal, o);
  EXPECT_EQ(r.status, PaperStatus::Timeout) << r.message;
  EXPECT_EQ(r.limit, PaperLimit::Time);
  EXPECT_EQ(r.stats.limits.time, 1);
  EXPECT_EQ(r.stats.iterations, 0U);
  ASSERT_TRUE(r.has_path());
  EXPECT_EQ(r.poses, r.plain.poses);
  EXPECT_NE(r.message.find("time limit"), std::string::npos) << r.message;
  EXPECT_EQ(as_plan_status(r.status, r.has_path()), planners::PlanStatus::Timeout);
}

TEST(PaperRobust, RejectsBadProbability) {
  const auto s = case1_scene();
  PaperRobustOptions o;
  o.probability = 1.0;
  EXPECT_THROW((void)plan_robust_paper(s.cache, kStart, kGoal, o), std::invalid_argument);
}

}  // namespace
}  // namespace mvnplan::robust

namespace {

// A re-plan whose route cannot be drawn keeps the path's own route: the returned path always
// joins the query's start and goal (a depot query once returned a path cut at the re-plan).
TEST(PaperEnds, EveryPathJoinsTheStartAndTheGoal) {
  using namespace mvnplan;
  const geometry::Map map = geometry::Map::load(std::string(MVNPLAN_MAPS_DIR) + "/nav2/depot.yaml");
  const geometry::Robot robot = geometry::Robot::load(std::string(MVNPLAN_SOURCE_DIR) + "/data/wheelchair.json");
  const cspace::BuiltModel built = cspace::build_model(map, robot, cspace::ModelOptions{});
  const planners::ModelCache cache(built.model, built.frame);
  const planners::Pose s{4.0430746491784895, 2.093848008221128, -0.306525799373341};
  const planners::Pose g{14.216714401205019, 1.1424243650924093, 0.43886257847340104};
  const robust::PaperRobustResult r = robust::plan_robust_paper(cache, s, g);
  ASSERT_TRUE(r.has_path()) << r.message;
  EXPECT_EQ(r.poses.front(), s);
  EXPECT_EQ(r.poses.back(), g);
  EXPECT_TRUE(planners::check_path_on_model(built.model, built.frame, r.poses));
}

}  // namespace
