// Output files are written whole or not at all: to a temporary name beside the target,
// then renamed over it (CONTRACT.md: never a partial output file).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace mvnplan::app {

/// Writes `contents` to `path` atomically. Throws geometry::InputError naming the file when
/// it cannot be written.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace mvnplan::app
