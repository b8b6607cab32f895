// From a map and a robot (geometry/) to a configuration-space model: rasterise, the robot's
// sector masks, build. The pipeline every verb of the command line shares (target
// mvnplan::cspace_geometry, so cspace/ itself stays free of geometry).
#pragma once

#include <cstdint>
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
  /// Refuse (InputError) a model whose estimated memory (estimate_model_bytes) exceeds this
  /// many bytes, before anything large is allocated; 0: no limit.
  std::uint64_t max_memory_bytes = 0;
};

/// build_model's refusal (InputError, place "model size") of a model whose estimated memory
/// exceeds ModelOptions::max_memory_bytes.
class ModelTooLarge : public geometry::InputError {
 public:
  /// The names in the message: of the limit, the resolution, the sectors.
  struct Words {
    std::string limit = "memory";
    std::string resolution = "resolution";
    std::string sectors = "sectors";
    std::string larger = "limit";
  };
  ModelTooLarge(const std::string& map, int side, int sectors, std::uint64_t need_bytes, std::uint64_t limit_bytes);
  /// "a SIDE x SIDE grid with N sectors needs an estimated X MiB, more than the LIMIT limit of
  /// Y MiB; choose a coarser RESOLUTION, fewer SECTORS or a larger LARGER".
  [[nodiscard]] static std::string describe(int side, int sectors, std::uint64_t need_bytes, std::uint64_t limit_bytes,
                                            const Words& words);
  int side = 0;
  int sectors = 0;
  std::uint64_t need_bytes = 0;
  std::uint64_t limit_bytes = 0;
};

/// An estimate, in bytes, of the peak memory build_model needs for a 2^log2_side grid with
/// `sectors` orientation sectors and a robot reaching `reach_cells` cells from P: 16 MiB for
/// the program itself, the blocked grid (one byte per cell, three copies), the voxel bitmap (one bit per voxel;
/// the paper construction has none, but twice that is allowed for its TRACK rows, CONFIG
/// before fusion and the fusion's buckets), each worker's
/// dilated rows, and the codes (bounded by a multiple of the voxel bitmap, as measured
/// in docs/errors.md "Resource limits").
[[nodiscard]] std::uint64_t estimate_model_bytes(int log2_side, int sectors, Construction construction,
                                                 int reach_cells);
/// The default limit: half the physical memory, or the address-space or data-segment
/// limit (ulimit -v, -d) when that is lower.
[[nodiscard]] std::uint64_t default_max_memory_bytes();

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
