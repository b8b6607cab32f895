// `mvnplan plan`: a path from start to goal (CONTRACT.md), its statistics, and its picture.
// The planning itself is plan_query (core.hpp, plan_core.cpp).
#include <cmath>
#include <iostream>
#include <set>

#include "commands.hpp"
#include "output.hpp"
#include "path_io.hpp"
#include "plan_robust.hpp"
#include "report.hpp"

namespace mvnplan::app {
namespace {

std::vector<geometry::Vec2> footprint_at(const geometry::Robot& robot, const geometry::Pose& p) {
  std::vector<geometry::Vec2> out;
  const double c = std::cos(p.theta), s = std::sin(p.theta);
  for (const auto& v : robot.footprint()) out.push_back({p.x + c * v.x - s * v.y, p.y + s * v.x + c * v.y});
  return out;
}

}  // namespace

void caption_wrapped(Svg& svg, const std::string& text, std::size_t width) {
  std::string line;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find(' ', start);
    if (end == std::string::npos) end = text.size();
    const std::string word = text.substr(start, end - start);
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      svg.caption(line);
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
    start = end + 1;
  }
  if (!line.empty()) svg.caption(line);
}

void legend_plan(Svg& svg) {
  svg.legend("fill:#7ad;fill-opacity:0.35;stroke:none",
             "free configurations (CONFIG codes) of the orientation sectors the path's headings lie in");
  svg.legend("fill:#555;fill-opacity:0.85;stroke:none", "obstacles (the map's border: black line)");
  svg.legend("stroke:#d60;stroke-width:3", "path (reference point P); short strokes: headings", true);
  svg.legend("fill:#2a2;fill-opacity:0.25;stroke:#2a2;stroke-width:1.5", "robot at the start");
  svg.legend("fill:#c22;fill-opacity:0.25;stroke:#c22;stroke-width:1.5", "robot at the goal");
}

void draw_plan(Svg& svg, const geometry::Map& map, const geometry::Robot& robot, const cspace::BuiltModel& built,
               const std::vector<geometry::Pose>& poses, const geometry::Pose& start, const geometry::Pose& goal) {
  // The free cells of the orientation slices the path's headings lie in (their projection).
  std::set<int> sectors;
  for (const auto& p : poses) sectors.insert(built.frame.sector_of(p.theta));
  if (poses.empty()) {  // no path: the start's and the goal's slices
    sectors.insert(built.frame.sector_of(start.theta));
    sectors.insert(built.frame.sector_of(goal.theta));
  }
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
  const PlanRun run = plan_query(o, map, robot, start, goal);
  if (run.robust) return finish_plan_robust(o, map, robot, start, goal, run);
  const cspace::BuiltModel& built = *run.built;
  const PathDoc& doc = run.doc;
  const planners::PlanStats& stats = run.stats;
  write_file_atomically(o.out, path_json(doc));
  if (!o.svg.empty()) {
    Svg svg(map.bounds());
    draw_plan(svg, map, robot, built, run.poses, start, goal);
    svg.begin_group("refinement-windows");
    for (const auto& w : run.windows) {
      const auto& b = w.bounds;
      svg.polygon({{b.xmin, b.ymin}, {b.xmax, b.ymin}, {b.xmax, b.ymax}, {b.xmin, b.ymax}},
                  "fill:none;stroke:#80c;stroke-width:2;stroke-dasharray:6,4");
    }
    svg.end_group();
    // Where the search was blocked: the tight spots no refinement window crossed.
    svg.begin_group("blocked-spots");
    for (const auto& p : run.spots) {
      svg.circle(p, 9, "fill:none;stroke:#e00;stroke-width:3");
      svg.line({p.x - 0.25, p.y - 0.25}, {p.x + 0.25, p.y + 0.25}, "stroke:#e00;stroke-width:2");
      svg.line({p.x - 0.25, p.y + 0.25}, {p.x + 0.25, p.y - 0.25}, "stroke:#e00;stroke-width:2");
    }
    svg.end_group();
    svg.caption(map.name() + ", " + robot.name() + ", planner " + o.planner + ": " + doc.status + ", " +
                std::to_string(stats.rotations) + " rotations, " + fixed_decimals(stats.length_m, 2) + " m" +
                (reproducible_output() ? std::string()
                                       : ", " + fixed_decimals(stats.time_ms, 1) + " ms (model " +
                                             fixed_decimals(run.model_ms, 1) + " ms)"));
    if (!run.solved) caption_wrapped(svg, "why: " + run.reason);
    legend_plan(svg);
    if (!run.windows.empty()) {
      svg.legend("fill:none;stroke:#80c;stroke-width:2;stroke-dasharray:6,4", "refinement windows (finer cells and sectors)");
    }
    if (!run.spots.empty()) svg.legend("fill:none;stroke:#e00;stroke-width:3", "tight spot no refinement window crossed");
    write_file_atomically(o.svg, svg.str());
  }
  std::cout << "mvnplan plan: " << doc.status << " with " << o.planner << ", " << run.poses.size() << " poses, "
            << stats.rotations << " rotations, " << fixed_decimals(stats.length_m, 2) << " m, query "
            << fixed_decimals(stats.time_ms, 1) << " ms, model " << fixed_decimals(run.model_ms, 1) << " ms -> " << o.out
            << "\n";
  if (!run.solved) {
    std::cout << "mvnplan plan: why: " << run.reason;
    if (!run.spots.empty()) {
      std::cout << " (blocked near (" << fixed_decimals(run.spots.front().x, 2) << ", "
                << fixed_decimals(run.spots.front().y, 2) << ")" << (run.spots.size() > 1 ? " and elsewhere" : "") << ")";
    }
    std::cout << "\n";
  }
  return run.solved ? 0 : 3;
}

}  // namespace mvnplan::app
