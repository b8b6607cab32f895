// The one error channel for bad input (files, their contents, values a caller passed). The
// libraries name what is wrong and where in a file; only the command line (app/) names its flags.
#pragma once

#include <stdexcept>
#include <string>

namespace mvnplan {

/// Bad input: an unreadable or malformed file, a missing or wrong-typed key, a degenerate
/// polygon, an absurd size, an out-of-range option. what() is ONE line
/// "SOURCE: PLACE: PROBLEM", e.g.
///   "maps/a.yaml: key 'resolution': must be a positive finite number, got -1".
/// SOURCE is the file as the user named it (or "command line"), PLACE where in it (a key,
/// a JSON path like "obstacles[3][1]", "line 12", "header"), PROBLEM what is wrong. Line
/// breaks inside the parts are replaced by spaces so the message stays on one line.
class InputError : public std::runtime_error {
 public:
  InputError(std::string source, std::string place, std::string problem);

  [[nodiscard]] const std::string& source() const { return source_; }
  [[nodiscard]] const std::string& place() const { return place_; }
  [[nodiscard]] const std::string& problem() const { return problem_; }

 private:
  std::string source_;
  std::string place_;
  std::string problem_;
};

}  // namespace mvnplan
