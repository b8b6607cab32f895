// Fast, sound footprint checks for the OMPL baselines: a clearance field on the rasterised map
// accepts most configurations at once, and the exact checker (validation::ExactWorld) decides the
// rest. "Free" here means free in the sense of CONTRACT.md "Collision semantics"; nothing is ever
// accepted that the exact checker would reject (docs/baselines.md "Validity").
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <vector>

#include "mvnplan/geometry/grid.hpp"
#include "mvnplan/geometry/map.hpp"
#include "mvnplan/geometry/robot.hpp"
#include "mvnplan/geometry/types.hpp"
#include "mvnplan/validation/exact.hpp"

namespace mvnplan::baselines {

/// The distance from every cell centre of a BlockedGrid to the nearest blocked cell centre
/// (cells outside the grid count as blocked), by an exact Euclidean distance transform
/// (Felzenszwalb & Huttenlocher), and from it a lower bound on the distance of any point to the
/// blocked region.
class ClearanceField {
 public:
  explicit ClearanceField(const geometry::BlockedGrid& grid);

  /// A lower bound on the distance from q to the union of the closed blocked cells and
  /// everything outside the grid: D(c) - |q - centre(c)| - r/sqrt(2) - 1e-9 (1 + |q|), with c
  /// the cell holding q and D(c) its centre distance; 0 when q is in a blocked cell or outside.
  /// Every obstacle point and every point outside the map bounds lies in that union (grid.hpp:
  /// a cell overlapping an obstacle's interior or leaving the bounds is blocked), so a disc of
  /// radius below the bound around q is free.
  [[nodiscard]] double clearance(geometry::Vec2 q) const;
  /// D(c) in metres for cell (i, j) (0 for a blocked cell).
  [[nodiscard]] double centre_distance(int i, int j) const;
  [[nodiscard]] const geometry::GridSpec& spec() const { return spec_; }

 private:
  geometry::GridSpec spec_;
  std::vector<int32_t> squared_;  // squared centre distance in cells^2, index j*side + i
};

/// The smallest circle holding every footprint vertex, in the robot frame.
struct Circle {
  geometry::Vec2 centre{};
  double radius = 0;
};
[[nodiscard]] Circle bounding_circle(const std::vector<geometry::Vec2>& points);

/// How many checks were asked for and how many the clearance field settled alone.
struct CheckStats {
  uint64_t poses = 0;
  uint64_t poses_fast = 0;
  uint64_t rotations = 0;       ///< rotation pieces (at most rotation_piece rad each)
  uint64_t rotations_fast = 0;
  uint64_t drives = 0;          ///< drive pieces (at most drive_piece m each)
  uint64_t drives_fast = 0;
};

struct CheckerOptions {
  /// Cell size of the clearance field in metres (empty: choose_grid's default, the native
  /// resolution of a grid map or 0.05 m).
  std::optional<double> resolution;
  /// A rotation is cut into pieces of at most this many radians, each settled by the field
  /// (bounding circle grown by the travel of its centre) or else exactly.
  double rotation_piece = 0.1;
  /// A straight drive is cut into pieces of at most this many metres, likewise.
  double drive_piece = 0.25;
};

/// The exact footprint against the map, fast. Sound: every method returns true only when the
/// exact checker (ExactWorld) would. Thread-safe (const methods; the statistics are atomic).
///
/// Fast accept: the footprint lies in its bounding circle (centre c in the robot frame, radius
/// R), so a pose is free when the field's clearance at the circle's centre exceeds R. A rotation
/// piece of width w about P moves that centre along an arc of length |c| w, so it is free when
/// the clearance at the piece's middle heading exceeds R + |c| w / 2; a drive piece of length
/// l when the clearance at sample points every h <= field cell along the centre's segment
/// exceeds R + h / 2. Anything not accepted so is decided by ExactWorld (pose_free,
/// rotation_free, drive_free on that piece).
class FootprintChecker {
 public:
  FootprintChecker(const geometry::Map& map, const geometry::Robot& robot, const CheckerOptions& options = {});
  FootprintChecker(const FootprintChecker&) = delete;
  FootprintChecker& operator=(const FootprintChecker&) = delete;

  [[nodiscard]] bool pose_free(const geometry::Pose& pose) const;
  /// Rotation in place at (x, y) from theta0 by dtheta (signed).
  [[nodiscard]] bool rotation_free(double x, double y, double theta0, double dtheta) const;
  /// Straight drive from a to (b.x, b.y), heading a.theta throughout (b.theta is ignored).
  [[nodiscard]] bool drive_free(const geometry::Pose& a, const geometry::Pose& b) const;

  [[nodiscard]] const validation::ExactWorld& exact() const { return exact_; }
  [[nodiscard]] const ClearanceField& field() const { return field_; }
  [[nodiscard]] const geometry::BlockedGrid& grid() const { return grid_; }
  [[nodiscard]] const Circle& circle() const { return circle_; }
  [[nodiscard]] CheckStats stats() const;
  void reset_stats() const;

  /// The same checks with the field only (no exact fallback): true means free, false means
  /// "not settled" (for measurements and tests).
  [[nodiscard]] bool pose_fast(const geometry::Pose& pose) const;

 private:
  geometry::Vec2 circle_centre(double x, double y, double theta) const;
  bool drive_piece_fast(const geometry::Pose& a, double dx, double dy) const;

  CheckerOptions options_;
  geometry::BlockedGrid grid_;
  ClearanceField field_;
  validation::ExactWorld exact_;
  Circle circle_;
  double p_radius_ = 0;  // largest distance from P to a footprint vertex
  double margin_ = 1e-9;
  mutable std::atomic<uint64_t> poses_{0}, poses_fast_{0}, rotations_{0}, rotations_fast_{0}, drives_{0},
      drives_fast_{0};
};

/// The footprint grown by `delta` metres: every edge moved outward by delta (the new vertices
/// are the intersections of neighbouring moved edges), so it holds the footprint plus the disc
/// of radius delta. Used to make the post-check of curved paths sound (docs/baselines.md).
[[nodiscard]] geometry::Robot inflate(const geometry::Robot& robot, double delta);

}  // namespace mvnplan::baselines
