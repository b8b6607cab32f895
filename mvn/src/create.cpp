#include "mvnplan/mvn/create.hpp"

#include <algorithm>
#include <bit>
#include <string>

namespace mvnplan::mvn {
namespace {

// Per-dimension intervals of one box, without allocation.
struct IntervalList {
  std::array<DyadicInterval, 2 * kMaxWidth + 2> items;
  int count = 0;
};

void intervals_into(uint32_t lo, uint32_t hi, IntervalList& out) {
  out.count = 0;
  for_each_dyadic_interval(lo, hi, [&](DyadicInterval iv) { out.items[out.count++] = iv; });
}

}  // namespace

std::vector<DyadicInterval> create_intervals(uint32_t lo, uint32_t hi, int width) {
  if (width < 0 || width > kMaxWidth) {
    throw MvnError("mvn::create_intervals: width " + std::to_string(width) + " is outside [0, 16]");
  }
  if (lo > hi || hi >= (uint32_t{1} << width)) {
    throw MvnError("mvn::create_intervals: interval [" + std::to_string(lo) + ", " + std::to_string(hi) +
                   "] is empty or leaves [0, " + std::to_string((uint32_t{1} << width) - 1) + "]");
  }
  IntervalList list;
  intervals_into(lo, hi, list);
  return {list.items.begin(), list.items.begin() + list.count};
}

void append_codes(const Space& space, const Box& box, std::vector<Code>& out) {
  std::array<IntervalList, kMaxDims> per_dim;
  const int dims = space.dims();
  for (int d = 0; d < dims; ++d) {
    if (box.lo[d] > box.hi[d] || box.hi[d] >= space.size(d)) {
      throw MvnError("mvn::create_codes: box [" + std::to_string(box.lo[d]) + ", " + std::to_string(box.hi[d]) +
                     "] of dimension " + std::to_string(d) + " is empty or leaves [0, " +
                     std::to_string(space.size(d) - 1) + "]");
    }
    intervals_into(box.lo[d], box.hi[d], per_dim[d]);
  }
  // The product of the per-dimension lists (section 5.1, "for more dimensions").
  std::array<int, kMaxDims> idx{};
  std::array<uint16_t, kMaxDims> c{}, v{};
  std::array<uint8_t, kMaxDims> w{};
  for (int d = 0; d < dims; ++d) w[d] = static_cast<uint8_t>(space.width(d));
  const auto n = static_cast<size_t>(dims);
  while (true) {
    for (int d = 0; d < dims; ++d) {
      const DyadicInterval& iv = per_dim[d].items[idx[d]];
      c[d] = static_cast<uint16_t>(iv.lo);
      v[d] = static_cast<uint16_t>(((uint32_t{1} << space.width(d)) - 1) & ~((uint32_t{1} << iv.level) - 1));
    }
    out.emplace_back(std::span<const uint16_t>(c.data(), n), std::span<const uint16_t>(v.data(), n),
                     std::span<const uint8_t>(w.data(), n));
    int d = dims - 1;
    while (d >= 0 && ++idx[d] == per_dim[d].count) idx[d--] = 0;
    if (d < 0) break;
  }
}

std::vector<Code> create_codes(const Space& space, const Box& box) {
  std::vector<Code> out;
  append_codes(space, box, out);
  return out;
}

void append_codes_clipped(const Space& space, const std::array<int64_t, kMaxDims>& lo,
                          const std::array<int64_t, kMaxDims>& hi, std::vector<Code>& out) {
  // Per dimension up to two pieces (a periodic interval crossing the seam splits in two).
  std::array<std::array<std::pair<uint32_t, uint32_t>, 2>, kMaxDims> pieces{};
  std::array<int, kMaxDims> count{};
  const int dims = space.dims();
  for (int d = 0; d < dims; ++d) {
    const int64_t size = space.size(d);
    if (lo[d] > hi[d]) return;
    if (space.periodic(d)) {
      if (hi[d] - lo[d] + 1 >= size) {
        pieces[d][count[d]++] = {0, static_cast<uint32_t>(size - 1)};
        continue;
      }
      const int64_t a = ((lo[d] % size) + size) % size;
      const int64_t b = a + (hi[d] - lo[d]);
      if (b < size) {
        pieces[d][count[d]++] = {static_cast<uint32_t>(a), static_cast<uint32_t>(b)};
      } else {
        pieces[d][count[d]++] = {static_cast<uint32_t>(a), static_cast<uint32_t>(size - 1)};
        pieces[d][count[d]++] = {0, static_cast<uint32_t>(b - size)};
      }
    } else {
      const int64_t a = std::max<int64_t>(lo[d], 0);
      const int64_t b = std::min<int64_t>(hi[d], size - 1);
      if (a > b) return;
      pieces[d][count[d]++] = {static_cast<uint32_t>(a), static_cast<uint32_t>(b)};
    }
  }
  std::array<int, kMaxDims> idx{};
  while (true) {
    Box box;
    for (int d = 0; d < dims; ++d) {
      box.lo[d] = pieces[d][idx[d]].first;
      box.hi[d] = pieces[d][idx[d]].second;
    }
    append_codes(space, box, out);
    int d = dims - 1;
    while (d >= 0 && ++idx[d] == count[d]) idx[d--] = 0;
    if (d < 0) break;
  }
}

std::vector<Code> translate(const Code& code, const std::array<int64_t, kMaxDims>& offset, const Space& space) {
  if (!code.fits(space)) {
    throw MvnError("mvn::translate: code " + code.to_string() + " does not belong to the space");
  }
  std::array<int64_t, kMaxDims> lo{}, hi{};
  for (int d = 0; d < space.dims(); ++d) {
    lo[d] = int64_t{code.min(d)} + offset[d];
    hi[d] = int64_t{code.max(d)} + offset[d];
  }
  std::vector<Code> out;
  append_codes_clipped(space, lo, hi, out);
  return out;
}

}  // namespace mvnplan::mvn
