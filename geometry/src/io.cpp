#include <array>
#include "mvnplan/core/number_text.hpp"
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <system_error>

#include "internal.hpp"

namespace mvnplan::geometry::detail {

std::string display(const std::filesystem::path& path) { return path.string(); }

std::string read_file(const std::filesystem::path& path) {
  const std::string src = display(path);
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    throw InputError(src, "file", "cannot open: no such file");
  }
  if (std::filesystem::is_directory(status)) throw InputError(src, "file", "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(src, "file", std::string("cannot open: ") + std::strerror(errno));
  const auto size =
      std::filesystem::is_regular_file(status) ? std::filesystem::file_size(path, ec) : std::uintmax_t{0};
  if (!ec && size > kMaxFileBytes) {
    throw InputError(src, "file",
                     "is " + std::to_string(size) + " bytes, more than the " + std::to_string(kMaxFileBytes) +
                         "-byte limit");
  }
  std::string data;
  std::array<char, 1 << 16> buffer{};
  while (in) {
    in.read(buffer.data(), buffer.size());
    data.append(buffer.data(), static_cast<std::size_t>(in.gcount()));
    if (data.size() > kMaxFileBytes) {
      throw InputError(src, "file", "is larger than the " + std::to_string(kMaxFileBytes) + "-byte limit");
    }
  }
  if (in.bad()) throw InputError(src, "file", "read error");
  if (data.empty()) throw InputError(src, "file", "is empty");
  return data;
}

std::string fmt(double x) { return shortest_text(x); }

std::string quote(std::string_view text) {
  std::string out = "'";
  std::size_t n = 0;
  for (const char c : text) {
    if (++n > 40) {
      out += "...";
      break;
    }
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      std::array<char, 8> esc{};
      std::snprintf(esc.data(), esc.size(), "\\x%02x", u);
      out += esc.data();
    } else {
      out += c;
    }
  }
  return out + "'";
}

void check_grid_size(const std::string& source, const std::string& place, std::int64_t width,
                     std::int64_t height) {
  if (width < 1 || height < 1) {
    throw InputError(source, place,
                     "size " + std::to_string(width) + " x " + std::to_string(height) + " is empty");
  }
  if (width > kMaxImageSide || height > kMaxImageSide || width * height > kMaxImagePixels) {
    throw InputError(source, place,
                     "size " + std::to_string(width) + " x " + std::to_string(height) +
                         " is too large (limit " + std::to_string(kMaxImageSide) + " per side and " +
                         std::to_string(kMaxImagePixels) + " cells)");
  }
}

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace mvnplan::geometry::detail
