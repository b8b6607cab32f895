#include "json_util.hpp"

#include <cmath>

namespace mvnplan::geometry::detail {

Json parse_json(const std::string& text, const std::string& source) {
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    // e.what(): "[json.exception.parse_error.101] parse error at line 3, column 5: syntax error ..."
    std::string msg = e.what();
    std::string place = "byte " + std::to_string(e.byte);
    const auto at = msg.find(" at line ");
    if (at != std::string::npos) {
      const auto colon = msg.find(": ", at);
      if (colon != std::string::npos) {
        place = msg.substr(at + 4, colon - at - 4);
        msg = msg.substr(colon + 2);
      }
    } else {
      const auto colon = msg.find("parse error");
      if (colon != std::string::npos) msg = msg.substr(colon);
    }
    throw InputError(source, place, "malformed JSON: " + msg);
  } catch (const Json::exception& e) {
    // e.g. out_of_range.406 "number overflow parsing '1e999'"
    std::string msg = e.what();
    const auto bracket = msg.find("] ");
    if (bracket != std::string::npos) msg = msg.substr(bracket + 2);
    throw InputError(source, "JSON", "malformed JSON: " + msg);
  }
}

std::string json_kind(const Json& j) {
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
    case Json::value_t::binary:
      return "binary data";
    case Json::value_t::discarded:
      return "nothing";
    default:
      return "a number";
  }
}

void json_require_object(const Json& j, const std::string& source, const std::string& place) {
  if (!j.is_object()) {
    throw InputError(source, place.empty() ? "top level" : place, "expected an object, got " + json_kind(j));
  }
}

const Json& json_required(const Json& obj, const std::string& key, const std::string& source) {
  const auto it = obj.find(key);
  if (it == obj.end()) throw InputError(source, "key '" + key + "'", "is missing");
  return *it;
}

double json_number(const Json& j, const std::string& source, const std::string& place) {
  if (!j.is_number()) throw InputError(source, place, "expected a number, got " + json_kind(j));
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw InputError(source, place, "must be a finite number, got " + fmt(v));
  return v;
}

std::string json_string(const Json& j, const std::string& source, const std::string& place) {
  if (!j.is_string()) throw InputError(source, place, "expected a string, got " + json_kind(j));
  return j.get<std::string>();
}

bool json_bool(const Json& j, const std::string& source, const std::string& place) {
  if (!j.is_boolean()) throw InputError(source, place, "expected true or false, got " + json_kind(j));
  return j.get<bool>();
}

void json_check_format(const Json& root, const std::string& expected, const std::string& source) {
  const std::string got = json_string(json_required(root, "format", source), source, "key 'format'");
  if (got != expected) {
    throw InputError(source, "key 'format'", "expected '" + expected + "', got " + quote(got));
  }
}

Vec2 json_point(const Json& j, const std::string& source, const std::string& place) {
  if (!j.is_array() || j.size() != 2) {
    throw InputError(
        source, place,
        "expected a point [x, y], got " +
            (j.is_array() ? "an array of " + std::to_string(j.size()) + " elements" : json_kind(j)));
  }
  return {json_number(j[0], source, place + "[0]"), json_number(j[1], source, place + "[1]")};
}

Polygon json_polygon(const Json& j, const std::string& source, const std::string& place) {
  if (!j.is_array())
    throw InputError(source, place, "expected an array of [x, y] points, got " + json_kind(j));
  if (j.size() < 3) {
    throw InputError(source, place, "a polygon needs at least 3 vertices, got " + std::to_string(j.size()));
  }
  Polygon poly;
  poly.reserve(j.size());
  for (std::size_t k = 0; k < j.size(); ++k) {
    poly.push_back(json_point(j[k], source, place + "[" + std::to_string(k) + "]"));
  }
  return poly;
}

}  // namespace mvnplan::geometry::detail
