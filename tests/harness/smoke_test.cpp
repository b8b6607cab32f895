// The smoke suite (harness/suites/smoke.json) through the program, as CI runs it: every planner
// has rows, the MVN paths pass the exact check, the robust one carries its relocalisations and
// claim, the result files are complete, OMPL's logs hold every run, shards merge into the same
// records, the report is written, bad input exits 2 with one line.
#include <gtest/gtest.h>

#include "../common/files.hpp"
#include <sqlite3.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "mvnplan/core/input_error.hpp"
#include "mvnplan/harness/ompl_log.hpp"
#include "mvnplan/harness/results.hpp"

namespace {

namespace fs = std::filesystem;
using namespace mvnplan::testing_files;
const std::string kSuite = MVNPLAN_SOURCE_DIR "/harness/suites/smoke.json";

fs::path temp_dir() {
  static const fs::path d = process_dir("mvnplan-smoke-");
  return d;
}

int run(const std::string& args, std::string* err = nullptr) {
  const fs::path e = temp_dir() / "stderr.txt";
  const int raw = std::system((kBinary + " " + args + " >/dev/null 2>" + e.string() + " </dev/null").c_str());
  if (err) {
    std::ifstream in(e);
    std::stringstream s;
    s << in.rdbuf();
    *err = s.str();
  }
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
}

class Smoke : public ::testing::Test {
 protected:
  // The suite runs once for all the tests; a failed run fails each of them (an assertion in
  // SetUpTestSuite itself would only mark them skipped).
  static void SetUpTestSuite() {
    whole_ = temp_dir() / "whole";
    whole_status_ = run("bench --suite " + kSuite + " --out " + whole_.string() + " --jobs 2", &whole_err_);
  }
  void SetUp() override { ASSERT_EQ(whole_status_, 0) << "mvnplan bench on the smoke suite: " << whole_err_; }
  static fs::path whole_;
  static int whole_status_;
  static std::string whole_err_;
};
fs::path Smoke::whole_;
int Smoke::whole_status_ = -1;
std::string Smoke::whole_err_;

TEST_F(Smoke, EveryPlannerHasRowsAndMvnPathsAreExact) {
  mvnplan::harness::RunMeta meta;
  std::vector<mvnplan::harness::RunRecord> records;
  mvnplan::harness::read_results(whole_, meta, records);
  EXPECT_EQ(records.size(), meta.tasks);
  std::set<std::string> planners;
  int mvn_solved = 0, robust_runs = 0;
  for (const auto& r : records) {
    planners.insert(r.planner);
    EXPECT_NE(r.status, "error") << r.planner << ": " << r.detail;
    if (r.kind == "mvn" && r.status == "solved") {
      ++mvn_solved;
      EXPECT_TRUE(r.valid_exact);
      EXPECT_GT(r.clearance_min_m, 0);
      EXPECT_LE(r.clearance_min_m, r.clearance_mean_m + 1e-12);
      EXPECT_EQ(r.mc_runs, meta.mc_runs);
      EXPECT_GE(r.mc_rate, 0);
      EXPECT_EQ(r.cusps, 0);
    }
    if (r.kind == "mvn-robust") {
      // One query (the suite's "maps" and "queries"): solved, exact, with its relocalisations
      // and claim in the record, measured by the Monte Carlo that honours them.
      ++robust_runs;
      EXPECT_EQ(r.map, "apartment");
      EXPECT_EQ(r.query, 0);
      EXPECT_EQ(r.status, "solved") << r.detail;
      EXPECT_TRUE(r.valid_exact);
      EXPECT_TRUE(r.success);
      ASSERT_TRUE(r.robust);
      ASSERT_GE(r.relocalize.size(), 2u);
      EXPECT_EQ(r.relocalize.front(), 0);
      EXPECT_LT(r.relocalize.back(), r.poses);
      EXPECT_GT(r.claimed_probability, 0);
      EXPECT_LE(r.claimed_probability, r.requested_probability);
      EXPECT_GT(r.certificate_runs, 0u);
      EXPECT_EQ(r.mc_runs, meta.mc_runs);
      EXPECT_TRUE(std::isfinite(r.plain_length_m));
      // (Not at least the plain length: centre_positions may move turn positions so that the
      // path gets shorter; the grid lower bound below still holds.)
      EXPECT_GT(r.length_m, 0);
    }
    if (r.success && !r.reference) {
      // No path is shorter than the grid lower bound of its query where the bound is proven.
      for (const auto& b : records) {
        if (b.reference && b.map == r.map && b.query == r.query && b.success && r.map == "apartment") {
          EXPECT_GE(r.length_m, b.length_m - 1e-9) << r.planner;
        }
      }
    }
  }
  EXPECT_EQ(planners.size(), meta.planners.size());
  EXPECT_GE(mvn_solved, 2);
  EXPECT_EQ(robust_runs, 1);
}

// Every run that returned a path has its file under paths/, the file `mvnplan plan` writes;
// bench-report links them and --verify runs the independent checker over the CONTRACT ones.
TEST_F(Smoke, EveryPathIsKeptAndVerified) {
  mvnplan::harness::RunMeta meta;
  std::vector<mvnplan::harness::RunRecord> records;
  mvnplan::harness::read_results(whole_, meta, records);
  int kept = 0, contract = 0;
  for (const auto& r : records) {
    if (r.path.empty()) {
      EXPECT_TRUE(mvnplan::harness::path_file_name(r).empty());
      continue;
    }
    const fs::path file = whole_ / mvnplan::harness::path_file_name(r);
    ASSERT_TRUE(fs::exists(file)) << file;
    std::ifstream in(file);
    const auto doc = nlohmann::json::parse(in);
    EXPECT_EQ(doc["format"], r.contract_path ? "mvnplan-path/1" : "mvnplan-curve/1") << file;
    ASSERT_EQ(doc["poses"].size(), r.path.size()) << file;
    EXPECT_DOUBLE_EQ(doc["poses"].front()[0].get<double>(), r.path.front()[0]);
    if (r.robust && r.success) {
      EXPECT_TRUE(doc.contains("uncertainty")) << file;
      EXPECT_TRUE(doc.contains("relocalize")) << file;
    }
    ++kept;
    contract += r.contract_path;
  }
  EXPECT_GT(kept, 0);
  EXPECT_GT(contract, 0);
  const fs::path report = temp_dir() / "verified";
  std::string err;
  ASSERT_EQ(run("bench-report --results " + whole_.string() + " --out " + report.string() + " --verify", &err), 0) << err;
  std::ifstream in(report / "README.md");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("### The independent check"), std::string::npos);
  EXPECT_NE(text.str().find(std::to_string(contract) + " paths checked, " + std::to_string(contract) +
                            " verdicts agree, 0 disagree"),
            std::string::npos)
      << text.str().substr(text.str().find("### The independent check"), 600);
  EXPECT_NE(text.str().find("](../whole/paths/"), std::string::npos);  // the per-query table links the files
}

TEST_F(Smoke, ResultFilesAreComplete) {
  for (const char* f : {"results.csv", "results.db", "results.log", "meta.json", "runs.jsonl"}) {
    EXPECT_TRUE(fs::exists(whole_ / f)) << f;
  }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((whole_ / "results.db").string().c_str(), &db), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT count(*) FROM runs JOIN experiments ON runs.experimentid = experiments.id",
                               -1, &st, nullptr),
            SQLITE_OK);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_GT(sqlite3_column_int(st, 0), 0);
  sqlite3_finalize(st);
  sqlite3_close(db);
}

TEST_F(Smoke, ShardsMergeIntoTheSameTasks) {
  const fs::path a = temp_dir() / "s1", b = temp_dir() / "s2", merged = temp_dir() / "merged";
  ASSERT_EQ(run("bench --suite " + kSuite + " --shard 1/2 --out " + a.string() + " --jobs 1 --quiet"), 0);
  ASSERT_EQ(run("bench --suite " + kSuite + " --shard 2/2 --out " + b.string() + " --jobs 1 --quiet"), 0);
  ASSERT_EQ(run("bench-merge " + a.string() + " " + b.string() + " --out " + merged.string()), 0);
  mvnplan::harness::RunMeta m1, m2;
  std::vector<mvnplan::harness::RunRecord> r1, r2;
  mvnplan::harness::read_results(whole_, m1, r1);
  mvnplan::harness::read_results(merged, m2, r2);
  ASSERT_EQ(r1.size(), r2.size());
  for (size_t i = 0; i < r1.size(); ++i) {
    EXPECT_EQ(r1[i].task, r2[i].task);
    EXPECT_EQ(r1[i].planner, r2[i].planner);
    EXPECT_EQ(r1[i].query_label, r2[i].query_label);
    // Deterministic planners give the same path in every process.
    if (r1[i].kind == "mvn" || r1[i].kind == "grid-lower-bound") {
      EXPECT_EQ(r1[i].status, r2[i].status);
      EXPECT_DOUBLE_EQ(r1[i].length_m, r2[i].length_m);
    }
  }
  ASSERT_EQ(run("bench-report --results " + merged.string() + " --out " + (temp_dir() / "report").string()), 0);
  EXPECT_TRUE(fs::exists(temp_dir() / "report" / "README.md"));
  EXPECT_TRUE(fs::exists(temp_dir() / "report" / "time_first.svg"));
}

// OMPL's benchmark logs (docs/bench.md "Results"), read by a reader of the documented format:
// every run of results.csv is in logs/ (one experiment per file) and in results.log (the whole
// run as one experiment), every value is of its property's declared type, and the counts per
// experiment match the CSV's rows.
std::vector<std::vector<std::string>> csv_rows(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cell.push_back('"');
        ++i;
      } else if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        cells.push_back(cell);
        cell.clear();
      } else {
        cell.push_back(c);
      }
    }
    cells.push_back(cell);
    rows.push_back(std::move(cells));
  }
  return rows;
}

std::vector<fs::path> experiment_logs(const fs::path& results) {
  std::vector<fs::path> logs;
  for (const auto& entry : fs::directory_iterator(results / "logs")) logs.push_back(entry.path());
  std::sort(logs.begin(), logs.end());
  return logs;
}

TEST_F(Smoke, OmplLogsHoldEveryRun) {
  const auto rows = csv_rows(whole_ / "results.csv");
  ASSERT_GT(rows.size(), 1u);
  const auto& header = rows.front();
  const auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return static_cast<size_t>(it - header.begin());
  };
  const size_t map_col = column("map"), query_col = column("query"), task_col = column("task");
  std::map<std::string, size_t> csv_per_experiment;
  std::set<std::string> csv_tasks;
  for (size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), header.size()) << "results.csv row " << i;
    char q[16];
    std::snprintf(q, sizeof q, "q%02d", std::stoi(rows[i][query_col]));
    ++csv_per_experiment[rows[i][map_col] + "/" + q];
    csv_tasks.insert(rows[i][task_col]);
  }
  const size_t csv_runs = rows.size() - 1;

  // logs/: one experiment per (map, query), each file read whole.
  size_t log_runs = 0;
  std::set<std::string> names, log_tasks;
  std::vector<mvnplan::harness::OmplLogProperty> declared;
  for (const auto& file : experiment_logs(whole_)) {
    const auto e = mvnplan::harness::read_ompl_log(file.string());
    EXPECT_TRUE(names.insert(e.name).second) << e.name;
    EXPECT_EQ(e.run_count(), csv_per_experiment[e.name]) << file;
    log_runs += e.run_count();
    ASSERT_EQ(e.enums.size(), 1u);
    EXPECT_EQ(e.enums[0].front(), "status");
    for (const auto& p : e.planners) {
      if (declared.empty()) declared = p.properties;
      ASSERT_EQ(p.properties.size(), declared.size()) << p.name;
      for (size_t j = 0; j < declared.size(); ++j) {
        EXPECT_EQ(p.properties[j].name, declared[j].name);
        EXPECT_EQ(p.properties[j].type, declared[j].type) << declared[j].name;
      }
      const auto task = std::find_if(p.properties.begin(), p.properties.end(),
                                     [](const auto& q) { return q.name == "task"; });
      ASSERT_NE(task, p.properties.end());
      for (const auto& run : p.runs) log_tasks.insert(run[static_cast<size_t>(task - p.properties.begin())]);
    }
  }
  EXPECT_EQ(names.size(), csv_per_experiment.size());
  EXPECT_EQ(log_runs, csv_runs);
  EXPECT_EQ(log_tasks, csv_tasks);  // the same runs, not only as many
  // The properties the log declares are the run columns of results.db's runs table.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((whole_ / "results.db").string().c_str(), &db), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT * FROM runs LIMIT 0", -1, &st, nullptr), SQLITE_OK);
  std::vector<std::string> columns;
  for (int i = 3; i < sqlite3_column_count(st); ++i) columns.emplace_back(sqlite3_column_name(st, i));
  sqlite3_finalize(st);
  sqlite3_close(db);
  ASSERT_EQ(columns.size(), declared.size());
  for (size_t j = 0; j < declared.size(); ++j) {
    std::string name = declared[j].name;
    std::replace(name.begin(), name.end(), ' ', '_');
    EXPECT_EQ(columns[j], name);
  }

  // results.log: the whole run as one experiment, read whole too.
  const auto whole = mvnplan::harness::read_ompl_log((whole_ / "results.log").string());
  EXPECT_EQ(whole.run_count(), csv_runs);
  size_t planners = 0;
  for (const auto& [name, n] : csv_per_experiment) {
    for (const auto& p : whole.planners) planners += p.name.rfind(name + "/", 0) == 0;
  }
  EXPECT_EQ(planners, whole.planners.size());

  // Several experiments in one file are what OMPL's reader reads only the first of: refused.
  mvnplan::harness::RunMeta meta;
  std::vector<mvnplan::harness::RunRecord> records;
  mvnplan::harness::read_results(whole_, meta, records);
  ASSERT_GT(csv_per_experiment.size(), 1u);
  EXPECT_THROW((void)mvnplan::harness::parse_ompl_log(mvnplan::harness::ompl_log(meta, records), "all"),
               mvnplan::InputError);
}

// OMPL's own reader (ompl_benchmark_statistics.py; Debian: ompl-demos) turns every log into
// database rows: all the runs of logs/, and all of results.log.
std::string find_ompl_statistics() {
  if (const char* given = std::getenv("MVNPLAN_OMPL_BENCHMARK_STATISTICS")) return given;
  for (const char* f : {"/usr/bin/ompl_benchmark_statistics.py", "/usr/bin/ompl_benchmark_statistics",
                        "/usr/local/bin/ompl_benchmark_statistics.py", "/usr/share/ompl/ompl_benchmark_statistics.py"}) {
    if (fs::exists(f)) return f;
  }
  return {};
}

long long sqlite_count(const fs::path& file, const std::string& sql) {
  sqlite3* db = nullptr;
  long long n = -1;
  if (sqlite3_open(file.string().c_str(), &db) == SQLITE_OK) {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW) {
      n = sqlite3_column_int64(st, 0);
    }
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
  return n;
}

TEST_F(Smoke, OmplsStatisticsScriptReadsEveryRun) {
  const std::string script = find_ompl_statistics();
  if (script.empty()) {
    GTEST_SKIP() << "ompl_benchmark_statistics.py is not installed (Debian: ompl-demos; or set "
                    "MVNPLAN_OMPL_BENCHMARK_STATISTICS to the script)";
  }
  const std::string python = "/usr/bin/python3";
  if (std::system((python + " -c 'import matplotlib, numpy' >/dev/null 2>&1").c_str()) != 0) {
    GTEST_SKIP() << "the script needs Python's matplotlib and numpy";
  }
  const size_t csv_runs = csv_rows(whole_ / "results.csv").size() - 1;
  const fs::path dir = temp_dir() / "ompl-statistics";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string logs;
  for (const auto& file : experiment_logs(whole_)) logs += " " + file.string();
  const auto statistics = [&](const fs::path& db, const std::string& files) {
    const std::string cmd = python + " " + script + " -d " + db.string() + files + " >" + (dir / "out.txt").string() + " 2>&1";
    return std::system(cmd.c_str());
  };
  ASSERT_EQ(statistics(dir / "logs.db", logs), 0) << "see " << (dir / "out.txt");
  EXPECT_EQ(sqlite_count(dir / "logs.db", "SELECT count(*) FROM runs"), static_cast<long long>(csv_runs));
  EXPECT_EQ(sqlite_count(dir / "logs.db", "SELECT count(*) FROM experiments"),
            static_cast<long long>(experiment_logs(whole_).size()));
  ASSERT_EQ(statistics(dir / "whole.db", " " + (whole_ / "results.log").string()), 0) << "see " << (dir / "out.txt");
  EXPECT_EQ(sqlite_count(dir / "whole.db", "SELECT count(*) FROM runs"), static_cast<long long>(csv_runs));
}

TEST(SmokeErrors, BadInputExitsTwoWithOneLine) {
  std::string err;
  EXPECT_EQ(run("bench --suite /nonexistent.json --out " + (temp_dir() / "x").string(), &err), 2);
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find("/nonexistent.json"), std::string::npos);
  EXPECT_EQ(run("bench --suite " + kSuite + " --shard 3/2", &err), 2);
  EXPECT_NE(err.find("--shard"), std::string::npos);
  EXPECT_EQ(run("bench-merge " + (temp_dir() / "none").string() + " --out " + (temp_dir() / "y").string(), &err), 2);
  EXPECT_FALSE(fs::exists(temp_dir() / "x" / "results.csv"));
  // A results folder that cannot be created fails at once, before any run.
  std::ofstream(temp_dir() / "plain-file") << "x";
  EXPECT_EQ(run("bench --suite " + kSuite + " --out " + (temp_dir() / "plain-file" / "sub").string(), &err), 2);
  EXPECT_NE(err.find("--out"), std::string::npos);
}

}  // namespace
