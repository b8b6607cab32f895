// MovingAI scenario files (*.scen): start/goal queries on a MovingAI grid.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "mvnplan/geometry/map.hpp"
#include "mvnplan/geometry/types.hpp"

namespace mvnplan::geometry {

/// One line of a .scen file. Cells are (column, row) with row 0 at the top of the map file;
/// the world points follow CONTRACT.md: ((sx+0.5)*s, (H-sy-0.5)*s) for cell size s and map
/// height H (plus the map origin, which is (0, 0) for *.map files).
struct ScenarioQuery {
  int bucket = 0;
  std::string map_name;
  int start_col = 0;
  int start_row = 0;
  int goal_col = 0;
  int goal_row = 0;
  Vec2 start{};
  Vec2 goal{};
  /// The file's optimal (octile) length, in cells.
  double optimal_length_cells = 0.0;
  /// The same in metres: optimal_length_cells * s.
  double optimal_length = 0.0;
};

/// Reads a .scen file for a grid map (its height, cell size and origin are used, and the
/// width/height on each line must match the map). Throws InputError on bad input, on a
/// polygon map, and on a start or goal outside the map.
[[nodiscard]] std::vector<ScenarioQuery> read_scen(const std::filesystem::path& path, const Map& map);

/// The same without a map: map height H in cells and cell size s (origin (0, 0)). Each
/// line's height must equal H and its start/goal must lie inside its own width x height.
[[nodiscard]] std::vector<ScenarioQuery> read_scen(const std::filesystem::path& path, int height,
                                                   double cell_size);

}  // namespace mvnplan::geometry
