// `mvnplan bench`, `mvnplan bench-merge`, `mvnplan bench-report`: planner comparisons on a
// suite (docs/bench.md), their shards merged, and the report (docs/results/, docs/performance.md).
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "commands.hpp"
#include "mvnplan/geometry/error.hpp"
#include "mvnplan/harness/registry.hpp"
#include "mvnplan/harness/report.hpp"
#include "mvnplan/registry/registry.hpp"
#include "mvnplan/harness/verify.hpp"
#include "mvnplan/harness/runner.hpp"
#include "mvnplan/harness/suite.hpp"

namespace mvnplan::app {
namespace {

struct BenchVerbs {
  CLI::App* bench = nullptr;
  CLI::App* merge = nullptr;
  CLI::App* report = nullptr;
  CLI::App* planners = nullptr;
  std::string suite, shard = "1/1", out = "bench-results";
  int jobs = 0;
  bool quiet = false;
  std::vector<std::string> parts;
  std::string merge_out;
  bool allow_partial = false;
  std::string results, report_out = "docs/results", performance, command, checker;
  bool verify = false;
};

BenchVerbs& verbs() {
  static BenchVerbs v;
  return v;
}

std::pair<int, int> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  try {
    if (slash != std::string::npos) {
      size_t a = 0, b = 0;
      const int i = std::stoi(text.substr(0, slash), &a);
      const int n = std::stoi(text.substr(slash + 1), &b);
      if (a == slash && b == text.size() - slash - 1 && n >= 1 && i >= 1 && i <= n) return {i, n};
    }
  } catch (const std::exception&) {
  }
  throw geometry::InputError("command line", "--shard", "expected i/n with 1 <= i <= n, got '" + text + "'");
}

}  // namespace

void register_bench(CLI::App& cli) {
  BenchVerbs& v = verbs();
  v.bench = cli.add_subcommand("bench", "run a planner comparison suite (docs/bench.md)");
  v.bench->add_option("--suite", v.suite, "suite file (mvnplan-suite/1 JSON)")->required();
  v.bench->add_option("--shard", v.shard, "run only shard i of n (tasks i-1, i-1+n, ...), e.g. 2/8")
      ->capture_default_str();
  v.bench->add_option("--out", v.out, "results folder (CSV, SQLite, OMPL logs, runs.jsonl)")->capture_default_str();
  v.bench->add_option("--jobs", v.jobs, "worker processes (0: every core)")->capture_default_str();
  v.bench->add_flag("--quiet", v.quiet, "no progress on stderr");

  v.planners = cli.add_subcommand("planners", "list the planners (for plan --planner and suites) with their parameters");

  v.merge = cli.add_subcommand("bench-merge", "merge the results folders of a suite's shards into one");
  v.merge->add_option("parts", v.parts, "results folders of the shards")->required();
  v.merge->add_option("--out", v.merge_out, "merged results folder")->required();
  v.merge->add_flag("--allow-partial", v.allow_partial, "merge even when some tasks are in no shard");

  v.report = cli.add_subcommand("bench-report", "write docs/results/ and the tables of docs/performance.md");
  v.report->add_option("--results", v.results, "a results folder of mvnplan bench or bench-merge")->required();
  v.report->add_option("--out", v.report_out, "report folder")->capture_default_str();
  v.report->add_option("--performance", v.performance, "docs/performance.md to update (its generated section)");
  v.report->add_option("--command", v.command, "the command line that produced the results (stated in the report)");
  v.report->add_flag("--verify", v.verify,
                     "run every path of the results through the independent checker and report disagreements");
  v.report->add_option("--checker", v.checker, "the independent checker (default: tools/check_path.py of this source tree)");
}

std::optional<int> run_bench_if_selected() {
  BenchVerbs& v = verbs();
  if (v.planners && v.planners->parsed()) {
    // Every planner of the registry with its declared parameters: name=range (default) help.
    for (const auto& e : planner_registry().entries()) {
      std::printf("%s\n  %s\n", e.name.c_str(), e.summary.c_str());
      const auto planner = e.make();
      for (const auto& p : planner->params().params()) {
        std::printf("    --param %s=%s (default %s)  %s\n", p.name.c_str(), p.range().c_str(), p.default_value.c_str(),
                    p.help.c_str());
      }
      if (!planner->params().passthrough_help().empty()) {
        std::printf("    --param NAME=VALUE  %s\n", planner->params().passthrough_help().c_str());
      }
    }
    return 0;
  }
  if (v.bench && v.bench->parsed()) {
    const auto [index, count] = parse_shard(v.shard);
    if (v.jobs < 0 || v.jobs > 1024) throw geometry::InputError("command line", "--jobs", "must be 0 to 1024");
    const harness::Suite suite = harness::load_suite(v.suite);
    harness::BenchOptions options{
        .shard_index = index, .shard_count = count, .jobs = v.jobs, .out = v.out, .progress = !v.quiet};
    const auto records = harness::run_suite(suite, options);
    size_t ok = 0;
    for (const auto& r : records) ok += r.success;
    std::printf("mvnplan bench: %zu runs (%zu successful) -> %s\n", records.size(), ok, v.out.c_str());
    return 0;
  }
  if (v.merge && v.merge->parsed()) {
    std::vector<std::filesystem::path> parts(v.parts.begin(), v.parts.end());
    harness::merge_results(parts, v.merge_out, v.allow_partial);
    std::printf("mvnplan bench-merge: %zu shards -> %s\n", parts.size(), v.merge_out.c_str());
    return 0;
  }
  if (v.report && v.report->parsed()) {
    const auto verified = harness::write_report(
        {.results = v.results, .out_dir = v.report_out, .performance_md = v.performance, .command = v.command,
         .verify = v.verify, .checker = v.checker.empty() ? harness::default_checker() : std::filesystem::path(v.checker)});
    if (verified) {
      std::printf("bench-report --verify: %zu paths checked, %zu agree, %zu disagree\n", verified->checked,
                  verified->agreed, verified->disagreements.size());
    }
    std::printf("mvnplan bench-report: %s\n", v.report_out.c_str());
    return 0;
  }
  return std::nullopt;
}

}  // namespace mvnplan::app
