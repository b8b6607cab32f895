// Records and result files (results.hpp).
#include "mvnplan/harness/results.hpp"

#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "mvnplan/geometry/error.hpp"

namespace mvnplan::harness {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double read_number(const json& j, const char* key) {
  return j.contains(key) && j.at(key).is_number() ? j.at(key).get<double>() : kNaN;
}

std::string format(double v) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += (c == '"') ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return out + "\"";
}

// The run properties of the benchmark log and the runs table, in order (OMPL's names where OMPL
// has one: time, solved, status, memory, "solution length", "solution clearance").
struct Property {
  const char* name;
  const char* type;
};
const std::vector<Property>& properties() {
  static const std::vector<Property> p = {
      {"time", "REAL"},
      {"solved", "BOOLEAN"},
      {"status", "ENUM"},
      {"memory", "REAL"},
      {"time to first solution", "REAL"},
      {"time to final solution", "REAL"},
      {"solution length", "REAL"},
      {"solution clearance", "REAL"},
      {"mean clearance", "REAL"},
      {"rotations", "INTEGER"},
      {"turned angle", "REAL"},
      {"cusps", "INTEGER"},
      {"valid exact", "BOOLEAN"},
      {"monte carlo success rate", "REAL"},
      {"monte carlo runs", "INTEGER"},
      {"model time", "REAL"},
      {"seed", "INTEGER"},
      {"run status", "VARCHAR(32)"},
      {"claimed probability", "REAL"},
      {"certified", "BOOLEAN"},
      {"relocalisations", "INTEGER"},
      {"intermediate points", "INTEGER"},
  };
  return p;
}

// The OMPL planner status (ompl::base::PlannerStatus) of a record.
int status_code(const RunRecord& r) {
  if (r.ompl_status >= 0) return r.ompl_status;
  if (r.status == "solved") return r.success || r.reference ? 6 : 5;
  if (r.status == "invalid_start") return 1;
  if (r.status == "invalid_goal") return 2;
  if (r.status == "timeout" || r.status == "no_path") return 4;
  if (r.status == "crashed" || r.status == "error") return 7;
  return 8;
}

std::vector<std::string> property_values(const RunRecord& r) {
  return {format(r.time_total_s),
          r.success ? "1" : "0",
          std::to_string(status_code(r)),
          format(r.memory_mib),
          format(r.time_first_s),
          format(r.time_final_s),
          format(r.length_m),
          format(r.clearance_min_m),
          format(r.clearance_mean_m),
          std::to_string(r.rotations),
          format(r.turned_rad),
          std::to_string(r.cusps),
          r.valid_exact ? "1" : "0",
          format(r.mc_rate),
          std::to_string(r.mc_runs),
          format(r.model_ms / 1000),
          std::to_string(r.seed),
          r.status,
          format(r.claimed_probability),
          r.certified ? "1" : "0",
          std::to_string(r.relocalisations_added),
          std::to_string(r.intermediate_points)};
}

const char* kStatusNames[] = {"Unknown status", "Invalid start", "Invalid goal", "Unrecognized goal type", "Timeout",
                              "Approximate solution", "Exact solution", "Crash", "Abort"};

std::string column(const std::string& name) {
  std::string s = name;
  std::replace(s.begin(), s.end(), ' ', '_');
  return s;
}

struct Experiment {
  std::string map;
  int query = 0;
  std::vector<const RunRecord*> runs;
};

std::vector<Experiment> experiments(const std::vector<RunRecord>& records) {
  std::vector<Experiment> out;
  std::map<std::pair<std::string, int>, size_t> where;
  for (const auto& r : records) {
    const auto key = std::make_pair(r.map, r.query);
    auto it = where.find(key);
    if (it == where.end()) {
      it = where.emplace(key, out.size()).first;
      out.push_back({r.map, r.query, {}});
    }
    out[it->second].runs.push_back(&r);
  }
  return out;
}

std::string experiment_name(const Experiment& e) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "q%02d", e.query);
  return e.map + "/" + buf;
}

std::string setup_text(const RunMeta& meta, const Experiment& e) {
  std::ostringstream s;
  s << "suite " << meta.suite_name << "\n";
  for (const auto& m : meta.maps) {
    if (m.at("name") != e.map) continue;
    s << "map " << m.at("file").get<std::string>() << " (cell size " << m.at("cell_size") << ", grid "
      << m.at("resolution") << " m, side " << m.at("side") << ", " << m.at("angles") << " sectors)\n";
    s << "robot " << m.at("robot_file").get<std::string>() << "\n";
    const auto& q = m.at("queries");
    if (static_cast<size_t>(e.query) < q.size()) {
      s << "query " << q[e.query].at("label").get<std::string>() << ": start " << q[e.query].at("start").dump()
        << " goal " << q[e.query].at("goal").dump() << "\n";
    }
  }
  s << "monte carlo " << meta.mc_runs << " runs, seed " << meta.mc_seed << "\n";
  return s.str();
}

std::vector<std::pair<std::string, std::string>> planner_settings(const RunMeta& meta, const std::string& id) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& p : meta.planners) {
    if (p.at("id") != id) continue;
    out.emplace_back("kind", p.at("kind").get<std::string>());
    for (const auto& kv : p.at("settings")) out.emplace_back(kv[0].get<std::string>(), kv[1].get<std::string>());
  }
  return out;
}

std::vector<std::pair<double, double>> distinct_times(const std::vector<std::pair<double, double>>& progress) {
  std::vector<std::pair<double, double>> out;
  for (const auto& p : progress) {
    if (!std::isfinite(p.first)) continue;
    if (!out.empty() && p.first <= out.back().first) {
      out.back().second = std::min(out.back().second, p.second);
      continue;
    }
    out.push_back(p);
  }
  return out;
}

// The planners of an experiment in suite order.
std::vector<std::string> planner_order(const RunMeta& meta, const Experiment& e) {
  std::vector<std::string> out;
  for (const auto& p : meta.planners) {
    const std::string id = p.at("id").get<std::string>();
    for (const auto* r : e.runs) {
      if (r->planner == id) {
        out.push_back(id);
        break;
      }
    }
  }
  return out;
}

void check(int rc, sqlite3* db, const std::string& what) {
  if (rc != SQLITE_OK && rc != SQLITE_DONE && rc != SQLITE_ROW) {
    throw std::runtime_error("sqlite: " + what + ": " + sqlite3_errmsg(db));
  }
}

}  // namespace

json to_json(const RunRecord& r) {
  json progress = json::array();
  for (const auto& [t, c] : r.progress) progress.push_back({number(t), number(c)});
  json j = {{"task", r.task},
          {"map", r.map},
          {"query", r.query},
          {"query_label", r.query_label},
          {"start", {r.start[0], r.start[1], r.start[2]}},
          {"goal", {r.goal[0], r.goal[1], r.goal[2]}},
          {"planner", r.planner},
          {"kind", r.kind},
          {"run", r.run},
          {"seed", r.seed},
          {"status", r.status},
          {"detail", r.detail},
          {"ompl_status", r.ompl_status},
          {"reference", r.reference},
          {"success", r.success},
          {"valid_exact", r.valid_exact},
          {"time_first_s", number(r.time_first_s)},
          {"time_final_s", number(r.time_final_s)},
          {"time_total_s", number(r.time_total_s)},
          {"model_ms", number(r.model_ms)},
          {"length_m", number(r.length_m)},
          {"rotations", r.rotations},
          {"turned_rad", number(r.turned_rad)},
          {"cusps", r.cusps},
          {"poses", r.poses},
          {"clearance_min_m", number(r.clearance_min_m)},
          {"clearance_mean_m", number(r.clearance_mean_m)},
          {"mc_runs", r.mc_runs},
          {"mc_successes", r.mc_successes},
          {"mc_rate", number(r.mc_rate)},
          {"mc_lo", number(r.mc_lo)},
          {"mc_hi", number(r.mc_hi)},
          {"memory_mib", number(r.memory_mib)},
          {"cost", number(r.cost)},
          {"progress", progress}};
  if (!r.relocalize.empty()) j["relocalize"] = r.relocalize;
  if (!r.path.empty()) {
    j["path"] = r.path;
    j["contract"] = r.contract_path;
  }
  if (r.robust) {
    j["robust"] = {{"requested_probability", number(r.requested_probability)},
                   {"claimed_probability", number(r.claimed_probability)},
                   {"certified", r.certified},
                   {"relocalisations_added", r.relocalisations_added},
                   {"intermediate_points", r.intermediate_points},
                   {"waypoints_added", r.waypoints_added},
                   {"drive_splits", r.drive_splits},
                   {"replans", r.replans},
                   {"risk_nodes", r.risk_nodes},
                   {"certificate_rounds", r.certificate_rounds},
                   {"unresolved_tracks", r.unresolved_tracks},
                   {"certificate_runs", r.certificate_runs},
                   {"certificate_successes", r.certificate_successes},
                   {"plain_time_s", number(r.plain_time_s)},
                   {"plain_length_m", number(r.plain_length_m)},
                   {"certificate_s", number(r.certificate_s)}};
  }
  return j;
}

RunRecord record_from_json(const json& j) {
  RunRecord r;
  r.task = j.at("task").get<uint64_t>();
  r.map = j.value("map", "");
  r.query = j.value("query", 0);
  r.query_label = j.value("query_label", "");
  if (j.contains("start")) {
    for (int i = 0; i < 3; ++i) r.start[i] = j.at("start")[i].get<double>(), r.goal[i] = j.at("goal")[i].get<double>();
  }
  r.planner = j.value("planner", "");
  r.kind = j.value("kind", "");
  r.run = j.value("run", 0);
  r.seed = j.value("seed", uint64_t{0});
  r.status = j.value("status", "");
  r.detail = j.value("detail", "");
  r.ompl_status = j.value("ompl_status", -1);
  r.reference = j.value("reference", false);
  r.success = j.value("success", false);
  r.valid_exact = j.value("valid_exact", false);
  r.time_first_s = read_number(j, "time_first_s");
  r.time_final_s = read_number(j, "time_final_s");
  r.time_total_s = read_number(j, "time_total_s");
  r.model_ms = read_number(j, "model_ms");
  if (!std::isfinite(r.model_ms)) r.model_ms = 0;
  r.length_m = read_number(j, "length_m");
  r.rotations = j.value("rotations", 0);
  r.turned_rad = read_number(j, "turned_rad");
  r.cusps = j.value("cusps", 0);
  r.poses = j.value("poses", 0);
  r.clearance_min_m = read_number(j, "clearance_min_m");
  r.clearance_mean_m = read_number(j, "clearance_mean_m");
  r.mc_runs = j.value("mc_runs", uint64_t{0});
  r.mc_successes = j.value("mc_successes", uint64_t{0});
  r.mc_rate = read_number(j, "mc_rate");
  r.mc_lo = read_number(j, "mc_lo");
  r.mc_hi = read_number(j, "mc_hi");
  r.memory_mib = read_number(j, "memory_mib");
  r.cost = read_number(j, "cost");
  if (j.contains("relocalize")) r.relocalize = j.at("relocalize").get<std::vector<int>>();
  if (j.contains("path")) r.path = j.at("path").get<std::vector<std::array<double, 3>>>();
  r.contract_path = j.value("contract", true);
  if (j.contains("robust")) {
    const json& b = j.at("robust");
    r.robust = true;
    r.requested_probability = read_number(b, "requested_probability");
    r.claimed_probability = read_number(b, "claimed_probability");
    r.certified = b.value("certified", false);
    r.relocalisations_added = b.value("relocalisations_added", 0);
    r.intermediate_points = b.value("intermediate_points", 0);
    r.waypoints_added = b.value("waypoints_added", 0);
    r.drive_splits = b.value("drive_splits", 0);
    r.replans = b.value("replans", 0);
    r.risk_nodes = b.value("risk_nodes", 0);
    r.certificate_rounds = b.value("certificate_rounds", 0);
    r.unresolved_tracks = b.value("unresolved_tracks", 0);
    r.certificate_runs = b.value("certificate_runs", uint64_t{0});
    r.certificate_successes = b.value("certificate_successes", uint64_t{0});
    r.plain_time_s = read_number(b, "plain_time_s");
    r.plain_length_m = read_number(b, "plain_length_m");
    r.certificate_s = read_number(b, "certificate_s");
  }
  if (j.contains("progress")) {
    for (const auto& p : j.at("progress")) {
      r.progress.emplace_back(p[0].is_null() ? kNaN : p[0].get<double>(), p[1].is_null() ? kNaN : p[1].get<double>());
    }
  }
  return r;
}

json to_json(const RunMeta& m) {
  return {{"format", "mvnplan-bench-results/1"},
          {"suite_name", m.suite_name},
          {"suite", m.suite},
          {"hostname", m.hostname},
          {"cpu", m.cpu},
          {"date", m.date},
          {"version", m.version},
          {"time_limit_s", m.time_limit_s},
          {"runs", m.runs},
          {"seed", m.seed},
          {"mc_runs", m.mc_runs},
          {"mc_seed", m.mc_seed},
          {"jobs", m.jobs},
          {"total_s", m.total_s},
          {"tasks", m.tasks},
          {"shards", m.shards},
          {"maps", m.maps},
          {"planners", m.planners}};
}

RunMeta meta_from_json(const json& j) {
  RunMeta m;
  m.suite_name = j.at("suite_name").get<std::string>();
  m.suite = j.at("suite");
  m.hostname = j.value("hostname", "");
  m.cpu = j.value("cpu", "");
  m.date = j.value("date", "");
  m.version = j.value("version", "");
  m.time_limit_s = j.value("time_limit_s", 0.0);
  m.runs = j.value("runs", 0);
  m.seed = j.value("seed", uint64_t{0});
  m.mc_runs = j.value("mc_runs", uint64_t{0});
  m.mc_seed = j.value("mc_seed", uint64_t{0});
  m.jobs = j.value("jobs", 1);
  m.total_s = j.value("total_s", 0.0);
  m.tasks = j.value("tasks", uint64_t{0});
  m.shards = j.value("shards", std::vector<std::string>{});
  m.maps = j.at("maps");
  m.planners = j.at("planners");
  return m;
}

void write_atomically(const fs::path& path, const std::string& contents) {
  const fs::path tmp = path.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << contents;
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw geometry::InputError(path.string(), "file", "cannot be written");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw geometry::InputError(path.string(), "file", "cannot be written (rename failed)");
  }
}

/// Pose indices separated by spaces ("0 4 9").
static std::string relocalize_text(const std::vector<int>& relocalize) {
  std::string s;
  for (int i : relocalize) {
    if (!s.empty()) s.push_back(' ');
    s.append(std::to_string(i));
  }
  return s;
}

std::string csv(const std::vector<RunRecord>& records) {
  std::ostringstream s;
  s << "task,map,query,query_label,planner,kind,run,seed,status,success,valid_exact,reference,time_first_s,"
       "time_final_s,time_total_s,model_ms,length_m,rotations,turned_rad,cusps,poses,clearance_min_m,"
       "clearance_mean_m,mc_runs,mc_successes,mc_rate,mc_lo,mc_hi,memory_mib,cost,start_x,start_y,start_theta,"
       "goal_x,goal_y,goal_theta,claimed_probability,certified,relocalize,relocalisations_added,intermediate_points,"
       "waypoints_added,plain_time_s,plain_length_m,detail\n";
  for (const auto& r : records) {
    s << r.task << "," << csv_field(r.map) << "," << r.query << "," << csv_field(r.query_label) << ","
      << csv_field(r.planner) << "," << r.kind << "," << r.run << "," << r.seed << "," << r.status << ","
      << r.success << "," << r.valid_exact << "," << r.reference << "," << format(r.time_first_s) << ","
      << format(r.time_final_s) << "," << format(r.time_total_s) << "," << format(r.model_ms) << ","
      << format(r.length_m) << "," << r.rotations << "," << format(r.turned_rad) << "," << r.cusps << "," << r.poses
      << "," << format(r.clearance_min_m) << "," << format(r.clearance_mean_m) << "," << r.mc_runs << ","
      << r.mc_successes << "," << format(r.mc_rate) << "," << format(r.mc_lo) << "," << format(r.mc_hi) << ","
      << format(r.memory_mib) << "," << format(r.cost) << "," << format(r.start[0]) << "," << format(r.start[1])
      << "," << format(r.start[2]) << "," << format(r.goal[0]) << "," << format(r.goal[1]) << ","
      << format(r.goal[2]) << "," << format(r.claimed_probability) << "," << (r.robust ? (r.certified ? "1" : "0") : "")
      << "," << csv_field(relocalize_text(r.relocalize)) << "," << r.relocalisations_added << ","
      << r.intermediate_points << "," << r.waypoints_added << "," << format(r.plain_time_s) << ","
      << format(r.plain_length_m) << "," << csv_field(r.detail) << "\n";
  }
  return s.str();
}

std::string ompl_log(const RunMeta& meta, const std::vector<RunRecord>& records) {
  // OMPL's benchmark log (ompl::tools::Benchmark::saveResultsToStream), one experiment per
  // (map, query), concatenated; ompl_benchmark_statistics.py reads one experiment per file, so
  // write_results also writes each experiment to logs/.
  std::ostringstream all;
  for (const auto& e : experiments(records)) {
    std::ostringstream s;
    s << "mvnplan version 0.1.0\n";  // "<library> version <x>"
    s << "Experiment " << experiment_name(e) << "\n";
    s << "Running on " << (meta.hostname.empty() ? "unknown" : meta.hostname) << "\n";
    s << "Starting at " << meta.date << "\n";
    s << "<<<|\n" << setup_text(meta, e) << "|>>>\n";
    s << "<<<|\n" << meta.cpu << "\n|>>>\n";
    s << meta.seed << " is the random seed\n";
    s << meta.time_limit_s << " seconds per run\n";
    s << 0 << " MB per run\n";
    s << meta.runs << " runs per planner\n";
    s << meta.total_s << " seconds spent to collect the data\n";
    s << "1 enum type\nstatus";
    for (const char* name : kStatusNames) s << "|" << name;
    s << "\n";
    const auto order = planner_order(meta, e);
    s << order.size() << " planners\n";
    for (const auto& id : order) {
      s << id << "\n";
      const auto settings = planner_settings(meta, id);
      s << settings.size() << " common properties\n";
      for (const auto& [k, v] : settings) s << k << " = " << v << "\n";
      s << properties().size() << " properties for each run\n";
      for (const auto& p : properties()) s << p.name << " " << p.type << "\n";
      std::vector<const RunRecord*> runs;
      for (const auto* r : e.runs) {
        if (r->planner == id) runs.push_back(r);
      }
      s << runs.size() << " runs\n";
      for (const auto* r : runs) {
        for (const auto& v : property_values(*r)) s << v << "; ";
        s << "\n";
      }
      bool any_progress = false;
      for (const auto* r : runs) any_progress = any_progress || !r->progress.empty();
      if (any_progress) {
        s << "2 progress properties for each run\ntime REAL\nbest cost REAL\n";
        s << runs.size() << " runs\n";
        for (const auto* r : runs) {
          for (const auto& [t, c] : distinct_times(r->progress)) s << format(t) << "," << format(c) << ",;";
          s << "\n";
        }
      }
      s << ".\n";
    }
    all << s.str();
  }
  return all.str();
}

void write_sqlite(const fs::path& target, const RunMeta& meta, const std::vector<RunRecord>& records) {
  // Written under a temporary name and renamed at the end, like every other output file.
  std::error_code ec;
  const fs::path file = target.string() + ".tmp" + std::to_string(::getpid());
  fs::remove(file, ec);
  sqlite3* db = nullptr;
  if (sqlite3_open(file.string().c_str(), &db) != SQLITE_OK) {
    const std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw geometry::InputError(file.string(), "file", "cannot be created: " + msg);
  }
  const auto exec = [&](const std::string& sql) { check(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), db, sql); };
  try {
    exec("PRAGMA FOREIGN_KEYS = ON");
    exec("BEGIN");
    // The tables as ompl_benchmark_statistics.py creates them (OMPL 1.5).
    exec(
        "CREATE TABLE experiments (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512), totaltime REAL, "
        "timelimit REAL, memorylimit REAL, runcount INTEGER, version VARCHAR(128), hostname VARCHAR(1024), "
        "cpuinfo TEXT, date DATETIME, seed INTEGER, setup TEXT);"
        "CREATE TABLE plannerConfigs (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512) NOT NULL, "
        "settings TEXT);"
        "CREATE TABLE enums (name VARCHAR(512), value INTEGER, description TEXT, PRIMARY KEY (name, value));"
        "CREATE TABLE runs (id INTEGER PRIMARY KEY AUTOINCREMENT, experimentid INTEGER, plannerid INTEGER, "
        "FOREIGN KEY (experimentid) REFERENCES experiments(id) ON DELETE CASCADE, "
        "FOREIGN KEY (plannerid) REFERENCES plannerConfigs(id) ON DELETE CASCADE);"
        "CREATE TABLE progress (runid INTEGER, time REAL, PRIMARY KEY (runid, time), "
        "FOREIGN KEY (runid) REFERENCES runs(id) ON DELETE CASCADE);");
    for (const auto& p : properties()) exec("ALTER TABLE runs ADD " + column(p.name) + " " + p.type);
    exec("ALTER TABLE progress ADD best_cost REAL");
    for (size_t i = 0; i < std::size(kStatusNames); ++i) {
      exec("INSERT INTO enums VALUES ('status', " + std::to_string(i) + ", '" + kStatusNames[i] + "')");
    }
    sqlite3_stmt* insert_experiment = nullptr;
    sqlite3_stmt* find_config = nullptr;
    sqlite3_stmt* insert_config = nullptr;
    sqlite3_stmt* insert_run = nullptr;
    sqlite3_stmt* insert_progress = nullptr;
    std::string run_sql = "INSERT INTO runs (experimentid, plannerid";
    for (const auto& p : properties()) run_sql += ", " + column(p.name);
    run_sql += ") VALUES (?, ?";
    for (size_t i = 0; i < properties().size(); ++i) run_sql += ", ?";
    run_sql += ")";
    check(sqlite3_prepare_v2(db, "INSERT INTO experiments VALUES (NULL, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)", -1,
                             &insert_experiment, nullptr), db, "prepare");
    check(sqlite3_prepare_v2(db, "SELECT id FROM plannerConfigs WHERE name = ? AND settings = ?", -1, &find_config,
                             nullptr), db, "prepare");
    check(sqlite3_prepare_v2(db, "INSERT INTO plannerConfigs VALUES (NULL, ?, ?)", -1, &insert_config, nullptr), db,
          "prepare");
    check(sqlite3_prepare_v2(db, run_sql.c_str(), -1, &insert_run, nullptr), db, "prepare");
    check(sqlite3_prepare_v2(db, "INSERT OR IGNORE INTO progress (runid, time, best_cost) VALUES (?, ?, ?)", -1,
                             &insert_progress, nullptr), db, "prepare");
    const auto text = [](sqlite3_stmt* st, int i, const std::string& v) {
      sqlite3_bind_text(st, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    };
    const auto real = [](sqlite3_stmt* st, int i, double v) {
      if (std::isfinite(v)) {
        sqlite3_bind_double(st, i, v);
      } else {
        sqlite3_bind_null(st, i);
      }
    };
    const auto step = [&](sqlite3_stmt* st) {
      check(sqlite3_step(st), db, "insert");
      sqlite3_reset(st);
      sqlite3_clear_bindings(st);
    };
    for (const auto& e : experiments(records)) {
      text(insert_experiment, 1, experiment_name(e));
      real(insert_experiment, 2, meta.total_s);
      real(insert_experiment, 3, meta.time_limit_s);
      real(insert_experiment, 4, 0);
      sqlite3_bind_int(insert_experiment, 5, meta.runs);
      text(insert_experiment, 6, meta.version);
      text(insert_experiment, 7, meta.hostname);
      text(insert_experiment, 8, meta.cpu);
      text(insert_experiment, 9, meta.date);
      sqlite3_bind_int64(insert_experiment, 10, static_cast<sqlite3_int64>(meta.seed));
      text(insert_experiment, 11, setup_text(meta, e));
      step(insert_experiment);
      const sqlite3_int64 experiment = sqlite3_last_insert_rowid(db);
      for (const auto& id : planner_order(meta, e)) {
        std::string settings;
        for (const auto& [k, v] : planner_settings(meta, id)) settings += k + " = " + v + "\n;";
        text(find_config, 1, id);
        text(find_config, 2, settings);
        sqlite3_int64 config = -1;
        if (sqlite3_step(find_config) == SQLITE_ROW) config = sqlite3_column_int64(find_config, 0);
        sqlite3_reset(find_config);
        sqlite3_clear_bindings(find_config);
        if (config < 0) {
          text(insert_config, 1, id);
          text(insert_config, 2, settings);
          step(insert_config);
          config = sqlite3_last_insert_rowid(db);
        }
        for (const auto* r : e.runs) {
          if (r->planner != id) continue;
          sqlite3_bind_int64(insert_run, 1, experiment);
          sqlite3_bind_int64(insert_run, 2, config);
          const auto values = property_values(*r);
          for (size_t i = 0; i < values.size(); ++i) {
            const int col = static_cast<int>(i) + 3;
            if (values[i].empty()) {
              sqlite3_bind_null(insert_run, col);
            } else if (std::string(properties()[i].type).rfind("VARCHAR", 0) == 0) {
              text(insert_run, col, values[i]);
            } else {
              sqlite3_bind_double(insert_run, col, std::stod(values[i]));
            }
          }
          step(insert_run);
          const sqlite3_int64 run = sqlite3_last_insert_rowid(db);
          for (const auto& [t, c] : distinct_times(r->progress)) {
            sqlite3_bind_int64(insert_progress, 1, run);
            real(insert_progress, 2, t);
            real(insert_progress, 3, c);
            step(insert_progress);
          }
        }
      }
    }
    for (auto* st : {insert_experiment, find_config, insert_config, insert_run, insert_progress}) sqlite3_finalize(st);
    exec("COMMIT");
  } catch (...) {
    sqlite3_close(db);
    fs::remove(file, ec);
    throw;
  }
  sqlite3_close(db);
  fs::rename(file, target, ec);
  if (ec) {
    fs::remove(file, ec);
    throw geometry::InputError(target.string(), "file", "cannot be written (rename failed)");
  }
}

namespace {
std::string file_safe(const std::string& name) {
  std::string s = name.empty() ? "_" : name;
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') c = '_';
  }
  return s;
}

/// The robot's odometry block of each map (for the uncertainty of robust path files).
std::map<std::string, json> odometry_by_map(const RunMeta& meta) {
  std::map<std::string, json> out;
  for (const auto& m : meta.maps) {
    if (!m.is_object() || !m.contains("name") || !m.contains("robot_file")) continue;
    std::ifstream in(m.at("robot_file").get<std::string>());
    if (!in) continue;
    try {
      const json robot = json::parse(in);
      if (robot.contains("odometry")) out[m.at("name").get<std::string>()] = robot.at("odometry");
    } catch (const json::exception&) {
      // The robot file changed since the run: its path files carry no noise model.
    }
  }
  return out;
}
}  // namespace

std::string path_file_name(const RunRecord& r) {
  if (r.path.empty()) return {};
  return "paths/" + file_safe(r.map) + "/" + file_safe(r.planner) + "/q" + std::to_string(r.query) + "-r" +
         std::to_string(r.run) + ".json";
}

std::string path_file_text(const RunRecord& r, const json& noise) {
  json doc = json::object();
  doc["format"] = r.contract_path ? "mvnplan-path/1" : "mvnplan-curve/1";
  doc["status"] = r.success || r.status == "solved" || r.status == "invalid" ? "solved" : "no_path";
  doc["poses"] = r.path;
  if (!r.relocalize.empty()) doc["relocalize"] = r.relocalize;
  if (r.robust && std::isfinite(r.claimed_probability)) {
    json u = {{"probability", r.claimed_probability}};
    if (noise.is_object()) {
      for (const char* key : {"sigma_d", "sigma_drift", "sigma_rot", "initial_sigma"}) {
        if (noise.contains(key)) u[key] = noise.at(key);
      }
    }
    doc["uncertainty"] = u;
  }
  doc["stats"] = {{"planner", r.kind},
                  {"id", r.planner},
                  {"map", r.map},
                  {"query", r.query},
                  {"query_label", r.query_label},
                  {"run", r.run},
                  {"seed", r.seed},
                  {"bench_status", r.status},
                  {"valid_exact", r.valid_exact},
                  {"time_ms", number(r.time_total_s * 1000)},
                  {"length_m", number(r.length_m)},
                  {"rotations", r.rotations}};
  if (!r.contract_path) {
    doc["stats"]["motion"] = "curves sampled densely; not a CONTRACT path (no checker reads it as one)";
  }
  return doc.dump() + "\n";
}

void write_results(const fs::path& dir, const RunMeta& meta, std::vector<RunRecord> records) {
  std::sort(records.begin(), records.end(), [](const RunRecord& a, const RunRecord& b) { return a.task < b.task; });
  std::error_code ec;
  fs::create_directories(dir / "logs", ec);
  if (ec) throw geometry::InputError(dir.string(), "folder", "cannot be created: " + ec.message());
  // Every run's path, as its own file (the same file `mvnplan plan` would write); the paths of
  // an earlier run into the same folder go first.
  fs::remove_all(dir / "paths", ec);
  const auto noise = odometry_by_map(meta);
  for (const auto& r : records) {
    const std::string name = path_file_name(r);
    if (name.empty()) continue;
    const fs::path file = dir / name;
    fs::create_directories(file.parent_path(), ec);
    if (ec) throw geometry::InputError(file.parent_path().string(), "folder", "cannot be created: " + ec.message());
    const auto it = noise.find(r.map);
    write_atomically(file, path_file_text(r, it == noise.end() ? json() : it->second));
  }
  std::string lines;
  for (const auto& r : records) lines += to_json(r).dump() + "\n";
  write_atomically(dir / "runs.jsonl", lines);
  write_atomically(dir / "results.csv", csv(records));
  write_atomically(dir / "results.log", ompl_log(meta, records));
  for (const auto& e : experiments(records)) {
    std::vector<RunRecord> part;
    for (const auto* r : e.runs) part.push_back(*r);
    std::string name = experiment_name(e);
    std::replace(name.begin(), name.end(), '/', '_');
    write_atomically(dir / "logs" / (name + ".log"), ompl_log(meta, part));
  }
  const fs::path db_tmp = dir / ("results.db.tmp" + std::to_string(::getpid()));
  write_sqlite(db_tmp, meta, records);
  fs::rename(db_tmp, dir / "results.db", ec);
  if (ec) throw geometry::InputError((dir / "results.db").string(), "file", "cannot be written");
  write_atomically(dir / "meta.json", to_json(meta).dump(1) + "\n");
}

void read_results(const fs::path& dir, RunMeta& meta, std::vector<RunRecord>& records) {
  const fs::path meta_file = dir / "meta.json", runs_file = dir / "runs.jsonl";
  std::ifstream in(meta_file);
  if (!in) throw geometry::InputError(meta_file.string(), "file", "cannot be read (not a results folder?)");
  try {
    meta = meta_from_json(json::parse(in));
  } catch (const json::exception& e) {
    throw geometry::InputError(meta_file.string(), "JSON", e.what());
  }
  std::ifstream runs(runs_file);
  if (!runs) throw geometry::InputError(runs_file.string(), "file", "cannot be read");
  std::string line;
  int n = 0;
  while (std::getline(runs, line)) {
    ++n;
    if (line.empty()) continue;
    try {
      records.push_back(record_from_json(json::parse(line)));
    } catch (const json::exception& e) {
      throw geometry::InputError(runs_file.string(), "line " + std::to_string(n), e.what());
    }
  }
}

void merge_results(const std::vector<fs::path>& parts, const fs::path& out, bool allow_partial) {
  if (parts.empty()) throw geometry::InputError("command line", "shard folders", "none given");
  RunMeta merged;
  std::vector<RunRecord> records;
  std::set<uint64_t> seen;
  double total = 0;
  for (size_t i = 0; i < parts.size(); ++i) {
    RunMeta meta;
    std::vector<RunRecord> part;
    read_results(parts[i], meta, part);
    if (i == 0) {
      merged = meta;
      merged.shards.clear();
    } else if (meta.suite != merged.suite || meta.tasks != merged.tasks) {
      throw geometry::InputError((parts[i] / "meta.json").string(), "suite",
                                 "not the same suite as " + (parts[0] / "meta.json").string());
    }
    for (const auto& s : meta.shards) merged.shards.push_back(s);
    total += meta.total_s;
    for (auto& r : part) {
      if (!seen.insert(r.task).second) {
        throw geometry::InputError((parts[i] / "runs.jsonl").string(), "task " + std::to_string(r.task),
                                   "appears in two shards");
      }
      records.push_back(std::move(r));
    }
  }
  if (!allow_partial && seen.size() != merged.tasks) {
    throw geometry::InputError("command line", "shard folders",
                               std::to_string(merged.tasks - seen.size()) + " of " + std::to_string(merged.tasks) +
                                   " tasks missing (a shard not given?)");
  }
  merged.total_s = total;
  write_results(out, merged, std::move(records));
}

}  // namespace mvnplan::harness
