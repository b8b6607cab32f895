#include "mvnplan/geometry/sectors.hpp"

#include <bit>
#include <cmath>
#include <numbers>
#include <string>

#include "internal.hpp"

namespace mvnplan::geometry {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

void check_sector(int s, int n) {
  check_sector_count(n);
  if (s < 0 || s >= n) {
    throw InputError("command line", "sector",
                     "sector " + std::to_string(s) + " is outside [0, " + std::to_string(n) + ")");
  }
}

}  // namespace

void check_sector_count(int n) {
  if (n < 1 || n > kMaxSectors || !std::has_single_bit(static_cast<unsigned>(n))) {
    throw InputError("command line", "sectors",
                     "the number of orientation sectors must be a power of two from 1 to " +
                         std::to_string(kMaxSectors) + ", got " + std::to_string(n));
  }
}

int sector_bits(int n) {
  check_sector_count(n);
  return std::countr_zero(static_cast<unsigned>(n));
}

int sector_of(double theta, int n) {
  check_sector_count(n);
  if (!std::isfinite(theta)) {
    throw InputError("command line", "heading", "must be a finite angle, got " + detail::fmt(theta));
  }
  double t = std::fmod(theta, kTwoPi);  // (-2pi, 2pi)
  if (t < 0) t += kTwoPi;
  const double k = std::floor(t * n / kTwoPi + 0.5);
  long s = static_cast<long>(k) % n;
  if (s < 0) s += n;
  return static_cast<int>(s);
}

double sector_lo(int s, int n) {
  check_sector(s, n);
  return (s - 0.5) * kTwoPi / n;
}

double sector_hi(int s, int n) {
  check_sector(s, n);
  return (s + 0.5) * kTwoPi / n;
}

double sector_center(int s, int n) {
  check_sector(s, n);
  return mvnplan::sector_center(s, n);
}

}  // namespace mvnplan::geometry
