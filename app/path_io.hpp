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

/// Throws geometry::InputError(file, place, problem) on anything malformed, including a step
/// between consecutive poses that is neither a rotation in place nor a straight forward
/// drive (CONTRACT.md "Paths").
[[nodiscard]] PathDoc read_path(const std::string& file);
/// The same on a file's contents; `file` names it in the messages.
[[nodiscard]] PathDoc parse_path(const std::string& contents, const std::string& file);
/// The path as "mvnplan-path/1" JSON. In reproducible mode (set_reproducible_output, the
/// `--reproducible` flag) every stats entry whose key ends in "_ms" (wall-clock times, e.g.
/// time_ms, model_ms, stages_ms) is left out, so equal inputs give byte-identical files.
[[nodiscard]] std::string path_json(const PathDoc& path);
/// The same with the reproducible mode given rather than the process-wide setting.
[[nodiscard]] std::string path_json(const PathDoc& path, bool reproducible);
/// The stats without their "_ms" entries (recursively).
[[nodiscard]] nlohmann::ordered_json without_timings(const nlohmann::ordered_json& stats);
void set_reproducible_output(bool on);
/// True under `plan --reproducible` (e.g. for leaving times out of a picture's caption).
[[nodiscard]] bool reproducible_output();

}  // namespace mvnplan::app
