// The path file writer (path_file.hpp).
#include "mvnplan/validation/path_file.hpp"

namespace mvnplan::validation {

nlohmann::ordered_json without_timings(const nlohmann::ordered_json& stats) {
  if (stats.is_array()) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (const auto& item : stats) out.push_back(without_timings(item));
    return out;
  }
  if (!stats.is_object()) return stats;
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (auto it = stats.begin(); it != stats.end(); ++it) {
    const std::string& key = it.key();
    if (key.size() >= 3 && key.compare(key.size() - 3, 3, "_ms") == 0) continue;
    out[key] = without_timings(*it);
  }
  return out;
}

std::string path_file_json(const PathDoc& p, bool reproducible, std::string_view format) {
  nlohmann::ordered_json j;
  j["format"] = std::string(format);
  j["status"] = p.status;
  j["poses"] = nlohmann::ordered_json::array();
  for (const auto& q : p.poses) j["poses"].push_back({q.x, q.y, q.theta});
  if (!p.relocalize.empty()) j["relocalize"] = p.relocalize;
  if (p.uncertainty) {
    const auto& o = p.uncertainty->odometry;
    j["uncertainty"] = {{"probability", p.uncertainty->probability}, {"sigma_d", o.sigma_d},
                        {"sigma_drift", o.sigma_drift}, {"sigma_rot", o.sigma_rot},
                        {"initial_sigma", {o.initial_sigma[0], o.initial_sigma[1], o.initial_sigma[2]}}};
  }
  j["stats"] = reproducible ? without_timings(p.stats) : p.stats;
  return j.dump(1) + "\n";
}

}  // namespace mvnplan::validation
