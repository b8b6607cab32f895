// The planner interface (planners/planner.hpp) through the registry of every planner: each
// declared parameter's range is the range its setter checks (both ends accepted, one step
// beyond refused with its name in the message), getters read back what was set, the status
// words round-trip, and every planner of the registry solves the embedded apartment's query
// (or says why not) through the same solve() call.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include "mvnplan/planners/planner.hpp"
#include "mvnplan/planners/catalog.hpp"
#include "mvnplan/registry/registry.hpp"
#include "mvnplan/validation/exact.hpp"

namespace {

using namespace mvnplan;
using planners::ParamSet;
using planners::PlanStatus;

const std::string kSource = MVNPLAN_SOURCE_DIR;

TEST(Registry, NamesAreUniqueAndMakePlannersOfThatName) {
  const auto& registry = planner_registry();
  std::set<std::string> names;
  for (const auto& e : registry.entries()) {
    EXPECT_TRUE(names.insert(e.name).second) << e.name;
    EXPECT_FALSE(e.summary.empty()) << e.name;
    const auto p = registry.make(e.name);
    ASSERT_NE(p, nullptr);
    EXPECT_EQ(p->name(), e.name);
  }
  for (const char* n : {"mvn", "mvn+refine", "turn-points", "turn-points+mvn", "turn-points+mvn+refine", "mvn-holonomic",
                        "mvn-robust", "mvn-robust-paper", "ompl", "grid-lower-bound"}) {
    EXPECT_TRUE(names.count(n)) << n;
  }
  EXPECT_EQ(registry.make("astar"), nullptr);
}

TEST(Registry, StatusWordsRoundTrip) {
  std::set<std::string> words;
  for (const PlanStatus s : {PlanStatus::Solved, PlanStatus::NoPath, PlanStatus::Incomplete, PlanStatus::InvalidStart,
                             PlanStatus::InvalidGoal, PlanStatus::Timeout, PlanStatus::Approximate, PlanStatus::InvalidPath,
                             PlanStatus::Crashed, PlanStatus::Error}) {
    const std::string w = planners::to_string(s);
    EXPECT_TRUE(words.insert(w).second) << w;
    EXPECT_EQ(planners::plan_status_from_string(w), s) << w;
  }
  EXPECT_EQ(words.count("invalid_start"), 1U);
  EXPECT_FALSE(planners::plan_status_from_string("start_invalid"));
}

// Every declared parameter: the default reads back, the range's ends are accepted, beyond them
// refused (with the parameter's name), a value that does not parse refused.
TEST(Registry, DeclaredRangesAreTheCheckedRanges) {
  for (const auto& e : planner_registry().entries()) {
    const auto planner = e.make();
    for (const ParamSet::Param& p : planner->params().params()) {
      SCOPED_TRACE(e.name + " " + p.name + " " + p.range());
      auto fresh = e.make();
      ParamSet& ps = fresh->params();
      EXPECT_EQ(ps.get(p.name), p.default_value);
      const auto refused = [&](const std::string& v) {
        try {
          ps.set(p.name, v);
        } catch (const std::invalid_argument& ex) {
          EXPECT_NE(std::string(ex.what()).find(p.name), std::string::npos) << ex.what();
          return true;
        }
        return false;
      };
      switch (p.type) {
        case ParamSet::Type::Bool:
          EXPECT_TRUE(ps.set(p.name, "1"));
          EXPECT_EQ(ps.get(p.name), "1");
          EXPECT_TRUE(ps.set(p.name, "false"));
          EXPECT_EQ(ps.get(p.name), "0");
          EXPECT_TRUE(refused("0.5"));
          break;
        case ParamSet::Type::Int:
        case ParamSet::Type::Double: {
          const bool integer = p.type == ParamSet::Type::Int;
          const double lo = std::isfinite(p.lo) ? p.lo : -1e6;
          const double hi = std::isfinite(p.hi) ? p.hi : 1e6;
          // The robust planners' probability is open at both ends (the setter says so).
          const bool open = p.name == "probability";
          if (!open) {
            EXPECT_TRUE(ps.set(p.name, lo));
            EXPECT_EQ(std::stod(ps.get(p.name)), lo);
            EXPECT_TRUE(ps.set(p.name, hi));
            EXPECT_EQ(std::stod(ps.get(p.name)), hi);
          } else {
            EXPECT_TRUE(refused("0"));
            EXPECT_TRUE(refused("1"));
            EXPECT_TRUE(ps.set(p.name, 0.5));
          }
          if (std::isfinite(p.lo)) {
            EXPECT_TRUE(refused(ParamSet::number_text(p.lo - (integer ? 1 : 1e-3 * (1 + std::abs(p.lo))))));
          }
          if (std::isfinite(p.hi)) {
            EXPECT_TRUE(refused(ParamSet::number_text(p.hi + (integer ? 1 : 1e-3 * (1 + std::abs(p.hi))))));
          }
          if (integer && hi - lo >= 1) {
            EXPECT_TRUE(refused(ParamSet::number_text(lo + 0.5)));
          }
          EXPECT_TRUE(refused("twelve"));
          break;
        }
        case ParamSet::Type::Enum:
          ASSERT_FALSE(p.choices.empty());
          for (const auto& c : p.choices) {
            EXPECT_TRUE(ps.set(p.name, c));
            EXPECT_EQ(ps.get(p.name), c);
          }
          EXPECT_TRUE(refused("no-such-choice"));
          break;
        case ParamSet::Type::Text: break;
      }
    }
    // Names nobody declared: refused unless the planner hands them on (OMPL's own parameters).
    auto fresh = e.make();
    EXPECT_EQ(fresh->params().set("no_such_parameter", "1"), !fresh->params().passthrough_help().empty()) << e.name;
  }
}

// The same call solves a query with every planner that draws CONTRACT paths or a bound.
TEST(Registry, EveryPlannerSolvesThroughTheSameCall) {
  planners::Workspace ws(geometry::Map::load(kSource + "/data/apartment.json"),
                         geometry::Robot::load(kSource + "/data/wheelchair.json"), cspace::ModelOptions{});
  const planners::Query q{.start = {1.5, 3.5, 0}, .goal = {3.5, 7, M_PI}, .seed = 7};
  for (const auto& e : planner_registry().entries()) {
    SCOPED_TRACE(e.name);
    auto p = e.make();
    if (e.name == "ompl") {
      ASSERT_TRUE(p->params().set("space", "turn_in_place"));
      p->check_settings();
    }
    const planners::Result r = p->solve(ws, q, planners::StopCondition::after_seconds(20));
    ASSERT_EQ(r.status, PlanStatus::Solved) << r.detail;
    if (r.contract_path) {
      ASSERT_GE(r.poses.size(), 2U);
      EXPECT_NEAR(r.poses.front().x, q.start.x, 1e-9);
      EXPECT_NEAR(r.poses.back().y, q.goal.y, 1e-9);
    } else {
      EXPECT_TRUE(r.length_m.has_value());
    }
    EXPECT_TRUE(r.stats.is_object());
  }
}

// exact_pull on every catalog planner: the path passes the exact check, is no longer than the
// planner's own and has no more turns; its statistics say what the pulling did.
TEST(Registry, ExactPullKeepsEveryCatalogPathExactlyFreeAndNoLonger) {
  planners::Workspace ws(geometry::Map::load(kSource + "/data/apartment.json"),
                         geometry::Robot::load(kSource + "/data/wheelchair.json"), cspace::ModelOptions{});
  const validation::ExactWorld world(ws.map(), ws.robot());
  const planners::Query q{.start = {1.5, 3.5, 0}, .goal = {3.5, 7, M_PI}, .seed = 7};
  int shorter = 0;
  for (const planners::PlannerKind kind : planners::all_planners()) {
    const std::string name = planners::planner_name(kind);
    SCOPED_TRACE(name);
    const auto plain = planner_registry().make(name);
    const auto pulled = planner_registry().make(name);
    ASSERT_TRUE(pulled->params().set("exact_pull", "1"));
    const planners::Result a = plain->solve(ws, q, planners::StopCondition::after_seconds(20));
    const planners::Result b = pulled->solve(ws, q, planners::StopCondition::after_seconds(20));
    if (a.status != PlanStatus::Solved) {
      EXPECT_EQ(b.status, a.status);
      continue;
    }
    ASSERT_EQ(b.status, PlanStatus::Solved) << b.detail;
    const auto check = validation::check_path(world, b.poses);
    EXPECT_TRUE(check.valid) << check.problem;
    const auto before = validation::check_path(world, a.poses);
    EXPECT_LE(check.length_m, before.length_m + 1e-9);
    EXPECT_LE(b.plan_stats.rotations, a.plan_stats.rotations);
    ASSERT_TRUE(b.stats.contains("exact_pull"));
    EXPECT_NEAR(b.stats["exact_pull"]["length_after_m"].get<double>(), check.length_m, 1e-9);
    EXPECT_FALSE(a.stats.contains("exact_pull"));
    shorter += check.length_m < before.length_m - 1e-6;
  }
  EXPECT_GT(shorter, 0);
}

// prepare() makes beforehand what solve() would make (the model, the prepared refinement, the
// exact checker): the same answer either way.
TEST(Registry, PrepareBeforehandGivesTheSameAnswer) {
  const planners::Query q{.start = {1.5, 3.5, 0}, .goal = {3.5, 7, M_PI}, .seed = 7};
  std::vector<planners::Pose> paths[2];
  for (int prepared = 0; prepared < 2; ++prepared) {
    planners::Workspace ws(geometry::Map::load(kSource + "/data/apartment.json"),
                           geometry::Robot::load(kSource + "/data/wheelchair.json"), cspace::ModelOptions{});
    const auto p = planner_registry().make("turn-points+mvn+refine");
    ASSERT_TRUE(p->params().set("exact_pull", "1"));
    if (prepared) {
      p->prepare(ws);
      EXPECT_TRUE(ws.model_built());
    }
    const planners::Result r = p->solve(ws, q, planners::StopCondition::after_seconds(20));
    ASSERT_EQ(r.status, PlanStatus::Solved) << r.detail;
    EXPECT_GT(r.model_ms, ws.model_ms());  // the exact checker's build counted with the model
    paths[prepared] = r.poses;
  }
  EXPECT_EQ(paths[0], paths[1]);
}

TEST(Registry, InvalidStartIsAStatus) {
  planners::Workspace ws(geometry::Map::load(kSource + "/data/apartment.json"),
                         geometry::Robot::load(kSource + "/data/wheelchair.json"), cspace::ModelOptions{});
  const planners::Query q{.start = {-5, -5, 0}, .goal = {3.5, 7, M_PI}};
  for (const char* name : {"mvn", "mvn-holonomic", "mvn-robust-paper"}) {
    const auto r = planner_registry().make(name)->solve(ws, q, {});
    EXPECT_EQ(r.status, PlanStatus::InvalidStart) << name << ": " << r.detail;
  }
}

}  // namespace
