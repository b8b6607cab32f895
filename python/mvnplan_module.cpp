// The `mvnplan` Python module (docs/python.md): maps, robots, the configuration-space model,
// every planner of the benchmark registry, the exact check, the Monte Carlo and benchmark
// results, over the project's libraries. The MVN planners run the command line's own code
// (app/core.hpp), so a plan here is the plan `mvnplan plan` writes, and bad input raises
// ValueError (mvnplan.InputError) with the line the command line prints after "mvnplan: ".
// The GIL is released while C++ works (loading, model builds, planning, checks).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core.hpp"
#include "mvnplan/planners/catalog.hpp"
#include "mvnplan/harness/metrics.hpp"
#include "mvnplan/harness/registry.hpp"
#include "mvnplan/registry/registry.hpp"
#include "mvnplan/harness/results.hpp"

namespace py = pybind11;

namespace mvnplan::python {
namespace {

using OrderedJson = nlohmann::ordered_json;
using Json = nlohmann::json;

// ---- values between Python and C++ ----

/// JSON text into Python objects (json.loads reads back exactly the doubles dump() wrote).
py::object from_json_text(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

/// Python data (dicts, lists, numbers, strings) into JSON; TypeError or ValueError for others.
Json to_json_value(const py::handle& value) {
  const py::object text = py::module_::import("json").attr("dumps")(value, py::arg("allow_nan") = false);
  return Json::parse(text.cast<std::string>());
}

std::string type_name(const py::handle& v) { return py::str(py::type::of(v).attr("__name__")).cast<std::string>(); }

/// A str or os.PathLike as the path text (the name messages quote).
std::string path_text(const py::handle& obj, const std::string& what) {
  const py::object p = py::module_::import("os").attr("fspath")(obj);
  if (!py::isinstance<py::str>(p)) throw py::type_error(what + ": expected a str or os.PathLike path, got bytes");
  return p.cast<std::string>();
}

bool is_number(const py::handle& v) {
  return py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v) || py::hasattr(v, "__index__") ||
         py::hasattr(v, "__float__");
}

/// What a command-line value would read: a number as its shortest round-trip decimal (the
/// command line's parser reads back the same double), a bool as 1 or 0, a str as it is.
std::string value_text(const py::handle& v, const std::string& what, bool allow_str) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "1" : "0";
  if (allow_str && py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::int_>(v) || (!py::isinstance<py::float_>(v) && py::hasattr(v, "__index__"))) {
    const py::object i = py::int_(py::reinterpret_borrow<py::object>(v));
    return py::str(i).cast<std::string>();
  }
  if (py::isinstance<py::float_>(v) || py::hasattr(v, "__float__")) {
    return app::shortest(py::float_(py::reinterpret_borrow<py::object>(v)).cast<double>());
  }
  throw py::type_error(what + ": expected a number, got " + type_name(v));
}

double number_arg(const py::handle& v, const std::string& what) {
  if (!is_number(v) || py::isinstance<py::str>(v)) throw py::type_error(what + ": expected a number, got " + type_name(v));
  return py::float_(py::reinterpret_borrow<py::object>(v)).cast<double>();
}

long long integer_arg(const py::handle& v, const std::string& what, long long lo, long long hi) {
  if (py::isinstance<py::bool_>(v) || !(py::isinstance<py::int_>(v) || py::hasattr(v, "__index__"))) {
    throw py::type_error(what + ": expected an int, got " + type_name(v));
  }
  const py::int_ i(py::reinterpret_borrow<py::object>(v));
  if (i < py::int_(lo) || i > py::int_(hi)) {
    throw py::value_error(what + ": " + py::str(static_cast<const py::object&>(i)).cast<std::string>() +
                          " is out of range");
  }
  return i.cast<long long>();
}

/// A pose: (x, y, theta) with theta in radians, or the command line's text "x,y,theta[deg]";
/// checked and wrapped as the command line does (its messages, naming `flag`).
geometry::Pose pose_arg(const py::handle& v, const char* flag) {
  if (py::isinstance<py::str>(v)) return app::parse_pose(v.cast<std::string>(), flag);
  if (!py::isinstance<py::sequence>(v)) {
    throw py::type_error(std::string(flag + 2) + ": expected (x, y, theta), got " + type_name(v));
  }
  const auto seq = py::reinterpret_borrow<py::sequence>(v);
  std::string text;
  for (size_t i = 0; i < seq.size(); ++i) {
    if (i > 0) text.push_back(',');
    text.append(value_text(seq[i], std::string(flag + 2), false));
  }
  return app::parse_pose(text, flag);
}

/// initial_sigma: (sx, sy, stheta) or the command line's "sx,sy,stheta", as that text.
std::string sigma_text(const py::handle& v) {
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (!py::isinstance<py::sequence>(v)) throw py::type_error("initial_sigma: expected (sx, sy, stheta), got " + type_name(v));
  std::string text;
  for (const auto& part : py::reinterpret_borrow<py::sequence>(v)) {
    if (!text.empty()) text.push_back(',');
    text.append(value_text(part, "initial_sigma", false));
  }
  return text;
}

py::list pose_list(const std::vector<geometry::Pose>& poses) {
  py::list out;
  for (const auto& p : poses) out.append(py::make_tuple(p.x, p.y, p.theta));
  return out;
}

// ---- the objects ----

struct Map {
  geometry::Map map;
  double cell_size = 1.0;
};

struct Robot {
  geometry::Robot robot;
};

/// The configuration space of a map and a robot, with the planners' cache built on first use.
struct Model {
  std::shared_ptr<const Map> map;
  std::shared_ptr<const Robot> robot;
  std::string construction;
  cspace::ModelOptions options;
  std::shared_ptr<const cspace::BuiltModel> built;
  double build_ms = 0;

  const planners::ModelCache& cache() {
    std::call_once(cache_once_, [this] { cache_ = std::make_unique<planners::ModelCache>(built->model, built->frame); });
    return *cache_;
  }

 private:
  std::once_flag cache_once_;
  std::unique_ptr<planners::ModelCache> cache_;
};

struct PlanResult {
  std::string planner;
  std::string status;
  geometry::Pose start, goal;
  std::vector<geometry::Pose> poses;
  std::vector<int> relocalize;
  /// The poses are a CONTRACT path (rotations in place and straight forward drives).
  bool contract = true;
  bool reference = false;  ///< the grid lower bound: a length, no path
  std::optional<double> length_m;
  std::optional<int> rotations;
  OrderedJson stats = OrderedJson::object();
  app::PathDoc doc;  ///< what to_json writes
};

std::mutex& ompl_mutex() {
  // OMPL's seed and log level are process-global (baselines.hpp): one OMPL run at a time.
  static std::mutex m;
  return m;
}

// ---- load_map, load_robot, Model ----

std::shared_ptr<Map> load_map(const py::object& path, const py::object& cell_size) {
  app::CommonOptions o;
  o.map = path_text(path, "load_map");
  if (!cell_size.is_none()) o.cell_size = number_arg(cell_size, "cell_size");
  py::gil_scoped_release release;
  return std::make_shared<Map>(Map{app::load_map(o), o.cell_size});
}

std::shared_ptr<Robot> load_robot(const py::object& path) {
  const std::string file = path_text(path, "load_robot");
  py::gil_scoped_release release;
  return std::make_shared<Robot>(Robot{geometry::Robot::load(file)});
}

void check_construction(const std::string& construction) {
  if (construction != "dilation" && construction != "paper") {
    throw geometry::InputError("command line", "--construction",
                               "expected 'dilation' or 'paper', got '" + construction + "'");
  }
}

std::shared_ptr<Model> make_model(const std::shared_ptr<Map>& map, const std::shared_ptr<Robot>& robot,
                                  const py::object& angles, const py::object& resolution,
                                  const std::string& construction, const py::object& max_memory) {
  app::CommonOptions o;
  o.map = map->map.source();
  o.robot = robot->robot.source();
  o.cell_size = map->cell_size;
  o.angles = static_cast<int>(integer_arg(angles, "angles", INT_MIN, INT_MAX));
  if (!resolution.is_none()) o.resolution = number_arg(resolution, "resolution");
  check_construction(construction);
  o.construction = construction;
  if (!max_memory.is_none()) o.max_memory = value_text(max_memory, "max_memory", true);
  app::check_common_options(o);
  auto model = std::make_shared<Model>();
  model->map = map;
  model->robot = robot;
  model->construction = construction;
  model->options = app::model_options(o);
  {
    py::gil_scoped_release release;
    const auto t0 = std::chrono::steady_clock::now();
    model->built = std::make_shared<const cspace::BuiltModel>(cspace::build_model(map->map, robot->robot, model->options));
    model->build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  return model;
}

py::array_t<double> model_boxes(const Model& model) {
  std::vector<std::array<double, 6>> boxes;
  {
    py::gil_scoped_release release;
    app::for_each_cspace_box(*model.built, [&boxes](const std::array<double, 6>& b) { boxes.push_back(b); });
  }
  py::array_t<double> out(std::vector<py::ssize_t>{static_cast<py::ssize_t>(boxes.size()), 6});
  auto view = out.mutable_unchecked<2>();
  for (size_t i = 0; i < boxes.size(); ++i) {
    for (size_t k = 0; k < 6; ++k) view(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(k)) = boxes[i][k];
  }
  return out;
}

// ---- plan ----

bool is_mvn_family(const std::string& planner) {
  return planners::planner_from_name(planner).has_value() || planner == "mvn-robust" || planner == "mvn-robust-paper";
}

std::string known_planners() {
  std::string names;
  for (const auto& e : harness::planner_table()) {
    if (!names.empty()) names.append(", ");
    names.append(e.name);
  }
  return names;
}

void measure_into(PlanResult& r) {
  const harness::PathMetrics m = harness::measure(r.poses, true);
  r.length_m = m.length_m;
  r.rotations = m.rotations;
}

/// mvn, mvn-holonomic, mvn-robust: the command line's plan (core.hpp). Keyword arguments are
/// its flags by their Python names; any other name is a `--param`.
std::shared_ptr<PlanResult> plan_mvn_family(const std::shared_ptr<Map>& map, const std::shared_ptr<Robot>& robot,
                                            const py::object& start_arg, const py::object& goal_arg,
                                            const std::string& planner, const std::shared_ptr<Model>& model,
                                            const py::kwargs& kwargs) {
  app::PlanOptions o;
  o.planner = planner;
  o.common.map = map->map.source();
  o.common.robot = robot->robot.source();
  o.common.cell_size = map->cell_size;
  std::vector<std::string> raw;
  const auto model_key = [&](const std::string& key) {
    if (model) {
      throw py::value_error("plan: " + key + "= cannot be combined with model= (the model was built with its own)");
    }
  };
  for (const auto& [key_handle, value] : kwargs) {
    const std::string key = py::str(key_handle).cast<std::string>();
    if (key == "angles") {
      model_key(key);
      o.common.angles = static_cast<int>(integer_arg(value, "angles", INT_MIN, INT_MAX));
    } else if (key == "resolution") {
      model_key(key);
      if (!value.is_none()) o.common.resolution = number_arg(value, "resolution");
    } else if (key == "construction") {
      model_key(key);
      o.common.construction = py::str(value).cast<std::string>();
      check_construction(o.common.construction);
    } else if (key == "max_memory") {
      model_key(key);
      if (!value.is_none()) o.common.max_memory = value_text(value, "max_memory", true);
    } else if (key == "refine") {
      // Checked by plan_query as `--refine` (1:4, refining planners only).
      const long long levels = integer_arg(value, "refine", -1000, 1000);
      o.refine_levels = static_cast<int>(levels);
    } else if (key == "shortcut") {
      o.shortcut = py::bool_(py::reinterpret_borrow<py::object>(value)).cast<bool>();
    } else if (key == "probability") {
      o.probability = number_arg(value, "probability");
    } else if (key == "sigma_d" || key == "sigma_drift" || key == "sigma_rot") {
      std::optional<double>& field = key == "sigma_d" ? o.noise.sigma_d : key == "sigma_drift" ? o.noise.sigma_drift
                                                                                             : o.noise.sigma_rot;
      if (!value.is_none()) field = number_arg(value, key);
    } else if (key == "initial_sigma") {
      if (value.is_none()) continue;
      o.noise.initial_sigma = sigma_text(value);
    } else if (key == "params") {
      if (!py::isinstance<py::dict>(value)) throw py::type_error("params: expected a dict of name: number");
      for (const auto& [name, v] : py::reinterpret_borrow<py::dict>(value)) {
        const std::string n = py::str(name).cast<std::string>();
        raw.push_back(n + "=" + value_text(v, "--param " + n, true));
      }
    } else {
      raw.push_back(key + "=" + value_text(value, "--param " + key, true));
    }
  }
  // In the command line's order: the parameters, the plan flags, the model flags, the poses.
  o.params = app::parse_params(raw);
  app::check_plan_values(o);
  app::check_common_options(o.common);
  const geometry::Pose start = pose_arg(start_arg, "--start"), goal = pose_arg(goal_arg, "--goal");
  app::PlanRun run;
  {
    py::gil_scoped_release release;
    std::optional<app::GivenModel> given;
    if (model) given = app::GivenModel{model->built, model->options, &model->cache(), model->build_ms};
    run = app::plan_query(o, map->map, robot->robot, start, goal, given ? &*given : nullptr);
  }
  auto r = std::make_shared<PlanResult>();
  r->planner = planner;
  r->status = run.doc.status;
  r->start = start;
  r->goal = goal;
  r->poses = run.doc.poses;
  r->relocalize = run.doc.relocalize;
  r->stats = run.doc.stats;
  r->doc = std::move(run.doc);
  if (r->status == "solved") measure_into(*r);
  return r;
}

/// Every other registry planner (harness/src/registry.cpp): keyword arguments are the keys of
/// its suite configuration (docs/bench.md), besides resolution, time_limit_s and seed.
std::shared_ptr<PlanResult> plan_registry(const std::shared_ptr<Map>& map, const std::shared_ptr<Robot>& robot,
                                          const py::object& start_arg, const py::object& goal_arg,
                                          const std::string& planner, const py::kwargs& kwargs) {
  const harness::PlannerEntry* entry = harness::find_planner(planner);
  if (entry == nullptr) {
    throw geometry::InputError("command line", "--planner",
                               "unknown planner '" + planner + "' (known: " + known_planners() + ")");
  }
  harness::SuiteMap spec;
  spec.name = map->map.name();
  spec.file = map->map.source();
  spec.robot = robot->robot.source();
  spec.cell_size = map->cell_size;
  harness::RunSettings settings;
  py::dict config_keys;
  for (const auto& [key_handle, value] : kwargs) {
    const std::string key = py::str(key_handle).cast<std::string>();
    if (key == "resolution") {
      if (!value.is_none()) spec.resolution = number_arg(value, "resolution");
    } else if (key == "time_limit_s") {
      settings.time_limit_s = number_arg(value, "time_limit_s");
    } else if (key == "seed") {
      settings.seed = static_cast<uint64_t>(integer_arg(value, "seed", 0, LLONG_MAX));
    } else {
      config_keys[key_handle] = value;
    }
  }
  if (spec.resolution && !(std::isfinite(*spec.resolution) && *spec.resolution > 0)) {
    throw geometry::InputError("command line", "--resolution",
                               "must be a positive number of metres per cell, got " + app::shortest(*spec.resolution));
  }
  if (!(settings.time_limit_s > 0 && settings.time_limit_s <= 86400)) {
    throw geometry::InputError("planner settings", planner + ".time_limit_s",
                               "must be a number of seconds in (0, 86400], got " + app::shortest(settings.time_limit_s));
  }
  harness::SuitePlanner config;
  config.id = planner;
  config.planner = planner;
  config.settings = to_json_value(config_keys);
  const std::unique_ptr<harness::BenchPlanner> bench = entry->make(config, "planner settings", planner);
  const harness::Query query{pose_arg(start_arg, "--start"), pose_arg(goal_arg, "--goal"), "python"};
  const harness::PlannerTraits traits = bench->traits();
  harness::RunOutcome out;
  double world_ms = 0;
  {
    py::gil_scoped_release release;
    harness::MapContext context(spec, map->map, robot->robot);
    world_ms = context.world_ms();
    const std::lock_guard<std::mutex> lock(ompl_mutex());
    out = bench->run(context, query, settings);
  }
  auto r = std::make_shared<PlanResult>();
  r->planner = planner;
  r->status = out.status;
  r->start = query.start;
  r->goal = query.goal;
  r->poses = out.poses;
  r->relocalize = out.relocalize;
  r->reference = traits.reference;
  r->contract = out.contract_path && !traits.reference;
  if (r->contract && r->status == "solved") {
    measure_into(*r);
  } else if (r->status == "solved") {
    r->length_m = out.length_m;
    r->rotations = out.rotations;
  }
  OrderedJson& st = r->stats;
  st["planner"] = planner;
  OrderedJson set = OrderedJson::object();
  for (const auto& [k, v] : bench->settings()) set[k] = v;
  st["settings"] = set;
  st["detail"] = out.detail;
  st["time_ms"] = out.time_total_s * 1000;
  st["time_first_ms"] = out.time_first_s * 1000;
  st["time_final_ms"] = out.time_final_s * 1000;
  st["world_ms"] = world_ms;
  st["time_limit_s"] = settings.time_limit_s;
  st["seed"] = settings.seed;
  st["cost"] = out.cost;
  st["ompl_status"] = out.ompl_status;
  if (r->length_m) st["length_m"] = *r->length_m;
  if (r->rotations) st["rotations"] = *r->rotations;
  if (out.cusps) st["cusps"] = *out.cusps;
  if (out.turned_rad) st["turned_rad"] = *out.turned_rad;
  st["valid_exact"] = out.valid_exact_claimed;
  r->doc.status = r->contract && r->status == "solved" ? "solved" : "no_path";
  if (r->doc.status == "solved") r->doc.poses = r->poses;
  r->doc.relocalize = r->relocalize;
  r->doc.stats = st;
  return r;
}

std::shared_ptr<PlanResult> plan(const std::shared_ptr<Map>& map, const std::shared_ptr<Robot>& robot,
                                 const py::object& start, const py::object& goal, const std::string& planner,
                                 const py::object& model_arg, const py::kwargs& kwargs) {
  std::shared_ptr<Model> model;
  if (!model_arg.is_none()) {
    if (!py::isinstance<Model>(model_arg)) throw py::type_error("plan: model must be an mvnplan.Model or None");
    model = model_arg.cast<std::shared_ptr<Model>>();
    if (model->map.get() != map.get() || model->robot.get() != robot.get()) {
      throw py::value_error("plan: the model was built for another map or robot (pass the Map and Robot objects "
                            "the Model was made from)");
    }
  }
  if (is_mvn_family(planner)) return plan_mvn_family(map, robot, start, goal, planner, model, kwargs);
  return plan_registry(map, robot, start, goal, planner, kwargs);
}

std::string result_json(const PlanResult& r, bool reproducible) {
  if (!r.contract) {
    throw py::value_error(r.planner + (r.reference ? " returns a length bound" : " returned curve samples") +
                          ", not an mvnplan-path/1 path (rotations in place and straight forward drives)");
  }
  return app::path_json(r.doc, reproducible);
}

// ---- validate, simulate ----

/// A path argument: a PlanResult, the text of an mvnplan-path/1 file, or a file name.
struct PathSource {
  std::string text;  ///< the contents, or empty: read `name`
  std::string name;  ///< what messages and reports call it
  bool is_file = false;
};

PathSource path_source(const py::handle& path) {
  if (py::isinstance<PlanResult>(path)) return {result_json(path.cast<const PlanResult&>(), false), "plan result", false};
  if (py::isinstance<py::str>(path)) {
    const std::string s = path.cast<std::string>();
    const auto first = s.find_first_not_of(" \t\r\n");
    if (first != std::string::npos && s[first] == '{') return {s, "path_json", false};
  }
  return {"", path_text(path, "path"), true};
}

app::PathDoc read_source(const PathSource& source) {
  return source.is_file ? app::read_path(source.name) : app::parse_path(source.text, source.name);
}

py::object validate(const std::shared_ptr<Map>& map, const std::shared_ptr<Robot>& robot, const py::object& path) {
  const PathSource source = path_source(path);
  std::string text;
  {
    py::gil_scoped_release release;
    const app::PathDoc doc = read_source(source);
    text = app::validate_report(map->map, robot->robot, doc, source.name).json.dump();
  }
  return from_json_text(text);
}

py::object simulate(const std::shared_ptr<Map>& map, const std::shared_ptr<Robot>& robot, const py::object& path,
                    const py::object& runs_arg, const py::object& seed_arg, const py::object& sigma_d,
                    const py::object& sigma_drift, const py::object& sigma_rot, const py::object& initial_sigma) {
  const PathSource source = path_source(path);
  // The range of runs is checked with the command line's message after the path is read, as there.
  const long long runs = integer_arg(runs_arg, "runs", LLONG_MIN, LLONG_MAX);
  if (runs < 0) {
    throw geometry::InputError("command line", "--runs", "must be between 1 and 10000000, got " + std::to_string(runs));
  }
  const long long seed = integer_arg(seed_arg, "seed", LLONG_MIN, LLONG_MAX);
  if (seed < 0) throw geometry::InputError("command line", "--seed", "must not be negative, got " + std::to_string(seed));
  app::NoiseFlags flags;
  if (!sigma_d.is_none()) flags.sigma_d = number_arg(sigma_d, "sigma_d");
  if (!sigma_drift.is_none()) flags.sigma_drift = number_arg(sigma_drift, "sigma_drift");
  if (!sigma_rot.is_none()) flags.sigma_rot = number_arg(sigma_rot, "sigma_rot");
  if (!initial_sigma.is_none()) {
    flags.initial_sigma = sigma_text(initial_sigma);
  }
  std::string text;
  {
    py::gil_scoped_release release;
    const app::PathDoc doc = read_source(source);
    text = app::simulate_report(map->map, robot->robot, doc, source.name, flags, static_cast<uint64_t>(runs),
                                static_cast<uint64_t>(seed))
               .dump();
  }
  return from_json_text(text);
}

// ---- benchmark results ----

py::object load_results(const py::object& folder, bool as_frame) {
  const std::string dir = path_text(folder, "load_results");
  py::object pandas;
  if (as_frame) {
    try {
      pandas = py::module_::import("pandas");
    } catch (const py::error_already_set&) {
      throw py::import_error("load_results(as_frame=True) needs pandas (Debian: python3-pandas)");
    }
  }
  std::string text;
  {
    py::gil_scoped_release release;
    harness::RunMeta meta;
    std::vector<harness::RunRecord> records;
    harness::read_results(dir, meta, records);
    Json rows = Json::array();
    for (const auto& rec : records) rows.push_back(as_frame ? harness::flat_record(rec) : harness::to_json(rec));
    text = rows.dump();
  }
  py::object rows = from_json_text(text);
  if (!as_frame) return rows;
  return pandas.attr("DataFrame")(rows);
}

py::object load_results_meta(const py::object& folder) {
  const std::string dir = path_text(folder, "load_results_meta");
  std::string text;
  {
    py::gil_scoped_release release;
    harness::RunMeta meta;
    std::vector<harness::RunRecord> records;
    harness::read_results(dir, meta, records);
    text = harness::to_json(meta).dump();
  }
  return from_json_text(text);
}

py::list planner_list() {
  py::list out;
  for (const auto& e : harness::planner_table()) {
    py::dict d;
    d["name"] = e.name;
    d["help"] = e.help;
    py::list params;
    const auto planner = planner_registry().make(e.name);
    for (const auto& p : planner->params().params()) {
      py::dict info;
      info["name"] = p.name;
      info["range"] = p.range();
      info["default"] = p.default_value;
      info["help"] = p.help;
      params.append(info);
    }
    d["params"] = params;
    out.append(d);
  }
  return out;
}

std::string number_repr(double v, int digits) {
  std::array<char, 64> buf{};
  std::snprintf(buf.data(), buf.size(), "%.*f", digits, v);
  return buf.data();
}

}  // namespace
}  // namespace mvnplan::python

PYBIND11_MODULE(mvnplan, m) {
  using namespace mvnplan;
  using namespace mvnplan::python;
  m.doc() = "Multivalue-number path planning for non-holonomic robots (Pruski & Rohmer 1997): maps, robots, "
            "the configuration-space model, the planners of the benchmark registry, the exact check, the "
            "Monte Carlo under the odometry noise model, and benchmark results (docs/python.md).";
  m.attr("__version__") = MVNPLAN_VERSION;
  // The command line's message: app::with_flags names the flags.
  static PyObject* const input_error = py::exception<geometry::InputError>(m, "InputError", PyExc_ValueError).ptr();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const geometry::InputError& e) {
      PyErr_SetString(input_error, app::with_flags(e).what());
    }
  });

  py::class_<Map, std::shared_ptr<Map>>(m, "Map", "A map (polygon, ROS map_server or MovingAI), from load_map.")
      .def_property_readonly("source", [](const Map& x) { return x.map.source(); }, "the file as named")
      .def_property_readonly("name", [](const Map& x) { return x.map.name(); })
      .def_property_readonly(
          "bounds",
          [](const Map& x) {
            const auto& b = x.map.bounds();
            return py::make_tuple(b.xmin, b.ymin, b.xmax, b.ymax);
          },
          "(xmin, ymin, xmax, ymax), metres; everything outside is blocked")
      .def_property_readonly(
          "obstacles",
          [](const Map& x) {
            py::list out;
            for (const auto& poly : x.map.obstacles()) {
              py::list ring;
              for (const auto& v : poly) ring.append(py::make_tuple(v.x, v.y));
              out.append(ring);
            }
            return out;
          },
          "counter-clockwise polygons [(x, y), ...] (grid maps: the blocked cells merged into rectangles)")
      .def_property_readonly("resolution", [](const Map& x) { return x.map.native_resolution(); },
                             "metres per cell of a grid map, None for a polygon map")
      .def_property_readonly("is_grid", [](const Map& x) { return x.map.is_grid(); })
      .def_property_readonly("cell_size", [](const Map& x) { return x.cell_size; }, "the cell_size it was loaded with")
      .def("__repr__", [](const Map& x) {
        const auto& b = x.map.bounds();
        return "<mvnplan.Map '" + x.map.name() + "' " + number_repr(b.width(), 2) + " m x " +
               number_repr(b.height(), 2) + " m, " + std::to_string(x.map.obstacles().size()) + " obstacles>";
      });

  py::class_<Robot, std::shared_ptr<Robot>>(m, "Robot", "A robot (mvnplan-robot/1), from load_robot.")
      .def_property_readonly("source", [](const Robot& x) { return x.robot.source(); })
      .def_property_readonly("name", [](const Robot& x) { return x.robot.name(); })
      .def_property_readonly(
          "footprint",
          [](const Robot& x) {
            py::list out;
            for (const auto& v : x.robot.footprint()) out.append(py::make_tuple(v.x, v.y));
            return out;
          },
          "convex, counter-clockwise, in the robot frame (P at the origin, +x forward)")
      .def_property_readonly(
          "odometry",
          [](const Robot& x) {
            const auto& o = x.robot.odometry();
            py::dict d;
            d["sigma_d"] = o.sigma_d;
            d["sigma_drift"] = o.sigma_drift;
            d["sigma_rot"] = o.sigma_rot;
            d["initial_sigma"] = py::make_tuple(o.initial_sigma[0], o.initial_sigma[1], o.initial_sigma[2]);
            return d;
          },
          "the noise model (CONTRACT.md)")
      .def_property_readonly("kinematics",
                             [](const Robot& x) {
                               return x.robot.kinematics().model == geometry::KinematicModel::kHolonomic
                                          ? "holonomic"
                                          : "differential";
                             })
      .def_property_readonly("radius", [](const Robot& x) { return x.robot.radius(); },
                             "largest distance from P to a footprint vertex")
      .def("__repr__", [](const Robot& x) {
        return "<mvnplan.Robot '" + x.robot.name() + "' " + std::to_string(x.robot.footprint().size()) + " vertices>";
      });

  py::class_<Model, std::shared_ptr<Model>>(m, "Model",
                                            "The configuration space of a map and a robot (CONFIG codes), as "
                                            "`mvnplan cspace` builds it. The GIL is released while it builds.")
      .def(py::init(&make_model), py::arg("map").none(false), py::arg("robot").none(false), py::arg("angles") = 64,
           py::arg("resolution") = py::none(), py::arg("construction") = "dilation", py::arg("max_memory") = py::none())
      .def_property_readonly("map", [](const Model& x) { return std::const_pointer_cast<Map>(x.map); })
      .def_property_readonly("robot", [](const Model& x) { return std::const_pointer_cast<Robot>(x.robot); })
      .def_property_readonly("codes", [](const Model& x) { return x.built->model.codes.size(); },
                             "CONFIG codes (after fusion)")
      .def_property_readonly(
          "free_fraction",
          [](const Model& x) {
            return static_cast<double>(x.built->model.stats.free_voxels) /
                   static_cast<double>(x.built->model.space.cell_count());
          },
          "the share of (x cell, y cell, sector) voxels that are free")
      .def_property_readonly("build_ms", [](const Model& x) { return x.build_ms; }, "wall-clock build time")
      .def_property_readonly("angles", [](const Model& x) { return x.built->frame.sectors; }, "orientation sectors")
      .def_property_readonly("resolution", [](const Model& x) { return x.built->grid.resolution; }, "metres per cell")
      .def_property_readonly("grid_side", [](const Model& x) { return x.built->grid.side(); }, "cells per grid side")
      .def_property_readonly("construction", [](const Model& x) { return x.construction; })
      .def("boxes", &model_boxes,
           "The free boxes as an N x 6 array (x0, x1, y0, y1, theta0, theta1): the boxes `mvnplan cspace --dump` "
           "writes, in its order (a box whose heading interval wraps past pi is two rows).")
      .def(
          "statistics",
          [](const Model& x) {
            std::string text;
            {
              py::gil_scoped_release release;
              text = app::cspace_statistics(x.map->map, x.robot->robot, *x.built, x.construction).dump();
            }
            return from_json_text(text);
          },
          "The statistics `mvnplan cspace` prints (mvnplan-cspace-stats/1) as a dict.")
      .def("__repr__", [](const Model& x) {
        return "<mvnplan.Model " + std::to_string(x.built->model.codes.size()) + " codes, " +
               std::to_string(x.built->grid.side()) + "^2 cells x " + std::to_string(x.built->frame.sectors) +
               " sectors, " + number_repr(x.build_ms, 1) + " ms>";
      });

  py::class_<PlanResult, std::shared_ptr<PlanResult>>(m, "PlanResult", "What plan() returns.")
      .def_property_readonly("planner", [](const PlanResult& r) { return r.planner; })
      .def_property_readonly("status", [](const PlanResult& r) { return r.status; },
                             "'solved', 'no_path'; the registry's planners also 'invalid_start', 'invalid_goal', "
                             "'approximate', 'invalid', 'timeout', 'error'")
      .def_property_readonly("solved", [](const PlanResult& r) { return r.status == "solved"; })
      .def_property_readonly("start", [](const PlanResult& r) { return py::make_tuple(r.start.x, r.start.y, r.start.theta); })
      .def_property_readonly("goal", [](const PlanResult& r) { return py::make_tuple(r.goal.x, r.goal.y, r.goal.theta); })
      .def_property_readonly("poses", [](const PlanResult& r) { return pose_list(r.poses); },
                             "[(x, y, theta), ...]: a CONTRACT path, or curve samples (contract False)")
      .def_property_readonly("relocalize", [](const PlanResult& r) { return r.relocalize; })
      .def_property_readonly("contract", [](const PlanResult& r) { return r.contract; },
                             "the poses are rotations in place and straight forward drives (an mvnplan-path/1 path)")
      .def_property_readonly("length_m", [](const PlanResult& r) { return r.length_m; },
                             "P's path length (None without a path)")
      .def_property_readonly("rotations", [](const PlanResult& r) { return r.rotations; },
                             "rotations in place (curves: arcs), None without a path")
      .def_property_readonly("stats", [](const PlanResult& r) { return from_json_text(r.stats.dump()); },
                             "the planner's statistics: for the MVN planners the `stats` of the path file")
      .def("to_json", &result_json, py::arg("reproducible") = false,
           "The mvnplan-path/1 text `mvnplan plan` writes (reproducible=True: as with --reproducible, no "
           "*_ms timings).")
      .def("__repr__", [](const PlanResult& r) {
        std::string text = "<mvnplan.PlanResult " + r.planner + " " + r.status + ", " + std::to_string(r.poses.size()) +
                           " poses";
        if (r.length_m) text += ", " + number_repr(*r.length_m, 2) + " m";
        if (r.rotations) text += ", " + std::to_string(*r.rotations) + " rotations";
        return text + ">";
      });

  m.def("load_map", &load_map, py::arg("path"), py::arg("cell_size") = py::none(),
        "Reads a map: *.json (mvnplan-map/1), *.yaml/*.yml (ROS map_server with its image), *.map (MovingAI; "
        "cell_size metres per cell, default 1). Bad input: mvnplan.InputError (a ValueError), the command line's "
        "message.");
  m.def("load_robot", &load_robot, py::arg("path"), "Reads a robot (mvnplan-robot/1 JSON).");
  m.def("plan", &plan, py::arg("map").none(false), py::arg("robot").none(false), py::arg("start"), py::arg("goal"),
        py::arg("planner") = "turn-points+mvn+refine", py::arg("model") = py::none(),
        "Plans from start to goal. Poses are (x, y, theta) (radians) or the command line's 'x,y,theta[deg]'. mvn, mvn-holonomic, "
        "mvn-robust run `mvnplan plan`'s code: keywords angles, resolution, construction, max_memory (without "
        "model=), refine, shortcut, probability, sigma_d, sigma_drift, sigma_rot, initial_sigma, params={...}; "
        "any other keyword is a planner parameter (--param). The other registry planners (ompl, "
        "grid-lower-bound) take their suite keys (space, algorithm, turning_radius, params={...}, ...; "
        "docs/bench.md) and resolution, time_limit_s (default 1), seed (default 1). The GIL is released while "
        "it plans.");
  m.def("validate", &validate, py::arg("map").none(false), py::arg("robot").none(false), py::arg("path"),
        "The exact check of a path (a PlanResult, mvnplan-path/1 text, or a file name): the report `mvnplan "
        "validate` prints, as a dict ('valid', 'problem', 'length_m', ...).");
  m.def("simulate", &simulate, py::arg("map").none(false), py::arg("robot").none(false), py::arg("path"),
        py::arg("runs") = 1000, py::arg("seed") = 1, py::arg("sigma_d") = py::none(),
        py::arg("sigma_drift") = py::none(), py::arg("sigma_rot") = py::none(), py::arg("initial_sigma") = py::none(),
        "Monte Carlo execution of a path under the odometry noise model: the report `mvnplan simulate` prints, "
        "as a dict ('success_rate', 'wilson95', ...).");
  m.def("load_results", &load_results, py::arg("folder"), py::arg("as_frame") = false,
        "A benchmark results folder (docs/bench.md): its runs.jsonl records as a list of dicts, or with "
        "as_frame=True a pandas DataFrame (start and goal as _x, _y, _theta columns, objects as 'key.subkey').");
  m.def("load_results_meta", &load_results_meta, py::arg("folder"),
        "The meta.json of a results folder (suite, machine, maps, planners) as a dict.");
  m.def("planners", &planner_list, "The planners plan() knows (the benchmark registry), with their parameters.");
}
