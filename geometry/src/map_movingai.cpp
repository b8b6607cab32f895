// MovingAI grids (*.map) and scenarios (*.scen) (CONTRACT.md "Maps" 3; N. Sturtevant,
// "Benchmarks for Grid-Based Pathfinding", IEEE TCIAIG 2012).
#include <algorithm>
#include <charconv>
#include <cmath>

#include "internal.hpp"
#include "mvnplan/geometry/scenario.hpp"

namespace mvnplan::geometry::detail {
namespace {

// Splits into lines, dropping one trailing '\r' per line (CRLF files).
std::vector<std::string_view> split_lines(const std::string& text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    if (end == text.size()) break;
    start = end + 1;
  }
  return lines;
}

bool blank(std::string_view s) {
  for (const char c : s) {
    if (c != ' ' && c != '\t' && c != '\r') return false;
  }
  return true;
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> out;
  const bool tabs = line.find('\t') != std::string_view::npos;
  std::size_t i = 0;
  while (i < line.size()) {
    if (tabs) {
      std::size_t end = line.find('\t', i);
      if (end == std::string_view::npos) end = line.size();
      out.push_back(line.substr(i, end - i));
      i = end + 1;
      if (end == line.size()) break;
    } else {
      while (i < line.size() && line[i] == ' ') ++i;
      if (i >= line.size()) break;
      std::size_t end = line.find(' ', i);
      if (end == std::string_view::npos) end = line.size();
      out.push_back(line.substr(i, end - i));
      i = end;
    }
  }
  // Trim blanks around tab-separated fields.
  for (auto& f : out) {
    while (!f.empty() && f.front() == ' ') f.remove_prefix(1);
    while (!f.empty() && f.back() == ' ') f.remove_suffix(1);
  }
  return out;
}

bool parse_int(std::string_view s, long& out) {
  if (s.empty()) return false;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), out);
  return res.ec == std::errc() && res.ptr == s.data() + s.size();
}

bool parse_double(std::string_view s, double& out) {
  if (s.empty()) return false;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), out);
  return res.ec == std::errc() && res.ptr == s.data() + s.size() && std::isfinite(out);
}

std::string line_place(std::size_t index) { return "line " + std::to_string(index + 1); }

void check_cell_size(double cell_size, const std::string& src) {
  if (!std::isfinite(cell_size) || !(cell_size > 0.0)) {
    throw InputError(src, "cell size", "must be a positive finite number of metres, got " + fmt(cell_size));
  }
}

}  // namespace

Map load_movingai_map(const std::filesystem::path& path, double cell_size) {
  const std::string src = display(path);
  check_cell_size(cell_size, src);
  const std::string text = read_file(path);
  const auto lines = split_lines(text);
  long width = -1;
  long height = -1;
  std::size_t k = 0;
  bool saw_map = false;
  for (; k < lines.size(); ++k) {
    const std::string_view line = lines[k];
    if (blank(line)) continue;
    const auto fields = split_fields(line);
    if (fields.size() == 1 && fields[0] == "map") {
      saw_map = true;
      ++k;
      break;
    }
    if (fields.size() != 2) {
      throw InputError(src, line_place(k),
                       "expected a header line 'type|height|width VALUE' or 'map', got " + quote(line));
    }
    if (fields[0] == "type") continue;
    long* target = fields[0] == "height" ? &height : fields[0] == "width" ? &width : nullptr;
    if (target == nullptr) throw InputError(src, line_place(k), "unknown header key " + quote(fields[0]));
    if (!parse_int(fields[1], *target) || *target < 1) {
      throw InputError(src, line_place(k),
                       std::string(fields[0]) + " must be a positive integer, got " + quote(fields[1]));
    }
  }
  if (!saw_map) throw InputError(src, "header", "no 'map' line (not a MovingAI .map file?)");
  if (height < 0) throw InputError(src, "header", "no 'height' line");
  if (width < 0) throw InputError(src, "header", "no 'width' line");
  check_grid_size(src, "header", width, height);

  Raster raster;
  raster.width = static_cast<int>(width);
  raster.height = static_cast<int>(height);
  raster.resolution = cell_size;
  raster.origin = {0.0, 0.0};
  const auto w = static_cast<std::size_t>(width);
  const auto h = static_cast<std::size_t>(height);
  raster.blocked.assign(w * h, 1);
  std::size_t row = 0;
  for (; k < lines.size() && row < h; ++k, ++row) {
    const std::string_view line = lines[k];
    if (blank(line) && std::all_of(lines.begin() + static_cast<std::ptrdiff_t>(k), lines.end(), blank)) break;
    if (line.size() != w) {
      throw InputError(src, line_place(k),
                       "map row " + std::to_string(row) + " has " + std::to_string(line.size()) +
                           " characters, expected width " + std::to_string(width));
    }
    const std::size_t j = h - 1 - row;  // row 0 is the top of the map
    for (std::size_t i = 0; i < w; ++i) {
      const char c = line[i];
      raster.blocked[j * w + i] = (c == '.' || c == 'G' || c == 'S') ? 0 : 1;
    }
  }
  if (row < h) {
    throw InputError(
        src, "map rows",
        "expected " + std::to_string(height) + " rows, found " + std::to_string(row) + " (file ends)");
  }
  for (; k < lines.size(); ++k) {
    if (!blank(lines[k])) {
      throw InputError(src, line_place(k), "more map rows than the height " + std::to_string(height));
    }
  }
  return build_grid_map(src, path.stem().string(), std::move(raster));
}

namespace {

std::vector<ScenarioQuery> read_scen_impl(const std::filesystem::path& path, long map_width, long height,
                                          double cell_size, Vec2 origin) {
  const std::string src = display(path);
  check_cell_size(cell_size, src);
  const std::string text = read_file(path);
  const auto lines = split_lines(text);
  std::vector<ScenarioQuery> out;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const std::string_view line = lines[k];
    if (blank(line)) continue;
    const auto fields = split_fields(line);
    if (fields.size() >= 1 && fields[0] == "version") {
      if (k != 0 && !out.empty()) throw InputError(src, line_place(k), "'version' must come first");
      continue;
    }
    if (fields.size() != 9) {
      throw InputError(src, line_place(k),
                       "expected 9 fields (bucket map width height sx sy gx gy optimal), got " +
                           std::to_string(fields.size()));
    }
    long v[8] = {};
    static const char* names[] = {"bucket", "", "width", "height", "start x", "start y", "goal x", "goal y"};
    for (int f = 0; f < 8; ++f) {
      if (f == 1) continue;
      if (!parse_int(fields[static_cast<std::size_t>(f)], v[f]) || v[f] < 0) {
        throw InputError(src, line_place(k),
                         std::string(names[f]) + " must be a non-negative integer, got " +
                             quote(fields[static_cast<std::size_t>(f)]));
      }
    }
    double optimal = 0.0;
    if (!parse_double(fields[8], optimal) || optimal < 0.0) {
      throw InputError(src, line_place(k),
                       "optimal length must be a non-negative number, got " + quote(fields[8]));
    }
    const long w = v[2];
    const long h = v[3];
    if (h != height || (map_width >= 0 && w != map_width)) {
      throw InputError(src, line_place(k),
                       "scenario is for a " + std::to_string(w) + " x " + std::to_string(h) +
                           " map, but the map is " +
                           (map_width >= 0 ? std::to_string(map_width) : std::string("?")) + " x " +
                           std::to_string(height));
    }
    for (int f = 4; f < 8; f += 2) {
      if (v[f] >= w || v[f + 1] >= h) {
        throw InputError(src, line_place(k),
                         std::string(f == 4 ? "start" : "goal") + " cell (" + std::to_string(v[f]) + ", " +
                             std::to_string(v[f + 1]) + ") is outside the " + std::to_string(w) + " x " +
                             std::to_string(h) + " map");
      }
    }
    ScenarioQuery q;
    q.bucket = static_cast<int>(v[0]);
    q.map_name = std::string(fields[1]);
    q.start_col = static_cast<int>(v[4]);
    q.start_row = static_cast<int>(v[5]);
    q.goal_col = static_cast<int>(v[6]);
    q.goal_row = static_cast<int>(v[7]);
    const auto hd = static_cast<double>(height);
    q.start = {origin.x + (static_cast<double>(q.start_col) + 0.5) * cell_size,
               origin.y + (hd - static_cast<double>(q.start_row) - 0.5) * cell_size};
    q.goal = {origin.x + (static_cast<double>(q.goal_col) + 0.5) * cell_size,
              origin.y + (hd - static_cast<double>(q.goal_row) - 0.5) * cell_size};
    q.optimal_length_cells = optimal;
    q.optimal_length = optimal * cell_size;
    out.push_back(std::move(q));
  }
  return out;
}

}  // namespace
}  // namespace mvnplan::geometry::detail

namespace mvnplan::geometry {

std::vector<ScenarioQuery> read_scen(const std::filesystem::path& path, const Map& map) {
  const Raster* r = map.raster();
  if (r == nullptr) {
    throw InputError(detail::display(path), "scenario",
                     "needs a grid map, but " + detail::quote(map.source()) + " is a polygon map");
  }
  return detail::read_scen_impl(path, r->width, r->height, r->resolution, r->origin);
}

std::vector<ScenarioQuery> read_scen(const std::filesystem::path& path, int height, double cell_size) {
  if (height < 1) throw InputError(detail::display(path), "scenario", "map height must be positive");
  return detail::read_scen_impl(path, -1, height, cell_size, {0.0, 0.0});
}

}  // namespace mvnplan::geometry
