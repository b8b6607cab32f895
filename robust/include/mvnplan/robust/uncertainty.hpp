// The pose uncertainty model of section 8.1 under the noise model of CONTRACT.md, and the
// tracks of section 8.2 (the quadrilateral bounded by the outer tangents T1, T2 of two
// uncertainty ellipses and the closing segments Q1, Q2).
#pragma once

#include <Eigen/Core>

#include <array>
#include <vector>

#include "mvnplan/geometry/robot.hpp"
#include "mvnplan/geometry/types.hpp"

namespace mvnplan::robust {

using Covariance = Eigen::Matrix3d;  // of (x, y, theta)

using Noise = mvnplan::OdometryNoise;

/// diag(initial_sigma^2).
[[nodiscard]] Covariance initial_covariance(const Noise& noise);
/// The noise model of a robot's odometry (the same type: a copy).
[[nodiscard]] Noise noise_of(const geometry::Odometry& odometry);
/// A rotation in place by dtheta adds sigma_rot^2 |dtheta| to the heading variance.
[[nodiscard]] Covariance after_rotation(const Covariance& c, double dtheta, const Noise& noise);
/// A straight drive of `distance` at heading theta, in steps of at most noise.step: each step
/// of length delta is x' = x + dD cos(theta + dtheta/2) with dD ~ delta + N(0, sigma_d^2 delta),
/// dtheta ~ N(0, sigma_drift^2 delta); C' = J_X C J_X^T + J_u Q J_u^T with the Jacobians of
/// these equations at the mean (section 8.1). Appends the covariance after every step to
/// `per_step` when given.
[[nodiscard]] Covariance after_drive(const Covariance& c, double theta, double distance, const Noise& noise,
                                     std::vector<Covariance>* per_step = nullptr);

/// The chi-square quantile with `dof` degrees of freedom at probability p (Boost.Math).
[[nodiscard]] double chi_square_quantile(double p, int dof);

/// The ellipse (X - centre)^T C_xy^-1 (X - centre) = k^2 of the position marginal.
struct Ellipse {
  geometry::Vec2 centre;
  double semi_major = 0, semi_minor = 0;
  double angle = 0;  ///< of the major axis
  /// A convex polygon with n sides circumscribed about the ellipse (it contains it).
  [[nodiscard]] std::vector<geometry::Vec2> outer_polygon(int n = 24) const;
};
[[nodiscard]] Ellipse position_ellipse(const Covariance& c, geometry::Vec2 centre, double k);

/// The track of section 8.2 between two ellipses: T1 and T2 are the outer common tangents
/// (left and right of the travel axis, as segments between their touching points), Q1 and Q2
/// close the quadrilateral at the far ends (support lines perpendicular to the axis); of the
/// quadrilaterals bounded by T1 and T2 this is the larger choice, the one that holds both
/// ellipses whole. `quadrilateral` is convex and counter-clockwise.
struct Track {
  std::array<geometry::Vec2, 2> t1, t2;
  std::array<geometry::Vec2, 4> quadrilateral;
  /// The convex hull of the two circumscribed polygons: tighter, also holds both ellipses.
  std::vector<geometry::Vec2> hull;
};
[[nodiscard]] Track track_between(const Ellipse& from, const Ellipse& to);

}  // namespace mvnplan::robust
