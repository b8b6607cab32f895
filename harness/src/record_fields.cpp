// The run record's field table (record_fields.hpp).
#include "record_fields.hpp"

#include <cmath>
#include <cstdio>

namespace mvnplan::harness::detail {
namespace {

using nlohmann::json;

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double real(const json& v) { return v.is_number() ? v.get<double>() : kNaN; }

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

json pose(const double (&p)[3]) { return json::array({p[0], p[1], p[2]}); }
void set_pose(double (&p)[3], const json& v) {
  if (!v.is_array() || v.size() != 3) return;
  for (int i = 0; i < 3; ++i) p[i] = v[i].is_number() ? v[i].get<double>() : kNaN;
}

// One row per scalar member: its getter and setter (a null JSON value leaves the default).
#define MVNPLAN_INT(member) \
  [](const RunRecord& r) { return json(r.member); }, \
  [](RunRecord& r, const json& v) { if (v.is_number()) r.member = v.get<decltype(r.member)>(); }
#define MVNPLAN_REAL(member) \
  [](const RunRecord& r) { return number(r.member); }, [](RunRecord& r, const json& v) { r.member = real(v); }
#define MVNPLAN_BOOL(member) \
  [](const RunRecord& r) { return json(r.member); }, \
  [](RunRecord& r, const json& v) { if (v.is_boolean()) r.member = v.get<bool>(); }
#define MVNPLAN_TEXT(member) \
  [](const RunRecord& r) { return json(r.member); }, \
  [](RunRecord& r, const json& v) { if (v.is_string()) r.member = v.get<std::string>(); }

using T = FieldType;

const std::vector<RecordField> kFields = {
    // Of the experiment (map, query) or the planner configuration in OMPL's files, not of the run.
    {"task", T::Integer, kAll, nullptr, false, MVNPLAN_INT(task)},
    {"map", T::Text, kJsonl | kCsv, nullptr, false, MVNPLAN_TEXT(map)},
    {"query", T::Integer, kJsonl | kCsv, nullptr, false, MVNPLAN_INT(query)},
    {"query_label", T::Text, kJsonl | kCsv, nullptr, false, MVNPLAN_TEXT(query_label)},
    {"planner", T::Text, kJsonl | kCsv, nullptr, false, MVNPLAN_TEXT(planner)},
    {"kind", T::Text, kJsonl | kCsv, nullptr, false, MVNPLAN_TEXT(kind)},
    {"run", T::Integer, kAll, nullptr, false, MVNPLAN_INT(run)},
    {"seed", T::Integer, kAll, nullptr, false, MVNPLAN_INT(seed)},
    {"status", T::Text, kAll, "run status", false, MVNPLAN_TEXT(status)},
    {"ompl_status", T::Enum, kAll, "status", false, [](const RunRecord& r) { return json(status_code(r)); },
     [](RunRecord& r, const json& v) { if (v.is_number()) r.ompl_status = v.get<int>(); }},
    {"success", T::Boolean, kAll, "solved", false, MVNPLAN_BOOL(success)},
    {"valid_exact", T::Boolean, kAll, nullptr, false, MVNPLAN_BOOL(valid_exact)},
    {"reference", T::Boolean, kAll, nullptr, false, MVNPLAN_BOOL(reference)},
    {"time_first_s", T::Real, kAll, "time to first solution", false, MVNPLAN_REAL(time_first_s)},
    {"time_final_s", T::Real, kAll, "time to final solution", false, MVNPLAN_REAL(time_final_s)},
    {"time_total_s", T::Real, kAll, "time", false, MVNPLAN_REAL(time_total_s)},
    // OMPL's "model time" is in seconds like its other times.
    {"model_ms", T::Real, kJsonl | kCsv, nullptr, false,
     [](const RunRecord& r) { return number(r.model_ms); },
     [](RunRecord& r, const json& v) { r.model_ms = v.is_number() ? v.get<double>() : 0.0; }},
    {"model_s", T::Real, kOmpl, "model time", false, [](const RunRecord& r) { return number(r.model_ms / 1000); },
     [](RunRecord&, const json&) {}},
    {"length_m", T::Real, kAll, "solution length", false, MVNPLAN_REAL(length_m)},
    {"rotations", T::Integer, kAll, nullptr, false, MVNPLAN_INT(rotations)},
    {"turned_rad", T::Real, kAll, "turned angle", false, MVNPLAN_REAL(turned_rad)},
    {"cusps", T::Integer, kAll, nullptr, false, MVNPLAN_INT(cusps)},
    {"poses", T::Integer, kAll, nullptr, false, MVNPLAN_INT(poses)},
    {"clearance_min_m", T::Real, kAll, "solution clearance", false, MVNPLAN_REAL(clearance_min_m)},
    {"clearance_mean_m", T::Real, kAll, "mean clearance", false, MVNPLAN_REAL(clearance_mean_m)},
    {"mc_runs", T::Integer, kAll, "monte carlo runs", false, MVNPLAN_INT(mc_runs)},
    {"mc_successes", T::Integer, kAll, "monte carlo successes", false, MVNPLAN_INT(mc_successes)},
    {"mc_rate", T::Real, kAll, "monte carlo success rate", false, MVNPLAN_REAL(mc_rate)},
    {"mc_lo", T::Real, kAll, "monte carlo lower bound", false, MVNPLAN_REAL(mc_lo)},
    {"mc_hi", T::Real, kAll, "monte carlo upper bound", false, MVNPLAN_REAL(mc_hi)},
    {"memory_mib", T::Real, kAll, "memory", false, MVNPLAN_REAL(memory_mib)},
    {"cost", T::Real, kAll, nullptr, false, MVNPLAN_REAL(cost)},
    // The query's poses: in the experiment's setup text of OMPL's files.
    {"start", T::Pose, kJsonl | kCsv, nullptr, false, [](const RunRecord& r) { return pose(r.start); },
     [](RunRecord& r, const json& v) { set_pose(r.start, v); }},
    {"goal", T::Pose, kJsonl | kCsv, nullptr, false, [](const RunRecord& r) { return pose(r.goal); },
     [](RunRecord& r, const json& v) { set_pose(r.goal, v); }},
    {"claimed_probability", T::Real, kAll, nullptr, true, MVNPLAN_REAL(claimed_probability)},
    // Missing (not 0) for the planners that certify nothing.
    {"certified", T::Boolean, kAll, nullptr, true,
     [](const RunRecord& r) { return r.robust ? json(r.certified) : json(nullptr); },
     [](RunRecord& r, const json& v) { if (v.is_boolean()) r.certified = v.get<bool>(); }},
    // A list: OMPL's run properties are scalars (the path files hold it).
    {"relocalize", T::Indices, kJsonl | kCsv, nullptr, false, [](const RunRecord& r) { return r.relocalize.empty() ? json(nullptr) : json(r.relocalize); },
     [](RunRecord& r, const json& v) { if (v.is_array()) r.relocalize = v.get<std::vector<int>>(); }},
    {"relocalisations_added", T::Integer, kAll, nullptr, true, MVNPLAN_INT(relocalisations_added)},
    {"intermediate_points", T::Integer, kAll, nullptr, true, MVNPLAN_INT(intermediate_points)},
    {"waypoints_added", T::Integer, kAll, nullptr, true, MVNPLAN_INT(waypoints_added)},
    {"plain_time_s", T::Real, kAll, "plain time", true, MVNPLAN_REAL(plain_time_s)},
    {"plain_length_m", T::Real, kAll, "plain length", true, MVNPLAN_REAL(plain_length_m)},
    {"requested_probability", T::Real, kAll, nullptr, true, MVNPLAN_REAL(requested_probability)},
    {"drive_splits", T::Integer, kAll, nullptr, true, MVNPLAN_INT(drive_splits)},
    {"replans", T::Integer, kAll, nullptr, true, MVNPLAN_INT(replans)},
    {"risk_nodes", T::Integer, kAll, nullptr, true, MVNPLAN_INT(risk_nodes)},
    {"certificate_rounds", T::Integer, kAll, nullptr, true, MVNPLAN_INT(certificate_rounds)},
    {"unresolved_tracks", T::Integer, kAll, nullptr, true, MVNPLAN_INT(unresolved_tracks)},
    {"certificate_runs", T::Integer, kAll, nullptr, true, MVNPLAN_INT(certificate_runs)},
    {"certificate_successes", T::Integer, kAll, nullptr, true, MVNPLAN_INT(certificate_successes)},
    {"certificate_s", T::Real, kAll, "certificate time", true, MVNPLAN_REAL(certificate_s)},
    // Free text may hold the log's separator "; " and line breaks.
    {"detail", T::Text, kJsonl | kCsv, nullptr, false, MVNPLAN_TEXT(detail)},
    // Structured: the log's progress section and the progress table hold the progress; the
    // path files (paths/) the path.
    {"progress", T::Series, kJsonl, nullptr, false,
     [](const RunRecord& r) {
       json progress = json::array();
       for (const auto& [t, c] : r.progress) progress.push_back({number(t), number(c)});
       return progress;
     },
     [](RunRecord& r, const json& v) {
       if (!v.is_array()) return;
       for (const auto& p : v) {
         r.progress.emplace_back(p[0].is_null() ? kNaN : p[0].get<double>(), p[1].is_null() ? kNaN : p[1].get<double>());
       }
     }},
    {"path", T::Series, kJsonl, nullptr, false,
     [](const RunRecord& r) { return r.path.empty() ? json(nullptr) : json(r.path); },
     [](RunRecord& r, const json& v) { if (v.is_array()) r.path = v.get<std::vector<std::array<double, 3>>>(); }},
    {"contract", T::Boolean, kJsonl, nullptr, false,
     [](const RunRecord& r) { return r.path.empty() ? json(nullptr) : json(r.contract_path); },
     [](RunRecord& r, const json& v) { if (v.is_boolean()) r.contract_path = v.get<bool>(); }},
};

#undef MVNPLAN_INT
#undef MVNPLAN_REAL
#undef MVNPLAN_BOOL
#undef MVNPLAN_TEXT

}  // namespace

const std::vector<RecordField>& record_fields() { return kFields; }

std::string property_name(const RecordField& f) {
  if (f.property != nullptr) return f.property;
  std::string name = f.name;
  for (char& c : name) {
    if (c == '_') c = ' ';
  }
  return name;
}

std::vector<const RecordField*> run_properties() {
  std::vector<const RecordField*> out;
  for (const auto& f : kFields) {
    if ((f.outputs & kOmpl) != 0) out.push_back(&f);
  }
  return out;
}

std::string property_type(const RecordField& f) {
  switch (f.type) {
    case T::Integer:
      return "INTEGER";
    case T::Real:
      return "REAL";
    case T::Boolean:
      return "BOOLEAN";
    case T::Enum:
      return "ENUM";
    default:
      return "VARCHAR(32)";
  }
}

std::string value_text(const RecordField& f, const json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  if (v.is_string()) return v.get<std::string>();
  if (f.type == T::Real && v.is_number()) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.9g", v.get<double>());
    return buf;
  }
  if (v.is_number_unsigned()) return std::to_string(v.get<uint64_t>());
  if (v.is_number_integer()) return std::to_string(v.get<int64_t>());
  return v.dump();
}

}  // namespace mvnplan::harness::detail
