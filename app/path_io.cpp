#include "path_io.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "mvnplan/geometry/error.hpp"

namespace mvnplan::app {
namespace {

using Json = nlohmann::json;
using geometry::InputError;

double number(const Json& j, const std::string& file, const std::string& place) {
  if (!j.is_number()) throw InputError(file, place, "must be a number, got " + std::string(j.type_name()));
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw InputError(file, place, "must be finite");
  return v;
}

double non_negative(const Json& obj, const char* key, double fallback, const std::string& file,
                    const std::string& place) {
  if (!obj.contains(key)) return fallback;
  const double v = number(obj[key], file, place + "." + key);
  if (v < 0) throw InputError(file, place + "." + key, "must not be negative, got " + std::to_string(v));
  return v;
}

}  // namespace

PathDoc read_path(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, "file", "cannot open");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  if (text.empty()) throw InputError(file, "file", "is empty");
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    std::string what = e.what();
    for (char& c : what) c = c == '\n' ? ' ' : c;
    throw InputError(file, "byte " + std::to_string(e.byte), "malformed JSON: " + what);
  }
  if (!j.is_object()) throw InputError(file, "root", "must be a JSON object");
  if (!j.contains("format") || j["format"] != "mvnplan-path/1") {
    throw InputError(file, "format", "must be \"mvnplan-path/1\"");
  }
  PathDoc p;
  if (!j.contains("status") || !j["status"].is_string()) throw InputError(file, "status", "must be a string");
  p.status = j["status"].get<std::string>();
  if (p.status != "solved" && p.status != "no_path") {
    throw InputError(file, "status", "must be \"solved\" or \"no_path\", got \"" + p.status + "\"");
  }
  if (!j.contains("poses") || !j["poses"].is_array()) throw InputError(file, "poses", "must be an array");
  const Json& poses = j["poses"];
  for (size_t i = 0; i < poses.size(); ++i) {
    const std::string place = "poses[" + std::to_string(i) + "]";
    if (!poses[i].is_array() || poses[i].size() != 3) throw InputError(file, place, "must be [x, y, theta]");
    p.poses.push_back({number(poses[i][0], file, place + "[0]"), number(poses[i][1], file, place + "[1]"),
                       number(poses[i][2], file, place + "[2]")});
  }
  if (p.status == "solved" && p.poses.empty()) throw InputError(file, "poses", "a solved path needs at least one pose");
  if (j.contains("relocalize")) {
    if (!j["relocalize"].is_array()) throw InputError(file, "relocalize", "must be an array of pose indices");
    for (size_t i = 0; i < j["relocalize"].size(); ++i) {
      const Json& v = j["relocalize"][i];
      const std::string place = "relocalize[" + std::to_string(i) + "]";
      if (!v.is_number_integer()) throw InputError(file, place, "must be an integer pose index");
      const auto k = v.get<int64_t>();
      if (k < 0 || k >= static_cast<int64_t>(p.poses.size())) {
        throw InputError(file, place, "pose index " + std::to_string(k) + " is outside the path");
      }
      p.relocalize.push_back(static_cast<int>(k));
    }
  }
  if (j.contains("uncertainty")) {
    const Json& u = j["uncertainty"];
    if (!u.is_object()) throw InputError(file, "uncertainty", "must be an object");
    Uncertainty unc;
    if (u.contains("probability")) {
      unc.probability = number(u["probability"], file, "uncertainty.probability");
      if (!(unc.probability > 0 && unc.probability < 1)) {
        throw InputError(file, "uncertainty.probability", "must be in (0, 1)");
      }
    }
    unc.odometry.sigma_d = non_negative(u, "sigma_d", 0, file, "uncertainty");
    unc.odometry.sigma_drift = non_negative(u, "sigma_drift", 0, file, "uncertainty");
    unc.odometry.sigma_rot = non_negative(u, "sigma_rot", 0, file, "uncertainty");
    unc.odometry.initial_sigma = {0, 0, 0};
    if (u.contains("initial_sigma")) {
      const Json& s = u["initial_sigma"];
      if (!s.is_array() || s.size() != 3) throw InputError(file, "uncertainty.initial_sigma", "must be [sx, sy, stheta]");
      for (size_t k = 0; k < 3; ++k) {
        const std::string place = "uncertainty.initial_sigma[" + std::to_string(k) + "]";
        unc.odometry.initial_sigma[k] = number(s[k], file, place);
        if (unc.odometry.initial_sigma[k] < 0) throw InputError(file, place, "must not be negative");
      }
    }
    p.uncertainty = unc;
  }
  if (j.contains("stats") && j["stats"].is_object()) p.stats = j["stats"];
  return p;
}

std::string path_json(const PathDoc& p) {
  nlohmann::ordered_json j;
  j["format"] = "mvnplan-path/1";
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
  j["stats"] = p.stats;
  return j.dump(1) + "\n";
}

}  // namespace mvnplan::app
