// `mvnplan plan`: a path from start to goal (CONTRACT.md), its statistics, and its picture.
#include <chrono>
#include <cmath>
#include <iostream>
#include <set>

#include "commands.hpp"
#include "mvnplan/planners/planners.hpp"
#include "mvnplan/planners/refine.hpp"
#include "output.hpp"
#include "path_io.hpp"
#include "plan_robust.hpp"
#include "report.hpp"

namespace mvnplan::app {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<geometry::Vec2> footprint_at(const geometry::Robot& robot, const geometry::Pose& p) {
  std::vector<geometry::Vec2> out;
  const double c = std::cos(p.theta), s = std::sin(p.theta);
  for (const auto& v : robot.footprint()) out.push_back({p.x + c * v.x - s * v.y, p.y + s * v.x + c * v.y});
  return out;
}

}  // namespace

void draw_plan(Svg& svg, const geometry::Map& map, const geometry::Robot& robot, const cspace::BuiltModel& built,
               const std::vector<geometry::Pose>& poses, const geometry::Pose& start, const geometry::Pose& goal) {
  // The free cells of the orientation slices the path's headings lie in (their projection).
  std::set<int> sectors;
  for (const auto& p : poses) sectors.insert(built.frame.sector_of(p.theta));
  svg.begin_group("config-slices");
  const int n = built.grid.log2_side;
  for (int s : sectors) {
    const mvn::Code slice = mvn::Code::dyadic(built.model.space, {0, 0, static_cast<uint32_t>(s)},
                                              std::array<int, 3>{n, n, 0});
    built.model.tree.for_each_intersecting(slice, [&](const mvn::Code& c, mvn::MvnTree::Value) {
      draw_code_xy(svg, built.frame, c, "fill:#7ad;fill-opacity:0.12;stroke:none");
    });
  }
  svg.end_group();
  draw_map(svg, map);
  svg.begin_group("path");
  svg.polygon(footprint_at(robot, start), "fill:#2a2;fill-opacity:0.25;stroke:#2a2;stroke-width:1.5");
  svg.polygon(footprint_at(robot, goal), "fill:#c22;fill-opacity:0.25;stroke:#c22;stroke-width:1.5");
  std::vector<geometry::Vec2> line;
  for (const auto& p : poses) line.push_back({p.x, p.y});
  svg.polyline(line, "stroke:#d60;stroke-width:3");
  for (const auto& p : poses) svg.heading(p, 0.3, "stroke:#930;stroke-width:2");
  svg.end_group();
}

int run_plan(const PlanOptions& o) {
  const geometry::Map map = load_map(o.common);
  const geometry::Robot robot = geometry::Robot::load(o.common.robot);
  const geometry::Pose start = parse_pose(o.start, "--start"), goal = parse_pose(o.goal, "--goal");
  if (o.planner == "mvn-robust") return run_plan_robust(o, map, robot, start, goal);
  const auto kind = planners::planner_from_name(o.planner);
  if (!kind) {
    throw geometry::InputError("command line", "--planner",
                               "unknown planner '" + o.planner + "' (known: mvn, mvn-holonomic, mvn-robust)");
  }
  const auto t0 = std::chrono::steady_clock::now();
  const cspace::BuiltModel built = cspace::build_model(map, robot, model_options(o.common));
  const double model_ms = ms_since(t0);
  const planners::Pose s{start.x, start.y, start.theta}, g{goal.x, goal.y, goal.theta};
  planners::PlanResult result;
  planners::RefinedPlan refined;
  if (*kind == planners::PlannerKind::Mvn) {
    planners::MvnOptions options;
    for (const auto& [name, value] : o.params) {
      if (!planners::set_parameter(options, name, value)) {
        throw geometry::InputError("command line", "--param", "unknown parameter '" + name + "' of mvn");
      }
    }
    const planners::ModelCache cache(built.model, built.frame);
    refined = planners::plan_refined(map, robot, built, model_options(o.common), cache, s, g, options,
                                     {.levels = o.refine_levels});
    result = refined.result;
  } else {
    planners::HolonomicOptions options;
    for (const auto& [name, value] : o.params) {
      if (!planners::set_parameter(options, name, value)) {
        throw geometry::InputError("command line", "--param", "unknown parameter '" + name + "' of mvn-holonomic");
      }
    }
    result = planners::plan_holonomic(built.model, built.frame, s, g, options);
  }
  const auto describe = [&](const char* flag, const geometry::Pose& p) {
    return geometry::InputError("command line", flag,
                                "(" + std::to_string(p.x) + ", " + std::to_string(p.y) + ", " + std::to_string(p.theta) +
                                    ") is not inside the free configuration model (the robot there would touch an "
                                    "obstacle or leave the map, at this resolution and sector count)");
  };
  if (result.status == planners::PlanStatus::StartInvalid) throw describe("--start", start);
  if (result.status == planners::PlanStatus::GoalInvalid) throw describe("--goal", goal);
  std::vector<planners::Pose> poses = result.poses;
  double shortcut_ms = 0;
  if (result.solved() && o.shortcut) {
    const auto t1 = std::chrono::steady_clock::now();
    poses = planners::shortcut_path(built.model, built.frame, poses);
    shortcut_ms = ms_since(t1);
    planners::measure_path(poses, result.stats);
  }
  PathDoc doc;
  doc.status = result.solved() ? "solved" : "no_path";
  for (const auto& p : poses) doc.poses.push_back({p.x, p.y, p.theta});
  auto& st = doc.stats;
  st["planner"] = result.stats.planner;
  st["time_ms"] = result.stats.time_ms;
  st["model_ms"] = model_ms;
  nlohmann::ordered_json stages;
  for (const auto& stage : result.stats.stages) stages[stage.stage] = stage.ms;
  if (o.shortcut) stages["shortcut"] = shortcut_ms;
  st["stages_ms"] = stages;
  st["expanded"] = result.stats.expanded;
  st["generated"] = result.stats.generated;
  st["codes"] = built.model.codes.size();
  st["codes_visited"] = result.stats.codes_visited;
  st["image_codes"] = result.stats.image_codes;
  st["rotations"] = result.stats.rotations;
  st["rotation_rad"] = result.stats.rotation_rad;
  st["length_m"] = result.stats.length_m;
  st["drives"] = result.stats.drives;
  st["grid"] = {{"side", built.grid.side()}, {"resolution", built.grid.resolution}};
  st["sectors"] = built.frame.sectors;
  st["shortcut"] = o.shortcut;
  if (!result.stats.method.empty()) st["method"] = result.stats.method;
  if (!refined.windows.empty() || refined.windows_tried > 0) {
    nlohmann::ordered_json windows = nlohmann::ordered_json::array();
    for (const auto& w : refined.windows) {
      windows.push_back({{"bounds", {w.bounds.xmin, w.bounds.ymin, w.bounds.xmax, w.bounds.ymax}},
                         {"resolution", w.resolution},
                         {"sectors", w.sectors},
                         {"codes", w.codes},
                         {"build_ms", w.build_ms},
                         {"entry", {w.entry.x, w.entry.y, w.entry.theta}},
                         {"exit", {w.exit.x, w.exit.y, w.exit.theta}}});
    }
    st["refinement"] = {{"windows", windows}, {"windows_built", refined.windows_tried}, {"links", refined.links}};
    if (!refined.message.empty()) st["refinement"]["message"] = refined.message;
  }
  if (!result.message.empty()) st["message"] = result.message;
  write_file_atomically(o.out, path_json(doc));
  if (!o.svg.empty()) {
    Svg svg(map.bounds());
    std::vector<geometry::Pose> drawn;
    for (const auto& p : poses) drawn.push_back({p.x, p.y, p.theta});
    draw_plan(svg, map, robot, built, drawn, start, goal);
    svg.begin_group("refinement-windows");
    for (const auto& w : refined.windows) {
      const auto& b = w.bounds;
      svg.polygon({{b.xmin, b.ymin}, {b.xmax, b.ymin}, {b.xmax, b.ymax}, {b.xmin, b.ymax}},
                  "fill:none;stroke:#80c;stroke-width:2;stroke-dasharray:6,4");
    }
    svg.end_group();
    svg.caption(map.name() + ", " + robot.name() + ", planner " + o.planner + ": " + doc.status + ", " +
                std::to_string(result.stats.rotations) + " rotations, " + std::to_string(result.stats.length_m).substr(0, 5) +
                " m" +
                (reproducible_output() ? std::string()
                                       : ", " + std::to_string(result.stats.time_ms).substr(0, 6) + " ms (model " +
                                             std::to_string(model_ms).substr(0, 6) + " ms)"));
    write_file_atomically(o.svg, svg.str());
  }
  std::cout << "mvnplan plan: " << doc.status << " with " << o.planner << ", " << poses.size() << " poses, "
            << result.stats.rotations << " rotations, " << result.stats.length_m << " m, query " << result.stats.time_ms
            << " ms, model " << model_ms << " ms -> " << o.out << "\n";
  return result.solved() ? 0 : 3;
}

}  // namespace mvnplan::app
