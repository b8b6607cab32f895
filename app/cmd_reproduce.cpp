// `mvnplan reproduce`: the figures of the paper's sections 4 to 6 that can be rebuilt,
// beside the paper's numbers (docs/reproduction.md is this command's output).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <numbers>
#include <string>
#include <vector>

#include "mvnplan/core/stopwatch.hpp"
#include "mvnplan/planners/planners.hpp"

#include "commands.hpp"
#include "report.hpp"
#include "reproduce_robust.hpp"

namespace mvnplan::app {
namespace {


// Positive-area overlap of a convex polygon (CCW) with the open unit cell (a, a+1) x (b, b+1).
bool overlaps_cell(const std::vector<geometry::Vec2>& poly, int a, int b) {
  const geometry::Vec2 box[4] = {{double(a), double(b)}, {a + 1.0, double(b)}, {a + 1.0, b + 1.0}, {double(a), b + 1.0}};
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (auto v : poly) x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
  if (x1 <= a || x0 >= a + 1 || y1 <= b || y0 >= b + 1) return false;
  for (size_t i = 0; i < poly.size(); ++i) {
    bool outside = true;
    for (auto c : box) outside = outside && geometry::cross(poly[i], poly[(i + 1) % poly.size()], c) <= 0;
    if (outside) return false;
  }
  return true;
}

struct RobotModelFigure {
  size_t codes = 0, cells = 0, fused_from = 0;
  double ms = 0;
};

// Section 6.1: the robot's swept hull per sector rasterised on a grid of unit cells with P at
// the centre, the 3D bitmap coded and fused along theta.
RobotModelFigure robot_model_figure(const geometry::Robot& robot, int sectors, bool grown) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<cspace::SectorMask> masks;
  if (grown) {
    masks = geometry::robot_sector_masks(robot, sectors, 1.0);
  } else {
    for (int s = 0; s < sectors; ++s) {
      const auto hull = geometry::swept_hull(robot, s, sectors);
      cspace::SectorMask mask;
      const int r = static_cast<int>(std::ceil(robot.radius())) + 2;
      mask.b_min = 1 << 30;
      for (int b = -r; b <= r; ++b) {
        int lo = 1 << 30, hi = -(1 << 30);
        for (int a = -r; a <= r; ++a) {
          if (overlaps_cell(hull, a, b)) lo = std::min(lo, a), hi = std::max(hi, a);
        }
        if (lo > hi) continue;
        if (mask.b_min == (1 << 30)) mask.b_min = b;
        mask.rows.emplace_back(lo, hi);
      }
      masks.push_back(mask);
    }
  }
  const cspace::RobotModel model = cspace::robot_model(masks);
  RobotModelFigure f;
  f.codes = model.codes.size();
  for (const auto& c : model.codes) f.cells += c.cardinality();
  f.ms = ms_since(t0);
  return f;
}

std::string fmt(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// One function per section of docs/reproduction.md, in order (run_reproduce lists them).

// A figure the paper timed, and our time for it.
struct TimedFigure {
  std::string what;
  double paper_ms = 0;
  double ours_ms = 0;
};

void section_worked_example(std::ostream& md) {
  // Section 4.2: the worked example.
  md << "## Section 4.2: 1010XX\n\n";
  const mvn::Code example = mvn::Code::parse("1010XX");
  md << "`1010XX` holds the cells " << example.min(0) << " to " << example.max(0) << " (" << example.cardinality()
     << " cells; paper: {40, 41, 42, 43}).\n\n";

}

void section_fig3_tree(std::ostream& md) {
  // Fig. 3: the tree of three codes.
  md << "## Fig. 3: the multivalue tree of (10XXX, 01XXX), (101XX, 110XX), (10XXX, 001XX)\n\n";
  const mvn::Space five({5, 5});
  mvn::MvnTree tree(five);
  const char* fig3[] = {"(10XXX, 01XXX)", "(101XX, 110XX)", "(10XXX, 001XX)"};
  for (uint32_t i = 0; i < 3; ++i) tree.insert(mvn::Code::parse(fig3[i]), i);
  md << "| query | codes met (ours) | paper |\n| --- | --- | --- |\n";
  const auto met = [&](const char* q) {
    std::string s;
    for (const auto& e : tree.intersecting(mvn::Code::parse(q))) s += (s.empty() ? "" : ", ") + e.code.to_string();
    return s.empty() ? std::string("none") : s;
  };
  md << "| (10010, 0110X) | " << met("(10010, 0110X)") << " | (10XXX, 01XXX) |\n";
  md << "| (10XXX, 0XXXX) | " << met("(10XXX, 0XXXX)")
     << " | garbled in the extracted text (\"(01XXX, 01XXX), (01XXX, 001XX)\"): the two codes with x = 10XXX and y "
        "in 0XXXX |\n\n";
  md << "Tree nodes: " << tree.node_count()
     << " (root, the x digits 1, 0 shared by T1 and T3 plus 1 for T2, then the y tries).\n\n";

}

void section_robot_model(std::ostream& md, std::vector<TimedFigure>& times) {
  // Section 6.1: the robot model.
  md << "## Section 6.1: the robot model of a 32 x 16 cell robot at 64 sectors\n\n"
        "Paper: 2268 codes, 0.8 s on a PC-486. Ours: a 32 x 16 rectangle with P at the middle of its rear\n"
        "side (the rear-axle centre), its swept hull per sector rasterised with P at the centre of the robot\n"
        "grid, the 3D bitmap coded and fused along theta (the paper's alternative method).\n\n";
  const auto robot = geometry::Robot::from_footprint("paper32x16", {{0, -8}, {32, -8}, {32, 8}, {0, 8}});
  const auto centred = geometry::Robot::from_footprint("paper32x16c", {{-16, -8}, {16, -8}, {16, 8}, {-16, 8}});
  md << "| model | codes | cells | time (ms) |\n| --- | --- | --- | --- |\n";
  const auto plain = robot_model_figure(robot, 64, false);
  const auto grown = robot_model_figure(robot, 64, true);
  md << "| swept hull rasterised (the paper's model) | " << plain.codes << " | " << plain.cells << " | "
     << fmt(plain.ms, 1) << " |\n";
  md << "| mask used for planning (hull grown by one cell: P anywhere in its cell) | " << grown.codes << " | "
     << grown.cells << " | " << fmt(grown.ms, 1) << " |\n";
  const auto plain_c = robot_model_figure(centred, 64, false);
  md << "| swept hull rasterised, P at the robot's centre | " << plain_c.codes << " | " << plain_c.cells << " | "
     << fmt(plain_c.ms, 1) << " |\n";
  md << "| paper | 2268 | - | 800 (PC-486) |\n\n";
  times.push_back({"Section 6.1 robot model (32 x 16 cells, 64 sectors)", 800, plain.ms});
  md << "We need " << fmt(static_cast<double>(plain_c.codes) / 2268.0, 2) << "x (P at the centre) to "
     << fmt(static_cast<double>(plain.codes) / 2268.0, 2)
     << "x (P at the rear) the paper's count, with the bitmap coded in whichever axis order gives\n"
        "the fewest codes. The paper does not give its rasterisation rule (which cells a hull only grazes\n"
        "counts), its sector alignment, nor how its theta fusion merges codes of neighbouring sectors; we have\n"
        "not found a reading that reaches 2268. The grown mask is larger because the reference point may lie\n"
        "anywhere in its cell (docs/cspace.md).\n\n";

}

void section_fig2_coding(std::ostream& md, std::vector<TimedFigure>& times) {
  // Fig. 2: a 2D free-space coding: we code our own apartment at the same scale as the figure.
  md << "## Fig. 2: coding a 2D environment\n\n"
        "Paper: 7107 tree nodes and 1417 codes, 274 ms on a PC-486, for a map not given in the text. Ours, for\n"
        "the shipped apartment at 0.05 m (256 x 256 cells):\n\n";
  const auto map = geometry::Map::load(MVNPLAN_DATA_DIR "/apartment.json");
  const auto spec = geometry::choose_grid(map, std::nullopt);
  const auto blocked = geometry::rasterize(map, spec);
  const mvn::Space plane({spec.log2_side, spec.log2_side});
  mvn::Bitmap free2(plane);
  for (int j = 0; j < spec.side(); ++j) {
    for (int i = 0; i < spec.side(); ++i) {
      if (!blocked.blocked(i, j)) free2.set({static_cast<uint32_t>(i), static_cast<uint32_t>(j), 0});
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  const auto codes = mvn::code_bitmap(free2);
  const double ms = ms_since(t0);
  mvn::MvnTree tree2(plane);
  for (size_t i = 0; i < codes.size(); ++i) tree2.insert(codes[i], static_cast<mvn::MvnTree::Value>(i));
  md << "| set | codes | tree nodes | quadtree leaves | time (ms) |\n| --- | --- | --- | --- | --- |\n";
  md << "| apartment free space | " << codes.size() << " | " << tree2.node_count() << " | " << mvn::ntree_leaves(free2)
     << " | " << fmt(ms, 3) << " |\n";
  md << "| paper, Fig. 2 | 1417 | 7107 | - | 274 (PC-486) |\n\n";
  times.push_back({"Fig. 2 coding of a 2D environment (ours: the apartment, 256 x 256)", 274, ms});
  md << "As in the paper, the tree has about 4 to 5 nodes per code; the quadtree of the same cells needs "
        "several times more leaves than MVN needs codes.\n";
}

// Section 7: the paper gives no planning numbers; its claims are qualitative (7.1 turns at every
// face it crosses, 7.2-7.4 only where the image windows force a turn). Rebuilt on the apartment.
void section_planning(std::ostream& md) {
  md << "## Section 7: planning on the model\n\n"
        "The paper gives no planning times or turn counts for section 7 (its only planning time is the robust\n"
        "planner's 1 to 2 s on a PC-486, section 8). Its claim is qualitative: 7.1 (A* over the codes) turns at\n"
        "every face it crosses, 7.2-7.4 (image windows) only where the windows force a turn. Rebuilt on the\n"
        "shipped apartment with the wheelchair, 64 sectors, 0.05 m, the README query (1.5, 3.5, 0) -> (10.5,\n"
        "4.5, 90 deg):\n\n";
  const auto map = geometry::Map::load(MVNPLAN_DATA_DIR "/apartment.json");
  const auto robot = geometry::Robot::load(MVNPLAN_DATA_DIR "/wheelchair.json");
  const auto t0 = std::chrono::steady_clock::now();
  const auto built = cspace::build_model(map, robot, cspace::ModelOptions{});
  const double model_ms = ms_since(t0);
  const planners::ModelCache cache(built.model, built.frame);
  const planners::Pose s{1.5, 3.5, 0}, g{10.5, 4.5, std::numbers::pi / 2};
  md << "| planner | status | turns | turned (rad) | length (m) | query ms |\n| --- | --- | --- | --- | --- | --- |\n";
  const auto row = [&](const std::string& name, const planners::PlanResult& r) {
    md << "| " << name << " | " << planners::to_string(r.status) << " | " << r.stats.rotations << " | "
       << fmt(r.stats.rotation_rad, 2) << " | " << fmt(r.stats.length_m, 2) << " | " << fmt(r.stats.time_ms, 2)
       << " |\n";
  };
  row("mvn-holonomic (7.1)", planners::plan_holonomic(cache, s, g));
  planners::MvnOptions paper_only;
  paper_only.smooth = false;
  paper_only.shorten = false;
  row("mvn without its smoothing and pulling: the paper's window search and drawing alone (7.2-7.4)",
      planners::plan_mvn(cache, s, g, paper_only));
  row("mvn (7.2-7.4, the straight drawing smoothed and pulled taut)", planners::plan_mvn(cache, s, g));
  row("turn-points+mvn (the turn-point layer, jumps, smoothing, pulling)",
      planners::plan_mvn(cache, s, g, planners::MvnOptions::with_turn_points()));
  md << "\nModel build " << fmt(model_ms, 0) << " ms, " << built.model.codes.size()
     << " codes. The ordering of the turn counts is the paper's claim; the accelerations (docs/planners.md)\n"
        "are ours. Planner comparisons with OMPL on the public maps: docs/results/README.md.\n\n";
}

// Times against the PC-486. The paper names no clock rate; a 486DX2-66 of 1995 runs about 50
// Dhrystone MIPS, one core of a current x86 server 20,000 to 40,000, so a ratio of roughly 400 to
// 800 means the same amount of work.
void section_time_scaling(std::ostream& md, const std::vector<TimedFigure>& times) {
  md << "## Times scaled to this machine\n\n"
        "The paper's times are of a PC-486 (no clock rate given). Taking a 486DX2-66 (about 50 Dhrystone MIPS)\n"
        "against one core of this machine (a current x86 server core, some 20,000 to 40,000), equal work\n"
        "would run about 400 to 800 times faster here. The speed-up we measure, beside that range:\n\n"
        "| figure | paper (PC-486) ms | ours ms | speed-up | paper scaled to this machine (ms, / 400 to / 800) |\n"
        "| --- | --- | --- | --- | --- |\n";
  for (const auto& t : times) {
    md << "| " << t.what << " | " << fmt(t.paper_ms, 0) << " | " << fmt(t.ours_ms, 3) << " | "
       << fmt(t.paper_ms / std::max(t.ours_ms, 1e-6), 0) << "x | " << fmt(t.paper_ms / 800, 2) << " to "
       << fmt(t.paper_ms / 400, 2) << " |\n";
  }
  md << "\nA speed-up well beyond the hardware range means less work than the paper did for that figure (Fig. 2:\n"
        "our map is not the paper's, and coding a 2D bitmap is one linear pass here); within it, the same work;\n"
        "below it, more: the robot model is built from exact swept hulls (CGAL, 64 sectors) instead of the\n"
        "paper's raster drawing, and rasterised exactly, which costs more per code.\n";
}

}  // namespace

int run_reproduce() {
  std::ostringstream md;
  md << "# Reproduction of the paper's figures\n\n"
        "Generated by `build/app/mvnplan reproduce > docs/reproduction.md` (Release build). Every number of\n"
        "the paper that can be rebuilt, beside ours, each difference explained. Times are of this machine;\n"
        "the last section scales them against the paper's PC-486.\n\n";
  std::vector<TimedFigure> times;
  section_worked_example(md);
  section_fig3_tree(md);
  section_robot_model(md, times);
  section_fig2_coding(md, times);
  section_planning(md);
  md << reproduce_robust_section();
  section_time_scaling(md, times);
  std::cout << md.str();
  return 0;
}

}  // namespace mvnplan::app
