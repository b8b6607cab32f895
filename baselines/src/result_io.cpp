// BaselineResult <-> JSON (the isolated child's message to its parent) and the CONTRACT.md path
// file of a turn_in_place result.
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "mvnplan/baselines/baselines.hpp"
#include "mvnplan/validation/path_file.hpp"

namespace mvnplan::baselines {

namespace {

using nlohmann::json;

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

double read_number(const json& j, const char* key) {
  const json& v = j.at(key);
  if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
  return v.get<double>();
}

}  // namespace

std::string to_json(const BaselineResult& r) {
  json j;
  j["space"] = r.space;
  j["planner"] = r.planner;
  j["status"] = r.status;
  j["ompl_status"] = static_cast<int>(r.ompl_status);
  j["detail"] = r.detail;
  j["solved"] = r.solved;
  j["exact"] = r.exact;
  j["valid_exact"] = r.valid_exact;
  j["check_problem"] = r.check_problem;
  j["time_setup_s"] = number(r.time_setup_s);
  j["time_to_first_s"] = number(r.time_to_first_s);
  j["time_total_s"] = number(r.time_total_s);
  j["time_simplify_s"] = number(r.time_simplify_s);
  j["time_check_s"] = number(r.time_check_s);
  j["cost"] = number(r.cost);
  j["length_raw_m"] = number(r.length_raw_m);
  j["length_m"] = number(r.length_m);
  j["reverse_m"] = number(r.reverse_m);
  j["cusps"] = r.cusps;
  j["turned_rad"] = number(r.turned_rad);
  j["rotations"] = r.rotations;
  j["ompl_states"] = r.ompl_states;
  json poses = json::array();
  for (const auto& p : r.poses) poses.push_back({number(p.x), number(p.y), number(p.theta)});
  j["poses"] = std::move(poses);
  json progress = json::array();
  for (const auto& [t, c] : r.progress) progress.push_back({number(t), number(c)});
  j["progress"] = std::move(progress);
  j["checks"] = {r.checks.poses,  r.checks.poses_fast,  r.checks.rotations, r.checks.rotations_fast,
                 r.checks.drives, r.checks.drives_fast, r.checks.steps,     r.checks.steps_fast};
  return j.dump();
}

BaselineResult result_from_json(const std::string& text) {
  BaselineResult r;
  try {
    const json j = json::parse(text);
    r.space = j.at("space").get<std::string>();
    r.planner = j.at("planner").get<std::string>();
    r.status = j.at("status").get<std::string>();
    r.ompl_status = static_cast<OmplStatus>(j.value("ompl_status", static_cast<int>(OmplStatus::Abort)));
    r.detail = j.at("detail").get<std::string>();
    r.solved = j.at("solved").get<bool>();
    r.exact = j.at("exact").get<bool>();
    r.valid_exact = j.at("valid_exact").get<bool>();
    r.check_problem = j.at("check_problem").get<std::string>();
    r.time_setup_s = read_number(j, "time_setup_s");
    r.time_to_first_s = read_number(j, "time_to_first_s");
    r.time_total_s = read_number(j, "time_total_s");
    r.time_simplify_s = read_number(j, "time_simplify_s");
    r.time_check_s = read_number(j, "time_check_s");
    r.cost = read_number(j, "cost");
    r.length_raw_m = read_number(j, "length_raw_m");
    r.length_m = read_number(j, "length_m");
    r.reverse_m = read_number(j, "reverse_m");
    r.cusps = j.at("cusps").get<int>();
    r.turned_rad = read_number(j, "turned_rad");
    r.rotations = j.at("rotations").get<int>();
    r.ompl_states = j.at("ompl_states").get<int>();
    const auto value = [](const json& v) {
      return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>();
    };
    for (const json& p : j.at("poses")) r.poses.push_back({value(p.at(0)), value(p.at(1)), value(p.at(2))});
    for (const json& p : j.at("progress")) r.progress.emplace_back(value(p.at(0)), value(p.at(1)));
    const json& c = j.at("checks");
    r.checks = {c.at(0).get<uint64_t>(), c.at(1).get<uint64_t>(), c.at(2).get<uint64_t>(),
                c.at(3).get<uint64_t>(), c.at(4).get<uint64_t>(), c.at(5).get<uint64_t>(),
                c.at(6).get<uint64_t>(), c.at(7).get<uint64_t>()};
  } catch (const json::exception& e) {
    throw std::runtime_error(std::string("baseline result JSON: ") + e.what());
  }
  return r;
}

std::string contract_path_json(const BaselineResult& r) {
  if (r.space != "turn_in_place") {
    throw std::invalid_argument("contract_path_json: only turn_in_place paths are CONTRACT.md paths, not '" +
                                r.space + "'");
  }
  // The one path writer (validation/path_file.hpp).
  const bool ok = r.success();
  validation::PathDoc doc;
  doc.status = ok ? "solved" : "no_path";
  if (ok) doc.poses = r.poses;
  auto& st = doc.stats;
  st["planner"] = "ompl-" + r.planner;
  st["space"] = r.space;
  st["ompl_status"] = r.status;
  st["time_ms"] = number(r.time_total_s * 1000);
  st["time_to_first_ms"] = number(r.time_to_first_s * 1000);
  st["length_m"] = number(r.length_m);
  st["turned_rad"] = number(r.turned_rad);
  st["rotations"] = r.rotations;
  return validation::path_file_json(doc, false);
}

}  // namespace mvnplan::baselines
