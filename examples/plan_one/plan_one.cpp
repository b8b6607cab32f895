// plan_one [MAP ROBOT] [--start x,y,theta] [--goal x,y,theta] [--out FILE]
//
// Loads a map and a robot (default: the installed embedded apartment and wheelchair), plans one
// query with the default planner of `mvnplan plan`, writes the path file ("mvnplan-path/1", what
// `mvnplan plan --out` writes; default path.json) and prints one line. Exit status: 0 solved,
// 3 no path, 2 bad input (as `mvnplan plan`).
#include <exception>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "mvnplan/app/core.hpp"
#include "mvnplan/app/path_io.hpp"
#include "mvnplan/geometry/map.hpp"
#include "mvnplan/geometry/robot.hpp"

int main(int argc, char** argv) {
  using namespace mvnplan;
  app::PlanOptions options;  // the defaults of `mvnplan plan`: its planner, 64 sectors
  options.common.map = PLAN_ONE_DATA_DIR "/apartment.json";
  options.common.robot = PLAN_ONE_DATA_DIR "/wheelchair.json";
  options.start = "1.5,3.5,0";  // the README's query: from the kitchen into the bedroom
  options.goal = "3.5,7,180deg";
  options.out = "path.json";
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "--start" || arg == "--goal" || arg == "--out") && i + 1 < argc) {
      (arg == "--start" ? options.start : arg == "--goal" ? options.goal : options.out) = argv[++i];
    } else if (!arg.empty() && arg[0] != '-') {
      files.push_back(arg);
    } else {
      std::cerr << "usage: plan_one [MAP ROBOT] [--start x,y,theta] [--goal x,y,theta] [--out FILE]\n";
      return 2;
    }
  }
  if (files.size() == 2) {
    options.common.map = files[0];
    options.common.robot = files[1];
  } else if (!files.empty()) {
    std::cerr << "plan_one: give both MAP and ROBOT, or neither\n";
    return 2;
  }
  try {
    const geometry::Map map = app::load_map(options.common);
    const geometry::Robot robot = geometry::Robot::load(options.common.robot);
    const geometry::Pose start = app::parse_pose(options.start, "--start");
    const geometry::Pose goal = app::parse_pose(options.goal, "--goal");
    const app::PlanRun run = app::plan_query(options, map, robot, start, goal);
    std::ofstream out(options.out);
    out << app::path_json(run.doc);
    if (!out.flush()) {
      std::cerr << "plan_one: cannot write " << options.out << "\n";
      return 2;
    }
    std::cout << "plan_one: " << run.doc.status << " with " << options.planner << ", " << run.doc.poses.size()
              << " poses, " << run.stats.rotations << " rotations, " << app::fixed_decimals(run.stats.length_m, 2)
              << " m, query " << app::fixed_decimals(run.stats.time_ms, 1) << " ms, model "
              << app::fixed_decimals(run.model_ms, 1) << " ms -> " << options.out << "\n";
    return run.solved ? 0 : 3;
  } catch (const std::exception& e) {
    std::cerr << "plan_one: " << e.what() << "\n";
    return 2;
  }
}
