// `mvnplan demo`: the main job on the embedded default (data/apartment.json,
// data/wheelchair.json): the MVN coding of the map, the configuration space, pictures.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <numbers>

#include "commands.hpp"
#include "output.hpp"
#include "mvnplan/core/stopwatch.hpp"
#include "mvnplan/planners/planners.hpp"
#include "mvnplan/validation/exact.hpp"
#include "path_io.hpp"
#include "report.hpp"

namespace mvnplan::app {
namespace {

std::string fixed(double v, int digits = 1) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// Colour by code size: large codes pale, single cells dark.
std::string code_style(const mvn::Code& c) {
  const int level = c.free_bits(0) + c.free_bits(1);
  const int shade = std::min(230, 120 + 12 * level);
  return "fill:rgb(" + std::to_string(shade / 2) + "," + std::to_string(shade) + "," + std::to_string(shade) +
         ");stroke:#225;stroke-width:0.5";
}

}  // namespace

void draw_map(Svg& svg, const geometry::Map& map) {
  const auto& b = map.bounds();
  svg.rect(b.xmin, b.ymin, b.xmax, b.ymax, "fill:none;stroke:black;stroke-width:2");
  svg.begin_group("obstacles");
  for (const auto& p : map.obstacles()) svg.polygon(p, "fill:#555;fill-opacity:0.85;stroke:none");
  svg.end_group();
}

void draw_code_xy(Svg& svg, const cspace::GridFrame& f, const mvn::Code& c, const std::string& style) {
  svg.rect(f.x_of(c.min(0)), f.y_of(c.min(1)), f.x_of(c.max(0) + 1.0), f.y_of(c.max(1) + 1.0), style);
}

int run_demo(const std::filesystem::path& data, const std::filesystem::path& out_dir) {
  CommonOptions o;
  o.map = (data / "apartment.json").string();
  o.robot = (data / "wheelchair.json").string();
  const geometry::Map map = load_map(o);
  const geometry::Robot robot = geometry::Robot::load(o.robot);
  std::filesystem::create_directories(out_dir);

  // 1. The MVN coding of the map's free space (section 4), beside the quadtree of the same set.
  const geometry::GridSpec grid = geometry::choose_grid(map, std::nullopt);
  auto t0 = std::chrono::steady_clock::now();
  const geometry::BlockedGrid blocked = geometry::rasterize(map, grid);
  const double raster_ms = ms_since(t0);
  const mvn::Space plane({grid.log2_side, grid.log2_side});
  mvn::Bitmap free2(plane);
  for (int j = 0; j < grid.side(); ++j) {
    for (int i = 0; i < grid.side(); ++i) {
      if (!blocked.blocked(i, j)) free2.set({static_cast<uint32_t>(i), static_cast<uint32_t>(j), 0});
    }
  }
  t0 = std::chrono::steady_clock::now();
  const auto codes2 = mvn::code_bitmap(free2);
  const double code_ms = ms_since(t0);
  mvn::MvnTree tree2(plane);
  for (size_t i = 0; i < codes2.size(); ++i) tree2.insert(codes2[i], static_cast<mvn::MvnTree::Value>(i));
  const uint64_t quadtree = mvn::ntree_leaves(free2);

  Svg codes_svg(map.bounds());
  codes_svg.begin_group("free-codes");
  for (const auto& c : codes2) draw_code_xy(codes_svg, grid, c, code_style(c));
  codes_svg.end_group();
  draw_map(codes_svg, map);
  codes_svg.caption(map.name() + ": free space at " + fixed(grid.resolution, 3) + " m/cell, " +
                    std::to_string(codes2.size()) + " MVN codes (quadtree: " + std::to_string(quadtree) + " leaves)");
  const auto codes_path = out_dir / "demo_free_codes.svg";
  write_file_atomically(codes_path, codes_svg.str());

  std::cout << "mvnplan demo: map " << map.name() << " (" << fixed(map.bounds().width()) << " x "
            << fixed(map.bounds().height()) << " m, " << map.obstacles().size() << " obstacles), robot "
            << robot.name() << "\n";
  std::cout << "  grid " << grid.side() << " x " << grid.side() << " cells of " << fixed(grid.resolution, 3)
            << " m, " << blocked.blocked_count() << " blocked (rasterised exactly in " << fixed(raster_ms) << " ms)\n";
  std::cout << "  free space: " << codes2.size() << " MVN codes, " << tree2.node_count() << " tree nodes, "
            << quadtree << " quadtree leaves for the same cells (coded in " << fixed(code_ms, 2) << " ms)\n";

  // 2. The configuration space (section 6).
  const cspace::BuiltModel built = cspace::build_model(map, robot, model_options(o));
  const auto stats = cspace_statistics(map, robot, built, o.construction);
  write_file_atomically(out_dir / "demo_cspace.json", stats.dump(2) + "\n");
  std::cout << "  configuration space, " << built.frame.sectors << " sectors: " << built.model.codes.size()
            << " codes, " << built.model.stats.tree_nodes << " tree nodes, " << stats["octree_leaves"].get<uint64_t>()
            << " octree leaves; " << fixed(100.0 * stats["voxels"]["free_fraction"].get<double>())
            << " % of voxels free; built in " << fixed(stats["time_ms"]["build_total"].get<double>()) << " ms\n";

  // The slice of headings around 0 (sector 0), and around pi/2.
  for (int s : {0, built.frame.sectors / 4}) {
    Svg slice(map.bounds());
    slice.begin_group("config-codes");
    const mvn::Code sector = mvn::Code::dyadic(
        built.model.space, {0, 0, static_cast<uint32_t>(s)},
        std::array<int, 3>{built.grid.log2_side, built.grid.log2_side, 0});
    size_t count = 0;
    built.model.tree.for_each_intersecting(sector, [&](const mvn::Code& c, mvn::MvnTree::Value) {
      draw_code_xy(slice, built.frame, c, code_style(c));
      ++count;
    });
    slice.end_group();
    draw_map(slice, map);
    const geometry::Pose probe{map.bounds().xmin + 0.6, map.bounds().ymin + 0.4, built.frame.sector_centre(s)};
    slice.heading(probe, 0.5, "stroke:#c00;stroke-width:3");
    slice.caption("C-space slice, sector " + std::to_string(s) + " (headings " +
                  fixed(built.frame.sector_lo(s) * 180 / std::numbers::pi) + " to " +
                  fixed(built.frame.sector_hi(s) * 180 / std::numbers::pi) + " deg): " + std::to_string(count) +
                  " CONFIG codes; P may be anywhere in a drawn cell");
    const auto name = out_dir / ("demo_cspace_sector" + std::to_string(s) + ".svg");
    write_file_atomically(name, slice.str());
  }

  // 3. A path (section 7): from the kitchen to the bedroom.
  const geometry::Pose start{1.5, 3.5, 0.0}, goal{3.5, 7.0, std::numbers::pi};
  const auto result = planners::plan_mvn(built.model, built.frame, start, goal);
  PathDoc doc;
  doc.status = result.solved() ? "solved" : "no_path";
  doc.poses = result.poses;
  doc.stats["planner"] = result.stats.planner;
  doc.stats["time_ms"] = result.stats.time_ms;
  doc.stats["expanded"] = result.stats.expanded;
  doc.stats["rotations"] = result.stats.rotations;
  doc.stats["length_m"] = result.stats.length_m;
  write_file_atomically(out_dir / "demo_path.json", path_json(doc));
  Svg plan_svg(map.bounds());
  draw_plan(plan_svg, map, robot, built, doc.poses, start, goal);
  plan_svg.caption("planner mvn (section 7): " + doc.status + ", " + std::to_string(result.stats.rotations) +
                   " rotations, " + fixed(result.stats.length_m, 2) + " m, " + fixed(result.stats.time_ms, 1) + " ms");
  write_file_atomically(out_dir / "demo_path.svg", plan_svg.str());
  std::cout << "  path kitchen -> bedroom (mvn): " << doc.status << ", " << result.poses.size() << " poses, "
            << result.stats.rotations << " rotations, " << fixed(result.stats.length_m, 2) << " m, planned in "
            << fixed(result.stats.time_ms, 1) << " ms\n";
  if (result.solved()) {
    const validation::ExactWorld world(map, robot);
    const auto check = validation::check_path(world, doc.poses);
    std::cout << "  exact check (CGAL): " << (check.valid ? "collision-free" : "COLLIDES: " + check.problem) << "\n";
  }
  std::cout << "  wrote " << codes_path.string() << ", " << (out_dir / "demo_cspace.json").string() << ", "
            << (out_dir / "demo_cspace_sector0.svg").string() << ", " << (out_dir / "demo_path.json").string() << ", "
            << (out_dir / "demo_path.svg").string() << "\n";
  return result.solved() ? 0 : 3;
}

}  // namespace mvnplan::app
