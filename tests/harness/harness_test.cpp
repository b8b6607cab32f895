// Harness pieces: path metrics, exact clearance against brute force, the curve Monte Carlo, the
// result files in OMPL's layouts, suite errors.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <set>
#include <sstream>

#include "mvnplan/geometry/error.hpp"
#include "mvnplan/harness/metrics.hpp"
#include "mvnplan/harness/ompl_log.hpp"
#include "mvnplan/harness/results.hpp"
#include "mvnplan/harness/suite.hpp"

namespace {

using namespace mvnplan;
using geometry::Pose;
using geometry::Vec2;
namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;

geometry::Map box_map() {
  // 10 x 6 m, one square obstacle [4, 6] x [2, 4].
  return geometry::Map::from_polygons("box", {0, 0, 10, 6}, {{{4, 2}, {6, 2}, {6, 4}, {4, 4}}});
}
geometry::Robot square_robot() { return geometry::Robot::from_footprint("sq", {{-0.2, -0.2}, {0.2, -0.2}, {0.2, 0.2}, {-0.2, 0.2}}); }

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("mvnplan-harness-" + name + "-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

TEST(Metrics, ContractPathCounts) {
  const std::vector<Pose> poses = {{1, 1, 0}, {3, 1, 0}, {3, 1, kPi / 2}, {3, 1, kPi}, {3, 4, kPi}};
  // (3,1,pi) -> (3,4,pi) is not a CONTRACT drive, but measure only counts: length 2 + 3.
  const auto m = harness::measure(poses, true);
  EXPECT_NEAR(m.length_m, 5.0, 1e-12);
  EXPECT_EQ(m.rotations, 1);  // two consecutive rotation steps are one turn
  EXPECT_NEAR(m.turned_rad, kPi, 1e-12);
  EXPECT_EQ(m.cusps, 0);
}

TEST(Metrics, CurveCuspsCountDirectionChanges) {
  std::vector<Pose> poses;
  for (int i = 0; i <= 10; ++i) poses.push_back({i * 0.1, 0, 0});   // forward
  for (int i = 9; i >= 5; --i) poses.push_back({i * 0.1, 0, 0});    // backward
  for (int i = 6; i <= 8; ++i) poses.push_back({i * 0.1, 0, 0});    // forward again
  const auto m = harness::measure(poses, false);
  EXPECT_EQ(m.cusps, 2);
  EXPECT_NEAR(m.length_m, 1.0 + 0.5 + 0.3, 1e-9);
}

TEST(Clearance, MatchesBruteForceOnTheBoxMap) {
  const auto map = box_map();
  const auto robot = square_robot();
  const harness::ClearanceIndex index(map, robot, 0.7);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(0.3, 9.7), uy(0.3, 5.7), ut(-kPi, kPi);
  int checked = 0;
  for (int k = 0; k < 2000; ++k) {
    const Pose p{ux(rng), uy(rng), ut(rng)};
    // Brute force: the footprint's vertices against the square and the bounds (both convex,
    // axis-aligned: distance between convex polygons is attained at a vertex of one of them).
    std::vector<Vec2> fp;
    for (const auto& v : robot.footprint()) {
      fp.push_back({p.x + std::cos(p.theta) * v.x - std::sin(p.theta) * v.y,
                    p.y + std::sin(p.theta) * v.x + std::cos(p.theta) * v.y});
    }
    double bounds = 1e9;
    bool overlap_bounds = false;
    for (const auto& v : fp) {
      bounds = std::min({bounds, v.x, 10 - v.x, v.y, 6 - v.y});
      overlap_bounds = overlap_bounds || v.x < 0 || v.x > 10 || v.y < 0 || v.y > 6;
    }
    const auto box_distance = [](Vec2 q) {
      const double dx = std::max({4 - q.x, 0.0, q.x - 6}), dy = std::max({2 - q.y, 0.0, q.y - 4});
      return std::hypot(dx, dy);
    };
    double d = 1e9;
    bool inside = false;
    for (const auto& v : fp) {
      d = std::min(d, box_distance(v));
      inside = inside || (v.x > 4 && v.x < 6 && v.y > 2 && v.y < 4);
    }
    const Vec2 corners[4] = {{4, 2}, {6, 2}, {6, 4}, {4, 4}};
    for (const auto& c : corners) {
      for (size_t i = 0; i < fp.size(); ++i) {
        const Vec2 a = fp[i], b = fp[(i + 1) % fp.size()];
        const double t = std::clamp(((c.x - a.x) * (b.x - a.x) + (c.y - a.y) * (b.y - a.y)) /
                                        ((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y)),
                                    0.0, 1.0);
        d = std::min(d, std::hypot(c.x - a.x - t * (b.x - a.x), c.y - a.y - t * (b.y - a.y)));
      }
    }
    for (const auto& c : corners) {
      bool in = true;  // a corner of the box strictly inside the (counter-clockwise) footprint
      for (size_t i = 0; i < fp.size(); ++i) {
        const Vec2 a = fp[i], b = fp[(i + 1) % fp.size()];
        in = in && (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x) > 0;
      }
      inside = inside || in;
    }
    if (inside || overlap_bounds) {
      EXPECT_EQ(index.clearance(p), 0.0);
      continue;
    }
    ++checked;
    EXPECT_NEAR(index.clearance(p), std::min(d, bounds), 1e-9) << p.x << " " << p.y << " " << p.theta;
  }
  EXPECT_GT(checked, 1000);
}

TEST(MonteCarlo, CurveSimulationWithoutNoiseFollowsTheSamples) {
  const auto map = box_map();
  const auto robot = square_robot();
  const validation::ExactWorld world(map, robot);
  // A quarter circle of radius 1 around (2, 4), clear of the box, driven forward.
  std::vector<Pose> arc;
  for (int i = 0; i <= 50; ++i) {
    const double a = -kPi / 2 + i * (kPi / 2) / 50;
    arc.push_back({2 + std::cos(a), 4 + std::sin(a), a + kPi / 2});
  }
  validation::NoiseModel none{.sigma_d = 0, .sigma_drift = 0, .sigma_rot = 0, .initial_sigma = {}};
  const auto clean = harness::simulate_curve(world, arc, none, 10, 1);
  EXPECT_EQ(clean.successes, 10U);
  // Heavy drift makes some runs leave the corridor... here into the box or the map's side.
  validation::NoiseModel heavy{.sigma_rot = 0};
  heavy.sigma_drift = 3.0;
  heavy.sigma_d = 0.5;
  heavy.initial_sigma = {0.3, 0.3, 0.5};
  const auto noisy = harness::simulate_curve(world, arc, heavy, 200, 1);
  EXPECT_LT(noisy.successes, 200U);
  // Same seed, same outcome.
  EXPECT_EQ(harness::simulate_curve(world, arc, heavy, 200, 1).successes, noisy.successes);
}

harness::RunMeta sample_meta() {
  harness::RunMeta meta;
  meta.suite_name = "unit";
  meta.suite = {{"name", "unit"}};
  meta.hostname = "host";
  meta.cpu = "cpu";
  meta.date = "2026-01-01 00:00:00 UTC";
  meta.time_limit_s = 1;
  meta.runs = 2;
  meta.seed = 1;
  meta.tasks = 3;
  meta.maps = nlohmann::json::array({{{"name", "m"}, {"file", "m.json"}, {"robot", "r"}, {"robot_file", "r.json"},
                                      {"cell_size", 1}, {"resolution", 0.05}, {"side", 256}, {"angles", 64},
                                      {"world_ms", 1.0},
                                      {"queries", nlohmann::json::array({{{"label", "q"},
                                                                          {"start", {0, 0, 0}},
                                                                          {"goal", {1, 1, 0}}}})}}});
  meta.planners = nlohmann::json::array(
      {{{"id", "mvn"}, {"kind", "mvn"}, {"settings", nlohmann::json::array()}},
       {{"id", "RS-RRTstar"}, {"kind", "ompl"}, {"settings", nlohmann::json::array({nlohmann::json::array({"space", "reeds_shepp"}),
                                            nlohmann::json::array({"algorithm", "RRTstar"})})}}});
  return meta;
}

std::vector<harness::RunRecord> sample_records() {
  std::vector<harness::RunRecord> v(3);
  v[0].task = 0, v[0].map = "m", v[0].planner = "mvn", v[0].kind = "mvn", v[0].status = "solved", v[0].success = true;
  v[0].time_total_s = v[0].time_first_s = v[0].time_final_s = 0.001, v[0].length_m = 2;
  for (int i = 1; i < 3; ++i) {
    v[i].task = static_cast<uint64_t>(i), v[i].map = "m", v[i].planner = "RS-RRTstar", v[i].kind = "ompl";
    v[i].run = i - 1, v[i].seed = static_cast<uint64_t>(i), v[i].status = i == 1 ? "solved" : "crashed";
    v[i].ompl_status = i == 1 ? 6 : 7, v[i].success = i == 1;
    v[i].progress = {{0.1, 3.0}, {0.1, 2.9}, {0.5, 2.5}};
  }
  return v;
}

TEST(Results, OmplLogHasTheParsersStructure) {
  const std::string log = harness::ompl_log(sample_meta(), sample_records());
  std::istringstream in(log);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("mvnplan version ", 0), 0U);
  std::getline(in, line);
  EXPECT_EQ(line, "Experiment m/q00");
  std::getline(in, line);
  EXPECT_EQ(line, "Running on host");
  std::getline(in, line);
  EXPECT_EQ(line.rfind("Starting at ", 0), 0U);
  EXPECT_NE(log.find("1 is the random seed\n1 seconds per run\n0 MB per run\n2 runs per planner\n"), std::string::npos);
  EXPECT_NE(log.find("1 enum type\nstatus|Unknown status|Invalid start|"), std::string::npos);
  EXPECT_NE(log.find("2 planners\nmvn\n"), std::string::npos);
  EXPECT_NE(log.find("2 progress properties for each run\ntime REAL\nbest cost REAL\n2 runs\n"), std::string::npos);
  // Duplicate progress times are merged (the progress table's key is (runid, time)).
  EXPECT_NE(log.find("0.1,2.9,;0.5,2.5,;\n"), std::string::npos);
  // Every run line ends with "; " (the parser drops the piece after the last separator).
  EXPECT_NE(log.find("; \n"), std::string::npos);
}

TEST(Results, SqliteHasOmplsTablesAndCanBeMergedFromShards) {
  const fs::path a = temp_dir("a"), b = temp_dir("b"), merged = temp_dir("merged");
  auto meta = sample_meta();
  auto records = sample_records();
  meta.shards = {"1/2"};
  harness::write_results(a, meta, {records[0], records[2]});
  meta.shards = {"2/2"};
  harness::write_results(b, meta, {records[1]});
  EXPECT_THROW(harness::merge_results({a}, merged), geometry::InputError);  // a task missing
  EXPECT_THROW(harness::merge_results({a, a}, merged), geometry::InputError);  // a task twice
  harness::merge_results({a, b}, merged);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((merged / "results.db").string().c_str(), &db), SQLITE_OK);
  const auto count = [&](const std::string& sql) {
    sqlite3_stmt* st = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr), SQLITE_OK) << sql;
    long long n = -1;
    if (st && sqlite3_step(st) == SQLITE_ROW) n = sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
    return n;
  };
  EXPECT_EQ(count("SELECT count(*) FROM experiments"), 1);
  EXPECT_EQ(count("SELECT count(*) FROM plannerConfigs"), 2);
  EXPECT_EQ(count("SELECT count(*) FROM runs"), 3);
  EXPECT_EQ(count("SELECT count(*) FROM runs WHERE solved = 1"), 2);
  EXPECT_EQ(count("SELECT count(*) FROM runs WHERE status = 7"), 1);
  EXPECT_EQ(count("SELECT count(*) FROM enums WHERE name = 'status'"), 9);
  EXPECT_EQ(count("SELECT count(*) FROM progress"), 4);  // two runs x two distinct times
  EXPECT_EQ(count("SELECT count(*) FROM runs JOIN plannerConfigs ON runs.plannerid = plannerConfigs.id "
                  "WHERE plannerConfigs.name = 'RS-RRTstar'"), 2);
  EXPECT_GE(count("SELECT count(*) FROM runs WHERE time_to_first_solution IS NULL"), 1);
  sqlite3_close(db);
  std::ifstream csv(merged / "results.csv");
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  EXPECT_EQ(lines, 4);
  EXPECT_TRUE(fs::exists(merged / "logs" / "m_q00.log"));
}

// One table of fields writes every file: a field of runs.jsonl is a column of results.csv, the
// runs read back equal, and the log's run properties are the columns of the runs table.
TEST(Results, EveryFileHoldsTheSameFields) {
  auto records = sample_records();
  auto& r = records[0];
  r.kind = "mvn-robust", r.robust = true, r.certified = true, r.claimed_probability = 0.8;
  r.requested_probability = 0.9, r.relocalisations_added = 1, r.intermediate_points = 2, r.waypoints_added = 3;
  r.drive_splits = 4, r.replans = 5, r.risk_nodes = 6, r.certificate_rounds = 7, r.unresolved_tracks = 8;
  r.certificate_runs = 9, r.certificate_successes = 8, r.plain_time_s = 0.5, r.plain_length_m = 1.5;
  r.certificate_s = 0.25, r.relocalize = {0, 2}, r.path = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}};
  const fs::path dir = temp_dir("fields");
  harness::write_results(dir, sample_meta(), records);

  std::ifstream csv(dir / "results.csv");
  std::string header;
  std::getline(csv, header);
  std::set<std::string> columns;
  std::istringstream cells(header);
  for (std::string c; std::getline(cells, c, ',');) columns.insert(c);
  const nlohmann::json j = harness::to_json(r);
  for (const auto& [key, value] : j.items()) {
    if (key == "robust") {
      for (const auto& [k, v] : value.items()) EXPECT_TRUE(columns.count(k)) << k;
    } else if (key == "start" || key == "goal") {
      EXPECT_TRUE(columns.count(key + "_x") && columns.count(key + "_theta")) << key;
    } else if (key != "progress" && key != "path" && key != "contract") {
      EXPECT_TRUE(columns.count(key)) << key;  // the structured ones: the log's progress, paths/
    }
  }
  const harness::RunRecord back = harness::record_from_json(j);
  EXPECT_EQ(harness::to_json(back), j);

  const auto log = harness::read_ompl_log((dir / "logs" / "m_q00.log").string());
  EXPECT_EQ(log.run_count(), records.size());
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir / "results.db").string().c_str(), &db), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT * FROM runs LIMIT 0", -1, &st, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_column_count(st), static_cast<int>(log.planners.at(0).properties.size()) + 3);
  for (size_t i = 0; i < log.planners[0].properties.size(); ++i) {
    std::string name = log.planners[0].properties[i].name;
    std::replace(name.begin(), name.end(), ' ', '_');
    EXPECT_EQ(sqlite3_column_name(st, static_cast<int>(i) + 3), name);
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
}

// The log reader follows OMPL's documented format and refuses what OMPL's reader would misread.
TEST(Results, OmplLogReaderChecksTypesAndCounts) {
  const std::string log = harness::ompl_log(sample_meta(), sample_records());
  const auto e = harness::parse_ompl_log(log, "x.log");
  EXPECT_EQ(e.name, "m/q00");
  EXPECT_EQ(e.host, "host");
  ASSERT_EQ(e.planners.size(), 2u);
  EXPECT_EQ(e.planners[0].name, "mvn");
  EXPECT_EQ(e.planners[1].runs.size(), 2u);
  EXPECT_EQ(e.planners[1].progress.at(0).size(), 2u);  // the duplicate time merged
  EXPECT_EQ(e.run_count(), 3u);
  // Two experiments in a file: OMPL's reader would read the first only.
  EXPECT_THROW((void)harness::parse_ompl_log(log + log, "x.log"), geometry::InputError);
  // A value not of its declared type: "yes" for the first run's BOOLEAN "solved".
  const auto& properties = e.planners[0].properties;
  const size_t index = static_cast<size_t>(
      std::find_if(properties.begin(), properties.end(), [](const auto& p) { return p.name == "solved"; }) -
      properties.begin());
  ASSERT_LT(index, properties.size());
  EXPECT_EQ(properties[index].type, "BOOLEAN");
  std::string bad = log;
  size_t at = bad.find(" runs\n", bad.find(" properties for each run\n")) + 6;
  for (size_t k = 0; k < index; ++k) at = bad.find("; ", at) + 2;
  bad.replace(at, bad.find("; ", at) - at, "yes");
  EXPECT_THROW((void)harness::parse_ompl_log(bad, "x.log"), geometry::InputError);
  // A count that does not match.
  std::string short_runs = log;
  short_runs.replace(short_runs.find("2 runs\n"), 7, "3 runs\n");
  EXPECT_THROW((void)harness::parse_ompl_log(short_runs, "x.log"), geometry::InputError);
}

TEST(Suite, BadInputNamesFileAndPlace) {
  const fs::path dir = temp_dir("suite");
  const auto attempt = [&](const std::string& text) -> std::string {
    const fs::path f = dir / "s.json";
    std::ofstream(f) << text;
    try {
      (void)harness::load_suite(f);
    } catch (const geometry::InputError& e) {
      return e.what();
    }
    return "";
  };
  const std::string head = R"({"format": "mvnplan-suite/1", "robot": "r.json", "maps": [{"map": "m.json", "queries": {}}], )";
  EXPECT_NE(attempt("{").find("not valid JSON"), std::string::npos);
  EXPECT_NE(attempt(R"({"format": "x"})").find("format"), std::string::npos);
  EXPECT_NE(attempt(head + R"("planners": [{"planner": "nope"}]})").find("planners[0].planner"), std::string::npos);
  EXPECT_NE(attempt(head + R"("planners": [{"planner": "mvn"}, {"planner": "mvn"}]})").find("duplicate"),
            std::string::npos);
  EXPECT_NE(attempt(head + R"("planners": [{"planner": "mvn", "params": {"bogus": 1}}]})").find("params.bogus"),
            std::string::npos);
  EXPECT_NE(attempt(head + R"("planners": [{"planner": "ompl", "algorithm": "Nope"}]})").find("planners[0]"),
            std::string::npos);
  EXPECT_NE(attempt(head + R"("time_limit_s": -1, "planners": [{"planner": "mvn"}]})").find("time_limit_s"),
            std::string::npos);
  const std::string ok = attempt(head + R"("planners": [{"planner": "mvn"}, {"id": "RS", "planner": "ompl"}]})");
  EXPECT_EQ(ok, "");
  const auto suite = harness::load_suite(dir / "s.json");
  EXPECT_EQ(suite.planners.size(), 2U);
  EXPECT_EQ(fs::path(suite.maps[0].file), (dir / "m.json").lexically_normal());
}

}  // namespace
