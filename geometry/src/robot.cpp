// Robots, "mvnplan-robot/1" (CONTRACT.md "Robot").
#include "mvnplan/geometry/robot.hpp"

#include <algorithm>
#include <cmath>

#include "json_util.hpp"
#include "mvnplan/geometry/map.hpp"

namespace mvnplan::geometry {
namespace {

// A footprint is a handful of vertices; the sector masks cost time linear in the vertex
// count per sector, so a footprint of 10^5 vertices would take minutes. Refused at once.
constexpr std::size_t kMaxFootprintVertices = 1024;

void check_footprint_size(std::size_t n, const std::string& src) {
  if (n > kMaxFootprintVertices) {
    throw InputError(src, "footprint",
                     "has " + std::to_string(n) + " vertices, more than the limit of " +
                         std::to_string(kMaxFootprintVertices));
  }
}

double nonnegative(const detail::Json& obj, const std::string& key, double fallback, const std::string& src) {
  const auto it = obj.find(key);
  if (it == obj.end()) return fallback;
  const std::string place = "odometry." + key;
  const double v = detail::json_number(*it, src, place);
  if (v < 0.0) throw InputError(src, place, "must be >= 0, got " + detail::fmt(v));
  return v;
}

}  // namespace

Robot Robot::load(const std::filesystem::path& path) {
  const std::string src = detail::display(path);
  const detail::Json root = detail::parse_json(detail::read_file(path), src);
  detail::json_require_object(root, src, "");
  detail::json_check_format(root, "mvnplan-robot/1", src);

  Robot robot;
  robot.source_ = src;
  robot.name_ = path.stem().string();
  if (const auto it = root.find("name"); it != root.end())
    robot.name_ = detail::json_string(*it, src, "key 'name'");

  const Polygon footprint =
      detail::json_polygon(detail::json_required(root, "footprint", src), src, "footprint");
  check_footprint_size(footprint.size(), src);
  robot.footprint_ = detail::normalise_footprint(footprint, src, "footprint");

  if (const auto it = root.find("kinematics"); it != root.end()) {
    detail::json_require_object(*it, src, "kinematics");
    if (const auto m = it->find("model"); m != it->end()) {
      const std::string model = detail::json_string(*m, src, "kinematics.model");
      if (model == "differential") {
        robot.kinematics_.model = KinematicModel::kDifferential;
      } else if (model == "holonomic") {
        robot.kinematics_.model = KinematicModel::kHolonomic;
      } else {
        throw InputError(src, "kinematics.model",
                         "expected 'differential' or 'holonomic', got " + detail::quote(model));
      }
    }
    if (const auto f = it->find("forward_only"); f != it->end()) {
      robot.kinematics_.forward_only = detail::json_bool(*f, src, "kinematics.forward_only");
    }
  }

  if (const auto it = root.find("odometry"); it != root.end()) {
    detail::json_require_object(*it, src, "odometry");
    robot.odometry_given_ = true;
    Odometry& o = robot.odometry_;
    o.sigma_d = nonnegative(*it, "sigma_d", o.sigma_d, src);
    o.sigma_drift = nonnegative(*it, "sigma_drift", o.sigma_drift, src);
    o.sigma_rot = nonnegative(*it, "sigma_rot", o.sigma_rot, src);
    if (const auto s = it->find("initial_sigma"); s != it->end()) {
      if (!s->is_array() || s->size() != 3) {
        throw InputError(src, "odometry.initial_sigma",
                         "expected [sigma_x, sigma_y, sigma_theta], got " + detail::json_kind(*s));
      }
      for (std::size_t k = 0; k < 3; ++k) {
        const std::string place = "odometry.initial_sigma[" + std::to_string(k) + "]";
        const double v = detail::json_number((*s)[k], src, place);
        if (v < 0.0) throw InputError(src, place, "must be >= 0, got " + detail::fmt(v));
        o.initial_sigma[k] = v;
      }
    }
  }
  return robot;
}

Robot Robot::from_footprint(std::string name, std::vector<Vec2> footprint, Kinematics kinematics,
                            Odometry odometry) {
  Robot robot;
  robot.source_ = name;
  robot.name_ = std::move(name);
  check_footprint_size(footprint.size(), robot.source_);
  robot.footprint_ = detail::normalise_footprint(footprint, robot.source_, "footprint");
  robot.kinematics_ = kinematics;
  for (const double v : {odometry.sigma_d, odometry.sigma_drift, odometry.sigma_rot,
                         odometry.initial_sigma[0], odometry.initial_sigma[1], odometry.initial_sigma[2]}) {
    if (!std::isfinite(v) || v < 0.0)
      throw InputError(robot.source_, "odometry", "sigmas must be finite and >= 0");
  }
  robot.odometry_ = odometry;
  robot.odometry_given_ = true;
  return robot;
}

double Robot::radius() const {
  double r = 0.0;
  for (const Vec2& v : footprint_) r = std::max(r, std::hypot(v.x, v.y));
  return r;
}

double Robot::min_width() const {
  const std::size_t n = footprint_.size();
  double best = INFINITY;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 a = footprint_[k];
    const Vec2 b = footprint_[(k + 1) % n];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    double far = 0.0;
    for (const Vec2& v : footprint_) {
      far = std::max(far, std::abs((b.x - a.x) * (v.y - a.y) - (b.y - a.y) * (v.x - a.x)) / len);
    }
    best = std::min(best, far);
  }
  return best;
}

double Robot::diameter() const {
  double d = 0.0;
  for (const Vec2& a : footprint_) {
    for (const Vec2& b : footprint_) d = std::max(d, std::hypot(b.x - a.x, b.y - a.y));
  }
  return d;
}

bool robot_fits(const Robot& robot, const Map& map) {
  const Bounds& b = map.bounds();
  const double w = b.width();
  const double h = b.height();
  constexpr double kSlack = 1.0 + 1e-9;  // never refuse because of rounding
  if (robot.min_width() > std::min(w, h) * kSlack) return false;
  if (robot.diameter() > std::hypot(w, h) * kSlack) return false;
  return true;
}

void check_robot_fits(const Robot& robot, const Map& map) {
  if (robot_fits(robot, map)) return;
  const Bounds& b = map.bounds();
  throw InputError(robot.source(), "footprint",
                   "robot " + detail::quote(robot.name()) + " (minimum width " +
                       detail::fmt(robot.min_width()) + " m, diameter " + detail::fmt(robot.diameter()) +
                       " m) cannot fit inside map " + detail::quote(map.name()) + " (" +
                       detail::fmt(b.width()) + " x " + detail::fmt(b.height()) + " m) in any orientation");
}

}  // namespace mvnplan::geometry
