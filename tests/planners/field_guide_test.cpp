// The field guide (MvnOptions::field_guide, docs/planners.md "The field guide"): it only changes
// the order of the window search's expansions, so on random models the guided search solves
// exactly what the plain one solves; every
// guided path passes the model check, the exact check and the project's independent checker;
// and on the street map where the windows' middles lead the plain search into another corridor,
// the guided path takes the shorter one.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "apartments.hpp"
#include "helpers.hpp"
#include "mvnplan/cspace/from_geometry.hpp"
#include "mvnplan/geometry/geometry.hpp"
#include "mvnplan/planners/catalog.hpp"
#include "mvnplan/planners/planners.hpp"
#include "mvnplan/validation/exact.hpp"
#include "mvnplan/validation/pull.hpp"

namespace mvnplan::planners {
namespace {

using namespace testing;

const std::string kData = std::string(MVNPLAN_SOURCE_DIR) + "/data";

MvnOptions guided(MvnOptions o = {}) {
  o.field_guide = true;
  return o;
}

TEST(planners_field_guide, SolvesWhatThePlainSearchSolvesOnRandomModels) {
  std::mt19937 rng(9191);
  int solved = 0, compared = 0;
  for_each_random_query(rng, 18, 10, [&](const RandomQuery& r) {
    const PlanResult plain = plan_mvn(r.cache, r.start, r.goal, MvnOptions{});
    const PlanResult led = plan_mvn(r.cache, r.start, r.goal, guided());
    ++compared;
    EXPECT_EQ(plain.status, led.status) << r.who;
    if (!led.solved()) return;
    ++solved;
    const PathCheck c = check_path_on_model(r.model, r.frame, led.poses);
    EXPECT_TRUE(c) << r.who << ": " << c.reason;
    EXPECT_EQ(led.poses.front(), r.start) << r.who;
    EXPECT_EQ(led.poses.back(), r.goal) << r.who;
    // The descent moves one cell (one block: these grids have fewer than 1024 x 1024 cells)
    // per step, so it takes at least the Chebyshev distance between the two cells.
    const auto& f = r.frame;
    const double si = std::floor((r.start.x - f.x0) / f.resolution);
    const double sj = std::floor((r.start.y - f.y0) / f.resolution);
    const double gi = std::floor((r.goal.x - f.x0) / f.resolution);
    const double gj = std::floor((r.goal.y - f.y0) / f.resolution);
    EXPECT_GE(static_cast<double>(led.stats.field_guide_steps), std::max(std::abs(si - gi), std::abs(sj - gj)) - 1)
        << r.who;
    EXPECT_EQ(plain.stats.field_guide_steps, 0u) << r.who;
  });
  EXPECT_GE(compared, 120);
  EXPECT_GE(solved, 60);
}

// The 20 queries of the generated apartments at the benchmarks' models (0.05 m, 64 sectors).
TEST(planners_field_guide, GeneratedApartmentsPassEveryCheck) {
  const geometry::Robot robot = geometry::Robot::load(kData + "/wheelchair.json");
  int solved = 0, pulled_shorter = 0;
  for_each_apartment_query(robot, [&](const ApartmentQuery& a) {
    const PlanResult plain = plan_mvn(a.cache, a.start, a.goal, MvnOptions{});
    // (the robot's diameter, as planners::run_planner gives it: the corridor at least that wide)
    MvnOptions options = guided();
    options.robot_diameter_m = robot.diameter();
    const PlanResult led = plan_mvn(a.cache, a.start, a.goal, options);
    ASSERT_EQ(plain.status, led.status) << a.who;
    EXPECT_EQ(led.stats.field_guide_radius, 19) << a.who;  // ceil(0.75 x 1.234 m / 0.05 m)
    if (!led.solved()) return;
    ++solved;
    EXPECT_TRUE(check_path_on_model(a.built.model, a.built.frame, led.poses)) << a.who;
    EXPECT_TRUE(validation::check_path(a.world, led.poses).valid) << a.who;
    EXPECT_TRUE(independent_check(a.apartment.map_file, led.poses, a.tag)) << a.who;
    // Pulled taut under the exact checks (the catalog's exact_pull): it touches the walls at
    // its corners, where the exact checks' enclosures are tightest.
    validation::PullStats pull;
    const auto pulled = validation::pull_taut(a.world, led.poses, &pull);
    EXPECT_TRUE(validation::check_path(a.world, pulled).valid) << a.who;
    EXPECT_TRUE(independent_check(a.apartment.map_file, pulled, a.tag + "-pulled")) << a.who;
    pulled_shorter += pull.length_after_m < pull.length_before_m - 1e-3;
  });
  EXPECT_GE(solved, 18);
  EXPECT_GE(pulled_shorter, 10);
}

// The corridor's half-width: field_guide_radius cells, and at least field_guide_diameters (0.75)
// robot diameters (of the wheelchair's 1.234 m: 19 cells of 0.05 m, 3.1 of 0.3 m), which
// run_planner takes from the robot it is given.
TEST(planners_field_guide, CorridorFollowsTheRobotsDiameter) {
  const geometry::Robot robot = geometry::Robot::load(kData + "/wheelchair.json");
  ASSERT_NEAR(robot.diameter(), 1.234, 1e-3);
  struct Case {
    std::string map_file;
    double cell_size, resolution;
    Pose start, goal;
    int radius;  // cells
  };
  const Case cases[] = {
      {kData + "/apartment.json", 1.0, 0.05, {1.2, 1.6, 0.0}, {9.5, 4.0, 1.5708}, 19},  // the embedded default's query
      {kData + "/maps/bench-mr/moving_ai_scenarios/Denver_1_256.map", 1.2, 0.3, {65.4, 51.0, 0.8178192315128775},
       {280.2, 280.2, 0.8178192315128775}, 8}};
  for (const Case& c : cases) {
    const geometry::Map map = geometry::Map::load(c.map_file, {.cell_size = c.cell_size});
    const cspace::BuiltModel built = cspace::build_model(map, robot, {.sectors = 64, .resolution = c.resolution});
    const ModelCache cache(built.model, built.frame);
    PlannerSettings settings = default_settings(PlannerKind::Mvn);
    settings.mvn.field_guide = true;
    const PlannerInputs inputs{.cache = &cache, .map = &map, .robot = &robot, .built = &built};
    const PlanResult with_robot = run_planner(PlannerKind::Mvn, settings, inputs, c.start, c.goal, {}).result;
    ASSERT_TRUE(with_robot.solved()) << c.map_file;
    EXPECT_EQ(with_robot.stats.field_guide_radius, c.radius) << c.map_file;
    settings.mvn.field_guide_diameters = 0;
    const PlanResult cells_only = run_planner(PlannerKind::Mvn, settings, inputs, c.start, c.goal, {}).result;
    EXPECT_EQ(cells_only.stats.field_guide_radius, 8) << c.map_file;
    settings.mvn.field_guide_diameters = 1;
    const PlanResult no_robot = run_planner(PlannerKind::Mvn, settings, {.cache = &cache}, c.start, c.goal, {}).result;
    EXPECT_EQ(no_robot.stats.field_guide_radius, 8) << c.map_file;
  }
}

// Bench-MR's Denver_1_256 (1.2 m cells, the default suite's 0.3 m model, 64 sectors), the
// scenario's query the default suite numbers 3: the plain search's windows' middles lead it
// north of the large block (about 400 m), the field's descent, and with it the guided search,
// south-east of it.
TEST(planners_field_guide, TakesTheFieldsCorridorOnAStreetMap) {
  const geometry::Robot robot = geometry::Robot::load(kData + "/wheelchair.json");
  const std::string map_file = kData + "/maps/bench-mr/moving_ai_scenarios/Denver_1_256.map";
  const geometry::Map map = geometry::Map::load(map_file, {.cell_size = 1.2});
  const cspace::BuiltModel built = cspace::build_model(map, robot, {.sectors = 64, .resolution = 0.3});
  const ModelCache cache(built.model, built.frame);
  const Pose start{65.4, 51.0, 0.8178192315128775}, goal{280.2, 280.2, 0.8178192315128775};
  const PlanResult plain = plan_mvn(cache, start, goal, MvnOptions{});
  const PlanResult led = plan_mvn(cache, start, goal, guided());
  ASSERT_TRUE(plain.solved());
  ASSERT_TRUE(led.solved());
  EXPECT_TRUE(check_path_on_model(built.model, built.frame, led.poses));
  const validation::ExactWorld world(map, robot);
  EXPECT_TRUE(validation::check_path(world, led.poses).valid);
  // The straight line is 314 m; the corridor north of the block about 400 m, the other 335 m.
  EXPECT_LT(led.stats.length_m, 0.9 * plain.stats.length_m)
      << "guided " << led.stats.length_m << " m, plain " << plain.stats.length_m << " m";
  EXPECT_GT(led.stats.field_guide_steps, 0u);
}

// MovingAI's arena2 (1.6 m cells, the default suite's 0.4 m model), the scenario's query the
// default suite numbers 0: the goal lies straight ahead of the start, at the start's heading.
// The guided crossing points put the drive's direction within rounding of that heading; the path
// is the one drive, with no turn of rounding size at either end.
TEST(planners_field_guide, DrivesStraightAheadWithoutRoundingTurns) {
  const geometry::Robot robot = geometry::Robot::load(kData + "/wheelchair.json");
  const geometry::Map map = geometry::Map::load(kData + "/maps/movingai/arena2.map", {.cell_size = 1.6});
  const cspace::BuiltModel built = cspace::build_model(map, robot, {.sectors = 64, .resolution = 0.4});
  const ModelCache cache(built.model, built.frame);
  const double heading = 2.3249546567620767;
  const Pose start{239.20000000000002, 143.20000000000002, heading}, goal{189.60000000000002, 196.0, heading};
  for (const MvnOptions& options : {MvnOptions{}, guided()}) {
    const PlanResult r = plan_mvn(cache, start, goal, options);
    ASSERT_TRUE(r.solved()) << r.message;
    EXPECT_EQ(r.stats.rotations, 0u) << "field_guide " << options.field_guide;
    ASSERT_EQ(r.poses.size(), 2u) << "field_guide " << options.field_guide;
    EXPECT_EQ(r.poses[1].theta, heading);
    EXPECT_TRUE(check_path_on_model(built.model, built.frame, r.poses));
  }
}

}  // namespace
}  // namespace mvnplan::planners
