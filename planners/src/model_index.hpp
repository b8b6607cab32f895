// Internal: voxel look-ups on a cspace::Model through its multivalue tree, and the frame's
// world <-> cell-unit conversions. Cell units: cell (i, j) is [i, i+1] x [j, j+1]; sector units
// sigma = theta / w + 1/2, so sector s is [s, s+1] (mod N).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "mvnplan/cspace/cspace.hpp"
#include "mvnplan/cspace/frame.hpp"
#include "mvnplan/mvn/code.hpp"

namespace mvnplan::planners::detail {

class ModelIndex {
 public:
  ModelIndex(const cspace::Model& model, const cspace::GridFrame& frame);

  [[nodiscard]] const cspace::Model& model() const { return *model_; }
  [[nodiscard]] const cspace::GridFrame& frame() const { return frame_; }
  [[nodiscard]] int side() const { return side_; }
  [[nodiscard]] int sectors() const { return sectors_; }
  [[nodiscard]] double sector_width() const { return w_; }

  [[nodiscard]] double u_of(double x) const { return (x - frame_.x0) / frame_.resolution; }
  [[nodiscard]] double v_of(double y) const { return (y - frame_.y0) / frame_.resolution; }
  [[nodiscard]] double x_of(double u) const { return frame_.x0 + u * frame_.resolution; }
  [[nodiscard]] double y_of(double v) const { return frame_.y0 + v * frame_.resolution; }
  [[nodiscard]] double sigma(double theta) const { return theta / w_ + 0.5; }
  [[nodiscard]] int wrap_sector(int64_t s) const {
    return static_cast<int>(((s % sectors_) + sectors_) % sectors_);
  }

  /// Voxel (i, j, s) in CONFIG; false outside the grid.
  [[nodiscard]] bool free(int64_t i, int64_t j, int s) const;
  /// The free sectors of cell (i, j) as closed index ranges [lo, hi] (codes are dyadic, so no
  /// range wraps; ranges of different codes may touch). Empty outside the grid.
  void free_sectors(int64_t i, int64_t j, std::vector<std::pair<int, int>>& out) const;
  /// The code indices (values of the model tree) holding voxel (i, j, s).
  void codes_at(int64_t i, int64_t j, int s, std::vector<uint32_t>& out) const;

 private:
  const cspace::Model* model_;
  cspace::GridFrame frame_;
  int side_;
  int sectors_;
  double w_;
};

}  // namespace mvnplan::planners::detail
