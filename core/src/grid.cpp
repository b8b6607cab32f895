#include "mvnplan/core/grid.hpp"

#include <algorithm>
#include <cstdlib>

namespace mvnplan {

std::size_t BlockedGrid::blocked_count() const {
  return static_cast<std::size_t>(std::count_if(cells.begin(), cells.end(), [](uint8_t c) { return c != 0; }));
}

bool SectorMask::contains(int a, int b) const {
  if (b < b_min || b > b_max()) return false;
  const Row& row = rows[static_cast<std::size_t>(b - b_min)];
  return a >= row.a_lo && a <= row.a_hi;
}

std::size_t SectorMask::cell_count() const {
  std::size_t c = 0;
  for (const Row& r : rows) c += static_cast<std::size_t>(r.a_hi - r.a_lo + 1);
  return c;
}

int SectorMask::reach() const {
  int r = std::max(std::abs(b_min), std::abs(b_max()));
  for (const Row& row : rows) r = std::max({r, std::abs(row.a_lo), std::abs(row.a_hi)});
  return r;
}

}  // namespace mvnplan
