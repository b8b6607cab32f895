// `mvnplan plan --planner mvn-robust` (paper section 8.3): the robust path with its
// `uncertainty` and `relocalize` fields (CONTRACT.md), statistics and picture. The planning
// itself is plan_query (core.hpp, plan_core.cpp).
#include "plan_robust.hpp"

#include <cstdio>
#include <iostream>

#include "output.hpp"
#include "path_io.hpp"

namespace mvnplan::app {
namespace {

std::string short_number(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

void draw_robust(Svg& svg, const cspace::GridFrame& frame, const cspace::Model& model, const robust::RobustResult& r) {
  const auto tracks = robust::result_tracks(model, frame, r);
  svg.begin_group("robust-tracks");
  for (const auto& t : tracks) {
    const bool free = t.result == robust::TrackCase::Free;
    svg.polygon(t.track.hull, free ? "fill:#3a3;fill-opacity:0.10;stroke:#3a3;stroke-width:0.6"
                                   : "fill:#e33;fill-opacity:0.18;stroke:#c00;stroke-width:0.8");
  }
  svg.end_group();
  svg.begin_group("robust-ellipses");
  for (const auto& t : tracks) svg.polygon(t.to.outer_polygon(32), "fill:none;stroke:#237;stroke-width:0.8");
  svg.end_group();
  svg.begin_group("risk-nodes");
  for (const auto& n : r.risk_nodes) {
    if (n.code < model.codes.size()) draw_code_xy(svg, frame, model.codes[n.code], "fill:#f80;fill-opacity:0.35;stroke:#c60;stroke-width:1.5");
  }
  svg.end_group();
  svg.begin_group("intermediate-points");
  for (const auto& p : r.intermediate_points) svg.circle(p, 6, "fill:#a0f;stroke:#505;stroke-width:1.5");
  svg.end_group();
  svg.begin_group("relocalisations");
  for (int i : r.relocalize) {
    const auto& p = r.poses[static_cast<std::size_t>(i)];
    svg.circle({p.x, p.y}, 4, "fill:none;stroke:#08c;stroke-width:2");
  }
  svg.end_group();
}

int finish_plan_robust(const PlanOptions& o, const geometry::Map& map, const geometry::Robot& robot,
                       const geometry::Pose& start, const geometry::Pose& goal, const PlanRun& run) {
  const robust::RobustResult& r = *run.robust;
  const cspace::BuiltModel& built = *run.built;
  const PathDoc& doc = run.doc;
  const bool solved = run.solved;
  write_file_atomically(o.out, path_json(doc));
  if (!o.svg.empty()) {
    Svg svg(map.bounds());
    draw_plan(svg, map, robot, built, run.poses, start, goal);
    draw_robust(svg, built.frame, built.model, r);
    svg.caption(map.name() + ", " + robot.name() + ", mvn-robust: " + doc.status + ", claimed p = " +
                short_number(r.claimed_probability, 3) + " (requested " + short_number(o.probability, 3) +
                "), certificate " + std::to_string(r.stats.certificate.successes) + "/" +
                std::to_string(r.stats.certificate.runs));
    svg.caption("cases 1/2/3: " + std::to_string(r.stats.cases[1]) + "/" + std::to_string(r.stats.cases[2]) + "/" +
                std::to_string(r.stats.cases[3]) + ", intermediate points " +
                std::to_string(r.stats.intermediate_points) + ", risk nodes " + std::to_string(r.risk_nodes.size()) +
                ", relocalisations " + std::to_string(r.relocalize.size()) + ", k " + short_number(r.stats.k_used, 2) +
                (reproducible_output() ? std::string() : ", " + short_number(r.stats.time_ms, 1) + " ms"));
    if (!solved) caption_wrapped(svg, "why: " + run.reason);
    legend_plan(svg);
    svg.legend("fill:#3a3;fill-opacity:0.10;stroke:#3a3;stroke-width:0.6", "track of an uncertainty ellipse, free");
    svg.legend("fill:#e33;fill-opacity:0.18;stroke:#c00;stroke-width:0.8", "track that meets an obstacle");
    svg.legend("fill:none;stroke:#237;stroke-width:0.8", "uncertainty ellipse (k sigma) at a pose");
    svg.legend("fill:#f80;fill-opacity:0.35;stroke:#c60;stroke-width:1.5", "risk node (Case 2, section 8.3)");
    svg.legend("fill:#a0f;stroke:#505;stroke-width:1.5", "intermediate point (Cases 1-3)");
    svg.legend("fill:none;stroke:#08c;stroke-width:2", "relocalisation");
    write_file_atomically(o.svg, svg.str());
  }
  std::cout << "mvnplan plan: " << doc.status << " with mvn-robust, " << r.poses.size() << " poses, "
            << r.relocalize.size() << " relocalisations, claimed p " << r.claimed_probability << " (certificate "
            << r.stats.certificate.successes << "/" << r.stats.certificate.runs << "), query "
            << fixed_decimals(r.stats.time_ms, 1) << " ms, model " << fixed_decimals(run.model_ms, 1) << " ms -> " << o.out
            << "\n";
  if (!solved) std::cout << "mvnplan plan: why: " << run.reason << "\n";
  if (r.solved() && !r.certified && solved) {
    std::cerr << "mvnplan plan: the requested probability " << o.probability
              << " was not certified; the path claims the certified lower bound " << r.claimed_probability << "\n";
  }
  return solved ? 0 : 3;
}

}  // namespace mvnplan::app
