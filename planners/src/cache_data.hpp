// Internal: what a ModelCache (planners/cache.hpp) holds, built once per model and shared by
// the queries on it (docs/planners.md, "The per-model cache"):
// - the codes' rectangles and arcs, indexed by code (CodeInfo);
// - the face adjacency of the codes (MvnTree::neighbours), computed lazily per code;
// - the free sectors of every cell as a bitset (N bits per cell), so that a voxel test is a
//   bit test instead of a tree walk;
// - the connected components of the 6-connected voxel graph S (runs of free sectors per
//   cell, joined across x and y faces when they share a sector and across the theta wrap),
//   computed lazily: a query whose start and goal voxels lie in different components has no
//   path for either planner (both move between 6-neighbour voxels only);
// - the turn points: the centres of the codes whose sectors are all free (a full rotation is
//   possible anywhere in them), in a bucket grid for radius queries.
// Everything lazily filled is guarded (a cache may serve concurrent queries).
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "model_index.hpp"
#include "mvnplan/mvn/setops.hpp"
#include "region.hpp"

namespace mvnplan::planners::detail {

struct CodeInfo {
  Rect rect;       ///< cell units
  int s_lo = 0;    ///< sector range [s_lo, s_hi]
  int s_hi = 0;
  int count = 1;   ///< sectors in the range
  Arc arc;         ///< the closed headings of those sectors
  [[nodiscard]] bool full(int sectors) const { return count >= sectors; }
};

struct Adjacent {
  uint32_t code = 0;
  mvn::Face face = mvn::Face::West;  ///< face of the current code
};

struct TurnPoint {
  double x = 0, y = 0;  ///< world units (the cell-unit point is derived from them)
  V2 p;                 ///< cell units
  uint32_t code = 0;
};

class CacheData {
 public:
  CacheData(const cspace::Model& model, const cspace::GridFrame& frame);

  [[nodiscard]] const ModelIndex& index() const { return idx_; }
  [[nodiscard]] const cspace::Model& model() const { return idx_.model(); }
  [[nodiscard]] int side() const { return side_; }
  [[nodiscard]] int sectors() const { return sectors_; }
  [[nodiscard]] size_t code_count() const { return model().codes.size(); }
  /// The code's rectangle and arc (all codes' computed on first use).
  [[nodiscard]] const CodeInfo& info(uint32_t code) const {
    std::call_once(infos_once_, [this] { build_infos(); });
    return info_[code];
  }
  /// Face neighbours of a code (no duplicates; theta faces listed once per code).
  [[nodiscard]] const std::vector<Adjacent>& adjacent(uint32_t code) const;

  /// Voxel (i, j, s) free; false outside the grid.
  [[nodiscard]] bool free(int64_t i, int64_t j, int s) const {
    if (i < 0 || j < 0 || i >= side_ || j >= side_) return false;
    const size_t w = cell_word(i, j) + static_cast<size_t>(s >> 6);
    return ((bits_[w] >> (s & 63)) & 1U) != 0;
  }
  /// Every sector of cell (i, j) free.
  [[nodiscard]] bool full_cell(int64_t i, int64_t j) const {
    if (i < 0 || j < 0 || i >= side_ || j >= side_) return false;
    return full_[static_cast<size_t>(j) * static_cast<size_t>(side_) + static_cast<size_t>(i)] != 0;
  }
  /// Sectors s_lo..s_hi (not wrapped; any count, wrapping modulo N) all free in cell (i, j).
  [[nodiscard]] bool free_range(int64_t i, int64_t j, int64_t s_lo, int64_t s_hi) const;
  /// free_range for the cells i0..i1 of row j, the sector mask made once: appends (i, j) of each
  /// cell not free to `blocked`.
  void blocked_in_row(int64_t j, int64_t i0, int64_t i1, int64_t s_lo, int64_t s_hi,
                      std::vector<std::pair<int, int>>& blocked) const;

  /// The S component of voxel (i, j, s), or kNoComponent when it is not free.
  static constexpr uint32_t kNoComponent = 0xFFFFFFFFu;
  [[nodiscard]] uint32_t component(int64_t i, int64_t j, int s) const;
  /// Every S component: its voxels, its cells (reference-point cells holding some of its
  /// voxels) and a voxel of it where the most sectors are free in a row (the middle of the
  /// longest run of free sectors in one cell: a pose of it that turns the most), largest first.
  struct ComponentSummary {
    uint32_t id = 0;
    size_t voxels = 0, cells = 0;
    int64_t i = 0, j = 0;
    int sector = 0;
  };
  [[nodiscard]] std::vector<ComponentSummary> component_summaries() const;

  /// Blocks of field_block() x field_block() cells (1 up to 1024 x 1024 cells, then coarser so
  /// that at most 1024 x 1024 blocks) with some cell free in some sector (the reference point's
  /// projection of CONFIG): their distance to the blocks holding the point `goal`, 8-connected,
  /// in half blocks (2 per side step, 3 per diagonal step: 1 to 1.118 x the Euclidean length of
  /// a straight chain, 1.06 x on the diagonals; block units, so a lower bound of the cells'
  /// distance up to one block per step).
  /// The search stops at twice the distance of `from` plus 32 blocks; blocks it did not reach
  /// are kFar, and the returned limit is a lower bound of their distance. `out` has
  /// field_side()^2 entries.
  static constexpr uint32_t kFar = 0xFFFFFFFFu;
  /// With `fine`, blocks of one cell whatever the grid size.
  uint32_t distance_field(V2 goal, V2 from, std::vector<uint32_t>& out, bool fine = false) const;
  /// The same search, resumable: flood_begin seeds it (every block kFar, the goal's 0),
  /// flood_run processes its levels up to `through` (whole levels, in order; Flood::done when
  /// the search has ended as distance_field's does). A block's value is final once the levels
  /// below it minus one are processed, and then equals distance_field's.
  struct Flood {
    std::array<std::vector<uint32_t>, 4> bucket;
    std::vector<size_t> targets;  ///< the blocks holding `from`
    size_t pending = 0;
    uint32_t level = 0;     ///< levels below it are processed
    uint32_t limit = kFar;  ///< set when a target is reached
    bool done = false;
    bool fine = false;
    // The pages of `out` written so far (kPage values each; the others hold stale values).
    static constexpr size_t kPage = 1024;
    std::vector<uint8_t> page_ready;
    size_t size = 0;
    void ready(std::vector<uint32_t>& out, size_t k) {
      const size_t p = k / kPage;
      if (page_ready[p] != 0) return;
      page_ready[p] = 1;
      std::fill(out.begin() + static_cast<std::ptrdiff_t>(p * kPage),
                out.begin() + static_cast<std::ptrdiff_t>(std::min(size, (p + 1) * kPage)), kFar);
    }
    [[nodiscard]] uint32_t value(const std::vector<uint32_t>& out, size_t k) const {
      return page_ready[k / kPage] != 0 ? out[k] : kFar;
    }
  };
  void flood_begin(V2 goal, V2 from, std::vector<uint32_t>& out, Flood& flood, bool fine = false) const;
  void flood_run(std::vector<uint32_t>& out, Flood& flood, uint32_t through) const;
  [[nodiscard]] int field_block(bool fine = false) const { return fine ? 1 : std::max(1, side_ / 1024); }
  [[nodiscard]] int field_side(bool fine = false) const { return side_ / field_block(fine); }

  [[nodiscard]] const std::vector<TurnPoint>& turn_points() const { return turn_points_; }
  /// Turn points within `radius` cells of p (indices into turn_points()).
  void turn_points_near(V2 p, double radius, std::vector<uint32_t>& out) const;

  // Strict motions (cell units; docs/planners.md "Strict motions"): conservative versions of
  // the check rule whose voxel chains are 6-connected, so that a path made of them also lies
  // in the graph S the tests compare with.
  /// Every voxel holding (p, theta) within the strict tolerances is free (p's closed cells
  /// grown by 1e-7 cells, theta's closed sectors grown by 1e-7 sector widths).
  [[nodiscard]] bool strict_pose(V2 p, double theta) const;
  /// Some closed cell holding p (exactly) has every sector meeting the swept headings
  /// [from, from + delta] (grown by 1e-7 sector widths) free. |delta| <= 2 pi.
  [[nodiscard]] bool strict_rotation(V2 p, double from, double delta) const;
  /// theta lies in the interior of one sector s (1e-7 sector widths from its ends; any heading
  /// when N = 1) and every cell whose closed square comes within 1e-7 cells of the segment
  /// ab is free in s.
  [[nodiscard]] bool strict_drive(V2 a, V2 b, double theta) const;

  /// Bytes held by the eager parts.
  [[nodiscard]] size_t bytes() const;
  [[nodiscard]] size_t full_codes() const { return turn_points_.size(); }

 private:
  [[nodiscard]] size_t cell_word(int64_t i, int64_t j) const {
    return (static_cast<size_t>(j) * static_cast<size_t>(side_) + static_cast<size_t>(i)) * words_;
  }
  void build_components() const;
  void build_blocks() const;
  [[nodiscard]] CodeInfo make_info(uint32_t code) const;
  void build_infos() const;

  ModelIndex idx_;
  int side_ = 0, sectors_ = 1;
  size_t words_ = 1;
  // Lazy per-code data: infos, and adjacency filled code by code.
  mutable std::once_flag infos_once_;
  mutable std::vector<CodeInfo> info_;
  std::vector<uint64_t> bits_;
  std::vector<uint8_t> full_;
  std::vector<uint8_t> any_;  ///< per cell: some sector free (the distance field's one-cell blocks)

  // The codes over each cell (sorted by index): cell_begin_[c] .. cell_begin_[c + 1] in
  // cell_codes_. Face neighbours are read from the cells just outside a face (the one-cell
  // strip of MvnTree::neighbours) instead of walking the tree for the strip.
  std::vector<uint32_t> cell_begin_, cell_codes_;
  [[nodiscard]] std::vector<Adjacent> neighbours_of(uint32_t code) const;

  // Lazy adjacency.
  mutable std::vector<std::vector<Adjacent>> adjacent_;
  mutable std::unique_ptr<std::atomic<uint8_t>[]> adjacent_ready_;
  mutable std::mutex adjacent_mutex_;

  // Lazy components: per cell, runs [run_begin_[c], run_begin_[c + 1]) of free sectors.
  mutable std::once_flag components_once_;
  mutable std::vector<uint32_t> run_begin_;
  struct Run {
    uint16_t lo = 0, hi = 0;
    uint32_t component = 0;
  };
  mutable std::vector<Run> runs_;

  // Lazy: the blocks of the distance field holding a cell free in some sector.
  mutable std::once_flag blocks_once_;
  mutable std::vector<uint8_t> block_free_;

  std::vector<TurnPoint> turn_points_;
  int bucket_cells_ = 16;
  int buckets_ = 1;
  std::vector<uint32_t> bucket_begin_, bucket_items_;
};

/// The searches' heuristic: CacheData::distance_field toward a goal, started on first use
/// (ensure(); until then the straight-line distance) and run only as far as the blocks asked
/// for need (the same values as the whole field: a resumable search, CacheData::Flood).
struct DistanceField {
  const CacheData* cache = nullptr;
  V2 goal, from;  ///< cell units
  mutable std::vector<uint32_t> d;
  mutable double far = 0;  ///< cells (the bound for the cells the field did not reach)
  bool ready = false;
  bool fine = false;  ///< one-cell blocks whatever the grid size (CacheData::distance_field)
  mutable double ms = 0;  ///< time spent computing it
  DistanceField() = default;
  DistanceField(const DistanceField&) = delete;
  DistanceField& operator=(const DistanceField&) = delete;
  ~DistanceField();
  void ensure();
  /// MvnOptions::field_guide: marks the blocks within `radius` blocks (Chebyshev distance) of the
  /// steepest descent on the field from the point `p` (cell units) to the goal: the corridor a
  /// point taking the shortest 8-connected chain of free cells follows. Returns the descent's
  /// steps (0, and no guide, when p's block is not reached).
  size_t make_guide(V2 p, int radius);
  /// True when p's block (p clamped into r) is in the guide, or when there is no guide.
  [[nodiscard]] bool in_guide(V2 p, const Rect& r) const {
    if (tube.empty()) return true;
    const int b = cache->field_block(fine);
    const auto i = static_cast<int64_t>(std::clamp(std::floor(p.x), r.x0, r.x1 - 1)) / b;
    const auto j = static_cast<int64_t>(std::clamp(std::floor(p.y), r.y0, r.y1 - 1)) / b;
    return tube[static_cast<size_t>(j) * static_cast<size_t>(cache->field_side(fine)) + static_cast<size_t>(i)] != 0;
  }
  std::vector<uint8_t> tube;  ///< per block: 1 in the guide (empty: no guide)
  /// Cells from the point p (cell units) to the goal, p's cell clamped into the rectangle.
  [[nodiscard]] double at(V2 p, const Rect& r) const {
    if (!ready) return norm(p - goal);
    const int b = cache->field_block(fine);
    const auto i = static_cast<int64_t>(std::clamp(std::floor(p.x), r.x0, r.x1 - 1)) / b;
    const auto j = static_cast<int64_t>(std::clamp(std::floor(p.y), r.y0, r.y1 - 1)) / b;
    const size_t k =
        static_cast<size_t>(j) * static_cast<size_t>(cache->field_side(fine)) + static_cast<size_t>(i);
    if (!flood.done && (flood.value(d, k) == CacheData::kFar || d[k] > flood.level + 1)) settle(k);
    const uint32_t v = flood.value(d, k);
    return (v == CacheData::kFar ? far : 0.5 * v) * b;
  }

 private:
  void settle(size_t k) const;
  mutable CacheData::Flood flood;
};

}  // namespace mvnplan::planners::detail
