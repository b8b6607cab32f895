// ROS map_server maps: a YAML file and its PGM or PNG image (CONTRACT.md "Maps" 2).
#include <png.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>

#include "internal.hpp"

namespace mvnplan::geometry::detail {
namespace {

// ---------------------------------------------------------------------------------------
// PNG through libpng's classic API. libpng reports errors by longjmp, so the two functions
// that call it hold only trivially destructible locals; buffers live in the caller.

struct PngSource {
  const unsigned char* data;
  std::size_t size;
  std::size_t pos;
};

struct PngState {
  char message[256];
  png_uint_32 width;
  png_uint_32 height;
  int channels;
  int bit_depth;
  int color_type;
  std::size_t rowbytes;
};

void png_error_to_state(png_structp png, png_const_charp msg) {
  auto* state = static_cast<PngState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof state->message, "%s", msg != nullptr ? msg : "libpng error");
  png_longjmp(png, 1);
}

void png_ignore_warning(png_structp /*png*/, png_const_charp /*msg*/) {}

void png_read_from_memory(png_structp png, png_bytep out, png_size_t length) {
  auto* in = static_cast<PngSource*>(png_get_io_ptr(png));
  if (length > in->size - in->pos) png_error(png, "file is truncated");
  std::memcpy(out, in->data + in->pos, length);
  in->pos += length;
}

// Reads the header and sets the transformations: palette -> RGB, gray < 8 bits -> 8 bits,
// tRNS -> alpha, 16 bits -> 8 bits (scaled). Returns false with state.message on error.
bool png_read_header(png_structp png, png_infop info, PngState& state) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_user_limits(png, static_cast<png_uint_32>(kMaxImageSide), static_cast<png_uint_32>(kMaxImageSide));
  png_read_info(png, info);
  png_set_expand(png);  // palette -> RGB, gray below 8 bits -> 8, tRNS -> alpha; 16 bits stay 16
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  state.width = png_get_image_width(png, info);
  state.height = png_get_image_height(png, info);
  state.channels = png_get_channels(png, info);
  state.bit_depth = png_get_bit_depth(png, info);
  state.color_type = png_get_color_type(png, info);
  state.rowbytes = png_get_rowbytes(png, info);
  return true;
}

bool png_read_rows(png_structp png, png_infop info, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, info);
  return true;
}

GrayImage parse_png(const std::string& bytes, const std::string& source) {
  PngState state{};
  PngSource in{reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), 0};
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, png_error_to_state, png_ignore_warning);
  if (png == nullptr) throw InputError(source, "PNG", "libpng could not start");
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw InputError(source, "PNG", "libpng could not start");
  }
  struct Guard {
    png_structp* png;
    png_infop* info;
    ~Guard() { png_destroy_read_struct(png, info, nullptr); }
  } guard{&png, &info};
  png_set_read_fn(png, &in, png_read_from_memory);

  if (!png_read_header(png, info, state)) throw InputError(source, "PNG header", state.message);
  check_grid_size(source, "PNG header", state.width, state.height);
  const std::size_t bytes_per_sample = state.bit_depth == 16 ? 2 : 1;
  if (state.channels < 1 || state.channels > 4 || (state.bit_depth != 8 && state.bit_depth != 16) ||
      state.rowbytes != state.width * static_cast<std::size_t>(state.channels) * bytes_per_sample) {
    throw InputError(source, "PNG header", "unsupported pixel layout");
  }
  std::vector<unsigned char> data(state.rowbytes * state.height);
  std::vector<png_bytep> rows(state.height);
  for (png_uint_32 r = 0; r < state.height; ++r) rows[r] = data.data() + r * state.rowbytes;
  if (!png_read_rows(png, info, rows.data())) throw InputError(source, "PNG data", state.message);

  GrayImage img;
  img.width = static_cast<int>(state.width);
  img.height = static_cast<int>(state.height);
  const bool colour = (state.color_type & PNG_COLOR_MASK_COLOR) != 0;
  const bool has_alpha = (state.color_type & PNG_COLOR_MASK_ALPHA) != 0;
  const int sample_max = state.bit_depth == 16 ? 65535 : 255;
  // map_server averages R, G and B (a gray pixel is R = G = B); we keep the sum at full
  // precision, so maxval is three times the channel's.
  img.maxval = 3 * sample_max;
  const std::size_t count = static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height);
  img.pixels.resize(count);
  if (has_alpha) {
    img.alpha_max = sample_max;
    img.alpha.resize(count);
  }
  const auto ch = static_cast<std::size_t>(state.channels);
  const auto sample = [&](std::size_t k, std::size_t c) -> uint32_t {
    const unsigned char* p = data.data() + (k * ch + c) * bytes_per_sample;
    return bytes_per_sample == 2 ? (uint32_t{p[0]} << 8U) | p[1] : p[0];  // PNG samples are big-endian
  };
  for (std::size_t k = 0; k < count; ++k) {
    img.pixels[k] = colour ? sample(k, 0) + sample(k, 1) + sample(k, 2) : 3 * sample(k, 0);
    if (has_alpha) img.alpha[k] = static_cast<uint16_t>(sample(k, ch - 1));
  }
  return img;
}

// ---------------------------------------------------------------------------------------
// YAML helpers.

std::string yaml_kind(const YAML::Node& n) {
  if (n.IsMap()) return "a mapping";
  if (n.IsSequence()) return "a list";
  if (n.IsNull()) return "nothing";
  return quote(n.Scalar());
}

std::string key_place(const std::string& key) { return "key '" + key + "'"; }

YAML::Node yaml_required(const YAML::Node& root, const std::string& key, const std::string& src) {
  const YAML::Node n = root[key];
  if (!n.IsDefined() || n.IsNull()) throw InputError(src, key_place(key), "is missing");
  return n;
}

double yaml_number(const YAML::Node& n, const std::string& src, const std::string& place) {
  if (!n.IsScalar()) throw InputError(src, place, "expected a number, got " + yaml_kind(n));
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw InputError(src, place, "expected a number, got " + quote(n.Scalar()));
  }
  if (!std::isfinite(v)) throw InputError(src, place, "must be a finite number, got " + quote(n.Scalar()));
  return v;
}

double yaml_fraction(const YAML::Node& root, const std::string& key, const std::string& src) {
  const double v = yaml_number(yaml_required(root, key, src), src, key_place(key));
  if (v < 0.0 || v > 1.0) throw InputError(src, key_place(key), "must be in [0, 1], got " + fmt(v));
  return v;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// PGM: P5 (binary) and P2 (ASCII), 8 or 16 bits (maxval up to 65535).

GrayImage parse_pgm(const std::string& bytes, const std::string& source) {
  if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != '5' && bytes[1] != '2')) {
    throw InputError(source, "header", "not a PGM file (expected magic P5 or P2)");
  }
  const bool binary = bytes[1] == '5';
  std::size_t pos = 2;
  auto is_space = [](char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
  };
  auto skip_space_and_comments = [&] {
    while (pos < bytes.size()) {
      if (is_space(bytes[pos])) {
        ++pos;
      } else if (bytes[pos] == '#') {
        while (pos < bytes.size() && bytes[pos] != '\n' && bytes[pos] != '\r') ++pos;
      } else {
        break;
      }
    }
  };
  // Reads an unsigned decimal token of at most 9 digits; -1 if there is none.
  auto read_uint = [&]() -> long {
    skip_space_and_comments();
    long v = 0;
    int digits = 0;
    while (pos < bytes.size() && bytes[pos] >= '0' && bytes[pos] <= '9') {
      if (++digits > 9) return -2;
      v = v * 10 + (bytes[pos] - '0');
      ++pos;
    }
    if (digits == 0) return -1;
    if (pos < bytes.size() && !is_space(bytes[pos]) && bytes[pos] != '#') return -1;
    return v;
  };
  const char* names[] = {"width", "height", "maxval"};
  long header[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    header[k] = read_uint();
    if (header[k] == -2) {
      throw InputError(source, "header", std::string(names[k]) + " is absurdly large");
    }
    if (header[k] < 0) {
      throw InputError(source, "header",
                       std::string("expected the ") + names[k] + " as a decimal number" +
                           (pos >= bytes.size() ? " (file ends)" : ""));
    }
  }
  check_grid_size(source, "header", header[0], header[1]);
  if (header[2] < 1 || header[2] > 65535) {
    throw InputError(source, "header", "maxval must be in [1, 65535], got " + std::to_string(header[2]));
  }
  GrayImage img;
  img.width = static_cast<int>(header[0]);
  img.height = static_cast<int>(header[1]);
  img.maxval = static_cast<int>(header[2]);
  const std::size_t count = static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height);

  if (binary) {
    if (pos >= bytes.size() || !is_space(bytes[pos])) {
      throw InputError(source, "header", "expected one whitespace character after maxval");
    }
    ++pos;  // exactly one whitespace character before the raster
    const std::size_t bps = img.maxval < 256 ? 1 : 2;
    const std::size_t need = count * bps;
    const std::size_t have = bytes.size() - pos;
    if (have < need) {
      throw InputError(source, "pixel data",
                       "truncated: expected " + std::to_string(need) + " bytes for " +
                           std::to_string(img.width) + " x " + std::to_string(img.height) +
                           " pixels, found " + std::to_string(have));
    }
    img.pixels.resize(count);
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + pos);
    for (std::size_t k = 0; k < count; ++k) {
      const unsigned v = bps == 1 ? p[k] : (unsigned{p[2 * k]} << 8U) | p[2 * k + 1];
      if (v > static_cast<unsigned>(img.maxval)) {
        throw InputError(source, "pixel " + std::to_string(k),
                         "value " + std::to_string(v) + " exceeds maxval " + std::to_string(img.maxval));
      }
      img.pixels[k] = v;
    }
  } else {
    img.pixels.reserve(count);
    for (std::size_t k = 0; k < count; ++k) {
      const long v = read_uint();
      if (v == -1 && pos >= bytes.size()) {
        throw InputError(
            source, "pixel data",
            "truncated: expected " + std::to_string(count) + " values, found " + std::to_string(k));
      }
      if (v < 0 || v > img.maxval) {
        throw InputError(source, "pixel " + std::to_string(k),
                         "expected a value in [0, " + std::to_string(img.maxval) + "]");
      }
      img.pixels.push_back(static_cast<uint32_t>(v));
    }
  }
  return img;
}

GrayImage read_gray_image(const std::filesystem::path& path, const std::string& source) {
  const std::string bytes = read_file(path);
  if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '5' || bytes[1] == '2'))
    return parse_pgm(bytes, source);
  static constexpr unsigned char kPngMagic[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), kPngMagic, 8) == 0) return parse_png(bytes, source);
  throw InputError(source, "header", "not a PGM (P5 or P2) or PNG image");
}

Map load_ros_map(const std::filesystem::path& path) {
  const std::string src = display(path);
  const std::string text = read_file(path);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(
        src, "line " + std::to_string(e.mark.line + 1) + ", column " + std::to_string(e.mark.column + 1),
        "malformed YAML: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(src, "YAML", std::string("malformed YAML: ") + e.what());
  }
  if (!root.IsMap()) {
    throw InputError(src, "top level",
                     "expected a mapping with keys image, resolution, origin, ..., got " + yaml_kind(root));
  }
  const YAML::Node image_node = yaml_required(root, "image", src);
  if (!image_node.IsScalar() || image_node.Scalar().empty()) {
    throw InputError(src, key_place("image"), "expected the image file name, got " + yaml_kind(image_node));
  }
  const double resolution = yaml_number(yaml_required(root, "resolution", src), src, key_place("resolution"));
  if (!(resolution > 0.0)) {
    throw InputError(src, key_place("resolution"),
                     "must be a positive number of metres per pixel, got " + fmt(resolution));
  }
  const YAML::Node origin = yaml_required(root, "origin", src);
  if (!origin.IsSequence() || origin.size() < 2 || origin.size() > 3) {
    throw InputError(src, key_place("origin"), "expected [x, y, yaw], got " + yaml_kind(origin));
  }
  const double ox = yaml_number(origin[0], src, "origin[0]");
  const double oy = yaml_number(origin[1], src, "origin[1]");
  const double yaw = origin.size() == 3 ? yaml_number(origin[2], src, "origin[2]") : 0.0;
  if (yaw != 0.0) {
    throw InputError(src, "origin[2]",
                     "a rotated map (yaw " + fmt(yaw) + " rad) is not supported; only yaw 0");
  }
  const YAML::Node negate_node = yaml_required(root, "negate", src);
  const std::string negate_text = negate_node.IsScalar() ? negate_node.Scalar() : std::string();
  bool negate = false;
  if (negate_text == "1" || negate_text == "true" || negate_text == "True") {
    negate = true;
  } else if (negate_text != "0" && negate_text != "false" && negate_text != "False") {
    throw InputError(src, key_place("negate"), "must be 0 or 1, got " + yaml_kind(negate_node));
  }
  const double occupied_thresh = yaml_fraction(root, "occupied_thresh", src);
  const double free_thresh = yaml_fraction(root, "free_thresh", src);
  (void)occupied_thresh;  // occupied and unknown both block, so only free_thresh decides
  bool scale_mode = false;  // map_server's default mode is trinary
  if (const YAML::Node mode = root["mode"]; mode.IsDefined() && !mode.IsNull()) {
    const std::string m = mode.IsScalar() ? mode.Scalar() : std::string();
    if (m == "raw") {
      throw InputError(src, key_place("mode"), "mode 'raw' is not supported (use trinary or scale)");
    }
    if (m != "trinary" && m != "scale") {
      throw InputError(src, key_place("mode"), "expected trinary or scale, got " + yaml_kind(mode));
    }
    scale_mode = m == "scale";
  }

  std::filesystem::path image_path(image_node.Scalar());
  if (image_path.is_relative()) image_path = path.parent_path() / image_path;
  const GrayImage img = read_gray_image(image_path, display(image_path));

  Raster raster;
  raster.width = img.width;
  raster.height = img.height;
  raster.resolution = resolution;
  raster.origin = {ox, oy};
  raster.blocked.resize(img.pixels.size());
  // As map_server (nav2_map_server loadMapFromFile): the brightness is the mean of R, G and B,
  // and in trinary mode of the alpha channel too; occupancy p = 1 - brightness (brightness when
  // negate); free only when p < free_thresh. In scale mode a pixel that is not fully opaque
  // is unknown. Occupied, unknown and (scale) in-between pixels all block.
  const auto w = static_cast<std::size_t>(img.width);
  const auto h = static_cast<std::size_t>(img.height);
  const bool alpha = !img.alpha.empty();
  for (std::size_t row = 0; row < h; ++row) {
    const std::size_t j = h - 1 - row;  // image row 0 is the top of the map
    for (std::size_t i = 0; i < w; ++i) {
      const std::size_t k = row * w + i;
      double v = img.pixels[k], maxval = img.maxval;
      if (alpha && !scale_mode) {
        v += img.alpha[k];
        maxval += img.alpha_max;
      }
      const double p = negate ? v / maxval : (maxval - v) / maxval;
      const bool transparent = alpha && scale_mode && img.alpha[k] != img.alpha_max;
      raster.blocked[j * w + i] = !transparent && p < free_thresh ? 0 : 1;
    }
  }
  return build_grid_map(src, path.stem().string(), std::move(raster));
}

}  // namespace mvnplan::geometry::detail
