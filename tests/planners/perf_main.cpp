// planners_perf: query time, expanded nodes, rotations and length of mvn and mvn-holonomic on
// a generated 512 x 512 rooms map and on the public maps (data/maps/) (issue 7, item 11; docs/planners.md
// "Measurements"). Not a test: built on demand (`--target planners_perf`).
//
// Usage: planners_perf [--suite NAME[,NAME...]] [--queries N] [--seed S] [--planners LIST]
//                      [--param name=value ...] [--verbose]
// Suites: rooms512 (generated, 0.05 m cells, 64 sectors, the 1.1 x 0.66 m rectangle robot of the
// old measurements), apartment (data/apartment.json, the README query first), tb3 and depot
// (nav2 maps at their native 0.05 m), 8room and arena2 (MovingAI, cell size 1.2 m, grid 0.3 m,
// their .scen queries spread over the file). Robot: data/wheelchair.json, 64 sectors.
// Planners: mvn (the default options), mvn-windows (turn_points = 0: PLANNING(S, G) only),
// mvn-raw (smooth = 0), mvn-holonomic. Random queries: uniform (x, y, theta) kept when inside
// CONFIG (pose_in_model), fixed seed. Scenario headings: the start faces the goal, the goal
// keeps that heading; when that pose is not inside CONFIG the nearest sector centre that is
// (searched outward from the direction) is used; queries with no such heading are skipped.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "helpers.hpp"
#include "mvnplan/core/stopwatch.hpp"
#include "mvnplan/cspace/from_geometry.hpp"
#include "mvnplan/geometry/geometry.hpp"

#ifdef MVNPLAN_PERF_OLD
// Built against the planners before the per-model cache (for before/after tables): the same
// calls without a cache.
namespace mvnplan::planners {
struct ModelCache {
  ModelCache(const cspace::Model& m, const cspace::GridFrame& f) : model(m), frame(f) {}
  const cspace::Model& model;
  cspace::GridFrame frame;
  [[nodiscard]] double build_ms() const { return 0; }
  [[nodiscard]] size_t bytes() const { return 0; }
  [[nodiscard]] size_t turn_points() const { return 0; }
};
inline PlanResult plan_mvn(const ModelCache& c, const Pose& s, const Pose& g, const MvnOptions& o) {
  return plan_mvn(c.model, c.frame, s, g, o);
}
inline PlanResult plan_holonomic(const ModelCache& c, const Pose& s, const Pose& g, const HolonomicOptions& o) {
  return plan_holonomic(c.model, c.frame, s, g, o);
}
}  // namespace mvnplan::planners
#define MVNPLAN_STAT(expr) 0
#define MVNPLAN_METHOD(stats) std::string()
#else
#define MVNPLAN_STAT(expr) (expr)
#define MVNPLAN_METHOD(stats) (stats).method
#endif

using namespace mvnplan;
using namespace mvnplan::planners;

namespace {

struct Query {
  Pose start, goal;
};

struct Scene {
  std::string name, what;
  cspace::Model model;
  cspace::GridFrame frame;
  double build_ms = 0;
  std::vector<Query> queries;
  size_t skipped = 0;  // scenario lines without a heading inside CONFIG
};

std::vector<Query> random_queries(const cspace::Model& model, const cspace::GridFrame& f, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(f.x0, f.x0 + f.side() * f.resolution);
  std::uniform_real_distribution<double> ut(-std::numbers::pi, std::numbers::pi);
  auto pose = [&] {
    for (int k = 0; k < 1'000'000; ++k) {
      const Pose p{ux(rng), f.y0 + (ux(rng) - f.x0), ut(rng)};
      if (pose_in_model(model, f, p)) return p;
    }
    return Pose{};
  };
  std::vector<Query> out;
  for (int q = 0; q < n; ++q) {
    const Pose s = pose();
    out.push_back({s, pose()});
  }
  return out;
}

// The heading toward `to`, else the nearest sector centre (outward from it) inside CONFIG.
std::optional<double> facing(const cspace::Model& model, const cspace::GridFrame& f, double x, double y,
                             double toward) {
  if (pose_in_model(model, f, {x, y, toward})) return toward;
  const double w = f.sector_width();
  const int s0 = f.sector_of(toward);
  for (int k = 0; k <= f.sectors / 2; ++k) {
    for (int sign : {1, -1}) {
      const double t = cspace::GridFrame::wrap((s0 + sign * k) * w);
      if (pose_in_model(model, f, {x, y, t})) return t;
    }
  }
  return std::nullopt;
}

Scene from_map(const std::string& name, const std::string& what, const std::string& map_path,
               std::optional<double> resolution, double cell_size) {
  Scene sc;
  sc.name = name;
  sc.what = what;
  const auto map = geometry::Map::load(map_path, {.cell_size = cell_size});
  const auto robot = geometry::Robot::load(std::string(MVNPLAN_SOURCE_DIR) + "/data/wheelchair.json");
  const auto t0 = std::chrono::steady_clock::now();
  auto built = cspace::build_model(map, robot, {.sectors = 64, .resolution = resolution});
  sc.build_ms = ms_since(t0);
  sc.model = std::move(built.model);
  sc.frame = built.frame;
  return sc;
}

Scene scenario_scene(const std::string& name, const std::string& map_file, int queries, double cell, double res) {
  const std::string dir = std::string(MVNPLAN_MAPS_DIR) + "/movingai/";
  char what[200];
  std::snprintf(what, sizeof what, "MovingAI %s, cell size %.2f m, grid %.2f m", map_file.c_str(), cell, res);
  Scene sc = from_map(name, what, dir + map_file, res, cell);
  const auto map = geometry::Map::load(dir + map_file, {.cell_size = cell});
  const auto lines = geometry::read_scen(dir + map_file + ".scen", map);
  // Spread over the file (its buckets grow with the optimal length).
  for (int q = 0; q < queries && !lines.empty(); ++q) {
    const auto& l = lines[static_cast<size_t>(q) * lines.size() / static_cast<size_t>(queries)];
    const double toward = std::atan2(l.goal.y - l.start.y, l.goal.x - l.start.x);
    const auto ts = facing(sc.model, sc.frame, l.start.x, l.start.y, toward);
    const auto tg = facing(sc.model, sc.frame, l.goal.x, l.goal.y, toward);
    if (!ts || !tg) {
      ++sc.skipped;
      continue;
    }
    sc.queries.push_back({{l.start.x, l.start.y, *ts}, {l.goal.x, l.goal.y, *tg}});
  }
  return sc;
}

Scene rooms512(int queries, unsigned seed) {
  using namespace mvnplan::planners::testing;
  Scene sc;
  sc.name = "rooms512";
  sc.what = "generated 4 x 4 rooms, 512 x 512 cells of 0.05 m, 1.1 x 0.66 m rectangle robot";
  std::mt19937 rng(seed);
  const double r = 0.05;
  const auto grid = rooms_grid(rng, 9, 4, 4, 26, 40);
  const auto masks = rectangle_masks(64, 0.2 / r, 0.9 / r, 0.33 / r);
  const auto t0 = std::chrono::steady_clock::now();
  sc.model = cspace::build(grid, masks);
  sc.build_ms = ms_since(t0);
  sc.frame = frame_for(9, 64, 0.0, 0.0, r);
  const Voxels vox = brute_voxels(grid, masks);
  std::mt19937 qrng(seed + 17);
  for (int q = 0; q < queries; ++q) {
    const Pose s = random_free_pose(qrng, vox, sc.frame), g = random_free_pose(qrng, vox, sc.frame);
    sc.queries.push_back({s, g});
  }
  return sc;
}

double median(std::vector<double> v);

struct Row {
  std::string planner;
  int queries = 0, solved = 0, components = 0, by_turns = 0, by_windows = 0, invalid = 0;
  std::vector<double> ms, turns;
  double expanded = 0, layer_expanded = 0, length = 0, rad = 0;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}
double pct(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size())))];
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> suites{"rooms512", "apartment", "tb3", "depot", "8room", "arena2"};
  std::vector<std::string> planners{"mvn", "mvn-holonomic"};
  int queries = 20;
  int repeat = 1;
  double cell_size = 1.6, grid = 0.4;
  unsigned seed = 1;
  bool verbose = false;
  std::vector<std::pair<std::string, double>> params;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream in(s);
    for (std::string item; std::getline(in, item, ',');) out.push_back(item);
    return out;
  };
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    const bool more = a + 1 < argc;
    if (arg == "--suite" && more) {
      suites = split(argv[++a]);
    } else if (arg == "--planners" && more) {
      planners = split(argv[++a]);
    } else if (arg == "--queries" && more) {
      queries = std::atoi(argv[++a]);
    } else if (arg == "--cell-size" && more) {
      cell_size = std::atof(argv[++a]);
    } else if (arg == "--grid" && more) {
      grid = std::atof(argv[++a]);
    } else if (arg == "--repeat" && more) {
      repeat = std::max(1, std::atoi(argv[++a]));
    } else if (arg == "--seed" && more) {
      seed = static_cast<unsigned>(std::atoi(argv[++a]));
    } else if (arg == "--param" && more) {
      const std::string p = argv[++a];
      const auto eq = p.find('=');
      if (eq == std::string::npos) return std::fprintf(stderr, "--param expects name=value\n"), 2;
      params.emplace_back(p.substr(0, eq), std::atof(p.c_str() + eq + 1));
    } else if (arg == "--verbose") {
      verbose = true;
    } else {
      std::fprintf(stderr,
                   "usage: planners_perf [--suite rooms512,apartment,tb3,depot,8room,arena2] [--queries N] "
                   "[--seed S] [--repeat R] [--cell-size S] [--grid R] [--planners mvn,mvn-windows,mvn-raw,mvn-holonomic] [--param name=value] "
                   "[--verbose]\n");
      return 2;
    }
  }
  std::printf("| map | planner | solved | median ms | mean ms | p90 ms | max ms | expanded (mean) | turn layer "
              "(mean) | turns mean | turns median | length m | by turn points / windows |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  std::vector<std::string> notes;
  for (const std::string& suite : suites) {
    Scene sc;
    const std::string nav2 = std::string(MVNPLAN_MAPS_DIR) + "/nav2/";
    if (suite == "rooms512") {
      sc = rooms512(queries, seed);
    } else if (suite == "apartment") {
      sc = from_map("apartment", "data/apartment.json, 0.05 m, wheelchair",
                    std::string(MVNPLAN_SOURCE_DIR) + "/data/apartment.json", std::nullopt, 1.0);
      sc.queries.push_back({{1.5, 3.5, 0.0}, {10.5, 4.5, std::numbers::pi / 2}});
      auto more = random_queries(sc.model, sc.frame, queries - 1, seed);
      sc.queries.insert(sc.queries.end(), more.begin(), more.end());
    } else if (suite == "tb3" || suite == "depot") {
      const std::string file = suite == "tb3" ? "tb3_sandbox.yaml" : "depot.yaml";
      sc = from_map(suite, "nav2/" + file + ", native 0.05 m, wheelchair", nav2 + file, std::nullopt, 1.0);
      sc.queries = random_queries(sc.model, sc.frame, queries, seed);
    } else if (suite == "8room") {
      sc = scenario_scene("8room", "8room_000.map", queries, cell_size, grid);
    } else if (suite == "arena2") {
      sc = scenario_scene("arena2", "arena2.map", queries, cell_size, grid);
    } else {
      std::fprintf(stderr, "unknown suite %s\n", suite.c_str());
      return 2;
    }
    const ModelCache cache(sc.model, sc.frame);
    {
      std::ostringstream n;
      n << sc.name << ": " << sc.what << "; grid " << sc.frame.side() << " x " << sc.frame.side() << ", "
        << sc.model.codes.size() << " codes, model build " << static_cast<long>(sc.build_ms) << " ms, cache "
        << cache.build_ms() << " ms (" << static_cast<double>(cache.bytes()) / (1 << 20) << " MiB, " << cache.turn_points()
        << " full-rotation codes); " << sc.queries.size() << " queries";
      if (sc.skipped > 0) n << " (" << sc.skipped << " scenario lines skipped: no heading inside CONFIG)";
      notes.push_back(n.str());
    }
    for (const std::string& planner : planners) {
      Row row;
      row.planner = planner;
      for (size_t q = 0; q < sc.queries.size(); ++q) {
        const Query& qu = sc.queries[q];
        PlanResult res;
        std::vector<double> times;
        for (int rep = 0; rep < repeat; ++rep) {
          if (planner == "mvn-holonomic") {
            HolonomicOptions o;
            for (const auto& [k, v] : params) (void)set_parameter(o, k, v);
            res = plan_holonomic(cache, qu.start, qu.goal, o);
          } else {
            MvnOptions o;
            for (const auto& [k, v] : params) (void)set_parameter(o, k, v);
            if (planner == "mvn-windows") (void)set_parameter(o, "turn_points", 0);
            if (planner == "mvn-raw") (void)set_parameter(o, "smooth", 0);
            res = plan_mvn(cache, qu.start, qu.goal, o);
          }
          times.push_back(res.stats.time_ms);
        }
        res.stats.time_ms = median(times);  // of the repetitions (the first one pays the lazy parts)
        ++row.queries;
        row.ms.push_back(res.stats.time_ms);
        row.expanded += static_cast<double>(res.stats.expanded);
        row.layer_expanded += static_cast<double>(MVNPLAN_STAT(res.stats.turn_layer_expanded));
        if (MVNPLAN_STAT(res.stats.components_differ)) ++row.components;
        if (res.status == PlanStatus::InvalidStart || res.status == PlanStatus::InvalidGoal) ++row.invalid;
        if (res.solved()) {
          ++row.solved;
          row.turns.push_back(static_cast<double>(res.stats.rotations));
          row.length += res.stats.length_m;
          row.rad += res.stats.rotation_rad;
          if (MVNPLAN_METHOD(res.stats) == "turn-points") ++row.by_turns;
          if (MVNPLAN_METHOD(res.stats) == "windows") ++row.by_windows;
          if (!check_path_on_model(sc.model, sc.frame, res.poses)) std::printf("  INVALID PATH at query %zu\n", q);
        }
        if (res.message.find("internal") != std::string::npos) std::printf("  query %zu: %s\n", q, res.message.c_str());
        if (verbose) {
          std::printf("  %s %s q%zu: %s %.2f ms, expanded %zu (generated %zu, pruned %zu, capped %zu, codes %zu), "
                      "layer %zu (edges %zu), turns %zu, %.2f m, %s %s\n",
                      sc.name.c_str(), planner.c_str(), q, to_string(res.status), res.stats.time_ms,
                      res.stats.expanded, res.stats.generated, res.stats.pruned, res.stats.capped,
                      res.stats.codes_visited, static_cast<size_t>(MVNPLAN_STAT(res.stats.turn_layer_expanded)),
                      static_cast<size_t>(MVNPLAN_STAT(res.stats.turn_layer_edges)), res.stats.rotations,
                      res.stats.length_m, MVNPLAN_METHOD(res.stats).c_str(), res.message.c_str());
          std::string st;
          for (const auto& s : res.stats.stages) st += s.stage + " " + std::to_string(s.ms).substr(0, 6) + "; ";
          std::printf("    stages: %s\n    --start %.17g,%.17g,%.17g --goal %.17g,%.17g,%.17g\n", st.c_str(),
                      qu.start.x, qu.start.y, qu.start.theta, qu.goal.x, qu.goal.y, qu.goal.theta);
        }
      }
      const double n = std::max(1, row.solved);
      std::printf("| %s | %s | %d/%d%s | %.2f | %.2f | %.2f | %.2f | %.0f | %.0f | %.2f | %.0f | %.2f | %d / %d |\n",
                  sc.name.c_str(), row.planner.c_str(), row.solved, row.queries,
                  row.components > 0 ? (" (" + std::to_string(row.components) + " split)").c_str() : "",
                  median(row.ms), mean(row.ms), pct(row.ms, 0.9), pct(row.ms, 1.0),
                  row.expanded / std::max(1, row.queries), row.layer_expanded / std::max(1, row.queries),
                  mean(row.turns), median(row.turns), row.length / n, row.by_turns, row.by_windows);
      std::fflush(stdout);
    }
  }
  std::printf("\n");
  for (const auto& n : notes) std::printf("- %s\n", n.c_str());
  return 0;
}
