// Path files ("mvnplan-path/1", CONTRACT.md "Paths"): reading with one-line errors, writing.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mvnplan/geometry/robot.hpp"
#include "mvnplan/geometry/types.hpp"

namespace mvnplan::app {

/// The noise model a robust path was planned for (CONTRACT.md "Odometry noise model").
struct Uncertainty {
  double probability = 0.9;
  geometry::Odometry odometry;
};

struct PathDoc {
  std::string status = "solved";  ///< "solved" or "no_path"
  std::vector<geometry::Pose> poses;
  std::vector<int> relocalize;
  std::optional<Uncertainty> uncertainty;
  nlohmann::ordered_json stats = nlohmann::ordered_json::object();
};

/// Throws geometry::InputError(file, place, problem) on anything malformed.
[[nodiscard]] PathDoc read_path(const std::string& file);
[[nodiscard]] std::string path_json(const PathDoc& path);

}  // namespace mvnplan::app
