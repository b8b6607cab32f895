#include "output.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <unistd.h>

#include "mvnplan/geometry/error.hpp"

namespace mvnplan::app {

void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::random_device seed;
  std::string name = ".";
  name.append(path.filename().string());
  name.append(".tmp");
  name.append(std::to_string(::getpid()));
  name.push_back('-');
  name.append(std::to_string(seed()));
  const std::filesystem::path temp = dir / name;
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw geometry::InputError(path.string(), "output", std::string("cannot be written: ") + std::strerror(errno));
    }
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(temp, ignored);
      throw geometry::InputError(path.string(), "output", "writing failed (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    std::filesystem::remove(temp, ec);
    throw geometry::InputError(path.string(), "output", "cannot be renamed into place: " + ec.message());
  }
}

}  // namespace mvnplan::app
