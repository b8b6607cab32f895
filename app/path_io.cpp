#include "path_io.hpp"

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mvnplan/geometry/error.hpp"

namespace mvnplan::app {
namespace {

using Json = nlohmann::json;
using geometry::InputError;

// A path file larger than this is refused before it is read (a path of 10^6 poses is ~60 MB).
constexpr std::uintmax_t kMaxPathFileBytes = std::uintmax_t{512} << 20;
// The motion rules of CONTRACT.md "Paths", with the tolerances of validation::check_path:
// positions within kSamePosition metres and headings within kSameHeading radians are equal.
constexpr double kSamePosition = 1e-6;
constexpr double kSameHeading = 1e-6;
constexpr double kPi = 3.14159265358979323846;

std::atomic<bool> g_reproducible{false};

std::string kind(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null:
      return "null";
    case Json::value_t::object:
      return "an object";
    case Json::value_t::array:
      return "an array";
    case Json::value_t::string:
      return "a string";
    case Json::value_t::boolean:
      return "a boolean";
    default:
      return "a number";
  }
}

std::string text(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

double number(const Json& j, const std::string& file, const std::string& place) {
  if (!j.is_number()) throw InputError(file, place, "expected a number, got " + kind(j));
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw InputError(file, place, "must be a finite number, got " + text(v));
  return v;
}

double non_negative(const Json& obj, const char* key, double fallback, const std::string& file,
                    const std::string& place) {
  if (!obj.contains(key)) return fallback;
  const double v = number(obj[key], file, place + "." + key);
  if (v < 0) throw InputError(file, place + "." + key, "must not be negative, got " + text(v));
  return v;
}

double wrapped(double a) {
  double t = std::fmod(a, 2 * kPi);
  if (t > kPi) t -= 2 * kPi;
  if (t <= -kPi) t += 2 * kPi;
  return t;
}

// CONTRACT.md "Paths": between two consecutive poses, a rotation in place or a straight
// forward drive along the heading; nothing else in version 1.
void check_motion(const std::vector<geometry::Pose>& poses, const std::string& file) {
  for (size_t i = 0; i + 1 < poses.size(); ++i) {
    const geometry::Pose& a = poses[i];
    const geometry::Pose& b = poses[i + 1];
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double d = std::hypot(dx, dy);
    const double turn = wrapped(b.theta - a.theta);
    if (d <= kSamePosition) continue;  // a rotation in place (or no motion)
    const std::string place = "poses[" + std::to_string(i + 1) + "]";
    const std::string rule = " (version 1 allows only a rotation in place or a straight forward drive)";
    if (std::abs(turn) > kSameHeading) {
      throw InputError(file, place,
                       "moves " + text(d) + " m and turns " + text(turn) + " rad at once from poses[" +
                           std::to_string(i) + "]" + rule);
    }
    const double along = dx * std::cos(a.theta) + dy * std::sin(a.theta);
    const double lateral = -dx * std::sin(a.theta) + dy * std::cos(a.theta);
    if (std::abs(lateral) > std::max(kSamePosition, 1e-6 * d)) {
      throw InputError(file, place,
                       "steps " + text(lateral) + " m sideways from poses[" + std::to_string(i) + "]" + rule);
    }
    if (along <= 0) {
      throw InputError(file, place,
                       "moves " + text(-along) + " m backward from poses[" + std::to_string(i) + "]" + rule);
    }
  }
}

std::string read_text(const std::string& file) {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::exists(status)) throw InputError(file, "file", "cannot open: no such file");
  if (std::filesystem::is_directory(status)) throw InputError(file, "file", "is a directory, not a file");
  if (std::filesystem::is_regular_file(status)) {
    const auto size = std::filesystem::file_size(file, ec);
    if (!ec && size > kMaxPathFileBytes) {
      throw InputError(file, "file",
                       "is " + std::to_string(size) + " bytes, more than the " + std::to_string(kMaxPathFileBytes) +
                           "-byte limit");
    }
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, "file", "cannot open");
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(file, "file", "read error");
  std::string text = buffer.str();
  if (text.empty()) throw InputError(file, "file", "is empty");
  return text;
}

Json parse(const std::string& text, const std::string& file) {
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    // "[json.exception.parse_error.101] parse error at line 3, column 5: syntax error ..."
    std::string msg = e.what();
    std::string place = "byte " + std::to_string(e.byte);
    const auto at = msg.find(" at line ");
    const auto colon = at == std::string::npos ? std::string::npos : msg.find(": ", at);
    if (colon != std::string::npos) {
      place = msg.substr(at + 4, colon - at - 4);
      msg = msg.substr(colon + 2);
    } else if (const auto p = msg.find("parse error"); p != std::string::npos) {
      msg = msg.substr(p);
    }
    throw InputError(file, place, "malformed JSON: " + msg);
  } catch (const Json::exception& e) {
    // e.g. out_of_range.406 "number overflow parsing '1e999'"
    std::string msg = e.what();
    const auto bracket = msg.find("] ");
    if (bracket != std::string::npos) msg = msg.substr(bracket + 2);
    throw InputError(file, "JSON", "malformed JSON: " + msg);
  }
}

}  // namespace

void set_reproducible_output(bool on) { g_reproducible = on; }
bool reproducible_output() { return g_reproducible; }

PathDoc read_path(const std::string& file) { return parse_path(read_text(file), file); }

PathDoc parse_path(const std::string& contents, const std::string& file) {
  const Json j = parse(contents, file);
  if (!j.is_object()) throw InputError(file, "top level", "expected an object, got " + kind(j));
  if (!j.contains("format")) throw InputError(file, "key 'format'", "is missing");
  if (j["format"] != "mvnplan-path/1") {
    throw InputError(file, "key 'format'",
                     "expected 'mvnplan-path/1', got " + (j["format"].is_string() ? "'" + j["format"].get<std::string>() + "'"
                                                                                   : kind(j["format"])));
  }
  PathDoc p;
  if (!j.contains("status")) throw InputError(file, "key 'status'", "is missing");
  if (!j["status"].is_string()) throw InputError(file, "key 'status'", "expected a string, got " + kind(j["status"]));
  p.status = j["status"].get<std::string>();
  if (p.status != "solved" && p.status != "no_path") {
    throw InputError(file, "key 'status'", "expected 'solved' or 'no_path', got '" + p.status + "'");
  }
  if (!j.contains("poses")) throw InputError(file, "key 'poses'", "is missing");
  const Json& poses = j["poses"];
  if (!poses.is_array()) throw InputError(file, "key 'poses'", "expected an array of [x, y, theta], got " + kind(poses));
  p.poses.reserve(poses.size());
  for (size_t i = 0; i < poses.size(); ++i) {
    const std::string place = "poses[" + std::to_string(i) + "]";
    if (!poses[i].is_array() || poses[i].size() != 3) {
      throw InputError(file, place,
                       "expected a pose [x, y, theta], got " +
                           (poses[i].is_array() ? "an array of " + std::to_string(poses[i].size()) + " elements"
                                                : kind(poses[i])));
    }
    p.poses.push_back({number(poses[i][0], file, place + "[0]"), number(poses[i][1], file, place + "[1]"),
                       number(poses[i][2], file, place + "[2]")});
  }
  if (p.status == "solved" && p.poses.empty()) {
    throw InputError(file, "key 'poses'", "a solved path needs at least one pose");
  }
  check_motion(p.poses, file);
  if (j.contains("relocalize")) {
    if (!j["relocalize"].is_array()) {
      throw InputError(file, "key 'relocalize'", "expected an array of pose indices, got " + kind(j["relocalize"]));
    }
    for (size_t i = 0; i < j["relocalize"].size(); ++i) {
      const Json& v = j["relocalize"][i];
      const std::string place = "relocalize[" + std::to_string(i) + "]";
      if (!v.is_number_integer()) throw InputError(file, place, "expected an integer pose index, got " + kind(v));
      if (v.is_number_unsigned() ? v.get<uint64_t>() >= p.poses.size()
                                 : v.get<int64_t>() < 0 || v.get<int64_t>() >= static_cast<int64_t>(p.poses.size())) {
        throw InputError(file, place,
                         "pose index " + v.dump() + " is outside the path (poses 0 to " +
                             std::to_string(static_cast<int64_t>(p.poses.size()) - 1) + ")");
      }
      p.relocalize.push_back(static_cast<int>(v.get<int64_t>()));
    }
  }
  if (j.contains("uncertainty")) {
    const Json& u = j["uncertainty"];
    if (!u.is_object()) throw InputError(file, "key 'uncertainty'", "expected an object, got " + kind(u));
    Uncertainty unc;
    if (u.contains("probability")) {
      unc.probability = number(u["probability"], file, "uncertainty.probability");
      if (!(unc.probability > 0 && unc.probability < 1)) {
        throw InputError(file, "uncertainty.probability", "must be in (0, 1), got " + text(unc.probability));
      }
    }
    unc.odometry.sigma_d = non_negative(u, "sigma_d", 0, file, "uncertainty");
    unc.odometry.sigma_drift = non_negative(u, "sigma_drift", 0, file, "uncertainty");
    unc.odometry.sigma_rot = non_negative(u, "sigma_rot", 0, file, "uncertainty");
    unc.odometry.initial_sigma = {0, 0, 0};
    if (u.contains("initial_sigma")) {
      const Json& s = u["initial_sigma"];
      if (!s.is_array() || s.size() != 3) {
        throw InputError(file, "uncertainty.initial_sigma", "expected [sigma_x, sigma_y, sigma_theta], got " +
                                                                (s.is_array() ? "an array of " + std::to_string(s.size()) +
                                                                                    " elements"
                                                                              : kind(s)));
      }
      for (size_t k = 0; k < 3; ++k) {
        const std::string place = "uncertainty.initial_sigma[" + std::to_string(k) + "]";
        unc.odometry.initial_sigma[k] = number(s[k], file, place);
        if (unc.odometry.initial_sigma[k] < 0) {
          throw InputError(file, place, "must not be negative, got " + text(unc.odometry.initial_sigma[k]));
        }
      }
    }
    p.uncertainty = unc;
  }
  if (j.contains("stats") && j["stats"].is_object()) p.stats = j["stats"];
  return p;
}

std::string path_json(const PathDoc& p) { return path_json(p, g_reproducible); }

std::string path_json(const PathDoc& p, bool reproducible) { return validation::path_file_json(p, reproducible); }

}  // namespace mvnplan::app
