// Shared helpers of the libFuzzer targets: each parser reads a file, so the fuzz input is
// written to a scratch file (in $TMPDIR, default /tmp) with the extension the parser
// expects. Only geometry::InputError is an acceptable outcome of bad input; anything else
// escaping (another exception, a crash, a sanitizer report) is a finding.
#pragma once

#include "mvnplan/geometry/error.hpp"
#include "mvnplan/geometry/map.hpp"

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace mvnplan::fuzz {

/// A per-process scratch directory, removed at exit.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::filesystem::path d = std::filesystem::path(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") /
                              ("mvnplan-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(scratch_dir(), ignored);
    });
    return d;
  }();
  return dir;
}

/// Writes bytes to scratch_dir()/name and returns the path.
inline std::filesystem::path write_scratch(const std::string& name, const uint8_t* data, std::size_t size) {
  const std::filesystem::path p = scratch_dir() / name;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p;
}

/// Loads a ROS map.yaml (and the image it names) and rasterises it; bad input may only be refused
/// with InputError.
inline void load_ros_map(const std::filesystem::path& yaml) {
  try {
    const auto map = mvnplan::geometry::Map::load(yaml);
    (void)map.raster()->blocked_count();
  } catch (const mvnplan::geometry::InputError&) {
  }
}

}  // namespace mvnplan::fuzz
