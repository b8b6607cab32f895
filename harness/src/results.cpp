// Records and result files (results.hpp).
#include "mvnplan/harness/results.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "mvnplan/core/atomic_file.hpp"
#include "mvnplan/geometry/error.hpp"
#include "mvnplan/validation/path_file.hpp"
#include "record_fields.hpp"

namespace mvnplan::harness {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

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
  // The fields of the one table (record_fields.hpp); the robust planners' under "robust".
  json j = json::object();
  for (const auto& f : detail::record_fields()) {
    if ((f.outputs & detail::kJsonl) == 0 || (f.robust && !r.robust)) continue;
    json v = f.get(r);
    if (v.is_null() && f.type != detail::FieldType::Real) continue;  // left out: not there
    (f.robust ? j["robust"][f.name] : j[f.name]) = std::move(v);
  }
  return j;
}

RunRecord record_from_json(const json& j) {
  RunRecord r;
  (void)j.at("task");  // every record has one (shards merge by it)
  const json* robust = j.contains("robust") && j.at("robust").is_object() ? &j.at("robust") : nullptr;
  r.robust = robust != nullptr;
  for (const auto& f : detail::record_fields()) {
    if ((f.outputs & detail::kJsonl) == 0) continue;
    const json& from = f.robust ? (robust ? *robust : json::object()) : j;
    if (from.contains(f.name)) f.set(r, from.at(f.name));
  }
  return r;
}

json flat_record(const RunRecord& r) {
  // The fields of the one table (record_fields.hpp) under their results.csv names.
  json out = json::object();
  for (const auto& f : detail::record_fields()) {
    if ((f.outputs & detail::kJsonl) == 0) continue;
    const json v = f.robust && !r.robust ? json(nullptr) : f.get(r);
    if (f.type == detail::FieldType::Pose) {
      const std::string name = f.name;
      out[name + "_x"] = v[0];
      out[name + "_y"] = v[1];
      out[name + "_theta"] = v[2];
    } else {
      out[f.name] = v;
    }
  }
  return out;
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

void write_atomically(const fs::path& path, const std::string& contents) { write_file_atomically(path, contents); }

std::string csv(const std::vector<RunRecord>& records) {
  // The fields of the one table (record_fields.hpp) that results.csv holds, in its order.
  std::vector<const detail::RecordField*> fields;
  for (const auto& f : detail::record_fields()) {
    if ((f.outputs & detail::kCsv) != 0) fields.push_back(&f);
  }
  std::string s;
  for (const auto* f : fields) {
    if (f->type == detail::FieldType::Pose) {
      for (const char* axis : {"_x", "_y", "_theta"}) {
        if (!s.empty()) s.push_back(',');
        s.append(f->name);
        s.append(axis);
      }
      continue;
    }
    if (!s.empty()) s.push_back(',');
    s.append(f->name);
  }
  s.push_back('\n');
  for (const auto& r : records) {
    bool first = true;
    const auto cell = [&](const std::string& text) {
      if (!first) s.push_back(',');
      first = false;
      s.append(csv_field(text));
    };
    for (const auto* f : fields) {
      const json v = f->get(r);
      if (f->type == detail::FieldType::Pose) {
        for (const auto& x : v) cell(format(x.get<double>()));
      } else if (f->type == detail::FieldType::Indices) {
        std::string list;  // pose indices separated by spaces ("0 4 9")
        if (v.is_array()) {
          for (const auto& i : v) {
            if (!list.empty()) list.push_back(' ');
            list.append(std::to_string(i.get<int>()));
          }
        }
        cell(list);
      } else {
        cell(detail::value_text(*f, v));
      }
    }
    s.push_back('\n');
  }
  return s;
}

namespace {

// A planner entry of a log: its name, common properties and runs.
struct LogPlanner {
  std::string name;
  std::vector<std::pair<std::string, std::string>> settings;
  std::vector<const RunRecord*> runs;
};

// The planners of an experiment in suite order; `qualified` names them MAP/qNN/ID and adds the
// map and the query to their common properties (the whole run as one experiment).
std::vector<LogPlanner> log_planners(const RunMeta& meta, const Experiment& e, bool qualified) {
  std::vector<LogPlanner> out;
  for (const auto& id : planner_order(meta, e)) {
    LogPlanner p;
    p.name = qualified ? experiment_name(e) + "/" + id : id;
    p.settings = planner_settings(meta, id);
    if (qualified) {
      p.settings.emplace_back("map", e.map);
      p.settings.emplace_back("query", std::to_string(e.query));
    }
    for (const auto* r : e.runs) {
      if (r->planner == id) p.runs.push_back(r);
    }
    out.push_back(std::move(p));
  }
  return out;
}

// One experiment in OMPL's benchmark log format (ompl::tools::Benchmark::saveResultsToStream;
// docs/bench.md "Results"). OMPL's readers read one experiment per file.
std::string log_text(const RunMeta& meta, const std::string& name, const std::string& setup,
                     const std::vector<LogPlanner>& planners) {
  std::ostringstream s;
  s << "mvnplan version 0.1.0\n";  // "<library> version <x>"
  s << "Experiment " << name << "\n";
  s << "Running on " << (meta.hostname.empty() ? "unknown" : meta.hostname) << "\n";
  s << "Starting at " << meta.date << "\n";
  s << "<<<|\n" << setup << "|>>>\n";
  s << "<<<|\n" << meta.cpu << "\n|>>>\n";
  s << meta.seed << " is the random seed\n";
  s << meta.time_limit_s << " seconds per run\n";
  s << 0 << " MB per run\n";
  s << meta.runs << " runs per planner\n";
  s << meta.total_s << " seconds spent to collect the data\n";
  s << "1 enum type\nstatus";
  for (const char* status : kStatusNames) s << "|" << status;
  s << "\n";
  const auto properties = detail::run_properties();
  s << planners.size() << " planners\n";
  for (const auto& p : planners) {
    s << p.name << "\n";
    s << p.settings.size() << " common properties\n";
    for (const auto& [k, v] : p.settings) s << k << " = " << v << "\n";
    s << properties.size() << " properties for each run\n";
    for (const auto* f : properties) s << detail::property_name(*f) << " " << detail::property_type(*f) << "\n";
    s << p.runs.size() << " runs\n";
    for (const auto* r : p.runs) {
      for (const auto* f : properties) s << detail::value_text(*f, f->get(*r)) << "; ";
      s << "\n";
    }
    bool any_progress = false;
    for (const auto* r : p.runs) any_progress = any_progress || !r->progress.empty();
    if (any_progress) {
      s << "2 progress properties for each run\ntime REAL\nbest cost REAL\n";
      s << p.runs.size() << " runs\n";
      for (const auto* r : p.runs) {
        for (const auto& [t, c] : distinct_times(r->progress)) s << format(t) << "," << format(c) << ",;";
        s << "\n";
      }
    }
    s << ".\n";
  }
  return s.str();
}

// The setup of the whole run: every map with its robot and queries.
std::string run_setup_text(const RunMeta& meta) {
  std::ostringstream s;
  s << "suite " << meta.suite_name << "\n";
  for (const auto& m : meta.maps) {
    s << "map " << m.at("name").get<std::string>() << ": " << m.at("file").get<std::string>() << ", robot "
      << m.at("robot_file").get<std::string>() << "\n";
    const auto& q = m.at("queries");
    for (size_t i = 0; i < q.size(); ++i) {
      s << "query " << i << " " << q[i].at("label").get<std::string>() << ": start " << q[i].at("start").dump()
        << " goal " << q[i].at("goal").dump() << "\n";
    }
  }
  s << "monte carlo " << meta.mc_runs << " runs, seed " << meta.mc_seed << "\n";
  return s.str();
}

}  // namespace

std::string ompl_log(const RunMeta& meta, const std::vector<RunRecord>& records) {
  std::string all;
  for (const auto& e : experiments(records)) {
    all.append(log_text(meta, experiment_name(e), setup_text(meta, e), log_planners(meta, e, false)));
  }
  return all;
}

std::string ompl_run_log(const RunMeta& meta, const std::vector<RunRecord>& records) {
  std::vector<LogPlanner> planners;
  for (const auto& e : experiments(records)) {
    for (auto& p : log_planners(meta, e, true)) planners.push_back(std::move(p));
  }
  return log_text(meta, meta.suite_name.empty() ? "suite" : meta.suite_name, run_setup_text(meta), planners);
}

std::vector<std::pair<std::string, std::string>> ompl_experiment_logs(const RunMeta& meta,
                                                                      const std::vector<RunRecord>& records) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& e : experiments(records)) {
    std::string name = experiment_name(e);
    std::replace(name.begin(), name.end(), '/', '_');
    out.emplace_back("logs/" + name + ".log",
                     log_text(meta, experiment_name(e), setup_text(meta, e), log_planners(meta, e, false)));
  }
  return out;
}

void write_sqlite(const fs::path& target, const RunMeta& meta, const std::vector<RunRecord>& records) {
  // Built in memory, then written by the one atomic writer like every other output file.
  sqlite3* db = nullptr;
  if (sqlite3_open(":memory:", &db) != SQLITE_OK) {
    const std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw geometry::InputError(target.string(), "file", "cannot be created: " + msg);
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
    const auto properties = detail::run_properties();
    for (const auto* p : properties) exec("ALTER TABLE runs ADD " + column(detail::property_name(*p)) + " " + detail::property_type(*p));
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
    for (const auto* p : properties) run_sql += ", " + column(detail::property_name(*p));
    run_sql += ") VALUES (?, ?";
    for (size_t i = 0; i < properties.size(); ++i) run_sql += ", ?";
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
          for (size_t i = 0; i < properties.size(); ++i) {
            const int col = static_cast<int>(i) + 3;
            const json v = properties[i]->get(*r);
            if (v.is_string()) {
              text(insert_run, col, v.get<std::string>());
            } else if (v.is_boolean()) {
              sqlite3_bind_int(insert_run, col, v.get<bool>() ? 1 : 0);
            } else if (v.is_number_integer()) {
              sqlite3_bind_int64(insert_run, col, v.get<sqlite3_int64>());
            } else if (v.is_number()) {
              real(insert_run, col, v.get<double>());
            } else {
              sqlite3_bind_null(insert_run, col);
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
    throw;
  }
  sqlite3_int64 size = 0;
  unsigned char* bytes = sqlite3_serialize(db, "main", &size, 0);
  if (bytes == nullptr) {
    sqlite3_close(db);
    throw geometry::InputError(target.string(), "file", "cannot be serialised");
  }
  const std::string contents(reinterpret_cast<const char*>(bytes), static_cast<size_t>(size));
  sqlite3_free(bytes);
  sqlite3_close(db);
  write_file_atomically(target, contents);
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
  // The one path writer (validation/path_file.hpp), as `mvnplan plan` writes the file.
  validation::PathDoc doc;
  doc.status = r.success || r.status == "solved" || r.status == "invalid" ? "solved" : "no_path";
  for (const auto& p : r.path) doc.poses.push_back({p[0], p[1], p[2]});
  doc.relocalize = r.relocalize;
  if (r.robust && std::isfinite(r.claimed_probability)) {
    validation::Uncertainty u;
    u.probability = r.claimed_probability;
    if (noise.is_object()) {  // the robot file's odometry block; its defaults where it has no key
      u.odometry.sigma_d = noise.value("sigma_d", u.odometry.sigma_d);
      u.odometry.sigma_drift = noise.value("sigma_drift", u.odometry.sigma_drift);
      u.odometry.sigma_rot = noise.value("sigma_rot", u.odometry.sigma_rot);
      if (noise.contains("initial_sigma")) u.odometry.initial_sigma = noise.at("initial_sigma").get<std::array<double, 3>>();
    }
    doc.uncertainty = u;
  }
  auto& st = doc.stats;
  st["planner"] = r.kind;
  st["id"] = r.planner;
  st["map"] = r.map;
  st["query"] = r.query;
  st["query_label"] = r.query_label;
  st["run"] = r.run;
  st["seed"] = r.seed;
  st["bench_status"] = r.status;
  st["valid_exact"] = r.valid_exact;
  st["time_ms"] = number(r.time_total_s * 1000);
  st["length_m"] = number(r.length_m);
  st["rotations"] = r.rotations;
  if (r.robust) {  // under the keys of `mvnplan plan`'s robust path file (app/plan_core.cpp)
    st["requested_probability"] = number(r.requested_probability);
    st["claimed_probability"] = number(r.claimed_probability);
    st["robust"] = {{"intermediate_points", r.intermediate_points},
                    {"risk_nodes", r.risk_nodes},
                    {"replans", r.replans},
                    {"relocalisations_added", r.relocalisations_added},
                    {"drive_splits", r.drive_splits},
                    {"unresolved_tracks", r.unresolved_tracks},
                    {"certified", r.certified},
                    {"certificate", {{"runs", r.certificate_runs}, {"successes", r.certificate_successes},
                                     {"rounds", r.certificate_rounds}}},
                    {"plain", {{"time_ms", number(r.plain_time_s * 1000)}, {"length_m", number(r.plain_length_m)}}},
                    {"waypoints_added", r.waypoints_added},
                    {"certificate_ms", number(r.certificate_s * 1000)}};
  }
  if (!r.contract_path) st["motion"] = "curves sampled densely; not a CONTRACT path (no checker reads it as one)";
  return validation::path_file_json(doc, false, r.contract_path ? validation::kPathFormat : validation::kCurveFormat);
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
  // OMPL's logs: each experiment (map, query) in a file of its own under logs/ (the logs of an
  // earlier run into the same folder go first), and the whole run as one experiment.
  fs::remove_all(dir / "logs", ec);
  fs::create_directories(dir / "logs", ec);
  if (ec) throw geometry::InputError((dir / "logs").string(), "folder", "cannot be created: " + ec.message());
  for (const auto& [name, text] : ompl_experiment_logs(meta, records)) write_atomically(dir / name, text);
  write_atomically(dir / "results.log", ompl_run_log(meta, records));
  write_sqlite(dir / "results.db", meta, records);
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
