// Exact ground truth (CGAL) for what the model and the planners claim: configuration boxes,
// rotations in place, straight drives, whole paths (paper sections 6 and 7; CONTRACT.md
// "Collision semantics": the footprint must stay inside the map and must not overlap an
// obstacle; touching is allowed).
//
// Every test is sound: a region called free is free. Swept areas are enclosed in convex
// polygons (each footprint vertex's arc by its end points and the intersection of its end
// tangents, over pieces of at most `max_piece` radians, pushed outward by 1e-9 relative; the
// hull of one piece's enclosure is made at heading 0 and turned to each piece of that width,
// the turn's rounding of a few 1e-16 far inside the push),
// decided by separating axes in double precision where the gap is clear by far more than the
// rounding, and with CGAL's exact kernel (on the exact values of those doubles) where it is
// not. The enclosure overestimates a swept area by at most the arc bulge of a piece
// (r (1/cos(max_piece/2) - 1), 12 micrometres at r = 1 m) plus 1e-9 relative.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mvnplan/cspace/cspace.hpp"
#include "mvnplan/cspace/frame.hpp"
#include "mvnplan/geometry/map.hpp"
#include "mvnplan/geometry/robot.hpp"
#include "mvnplan/geometry/types.hpp"

namespace mvnplan::validation {

struct WorldOptions {
  double max_piece = 0.01;  ///< radians of rotation per enclosing piece
  /// Accept a region at once when a clearance grid (a lower bound of the distance to every
  /// obstacle and to the outside of the bounds) shows a disc around it free; false: always the
  /// separating-axis tests (the answers are the same, tested).
  bool clearance_fast_path = true;
  /// Rotations and drives enclose each piece by the hull of one piece's enclosure made at heading
  /// 0 and turned (linear in the footprint); false: the enclosure built at the piece's own
  /// headings and its hull sorted, per piece, as before (the answers are the same, tested;
  /// BM_ExactPull measures both).
  bool turned_hulls = true;
};

/// A map and a robot, ready for exact queries. Thread-compatible (const methods only).
class ExactWorld {
 public:
  ExactWorld(const geometry::Map& map, const geometry::Robot& robot, WorldOptions options = {});
  ~ExactWorld();
  ExactWorld(const ExactWorld&) = delete;
  ExactWorld& operator=(const ExactWorld&) = delete;

  /// The footprint at one pose.
  [[nodiscard]] bool pose_free(const geometry::Pose& pose) const;
  /// Rotation in place at (x, y) from heading theta0 by dtheta (signed, any size).
  [[nodiscard]] bool rotation_free(double x, double y, double theta0, double dtheta) const;
  /// Straight drive from a to b at a's heading (the translation sweep).
  [[nodiscard]] bool drive_free(const geometry::Pose& a, const geometry::Pose& b) const;
  /// A small general motion from a to b (position and heading both change, as one odometry
  /// step of the noise model does): the hull of the footprint turned through the headings
  /// between, at a and at b. Conservative: contains the hull of the two footprints.
  [[nodiscard]] bool step_free(const geometry::Pose& a, const geometry::Pose& b) const;
  /// step_free with the cosine and sine of a.theta given (the Monte Carlo carries them along a
  /// drive; an error of 1e-12 in them is far inside the fast paths' tolerance): the same answer.
  [[nodiscard]] bool step_free(const geometry::Pose& a, const geometry::Pose& b, double cos_a, double sin_a) const;
  /// Every configuration with P in [x0, x1] x [y0, y1] and heading in [theta0, theta1].
  [[nodiscard]] bool box_free(double x0, double x1, double y0, double y1, double theta0, double theta1) const;
  /// Every configuration with P anywhere in the convex polygon `positions` and heading in
  /// [theta0, theta1] (a track of section 8.2 with its heading spread).
  [[nodiscard]] bool region_free(const std::vector<geometry::Vec2>& positions, double theta0, double theta1) const;
  /// How far every point of the footprint at `pose` may move, less what step_free adds to a
  /// step, and still surely be free: a lower bound (from the clearance grid, over the discs
  /// covering the footprint) of its distance to every obstacle and to the outside of the bounds,
  /// less step_free's margins. A chain of steps from `pose` whose summed |b - a| + R |turn| (R:
  /// footprint_radius()) stays within it is free, and step_free would call each step free. 0
  /// when the fast path is off or nothing is known.
  [[nodiscard]] double step_margin(const geometry::Pose& pose) const;
  /// step_margin with the cosine and sine of pose.theta given (as for step_free).
  [[nodiscard]] double step_margin(const geometry::Pose& pose, double cos_theta, double sin_theta) const;
  /// Where the footprint at `pose` comes nearest each obstacle piece and each side of the bounds
  /// within `within` m: the distance, the unit normal from the obstacle's nearest point toward
  /// the footprint's, and the footprint's nearest point relative to P (world frame). In double
  /// precision, for estimates (the robust planner's covariance placement), not a free/blocked
  /// answer: overlapping pieces come with distance 0.
  struct Contact {
    double distance = 0;
    geometry::Vec2 normal;
    geometry::Vec2 arm;
  };
  [[nodiscard]] std::vector<Contact> contacts(const geometry::Pose& pose, double within) const;
  /// contacts at each of `poses` (the same contacts, possibly in another order): the pieces
  /// near them all gathered once (for the samples along one motion).
  [[nodiscard]] std::vector<std::vector<Contact>> contacts_along(const std::vector<geometry::Pose>& poses,
                                                                double within) const;
  /// The footprint's largest distance from P.
  [[nodiscard]] double footprint_radius() const;
  /// How many region tests needed the exact kernel so far (the rest were decided in double).
  [[nodiscard]] uint64_t exact_fallbacks() const;

  struct Impl;

 private:
  std::vector<Contact> contacts_among(const geometry::Pose& pose, double within, const std::vector<uint32_t>* candidates) const;
  std::unique_ptr<Impl> impl_;
};

/// An exact checker made once for a planners' workspace and shared by every planner on it (the
/// certificate of mvn-robust, the catalog's exact_pull), with the time its build took (model time).
struct WorkspaceWorld {
  std::unique_ptr<ExactWorld> world;
  double build_ms = 0;
};
/// The workspace's checker, made on first call. `Workspace`: planners::Workspace (anything with
/// map(), robot() and attached<T>(make)); a template so that validation needs no planners header.
template <class Workspace>
const WorkspaceWorld& workspace_world(Workspace& workspace) {
  return workspace.template attached<WorkspaceWorld>([&workspace] {
    auto made = std::make_unique<WorkspaceWorld>();
    const auto t0 = std::chrono::steady_clock::now();
    made->world = std::make_unique<ExactWorld>(workspace.map(), workspace.robot());
    made->build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return made;
  });
}

/// The exact check of a path (`mvnplan validate`): the CONTRACT.md motion rules (each step
/// a rotation in place or a straight forward drive; positions within 1e-6 m and headings
/// within 1e-6 rad count as unchanged), then every motion swept against the map.
struct PathReport {
  bool valid = false;
  int first_bad_step = -1;  ///< index i of the step from pose i to pose i+1
  std::string problem;      ///< empty when valid
  double length_m = 0;
  double rotation_rad = 0;
  int rotations = 0;
  int drives = 0;
};
[[nodiscard]] PathReport check_path(const ExactWorld& world, const std::vector<geometry::Pose>& poses);

/// The cell oracle: every CONFIG code's box (its x-y rectangle in world units, its closed
/// heading interval) must be free. Also measures the over-approximation: the share of
/// blocked voxels (sampled) whose centre configuration is free.
struct OracleOptions {
  uint64_t max_codes = 0;            ///< check at most this many codes, evenly spaced (0: all)
  uint64_t blocked_samples = 20000;  ///< blocked voxels sampled for the over-approximation
  uint64_t seed = 1;
};
struct OracleReport {
  uint64_t codes = 0;
  uint64_t codes_checked = 0;
  uint64_t violations = 0;
  std::vector<std::string> examples;  ///< the first few violations, described
  uint64_t blocked_sampled = 0;
  uint64_t blocked_centre_free = 0;  ///< sampled blocked voxels whose centre is in fact free
  uint64_t exact_fallbacks = 0;
  double ms = 0;
};
[[nodiscard]] OracleReport check_model(const ExactWorld& world, const cspace::Model& model,
                                       const cspace::GridFrame& frame, const OracleOptions& options = {});

}  // namespace mvnplan::validation
