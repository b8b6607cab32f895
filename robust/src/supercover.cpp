// The exact supercover of a segment (supercover.hpp), for the ray tracing of section 8.3.
#include "mvnplan/robust/supercover.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mvnplan::robust {
namespace {

__extension__ using i128 = __int128;

constexpr int64_t kScale = int64_t{1} << kSupercoverBits;

// floor(n / d) and ceil(n / d) for d > 0.
i128 floor_div(i128 n, i128 d) {
  i128 q = n / d;
  if ((n % d != 0) && (n < 0)) --q;
  return q;
}
i128 ceil_div(i128 n, i128 d) { return -floor_div(-n, d); }

// The closed cell interval [k, k+1] (in fixed point [k S, (k+1) S]) meets [lo, hi] (rationals
// lo_n / den, hi_n / den, den > 0): k from ceil(lo / S) - 1 to floor(hi / S).
void rows(i128 lo_n, i128 hi_n, i128 den, int64_t& first, int64_t& last) {
  first = static_cast<int64_t>(ceil_div(lo_n, den * kScale) - 1);
  last = static_cast<int64_t>(floor_div(hi_n, den * kScale));
}

}  // namespace

FixedPoint to_fixed(geometry::Vec2 p) {
  const double x = std::nearbyint(p.x * static_cast<double>(kScale)), y = std::nearbyint(p.y * static_cast<double>(kScale));
  constexpr double kMax = 1125899906842624.0;  // 2^50
  if (!(std::abs(x) <= kMax && std::abs(y) <= kMax)) throw std::invalid_argument("supercover: coordinate out of range");
  return {static_cast<int64_t>(x), static_cast<int64_t>(y)};
}

std::vector<GridCell> supercover(geometry::Vec2 a, geometry::Vec2 b) { return supercover(to_fixed(a), to_fixed(b)); }

std::vector<GridCell> supercover(FixedPoint a, FixedPoint b) {
  std::vector<GridCell> out;
  const int64_t dx = b.x - a.x, dy = b.y - a.y;
  const bool up = dy >= 0;
  // Columns met, in the order of travel along x.
  const int64_t xmin = std::min(a.x, b.x), xmax = std::max(a.x, b.x);
  int64_t c0 = 0, c1 = 0;
  rows(xmin, xmax, 1, c0, c1);
  const auto emit_column = [&](int64_t i, int64_t j0, int64_t j1) {
    if (up) {
      for (int64_t j = j0; j <= j1; ++j) out.push_back({i, j});
    } else {
      for (int64_t j = j1; j >= j0; --j) out.push_back({i, j});
    }
  };
  if (dx == 0) {
    // Vertical (or a point): every column holding x, the rows of [ymin, ymax].
    int64_t j0 = 0, j1 = 0;
    rows(std::min(a.y, b.y), std::max(a.y, b.y), 1, j0, j1);
    // Row by row in the order of travel, both columns of a grid line side by side.
    if (up) {
      for (int64_t j = j0; j <= j1; ++j) {
        for (int64_t i = c0; i <= c1; ++i) out.push_back({i, j});
      }
    } else {
      for (int64_t j = j1; j >= j0; --j) {
        for (int64_t i = c0; i <= c1; ++i) out.push_back({i, j});
      }
    }
    return out;
  }
  // y(x) = (a.y dx + (x - a.x) dy) / dx, written over the positive denominator |dx|.
  const i128 den = dx > 0 ? dx : -dx;
  const auto y_num = [&](int64_t x) {
    const i128 n = static_cast<i128>(a.y) * dx + static_cast<i128>(x - a.x) * dy;
    return dx > 0 ? n : -n;
  };
  const auto column = [&](int64_t i) {
    // The part of the segment over the closed column [i S, (i+1) S].
    const int64_t x_lo = std::max(i * kScale, xmin), x_hi = std::min((i + 1) * kScale, xmax);
    i128 y0 = y_num(x_lo), y1 = y_num(x_hi);
    if (y0 > y1) std::swap(y0, y1);
    int64_t j0 = 0, j1 = 0;
    rows(y0, y1, den, j0, j1);
    emit_column(i, j0, j1);
  };
  if (dx > 0) {
    for (int64_t i = c0; i <= c1; ++i) column(i);
  } else {
    for (int64_t i = c1; i >= c0; --i) column(i);
  }
  return out;
}

}  // namespace mvnplan::robust
