// The mvn-robust registry entry (paper section 8.3 through the harness): a solved path joins the
// query, passes the exact check and carries its relocalisations and claim; the harness's Monte
// Carlo honours the relocalisations; bad settings name the suite's place; the report shows the
// claim beside the measured rate and warns when the Monte Carlo seed replays the certificate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mvnplan/geometry/error.hpp"
#include "mvnplan/harness/metrics.hpp"
#include "mvnplan/harness/registry.hpp"
#include "mvnplan/harness/report.hpp"
#include "mvnplan/harness/results.hpp"
#include "mvnplan/harness/suite.hpp"
#include "mvnplan/validation/exact.hpp"
#include "mvnplan/validation/monte_carlo.hpp"

namespace {

using namespace mvnplan;
namespace fs = std::filesystem;
using nlohmann::json;

const std::string kSource = MVNPLAN_SOURCE_DIR;

harness::SuitePlanner robust_config(const json& extra = json::object()) {
  harness::SuitePlanner p;
  p.id = "mvn-robust";
  p.planner = "mvn-robust";
  p.settings = {{"id", "mvn-robust"}, {"planner", "mvn-robust"}};
  for (const auto& [k, v] : extra.items()) p.settings[k] = v;
  return p;
}

std::unique_ptr<harness::BenchPlanner> make_robust(const json& extra = json::object()) {
  const harness::PlannerEntry* entry = harness::find_planner("mvn-robust");
  if (!entry) throw std::runtime_error("mvn-robust is not in the registry");
  return entry->make(robust_config(extra), "suite.json", "planners[0]");
}

class RobustAdapter : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    harness::SuiteMap spec;
    spec.name = "apartment";
    spec.file = kSource + "/data/apartment.json";
    spec.robot = kSource + "/data/wheelchair.json";
    context_ = new harness::MapContext(spec, geometry::Map::load(spec.file), geometry::Robot::load(spec.robot));
    // The README query of docs/robust.md's neighbourhood: across the apartment, through doors.
    query_ = {{1.2, 1.6, 0.0}, {9.5, 4.0, 1.5708}, "explicit 0"};
    outcome_ = new harness::RunOutcome(make_robust()->run(*context_, query_, {}));
  }
  static void TearDownTestSuite() {
    delete outcome_;
    delete context_;
  }
  static harness::MapContext* context_;
  static harness::Query query_;
  static harness::RunOutcome* outcome_;
};
harness::MapContext* RobustAdapter::context_ = nullptr;
harness::Query RobustAdapter::query_;
harness::RunOutcome* RobustAdapter::outcome_ = nullptr;

TEST_F(RobustAdapter, TraitsAndSettings) {
  const auto planner = make_robust({{"probability", 0.8}, {"timeout_s", 30}, {"params", {{"k_rule", 1}, {"profile_runs", 64}}}});
  const auto t = planner->traits();
  EXPECT_TRUE(t.isolate);
  EXPECT_TRUE(t.deterministic);
  EXPECT_TRUE(t.uses_model);
  EXPECT_FALSE(t.reference);
  // timeout_s is the planner's own time limit; the isolating child is killed 10 s after it.
  EXPECT_DOUBLE_EQ(t.timeout_s, 40);
  const auto settings = planner->settings();
  const auto has = [&](const std::string& k, const std::string& v) {
    return std::find(settings.begin(), settings.end(), std::make_pair(k, v)) != settings.end();
  };
  EXPECT_TRUE(has("probability", "0.8"));
  EXPECT_TRUE(has("k_rule", "1"));
  EXPECT_TRUE(has("profile_runs", "64"));
}

TEST_F(RobustAdapter, SolvedPathIsExactAndCarriesItsRelocalisations) {
  const harness::RunOutcome& o = *outcome_;
  ASSERT_EQ(o.status, "solved") << o.detail;
  ASSERT_TRUE(o.contract_path);
  ASSERT_GE(o.poses.size(), 2u);
  EXPECT_NEAR(o.poses.front().x, query_.start.x, 1e-9);
  EXPECT_NEAR(o.poses.front().y, query_.start.y, 1e-9);
  EXPECT_NEAR(o.poses.back().x, query_.goal.x, 1e-9);
  EXPECT_NEAR(o.poses.back().y, query_.goal.y, 1e-9);
  const auto report = validation::check_path(context_->world().exact(), o.poses);
  EXPECT_TRUE(report.valid) << report.problem;
  // CONTRACT `relocalize`: sorted pose indices, the start among them.
  ASSERT_GE(o.relocalize.size(), 2u);
  EXPECT_EQ(o.relocalize.front(), 0);
  EXPECT_TRUE(std::is_sorted(o.relocalize.begin(), o.relocalize.end()));
  EXPECT_LT(o.relocalize.back(), static_cast<int>(o.poses.size()));
  ASSERT_TRUE(o.robust.has_value());
  const harness::RobustOutcome& r = *o.robust;
  EXPECT_DOUBLE_EQ(r.requested_probability, 0.9);
  EXPECT_GT(r.claimed_probability, 0);
  EXPECT_LE(r.claimed_probability, 0.9);
  EXPECT_EQ(r.certified, r.claimed_probability == 0.9);
  EXPECT_GT(r.certificate_runs, 0u);
  EXPECT_LE(r.certificate_successes, r.certificate_runs);
  EXPECT_GE(r.relocalisations_added, 0);
  EXPECT_LE(static_cast<size_t>(r.relocalisations_added), o.relocalize.size());
  EXPECT_GT(r.plain_length_m, 0);
  EXPECT_GE(r.waypoints_added, 0);
  EXPECT_GT(o.time_total_s, 0);
  EXPECT_DOUBLE_EQ(o.time_first_s, o.time_total_s);
}

TEST_F(RobustAdapter, MonteCarloHonoursRelocalisations) {
  const harness::RunOutcome& o = *outcome_;
  ASSERT_EQ(o.status, "solved") << o.detail;
  const auto& world = context_->world().exact();
  const auto& noise = context_->robot().odometry();
  constexpr uint64_t kRuns = 200, kSeed = 3;
  const auto measured = harness::path_monte_carlo(world, o.poses, o.relocalize, true, noise, kRuns, kSeed);
  const auto with = validation::simulate(world, o.poses, o.relocalize, noise, kRuns, kSeed, 1);
  const auto without = validation::simulate(world, o.poses, {}, noise, kRuns, kSeed, 1);
  EXPECT_EQ(measured.runs, kRuns);
  EXPECT_EQ(measured.successes, with.successes);
  // The path relies on its relocalisations: open loop from the start alone it fails more often.
  EXPECT_GT(with.successes, without.successes) << "with " << with.success_rate << ", without " << without.success_rate;
  // Curves have no relocalisations.
  EXPECT_THROW((void)harness::path_monte_carlo(world, o.poses, o.relocalize, false, noise, 10, 1),
               std::invalid_argument);
}

TEST(RobustAdapterSettings, BadSettingsNameThePlace) {
  const auto fails_at = [](const json& extra, const std::string& place) {
    try {
      (void)make_robust(extra);
    } catch (const geometry::InputError& e) {
      EXPECT_EQ(e.source(), "suite.json");
      EXPECT_EQ(e.place(), place) << e.what();
      return;
    }
    ADD_FAILURE() << "accepted " << extra.dump();
  };
  fails_at({{"probability", 1.0}}, "planners[0].probability");
  fails_at({{"probability", "high"}}, "planners[0].probability");
  fails_at({{"timeout_s", -1}}, "planners[0].timeout_s");
  fails_at({{"params", {{"k_rule", 2}}}}, "planners[0].params.k_rule");
  fails_at({{"params", {{"certificate_runs", 10}}}}, "planners[0].params.certificate_runs");
  fails_at({{"params", {{"no_such_parameter", 1}}}}, "planners[0].params.no_such_parameter");
  fails_at({{"space", "dubins"}}, "planners[0].space");
}

TEST(RobustAdapterSettings, PlannerMapsAndQueriesRestrictTheTasks) {
  const fs::path dir = fs::temp_directory_path() / ("mvnplan-robust-suite-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto write = [&](const json& planner) {
    json suite = {{"format", "mvnplan-suite/1"},
                  {"base", kSource},
                  {"robot", "data/wheelchair.json"},
                  {"maps", {{{"name", "apartment"}, {"map", "data/apartment.json"}, {"queries", {{"count", 2}}}}}},
                  {"planners", {{{"id", "mvn"}, {"planner", "mvn"}}, planner}}};
    std::ofstream(dir / "s.json") << suite.dump();
    return dir / "s.json";
  };
  const auto suite = harness::load_suite(write({{"id", "r"}, {"planner", "mvn-robust"}, {"maps", {"apartment"}},
                                                {"queries", 1}}));
  ASSERT_EQ(suite.planners.size(), 2u);
  EXPECT_TRUE(suite.planners[0].runs_on("apartment", 1));
  EXPECT_TRUE(suite.planners[1].runs_on("apartment", 0));
  EXPECT_FALSE(suite.planners[1].runs_on("apartment", 1));
  EXPECT_FALSE(suite.planners[1].runs_on("other", 0));
  EXPECT_THROW((void)harness::load_suite(write({{"id", "r"}, {"planner", "mvn-robust"}, {"maps", {"nowhere"}}})),
               geometry::InputError);
  EXPECT_THROW((void)harness::load_suite(write({{"id", "r"}, {"planner", "mvn-robust"}, {"queries", 0}})),
               geometry::InputError);
  fs::remove_all(dir);
}

}  // namespace

namespace {

// A results folder with one robust run, its Monte Carlo seeded by `mc_seed`.
std::string robust_report(uint64_t mc_seed) {
  const fs::path dir = fs::temp_directory_path() / ("mvnplan-robust-report-" + std::to_string(::getpid()) + "-" +
                                                     std::to_string(mc_seed));
  harness::RunMeta meta;
  meta.suite_name = "s";
  meta.mc_runs = 100;
  meta.mc_seed = mc_seed;
  meta.tasks = 1;
  meta.planners = json::array({{{"id", "mvn-robust"}, {"kind", "mvn-robust"},
                                {"settings", json::array({json::array({"probability", "0.9"})})}, {"reference", false}}});
  meta.maps = json::array({{{"name", "m"}, {"file", "m.json"}, {"robot", "r"}, {"robot_file", "r.json"}, {"cell_size", 1.0},
                            {"resolution", 0.05}, {"side", 64},
                            {"angles", 64}, {"world_ms", 1.0},
                            {"queries", json::array({{{"label", "q"}, {"start", {0, 0, 0}}, {"goal", {1, 0, 0}}}})}}});
  harness::RunRecord r;
  r.map = "m";
  r.planner = r.kind = "mvn-robust";
  r.status = "solved";
  r.success = r.valid_exact = r.robust = r.certified = true;
  r.time_first_s = r.time_final_s = r.time_total_s = 0.5;
  r.length_m = 1;
  r.relocalize = {0, 1};
  r.requested_probability = r.claimed_probability = 0.9;
  r.mc_runs = 100, r.mc_successes = 95, r.mc_rate = 0.95, r.mc_lo = 0.89, r.mc_hi = 0.98;
  harness::write_results(dir / "data", meta, {r});
  harness::write_report(
      {.results = dir / "data", .out_dir = dir / "report", .performance_md = {}, .command = {}, .verify = false, .checker = {}});
  std::ifstream in(dir / "report" / "README.md");
  std::stringstream text;
  text << in.rdbuf();
  fs::remove_all(dir);
  return text.str();
}

TEST(RobustReport, ShowsTheClaimAndWarnsWhenTheSeedReplaysTheCertificate) {
  const std::string independent = robust_report(2000003);
  EXPECT_NE(independent.find("## The robust planner"), std::string::npos);
  EXPECT_NE(independent.find("| 0.900 | yes |"), std::string::npos);
  EXPECT_NE(independent.find("0.95 [0.89, 0.98]"), std::string::npos);
  EXPECT_EQ(independent.find("**Warning**"), std::string::npos);
  EXPECT_NE(robust_report(1).find("**Warning**"), std::string::npos);           // the first look's seed
  EXPECT_NE(robust_report(1 + 7919).find("**Warning**"), std::string::npos);    // the second look's
  EXPECT_NE(robust_report(1000004).find("**Warning**"), std::string::npos);     // the fresh confirmation's
}

}  // namespace
