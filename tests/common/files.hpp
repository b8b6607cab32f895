// For the tests that run the program: where it is, a whole file as text, and a folder of this
// test process under the system's temporary folder.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace mvnplan::testing_files {

/// The program the tests run (each test target defines MVNPLAN_BINARY_DIR).
inline const std::string kBinary = MVNPLAN_BINARY_DIR "/app/mvnplan";

/// The file's bytes ("" when it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// TMP/PREFIX-PID, created on first use.
inline std::filesystem::path process_dir(const std::string& prefix) {
  std::filesystem::path d = std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace mvnplan::testing_files
