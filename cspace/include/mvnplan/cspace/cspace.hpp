// The configuration space of a robot among obstacles, coded in MVN (paper section 6).
//
// Input: the blocked cells of a 2^n x 2^n grid (an obstacle overlaps the cell, or the cell
// leaves the map) and, for each of 2^k orientation sectors, the robot's cell mask D_s: the
// offsets (a, b) such that a robot whose reference point P lies anywhere in cell (i, j), with
// heading anywhere in sector s, can only overlap blocked cells (i + a, j + b). Given that,
// voxel (i, j, s) is free iff no (i + a, j + b) with (a, b) in D_s is blocked (cells outside
// the grid count as blocked).
//
// Two constructions give that voxel set:
// - `Construction::Paper`, section 6.2 steps 1-6: C_SPACE, its contour split N/S/E/W, the
//   robot model split likewise, TRACK, CONFIG = COMPLEMENT(TRACK, C_SPACE), fusion, all on
//   codes (TRACK and the complement as row intervals of codes, mvn/rows.hpp; no bitmap);
// - `Construction::Dilation`, the direct way: dilate the blocked bitmap by each sector's
//   mask, then code the free voxels.
// Both are exact for masks that contain (0, 0) and are row-convex and orthogonally
// star-shaped from (0, 0) (as masks of a convex hull containing P are: docs/cspace.md).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mvnplan/core/grid.hpp"
#include "mvnplan/core/stopwatch.hpp"
#include "mvnplan/mvn/bitmap.hpp"
#include "mvnplan/mvn/code.hpp"
#include "mvnplan/mvn/setops.hpp"
#include "mvnplan/mvn/tree.hpp"

namespace mvnplan::cspace {

/// The blocked cells of the map grid (cells outside it count as blocked: BlockedGrid::at) and
/// the robot's mask per sector.
using mvnplan::BlockedGrid;
using mvnplan::SectorMask;

enum class Construction { Paper, Dilation };

struct BuildOptions {
  Construction construction = Construction::Dilation;
  /// Run the fusion step (6) on CONFIG (paper construction).
  bool fuse = true;
  /// Worker threads for the per-sector work (0: the hardware's, at most 8).
  unsigned threads = 0;
};

using mvnplan::StageTime;

/// How one step of a construction ran: on what representation ("codes", "bitmap", "grid"),
/// its time and how many codes (or boxes, for TRACK) it produced.
struct StepStat {
  std::string step;
  std::string method;
  double ms = 0;
  double cpu_ms = 0;  ///< CPU time of the whole process (all threads) during the step
  size_t codes = 0;
};

/// What a build produced, and what it cost.
struct BuildStats {
  size_t contour_codes = 0;        ///< paper: C_NORTH + C_SOUTH + C_EAST + C_WEST
  size_t contour_runs = 0;         ///< paper: row intervals of the contour faces
  size_t robot_codes = 0;          ///< paper: codes of the robot model over all sectors
  size_t robot_runs = 0;           ///< paper: robot part codes merged per theta node and row
  size_t track_boxes = 0;          ///< paper: TRACK boxes placed (contour row interval + robot run)
  size_t track_intervals = 0;      ///< paper: TRACK row intervals after the union per theta node
  size_t codes_before_fusion = 0;  ///< CONFIG before step 6
  size_t codes_after_fusion = 0;
  size_t tree_nodes = 0;
  uint64_t free_voxels = 0;
  uint64_t ntree_leaves = 0;  ///< octree leaves of the same voxel set
  std::vector<StageTime> stages;
  /// Paper construction: steps 1-6 (c_space, contour, robot_model, track, complement, fusion);
  /// dilation: dilation, coding.
  std::vector<StepStat> steps;
};

/// The coded configuration space: CONFIG codes over (x cell, y cell, sector), theta periodic,
/// and the multivalue tree indexing them (value = index into `codes`).
struct Model {
  mvn::Space space;
  std::vector<mvn::Code> codes;
  mvn::MvnTree tree{mvn::Space({0})};
  /// The 2D free-space contour, per face (paper step 2; empty for the dilation build).
  mvn::EdgeSets contour;
  BuildStats stats;
};

/// Builds CONFIG. Throws std::invalid_argument when the masks are not one per sector, the
/// sector count is not a power of two up to 2^16, or the grid is inconsistent.
[[nodiscard]] Model build(const BlockedGrid& grid, const std::vector<SectorMask>& masks, const BuildOptions& options = {});

/// The free voxels by the direct way (dilation), as a bitmap over (x, y, sector).
[[nodiscard]] mvn::Bitmap free_voxels_by_dilation(const BlockedGrid& grid, const std::vector<SectorMask>& masks);

/// Paper step 3: the robot model, the reflected masks R_s = -D_s coded in a robot grid of
/// side 2^m with P at cell (2^(m-1), 2^(m-1)), over (x, y, sector), fused along theta.
struct RobotModel {
  mvn::Space space;
  int centre = 0;
  std::vector<mvn::Code> codes;
  /// The parts (step 3): south = cells below the centre row, north = the centre row and
  /// above, west = left of the centre column, east = the centre column and right.
  std::vector<mvn::Code> north, south, east, west;
};
[[nodiscard]] RobotModel robot_model(const std::vector<SectorMask>& masks);

}  // namespace mvnplan::cspace
