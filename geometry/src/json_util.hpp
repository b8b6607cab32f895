// Internal JSON helpers: typed access with "FILE: PLACE: PROBLEM" errors.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "internal.hpp"

namespace mvnplan::geometry::detail {

using Json = nlohmann::json;

/// Parses text as JSON; a syntax error becomes InputError(source, "line L, column C", ...).
Json parse_json(const std::string& text, const std::string& source);
/// The type name used in messages ("a string", "an array", ...).
std::string json_kind(const Json& j);
/// obj[key], which must exist; place names the object (e.g. "" for the root).
const Json& json_required(const Json& obj, const std::string& key, const std::string& source);
/// A finite number.
double json_number(const Json& j, const std::string& source, const std::string& place);
std::string json_string(const Json& j, const std::string& source, const std::string& place);
bool json_bool(const Json& j, const std::string& source, const std::string& place);
/// A JSON object is required at the root.
void json_require_object(const Json& j, const std::string& source, const std::string& place);
/// "format" must be exactly `expected`.
void json_check_format(const Json& root, const std::string& expected, const std::string& source);
/// An [x, y] pair of finite numbers.
Vec2 json_point(const Json& j, const std::string& source, const std::string& place);
/// An array of at least 3 [x, y] points.
Polygon json_polygon(const Json& j, const std::string& source, const std::string& place);

}  // namespace mvnplan::geometry::detail
