// Output files are written whole or not at all: to a temporary name beside the target, flushed
// to disk, then renamed over it (CONTRACT.md: never a partial output file). The one writer of
// the project's output files (the command line's and the harness's).
#pragma once

#include <filesystem>
#include <string_view>

namespace mvnplan {

/// Writes `contents` to `path` atomically: a temporary file in the same folder (created with
/// O_EXCL), fsync()ed, then rename()d over `path`. SIGINT, SIGTERM and SIGHUP during the write
/// remove the temporary file before the process dies. Throws InputError(path, "output", ...)
/// naming the file when it cannot be written.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace mvnplan
