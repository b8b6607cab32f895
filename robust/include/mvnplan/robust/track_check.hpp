// Checking a track (section 8.2) against the coded configuration space (section 8.3): "the
// collision verification is made starting from the contour codes". A track is free on the
// model when every cell its region touches is free for every sector its heading interval
// touches: then the robot, with P anywhere in the region and the heading anywhere in the
// interval, touches nothing (the CONFIG guarantee, docs/cspace.md). The tangents T1 and T2
// are also traced cell by cell (the paper's Bresenham ray tracing, each cell a code of
// cardinality one looked up in the tree) to tell the cases apart: Case 1, one tangent hits;
// Case 2, both; Case 3, neither while the region is not free (an obstacle inside the track).
#pragma once

#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "mvnplan/cspace/cspace.hpp"
#include "mvnplan/cspace/frame.hpp"
#include "mvnplan/planners/cache.hpp"
#include "mvnplan/robust/uncertainty.hpp"

namespace mvnplan::robust {

enum class TrackCase { Free, OneSide, BothSides, Inside };  // Free, Case 1, Case 2, Case 3
[[nodiscard]] const char* to_string(TrackCase c);

struct TrackCheck {
  TrackCase result = TrackCase::Free;
  bool region_free = true;
  bool t1_hit = false, t2_hit = false;
  double t1_first = 1.0, t2_first = 1.0;  ///< parameter in [0, 1] of the first blocked cell along T1, T2
  geometry::Vec2 t1_point{}, t2_point{};  ///< the centres of those cells (world)
  std::vector<std::pair<int, int>> blocked_cells;  ///< cells of the region not free for the headings
};

/// The free sectors of the model's cells: the answers of cell_free_for_headings. Made from a
/// model, each cell is looked up in the tree once (when first asked) and kept as a bit mask;
/// made from a planners::ModelCache, each answer is a look at the cache's bitset of every
/// cell's free sectors (built with the cache; no tree query per cell). Holds references.
class SectorLookup {
 public:
  SectorLookup(const cspace::Model& model, const cspace::GridFrame& frame);
  explicit SectorLookup(const planners::ModelCache& cache);
  /// Is cell (i, j) free for every sector touching [theta_lo, theta_hi]?
  [[nodiscard]] bool free_for_headings(int i, int j, double theta_lo, double theta_hi);
  /// The sectors (unwrapped: s_lo <= s_hi, each taken modulo the sector count) whose closed
  /// intervals meet [theta_lo, theta_hi], with a small slack that keeps them a superset.
  [[nodiscard]] std::pair<int64_t, int64_t> sectors_touching(double theta_lo, double theta_hi) const;
  /// Is cell (i, j) free for every sector s_lo..s_hi (as sectors_touching gives them)?
  [[nodiscard]] bool free_for_sectors(int i, int j, int64_t s_lo, int64_t s_hi);
  /// free_for_sectors for the cells i0..i1 of row j: appends (i, j) of each cell not free.
  void blocked_in_row(int j, int i0, int i1, int64_t s_lo, int64_t s_hi, std::vector<std::pair<int, int>>& blocked);
  [[nodiscard]] const cspace::Model& model() const { return model_; }
  [[nodiscard]] const cspace::GridFrame& frame() const { return frame_; }

 private:
  const uint64_t* mask(int i, int j);
  const cspace::Model& model_;
  const cspace::GridFrame& frame_;
  const planners::ModelCache* cache_ = nullptr;
  std::size_t words_;
  std::unordered_map<uint64_t, std::size_t> offset_;  // cell -> first word in bits_
  std::vector<uint64_t> bits_;
};

/// As below, with the cells looked up through `lookup` (its model and frame).
[[nodiscard]] TrackCheck check_track_on_model(SectorLookup& lookup, const std::vector<geometry::Vec2>& region,
                                              const std::array<geometry::Vec2, 2>& t1,
                                              const std::array<geometry::Vec2, 2>& t2, double theta_lo,
                                              double theta_hi);

/// Is the configuration set {P in `region` (convex, counter-clockwise), theta in [theta_lo,
/// theta_hi]} inside CONFIG? `t1`, `t2` are traced for the case analysis.
[[nodiscard]] TrackCheck check_track_on_model(const cspace::Model& model, const cspace::GridFrame& frame,
                                              const std::vector<geometry::Vec2>& region,
                                              const std::array<geometry::Vec2, 2>& t1,
                                              const std::array<geometry::Vec2, 2>& t2, double theta_lo,
                                              double theta_hi);

/// Is cell (i, j) free for every sector touching [theta_lo, theta_hi]?
[[nodiscard]] bool cell_free_for_headings(const cspace::Model& model, const cspace::GridFrame& frame, int i, int j,
                                          double theta_lo, double theta_hi);

}  // namespace mvnplan::robust
