// The planner catalog (planners/catalog.hpp) and the limits that can end a search: each is
// forced here, and each must be counted in the stats and named in the answer (Incomplete or
// Timeout, PlanStats::limit, the message), never reported as a proven no-path.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "helpers.hpp"
#include "mvnplan/planners/catalog.hpp"

namespace mvnplan::planners {
namespace {

using namespace testing;

bool has(const std::vector<ParamInfo>& params, const std::string& name) {
  for (const auto& p : params) {
    if (p.name == name) return true;
  }
  return false;
}

TEST(planners_catalog, NamesDefaultsAndParameters) {
  for (const PlannerKind k : all_planners()) {
    ASSERT_EQ(planner_from_name(planner_name(k)), k);
    EXPECT_FALSE(std::string(planner_summary(k)).empty());
  }
  EXPECT_EQ(all_planners().size(), 6U);
  EXPECT_FALSE(planner_from_name("rrt"));
  // mvn is the paper's window search alone: no accelerations, none settable.
  const PlannerSettings mvn = default_settings(PlannerKind::Mvn);
  EXPECT_FALSE(mvn.mvn.turn_points);
  EXPECT_FALSE(mvn.mvn.jumps);
  EXPECT_FALSE(mvn.mvn.component_split);
  EXPECT_TRUE(mvn.mvn.windows);
  EXPECT_EQ(mvn.refine.levels, 0);
  for (const char* accel : {"turn_points", "jumps", "turn_radius", "refine_levels"}) {
    EXPECT_FALSE(has(parameters(PlannerKind::Mvn), accel)) << accel;
    PlannerSettings s = mvn;
    EXPECT_FALSE(set_parameter(PlannerKind::Mvn, s, accel, 1)) << accel;
  }
  const PlannerSettings tp = default_settings(PlannerKind::TurnPoints);
  EXPECT_TRUE(tp.mvn.turn_points);
  EXPECT_FALSE(tp.mvn.windows);
  const PlannerSettings tpm = default_settings(PlannerKind::TurnPointsMvnRefine);
  EXPECT_TRUE(tpm.mvn.turn_points && tpm.mvn.jumps && tpm.mvn.component_split && tpm.mvn.windows);
  EXPECT_EQ(tpm.refine.levels, 2);
  EXPECT_TRUE(refines(PlannerKind::MvnRefine));
  EXPECT_FALSE(refines(PlannerKind::TurnPointsMvn));
  PlannerSettings r = default_settings(PlannerKind::MvnRefine);
  EXPECT_TRUE(set_parameter(PlannerKind::MvnRefine, r, "refine_levels", 3));
  EXPECT_EQ(r.refine.levels, 3);
  EXPECT_THROW(set_parameter(PlannerKind::MvnRefine, r, "refine_levels", 0), std::invalid_argument);
  EXPECT_THROW(set_parameter(PlannerKind::Mvn, r, "max_theta_returns", 65), std::invalid_argument);
  // Every declared parameter is accepted at the low end of its declared range.
  for (const PlannerKind k : all_planners()) {
    for (const ParamInfo& p : parameters(k)) {
      PlannerSettings s = default_settings(k);
      const double lo = std::stod(p.range.substr(0, p.range.find(':')));
      EXPECT_TRUE(set_parameter(k, s, p.name, lo)) << planner_name(k) << " " << p.name;
    }
  }
}

// A few random rooms models with queries whose start and goal are free.
struct Case {
  cspace::Model model;
  cspace::GridFrame frame;
  Pose start, goal;
};

template <class F>
void for_random_queries(uint32_t seed, int trials, F&& f) {
  std::mt19937 rng(seed);
  for (int trial = 0; trial < trials; ++trial) {
    const int log2_side = 4 + trial % 2;
    const int sectors = 8 << (trial % 2);
    const auto grid = rooms_grid(rng, log2_side, 2, 1, 3 + trial % 3, trial % 4);
    const auto masks = rectangle_masks(sectors, 0.3, 1.4, 0.6);
    const auto frame = frame_for(log2_side, sectors, 0.0, 0.0, 0.05);
    const cspace::Model model = cspace::build(grid, masks);
    const ModelCache cache(model, frame);
    const Voxels vox = brute_voxels(grid, masks);
    for (int q = 0; q < 8; ++q) {
      const Pose s = random_free_pose(rng, vox, frame), g = random_free_pose(rng, vox, frame);
      if (voxels_holding(vox, frame, s).empty() || voxels_holding(vox, frame, g).empty()) continue;
      if (f(cache, s, g)) return;
    }
  }
}

TEST(planners_limits, WindowCapIsCountedAndNamed) {
  int forced = 0;
  for_random_queries(11, 12, [&](const ModelCache& cache, const Pose& s, const Pose& g) {
    if (!plan_mvn(cache, s, g).solved()) return false;
    MvnOptions capped;
    capped.limits.max_windows_per_code = 1;
    const PlanResult r = plan_mvn(cache, s, g, capped);
    if (r.solved()) return false;
    EXPECT_EQ(r.status, PlanStatus::Incomplete);
    EXPECT_GT(r.stats.capped, 0U);
    EXPECT_NE(r.stats.limit.find("max_windows_per_code"), std::string::npos) << r.stats.limit;
    EXPECT_NE(r.message.find("max_windows_per_code (1)"), std::string::npos) << r.message;
    EXPECT_TRUE(honest_incomplete(r)) << r.message;
    return ++forced >= 3;
  });
  EXPECT_GE(forced, 3);
}

TEST(planners_limits, ThetaReturnsAreCountedAndNamed) {
  int forced = 0;
  for (const bool holonomic : {false, true}) {
    for_random_queries(5, 40, [&](const ModelCache& cache, const Pose& s, const Pose& g) {
      MvnOptions m;
      m.limits.max_theta_returns = 0;
      HolonomicOptions h;
      h.limits.max_theta_returns = 0;
      const PlanResult r = holonomic ? plan_holonomic(cache, s, g, h) : plan_mvn(cache, s, g, m);
      if (r.solved() || r.stats.theta_cut == 0) return false;
      EXPECT_EQ(r.status, PlanStatus::Incomplete);
      EXPECT_NE(r.stats.limit.find("theta_returns"), std::string::npos) << r.stats.limit;
      EXPECT_NE(r.message.find("max_theta_returns (0"), std::string::npos) << r.message;
      EXPECT_TRUE(honest_incomplete(r)) << r.message;
      ++forced;
      return true;
    });
  }
  EXPECT_EQ(forced, 2);
}

TEST(planners_limits, MaxExpansionsIsCountedAndNamed) {
  int forced = 0;
  for_random_queries(3, 4, [&](const ModelCache& cache, const Pose& s, const Pose& g) {
    const PlanResult full = plan_mvn(cache, s, g);
    if (!full.solved() || full.stats.expanded < 3) return false;
    MvnOptions m;
    m.limits.max_expansions = 2;
    HolonomicOptions h;
    h.limits.max_expansions = 1;
    for (const PlanResult& r : {plan_mvn(cache, s, g, m), plan_holonomic(cache, s, g, h)}) {
      EXPECT_EQ(r.status, PlanStatus::Incomplete) << r.message;
      EXPECT_TRUE(r.stats.expansions_cut);
      EXPECT_NE(r.stats.limit.find("max_expansions"), std::string::npos) << r.stats.limit;
      EXPECT_TRUE(r.poses.empty());
    }
    return ++forced >= 1;
  });
  EXPECT_EQ(forced, 1);
}

// The turn-point layer alone cannot manoeuvre: a query it cannot answer is Incomplete
// ("turn_points"), while the window search solves it.
TEST(planners_limits, TurnPointsAloneSayTheyAreNotComplete) {
  int forced = 0;
  for_random_queries(17, 30, [&](const ModelCache& cache, const Pose& s, const Pose& g) {
    const PlannerInputs in{.cache = &cache};
    const RefinedPlan tp = run_planner(PlannerKind::TurnPoints, default_settings(PlannerKind::TurnPoints), in, s, g);
    if (tp.result.solved()) {
      EXPECT_EQ(tp.result.stats.method, "turn-points");
      return false;
    }
    const RefinedPlan w = run_planner(PlannerKind::Mvn, default_settings(PlannerKind::Mvn), in, s, g);
    if (!w.result.solved()) return false;
    EXPECT_EQ(w.result.stats.planner, "mvn");
    EXPECT_EQ(w.result.stats.method, "windows");
    EXPECT_EQ(tp.result.status, PlanStatus::Incomplete);
    EXPECT_EQ(tp.result.stats.limit, "turn_points");
    EXPECT_EQ(tp.result.stats.planner, "turn-points");
    EXPECT_EQ(tp.result.message.rfind("incomplete: the turn-point layer", 0), 0U) << tp.result.message;
    return ++forced >= 2;
  });
  EXPECT_EQ(forced, 2);
}

// The window search of mvn stores image codes and expands windows only: no turn-point layer
// ran, no jump was taken, the components were not consulted.
TEST(planners_catalog, MvnRunsTheWindowSearchAlone) {
  int solved = 0;
  for_random_queries(23, 6, [&](const ModelCache& cache, const Pose& s, const Pose& g) {
    const RefinedPlan r = run_planner(PlannerKind::Mvn, default_settings(PlannerKind::Mvn), {.cache = &cache}, s, g);
    EXPECT_EQ(r.result.stats.turn_layer_expanded, 0U);
    EXPECT_FALSE(r.result.stats.components_differ);
    for (const auto& stage : r.result.stats.stages) {
      EXPECT_NE(stage.stage, "turn-points");
      EXPECT_NE(stage.stage, "components");
    }
    if (r.result.solved()) {
      EXPECT_EQ(r.result.stats.method, "windows");
      ++solved;
    }
    return false;
  });
  EXPECT_GT(solved, 10);
}

}  // namespace
}  // namespace mvnplan::planners
