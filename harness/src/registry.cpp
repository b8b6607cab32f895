// The suite's planners (registry.hpp): every planner of mvnplan::planner_registry under one
// adapter, and the per-map context they run on.
#include "mvnplan/harness/registry.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "mvnplan/baselines/registry.hpp"
#include "mvnplan/geometry/error.hpp"
#include "mvnplan/registry/registry.hpp"

namespace mvnplan::harness {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string format_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// Keys a configuration may carry besides its own.
bool common_key(const std::string& key) {
  return key == "id" || key == "planner" || key == "comment" || key == "maps" || key == "queries";
}

/// A suite key in seconds, (0, 86400]; nullopt when absent.
std::optional<double> seconds_key(const json& j, const char* key, const std::string& file, const std::string& place) {
  if (!j.contains(key)) return std::nullopt;
  const json& v = j.at(key);
  if (!v.is_number() || !(v.get<double>() > 0 && v.get<double>() <= 86400)) {
    throw geometry::InputError(file, place + "." + key, "must be a number of seconds in (0, 86400]");
  }
  return v.get<double>();
}

/// A suite value as the text a ParamSet reads: strings as they are, booleans as 1/0, numbers
/// in their shortest form.
std::string param_text(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  if (v.is_number()) return planners::ParamSet::number_text(v.get<double>());
  return v.dump();
}

/// Every planner of the registry (mvnplan::planner_registry) in a suite: its keys and its
/// "params" set its declared parameters by name; "time_limit_s" (or "timeout_s") is its own time
/// limit in this suite instead of the suite's.
class RegistryPlanner final : public BenchPlanner {
 public:
  RegistryPlanner(std::unique_ptr<planners::Planner> planner, const SuitePlanner& config, const std::string& file,
                  const std::string& place)
      : planner_(std::move(planner)) {
    const json& j = config.settings;
    // Keys of the entry are declared parameters; "params" may also hold the planner's own
    // (OMPL's per-algorithm parameters, handed on).
    const auto set = [&](const std::string& name, const json& value, const std::string& where, bool declared_only) {
      if (value.is_object() || value.is_array() || value.is_null()) throw geometry::InputError(file, where, "must be a value");
      if (declared_only && !planner_->params().has(name)) {
        throw geometry::InputError(file, where, "unknown key for planner '" + config.planner + "'");
      }
      bool known = false;
      try {
        known = planner_->params().set(name, param_text(value));
      } catch (const std::invalid_argument& e) {
        throw geometry::InputError(file, where, e.what());
      }
      if (!known) throw geometry::InputError(file, where, "unknown key for planner '" + config.planner + "'");
    };
    for (const auto& [key, value] : j.items()) {
      if (common_key(key)) continue;
      if (key == "time_limit_s" || key == "timeout_s") {
        time_limit_s_ = seconds_key(j, key.c_str(), file, place);
        time_key_ = key;
      } else if (key == "params") {
        if (!value.is_object()) throw geometry::InputError(file, place + ".params", "must be an object");
        for (const auto& [name, v] : value.items()) set(name, v, place + ".params." + name, false);
      } else {
        set(key, value, place + "." + key, true);
      }
    }
    try {
      planner_->check_settings();
    } catch (const geometry::InputError& e) {
      throw geometry::InputError(file, place + " (" + e.place() + ")", e.problem());
    } catch (const std::invalid_argument& e) {
      throw geometry::InputError(file, place, e.what());
    }
    const planners::PlannerTraits t = planner_->traits();
    if (!time_limit_s_ && t.own_time_limit_s > 0) time_limit_s_ = t.own_time_limit_s;
    if (time_limit_s_) recorded_.emplace_back(time_key_, format_number(*time_limit_s_));
    for (const auto& p : planner_->params().params()) recorded_.emplace_back(p.name, p.get());
    for (const auto& [name, value] : planner_->params().assigned()) {
      if (!planner_->params().has(name)) recorded_.emplace_back(name, value);  // OMPL's own parameters
    }
  }
  [[nodiscard]] PlannerTraits traits() const override {
    const planners::PlannerTraits t = planner_->traits();
    return {.isolate = t.isolate, .deterministic = t.deterministic, .reference = t.reference,
            .uses_model = t.uses_model, .timeout_s = time_limit_s_ ? *time_limit_s_ + t.kill_margin_s : 0.0};
  }
  [[nodiscard]] std::vector<std::pair<std::string, std::string>> settings() const override { return recorded_; }
  [[nodiscard]] RunOutcome run(MapContext& context, const Query& query, const RunSettings& run) const override {
    planners::Workspace& ws = context.workspace();
    if (planner_->traits().uses_model) (void)ws.model();
    planner_->prepare(ws);  // outside the query's time (reported as model time)
    const auto stop = planners::StopCondition::after_seconds(time_limit_s_.value_or(run.time_limit_s));
    planners::Result r = planner_->solve(
        ws, {.start = query.start, .goal = query.goal, .seed = run.seed},
        stop);
    RunOutcome out;
    out.status = planners::to_string(r.status);
    out.detail = r.detail;
    out.poses = r.poses;
    out.relocalize = r.relocalize;
    out.robust = r.robust;
    out.contract_path = r.contract_path;
    out.valid_exact_claimed = r.valid_exact_claimed;
    out.time_first_s = r.time_first_s;
    out.time_final_s = r.time_final_s;
    out.time_total_s = r.time_total_s;
    out.progress = r.progress;
    out.length_m = r.length_m;
    out.cusps = r.cusps;
    out.rotations = r.rotations;
    out.turned_rad = r.turned_rad;
    out.cost = r.cost;
    out.ompl_status = r.ompl_status.value_or(-1);
    // The workspace's model, and what the planner made with it (the prepared refinement).
    out.model_ms = std::max(ws.model_ms(), r.model_ms);
    return out;
  }

 private:
  std::unique_ptr<planners::Planner> planner_;
  std::optional<double> time_limit_s_;
  std::string time_key_ = "time_limit_s";
  std::vector<std::pair<std::string, std::string>> recorded_;
};

}  // namespace

MapContext::MapContext(const SuiteMap& spec, geometry::Map map, geometry::Robot robot)
    : spec_(spec),
      workspace_(std::move(map), std::move(robot),
                 cspace::ModelOptions{.sectors = spec.angles, .resolution = spec.resolution}) {
  const auto t0 = Clock::now();
  world_ = &baselines::world_of(workspace_);
  world_ms_ = seconds_since(t0) * 1000;
}

MapContext::~MapContext() = default;

const std::vector<PlannerEntry>& planner_table() {
  // One row per planner of the registry (mvnplan::planner_registry), in its order.
  static const std::vector<PlannerEntry> table = [] {
    std::vector<PlannerEntry> t;
    for (const auto& e : planner_registry().entries()) {
      const auto make = e.make;
      t.push_back({e.name, e.summary,
                   [make](const SuitePlanner& c, const std::string& f, const std::string& p) -> std::unique_ptr<BenchPlanner> {
                     return std::make_unique<RegistryPlanner>(make(), c, f, p);
                   }});
    }
    return t;
  }();
  return table;
}

const PlannerEntry* find_planner(const std::string& name) {
  for (const auto& e : planner_table()) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

}  // namespace mvnplan::harness
