// Internal, CGAL-free helpers of mvnplan::geometry (not installed, not for other targets).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "mvnplan/geometry/error.hpp"
#include "mvnplan/geometry/map.hpp"
#include "mvnplan/geometry/robot.hpp"
#include "mvnplan/geometry/types.hpp"

namespace mvnplan::geometry::detail {

// Allocation guards: no input can make us allocate more than this.
inline constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t{512} << 20;  // 512 MiB
inline constexpr std::int64_t kMaxImageSide = 65536;
inline constexpr std::int64_t kMaxImagePixels = std::int64_t{1} << 26;  // 67 M cells

/// The whole file, binary. InputError(path, "file", ...) if missing, a directory,
/// unreadable, larger than kMaxFileBytes or empty.
std::string read_file(const std::filesystem::path& path);
/// The path as the user wrote it, for messages.
std::string display(const std::filesystem::path& path);
/// Shortest round-trip decimal of x ("0.05", "1e+300", "nan", "inf").
std::string fmt(double x);
/// 'text', shortened to 40 characters, control characters escaped.
std::string quote(std::string_view text);
/// Throws InputError unless 1 <= w, h <= kMaxImageSide and w*h <= kMaxImagePixels.
void check_grid_size(const std::string& source, const std::string& place, std::int64_t width,
                     std::int64_t height);
/// Lower-case extension with the dot (".yaml").
std::string lower_extension(const std::filesystem::path& path);

// Parsers (CGAL-free), each returning a Map built by the exact constructors below.
Map load_json_map(const std::filesystem::path& path);
Map load_ros_map(const std::filesystem::path& path);
Map load_movingai_map(const std::filesystem::path& path, double cell_size);

/// An image as gray levels at the file's full precision: value v of pixel (col, row), row 0 at
/// the top, 0 <= v <= maxval; the brightness is v / maxval. A colour pixel's v is R + G + B
/// (maxval three times the channel's), so v / maxval is map_server's mean of the channels.
/// `alpha` (0 transparent .. alpha_max opaque) is there when the image has an alpha channel
/// or a tRNS chunk, else empty.
struct GrayImage {
  int width = 0;
  int height = 0;
  int maxval = 255;
  std::vector<uint32_t> pixels;  // row-major, row 0 first
  int alpha_max = 0;
  std::vector<uint16_t> alpha;
};
/// PGM (P5 binary, P2 ASCII; maxval up to 65535) or PNG (libpng; 1, 2, 4, 8 or 16 bits, gray,
/// gray + alpha, palette, RGB, RGBA; 16 bits kept), chosen by magic bytes.
GrayImage read_gray_image(const std::filesystem::path& path, const std::string& source);
GrayImage parse_pgm(const std::string& bytes, const std::string& source);

// Exact constructors (exact_map.cpp, CGAL): validate and build.
/// Checks (messages name obstacle k as "obstacles[k]"): bounds finite and non-empty; each
/// obstacle >= 3 finite vertices, no repeated consecutive vertex, not all collinear, simple.
Map build_polygon_map(std::string source, std::string name, const Bounds& bounds,
                      std::vector<Polygon> obstacles);
Map build_grid_map(std::string source, std::string name, Raster raster);

/// Exact footprint checks (exact_robot.cpp, CGAL): returns the footprint counter-clockwise
/// with collinear middle vertices dropped, or throws InputError(source, place, ...).
std::vector<Vec2> normalise_footprint(const std::vector<Vec2>& footprint, const std::string& source,
                                      const std::string& place);

}  // namespace mvnplan::geometry::detail
