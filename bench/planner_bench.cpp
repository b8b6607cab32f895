// Planner queries on the generated apartments (data/generated, scripts/make_apartment.py; the
// wheelchair, 64 sectors, 0.05 m cells): `mvn`, the window search of paper sections 7.2-7.4
// alone (the default MvnOptions), `turn-points+mvn` (the turn-point layer first,
// MvnOptions::with_turn_points()), OMPL's Reeds-Shepp RRTConnect (time to its first exact solution, one seed per
// iteration), the Monte Carlo of the robust planner and the exact pulling of the plain paths. One case per query (the argument: the query's index over the maps in order); the
// model and the per-model cache are built once per map, outside the timing, as the harness does.
// Results and the commands: docs/performance.md, "Window search speed (sections 7.2-7.4)".
#include <benchmark/benchmark.h>

#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mvnplan/baselines/baselines.hpp"
#include "mvnplan/cspace/from_geometry.hpp"
#include "mvnplan/geometry/map.hpp"
#include "mvnplan/geometry/robot.hpp"
#include "mvnplan/planners/cache.hpp"
#include "mvnplan/planners/planners.hpp"
#include "mvnplan/validation/exact.hpp"
#include "mvnplan/validation/monte_carlo.hpp"
#include "mvnplan/validation/pull.hpp"

namespace mvnplan::bench {
namespace {

struct MapData {
  std::unique_ptr<geometry::Map> map;
  std::unique_ptr<cspace::BuiltModel> built;
  std::unique_ptr<planners::ModelCache> cache;
  std::unique_ptr<baselines::BaselineWorld> world;
  std::unique_ptr<validation::ExactWorld> exact;
};

struct Query {
  std::string map;
  planners::Pose start, goal;
};

const std::string& dir() {
  static const std::string d = std::string(MVNPLAN_SOURCE_DIR) + "/data/generated/";
  return d;
}

const geometry::Robot& robot() {
  static const geometry::Robot r =
      geometry::Robot::load(std::string(MVNPLAN_SOURCE_DIR) + "/data/wheelchair.json");
  return r;
}

const std::vector<Query>& queries() {
  static const std::vector<Query> qs = [] {
    std::vector<Query> out;
    std::ifstream f(dir() + "queries.json");
    const nlohmann::json j = nlohmann::json::parse(f);
    for (const auto& [name, list] : j.items()) {  // (nlohmann keeps the keys sorted)
      for (const auto& q : list) {
        auto pose = [](const nlohmann::json& p) {
          return planners::Pose{p[0].get<double>(), p[1].get<double>(), p[2].get<double>()};
        };
        out.push_back({name, pose(q[0]), pose(q[1])});
      }
    }
    return out;
  }();
  return qs;
}

MapData& map_data(const std::string& name, bool model) {
  static std::map<std::string, MapData> maps;
  MapData& m = maps[name];
  if (!m.map) m.map = std::make_unique<geometry::Map>(geometry::Map::load(dir() + name + ".json"));
  if (model && !m.built) {
    m.built = std::make_unique<cspace::BuiltModel>(
        cspace::build_model(*m.map, robot(), {.sectors = 64, .resolution = 0.05}));
    m.cache = std::make_unique<planners::ModelCache>(m.built->model, m.built->frame);
  }
  if (!model && !m.world) m.world = std::make_unique<baselines::BaselineWorld>(*m.map, robot());
  return m;
}

void run_mvn(benchmark::State& state, const planners::MvnOptions& options) {
  const Query& q = queries()[static_cast<size_t>(state.range(0))];
  const MapData& m = map_data(q.map, true);
  bool solved = false;
  double expanded = 0;
  for (auto _ : state) {
    const planners::PlanResult r = planners::plan_mvn(*m.cache, q.start, q.goal, options);
    solved = r.solved();
    expanded = static_cast<double>(r.stats.expanded);
    benchmark::DoNotOptimize(r.poses.data());
  }
  state.counters["solved"] = solved ? 1 : 0;
  state.counters["expanded"] = expanded;
  state.SetLabel(q.map);
}

// Paper 7.2-7.4 alone: PLANNING(S, G) over the image windows.
void BM_Mvn(benchmark::State& state) { run_mvn(state, planners::MvnOptions{}); }
// The same, each iteration on a fresh per-model cache (built outside the timing): the lazily
// filled parts (code infos, adjacency, components) are paid inside the query, as on the first
// query of `mvnplan plan`.
void BM_MvnCold(benchmark::State& state) {
  const Query& q = queries()[static_cast<size_t>(state.range(0))];
  const MapData& m = map_data(q.map, true);
  const planners::MvnOptions options{};
  bool solved = false;
  for (auto _ : state) {
    state.PauseTiming();
    auto cache = std::make_unique<planners::ModelCache>(m.built->model, m.built->frame);
    state.ResumeTiming();
    const planners::PlanResult r = planners::plan_mvn(*cache, q.start, q.goal, options);
    solved = r.solved();
    benchmark::DoNotOptimize(r.poses.data());
    state.PauseTiming();
    cache.reset();
    state.ResumeTiming();
  }
  state.counters["solved"] = solved ? 1 : 0;
  state.SetLabel(q.map);
}
// turn-points+mvn: the turn-point layer, then the window search with jumps.
void BM_TurnPointsMvn(benchmark::State& state) { run_mvn(state, planners::MvnOptions::with_turn_points()); }

// Reeds-Shepp RRTConnect (docs/baselines.md), the time to its first exact solution; one run per
// repetition, each with the next seed (1, 2, ...), so the repetitions' median is the query's.
void BM_RrtConnectRs(benchmark::State& state) {
  const Query& q = queries()[static_cast<size_t>(state.range(0))];
  const MapData& m = map_data(q.map, false);
  baselines::BaselineOptions o;
  o.space = "reeds_shepp";
  o.planner = "RRTConnect";
  o.time_limit_s = 1.0;
  static std::map<int64_t, uint64_t> next_seed;
  uint64_t& seed = next_seed[state.range(0)];
  int solved = 0, runs = 0;
  for (auto _ : state) {
    o.seed = ++seed;
    const baselines::BaselineResult r = baselines::plan_ompl(*m.world, {q.start.x, q.start.y, q.start.theta},
                                                             {q.goal.x, q.goal.y, q.goal.theta}, o);
    ++runs;
    if (r.success()) ++solved;
    state.SetIterationTime(r.success() ? r.time_to_first_s : r.time_total_s);
  }
  state.counters["solved"] = runs > 0 ? static_cast<double>(solved) / runs : 0.0;
  state.SetLabel(q.map);
}

// The Monte Carlo of the robust planner's certificate (validation::simulate, the CONTRACT.md
// noise model with the wheelchair's odometry): 64 executions of the query's plain mvn path,
// one thread, exact checks with the clearance fast paths. Counters: runs per second and steps.
void BM_MonteCarlo64(benchmark::State& state) {
  const Query& q = queries()[static_cast<size_t>(state.range(0))];
  MapData& m = map_data(q.map, true);
  if (!m.exact) m.exact = std::make_unique<validation::ExactWorld>(*m.map, robot());
  const planners::PlanResult plain = planners::plan_mvn(*m.cache, q.start, q.goal);
  if (!plain.solved()) {
    state.SkipWithError("the query has no plain path");
    return;
  }
  const validation::NoiseModel& noise = robot().odometry();
  double success = 0;
  for (auto _ : state) {
    const auto r = validation::simulate(*m.exact, plain.poses, {}, noise, 64, 1, 1);
    success = r.success_rate;
    benchmark::DoNotOptimize(r.successes);
  }
  state.counters["success"] = success;
  state.counters["runs"] = benchmark::Counter(64.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(q.map);
}

// The exact pulling (validation::pull_taut, the planners' exact_pull) of the query's plain mvn
// path, with the pieces' enclosures turned from one made at heading 0 (WorldOptions::turned_hulls,
// argument 1) or built per piece (0). Counters: exact checks, metres saved.
void BM_ExactPull(benchmark::State& state) {
  const Query& q = queries()[static_cast<size_t>(state.range(0))];
  MapData& m = map_data(q.map, true);
  validation::WorldOptions options;
  options.turned_hulls = state.range(1) != 0;
  const validation::ExactWorld world(*m.map, robot(), options);
  const planners::PlanResult plain = planners::plan_mvn(*m.cache, q.start, q.goal);
  if (!plain.solved()) {
    state.SkipWithError("the query has no plain path");
    return;
  }
  validation::PullStats stats;
  for (auto _ : state) {
    const auto pulled = validation::pull_taut(world, plain.poses, &stats);
    benchmark::DoNotOptimize(pulled.data());
  }
  state.counters["checks"] = static_cast<double>(stats.checks);
  state.counters["saved_m"] = stats.length_before_m - stats.length_after_m;
  state.SetLabel(q.map);
}

void all_queries(benchmark::internal::Benchmark* b) {
  for (size_t i = 0; i < queries().size(); ++i) b->Arg(static_cast<int64_t>(i));
}

BENCHMARK(BM_Mvn)->Apply(all_queries)->Unit(benchmark::kMillisecond)->MinTime(0.2);
BENCHMARK(BM_MvnCold)->Apply(all_queries)->Unit(benchmark::kMillisecond)->MinTime(0.2);
BENCHMARK(BM_TurnPointsMvn)->Apply(all_queries)->Unit(benchmark::kMillisecond)->MinTime(0.2);
BENCHMARK(BM_MonteCarlo64)->Apply(all_queries)->Unit(benchmark::kMillisecond)->MinTime(0.2);
BENCHMARK(BM_ExactPull)
    ->Apply([](benchmark::internal::Benchmark* b) {
      for (size_t i = 0; i < queries().size(); ++i) {
        for (const int64_t turned : {0, 1}) b->Args({static_cast<int64_t>(i), turned});
      }
    })
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.2);
BENCHMARK(BM_RrtConnectRs)
    ->Apply(all_queries)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->Iterations(1)
    ->Repetitions(15);

}  // namespace
}  // namespace mvnplan::bench
