// Robots ("mvnplan-robot/1" JSON): a convex footprint around the reference point P (the
// centre of the rear wheel axle, paper section 6.1), the kinematic model and the default
// odometry noise (CONTRACT.md "Robot" and "Odometry noise model").
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "mvnplan/core/noise.hpp"
#include "mvnplan/geometry/types.hpp"

namespace mvnplan::geometry {

class Map;

enum class KinematicModel {
  kDifferential,  ///< "differential": turns on the spot, drives along its heading.
  kHolonomic,     ///< "holonomic": may also move in any direction.
};

struct Kinematics {
  KinematicModel model = KinematicModel::kDifferential;
  bool forward_only = true;
};

/// The noise model of CONTRACT.md; these defaults are the contract's example values and
/// apply to every key the robot file leaves out.
using Odometry = mvnplan::OdometryNoise;

/// A robot. Invariants (checked at construction, InputError otherwise): the footprint is a
/// convex polygon with at least 3 distinct vertices, positive area, finite coordinates, no
/// repeated vertex, no crossing edges. It is stored counter-clockwise (clockwise input is
/// reversed) with collinear middle vertices dropped (the set is unchanged). P, the origin of
/// the robot frame, need not lie inside the footprint.
class Robot {
 public:
  /// Reads a "mvnplan-robot/1" file. Keys: format (required), name (default: the file
  /// stem), footprint (required), kinematics {model: "differential"|"holonomic",
  /// forward_only: bool} (optional, default differential, forward only), odometry {sigma_d,
  /// sigma_drift, sigma_rot, initial_sigma[3]} (optional, each key defaults as in Odometry;
  /// values must be finite and >= 0).
  static Robot load(const std::filesystem::path& path);
  /// A robot built in memory; `name` stands for the file name in error messages.
  static Robot from_footprint(std::string name, std::vector<Vec2> footprint, Kinematics kinematics = {},
                              Odometry odometry = {});

  [[nodiscard]] const std::string& source() const { return source_; }
  [[nodiscard]] const std::string& name() const { return name_; }
  /// Convex, counter-clockwise, in the robot frame (P at the origin, +x forward).
  [[nodiscard]] const std::vector<Vec2>& footprint() const { return footprint_; }
  [[nodiscard]] const Kinematics& kinematics() const { return kinematics_; }
  [[nodiscard]] const Odometry& odometry() const { return odometry_; }
  /// True when the file had an "odometry" object (else odometry() holds the defaults).
  [[nodiscard]] bool odometry_given() const { return odometry_given_; }
  /// Largest distance from P to a footprint vertex.
  [[nodiscard]] double radius() const;
  /// Smallest width of the footprint over all directions (attained across an edge).
  [[nodiscard]] double min_width() const;
  /// Largest distance between two footprint vertices.
  [[nodiscard]] double diameter() const;

 private:
  Robot() = default;
  std::string source_;
  std::string name_;
  std::vector<Vec2> footprint_;
  Kinematics kinematics_;
  Odometry odometry_;
  bool odometry_given_ = false;
};

/// False only when the footprint surely cannot be placed inside the map bounds (W x H) in
/// any orientation: its minimum width exceeds min(W, H), or its diameter exceeds the bounds'
/// diagonal (either way no rotation fits). True does not promise a collision-free pose.
[[nodiscard]] bool robot_fits(const Robot& robot, const Map& map);
/// Throws InputError (naming the robot's file) when !robot_fits(robot, map).
void check_robot_fits(const Robot& robot, const Map& map);

}  // namespace mvnplan::geometry
