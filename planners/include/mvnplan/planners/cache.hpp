// A per-model cache for the planners: what every query on one cspace::Model needs and need
// not recompute (docs/planners.md, "The per-model cache").
//
// Build it once after the model and pass it to plan_mvn / plan_holonomic for every query:
//
//   const planners::ModelCache cache(model, frame);
//   for (...) auto result = planners::plan_mvn(cache, start, goal);
//
// It holds references to the model (which must outlive it and stay unchanged) and a copy of
// the frame. Eager parts (built in the constructor, O(voxels / 64) memory): the codes'
// rectangles and arcs, a bitset of the free sectors of every cell, the turn points (centres
// of the codes in which every heading is free) in a bucket grid. Lazy parts (built on first
// use, then kept): the face adjacency of each code the searches meet, the connected
// components of the 6-connected voxel graph. A cache may serve concurrent queries.
// The overloads of plan_mvn / plan_holonomic without a cache build a temporary one.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "mvnplan/cspace/cspace.hpp"
#include "mvnplan/cspace/frame.hpp"

namespace mvnplan::planners {

namespace detail {
class CacheData;
}

class ModelCache {
 public:
  /// Throws std::invalid_argument when the frame does not match the model (as the planners do).
  ModelCache(const cspace::Model& model, const cspace::GridFrame& frame);
  ~ModelCache();
  ModelCache(ModelCache&&) noexcept;
  ModelCache& operator=(ModelCache&&) noexcept;
  ModelCache(const ModelCache&) = delete;
  ModelCache& operator=(const ModelCache&) = delete;

  [[nodiscard]] const cspace::Model& model() const;
  [[nodiscard]] const cspace::GridFrame& frame() const;
  /// Milliseconds the constructor took.
  [[nodiscard]] double build_ms() const { return build_ms_; }
  /// Bytes held by the eager parts.
  [[nodiscard]] std::size_t bytes() const;
  /// Codes in which every sector is free (one turn point each).
  [[nodiscard]] std::size_t turn_points() const;
  /// Are sectors s_lo..s_hi (s_lo <= s_hi, taken modulo the sector count; a range of the count
  /// or more means every sector) of cell (i, j) all in the model? False outside the grid. One
  /// look at the eager bitset (the same answer as asking the model's tree).
  [[nodiscard]] bool sectors_free(int64_t i, int64_t j, int64_t s_lo, int64_t s_hi) const;
  /// sectors_free for the cells i0..i1 of row j: appends (i, j) of each cell whose sectors are
  /// not all in the model to `blocked`, in order of i.
  void blocked_in_row(int64_t j, int64_t i0, int64_t i1, int64_t s_lo, int64_t s_hi,
                      std::vector<std::pair<int, int>>& blocked) const;

  /// Internal (the planners' implementation).
  [[nodiscard]] const detail::CacheData& data() const { return *data_; }

 private:
  std::unique_ptr<detail::CacheData> data_;
  double build_ms_ = 0.0;
};

}  // namespace mvnplan::planners
