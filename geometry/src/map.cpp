// Map loading: choose the reader by extension (CONTRACT.md "Maps (chosen by file extension)").
#include "mvnplan/geometry/map.hpp"

#include <algorithm>
#include <cmath>

#include "internal.hpp"

namespace mvnplan::geometry {

std::size_t Raster::blocked_count() const {
  return static_cast<std::size_t>(
      std::count_if(blocked.begin(), blocked.end(), [](uint8_t b) { return b != 0; }));
}

Map Map::load(const std::filesystem::path& path, const MapLoadOptions& options) {
  const std::string ext = detail::lower_extension(path);
  if (ext == ".json") return detail::load_json_map(path);
  if (ext == ".yaml" || ext == ".yml") return detail::load_ros_map(path);
  if (ext == ".map") return detail::load_movingai_map(path, options.cell_size);
  throw InputError(detail::display(path), "file name",
                   "unknown map format " + detail::quote(ext.empty() ? std::string("(no extension)") : ext) +
                       "; expected .json (polygon map), .yaml/.yml (ROS map_server) or .map (MovingAI)");
}

Map Map::from_polygons(std::string name, const Bounds& bounds, std::vector<Polygon> obstacles) {
  std::string source = name;
  return detail::build_polygon_map(std::move(source), std::move(name), bounds, std::move(obstacles));
}

Map Map::from_raster(std::string name, Raster raster) {
  detail::check_grid_size(name, "raster", raster.width, raster.height);
  if (raster.blocked.size() !=
      static_cast<std::size_t>(raster.width) * static_cast<std::size_t>(raster.height)) {
    throw InputError(name, "raster",
                     "has " + std::to_string(raster.blocked.size()) + " cells, expected width*height");
  }
  if (!std::isfinite(raster.resolution) || !(raster.resolution > 0.0)) {
    throw InputError(name, "raster",
                     "resolution must be a positive finite number, got " + detail::fmt(raster.resolution));
  }
  if (!std::isfinite(raster.origin.x) || !std::isfinite(raster.origin.y)) {
    throw InputError(name, "raster", "origin must be finite");
  }
  std::string source = name;
  return detail::build_grid_map(std::move(source), std::move(name), std::move(raster));
}

}  // namespace mvnplan::geometry
