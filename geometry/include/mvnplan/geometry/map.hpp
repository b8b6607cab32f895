// Maps: polygon maps (*.json, "mvnplan-map/1"), ROS map_server maps (*.yaml + PGM/PNG) and
// MovingAI grids (*.map), all read into one immutable Map (CONTRACT.md "Maps").
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mvnplan/geometry/types.hpp"

namespace mvnplan::geometry {

namespace detail {
struct MapImpl;  // Exact (CGAL) data; see geometry/src/map_impl.hpp.
}

struct MapLoadOptions {
  /// Side of one MovingAI cell in metres (`--cell-size`); only used for *.map files.
  double cell_size = 1.0;
};

/// The cells of a grid map, as read from its file. Cell (i, j) covers
/// [origin.x + i*resolution, origin.x + (i+1)*resolution] x
/// [origin.y + j*resolution, origin.y + (j+1)*resolution]; j = 0 is the BOTTOM row (the
/// last image row / the last MovingAI row).
struct Raster {
  int width = 0;
  int height = 0;
  double resolution = 0.0;
  Vec2 origin{};
  /// width*height bytes, 1 = blocked (occupied or unknown), index j*width + i.
  std::vector<uint8_t> blocked;

  [[nodiscard]] bool is_blocked(int i, int j) const {
    return blocked[static_cast<std::size_t>(j) * static_cast<std::size_t>(width) +
                   static_cast<std::size_t>(i)] != 0;
  }
  [[nodiscard]] std::size_t blocked_count() const;
};

/// An immutable map; cheap to copy (the contents are shared).
///
/// Everything outside bounds() is blocked. obstacles() are simple counter-clockwise
/// polygons; for grid maps they are the blocked cells merged into rectangles (runs of a row,
/// then equal runs of consecutive rows), so drawing them draws exactly the blocked cells.
class Map {
 public:
  /// Reads a map, choosing the format by extension: .json (polygon map), .yaml/.yml (ROS
  /// map_server), .map (MovingAI). Throws InputError on any bad input.
  static Map load(const std::filesystem::path& path, const MapLoadOptions& options = {});

  /// A polygon map built in memory (same checks as a .json file; `name` stands for the file
  /// name in error messages).
  static Map from_polygons(std::string name, const Bounds& bounds, std::vector<Polygon> obstacles);
  /// A grid map built in memory (raster.blocked must have width*height entries).
  static Map from_raster(std::string name, Raster raster);

  /// The file the map was read from (as given), or the name given to from_*().
  [[nodiscard]] const std::string& source() const;
  [[nodiscard]] const std::string& name() const;
  /// {xmin, ymin, xmax, ymax}. For grid maps xmax = origin.x + width*resolution in double
  /// arithmetic (the exact bound is in the internal data).
  [[nodiscard]] const Bounds& bounds() const;
  /// Metres per cell of a grid map; empty for polygon maps.
  [[nodiscard]] std::optional<double> native_resolution() const;
  /// Obstacles as double polygons (for drawing and quick checks), CCW, simple.
  [[nodiscard]] const std::vector<Polygon>& obstacles() const;
  /// The cells of a grid map, or nullptr for a polygon map.
  [[nodiscard]] const Raster* raster() const;
  [[nodiscard]] bool is_grid() const { return raster() != nullptr; }

  /// The exact data; only usable where geometry/src/map_impl.hpp is included.
  [[nodiscard]] const detail::MapImpl& impl() const { return *impl_; }

  explicit Map(std::shared_ptr<const detail::MapImpl> impl) : impl_(std::move(impl)) {}

 private:
  std::shared_ptr<const detail::MapImpl> impl_;
};

}  // namespace mvnplan::geometry
