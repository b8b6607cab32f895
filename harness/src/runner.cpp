// Running a suite: tasks, shards, worker processes, progress, records (runner.hpp).
#include "mvnplan/harness/runner.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <thread>

#include "mvnplan/baselines/lower_bound.hpp"
#include "mvnplan/core/angle.hpp"
#include "mvnplan/geometry/error.hpp"
#include "mvnplan/harness/metrics.hpp"
#include "mvnplan/validation/exact.hpp"
#include "mvnplan/validation/monte_carlo.hpp"
#include "process.hpp"

namespace mvnplan::harness {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;
using geometry::Pose;

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double read_number(const json& j, const char* key) {
  return j.contains(key) && j.at(key).is_number() ? j.at(key).get<double>() : std::nan("");
}

// ---- a RunOutcome through the isolated child's pipe ----

json robust_to_json(const RobustOutcome& r) {
  return {{"requested", number(r.requested_probability)},
          {"claimed", number(r.claimed_probability)},
          {"certified", r.certified},
          {"relocalisations_added", r.relocalisations_added},
          {"intermediate_points", r.intermediate_points},
          {"waypoints_added", r.waypoints_added},
          {"drive_splits", r.drive_splits},
          {"replans", r.replans},
          {"risk_nodes", r.risk_nodes},
          {"rounds", r.rounds},
          {"unresolved_tracks", r.unresolved_tracks},
          {"certificate_runs", r.certificate_runs},
          {"certificate_successes", r.certificate_successes},
          {"plain_time_s", number(r.plain_time_s)},
          {"plain_length_m", number(r.plain_length_m)},
          {"certificate_s", number(r.certificate_s)}};
}

RobustOutcome robust_from_json(const json& j) {
  RobustOutcome r;
  r.requested_probability = read_number(j, "requested");
  r.claimed_probability = read_number(j, "claimed");
  r.certified = j.at("certified").get<bool>();
  r.relocalisations_added = j.at("relocalisations_added").get<int>();
  r.intermediate_points = j.at("intermediate_points").get<int>();
  r.waypoints_added = j.at("waypoints_added").get<int>();
  r.drive_splits = j.at("drive_splits").get<int>();
  r.replans = j.at("replans").get<int>();
  r.risk_nodes = j.at("risk_nodes").get<int>();
  r.rounds = j.at("rounds").get<int>();
  r.unresolved_tracks = j.at("unresolved_tracks").get<int>();
  r.certificate_runs = j.at("certificate_runs").get<uint64_t>();
  r.certificate_successes = j.at("certificate_successes").get<uint64_t>();
  r.plain_time_s = read_number(j, "plain_time_s");
  r.plain_length_m = read_number(j, "plain_length_m");
  r.certificate_s = read_number(j, "certificate_s");
  return r;
}

std::string outcome_to_text(const RunOutcome& o, double memory_mib) {
  json j;
  j["status"] = o.status;
  j["detail"] = o.detail;
  json poses = json::array();
  for (const auto& p : o.poses) poses.push_back({p.x, p.y, p.theta});
  j["poses"] = poses;
  j["relocalize"] = o.relocalize;
  if (o.robust) j["robust"] = robust_to_json(*o.robust);
  j["contract"] = o.contract_path;
  j["valid"] = o.valid_exact_claimed;
  j["first"] = number(o.time_first_s);
  j["final"] = number(o.time_final_s);
  j["total"] = number(o.time_total_s);
  json progress = json::array();
  for (const auto& [t, c] : o.progress) progress.push_back({number(t), number(c)});
  j["progress"] = progress;
  if (o.length_m) j["length"] = number(*o.length_m);
  if (o.cusps) j["cusps"] = *o.cusps;
  if (o.rotations) j["rotations"] = *o.rotations;
  if (o.turned_rad) j["turned"] = number(*o.turned_rad);
  j["cost"] = number(o.cost);
  j["ompl_status"] = o.ompl_status;
  j["model_ms"] = o.model_ms;
  j["memory"] = number(memory_mib);
  return j.dump();
}

RunOutcome outcome_from_text(const std::string& text, double& memory_mib) {
  const json j = json::parse(text);
  RunOutcome o;
  o.status = j.at("status").get<std::string>();
  o.detail = j.at("detail").get<std::string>();
  for (const auto& p : j.at("poses")) o.poses.push_back({p[0].get<double>(), p[1].get<double>(), p[2].get<double>()});
  o.relocalize = j.at("relocalize").get<std::vector<int>>();
  if (j.contains("robust")) o.robust = robust_from_json(j.at("robust"));
  o.contract_path = j.at("contract").get<bool>();
  o.valid_exact_claimed = j.at("valid").get<bool>();
  o.time_first_s = read_number(j, "first");
  o.time_final_s = read_number(j, "final");
  o.time_total_s = read_number(j, "total");
  for (const auto& p : j.at("progress")) {
    o.progress.emplace_back(p[0].is_null() ? std::nan("") : p[0].get<double>(),
                            p[1].is_null() ? std::nan("") : p[1].get<double>());
  }
  if (j.contains("length")) o.length_m = read_number(j, "length");
  if (j.contains("cusps")) o.cusps = j.at("cusps").get<int>();
  if (j.contains("rotations")) o.rotations = j.at("rotations").get<int>();
  if (j.contains("turned")) o.turned_rad = read_number(j, "turned");
  o.cost = read_number(j, "cost");
  o.ompl_status = j.at("ompl_status").get<int>();
  o.model_ms = j.at("model_ms").get<double>();
  memory_mib = read_number(j, "memory");
  return o;
}

// ---- queries ----

/// Free with a margin: the exact footprint is free and the clearance field's covering circles
/// have at least `margin` to spare.
bool comfortable(const baselines::BaselineWorld& world, const Pose& p, double margin) {
  return world.checker().slack(p) > margin && world.exact().pose_free(p);
}

std::optional<Pose> free_heading(const baselines::BaselineWorld& world, double x, double y, double direction,
                                 double margin) {
  constexpr int kHeadings = 64;
  for (int k = 0; k <= kHeadings / 2; ++k) {
    for (int sign : {1, -1}) {
      if (k == 0 && sign < 0) continue;
      const Pose p{x, y, wrap_angle(direction + sign * k * 2 * std::numbers::pi / kHeadings)};
      if (comfortable(world, p, margin)) return p;
    }
  }
  return std::nullopt;
}

// ---- tasks ----

struct Task {
  uint64_t index = 0;
  size_t map = 0, query = 0, planner = 0;
  int run = 0;
};

struct Worker {
  pid_t pid = -1;
  int to = -1, from = -1;  // pipes: tasks to the worker, records from it
  std::string buffer;
  std::optional<size_t> busy;  // task position being run
  std::chrono::steady_clock::time_point given{};  // when it was handed the task
};

std::string describe_duration(double s) {
  char buf[64];
  if (!std::isfinite(s)) return "?";
  const long t = std::lround(s);
  if (t >= 3600) {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  } else if (t >= 60) {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lds", t);
  }
  return buf;
}

/// The progress line. Its estimate of the time left sums, over the runs not done yet, the mean
/// time of the runs of the same planner done so far (planners differ by orders of magnitude),
/// divided by the workers; a planner with no run done yet counts with the suite's time limit.
class ProgressBar {
 public:
  ProgressBar(const std::vector<size_t>& planner_of_task, size_t planners, int jobs, double time_limit_s, bool enabled)
      : total_(planner_of_task.size()), enabled_(enabled), tty_(::isatty(2) != 0),
        every_(std::max<size_t>(1, planner_of_task.size() / 20)), jobs_(std::max(1, jobs)),
        time_limit_s_(time_limit_s), todo_(planners, 0), sum_s_(planners, 0.0), done_of_(planners, 0) {
    for (size_t p : planner_of_task) ++todo_[p];
  }
  /// A run of planner `planner` finished after `seconds`.
  void record(size_t planner, double seconds) {
    if (planner >= todo_.size()) return;
    if (todo_[planner] > 0) --todo_[planner];
    if (std::isfinite(seconds) && seconds >= 0) {
      sum_s_[planner] += seconds;
      ++done_of_[planner];
    }
  }
  void update(size_t done, const std::string& last) {
    if (!enabled_) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    double work_s = 0;
    for (size_t p = 0; p < todo_.size(); ++p) {
      const double mean = done_of_[p] ? sum_s_[p] / static_cast<double>(done_of_[p]) : time_limit_s_;
      work_s += mean * static_cast<double>(todo_[p]);
    }
    const double left = done ? work_s / jobs_ : std::nan("");
    if (tty_) {
      constexpr int kWidth = 30;
      const int filled = total_ ? static_cast<int>(kWidth * done / total_) : kWidth;
      std::string bar(static_cast<size_t>(filled), '#');
      bar.resize(kWidth, '.');
      std::fprintf(stderr, "\rbench [%s] %zu/%zu %3d%%  %s elapsed, ~%s left  %-40.40s", bar.c_str(), done, total_,
                   total_ ? static_cast<int>(100 * done / total_) : 100, describe_duration(elapsed).c_str(),
                   describe_duration(left).c_str(), last.c_str());
      if (done == total_) std::fputc('\n', stderr);
    } else if (done % every_ == 0 || done == total_) {
      std::fprintf(stderr, "bench: %zu/%zu runs, %s elapsed, ~%s left\n", done, total_,
                   describe_duration(elapsed).c_str(), describe_duration(left).c_str());
    }
    std::fflush(stderr);
  }

 private:
  size_t total_;
  bool enabled_, tty_;
  size_t every_;
  int jobs_;
  double time_limit_s_;
  std::vector<size_t> todo_;
  std::vector<double> sum_s_;
  std::vector<size_t> done_of_;
  Clock::time_point start_ = Clock::now();
};

std::string hostname() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      return (colon == std::string::npos ? line : line.substr(colon + 2)) + ", " +
             std::to_string(std::thread::hardware_concurrency()) + " cores";
    }
  }
  return std::to_string(std::thread::hardware_concurrency()) + " cores";
}

std::string now_text() {
  const std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&t));
  return buf;
}

// Everything a worker needs, built in the parent before the workers fork (shared copy-on-write).
struct Plan {
  const Suite* suite = nullptr;
  std::vector<std::unique_ptr<MapContext>> contexts;
  std::vector<std::vector<Query>> queries;
  std::vector<std::unique_ptr<BenchPlanner>> planners;
  std::vector<Task> tasks;  // of this shard
};

struct WorkerState {
  std::map<size_t, std::unique_ptr<ClearanceIndex>> clearance;
};

RunRecord run_task(Plan& plan, WorkerState& state, const Task& task) {
  const Suite& suite = *plan.suite;
  MapContext& context = *plan.contexts[task.map];
  const Query& query = plan.queries[task.map][task.query];
  const SuitePlanner& config = suite.planners[task.planner];
  const BenchPlanner& planner = *plan.planners[task.planner];
  const PlannerTraits traits = planner.traits();
  RunRecord rec;
  rec.task = task.index;
  rec.map = context.spec().name;
  rec.query = static_cast<int>(task.query);
  rec.query_label = query.label;
  rec.start[0] = query.start.x, rec.start[1] = query.start.y, rec.start[2] = query.start.theta;
  rec.goal[0] = query.goal.x, rec.goal[1] = query.goal.y, rec.goal[2] = query.goal.theta;
  rec.planner = config.id;
  rec.kind = config.planner;
  rec.run = task.run;
  rec.seed = suite.seed + static_cast<uint64_t>(task.run);
  rec.reference = traits.reference;
  const RunSettings settings{.time_limit_s = suite.time_limit_s, .seed = rec.seed};

  RunOutcome outcome;
  try {
    if (traits.uses_model) (void)context.cache();  // built once per worker, outside the run's time and memory
    if (traits.isolate) {
      const auto child = detail::run_isolated(
          [&] {
            const bool reset = detail::reset_peak_rss();
            const double before = detail::rss_mib();
            const RunOutcome o = planner.run(context, query, settings);
            return outcome_to_text(o, reset ? detail::peak_rss_mib() - before : std::nan(""));
          },
          traits.timeout_s > 0 ? traits.timeout_s : suite.time_limit_s + 6.0);
      if (child.status == "ok") {
        outcome = outcome_from_text(child.payload, rec.memory_mib);
      } else {
        outcome.status = child.status;
        outcome.detail = child.detail;
        outcome.ompl_status = static_cast<int>(child.status == "timeout" ? baselines::OmplStatus::Timeout : baselines::OmplStatus::Crash);
      }
    } else {
      const bool reset = detail::reset_peak_rss();
      const double before = detail::rss_mib();
      outcome = planner.run(context, query, settings);
      rec.memory_mib = reset ? detail::peak_rss_mib() - before : std::nan("");
    }
  } catch (const std::exception& e) {
    outcome = RunOutcome{};
    outcome.status = "error";
    outcome.detail = e.what();
  }
  rec.status = outcome.status;
  rec.detail = outcome.detail;
  rec.ompl_status = outcome.ompl_status;
  rec.time_first_s = outcome.time_first_s;
  rec.time_final_s = outcome.time_final_s;
  rec.time_total_s = outcome.time_total_s;
  rec.model_ms = outcome.model_ms;
  rec.progress = outcome.progress;
  rec.cost = outcome.cost;
  rec.poses = static_cast<int>(outcome.poses.size());
  rec.relocalize = outcome.relocalize;
  rec.contract_path = outcome.contract_path;
  // CONTRACT paths are kept pose for pose; curve samples (Reeds-Shepp, Dubins) every 5 cm or
  // 0.05 rad at most (the planner's own samples are much denser), with both ends.
  for (size_t k = 0; k < outcome.poses.size(); ++k) {
    const Pose& p = outcome.poses[k];
    if (!outcome.contract_path && !rec.path.empty() && k + 1 < outcome.poses.size()) {
      const auto& last = rec.path.back();
      if (std::hypot(p.x - last[0], p.y - last[1]) < 0.05 && std::abs(wrap_angle(p.theta - last[2])) < 0.05) continue;
    }
    rec.path.push_back({p.x, p.y, p.theta});
  }
  if (outcome.robust) {
    const RobustOutcome& r = *outcome.robust;
    rec.robust = true;
    rec.requested_probability = r.requested_probability;
    rec.claimed_probability = r.claimed_probability;
    rec.certified = r.certified;
    rec.relocalisations_added = r.relocalisations_added;
    rec.intermediate_points = r.intermediate_points;
    rec.waypoints_added = r.waypoints_added;
    rec.drive_splits = r.drive_splits;
    rec.replans = r.replans;
    rec.risk_nodes = r.risk_nodes;
    rec.certificate_rounds = r.rounds;
    rec.unresolved_tracks = r.unresolved_tracks;
    rec.certificate_runs = r.certificate_runs;
    rec.certificate_successes = r.certificate_successes;
    rec.plain_time_s = r.plain_time_s;
    rec.plain_length_m = r.plain_length_m;
    rec.certificate_s = r.certificate_s;
  }

  const bool solved = outcome.status == "solved";
  if (traits.reference) {
    rec.success = solved;
    if (outcome.length_m) rec.length_m = *outcome.length_m;
    return rec;
  }
  if (!solved || outcome.poses.empty()) return rec;
  // The exact check, independent of the planner's own.
  const auto& world = context.world();
  if (outcome.contract_path) {
    const auto report = validation::check_path(world.exact(), outcome.poses);
    rec.valid_exact = report.valid;
    if (!report.valid) rec.detail = "exact check: " + report.problem;
  } else {
    rec.valid_exact = outcome.valid_exact_claimed;
  }
  const auto close = [](const Pose& a, const Pose& b) {
    return std::hypot(a.x - b.x, a.y - b.y) <= 1e-6 && std::abs(wrap_angle(a.theta - b.theta)) <= 1e-6;
  };
  if (!close(outcome.poses.front(), query.start) || !close(outcome.poses.back(), query.goal)) {
    rec.valid_exact = false;
    rec.detail = "the path does not join the query's start and goal";
  }
  rec.success = rec.valid_exact;
  if (!rec.success) rec.status = "invalid";
  PathMetrics m = measure(outcome.poses, outcome.contract_path);
  if (outcome.length_m) m.length_m = *outcome.length_m;
  if (outcome.cusps) m.cusps = *outcome.cusps;
  if (outcome.rotations) m.rotations = *outcome.rotations;
  if (outcome.turned_rad) m.turned_rad = *outcome.turned_rad;
  auto& index = state.clearance[task.map];
  if (!index) index = std::make_unique<ClearanceIndex>(context.map(), context.robot());
  measure_clearance(*index, outcome.poses, outcome.contract_path, m);
  rec.length_m = m.length_m;
  rec.rotations = m.rotations;
  rec.turned_rad = m.turned_rad;
  rec.cusps = m.cusps;
  rec.clearance_min_m = m.clearance_min_m;
  rec.clearance_mean_m = m.clearance_mean_m;
  if (rec.success && suite.mc_runs > 0) {
    const auto& noise = context.robot().odometry();
    // Relocalisations (CONTRACT.md `relocalize`) re-draw the pose error from initial_sigma there.
    const auto mc = path_monte_carlo(world.exact(), outcome.poses, outcome.relocalize, outcome.contract_path, noise,
                                     suite.mc_runs, suite.mc_seed);
    rec.mc_runs = mc.runs;
    rec.mc_successes = mc.successes;
    rec.mc_rate = mc.success_rate;
    rec.mc_lo = mc.wilson95[0];
    rec.mc_hi = mc.wilson95[1];
  }
  return rec;
}

bool read_line(int fd, std::string& line) {
  line.clear();
  char c;
  for (;;) {
    const ssize_t n = ::read(fd, &c, 1);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    if (c == '\n') return true;
    line.push_back(c);
  }
}

void write_text(int fd, const std::string& text) {
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<size_t>(n);
  }
}

[[noreturn]] void worker_main(Plan& plan, int in, int out) {
  WorkerState state;
  std::string line;
  while (read_line(in, line)) {
    const size_t position = std::stoul(line);
    RunRecord rec;
    try {
      rec = run_task(plan, state, plan.tasks[position]);
    } catch (const std::exception& e) {
      rec.task = plan.tasks[position].index;
      rec.status = "error";
      rec.detail = e.what();
    }
    write_text(out, std::to_string(position) + " " + to_json(rec).dump() + "\n");
  }
  std::fflush(nullptr);
  ::_exit(0);
}

/// `others`: the pipes of the workers already running, closed in the new one (else it would keep
/// their task pipes open and they would never see the end of their input).
Worker spawn(Plan& plan, const std::vector<Worker>& others) {
  int down[2], up[2];
  if (::pipe(down) != 0 || ::pipe(up) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    ::close(down[1]);
    ::close(up[0]);
    for (const auto& w : others) {
      ::close(w.to);
      ::close(w.from);
    }
    worker_main(plan, down[0], up[1]);
  }
  ::close(down[0]);
  ::close(up[1]);
  Worker w;
  w.pid = pid;
  w.to = down[1];
  w.from = up[0];
  return w;
}

RunRecord placeholder(const Plan& plan, const Task& task, const std::string& status, const std::string& detail) {
  RunRecord r;
  r.task = task.index;
  r.map = plan.contexts[task.map]->spec().name;
  r.query = static_cast<int>(task.query);
  r.planner = plan.suite->planners[task.planner].id;
  r.kind = plan.suite->planners[task.planner].planner;
  r.run = task.run;
  r.seed = plan.suite->seed + static_cast<uint64_t>(task.run);
  r.status = status;
  r.detail = detail;
  r.ompl_status = static_cast<int>(baselines::OmplStatus::Crash);
  return r;
}

}  // namespace

std::vector<Query> make_queries(const MapContext& context) {
  const SuiteMap& spec = context.spec();
  const auto& world = context.world();
  const double margin = world.grid().spec.resolution;
  std::vector<Query> out;
  for (size_t i = 0; i < spec.queries.explicit_queries.size(); ++i) {
    const auto& [s, g] = spec.queries.explicit_queries[i];
    out.push_back({{s.x, s.y, wrap_angle(s.theta)}, {g.x, g.y, wrap_angle(g.theta)}, "explicit " + std::to_string(i)});
  }
  const int wanted = spec.queries.count;
  if (wanted <= 0) return out;
  if (!spec.queries.scen.empty()) {
    const auto lines = geometry::read_scen(spec.queries.scen, context.map());
    const size_t n = lines.size();
    // Lines spread evenly over the file (its buckets grow with the optimal length); a line whose
    // poses are not free with the margin is replaced by the next one.
    std::vector<char> used(n, 0);
    for (int k = 0; k < wanted && n > 0; ++k) {
      for (size_t idx = static_cast<size_t>((k + 0.5) * static_cast<double>(n) / wanted); idx < n; ++idx) {
        if (used[idx]) continue;
        used[idx] = 1;
        const auto& q = lines[idx];
        const double direction = std::atan2(q.goal.y - q.start.y, q.goal.x - q.start.x);
        const auto s = free_heading(world, q.start.x, q.start.y, direction, margin);
        const auto g = s ? free_heading(world, q.goal.x, q.goal.y, direction, margin) : std::nullopt;
        if (!s || !g) continue;
        out.push_back({*s, *g, "scen line " + std::to_string(idx + 1) + " (bucket " + std::to_string(q.bucket) + ")"});
        break;
      }
    }
    return out;
  }
  std::mt19937_64 rng(spec.queries.seed);
  const auto& b = context.map().bounds();
  std::uniform_real_distribution<double> ux(b.xmin, b.xmax), uy(b.ymin, b.ymax),
      ut(-std::numbers::pi, std::numbers::pi);
  const double min_distance = spec.queries.min_separation * std::hypot(b.width(), b.height());
  const auto sample = [&]() -> std::optional<Pose> {
    for (int attempt = 0; attempt < 200000; ++attempt) {
      const Pose p{ux(rng), uy(rng), ut(rng)};
      if (comfortable(world, p, margin)) return p;
    }
    return std::nullopt;
  };
  for (int k = 0; k < wanted; ++k) {
    for (int attempt = 0; attempt < 200; ++attempt) {
      const auto s = sample();
      const auto g = s ? sample() : std::nullopt;
      if (!s || !g) return out;
      if (std::hypot(g->x - s->x, g->y - s->y) < min_distance) continue;
      out.push_back({*s, *g, "generated " + std::to_string(k)});
      break;
    }
  }
  return out;
}

std::vector<RunRecord> run_suite(const Suite& suite, const BenchOptions& options) {
  if (options.shard_count < 1 || options.shard_index < 1 || options.shard_index > options.shard_count) {
    throw geometry::InputError("command line", "shard", "must be i/n with 1 <= i <= n");
  }
  {
    // The results folder first, so a bad one fails before the runs rather than after them.
    std::error_code ec;
    std::filesystem::create_directories(options.out, ec);
    if (ec || !std::filesystem::is_directory(options.out)) {
      throw geometry::InputError(options.out.string(), "results folder", "cannot be created");
    }
  }
  const auto t_start = Clock::now();
  Plan plan;
  plan.suite = &suite;
  RunMeta meta;
  meta.suite_name = suite.name;
  meta.suite = suite.source;
  meta.hostname = hostname();
  meta.cpu = cpu_model();
  meta.date = now_text();
  meta.time_limit_s = suite.time_limit_s;
  meta.runs = suite.runs;
  meta.seed = suite.seed;
  meta.mc_runs = suite.mc_runs;
  meta.mc_seed = suite.mc_seed;
  meta.shards = {std::to_string(options.shard_index) + "/" + std::to_string(options.shard_count)};
  for (size_t i = 0; i < suite.planners.size(); ++i) {
    const auto& config = suite.planners[i];
    plan.planners.push_back(find_planner(config.planner)->make(config, suite.file, "planners[" + std::to_string(i) + "]"));
    json settings = json::array();
    for (const auto& [k, v] : plan.planners.back()->settings()) settings.push_back({k, v});
    meta.planners.push_back({{"id", config.id}, {"kind", config.planner}, {"settings", settings},
                             {"reference", plan.planners.back()->traits().reference}});
  }
  for (const auto& spec : suite.maps) {
    if (options.progress) std::fprintf(stderr, "bench: loading %s\n", spec.name.c_str());
    auto map = geometry::Map::load(spec.file, geometry::MapLoadOptions{.cell_size = spec.cell_size});
    auto robot = geometry::Robot::load(spec.robot);
    geometry::check_robot_fits(robot, map);
    plan.contexts.push_back(std::make_unique<MapContext>(spec, std::move(map), std::move(robot)));
    plan.queries.push_back(make_queries(*plan.contexts.back()));
    const auto& ctx = *plan.contexts.back();
    const auto& grid = ctx.world().grid().spec;
    json queries = json::array();
    for (const auto& q : plan.queries.back()) {
      queries.push_back({{"label", q.label}, {"start", {q.start.x, q.start.y, q.start.theta}},
                         {"goal", {q.goal.x, q.goal.y, q.goal.theta}}});
    }
    meta.maps.push_back({{"name", spec.name},
                         {"file", spec.file},
                         {"robot", ctx.robot().name()},
                         {"robot_file", spec.robot},
                         {"cell_size", spec.cell_size},
                         {"resolution", grid.resolution},
                         {"side", grid.side()},
                         {"angles", spec.angles},
                         {"world_ms", ctx.world_ms()},
                         {"lower_bound_applies", baselines::lower_bound_applies(ctx.robot(), grid) ||
                                                     (ctx.map().is_grid() && ctx.map().native_resolution() &&
                                                      std::abs(std::remainder(*ctx.map().native_resolution(),
                                                                              grid.resolution)) < 1e-9 &&
                                                      baselines::inscribed_radius_about_p(ctx.robot()) > 0)},
                         {"queries", queries}});
  }
  // The task list of the whole suite: map-major, so a worker mostly stays on one map.
  uint64_t index = 0;
  for (size_t m = 0; m < suite.maps.size(); ++m) {
    for (size_t q = 0; q < plan.queries[m].size(); ++q) {
      for (size_t p = 0; p < suite.planners.size(); ++p) {
        if (!suite.planners[p].runs_on(suite.maps[m].name, q)) continue;
        const int runs = plan.planners[p]->traits().deterministic ? 1 : suite.runs;
        for (int r = 0; r < runs; ++r, ++index) {
          if (static_cast<int>(index % static_cast<uint64_t>(options.shard_count)) == options.shard_index - 1) {
            plan.tasks.push_back({index, m, q, p, r});
          }
        }
      }
    }
  }
  meta.tasks = index;
  const int jobs = std::max(1, options.jobs > 0 ? options.jobs : static_cast<int>(std::thread::hardware_concurrency()));
  meta.jobs = jobs;

  ::signal(SIGPIPE, SIG_IGN);
  std::vector<RunRecord> records;
  std::vector<Worker> workers;
  size_t next = 0, done = 0;
  std::vector<size_t> planner_of_task;
  for (const auto& t : plan.tasks) planner_of_task.push_back(t.planner);
  ProgressBar bar(planner_of_task, suite.planners.size(), jobs, suite.time_limit_s, options.progress);
  bar.update(0, "");
  const auto give = [&](Worker& w) {
    if (next >= plan.tasks.size()) {
      w.busy.reset();
      return;
    }
    w.busy = next;
    w.given = Clock::now();
    write_text(w.to, std::to_string(next++) + "\n");
  };
  for (int i = 0; i < jobs && static_cast<size_t>(i) < plan.tasks.size(); ++i) {
    workers.push_back(spawn(plan, workers));
    give(workers.back());
  }
  while (done < plan.tasks.size()) {
    std::vector<pollfd> fds;
    for (const auto& w : workers) fds.push_back({w.from, POLLIN, 0});
    if (::poll(fds.data(), fds.size(), 1000) < 0 && errno != EINTR) throw std::runtime_error("poll failed");
    for (size_t i = 0; i < workers.size(); ++i) {
      if (!(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      Worker& w = workers[i];
      char buffer[65536];
      const ssize_t n = ::read(w.from, buffer, sizeof buffer);
      if (n > 0) {
        w.buffer.append(buffer, static_cast<size_t>(n));
        size_t eol;
        while ((eol = w.buffer.find('\n')) != std::string::npos) {
          const std::string line = w.buffer.substr(0, eol);
          w.buffer.erase(0, eol + 1);
          const size_t space = line.find(' ');
          records.push_back(record_from_json(json::parse(line.substr(space + 1))));
          ++done;
          // The whole task's wall time (planning, checks, Monte Carlo) counts for the estimate.
          if (w.busy) bar.record(plan.tasks[*w.busy].planner, std::chrono::duration<double>(Clock::now() - w.given).count());
          bar.update(done, records.back().map + " " + records.back().planner + " " + records.back().status);
          give(w);
        }
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      // The worker died: its task is recorded as crashed and a new worker takes over.
      int status = 0;
      ::waitpid(w.pid, &status, 0);
      ::close(w.to);
      ::close(w.from);
      if (w.busy) {
        records.push_back(placeholder(plan, plan.tasks[*w.busy], "crashed", "the worker process died"));
        ++done;
        bar.record(plan.tasks[*w.busy].planner, std::chrono::duration<double>(Clock::now() - w.given).count());
        bar.update(done, "worker died");
      }
      std::vector<Worker> others;
      for (size_t k = 0; k < workers.size(); ++k) {
        if (k != i) others.push_back(workers[k]);
      }
      w = spawn(plan, others);
      give(w);
    }
  }
  for (auto& w : workers) ::close(w.to);  // end of input: the workers leave
  for (auto& w : workers) {
    int status = 0;
    ::waitpid(w.pid, &status, 0);
    ::close(w.from);
  }
  meta.total_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  write_results(options.out, meta, records);
  return records;
}

}  // namespace mvnplan::harness
