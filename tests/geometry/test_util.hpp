// Helpers shared by the geometry tests: temporary files, the public maps, error checks.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "mvnplan/geometry/error.hpp"

namespace mvnplan::geometry::test {

/// A public map shipped with the project, under data/maps/ (data/maps/MANIFEST.md).
inline std::filesystem::path public_map(const std::string& relative) {
  return std::filesystem::path(MVNPLAN_MAPS_DIR) / relative;
}

/// A fresh directory per test, removed at the end.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info ? info->test_suite_name() : "t") + "_" + (info ? info->name() : "t");
    for (char& c : name) {
      if (c == '/') c = '_';
    }
    path_ = std::filesystem::temp_directory_path() /
            ("mvnplan_geometry_" + std::to_string(::getpid()) + "_" + name);
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  /// Writes bytes to path()/name and returns the full path.
  std::filesystem::path write(const std::string& name, const std::string& bytes) const {
    const auto p = path_ / name;
    std::ofstream out(p, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return p;
  }

 private:
  std::filesystem::path path_;
};

inline std::string read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Runs fn, expects an InputError whose message is one line, names `file` (a substring of
/// the source) and contains every one of `problem_parts`.
inline void expect_input_error(const std::function<void()>& fn, const std::string& file,
                               const std::vector<std::string>& problem_parts) {
  try {
    fn();
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_NE(e.source().find(file), std::string::npos)
        << "source '" << e.source() << "' should name " << file;
    EXPECT_EQ(what.rfind(e.source(), 0), 0U) << what;
    for (const auto& part : problem_parts) {
      EXPECT_NE(what.find(part), std::string::npos)
          << "message '" << what << "' should contain '" << part << "'";
    }
    return;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got another exception: " << e.what();
    return;
  }
  ADD_FAILURE() << "expected InputError naming " << file;
}

// ---- Image writers (independent of the library's readers) -------------------------------

inline std::string pgm_p5(int w, int h, const std::vector<int>& pixels, int maxval = 255) {
  std::string s = "P5\n# test image\n" + std::to_string(w) + " " + std::to_string(h) + "\n" +
                  std::to_string(maxval) + "\n";
  for (const int v : pixels) {
    if (maxval > 255) s.push_back(static_cast<char>((v >> 8) & 0xff));
    s.push_back(static_cast<char>(v & 0xff));
  }
  return s;
}

inline std::string pgm_p2(int w, int h, const std::vector<int>& pixels, int maxval = 255) {
  std::string s = "P2\n" + std::to_string(w) + " " + std::to_string(h) + "\n" + std::to_string(maxval) + "\n";
  for (std::size_t k = 0; k < pixels.size(); ++k)
    s += std::to_string(pixels[k]) + ((k + 1) % 8 == 0 ? "\n" : " ");
  return s;
}

inline uint32_t crc32(const std::string& data) {
  uint32_t c = 0xffffffffU;
  for (const char ch : data) {
    c ^= static_cast<uint8_t>(ch);
    for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xedb88320U ^ (c >> 1U) : c >> 1U;
  }
  return c ^ 0xffffffffU;
}

inline void put_be32(std::string& s, uint32_t v) {
  for (int k = 3; k >= 0; --k) s.push_back(static_cast<char>((v >> (8 * k)) & 0xffU));
}

inline std::string png_chunk(const std::string& type, const std::string& data) {
  std::string out;
  put_be32(out, static_cast<uint32_t>(data.size()));
  const std::string body = type + data;
  out += body;
  put_be32(out, crc32(body));
  return out;
}

/// A minimal PNG (zlib "stored" blocks, filter 0). color_type: 0 gray, 2 RGB, 4 gray+alpha,
/// 6 RGBA; bit_depth 8 or 16. `samples` holds every channel value, row-major.
inline std::string png_image(int w, int h, int color_type, int bit_depth, const std::vector<int>& samples) {
  const int channels = color_type == 0 ? 1 : color_type == 2 ? 3 : color_type == 4 ? 2 : 4;
  std::string raw;
  std::size_t k = 0;
  for (int y = 0; y < h; ++y) {
    raw.push_back('\0');
    for (int x = 0; x < w * channels; ++x) {
      const int v = samples[k++];
      if (bit_depth == 16) raw.push_back(static_cast<char>((v >> 8) & 0xff));
      raw.push_back(static_cast<char>(v & 0xff));
    }
  }
  std::string z = "\x78\x01";
  std::size_t pos = 0;
  do {
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - pos);
    const bool last = pos + n == raw.size();
    z.push_back(last ? '\x01' : '\x00');
    z.push_back(static_cast<char>(n & 0xff));
    z.push_back(static_cast<char>(n >> 8));
    z.push_back(static_cast<char>(~n & 0xff));
    z.push_back(static_cast<char>((~n >> 8) & 0xff));
    z += raw.substr(pos, n);
    pos += n;
  } while (pos < raw.size());
  uint32_t a = 1, b = 0;
  for (const char ch : raw) {
    a = (a + static_cast<uint8_t>(ch)) % 65521U;
    b = (b + a) % 65521U;
  }
  put_be32(z, (b << 16U) | a);
  std::string ihdr;
  put_be32(ihdr, static_cast<uint32_t>(w));
  put_be32(ihdr, static_cast<uint32_t>(h));
  ihdr.push_back(static_cast<char>(bit_depth));
  ihdr.push_back(static_cast<char>(color_type));
  ihdr += std::string("\0\0\0", 3);
  return std::string("\x89PNG\r\n\x1a\n", 8) + png_chunk("IHDR", ihdr) + png_chunk("IDAT", z) +
         png_chunk("IEND", "");
}

/// A map_server YAML.
inline std::string ros_yaml(const std::string& image, double resolution, const std::string& origin,
                            int negate, double occupied, double free_thresh, const std::string& extra = "") {
  return "image: " + image + "\nresolution: " + std::to_string(resolution) + "\norigin: " + origin +
         "\nnegate: " + std::to_string(negate) + "\noccupied_thresh: " + std::to_string(occupied) +
         "\nfree_thresh: " + std::to_string(free_thresh) + "\n" + extra;
}

}  // namespace mvnplan::geometry::test
