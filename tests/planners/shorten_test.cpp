// The taut pulling of the planners' paths (MvnOptions::shorten, docs/planners.md "Smoothing and
// post-processing"): on random models and on the generated apartments, the pulled path is never
// longer than the one before, has no more turns, passes the model check, the CONTRACT rules,
// the exact check against the map and the project's independent checker, and ends exactly at
// the requested poses.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "apartments.hpp"
#include "helpers.hpp"
#include "mvnplan/cspace/from_geometry.hpp"
#include "mvnplan/geometry/geometry.hpp"
#include "mvnplan/planners/planners.hpp"
#include "mvnplan/validation/exact.hpp"
#include "mvnplan/validation/path_file.hpp"

namespace mvnplan::planners {
namespace {

using namespace testing;
namespace fs = std::filesystem;

const std::string kData = std::string(MVNPLAN_SOURCE_DIR) + "/data";

void expect_no_worse(const PlanResult& before, const PlanResult& after, const std::string& who) {
  ASSERT_EQ(before.status, after.status) << who;
  if (!after.solved()) return;
  EXPECT_LE(after.stats.length_m, before.stats.length_m + 1e-9) << who;
  EXPECT_LE(after.stats.rotations, before.stats.rotations) << who;
  EXPECT_EQ(after.poses.front(), before.poses.front()) << who;
  EXPECT_EQ(after.poses.back(), before.poses.back()) << who;
  if (after.stats.shortened == 0) {
    EXPECT_EQ(after.poses, before.poses) << who;
  }
}

TEST(planners_shorten, NeverLongerNoMoreTurnsOnRandomModels) {
  std::mt19937 rng(4242);
  int solved = 0, pulled = 0;
  double saved = 0, total = 0;
  for_each_random_query(rng, 18, 10, [&](const RandomQuery& r) {
    for (const bool turns : {false, true}) {
      MvnOptions on = turns ? MvnOptions::with_turn_points() : MvnOptions{};
      MvnOptions off = on;
      off.shorten = false;
      const std::string who = r.who + (turns ? " turn-points+mvn" : " mvn");
      const PlanResult a = plan_mvn(r.cache, r.start, r.goal, off);
      const PlanResult b = plan_mvn(r.cache, r.start, r.goal, on);
      expect_no_worse(a, b, who);
      if (!b.solved()) continue;
      ++solved;
      pulled += b.stats.shortened > 0 ? 1 : 0;
      saved += a.stats.length_m - b.stats.length_m;
      total += a.stats.length_m;
      const PathCheck c = check_path_on_model(r.model, r.frame, b.poses);
      EXPECT_TRUE(c) << who << ": " << c.reason;
      expect_contract_path(b.poses, r.start, r.goal, who);
      if (::testing::Test::HasFatalFailure()) return;
    }
  });
  std::printf("[ shorten ] %d solved, %d pulled, %.1f %% of the length saved\n", solved, pulled,
              total > 0 ? 100 * saved / total : 0.0);
  EXPECT_GT(pulled, solved / 4);
}

// The 20 queries of the generated apartments (data/generated/queries.json) at the models the
// benchmarks use (0.05 m cells, 64 sectors).
TEST(planners_shorten, GeneratedApartmentsPassEveryCheck) {
  const geometry::Robot robot = geometry::Robot::load(kData + "/wheelchair.json");
  int solved = 0;
  for_each_apartment_query(robot, [&](const ApartmentQuery& q) {
    MvnOptions off;
    off.shorten = false;
    const PlanResult a = plan_mvn(q.cache, q.start, q.goal, off);
    const PlanResult b = plan_mvn(q.cache, q.start, q.goal, MvnOptions{});
    expect_no_worse(a, b, q.who);
    if (!b.solved()) return;
    ++solved;
    EXPECT_TRUE(check_path_on_model(q.built.model, q.built.frame, b.poses)) << q.who;
    const validation::PathReport exact = validation::check_path(q.world, b.poses);
    EXPECT_TRUE(exact.valid) << q.who;
    EXPECT_TRUE(independent_check(q.apartment.map_file, b.poses, q.tag)) << q.who;
  });
  EXPECT_GE(solved, 18);
}

}  // namespace
}  // namespace mvnplan::planners
