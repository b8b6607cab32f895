// From a map and a robot (geometry/) to a configuration-space model: rasterise, the robot's
// sector masks, build. The pipeline every verb of the command line shares (target
// mvnplan::cspace_geometry, so cspace/ itself stays free of geometry).
#pragma once

#include <optional>
#include <string>

#include "mvnplan/cspace/cspace.hpp"
#include "mvnplan/cspace/frame.hpp"
#include "mvnplan/geometry/geometry.hpp"

namespace mvnplan::cspace {

struct ModelOptions {
  int sectors = 64;
  std::optional<double> resolution;
  Construction construction = Construction::Dilation;
  int max_log2_side = 12;
  /// A model of part of the map only (the local refinement, docs/narrow_passages.md): the grid
  /// starts at the window's lower-left corner and its power-of-two side covers the window.
  /// The model stays exact for the whole map: cells are rasterised against every obstacle and
  /// the map bounds, and the robot may not leave the grid (cells outside it count as blocked).
  std::optional<geometry::Bounds> window = std::nullopt;
};

struct BuiltModel {
  geometry::GridSpec grid;
  GridFrame frame;
  geometry::BlockedGrid blocked;
  Model model;
  double rasterize_ms = 0;
  double masks_ms = 0;
  double build_ms = 0;
};

/// Throws geometry::InputError for bad options (sectors, resolution, a robot that cannot fit).
[[nodiscard]] BuiltModel build_model(const geometry::Map& map, const geometry::Robot& robot, const ModelOptions& options);

/// Peak resident memory of this process so far, in MiB.
[[nodiscard]] double peak_memory_mib();

}  // namespace mvnplan::cspace
