// The one writer of path files ("mvnplan-path/1", CONTRACT.md "Paths"; docs/formats.md): what
// `mvnplan plan` writes and what the harness writes to a results folder's paths/.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "mvnplan/geometry/robot.hpp"
#include "mvnplan/geometry/types.hpp"

namespace mvnplan::validation {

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

inline constexpr std::string_view kPathFormat = "mvnplan-path/1";
/// The same keys with poses sampled densely along curves: not a CONTRACT path.
inline constexpr std::string_view kCurveFormat = "mvnplan-curve/1";

/// The path as JSON under `format` (keys format, status, poses, relocalize when not empty,
/// uncertainty when set, stats). With `reproducible` every stats entry whose key ends in "_ms"
/// (wall-clock times) is left out, so equal inputs give byte-identical files.
[[nodiscard]] std::string path_file_json(const PathDoc& path, bool reproducible,
                                         std::string_view format = kPathFormat);
/// The stats without their "_ms" entries (recursively).
[[nodiscard]] nlohmann::ordered_json without_timings(const nlohmann::ordered_json& stats);

}  // namespace mvnplan::validation
