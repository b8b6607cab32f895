// ompl_benchmark MAP ROBOT LOG [--pairs N] [--runs N] [--time S]
//
// The MVN planner "mvn" (ompl_adapter::MvnPlanner) and OMPL's RRTConnect and RRT* under
// ompl::tools::Benchmark, in SE(2) with the turn-in-place motion model
// (baselines::tip::space_information), on N start/goal pairs (default 3) sampled on the map:
// valid states with 15 cm of clearance to spare, at least 3 m apart. Every planner solves each
// pair `runs` times (default 1) within `time` seconds (default 1); the pre-run event sets the
// pair of each run, the post-run event records it as "query INTEGER". OMPL writes its log to LOG
// (Benchmark::saveResultsToFile; ompl_benchmark_statistics.py reads it). Prints one line per
// planner. Exit status: 0 when the log was written and every "mvn" run found a correct path.
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cmath>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "mvnplan/baselines/baselines.hpp"
#include "mvnplan/baselines/turn_in_place.hpp"
#include "mvnplan/geometry/map.hpp"
#include "mvnplan/geometry/robot.hpp"
#include "mvnplan/ompl_adapter/mvn_planner.hpp"

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using mvnplan::geometry::Pose;

Pose pose_of(const ob::State* s) {
  const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
  return {se2->getX(), se2->getY(), se2->getYaw()};
}

// Valid start/goal pairs, far enough apart, with room to spare around the footprint.
std::vector<std::pair<ob::ScopedState<>, ob::ScopedState<>>> sample_pairs(const ob::SpaceInformationPtr& si,
                                                                          const mvnplan::baselines::BaselineWorld& world,
                                                                          int count) {
  constexpr double kSpare = 0.15;     // m of clearance beyond the footprint's covering circles
  constexpr double kMinApart = 3.0;   // m between start and goal
  const ob::StateSamplerPtr sampler = si->allocStateSampler();
  const auto sample = [&](ob::ScopedState<>& s) {
    for (int tries = 0; tries < 100000; ++tries) {
      sampler->sampleUniform(s.get());
      if (si->isValid(s.get()) && world.checker().slack(pose_of(s.get())) > kSpare) return true;
    }
    return false;
  };
  std::vector<std::pair<ob::ScopedState<>, ob::ScopedState<>>> pairs;
  for (int attempt = 0; attempt < 1000 && static_cast<int>(pairs.size()) < count; ++attempt) {
    ob::ScopedState<> start(si->getStateSpace()), goal(si->getStateSpace());
    if (!sample(start) || !sample(goal)) break;
    const Pose a = pose_of(start.get()), b = pose_of(goal.get());
    if (std::hypot(b.x - a.x, b.y - a.y) >= kMinApart) pairs.emplace_back(start, goal);
  }
  return pairs;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: ompl_benchmark MAP ROBOT LOG [--pairs N] [--runs N] [--time S]\n";
    return 2;
  }
  int pair_count = 3, runs = 1;
  double seconds = 1.0;
  for (int i = 4; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--pairs") {
      pair_count = std::atoi(argv[i + 1]);
    } else if (flag == "--runs") {
      runs = std::atoi(argv[i + 1]);
    } else if (flag == "--time") {
      seconds = std::atof(argv[i + 1]);
    } else {
      std::cerr << "ompl_benchmark: unknown option " << flag << "\n";
      return 2;
    }
  }
  if (pair_count < 1 || runs < 1 || !(seconds > 0)) {
    std::cerr << "ompl_benchmark: --pairs and --runs must be at least 1, --time positive\n";
    return 2;
  }
  try {
    ompl::RNG::setSeed(1);  // before any OMPL object: the same pairs and OMPL runs every time
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const auto map = mvnplan::geometry::Map::load(argv[1]);
    const auto robot = mvnplan::geometry::Robot::load(argv[2]);
    const mvnplan::baselines::BaselineWorld world(map, robot);
    const ob::SpaceInformationPtr si = mvnplan::baselines::tip::space_information(world);

    const auto pairs = sample_pairs(si, world, pair_count);
    if (pairs.empty()) {
      std::cerr << "ompl_benchmark: no valid start/goal pair found on " << argv[1] << "\n";
      return 1;
    }
    og::SimpleSetup ss(si);
    ss.setStartAndGoalStates(pairs[0].first, pairs[0].second);
    ss.setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));

    ompl::tools::Benchmark benchmark(ss, "mvnplan " + map.name());
    benchmark.addPlanner(std::make_shared<mvnplan::ompl_adapter::MvnPlanner>(si, map, robot, "mvn"));
    benchmark.addPlanner(std::make_shared<og::RRTConnect>(si));
    benchmark.addPlanner(std::make_shared<og::RRTstar>(si));
    // Run r of every planner solves pair r mod N.
    std::size_t run = 0;
    benchmark.setPlannerSwitchEvent([&run](const ob::PlannerPtr&) { run = 0; });
    benchmark.setPreRunEvent([&](const ob::PlannerPtr&) {
      const auto& [start, goal] = pairs[run % pairs.size()];
      ss.getProblemDefinition()->clearStartStates();
      ss.getProblemDefinition()->addStartState(start);
      ss.setGoalState(goal);
    });
    benchmark.setPostRunEvent([&](const ob::PlannerPtr&, ompl::tools::Benchmark::RunProperties& properties) {
      properties["query INTEGER"] = std::to_string(run % pairs.size());
      ++run;
    });
    ompl::tools::Benchmark::Request request(seconds, 4096.0, static_cast<unsigned int>(runs * pairs.size()));
    request.displayProgress = false;
    request.saveConsoleOutput = false;
    benchmark.benchmark(request);
    if (!benchmark.saveResultsToFile(argv[3])) {
      std::cerr << "ompl_benchmark: cannot write " << argv[3] << "\n";
      return 1;
    }

    bool mvn_ok = true;
    for (const auto& planner : benchmark.getRecordedExperimentData().planners) {
      std::map<std::string, int> statuses;
      int solved = 0;
      double time = 0;
      for (const auto& r : planner.runs) {
        const auto status = static_cast<ob::PlannerStatus::StatusType>(std::stoi(r.at("status ENUM")));
        ++statuses[ob::PlannerStatus(status).asString()];
        const bool correct = r.count("correct solution BOOLEAN") && r.at("correct solution BOOLEAN") == "1";
        if (r.at("solved BOOLEAN") == "1" && correct) ++solved;
        time += std::stod(r.at("time REAL"));
      }
      if (planner.name == "geometric_mvn") mvn_ok = solved == static_cast<int>(planner.runs.size());
      std::cout << "ompl_benchmark: " << planner.name << ": " << planner.runs.size() << " runs, " << solved
                << " solved exactly";
      for (const auto& [status, n] : statuses) std::cout << ", " << n << " " << status;
      std::cout << ", mean time " << (planner.runs.empty() ? 0.0 : time / static_cast<double>(planner.runs.size()))
                << " s\n";
    }
    std::cout << "ompl_benchmark: " << pairs.size() << " start/goal pairs, log " << argv[3] << "\n";
    return mvn_ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "ompl_benchmark: " << e.what() << "\n";
    return 2;
  }
}
