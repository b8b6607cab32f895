// The extended robust planner (planner.hpp): on generated solvable queries every robust path
// passes the model check and the exact check, and an independent Monte Carlo (2000 runs,
// another seed) confirms the claimed probability: the lower end of its 95 % Wilson interval
// must reach the claim minus kClaimTolerance. Uncertified runs (certify = false) claim nothing;
// the limits of step 2 are counted and named.
#include "mvnplan/robust/planner.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <bit>
#include <limits>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "mvnplan/cspace/from_geometry.hpp"
#include "mvnplan/validation/monte_carlo.hpp"

namespace mvnplan::robust {
namespace {

// A claim is confirmed when the independent Monte Carlo's 95 % lower bound reaches claim - 0.01.
// At 2000 runs, under a 0.9 claim, a path whose true rate is 0.887 passes with probability 0.8 %
// (its lower bound is near 0.873), one at 0.92 with 99.6 % (exact binomial). Checking the upper
// bound against the claim instead would let the 0.887 path pass.
constexpr double kClaimTolerance = 0.01;

// A constructed scene: boxes in bounds, the 1.0 x 0.7 m rectangular robot (P 0.3 m from its back),
// a dilation model of 64 sectors at `resolution`, the exact world and the cache.
struct BoxScene {
  geometry::Map map;
  geometry::Robot robot = geometry::Robot::from_footprint("robuter", {{-0.3, -0.35}, {0.7, -0.35}, {0.7, 0.35}, {-0.3, 0.35}});
  cspace::BuiltModel built;
  validation::ExactWorld world;
  planners::ModelCache cache;
  BoxScene(const std::string& name, geometry::Bounds bounds, const std::vector<std::array<double, 4>>& boxes, double resolution)
      : map(make_map(name, bounds, boxes)),
        built(cspace::build_model(map, robot, cspace::ModelOptions{.sectors = 64, .resolution = resolution,
                                                                   .construction = cspace::Construction::Dilation,
                                                                   .max_log2_side = 12})),
        world(map, robot),
        cache(built.model, built.frame) {}
  static geometry::Map make_map(const std::string& name, geometry::Bounds bounds,
                                const std::vector<std::array<double, 4>>& boxes) {
    std::vector<geometry::Polygon> polygons;
    for (const auto& [x0, y0, x1, y1] : boxes) polygons.push_back({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}});
    return geometry::Map::from_polygons(name, bounds, polygons);
  }
};

TEST(RobustPlanner, KRules) {
  EXPECT_NEAR(k_for(KRule::Paper, 0.9, 40), std::sqrt(-2 * std::log(0.1)), 1e-9);
  EXPECT_GT(k_for(KRule::UnionBound, 0.9, 40), k_for(KRule::Paper, 0.9, 40));
  EXPECT_NEAR(k_for(KRule::UnionBound, 0.9, 10), std::sqrt(-2 * std::log(0.01)), 1e-9);
}

struct Apartment {
  geometry::Map map = geometry::Map::load(MVNPLAN_SOURCE_DIR "/data/apartment.json");
  geometry::Robot robot = geometry::Robot::load(MVNPLAN_SOURCE_DIR "/data/wheelchair.json");
  cspace::BuiltModel built = cspace::build_model(map, robot, cspace::ModelOptions{});
  validation::ExactWorld world{map, robot};
  planners::ModelCache cache{built.model, built.frame};
};

// Random queries with some clearance at start and goal (a pose touching a wall fails under any
// initial error), kept when the plain planner solves them.
std::vector<std::pair<planners::Pose, planners::Pose>> queries(const Apartment& a, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0.5, 11.5), uy(0.5, 8.5), ut(-std::numbers::pi, std::numbers::pi);
  const auto roomy = [&](const planners::Pose& p) {
    for (double dx : {-0.1, 0.0, 0.1}) {
      for (double dy : {-0.1, 0.0, 0.1}) {
        for (double dt : {-0.1, 0.0, 0.1}) {
          if (!planners::pose_in_model(a.built.model, a.built.frame, {p.x + dx, p.y + dy, p.theta + dt})) return false;
        }
      }
    }
    return true;
  };
  std::vector<std::pair<planners::Pose, planners::Pose>> out;
  for (int trial = 0; trial < 5000 && static_cast<int>(out.size()) < count; ++trial) {
    const planners::Pose s{ux(rng), uy(rng), ut(rng)}, g{ux(rng), uy(rng), ut(rng)};
    if (std::hypot(g.x - s.x, g.y - s.y) < 3 || !roomy(s) || !roomy(g)) continue;
    if (planners::plan_mvn(a.cache, s, g).solved()) out.emplace_back(s, g);
  }
  return out;
}

TEST(RobustPlanner, ClaimHoldsOnGeneratedQueries) {
  const Apartment a;
  RobustOptions options;  // the wheelchair's own noise, p = 0.9, the certificate on
  options.noise = Noise{a.robot.odometry().sigma_d, a.robot.odometry().sigma_drift, a.robot.odometry().sigma_rot,
                        a.robot.odometry().initial_sigma, 0.05};
  const auto qs = queries(a, 4, 3);
  ASSERT_EQ(qs.size(), 4U);
  int plain_below = 0;
  for (std::size_t q = 0; q < qs.size(); ++q) {
    const auto r = plan_robust(a.cache, a.world, qs[q].first, qs[q].second, options);
    ASSERT_TRUE(r.solved()) << "query " << q << ": " << r.message;
    EXPECT_EQ(r.poses.front(), qs[q].first);
    EXPECT_EQ(r.poses.back(), qs[q].second);
    EXPECT_TRUE(planners::check_path_on_model(a.built.model, a.built.frame, r.poses)) << "query " << q;
    const auto exact = validation::check_path(a.world, r.poses);
    EXPECT_TRUE(exact.valid) << "query " << q << ": " << exact.problem;
    ASSERT_GE(r.relocalize.size(), 2U);
    EXPECT_EQ(r.relocalize.front(), 0);
    EXPECT_EQ(r.relocalize.back(), static_cast<int>(r.poses.size()) - 1);
    EXPECT_GT(r.claimed_probability, 0.0);
    EXPECT_LE(r.claimed_probability, options.probability);
    if (r.certified) {
      EXPECT_EQ(r.claimed_probability, options.probability);
    }
    // The claim against an independent Monte Carlo.
    const auto mc = validation::simulate(a.world, r.poses, r.relocalize, options.noise, 2000, 777);
    EXPECT_GE(mc.wilson95[0], r.claimed_probability - kClaimTolerance) << "query " << q << ": " << mc.successes << "/2000";
    const auto plain = validation::simulate(a.world, r.plain.poses, {}, options.noise, 500, 777);
    plain_below += plain.wilson95[1] < options.probability;
    std::printf("query %zu: plain %zu poses, MC %.3f; robust %zu poses, %zu relocalisations, %d intermediate, "
                "%zu risk, claim %.3f, MC %.3f; cases %d/%d/%d; %.0f ms\n",
                q, r.plain.poses.size(), plain.success_rate, r.poses.size(), r.relocalize.size(),
                r.stats.intermediate_points, r.risk_nodes.size(), r.claimed_probability, mc.success_rate,
                r.stats.cases[1], r.stats.cases[2], r.stats.cases[3], r.stats.time_ms);
  }
  std::printf("%d of %zu plain paths below 0.9\n", plain_below, qs.size());
}

// The least clearance (ExactWorld::step_margin) over a path's motions: drives every 0.1 m,
// rotations every 0.1 rad, as centre_positions scores them.
double least_margin(const validation::ExactWorld& world, const std::vector<planners::Pose>& poses) {
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < poses.size(); ++i) {
    const auto& a = poses[i];
    const auto& b = poses[i + 1];
    const double d = std::hypot(b.x - a.x, b.y - a.y);
    const double turn = std::remainder(b.theta - a.theta, 2 * std::numbers::pi);
    const int steps = std::max(1, static_cast<int>(std::ceil(d > 1e-9 ? d / 0.1 : std::abs(turn) / 0.1)));
    for (int k = 0; k <= steps; ++k) {
      const double t = static_cast<double>(k) / steps;
      least = std::min(least, world.step_margin(d > 1e-9 ? planners::Pose{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.theta}
                                                         : planners::Pose{a.x, a.y, a.theta + t * turn}));
    }
  }
  return least;
}

// centre_positions (an extension) on the plain paths of generated queries: the paths keep their
// start and goal, pass the model check and the exact check, and the least clearance over the path
// (as centring scores it) never falls; on some it rises. And plan_robust with it off moves nothing.
TEST(RobustPlanner, CentringMovesPositionsAwayFromWalls) {
  const Apartment a;
  const auto qs = queries(a, 8, 11);
  ASSERT_EQ(qs.size(), 8U);
  int moved = 0, raised = 0;
  for (std::size_t q = 0; q < qs.size(); ++q) {
    const auto plain = planners::plan_mvn(a.cache, qs[q].first, qs[q].second, RobustOptions{}.mvn);
    ASSERT_TRUE(plain.solved());
    std::vector<planners::Pose> poses = planners::without_repeats(plain.poses);
    const double before = least_margin(a.world, poses);
    moved += centre_positions(a.world, a.built.model, a.built.frame, poses, 0.3);
    EXPECT_EQ(poses.front(), qs[q].first);
    EXPECT_EQ(poses.back(), qs[q].second);
    EXPECT_TRUE(planners::check_path_on_model(a.built.model, a.built.frame, poses)) << "query " << q;
    const auto exact = validation::check_path(a.world, poses);
    EXPECT_TRUE(exact.valid) << "query " << q << ": " << exact.problem;
    const double after = least_margin(a.world, poses);
    EXPECT_GE(after, before - 1e-9) << "query " << q;
    raised += after > before + 1e-6;
  }
  EXPECT_GT(moved, 0);
  EXPECT_GT(raised, 0);
  std::printf("%d positions moved; least clearance raised on %d of %zu paths\n", moved, raised, qs.size());
  RobustOptions off;
  off.noise = Noise{a.robot.odometry().sigma_d, a.robot.odometry().sigma_drift, a.robot.odometry().sigma_rot,
                    a.robot.odometry().initial_sigma, 0.05};
  off.centre_positions = false;
  for (const auto& [s, g] : qs) EXPECT_EQ(plan_robust(a.cache, a.world, s, g, off).stats.positions_moved, 0);
}

// The relocalisation step's optimisation against brute force: on random segment weights
// (growing along the path from each node, infinite beyond a reach), every subset of the
// intermediate nodes is tried; the optimisation finds the fewest nodes that fit the budget, and
// among those the least sum.
TEST(RobustPlanner, FewestRelocalisationsAgainstBruteForce) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int feasible = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t n = 2 + trial % 10;
    std::vector<std::vector<double>> w(n, std::vector<double>(n, std::numeric_limits<double>::infinity()));
    for (std::size_t a = 0; a < n; ++a) {
      double sum = 0;
      const std::size_t reach = a + 1 + static_cast<std::size_t>(u(rng) * 4);
      for (std::size_t b = a + 1; b < n && b <= reach; ++b) w[a][b] = sum += 0.05 * u(rng) * u(rng);
    }
    const double budget = 0.02 + 0.2 * u(rng);
    const auto got = fewest_relocalisations(n, [&](std::size_t a, std::size_t b) { return w[a][b]; }, budget);
    // Brute force over the subsets of 1..n-2.
    int best_count = -1;
    double best_sum = std::numeric_limits<double>::infinity();
    for (uint32_t mask = 0; mask < (1U << (n - 2)); ++mask) {
      std::size_t a = 0;
      double sum = 0;
      for (std::size_t b = 1; b < n; ++b) {
        if (b + 1 < n && !(mask >> (b - 1) & 1)) continue;
        sum += w[a][b];
        a = b;
      }
      const int count = std::popcount(mask);
      if (sum > budget) continue;
      if (best_count < 0 || count < best_count || (count == best_count && sum < best_sum)) best_count = count, best_sum = sum;
    }
    ASSERT_EQ(got.feasible, best_count >= 0) << "trial " << trial;
    if (best_count < 0) continue;
    ++feasible;
    EXPECT_EQ(got.count, best_count) << "trial " << trial;
    EXPECT_NEAR(got.total, best_sum, 1e-12) << "trial " << trial;
    ASSERT_EQ(got.nodes.size(), static_cast<std::size_t>(got.count));
    // The nodes returned make that sum.
    double sum = 0;
    std::size_t a = 0;
    for (std::size_t b : got.nodes) sum += w[a][b], a = b;
    sum += w[a][n - 1];
    EXPECT_NEAR(sum, got.total, 1e-12) << "trial " << trial;
  }
  EXPECT_GT(feasible, 100);
}

// The segment profile from a pose is the Monte Carlo of the path from there (same seeds): its
// failures at the end equal those of simulate on the sub-path, and its counts grow along it.
TEST(RobustPlanner, SegmentProfileMatchesTheSubPathMonteCarlo) {
  const Apartment a;
  const RobustOptions options;
  const auto plain = planners::plan_mvn(a.cache, {1.5, 3.5, 0.0}, {10.5, 4.5, std::numbers::pi / 2});
  ASSERT_TRUE(plain.solved());
  const auto poses = planners::without_repeats(plain.poses);
  for (std::size_t from : {std::size_t{0}, poses.size() / 2}) {
    const auto profile = validation::profile_from(a.world, poses, from, options.noise, 300, 77, 300);
    ASSERT_EQ(profile.valid_until, poses.size() - 1);
    const std::vector<planners::Pose> sub(poses.begin() + static_cast<std::ptrdiff_t>(from), poses.end());
    const auto mc = validation::simulate(a.world, sub, {}, options.noise, 300, 77);
    EXPECT_EQ(profile.failed_before.back(), mc.runs - mc.successes) << "from " << from;
    for (std::size_t j = from + 1; j + 1 < poses.size(); ++j) EXPECT_LE(profile.failed_before[j], profile.failed_before[j + 1]);
    // With a cutoff the counts before it are the same.
    const auto cut = validation::profile_from(a.world, poses, from, options.noise, 300, 77, 3);
    for (std::size_t j = from + 1; j <= cut.valid_until; ++j) EXPECT_EQ(cut.failed_before[j], profile.failed_before[j]);
  }
}

// The README query, planned with six seeds: every path is certified, its claim holds in an
// independent Monte Carlo and its path passes the exact check; the placements need no more
// relocalisations than the simple rule (one at every turn position) and fewer in all.
TEST(RobustPlanner, RelocalisationsChosenForTheClaim) {
  const Apartment a;
  for (const Placement placement : {Placement::MonteCarloProfiles, Placement::CovarianceEstimate}) {
  int chosen = 0, rule = 0;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    RobustOptions options;
    options.seed = seed;
    options.placement = placement;
    const auto r = plan_robust(a.cache, a.world, {1.5, 3.5, 0.0}, {10.5, 4.5, std::numbers::pi / 2}, options);
    ASSERT_TRUE(r.solved()) << "seed " << seed << ": " << r.message;
    ASSERT_TRUE(r.certified) << "seed " << seed;
    EXPECT_LE(r.stats.relocalisations, r.stats.relocalisations_one_per_turn) << "seed " << seed;
    chosen += r.stats.relocalisations;
    rule += r.stats.relocalisations_one_per_turn;
    EXPECT_GE(r.stats.estimated_success, 0.9) << "seed " << seed;
    EXPECT_GE(r.stats.tests, 1);
    EXPECT_LE(r.stats.tests, 1 + options.max_rounds);
    // The claim rests on the last test made, at its share of the error budget.
    EXPECT_DOUBLE_EQ(r.stats.certificate.alpha, test_error(r.stats.tests - 1, options.max_rounds));
    EXPECT_TRUE(validation::check_path(a.world, r.poses).valid) << "seed " << seed;
    const auto mc = validation::simulate(a.world, r.poses, r.relocalize, options.noise, 2000, 4242 + seed);
    EXPECT_GE(mc.wilson95[0], r.claimed_probability - kClaimTolerance) << "seed " << seed << ": " << mc.successes << "/2000";
    std::printf("placement %d, seed %d: relocalisations %d (one per turn: %d), estimated %.3f, MC %.3f, claim %.3f\n",
                static_cast<int>(placement), static_cast<int>(seed), r.stats.relocalisations,
                r.stats.relocalisations_one_per_turn, r.stats.estimated_success, mc.success_rate, r.claimed_probability);
  }
  // The Monte Carlo profiles find fewer than the rule on this route; the covariance estimate,
  // a little above them at its doors, needs the rule's count (docs/robust.md).
  if (placement == Placement::MonteCarloProfiles) {
    EXPECT_LT(chosen, rule);
  } else {
    EXPECT_LE(chosen, rule);
  }
  }
}

// The covariance placement's estimate against the Monte Carlo it stands in for: along a corridor
// leaving 6 cm each side, from the start and from a pose half way, the estimated failure before
// each later pose is within 1/3 to 2 times 4000 runs' wherever those fail 2-80 % (here it is
// below them: 0.43-0.69 of them; each sample's worst contact per side stands for the whole
// side, and a random walk crosses a wall along a corridor more often than its last sample
// shows); it never falls along the path; and in an open hall it is nearly 0, as the runs are.
TEST(RobustPlanner, CovarianceEstimateFollowsTheMonteCarlo) {
  const BoxScene corridor("corridor", {0, 0, 8, 2}, {{0.0, 0.0, 8.0, 0.6}, {0.0, 1.42, 8.0, 2.0}}, 0.02);
  const Noise noise{};
  std::vector<planners::Pose> poses;
  for (int i = 0; i <= 10; ++i) poses.push_back({1.0 + 0.5 * i, 1.01, 0.0});
  int compared = 0;
  for (std::size_t from : {std::size_t{0}, std::size_t{5}}) {
    const auto est = covariance_failures(corridor.world, poses, from, noise);
    const auto mc = validation::profile_from(corridor.world, poses, from, noise, 4000, 99 + from, 4000);
    for (std::size_t j = from + 1; j < poses.size(); ++j) {
      EXPECT_GE(est[j], est[j - 1]) << "from " << from << " to " << j;
      const double m = static_cast<double>(mc.failed_before[j]) / 4000.0;
      std::printf("from %zu to %zu: Monte Carlo %.4f, estimate %.4f\n", from, j, m, est[j]);
      if (m < 0.02 || m > 0.8) continue;
      ++compared;
      EXPECT_GT(est[j], m / 3) << "from " << from << " to " << j;
      EXPECT_LT(est[j], m * 2) << "from " << from << " to " << j;
    }
  }
  EXPECT_GE(compared, 4);
  const BoxScene hall("hall", {0, 0, 10, 6}, {}, 0.05);
  std::vector<planners::Pose> open{{2.0, 3.0, 0.0}, {6.0, 3.0, 0.0}, {6.0, 3.0, 1.5}};
  const auto est = covariance_failures(hall.world, open, 0, noise);
  EXPECT_LT(est.back(), 1e-4);
}

// When no placement can reach the claim (the start error alone fails more often than allowed
// along a tight corridor), the result is `incomplete` with the best certified lower bound, not a
// path relocalised everywhere.
TEST(RobustPlanner, UnreachableClaimIsIncomplete) {
  const BoxScene scene("corridor", {0, 0, 8, 2}, {{0.0, 0.0, 8.0, 0.6}, {0.0, 1.42, 8.0, 2.0}}, 0.02);
  RobustOptions options;
  options.probability = 0.99;
  options.noise.initial_sigma = {0.02, 0.02, 0.02};
  options.max_rounds = 1;
  const auto r = plan_robust(scene.cache, scene.world, {1.0, 1.01, 0.0}, {6.0, 1.01, 0.0}, options);
  ASSERT_EQ(r.status, planners::PlanStatus::Incomplete) << r.message;
  EXPECT_FALSE(r.certified);
  EXPECT_LT(r.claimed_probability, 0.99);
  EXPECT_FALSE(r.poses.empty());
  EXPECT_NE(r.message.find("incomplete"), std::string::npos) << r.message;
  EXPECT_DOUBLE_EQ(r.claimed_probability, std::floor(r.stats.certificate.lower_bound * 1000.0) / 1000.0);
}

// Uncertified (certify = false): per-pose chi-square k, step 2 only, no certificate; its tracks
// are reported; nothing is claimed (the paper's own variant is plan_robust_paper).
TEST(RobustPlanner, UncertifiedClaimsNothing) {
  const Apartment a;
  RobustOptions options;
  options.certify = false;
  options.k_rule = KRule::Paper;
  const auto r = plan_robust(a.cache, a.world, {1.5, 3.5, 0.0}, {10.5, 4.5, std::numbers::pi / 2}, options);
  ASSERT_TRUE(r.solved()) << r.message;
  EXPECT_FALSE(r.stats.certificate.run);
  EXPECT_FALSE(r.certified);
  EXPECT_EQ(r.claimed_probability, 0.0);
  EXPECT_NE(r.message.find("uncertified"), std::string::npos) << r.message;
  EXPECT_DOUBLE_EQ(r.stats.k_used, k_for(KRule::Paper, 0.9, 1));
  EXPECT_FALSE(result_tracks(a.built.model, a.built.frame, r).empty());
  EXPECT_TRUE(planners::check_path_on_model(a.built.model, a.built.frame, r.poses));
  EXPECT_TRUE(validation::check_path(a.world, r.poses).valid);
}

// Case 1 along a block: the intermediate point slides the path away from it (Fig. 14).
TEST(RobustPlanner, WallFollowingGetsAnIntermediatePoint) {
  const BoxScene scene("hall", {0, 0, 10, 4}, {{2.5, 0.0, 7.5, 1.0}, {0.0, 3.4, 10.0, 4.0}}, 0.05);
  const auto& world = scene.world;
  RobustOptions options;
  options.noise.initial_sigma = {0.0047, 0.0047, 0.0175};
  const auto r = plan_robust(scene.cache, world, {1.0, 1.6, 0.0}, {9.0, 1.6, 0.0}, options);
  ASSERT_TRUE(r.solved()) << r.message;
  EXPECT_GE(r.stats.cases[1], 1);
  EXPECT_GE(r.stats.intermediate_points, 1);
  EXPECT_FALSE(r.intermediate_points.empty());
  EXPECT_TRUE(validation::check_path(world, r.poses).valid);
  const auto plain = validation::simulate(world, r.plain.poses, {}, options.noise, 1000, 5);
  const auto robust = validation::simulate(world, r.poses, r.relocalize, options.noise, 2000, 5);
  EXPECT_LT(plain.wilson95[1], 0.9);
  EXPECT_GE(robust.wilson95[0], r.claimed_probability - kClaimTolerance) << robust.successes << "/2000";
  EXPECT_TRUE(r.certified);
}

}  // namespace
}  // namespace mvnplan::robust

namespace mvnplan::robust {
namespace {

// The stop condition reaches the robust planner: cancelled before it starts, it ends with
// Timeout and no path (no claim); not cancelled, the same query is solved and certified.
TEST(RobustPlanner, StopConditionEndsItWithTimeout) {
  const Apartment a;
  std::atomic<bool> cancelled{true};
  RobustOptions options;
  options.mvn.limits.stop.cancel = &cancelled;
  const planners::Pose s{1.5, 3.5, 0.0}, g{10.5, 4.5, std::numbers::pi / 2};
  const auto stopped = plan_robust(a.cache, a.world, s, g, options);
  EXPECT_EQ(stopped.status, planners::PlanStatus::Timeout) << stopped.message;
  EXPECT_TRUE(stopped.poses.empty());
  EXPECT_FALSE(stopped.certified);
  cancelled = false;
  const auto free_run = plan_robust(a.cache, a.world, s, g, options);
  EXPECT_TRUE(free_run.solved()) << free_run.message;
  EXPECT_TRUE(free_run.certified);
}

}  // namespace
}  // namespace mvnplan::robust

namespace mvnplan::robust {
namespace {

geometry::Polygon block(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

// A 0.4 m door on the straight way, a wide one up the wall, the goal behind a block; a disc
// robot of radius 0.1 m: Case 2 at the narrow door, so step 2 reaches its re-plan.
struct Doors {
  geometry::Map map = geometry::Map::from_polygons(
      "doors", {0, 0, 7, 5}, {block(3.0, 0.0, 3.2, 1.3), block(3.0, 1.7, 3.2, 3.4), block(3.0, 4.6, 3.2, 5.0), block(5.0, 0.0, 7.0, 1.0)});
  geometry::Robot robot = geometry::Robot::from_footprint("disc", [] {
    std::vector<geometry::Vec2> out;
    for (int i = 0; i < 12; ++i) out.push_back({0.1 * std::cos(2 * std::numbers::pi * i / 12), 0.1 * std::sin(2 * std::numbers::pi * i / 12)});
    return out;
  }());
  cspace::BuiltModel built = cspace::build_model(map, robot, cspace::ModelOptions{.sectors = 16, .resolution = 0.05,
                                                                                  .construction = cspace::Construction::Dilation,
                                                                                  .max_log2_side = 12});
  validation::ExactWorld world{map, robot};
  planners::ModelCache cache{built.model, built.frame};
};

// The size cut-off of the Case 2 re-plan, forced (0 codes): counted and named, not silent.
TEST(RobustPlanner, ReplanSizeCutoffIsCountedAndNamed) {
  const Doors d;
  RobustOptions options;
  options.certify = false;  // step 2 only
  options.max_codes_for_replan = 0;
  const auto r = plan_robust(d.cache, d.world, {1.0, 1.5, 0.0}, {6.0, 2.5, std::numbers::pi / 2}, options);
  ASSERT_TRUE(r.solved()) << r.message;
  EXPECT_GE(r.stats.cases[static_cast<int>(TrackCase::BothSides)], 1);
  EXPECT_GE(r.stats.limits_hit.replans_skipped_by_size, 1);
  EXPECT_EQ(r.stats.replans, 0);
  EXPECT_NE(r.message.find("max_codes_for_replan"), std::string::npos) << r.message;
  options.max_codes_for_replan = 400'000;
  const auto free_run = plan_robust(d.cache, d.world, {1.0, 1.5, 0.0}, {6.0, 2.5, std::numbers::pi / 2}, options);
  EXPECT_EQ(free_run.stats.limits_hit.replans_skipped_by_size, 0);
  EXPECT_EQ(free_run.message.find("max_codes_for_replan"), std::string::npos) << free_run.message;
}

// The iteration cap of step 2, forced (1 iteration): counted and named.
TEST(RobustPlanner, Step2IterationCapIsCountedAndNamed) {
  const Doors d;
  RobustOptions options;
  options.certify = false;
  options.max_step2_iterations = 1;
  const auto r = plan_robust(d.cache, d.world, {1.0, 1.5, 0.0}, {6.0, 2.5, std::numbers::pi / 2}, options);
  ASSERT_TRUE(r.solved()) << r.message;
  EXPECT_GE(r.stats.limits_hit.step2_iterations, 1);
  EXPECT_NE(r.message.find("iteration cap"), std::string::npos) << r.message;
  options.max_step2_iterations = 4000;
  const auto free_run = plan_robust(d.cache, d.world, {1.0, 1.5, 0.0}, {6.0, 2.5, std::numbers::pi / 2}, options);
  EXPECT_EQ(free_run.stats.limits_hit.step2_iterations, 0);
}

}  // namespace
}  // namespace mvnplan::robust
