#include "mvnplan/harness/suite.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "mvnplan/geometry/error.hpp"
#include "mvnplan/harness/registry.hpp"

namespace mvnplan::harness {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

struct Reader {
  std::string file;
  [[noreturn]] void fail(const std::string& place, const std::string& problem) const {
    throw geometry::InputError(file, place, problem);
  }
  const json& need(const json& j, const char* key, const std::string& place) const {
    if (!j.contains(key)) fail(place.empty() ? std::string("key '") + key + "'" : place + "." + key, "missing");
    return j.at(key);
  }
  double number(const json& j, const char* key, const std::string& place, double fallback, double lo,
                double hi) const {
    if (!j.contains(key)) return fallback;
    const std::string where = place.empty() ? key : place + "." + key;
    if (!j.at(key).is_number()) fail(where, "must be a number");
    const double v = j.at(key).get<double>();
    if (!std::isfinite(v) || v < lo || v > hi) {
      std::ostringstream s;
      s << "must be in [" << lo << ", " << hi << "], got " << v;
      fail(where, s.str());
    }
    return v;
  }
  std::string text(const json& j, const char* key, const std::string& place, const std::string& fallback) const {
    if (!j.contains(key)) return fallback;
    if (!j.at(key).is_string()) fail(place.empty() ? key : place + "." + key, "must be a string");
    return j.at(key).get<std::string>();
  }
};

geometry::Pose pose_of(const Reader& r, const json& j, const std::string& place) {
  if (!j.is_array() || j.size() != 3) r.fail(place, "must be [x, y, theta]");
  double v[3];
  for (int i = 0; i < 3; ++i) {
    if (!j[i].is_number() || !std::isfinite(j[i].get<double>())) r.fail(place, "must hold finite numbers");
    v[i] = j[i].get<double>();
  }
  return {v[0], v[1], v[2]};
}

}  // namespace

Suite load_suite(const fs::path& file) {
  Reader r{file.string()};
  std::ifstream in(file, std::ios::binary);
  if (!in) r.fail("file", "cannot be read");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    r.fail("JSON", std::string("not valid JSON (") + e.what() + ")");
  }
  if (!j.is_object()) r.fail("top level", "must be an object");
  if (r.text(j, "format", "", "") != "mvnplan-suite/1") r.fail("key 'format'", "must be \"mvnplan-suite/1\"");
  Suite s;
  s.file = file.string();
  s.source = j;
  s.name = r.text(j, "name", "", file.stem().string());
  const fs::path base = file.parent_path() / r.text(j, "base", "", ".");
  const auto resolve = [&](const std::string& p) { return fs::path(p).is_absolute() ? p : (base / p).lexically_normal().string(); };
  s.time_limit_s = r.number(j, "time_limit_s", "", 1.0, 1e-3, 3600);
  s.runs = static_cast<int>(r.number(j, "runs", "", 1, 1, 10000));
  s.seed = static_cast<uint64_t>(r.number(j, "seed", "", 1, 1, 4294967295.0));
  if (j.contains("monte_carlo")) {
    const json& mc = j.at("monte_carlo");
    if (!mc.is_object()) r.fail("monte_carlo", "must be an object");
    s.mc_runs = static_cast<uint64_t>(r.number(mc, "runs", "monte_carlo", 100, 0, 1e7));
    s.mc_seed = static_cast<uint64_t>(r.number(mc, "seed", "monte_carlo", 1, 0, 1e18));
  }
  const std::string robot = r.text(j, "robot", "", "");
  const json& maps = r.need(j, "maps", "");
  if (!maps.is_array() || maps.empty()) r.fail("maps", "must be a non-empty array");
  std::set<std::string> names;
  for (size_t i = 0; i < maps.size(); ++i) {
    const std::string place = "maps[" + std::to_string(i) + "]";
    const json& m = maps[i];
    if (!m.is_object()) r.fail(place, "must be an object");
    SuiteMap sm;
    if (!r.need(m, "map", place).is_string()) r.fail(place + ".map", "must be a string (a map file)");
    sm.file = resolve(m.at("map").get<std::string>());
    sm.name = r.text(m, "name", place, fs::path(sm.file).stem().string());
    if (!names.insert(sm.name).second) r.fail(place + ".name", "duplicate map name '" + sm.name + "'");
    const std::string own_robot = r.text(m, "robot", place, robot);
    if (own_robot.empty()) r.fail(place + ".robot", "no robot (give the suite's \"robot\" or the map's)");
    sm.robot = resolve(own_robot);
    sm.cell_size = r.number(m, "cell_size", place, 1.0, 1e-6, 1e6);
    if (m.contains("resolution")) sm.resolution = r.number(m, "resolution", place, 0.05, 1e-6, 1e6);
    sm.angles = static_cast<int>(r.number(m, "angles", place, 64, 1, 256));
    if (sm.angles & (sm.angles - 1)) r.fail(place + ".angles", "must be a power of two");
    const json& q = r.need(m, "queries", place);
    const std::string qplace = place + ".queries";
    if (!q.is_object()) r.fail(qplace, "must be an object");
    if (q.contains("scen")) sm.queries.scen = resolve(r.text(q, "scen", qplace, ""));
    sm.queries.count = static_cast<int>(r.number(q, "count", qplace, 5, 0, 100000));
    sm.queries.seed = static_cast<uint64_t>(r.number(q, "seed", qplace, 1, 0, 1e18));
    sm.queries.min_separation = r.number(q, "min_separation", qplace, 0.3, 0, 1);
    if (q.contains("poses")) {
      const json& list = q.at("poses");
      if (!list.is_array()) r.fail(qplace + ".poses", "must be an array of [start, goal] pairs");
      for (size_t k = 0; k < list.size(); ++k) {
        const std::string pp = qplace + ".poses[" + std::to_string(k) + "]";
        if (!list[k].is_array() || list[k].size() != 2) r.fail(pp, "must be [[x, y, theta], [x, y, theta]]");
        sm.queries.explicit_queries.emplace_back(pose_of(r, list[k][0], pp + "[0]"), pose_of(r, list[k][1], pp + "[1]"));
      }
    }
    s.maps.push_back(std::move(sm));
  }
  const json& planners = r.need(j, "planners", "");
  if (!planners.is_array() || planners.empty()) r.fail("planners", "must be a non-empty array");
  std::set<std::string> ids;
  for (size_t i = 0; i < planners.size(); ++i) {
    const std::string place = "planners[" + std::to_string(i) + "]";
    const json& p = planners[i];
    if (!p.is_object()) r.fail(place, "must be an object");
    SuitePlanner sp;
    sp.planner = r.text(p, "planner", place, "");
    if (sp.planner.empty()) r.fail(place + ".planner", "missing");
    const PlannerEntry* entry = find_planner(sp.planner);
    if (!entry) {
      std::string known;
      for (const auto& e : planner_table()) known += (known.empty() ? "" : ", ") + e.name;
      r.fail(place + ".planner", "unknown planner '" + sp.planner + "' (known: " + known + ")");
    }
    sp.id = r.text(p, "id", place, sp.planner);
    if (sp.id.empty() || sp.id.find_first_of(" ;,\n\t\"") != std::string::npos) {
      r.fail(place + ".id", "must be a non-empty name without spaces, ';', ',' or quotes");
    }
    if (!ids.insert(sp.id).second) r.fail(place + ".id", "duplicate planner id '" + sp.id + "'");
    if (p.contains("maps")) {
      const json& only = p.at("maps");
      if (!only.is_array() || only.empty()) r.fail(place + ".maps", "must be a non-empty array of map names");
      for (const auto& name : only) {
        if (!name.is_string() || !names.count(name.get<std::string>())) {
          r.fail(place + ".maps", "must name maps of this suite, got " + name.dump());
        }
        sp.only_maps.push_back(name.get<std::string>());
      }
    }
    sp.max_queries = static_cast<int>(r.number(p, "queries", place, 0, 1, 100000));
    sp.settings = p;
    (void)entry->make(sp, s.file, place);  // checks the settings now
    s.planners.push_back(std::move(sp));
  }
  return s;
}

}  // namespace mvnplan::harness
