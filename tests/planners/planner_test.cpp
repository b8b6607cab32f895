// Both planners on many small random models: complete for the realisable voxel graph R, never
// beyond the 6-connected graph S, exactly R on models whose cells are all free or all blocked,
// and every path they return passes the model check and the CONTRACT motion rules.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "helpers.hpp"
#include "mvnplan/planners/planners.hpp"

namespace mvnplan::planners {
namespace {

using namespace testing;

struct Tally {
  int queries = 0, solved = 0, gap = 0, gap_solved = 0;
  size_t turns[2] = {0, 0};
  double ms[2] = {0, 0};
  int both = 0;
  int fallbacks = 0;
  size_t capped = 0;
};

struct Scene {
  cspace::BlockedGrid grid;
  std::vector<cspace::SectorMask> masks;
};

void run_queries(const Scene& scene, const cspace::GridFrame& frame, std::mt19937& rng, int queries, bool exact,
                 Tally& tally, const std::string& label) {
  const cspace::Model model = cspace::build(scene.grid, scene.masks);
  const Voxels vox = brute_voxels(scene.grid, scene.masks);
  for (int q = 0; q < queries; ++q) {
    Pose start = random_free_pose(rng, vox, frame);
    Pose goal = random_free_pose(rng, vox, frame);
    if (q % 7 == 3) goal = {start.x, start.y, cspace::GridFrame::wrap(start.theta + 2.0)};  // turn on the spot
    const bool start_ok = !voxels_holding(vox, frame, start).empty();
    const bool goal_ok = !voxels_holding(vox, frame, goal).empty();
    const bool in_r = start_ok && goal_ok && reachable_R(vox, frame, start, goal);
    const bool in_s = start_ok && goal_ok && reachable_S(vox, frame, start, goal);
    ASSERT_TRUE(!in_r || in_s);
    const std::string what = label + " query " + std::to_string(q);
    bool solved[2] = {false, false};
    for (int p = 0; p < 2; ++p) {
      const PlanResult r = p == 0 ? plan_mvn(model, frame, start, goal) : plan_holonomic(model, frame, start, goal);
      const std::string who = what + (p == 0 ? " mvn" : " mvn-holonomic") + ": " + r.message;
      tally.ms[p] += r.stats.time_ms;
      tally.capped += r.stats.capped;
      if (!start_ok) {
        EXPECT_EQ(r.status, PlanStatus::InvalidStart) << who;
        continue;
      }
      if (!goal_ok) {
        EXPECT_EQ(r.status, PlanStatus::InvalidGoal) << who;
        continue;
      }
      // Not solved: Incomplete, for the model's resolution or the theta-return limit (counted).
      EXPECT_TRUE(r.status == PlanStatus::Solved || honest_incomplete(r)) << who << " (limit: " << r.stats.limit << ")";
      EXPECT_EQ(r.message.find("internal"), std::string::npos) << who;
      if (in_r) {
        EXPECT_TRUE(r.solved()) << who << " (the realisable graph R has a path)";
      }
      if (exact) {
        EXPECT_EQ(r.solved(), in_r) << who;
      }
      if (r.solved()) {
        EXPECT_TRUE(in_s) << who << " (no path in the 6-connected graph S)";
        const PathCheck c = check_path_on_model(model, frame, r.poses);
        EXPECT_TRUE(c) << who << ": " << c.reason;
        expect_contract_path(r.poses, start, goal, who);
        EXPECT_EQ(r.stats.rotations, [&] {
          PlanStats s;
          measure_path(r.poses, s);
          return s.rotations;
        }());
        solved[p] = true;
        tally.fallbacks += r.stats.drawing_fallback ? 1 : 0;
      } else {
        EXPECT_TRUE(r.poses.empty()) << who;
      }
    }
    if (!start_ok || !goal_ok) continue;
    ++tally.queries;
    tally.solved += solved[0] ? 1 : 0;
    if (in_s && !in_r) {
      ++tally.gap;
      tally.gap_solved += solved[0] ? 1 : 0;
    }
    if (solved[0] && solved[1]) {
      ++tally.both;
      tally.turns[0] += [&] { return plan_mvn(model, frame, start, goal).stats.rotations; }();
      tally.turns[1] += [&] { return plan_holonomic(model, frame, start, goal).stats.rotations; }();
    }
  }
}

void report(const char* name, const Tally& t) {
  std::printf("[ %s ] %d queries, %d solved by mvn; %d in S but not R (%d of them solved); "
              "turns per path where both solved (%d): mvn %.2f, mvn-holonomic %.2f; mean ms: mvn %.3f, holonomic %.3f; "
              "drawing fallbacks %d; windows capped %zu\n",
              name, t.queries, t.solved, t.gap, t.gap_solved, t.both, t.both ? double(t.turns[0]) / t.both : 0.0,
              t.both ? double(t.turns[1]) / t.both : 0.0, t.queries ? t.ms[0] / t.queries : 0.0,
              t.queries ? t.ms[1] / t.queries : 0.0, t.fallbacks, t.capped);
}

TEST(planners_plan, RandomModelsCompleteForRAndWithinS) {
  std::mt19937 rng(4242);
  Tally tally;
  for (int trial = 0; trial < 60; ++trial) {
    Scene scene;
    const int log2_side = 3 + trial % 3;  // 8 to 32
    const int sectors = 4 << (trial % 3);  // 4 to 16
    scene.grid = trial % 2 == 0 ? random_grid(rng, log2_side, 2 + trial % 3, (1 << log2_side) / 2)
                                : rooms_grid(rng, log2_side, 2, 1, 3 + trial % 3, trial % 4);
    scene.masks = trial % 3 == 0 ? random_masks(rng, sectors, 1.0 + trial % 2)
                                 : rectangle_masks(sectors, 0.3, 1.2 + 0.2 * (trial % 3), 0.6);
    const auto frame = frame_for(log2_side, sectors, -3.3 + 0.7 * trial, 1.1, 0.05 + 0.025 * (trial % 3));
    run_queries(scene, frame, rng, 12, false, tally, "trial " + std::to_string(trial));
    if (::testing::Test::HasFatalFailure()) return;
  }
  report("random", tally);
  EXPECT_GT(tally.solved, tally.queries / 4);
}

TEST(planners_plan, FewAndWideSectors) {
  std::mt19937 rng(77);
  Tally tally;
  for (int trial = 0; trial < 24; ++trial) {
    Scene scene;
    const int log2_side = 3 + trial % 3;
    const int sectors = trial % 2 == 0 ? 1 : 2;
    scene.grid = random_grid(rng, log2_side, 3, (1 << log2_side));
    scene.masks = random_masks(rng, sectors, 1.0);
    const auto frame = frame_for(log2_side, sectors, 0.5, -0.25, 0.1);
    run_queries(scene, frame, rng, 10, false, tally, "trial " + std::to_string(trial));
    if (::testing::Test::HasFatalFailure()) return;
  }
  report("1-2 sectors", tally);
}

// Every sector has the same mask: each cell is free in all sectors or in none. Then R and S
// have the same connected components (4-connected free cells), and the planners match them.
TEST(planners_plan, AllOrNothingCellsExactlyR) {
  std::mt19937 rng(9001);
  Tally tally;
  for (int trial = 0; trial < 40; ++trial) {
    Scene scene;
    const int log2_side = 3 + trial % 3;
    const int sectors = 4 << (trial % 3);
    scene.grid = trial % 2 == 0 ? random_grid(rng, log2_side, 3, (1 << log2_side) * 2)
                                : rooms_grid(rng, log2_side, 2, 1, 2, 3);
    const auto one = random_mask(rng, 0.8);
    scene.masks.assign(static_cast<size_t>(sectors), one);
    const auto frame = frame_for(log2_side, sectors, 1.0, 2.0, 0.05);
    run_queries(scene, frame, rng, 12, true, tally, "trial " + std::to_string(trial));
    if (::testing::Test::HasFatalFailure()) return;
  }
  report("all-or-nothing", tally);
  EXPECT_EQ(tally.gap, 0);
}

TEST(planners_plan, InvalidStartAndGoal) {
  std::mt19937 rng(5);
  Scene scene;
  scene.grid = rooms_grid(rng, 4, 2, 1, 3, 0);
  scene.masks = rectangle_masks(8, 0.3, 1.2, 0.5);
  const cspace::Model model = cspace::build(scene.grid, scene.masks);
  const auto frame = frame_for(4, 8, 0.0, 0.0, 0.1);
  const Pose wall{0.05, 0.05, 0.0};  // in the outer wall
  const Voxels vox = brute_voxels(scene.grid, scene.masks);
  const Pose ok = random_free_pose(rng, vox, frame);
  for (int p = 0; p < 2; ++p) {
    auto run = [&](const Pose& s, const Pose& g) {
      return p == 0 ? plan_mvn(model, frame, s, g) : plan_holonomic(model, frame, s, g);
    };
    EXPECT_EQ(run(wall, ok).status, PlanStatus::InvalidStart);
    EXPECT_EQ(run(ok, wall).status, PlanStatus::InvalidGoal);
    EXPECT_EQ(run({-5.0, 0.5, 0.0}, ok).status, PlanStatus::InvalidStart);  // outside the grid
    EXPECT_THROW((void)run({std::nan(""), 0.0, 0.0}, ok), std::invalid_argument);
    const PlanResult same = run(ok, ok);
    ASSERT_TRUE(same.solved()) << same.message;
    EXPECT_EQ(same.poses.size(), 1U);
  }
  EXPECT_THROW((void)plan_mvn(model, frame_for(4, 16, 0, 0, 0.1), ok, ok), std::invalid_argument);
  EXPECT_THROW((void)plan_mvn(model, frame, ok, ok, {.rotation_weight = -1}), std::invalid_argument);
}

TEST(planners_plan, ShortcutKeepsThePathValidAndNeverLonger) {
  std::mt19937 rng(31);
  int shortened = 0, paths = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Scene scene;
    scene.grid = rooms_grid(rng, 5, 2, 1, 4, 2);
    scene.masks = rectangle_masks(8, 0.3, 1.4, 0.6);
    const cspace::Model model = cspace::build(scene.grid, scene.masks);
    const auto frame = frame_for(5, 8, -1.0, 0.5, 0.05);
    const Voxels vox = brute_voxels(scene.grid, scene.masks);
    for (int q = 0; q < 4; ++q) {
      const Pose s = random_free_pose(rng, vox, frame), g = random_free_pose(rng, vox, frame);
      const PlanResult r = plan_holonomic(model, frame, s, g);
      if (!r.solved()) continue;
      const auto out = shortcut_path(model, frame, r.poses);
      ++paths;
      EXPECT_TRUE(check_path_on_model(model, frame, out));
      expect_contract_path(out, s, g, "shortcut");
      EXPECT_LE(out.size(), r.poses.size());
      EXPECT_EQ(out.front(), r.poses.front());
      EXPECT_EQ(out.back(), r.poses.back());
      shortened += out.size() < r.poses.size() ? 1 : 0;
    }
  }
  EXPECT_GT(paths, 10);
  EXPECT_GT(shortened, 0);
}

TEST(planners_plan, ParametersByName) {
  MvnOptions m;
  EXPECT_TRUE(set_parameter(m, "rotation_weight", 0.5));
  EXPECT_EQ(m.rotation_weight, 0.5);
  EXPECT_TRUE(set_parameter(m, "max_expansions", 10));
  EXPECT_EQ(m.limits.max_expansions, 10U);
  EXPECT_FALSE(set_parameter(m, "nope", 1));
  EXPECT_THROW(set_parameter(m, "rotation_weight", -1), std::invalid_argument);
  HolonomicOptions h;
  EXPECT_FALSE(set_parameter(h, "rotation_weight", 1));
  EXPECT_EQ(planner_from_name("mvn"), PlannerKind::Mvn);
  EXPECT_EQ(planner_from_name("mvn-holonomic"), PlannerKind::MvnHolonomic);
  EXPECT_FALSE(planner_from_name("rrt"));
}

}  // namespace
}  // namespace mvnplan::planners
