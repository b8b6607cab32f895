// Path files ("mvnplan-path/1", CONTRACT.md "Paths"): reading with one-line errors, writing.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mvnplan/geometry/robot.hpp"
#include "mvnplan/geometry/types.hpp"
#include "mvnplan/validation/path_file.hpp"

namespace mvnplan::app {

/// The path file's contents; the one writer is validation/path_file.hpp.
using validation::PathDoc;
using validation::Uncertainty;
using validation::without_timings;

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
void set_reproducible_output(bool on);
/// True under `plan --reproducible` (e.g. for leaving times out of a picture's caption).
[[nodiscard]] bool reproducible_output();

}  // namespace mvnplan::app
