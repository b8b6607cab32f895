// The MVN planners inside OMPL (ompl_adapter/): solved on the embedded apartment through
// ompl::geometric::SimpleSetup and ompl::tools::Benchmark, the path is the MVN planner's own,
// every motion passes the turn-in-place validator, the parameters are OMPL parameters, the
// termination condition stops the planner, and the statuses are OMPL's.
#include <gtest/gtest.h>

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/Exception.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "mvnplan/baselines/baselines.hpp"
#include "mvnplan/baselines/turn_in_place.hpp"
#include "mvnplan/cspace/from_geometry.hpp"
#include "mvnplan/geometry/sectors.hpp"
#include "mvnplan/ompl_adapter/mvn_planner.hpp"
#include "mvnplan/planners/cache.hpp"
#include "mvnplan/planners/planner.hpp"
#include "mvnplan/planners/planners.hpp"

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using mvnplan::geometry::Pose;
using mvnplan::ompl_adapter::MvnPlanner;

const std::string kMap = MVNPLAN_SOURCE_DIR "/data/apartment.json";
const std::string kRobot = MVNPLAN_SOURCE_DIR "/data/wheelchair.json";
// The README's query: from the kitchen into the bedroom.
const Pose kStart{1.5, 3.5, 0.0};
const Pose kGoal{3.5, 7.0, std::numbers::pi};

class OmplAdapter : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    map_ = std::make_unique<mvnplan::geometry::Map>(mvnplan::geometry::Map::load(kMap));
    robot_ = std::make_unique<mvnplan::geometry::Robot>(mvnplan::geometry::Robot::load(kRobot));
    world_ = std::make_unique<mvnplan::baselines::BaselineWorld>(*map_, *robot_);
    si_ = mvnplan::baselines::tip::space_information(*world_);
    mvn_ = std::make_shared<MvnPlanner>(si_, *map_, *robot_, "mvn");
    mvn_->setup();
  }
  static void TearDownTestSuite() {
    mvn_.reset();
    si_.reset();
    world_.reset();
    robot_.reset();
    map_.reset();
  }

  static ob::ScopedState<> state(const Pose& p) {
    ob::ScopedState<ob::SE2StateSpace> s(si_->getStateSpace());
    s->setXY(p.x, p.y);
    const double theta = mvnplan::geometry::wrap_angle(p.theta);
    s->setYaw(theta >= std::numbers::pi ? -std::numbers::pi : theta);
    return ob::ScopedState<>(s);
  }
  static ob::ProblemDefinitionPtr problem(const Pose& start, const Pose& goal) {
    auto pdef = std::make_shared<ob::ProblemDefinition>(si_);
    pdef->setStartAndGoalStates(state(start), state(goal));
    return pdef;
  }
  static Pose pose_of(const ob::State* s) {
    const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
    return {se2->getX(), se2->getY(), mvnplan::geometry::wrap_angle(se2->getYaw())};
  }
  static void expect_same(const Pose& a, const Pose& b) {
    EXPECT_DOUBLE_EQ(a.x, b.x);
    EXPECT_DOUBLE_EQ(a.y, b.y);
    EXPECT_NEAR(std::abs(mvnplan::geometry::wrap_angle(a.theta - b.theta)), 0.0, 1e-12);
  }

  static std::unique_ptr<mvnplan::geometry::Map> map_;
  static std::unique_ptr<mvnplan::geometry::Robot> robot_;
  static std::unique_ptr<mvnplan::baselines::BaselineWorld> world_;
  static ob::SpaceInformationPtr si_;
  static std::shared_ptr<MvnPlanner> mvn_;
};
std::unique_ptr<mvnplan::geometry::Map> OmplAdapter::map_;
std::unique_ptr<mvnplan::geometry::Robot> OmplAdapter::robot_;
std::unique_ptr<mvnplan::baselines::BaselineWorld> OmplAdapter::world_;
ob::SpaceInformationPtr OmplAdapter::si_;
std::shared_ptr<MvnPlanner> OmplAdapter::mvn_;

TEST_F(OmplAdapter, SolvesTheApartmentWithTheMvnPath) {
  og::SimpleSetup ss(si_);
  ss.setStartAndGoalStates(state(kStart), state(kGoal));
  ss.setPlanner(mvn_);
  const ob::PlannerStatus status = ss.solve(60.0);
  ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION) << mvn_->lastSolve().message;
  ASSERT_TRUE(ss.haveExactSolutionPath());
  EXPECT_EQ(mvn_->lastSolve().status, "solved");
  og::PathGeometric path = ss.getSolutionPath();
  const std::vector<ob::State*>& states = path.getStates();

  // The same query straight on the planners library: the same poses, state by state.
  const mvnplan::cspace::BuiltModel built = mvnplan::cspace::build_model(*map_, *robot_, {});
  const mvnplan::planners::ModelCache cache(built.model, built.frame);
  const mvnplan::planners::PlanResult direct =
      mvnplan::planners::plan_mvn(cache, {kStart.x, kStart.y, kStart.theta}, {kGoal.x, kGoal.y, kGoal.theta});
  ASSERT_TRUE(direct.solved()) << direct.message;
  ASSERT_EQ(states.size(), direct.poses.size());
  ASSERT_EQ(mvn_->lastSolve().poses.size(), direct.poses.size());
  for (std::size_t i = 0; i < direct.poses.size(); ++i) {
    SCOPED_TRACE(i);
    const Pose expected{direct.poses[i].x, direct.poses[i].y, direct.poses[i].theta};
    expect_same(pose_of(states[i]), expected);
    expect_same(mvn_->lastSolve().poses[i], expected);
  }
  expect_same(pose_of(states.front()), kStart);
  expect_same(pose_of(states.back()), kGoal);

  // Each step is a rotation in place or a straight forward drive, and the turn-in-place motion
  // between the two states (OMPL's motion validator, and the model's own check) is free.
  ASSERT_GE(path.getStateCount(), 2U);
  for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i) {
    SCOPED_TRACE(i);
    const Pose a = pose_of(states[i]), b = pose_of(states[i + 1]);
    const mvnplan::baselines::tip::Motion m = mvnplan::baselines::tip::decompose(a, b);
    if (!m.rotation_only) {
      EXPECT_NEAR(m.first_turn, 0.0, 1e-6);
      EXPECT_NEAR(m.second_turn, 0.0, 1e-6);
    }
    EXPECT_TRUE(si_->checkMotion(states[i], states[i + 1]));
    EXPECT_TRUE(mvnplan::baselines::tip::motion_free(world_->checker(), a, b));
  }
  EXPECT_TRUE(path.check());

  ob::PlannerData data(si_);
  mvn_->getPlannerData(data);
  EXPECT_EQ(data.numVertices(), path.getStateCount());
  EXPECT_EQ(data.numEdges(), path.getStateCount() - 1);
  EXPECT_EQ(data.numStartVertices(), 1U);
  EXPECT_EQ(data.numGoalVertices(), 1U);
}

TEST_F(OmplAdapter, ParametersAreOmplParameters) {
  mvnplan::planners::Registry registry;
  mvnplan::planners::add_catalog_planners(registry);
  const std::unique_ptr<mvnplan::planners::Planner> reference = registry.make("mvn");
  const auto& declared = reference->params().params();
  auto planner = std::make_shared<MvnPlanner>(si_, *map_, *robot_, "mvn");
  ob::ParamSet& params = planner->params();
  ASSERT_EQ(params.size(), declared.size());
  for (const auto& p : declared) {
    SCOPED_TRACE(p.name);
    ASSERT_TRUE(params.hasParam(p.name));
    EXPECT_EQ(params[p.name].getRangeSuggestion(), p.range());
    std::string value;
    ASSERT_TRUE(params.getParam(p.name, value));
    EXPECT_DOUBLE_EQ(std::stod(value), std::stod(p.default_value));
  }
  std::string value;
  ASSERT_TRUE(params.getParam("turn_cost", value));
  EXPECT_DOUBLE_EQ(std::stod(value), mvnplan::planners::MvnOptions{}.turn_cost);
  EXPECT_TRUE(params.setParam("turn_cost", "8"));
  ASSERT_TRUE(params.getParam("turn_cost", value));
  EXPECT_DOUBLE_EQ(std::stod(value), 8.0);
  EXPECT_TRUE(params.setParam("smooth", "0"));
  ASSERT_TRUE(params.getParam("smooth", value));
  EXPECT_DOUBLE_EQ(std::stod(value), 0.0);
  EXPECT_FALSE(params.setParam("no_such_parameter", "1"));
  EXPECT_FALSE(params.setParam("heuristic_weight", "0.5"));  // range 1:100: refused, unchanged
  EXPECT_THROW((void)params.setParam("turn_cost", "many"), std::runtime_error);  // OMPL's own conversion
  ASSERT_TRUE(params.getParam("heuristic_weight", value));
  EXPECT_DOUBLE_EQ(std::stod(value), mvnplan::planners::MvnOptions{}.limits.heuristic_weight);

  // Every MVN planner of the registry, by its name, with its own parameters.
  for (const auto& entry : registry.entries()) {
    SCOPED_TRACE(entry.name);
    MvnPlanner p(si_, *map_, *robot_, entry.name);
    EXPECT_EQ(p.getName(), entry.name);
    EXPECT_EQ(p.params().size(), entry.make()->params().params().size());
  }
  EXPECT_THROW(MvnPlanner(si_, *map_, *robot_, "no-such-planner"), ompl::Exception);
}

TEST_F(OmplAdapter, BenchmarkRecordsRunsAndParameters) {
  og::SimpleSetup ss(si_);
  ss.setStartAndGoalStates(state(kStart), state(kGoal));
  ompl::tools::Benchmark benchmark(ss, "apartment");
  auto turns = std::make_shared<MvnPlanner>(si_, *map_, *robot_, "turn-points+mvn");
  ASSERT_TRUE(turns->params().setParam("turn_cost", "12"));
  benchmark.addPlanner(mvn_);
  benchmark.addPlanner(turns);
  ompl::tools::Benchmark::Request request(30.0, 4096.0, 2);
  request.displayProgress = false;
  request.saveConsoleOutput = false;
  benchmark.benchmark(request);

  const auto& exp = benchmark.getRecordedExperimentData();
  ASSERT_EQ(exp.planners.size(), 2U);
  EXPECT_EQ(exp.planners[0].name, "geometric_mvn");
  EXPECT_EQ(exp.planners[1].name, "geometric_turn-points+mvn");
  EXPECT_DOUBLE_EQ(std::stod(exp.planners[1].common.at("turn_cost")), 12.0);
  EXPECT_TRUE(exp.planners[0].common.count("rotation_weight"));
  const std::string exact = std::to_string(static_cast<int>(ob::PlannerStatus::EXACT_SOLUTION));
  for (const auto& planner : exp.planners) {
    ASSERT_EQ(planner.runs.size(), 2U);
    for (const auto& run : planner.runs) {
      EXPECT_EQ(run.at("status ENUM"), exact) << planner.name;
      EXPECT_EQ(run.at("solved BOOLEAN"), "1") << planner.name;
      EXPECT_EQ(run.at("correct solution BOOLEAN"), "1") << planner.name;
      EXPECT_TRUE(run.count("mvn query time REAL")) << planner.name;
    }
  }
  const std::filesystem::path log =
      std::filesystem::path(MVNPLAN_BINARY_DIR) / "tests" / "ompl_adapter" / "benchmark_test.log";
  ASSERT_TRUE(benchmark.saveResultsToFile(log.c_str()));
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("geometric_mvn"), std::string::npos);
  EXPECT_NE(text.find("turn_cost"), std::string::npos);
}

TEST_F(OmplAdapter, TerminationConditionStopsThePlanner) {
  mvn_->setProblemDefinition(problem(kStart, kGoal));
  // Already over: nothing runs.
  EXPECT_EQ(mvn_->solve(ob::plannerAlwaysTerminatingCondition()), ob::PlannerStatus::TIMEOUT);
  EXPECT_FALSE(mvn_->getProblemDefinition()->hasSolution());
  // Over once the query has begun: the watcher cancels the search, which reports a timeout.
  int calls = 0;
  const ob::PlannerTerminationCondition begun([&calls] { return ++calls > 1; });
  EXPECT_EQ(mvn_->solve(begun), ob::PlannerStatus::TIMEOUT);
  EXPECT_EQ(mvn_->lastSolve().status, "timeout");
  EXPECT_FALSE(mvn_->getProblemDefinition()->hasSolution());
  // A time limit shorter than the query: solve returns soon after it.
  auto slow = std::make_shared<MvnPlanner>(si_, *map_, *robot_, "mvn-holonomic");
  slow->setup();
  slow->setProblemDefinition(problem(kStart, kGoal));
  const auto t0 = std::chrono::steady_clock::now();
  const ob::PlannerStatus status = slow->solve(ob::timedPlannerTerminationCondition(0.001));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(status == ob::PlannerStatus::TIMEOUT || status == ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_LT(seconds, 1.0);
  // And a generous one lets it finish.
  mvn_->clear();
  EXPECT_EQ(mvn_->solve(ob::timedPlannerTerminationCondition(60.0)), ob::PlannerStatus::EXACT_SOLUTION);
}

TEST_F(OmplAdapter, StatusesAreOmplStatuses) {
  // The start inside the wall of the map's border.
  mvn_->setProblemDefinition(problem({0.02, 0.02, 0.0}, kGoal));
  EXPECT_EQ(mvn_->solve(ob::timedPlannerTerminationCondition(60.0)), ob::PlannerStatus::INVALID_START);
  EXPECT_EQ(mvn_->lastSolve().status, "invalid_start");
  mvn_->setProblemDefinition(problem(kStart, {0.02, 0.02, 0.0}));
  EXPECT_EQ(mvn_->solve(ob::timedPlannerTerminationCondition(60.0)), ob::PlannerStatus::INVALID_GOAL);
  // A search cut by its expansion limit: no path, proving nothing.
  auto cut = std::make_shared<MvnPlanner>(si_, *map_, *robot_, "mvn");
  ASSERT_TRUE(cut->params().setParam("max_expansions", "1"));
  cut->setup();
  cut->setProblemDefinition(problem(kStart, kGoal));
  EXPECT_EQ(cut->solve(ob::timedPlannerTerminationCondition(60.0)), ob::PlannerStatus::ABORT);
  EXPECT_EQ(cut->lastSolve().status, "incomplete");
  EXPECT_NE(cut->lastSolve().limit.find("max_expansions"), std::string::npos) << cut->lastSolve().limit;
  EXPECT_FALSE(cut->getProblemDefinition()->hasSolution());
  // A start that is no pose: the planner throws, the adapter reports an abort.
  mvn_->setProblemDefinition(problem({std::nan(""), 3.5, 0.0}, kGoal));
  EXPECT_EQ(mvn_->solve(ob::timedPlannerTerminationCondition(60.0)), ob::PlannerStatus::ABORT);
  EXPECT_EQ(mvn_->lastSolve().status, "error");
  EXPECT_FALSE(mvn_->lastSolve().message.empty());
  // A goal that is not one state.
  auto pdef = std::make_shared<ob::ProblemDefinition>(si_);
  pdef->addStartState(state(kStart));
  auto goals = std::make_shared<ob::GoalStates>(si_);
  goals->addState(state(kGoal));
  pdef->setGoal(goals);
  mvn_->setProblemDefinition(pdef);
  EXPECT_EQ(mvn_->solve(ob::timedPlannerTerminationCondition(60.0)), ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE);
  // No state space but SE(2).
  auto r2 = std::make_shared<ob::SpaceInformation>(std::make_shared<ob::RealVectorStateSpace>(2));
  EXPECT_THROW(MvnPlanner(r2, *map_, *robot_, "mvn"), ompl::Exception);
}

}  // namespace
