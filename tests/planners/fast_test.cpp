// The accelerations of plan_mvn and plan_holonomic (docs/planners.md): the per-model cache, the
// turn-point layer, the jumps of the window search, the voxel-graph components, the smoothing
// and the taut pulling. Each stage, alone or combined, keeps the guarantees the planners had:
// complete for the realisable graph R, never beyond the 6-connected graph S, every path passes the model
// check and the CONTRACT rules and starts and ends exactly at the requested poses.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <string>

#include "helpers.hpp"
#include "mvnplan/planners/planners.hpp"

namespace mvnplan::planners {
namespace {

using namespace testing;

struct Variant {
  const char* name;
  bool turn_points, jumps, smooth, shorten;
};

constexpr Variant kVariants[] = {
    {"paper only (no turn points, no jumps, raw drawing)", false, false, false, false},
    {"turn points only", true, false, false, false},
    {"jumps only", false, true, false, false},
    {"smoothing only", false, false, true, false},
    {"taut pulling only", false, false, false, true},
    {"defaults", true, true, true, true},
};

void expect_exact_ends(const std::vector<Pose>& poses, const Pose& start, const Pose& goal, const std::string& who) {
  ASSERT_FALSE(poses.empty()) << who;
  EXPECT_EQ(poses.front(), start) << who;
  EXPECT_EQ(poses.back(), goal) << who;
}

TEST(planners_fast, EveryStageKeepsCompletenessAndSoundness) {
  for (const Variant& v : kVariants) {
    std::mt19937 rng(2024);
    int queries = 0, solved = 0, by_turns = 0;
    for (int trial = 0; trial < 24; ++trial) {
      const int log2_side = 3 + trial % 3;
      const int sectors = 4 << (trial % 3);
      const auto grid = trial % 2 == 0 ? random_grid(rng, log2_side, 2 + trial % 3, (1 << log2_side) / 2)
                                       : rooms_grid(rng, log2_side, 2, 1, 3 + trial % 3, trial % 4);
      const auto masks = trial % 3 == 0 ? random_masks(rng, sectors, 1.0 + trial % 2)
                                        : rectangle_masks(sectors, 0.3, 1.2 + 0.2 * (trial % 3), 0.6);
      const auto frame = frame_for(log2_side, sectors, -1.3 + 0.7 * trial, 0.4, 0.05 + 0.025 * (trial % 3));
      const cspace::Model model = cspace::build(grid, masks);
      const ModelCache cache(model, frame);
      const Voxels vox = brute_voxels(grid, masks);
      MvnOptions o;
      o.turn_points = v.turn_points;
      o.jumps = v.jumps;
      o.component_split = v.turn_points;
      o.smooth = v.smooth;
      o.shorten = v.shorten;
      for (int q = 0; q < 10; ++q) {
        const Pose start = random_free_pose(rng, vox, frame);
        Pose goal = random_free_pose(rng, vox, frame);
        if (q % 5 == 2) goal = {start.x, start.y, mvnplan::wrap_angle(start.theta - 2.5)};
        if (voxels_holding(vox, frame, start).empty() || voxels_holding(vox, frame, goal).empty()) continue;
        const bool in_r = reachable_R(vox, frame, start, goal);
        const bool in_s = reachable_S(vox, frame, start, goal);
        const std::string who = std::string(v.name) + ", trial " + std::to_string(trial) + " query " + std::to_string(q);
        const PlanResult r = plan_mvn(cache, start, goal, o);
        ++queries;
        EXPECT_EQ(r.message.find("internal"), std::string::npos) << who << ": " << r.message;
        if (in_r) {
          EXPECT_TRUE(r.solved()) << who << " (R has a path): " << r.message;
        }
        if (!r.solved()) {
          // A conservative model proves nothing: exhausted (or split by the components) is
          // Incomplete for lack of resolution; the theta-return limit may cut manoeuvres (counted).
          EXPECT_EQ(r.status, PlanStatus::Incomplete) << who;
          EXPECT_TRUE(honest_incomplete(r)) << who << ": " << r.message;
          continue;
        }
        ++solved;
        by_turns += r.stats.method == "turn-points" ? 1 : 0;
        if (!v.turn_points) {
          EXPECT_EQ(r.stats.method, "windows") << who;
        }
        EXPECT_TRUE(in_s) << who << " (no path in S)";
        const PathCheck c = check_path_on_model(model, frame, r.poses);
        EXPECT_TRUE(c) << who << ": " << c.reason;
        expect_contract_path(r.poses, start, goal, who);
        expect_exact_ends(r.poses, start, goal, who);
        if (::testing::Test::HasFatalFailure()) return;
      }
    }
    std::printf("[ %s ] %d queries, %d solved, %d by the turn-point layer\n", v.name, queries, solved, by_turns);
  }
}

TEST(planners_fast, CacheAnswersLikeTheOneShotCalls) {
  std::mt19937 rng(99);
  const auto grid = rooms_grid(rng, 6, 2, 1, 6, 3);
  const auto masks = rectangle_masks(16, 0.5, 2.0, 0.8);
  const auto frame = frame_for(6, 16, 2.0, -1.0, 0.05);
  const cspace::Model model = cspace::build(grid, masks);
  const ModelCache cache(model, frame);
  EXPECT_EQ(&cache.model(), &model);
  EXPECT_GT(cache.bytes(), 0U);
  const Voxels vox = brute_voxels(grid, masks);
  for (int q = 0; q < 20; ++q) {
    const Pose s = random_free_pose(rng, vox, frame), g = random_free_pose(rng, vox, frame);
    const PlanResult a = plan_mvn(cache, s, g), b = plan_mvn(model, frame, s, g);
    EXPECT_EQ(a.status, b.status) << q;
    EXPECT_EQ(a.poses, b.poses) << q;
    const PlanResult c = plan_holonomic(cache, s, g), d = plan_holonomic(model, frame, s, g);
    EXPECT_EQ(c.status, d.status) << q;
    EXPECT_EQ(c.poses, d.poses) << q;
  }
  EXPECT_THROW(ModelCache(model, frame_for(6, 8, 0, 0, 0.05)), std::invalid_argument);
}

// An empty room, a small robot: every query between interior poses is a turn, a drive and a
// turn (the turn-point layer), never more than 3 turns.
TEST(planners_fast, OpenRoomTakesAtMostThreeTurns) {
  std::mt19937 rng(7);
  cspace::BlockedGrid grid;
  grid.spec.log2_side = 6;
  grid.cells.assign(64 * 64, 0);
  block_rect(grid, 0, 0, 63, 1);
  block_rect(grid, 0, 62, 63, 63);
  block_rect(grid, 0, 0, 1, 63);
  block_rect(grid, 62, 0, 63, 63);
  const auto masks = rectangle_masks(32, 1.0, 3.0, 1.0);
  const auto frame = frame_for(6, 32, 0.0, 0.0, 0.1);
  const cspace::Model model = cspace::build(grid, masks);
  const ModelCache cache(model, frame);
  std::uniform_real_distribution<double> pos(1.2, 5.2), ang(-3.14, 3.14);
  for (int q = 0; q < 30; ++q) {
    const Pose s{pos(rng), pos(rng), ang(rng)}, g{pos(rng), pos(rng), ang(rng)};
    const PlanResult r = plan_mvn(cache, s, g, MvnOptions::with_turn_points());
    ASSERT_TRUE(r.solved()) << q << ": " << r.message;
    EXPECT_EQ(r.stats.method, "turn-points") << q;
    EXPECT_LE(r.stats.rotations, 3U) << q;
    EXPECT_TRUE(check_path_on_model(model, frame, r.poses)) << q;
    expect_exact_ends(r.poses, s, g, "open room query " + std::to_string(q));
  }
  // Headings outside (-pi, pi] are kept bit for bit at the ends too.
  const Pose s{2.0, 2.0, 7.5}, g{4.5, 3.0, -9.0};
  for (int p = 0; p < 2; ++p) {
    const PlanResult r = p == 0 ? plan_mvn(cache, s, g) : plan_holonomic(cache, s, g);
    ASSERT_TRUE(r.solved()) << r.message;
    EXPECT_TRUE(check_path_on_model(model, frame, r.poses));
    expect_contract_path(r.poses, s, g, "unwrapped headings");
    expect_exact_ends(r.poses, s, g, "unwrapped headings");
  }
}

// Rooms with doors: the default planner solves every query between room centres, mostly with
// the turn-point layer, with fewer turns than the paper's search alone.
TEST(planners_fast, RoomsFewerTurnsThanThePaperAlone) {
  std::mt19937 rng(3);
  const auto grid = rooms_grid(rng, 7, 3, 2, 14, 0);
  const auto masks = rectangle_masks(32, 1.0, 4.0, 1.5);
  const auto frame = frame_for(7, 32, 0.0, 0.0, 0.1);
  const cspace::Model model = cspace::build(grid, masks);
  const ModelCache cache(model, frame);
  const double room = 128.0 / 3 * 0.1;
  size_t turns_default = 0, turns_paper = 0;
  int solved = 0;
  MvnOptions paper;
  paper.turn_points = false;
  paper.jumps = false;
  paper.smooth = false;
  for (int a = 0; a < 9; ++a) {
    for (int b = 0; b < 9; b += 4) {
      if (a == b) continue;
      const Pose s{(a % 3 + 0.5) * room, (a / 3 + 0.5) * room, 0.3 * a}, g{(b % 3 + 0.5) * room, (b / 3 + 0.5) * room, -0.2 * b};
      const PlanResult r = plan_mvn(cache, s, g, MvnOptions::with_turn_points()), p = plan_mvn(cache, s, g, paper);
      ASSERT_EQ(r.solved(), p.solved()) << a << " -> " << b;
      if (!r.solved()) continue;
      ++solved;
      EXPECT_TRUE(check_path_on_model(model, frame, r.poses));
      expect_exact_ends(r.poses, s, g, "rooms");
      turns_default += r.stats.rotations;
      turns_paper += p.stats.rotations;
    }
  }
  std::printf("[ rooms ] %d solved; turns: defaults %zu, paper's search alone %zu\n", solved, turns_default, turns_paper);
  EXPECT_GT(solved, 8);
  EXPECT_LT(turns_default, turns_paper);
}

// Two rooms without a door: with the component split (an acceleration), the conservative
// model's components answer before any search, as Incomplete (resolution): they prove nothing.
TEST(planners_fast, SeparateComponentsNeedNoSearch) {
  cspace::BlockedGrid grid;
  grid.spec.log2_side = 5;
  grid.cells.assign(32 * 32, 0);
  block_rect(grid, 15, 0, 16, 31);
  const auto masks = rectangle_masks(8, 0.3, 1.0, 0.4);
  const auto frame = frame_for(5, 8, 0.0, 0.0, 0.1);
  const cspace::Model model = cspace::build(grid, masks);
  const ModelCache cache(model, frame);
  const Pose s{0.8, 1.6, 0.0}, g{2.4, 1.6, 0.0};
  HolonomicOptions split;
  split.component_split = true;
  for (int p = 0; p < 2; ++p) {
    const PlanResult r = p == 0 ? plan_mvn(cache, s, g, MvnOptions::with_turn_points()) : plan_holonomic(cache, s, g, split);
    EXPECT_EQ(r.status, PlanStatus::Incomplete) << r.message;
    EXPECT_EQ(r.stats.limit, "resolution");
    EXPECT_TRUE(r.stats.components_differ);
    EXPECT_EQ(r.stats.expanded, 0U);
  }
  // Without it (the paper's planners), the search exhausts the model: the same verdict.
  for (int p = 0; p < 2; ++p) {
    const PlanResult r = p == 0 ? plan_mvn(cache, s, g) : plan_holonomic(cache, s, g);
    EXPECT_EQ(r.status, PlanStatus::Incomplete) << r.message;
    EXPECT_EQ(r.stats.limit, "resolution");
    EXPECT_FALSE(r.stats.components_differ);
    EXPECT_GT(r.stats.expanded, 0U);
  }
}

TEST(planners_fast, FlagsByName) {
  MvnOptions m;
  EXPECT_TRUE(set_parameter(m, "turn_points", 0));
  EXPECT_FALSE(m.turn_points);
  EXPECT_TRUE(set_parameter(m, "jumps", 0));
  EXPECT_FALSE(m.jumps);
  EXPECT_TRUE(set_parameter(m, "smooth", 0));
  EXPECT_FALSE(m.smooth);
  EXPECT_TRUE(set_parameter(m, "turn_cost", 3));
  EXPECT_EQ(m.turn_cost, 3.0);
  EXPECT_TRUE(set_parameter(m, "turn_radius", 10));
  EXPECT_EQ(m.turn_radius, 10.0);
  EXPECT_THROW(set_parameter(m, "turn_points", 0.5), std::invalid_argument);
  EXPECT_THROW(set_parameter(m, "turn_radius", 0), std::invalid_argument);
  HolonomicOptions h;
  EXPECT_TRUE(set_parameter(h, "smooth", 1));
  EXPECT_TRUE(h.smooth);
  EXPECT_FALSE(set_parameter(h, "turn_points", 1));
}

}  // namespace
}  // namespace mvnplan::planners
