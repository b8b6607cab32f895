#include "scenes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <utility>

namespace mvnplan::bench {
namespace {

struct Rect {
  int x0, y0, x1, y1;  // inclusive
};

void paint(Grid& g, Rect r, uint8_t v) {
  r.x0 = std::max(r.x0, 0);
  r.y0 = std::max(r.y0, 0);
  r.x1 = std::min(r.x1, g.n - 1);
  r.y1 = std::min(r.y1, g.n - 1);
  for (int y = r.y0; y <= r.y1; ++y) {
    for (int x = r.x0; x <= r.x1; ++x)
      g.cells[static_cast<size_t>(y) * static_cast<size_t>(g.n) + static_cast<size_t>(x)] = v;
  }
}

int pick(std::mt19937& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }

// Splits the room (interior, walls excluded) with a wall and recurses.
void partition(Grid& g, std::mt19937& rng, Rect room, int min_room) {
  const int w = room.x1 - room.x0 + 1, h = room.y1 - room.y0 + 1;
  const bool vertical = w >= h;
  const int span = vertical ? w : h;
  if (span < 2 * min_room + 3) {
    // Furniture: 0-3 rectangles inside the room, off the walls.
    for (int i = pick(rng, 0, 3); i-- > 0;) {
      const int fw = pick(rng, std::max(2, w / 10), std::max(3, w / 3));
      const int fh = pick(rng, std::max(2, h / 10), std::max(3, h / 3));
      if (fw + 8 >= w || fh + 8 >= h) continue;
      const int fx = pick(rng, room.x0 + 4, room.x1 - 4 - fw), fy = pick(rng, room.y0 + 4, room.y1 - 4 - fh);
      paint(g, {fx, fy, fx + fw - 1, fy + fh - 1}, 1);
    }
    return;
  }
  const int at = pick(rng, min_room, span - min_room - 3);
  const int length = vertical ? h : w;
  Rect wall = vertical ? Rect{room.x0 + at, room.y0, room.x0 + at + 2, room.y1}
                       : Rect{room.x0, room.y0 + at, room.x1, room.y0 + at + 2};
  paint(g, wall, 1);
  for (int d = pick(rng, 1, 2); d-- > 0;) {
    const int door = std::max(4, pick(rng, length / 20, length / 8));
    const int pos = pick(rng, 0, std::max(0, length - door));
    if (vertical) {
      paint(g, {wall.x0, room.y0 + pos, wall.x1, room.y0 + pos + door - 1}, 0);
    } else {
      paint(g, {room.x0 + pos, wall.y0, room.x0 + pos + door - 1, wall.y1}, 0);
    }
  }
  if (vertical) {
    partition(g, rng, {room.x0, room.y0, wall.x0 - 1, room.y1}, min_room);
    partition(g, rng, {wall.x1 + 1, room.y0, room.x1, room.y1}, min_room);
  } else {
    partition(g, rng, {room.x0, room.y0, room.x1, wall.y0 - 1}, min_room);
    partition(g, rng, {room.x0, wall.y1 + 1, room.x1, room.y1}, min_room);
  }
}

Grid make_floor_plan(int n) {
  Grid g;
  g.n = n;
  g.cells.assign(static_cast<size_t>(n) * static_cast<size_t>(n), 0);
  std::mt19937 rng(20240601U + static_cast<unsigned>(n));
  paint(g, {0, 0, n - 1, 3}, 1);
  paint(g, {0, n - 4, n - 1, n - 1}, 1);
  paint(g, {0, 0, 3, n - 1}, 1);
  paint(g, {n - 4, 0, n - 1, n - 1}, 1);
  partition(g, rng, {4, 4, n - 5, n - 5}, n / 8);
  std::bernoulli_distribution noise(0.002);
  for (auto& c : g.cells) {
    if (noise(rng)) c = 1;
  }
  return g;
}

mvn::Space space_2d(int width_bits) { return mvn::Space({width_bits, width_bits}); }

}  // namespace

const Grid& floor_plan(int n) {
  static std::map<int, Grid> cache;
  auto it = cache.find(n);
  if (it == cache.end()) it = cache.emplace(n, make_floor_plan(n)).first;
  return it->second;
}

const mvn::Bitmap& free_space_2d(int width_bits) {
  static std::map<int, mvn::Bitmap> cache;
  auto it = cache.find(width_bits);
  if (it != cache.end()) return it->second;
  const Grid& g = floor_plan(1 << width_bits);
  mvn::Bitmap b(space_2d(width_bits));
  for (int y = 0; y < g.n; ++y) {
    for (int x = 0; x < g.n; ++x) {
      if (!g.at(x, y)) b.set(mvn::Point{static_cast<uint32_t>(x), static_cast<uint32_t>(y), 0});
    }
  }
  return cache.emplace(width_bits, std::move(b)).first->second;
}

const mvn::Bitmap& cspace(int width_bits, int sector_bits) {
  static std::map<std::pair<int, int>, mvn::Bitmap> cache;
  const auto key = std::make_pair(width_bits, sector_bits);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const Grid& g = floor_plan(1 << width_bits);
  const int n = g.n;
  // Summed-area table of the obstacles for O(1) box tests.
  std::vector<uint32_t> sum(static_cast<size_t>(n + 1) * static_cast<size_t>(n + 1), 0);
  auto s = [&](int x, int y) -> uint32_t& {
    return sum[static_cast<size_t>(y) * static_cast<size_t>(n + 1) + static_cast<size_t>(x)];
  };
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) s(x + 1, y + 1) = g.at(x, y) + s(x, y + 1) + s(x + 1, y) - s(x, y);
  }
  const mvn::Space space({width_bits, width_bits, sector_bits}, {false, false, true});
  mvn::Bitmap b(space);
  const int sectors = 1 << sector_bits;
  // A 24 x 12 cell robot in the 1024 x 1024 plan, scaled with the plan.
  const double half_length = 12.0 * n / 1024.0, half_width = 6.0 * n / 1024.0;
  for (int k = 0; k < sectors; ++k) {
    const double theta = (k + 0.5) * 2.0 * std::numbers::pi / sectors;
    const int hx = static_cast<int>(
        std::ceil(half_length * std::abs(std::cos(theta)) + half_width * std::abs(std::sin(theta))));
    const int hy = static_cast<int>(
        std::ceil(half_length * std::abs(std::sin(theta)) + half_width * std::abs(std::cos(theta))));
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x) {
        const int x0 = x - hx, x1 = x + hx, y0 = y - hy, y1 = y + hy;
        if (x0 < 0 || y0 < 0 || x1 >= n || y1 >= n) continue;  // the robot would leave the map
        const uint32_t hits = s(x1 + 1, y1 + 1) - s(x0, y1 + 1) - s(x1 + 1, y0) + s(x0, y0);
        if (hits == 0) {
          b.set(mvn::Point{static_cast<uint32_t>(x), static_cast<uint32_t>(y), static_cast<uint32_t>(k)});
        }
      }
    }
  }
  return cache.emplace(key, std::move(b)).first->second;
}

std::vector<mvn::Code> cspace_by_sector(int width_bits, int sector_bits) {
  const mvn::Bitmap& full = cspace(width_bits, sector_bits);
  const mvn::Space space = full.space();
  const mvn::Space plane = space_2d(width_bits);
  std::vector<mvn::Code> out;
  for (uint32_t k = 0; k < space.size(2); ++k) {
    mvn::Bitmap slice(plane);
    for (uint32_t y = 0; y < plane.size(1); ++y) {
      for (uint32_t x = 0; x < plane.size(0); ++x) {
        if (full.test(mvn::Point{x, y, k})) slice.set(mvn::Point{x, y, 0});
      }
    }
    for (const mvn::Code& c : mvn::code_bitmap(slice)) {
      const std::array<int, 3> free{c.free_bits(0), c.free_bits(1), 0};
      out.push_back(mvn::Code::dyadic(space, mvn::Point{c.min(0), c.min(1), k}, free));
    }
  }
  return out;
}

const mvn::Bitmap& cluttered(int width_bits, int sector_bits) {
  static std::map<std::pair<int, int>, mvn::Bitmap> cache;
  const auto key = std::make_pair(width_bits, sector_bits);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const mvn::Space space({width_bits, width_bits, sector_bits}, {false, false, true});
  mvn::Bitmap b(space);
  b.fill(mvn::Code::whole(space));
  std::mt19937 rng(77U + static_cast<unsigned>(width_bits * 16 + sector_bits));
  const auto n = static_cast<int>(space.size(0)), t = static_cast<int>(space.size(2));
  for (int i = 0; i < 4000; ++i) {
    const int w = pick(rng, 1, 48), h = pick(rng, 1, 48), d = pick(rng, 1, std::min(16, t));
    const int x = pick(rng, 0, n - w), y = pick(rng, 0, n - h), z = pick(rng, 0, t - d);
    b.fill(mvn::Box{{static_cast<uint32_t>(x), static_cast<uint32_t>(y), static_cast<uint32_t>(z)},
                    {static_cast<uint32_t>(x + w - 1), static_cast<uint32_t>(y + h - 1),
                     static_cast<uint32_t>(z + d - 1)}},
           false);
  }
  std::bernoulli_distribution noise(0.02);
  for (uint32_t z = 0; z < space.size(2); ++z) {
    for (uint32_t y = 0; y < space.size(1); ++y) {
      for (uint32_t x = 0; x < space.size(0); ++x) {
        if (noise(rng)) b.set(mvn::Point{x, y, z}, false);
      }
    }
  }
  return cache.emplace(key, std::move(b)).first->second;
}

std::vector<mvn::Code> stored_codes(int width_bits, int sector_bits, size_t count) {
  std::vector<mvn::Code> all = mvn::code_bitmap(cluttered(width_bits, sector_bits));
  std::mt19937 rng(4242U);
  std::shuffle(all.begin(), all.end(), rng);
  if (all.size() > count) all.resize(count);
  return all;
}

}  // namespace mvnplan::bench
