#include "mvnplan/baselines/turn_in_place.hpp"

#include <cmath>
#include <cstddef>
#include <numbers>

#include "mvnplan/geometry/sectors.hpp"

namespace mvnplan::baselines::tip {

using geometry::Pose;
using geometry::wrap_angle;

namespace {

constexpr double kPi = std::numbers::pi;
// A turn this close to a half turn may be read as going either way round by another wrap
// function (validation::check_path, tools/check_path.py): such a turn is checked both ways.
constexpr double kNearHalfTurn = 1e-6;

bool turn_free(const FootprintChecker& checker, double x, double y, double theta, double turn) {
  if (std::abs(turn) > kPi - kNearHalfTurn) return checker.rotation_free(x, y, theta, 2 * kPi);
  return checker.rotation_free(x, y, theta, turn);
}

}  // namespace

Motion decompose(const Pose& a, const Pose& b) {
  Motion m;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double d = std::hypot(dx, dy);
  if (d <= kSamePosition) {
    m.rotation_only = true;
    m.first_turn = wrap_angle(b.theta - a.theta);
    m.heading = wrap_angle(b.theta);
    return m;
  }
  m.heading = std::atan2(dy, dx);
  if (m.heading <= -kPi) m.heading = kPi;
  m.first_turn = wrap_angle(m.heading - a.theta);
  m.drive = d;
  m.second_turn = wrap_angle(b.theta - m.heading);
  return m;
}

double cost(const Pose& a, const Pose& b, double rotation_weight) {
  const Motion m = decompose(a, b);
  return m.drive + rotation_weight * (std::abs(m.first_turn) + std::abs(m.second_turn));
}

Pose interpolate(const Pose& a, const Pose& b, double t, double rotation_weight) {
  if (t <= 0) return a;
  if (t >= 1) return b;
  const Motion m = decompose(a, b);
  if (m.rotation_only) return {a.x, a.y, wrap_angle(a.theta + t * m.first_turn)};
  const double r1 = rotation_weight * std::abs(m.first_turn), r2 = rotation_weight * std::abs(m.second_turn);
  double s = t * (r1 + m.drive + r2);
  if (s < r1) return {a.x, a.y, wrap_angle(a.theta + m.first_turn * (s / r1))};
  s -= r1;
  if (s < m.drive) {
    const double f = s / m.drive;
    return {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), m.heading};
  }
  s -= m.drive;
  if (r2 <= 0) return {b.x, b.y, m.heading};
  return {b.x, b.y, wrap_angle(m.heading + m.second_turn * std::min(1.0, s / r2))};
}

bool motion_free(const FootprintChecker& checker, const Pose& a, const Pose& b) {
  const Motion m = decompose(a, b);
  if (m.rotation_only) return turn_free(checker, a.x, a.y, a.theta, m.first_turn);
  return turn_free(checker, a.x, a.y, a.theta, m.first_turn) &&
         checker.drive_free({a.x, a.y, m.heading}, {b.x, b.y, m.heading}) &&
         turn_free(checker, b.x, b.y, m.heading, m.second_turn);
}

std::vector<Pose> to_contract(const std::vector<Pose>& states) {
  std::vector<Pose> out;
  if (states.empty()) return out;
  // turn[i]: the signed turn of the step ending at out[i] when it is a rotation (else NaN).
  std::vector<double> turn;
  out.push_back({states[0].x, states[0].y, wrap_angle(states[0].theta)});
  turn.push_back(std::nan(""));
  constexpr double kNoTurn = 1e-12;
  const auto rotate_to = [&](double x, double y, double angle, double heading) {
    if (std::abs(angle) <= kNoTurn) return;
    out.push_back({x, y, wrap_angle(heading)});
    turn.push_back(angle);
    // Merge the last two steps while both are rotations whose sum stays inside (-pi, pi): the
    // merged turn sweeps only headings the two swept.
    for (size_t n = out.size(); n >= 3 && !std::isnan(turn[n - 1]) && !std::isnan(turn[n - 2]);
         n = out.size()) {
      const double merged = turn[n - 2] + turn[n - 1];
      if (std::abs(merged) >= kPi - kNearHalfTurn) break;
      out.erase(out.begin() + static_cast<std::ptrdiff_t>(n - 2));
      turn.erase(turn.begin() + static_cast<std::ptrdiff_t>(n - 2));
      turn.back() = merged;
      if (std::abs(merged) <= kNoTurn) {
        out.pop_back();
        turn.pop_back();
        break;
      }
    }
  };
  for (size_t i = 0; i + 1 < states.size(); ++i) {
    const Pose& a = states[i];
    const Pose& b = states[i + 1];
    const Motion m = decompose(a, b);
    if (m.rotation_only) {
      rotate_to(b.x, b.y, m.first_turn, b.theta);
      continue;
    }
    rotate_to(a.x, a.y, m.first_turn, m.heading);
    out.push_back({b.x, b.y, m.heading});
    turn.push_back(std::nan(""));
    rotate_to(b.x, b.y, m.second_turn, b.theta);
  }
  return out;
}

}  // namespace mvnplan::baselines::tip
