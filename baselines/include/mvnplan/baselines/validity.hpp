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
  /// An upper bound on the distance from q to the nearest blocked cell centre (the ring outside
  /// the grid included): D(c) + |q - centre(c)| + 1e-9 (1 + |q|); 0 outside the grid.
  [[nodiscard]] double centre_distance_above(geometry::Vec2 q) const;
  /// D(c) in metres for cell (i, j) (0 for a blocked cell).
  [[nodiscard]] double centre_distance(int i, int j) const;
  [[nodiscard]] const geometry::GridSpec& spec() const { return spec_; }

 private:
  geometry::GridSpec spec_;
  double inverse_ = 1;            // 1 / resolution
  double half_diagonal_ = 0;      // resolution / sqrt(2)
  std::vector<int32_t> squared_;  // squared centre distance in cells^2, index j*side + i
};

/// A circle in the robot frame.
struct Circle {
  geometry::Vec2 centre{};
  double radius = 0;
};
/// The smallest circle holding every point (radius = the largest distance from its centre, a hair
/// more, so it holds them whatever the rounding).
[[nodiscard]] Circle bounding_circle(const std::vector<geometry::Vec2>& points);
/// k circles whose union holds the convex polygon: it is cut into k slabs of equal width across
/// its longer bounding-box side, and each slab's part is held by its bounding circle.
[[nodiscard]] std::vector<Circle> circle_cover(const std::vector<geometry::Vec2>& polygon, int k);
/// k discs inside the convex polygon (counter-clockwise): one per slab as in circle_cover, centred
/// at the slab's deepest point (a grid search), radius a hair below that point's distance to the
/// nearest edge. Discs of no positive radius are left out.
[[nodiscard]] std::vector<Circle> inner_discs(const std::vector<geometry::Vec2>& polygon, int k);

/// The cells of the grid whose centre is surely inside an obstacle or outside the map bounds
/// (by more than 1e-9 m, from the map's double polygons), as a BlockedGrid.
[[nodiscard]] geometry::BlockedGrid occupied_centres(const geometry::Map& map,
                                                     const geometry::GridSpec& spec);

/// How many checks were asked for and how many the fields settled alone (accepted or rejected).
struct CheckStats {
  uint64_t poses = 0;
  uint64_t poses_fast = 0;
  uint64_t rotations = 0;  ///< rotation pieces (at most rotation_piece rad each)
  uint64_t rotations_fast = 0;
  uint64_t drives = 0;  ///< drive pieces (at most drive_piece m each)
  uint64_t drives_fast = 0;
  uint64_t steps = 0;  ///< short curve steps (curve_step_free)
  uint64_t steps_fast = 0;
};

struct CheckerOptions {
  /// Cell size of the clearance field in metres (empty: choose_grid's default, the native
  /// resolution of a grid map or 0.05 m).
  std::optional<double> resolution;
  /// A rotation is cut into pieces of at most this many radians, each settled by the field
  /// (the covering circles grown by the travel of their centres), or rejected, or else decided exactly.
  double rotation_piece = 0.1;
  /// A straight drive is cut into pieces of at most this many metres, likewise.
  double drive_piece = 0.25;
  /// m: the robot of inflated() is grown by this much (curve_step_free).
  double inflation = 1e-4;
  /// How many circles cover the footprint for the field's tests (circle_cover); more circles fit
  /// narrower gaps.
  int circles = 3;
};

/// The exact footprint against the map, fast. Sound: every method returns true only when the
/// exact checker (ExactWorld) would. Thread-safe (const methods; the statistics are atomic).
///
/// Fast accept: the footprint lies in the union of a few circles (circle_cover: centres c_k in
/// the robot frame, radii R_k), so a pose is free when the field's clearance at every circle's
/// centre exceeds its radius. A rotation piece of width w about P moves centre k along an arc of
/// length |c_k| w, so it is free when the clearances at the piece's middle heading exceed
/// R_k + |c_k| w / 2; a drive piece when the clearances at sample poses every h <= field cell
/// exceed R_k + h / 2.
///
/// Fast reject: a few discs lie inside the footprint (inner_discs); a pose surely collides when a
/// cell centre lying strictly inside an obstacle or outside the bounds (occupied_centres) is
/// strictly inside one of them, which a second distance transform tells. Motion pieces not
/// accepted are rejected when a sampled pose on them is.
///
/// Anything neither accepted nor rejected so is decided by ExactWorld (pose_free, rotation_free,
/// drive_free on that piece).
class FootprintChecker {
 public:
  FootprintChecker(const geometry::Map& map, const geometry::Robot& robot,
                   const CheckerOptions& options = {});
  FootprintChecker(const FootprintChecker&) = delete;
  FootprintChecker& operator=(const FootprintChecker&) = delete;

  [[nodiscard]] bool pose_free(const geometry::Pose& pose) const;
  /// Rotation in place at (x, y) from theta0 by dtheta (signed).
  [[nodiscard]] bool rotation_free(double x, double y, double theta0, double dtheta) const;
  /// Straight drive from a to (b.x, b.y), heading a.theta throughout (b.theta is ignored).
  [[nodiscard]] bool drive_free(const geometry::Pose& a, const geometry::Pose& b) const;
  /// A short step along a curve from a to b: P's path has this length and curvature at most
  /// `curvature`, and stays within inflation() of the chord from a to b (the caller's duty: an arc
  /// of radius rho and length l leaves its chord by rho (1 - cos(l / 2 rho)) <= l^2 / (8 rho)),
  /// its heading moving monotonically from a.theta to b.theta the short way. Fast accept: a
  /// covering circle's centre moves at most length * (1 + |c_k| curvature), so slack(a) must
  /// exceed that. Otherwise inflated().step_free(a, b): the hull of the grown robot turned through
  /// the headings between, at a and at b, holds the motion.
  [[nodiscard]] bool curve_step_free(const geometry::Pose& a, const geometry::Pose& b, double length,
                                     double curvature) const;

  [[nodiscard]] const validation::ExactWorld& exact() const { return exact_; }
  /// The exact checker of the robot grown by inflation() (inflate()).
  [[nodiscard]] const validation::ExactWorld& inflated() const { return inflated_; }
  [[nodiscard]] double inflation() const { return options_.inflation; }
  [[nodiscard]] const ClearanceField& field() const { return field_; }
  [[nodiscard]] const geometry::BlockedGrid& grid() const { return grid_; }
  [[nodiscard]] const std::vector<Circle>& circles() const { return circles_; }
  [[nodiscard]] CheckStats stats() const;
  void reset_stats() const;

  /// The field alone (no exact fallback): true when the covering circles grown by `extra` are
  /// clear at this pose; false means "not settled" (for measurements and tests).
  [[nodiscard]] bool pose_fast(const geometry::Pose& pose, double extra = 0) const;
  /// The field alone: true when the pose surely collides (fast reject); false: not settled.
  [[nodiscard]] bool pose_surely_blocked(const geometry::Pose& pose) const;
  /// How far every covering circle could grow at this pose and still be clear by the field, when
  /// circle k also grows by |c_k| * spin (<= 0: not clear).
  [[nodiscard]] double slack(const geometry::Pose& pose, double spin = 0) const;

 private:
  bool drive_piece_fast(const geometry::Pose& a, double dx, double dy) const;
  bool drive_piece_blocked(const geometry::Pose& a, double dx, double dy) const;

  CheckerOptions options_;
  geometry::BlockedGrid grid_;
  ClearanceField field_;
  ClearanceField occupied_;
  validation::ExactWorld exact_;
  validation::ExactWorld inflated_;
  std::vector<Circle> circles_;
  std::vector<double> circle_offsets_;  // |c_k|
  std::vector<Circle> inner_;
  friend class CurveSweep;
  double offset_ = 0;    // the largest |c_k|, a covering circle's centre from P
  double p_radius_ = 0;  // largest distance from P to a footprint vertex
  double margin_ = 1e-9;
  mutable std::atomic<uint64_t> poses_{0}, poses_fast_{0}, rotations_{0}, rotations_fast_{0}, drives_{0},
      drives_fast_{0}, steps_{0}, steps_fast_{0};
};

/// The steps of one curve, each meeting curve_step_free's conditions, checked in order with the
/// field's answer carried over: the clearance at an anchor pose covers every following step for
/// as long as the covering circles' centres have travelled less than that slack allows (they
/// move at most length * (1 + max |c_k| curvature) per step). A step the field does not cover from a
/// fresh anchor at its start is checked by inflated().step_free. Sound like curve_step_free.
class CurveSweep {
 public:
  CurveSweep(const FootprintChecker& checker, const geometry::Pose& start, double curvature)
      : checker_(checker), last_(start), curvature_(curvature) {}
  /// The step from the previous pose to `next`, P's path being `length` long; false: it collides.
  [[nodiscard]] bool step(const geometry::Pose& next, double length);

 private:
  const FootprintChecker& checker_;
  geometry::Pose last_;
  double curvature_;
  double budget_ = -1;  // travel left before the anchor's clearance is used up
};

/// The footprint grown by `delta` metres: every edge moved outward by delta (the new vertices
/// are the intersections of neighbouring moved edges), so it holds the footprint plus the disc
/// of radius delta. Used to make the post-check of curved paths sound (docs/baselines.md).
[[nodiscard]] geometry::Robot inflate(const geometry::Robot& robot, double delta);

}  // namespace mvnplan::baselines
