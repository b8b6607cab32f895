#include "mvnplan/mvn/rows.hpp"

#include <algorithm>
#include <atomic>
#include <string>
#include <thread>

namespace mvnplan::mvn {
namespace rows_detail {

void intersect_rows(std::span<const XInterval> a, std::span<const XInterval> b, std::vector<XInterval>& out) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const uint32_t lo = std::max(a[i].lo, b[j].lo), hi = std::min(a[i].hi, b[j].hi);
    if (lo <= hi) out.push_back({lo, hi});
    if (a[i].hi < b[j].hi) {
      ++i;
    } else {
      ++j;
    }
  }
}

void subtract_rows(std::span<const XInterval> a, std::span<const XInterval> b, std::vector<XInterval>& out) {
  size_t j = 0;
  for (const XInterval& iv : a) {
    uint64_t lo = iv.lo;
    while (j < b.size() && b[j].hi < lo) ++j;
    size_t k = j;
    while (k < b.size() && b[k].lo <= iv.hi) {
      if (b[k].lo > lo) out.push_back({static_cast<uint32_t>(lo), b[k].lo - 1});
      lo = uint64_t{b[k].hi} + 1;
      if (b[k].hi >= iv.hi) break;
      ++k;
    }
    j = k;
    if (lo <= iv.hi) out.push_back({static_cast<uint32_t>(lo), iv.hi});
  }
}

void unite_rows(std::span<const XInterval> a, std::span<const XInterval> b, std::vector<XInterval>& out) {
  size_t i = 0, j = 0;
  const size_t first = out.size();
  while (i < a.size() || j < b.size()) {
    const XInterval next = j >= b.size() || (i < a.size() && a[i].lo <= b[j].lo) ? a[i++] : b[j++];
    if (out.size() > first && uint64_t{out.back().hi} + 1 >= next.lo) {
      out.back().hi = std::max(out.back().hi, next.hi);
    } else {
      out.push_back(next);
    }
  }
}

// Sorts one row's intervals and merges those that overlap or touch, in place; returns the
// new count.
size_t normalise(XInterval* first, size_t n) {
  if (n == 0) return 0;
  if (std::is_sorted(first, first + n, [](const XInterval& a, const XInterval& b) { return a.lo < b.lo; })) {
    // already in order: only merge
  } else if (n <= 16) {  // rows are short: insertion sort
    for (size_t i = 1; i < n; ++i) {
      const XInterval v = first[i];
      size_t j = i;
      for (; j > 0 && first[j - 1].lo > v.lo; --j) first[j] = first[j - 1];
      first[j] = v;
    }
  } else {
    std::sort(first, first + n, [](const XInterval& a, const XInterval& b) { return a.lo < b.lo; });
  }
  size_t k = 0;
  for (size_t i = 1; i < n; ++i) {
    if (uint64_t{first[k].hi} + 1 >= first[i].lo) {
      first[k].hi = std::max(first[k].hi, first[i].hi);
    } else {
      first[++k] = first[i];
    }
  }
  return k + 1;
}

}  // namespace rows_detail

namespace {

using rows_detail::normalise;

template <class Op>
RowSlice row_op(const RowSlice& a, const RowSlice& b, Op op) {
  if (a.rows() != b.rows()) throw MvnError("mvn::RowSlice: slices of different row counts");
  RowSlice out(a.rows());
  std::vector<XInterval> tmp;
  for (uint32_t y = 0; y < a.rows(); ++y) {
    tmp.clear();
    op(a.row(y), b.row(y), tmp);
    for (const XInterval& iv : tmp) out.push(iv);
    out.end_row();
  }
  return out;
}

// Slices from intervals tagged by a global row index (slice * rows + y).
std::vector<RowSlice> build_slices(size_t slices, uint32_t rows, std::span<const uint32_t> row_of,
                                   std::span<const XInterval> ivs) {
  const size_t total = slices * rows;
  std::vector<uint32_t> start(total + 1, 0);
  for (uint32_t r : row_of) ++start[r + 1];
  for (size_t r = 0; r < total; ++r) start[r + 1] += start[r];
  std::vector<XInterval> sorted(ivs.size());
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (size_t i = 0; i < ivs.size(); ++i) sorted[fill[row_of[i]]++] = ivs[i];
  }
  std::vector<RowSlice> out;
  out.reserve(slices);
  for (size_t s = 0; s < slices; ++s) {
    RowSlice slice(rows);
    for (uint32_t y = 0; y < rows; ++y) {
      const size_t r = s * rows + y;
      const size_t n = normalise(sorted.data() + start[r], start[r + 1] - start[r]);
      for (size_t i = 0; i < n; ++i) slice.push(sorted[start[r] + i]);
      slice.end_row();
    }
    out.push_back(std::move(slice));
  }
  return out;
}

// Runs work(i) for i in [0, count) on up to `threads` threads.
template <class Work>
void parallel_for(size_t count, unsigned threads, Work&& work) {
  std::atomic<size_t> next{0};
  const auto run = [&] {
    for (size_t i = next++; i < count; i = next++) work(i);
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < std::min<size_t>(threads, count); ++t) pool.emplace_back(run);
  run();
  for (auto& t : pool) t.join();
}

uint16_t valid_word(int width, int level) {
  return static_cast<uint16_t>(((uint32_t{1} << width) - 1) & ~((uint32_t{1} << level) - 1));
}

void require_rows_space(const Space& space, const char* operation) {
  if (space.dims() < 2) throw MvnError(std::string("mvn::") + operation + ": needs 2 or 3 dimensions");
}

}  // namespace

uint64_t RowSlice::cells() const {
  uint64_t n = 0;
  for (const XInterval& iv : items_) n += uint64_t{iv.hi} - iv.lo + 1;
  return n;
}

RowSlice RowSlice::unite(const RowSlice& other) const { return row_op(*this, other, rows_detail::unite_rows); }
RowSlice RowSlice::intersect(const RowSlice& other) const {
  return row_op(*this, other, rows_detail::intersect_rows);
}
RowSlice RowSlice::subtract(const RowSlice& other) const { return row_op(*this, other, rows_detail::subtract_rows); }

RowSlice RowSlice::from_unsorted(uint32_t rows, std::span<const uint32_t> row_of, std::span<const XInterval> ivs) {
  if (row_of.size() != ivs.size()) throw MvnError("mvn::RowSlice::from_unsorted: one row per interval");
  for (uint32_t r : row_of) {
    if (r >= rows) throw MvnError("mvn::RowSlice::from_unsorted: row outside the slice");
  }
  return std::move(build_slices(1, rows, row_of, ivs).front());
}

std::vector<RowSlice> slices_of(std::span<const Code> set, const Space& space, unsigned threads) {
  require_rows_space(space, "slices_of");
  const int wy = space.width(1);
  const uint32_t rows = space.size(1);
  const bool three = space.dims() == 3;
  const size_t slices = three ? space.size(2) : 1;
  // A code's y interval is a node of the y trie (heap numbering: node (1 << (wy - level)) + k
  // holds rows k * 2^level .. (k + 1) * 2^level - 1). Codes are bucketed by (theta cell,
  // y node), in order of Xmin; then each theta cell's rows are the union, down the y trie,
  // of the intervals stored at a node and at its ancestors: the work follows the merged
  // intervals per row, not the rows every code spans.
  const size_t nodes = size_t{2} << wy;  // index 0 unused
  const size_t buckets = slices * nodes;
  std::vector<uint32_t> by_x(set.size());
  {
    std::vector<uint32_t> at(size_t{space.size(0)} + 1, 0);
    for (const Code& c : set) {
      if (!c.fits(space)) throw MvnError("mvn::slices_of: code " + c.to_string() + " does not fit the space");
      ++at[c.min(0) + 1];
    }
    for (size_t x = 0; x < space.size(0); ++x) at[x + 1] += at[x];
    for (size_t i = 0; i < set.size(); ++i) by_x[at[set[i].min(0)]++] = static_cast<uint32_t>(i);
  }
  const auto node_of = [&](const Code& c) {
    const int level = c.free_bits(1);
    return (size_t{1} << (wy - level)) + (c.min(1) >> level);
  };
  std::vector<uint32_t> start(buckets + 1, 0);
  for (const Code& c : set) {
    const uint32_t t0 = three ? c.min(2) : 0, t1 = three ? c.max(2) : 0;
    for (uint32_t t = t0; t <= t1; ++t) ++start[t * nodes + node_of(c) + 1];
  }
  for (size_t b = 0; b < buckets; ++b) start[b + 1] += start[b];
  std::vector<XInterval> bucketed(start[buckets]);
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (const uint32_t i : by_x) {
      const Code& c = set[i];
      const uint32_t t0 = three ? c.min(2) : 0, t1 = three ? c.max(2) : 0;
      for (uint32_t t = t0; t <= t1; ++t) bucketed[fill[t * nodes + node_of(c)]++] = {c.min(0), c.max(0)};
    }
  }
  std::vector<RowSlice> out(slices);
  // Two levels of the y trie at a time, each as rows of a compact array.
  parallel_for(slices, threads, [&](size_t s) {
    std::vector<uint32_t> parent_start, child_start;
    std::vector<XInterval> parent_items, child_items, own;
    const size_t base = s * nodes;
    parent_start.assign(1, 0);
    for (int level = wy; level >= 0; --level) {
      const size_t first = size_t{1} << (wy - level), count = first;
      child_start.assign(1, 0);
      child_items.clear();
      for (size_t k = 0; k < count; ++k) {
        const size_t b = base + first + k;
        own.assign(bucketed.begin() + start[b], bucketed.begin() + start[b + 1]);
        own.resize(normalise(own.data(), own.size()));
        if (level == wy) {
          child_items.insert(child_items.end(), own.begin(), own.end());
        } else {
          const size_t p = k / 2;
          rows_detail::unite_rows(own, {parent_items.data() + parent_start[p], parent_items.data() + parent_start[p + 1]},
                                  child_items);
        }
        child_start.push_back(static_cast<uint32_t>(child_items.size()));
      }
      parent_start.swap(child_start);
      parent_items.swap(child_items);
    }
    RowSlice slice(rows);
    for (uint32_t y = 0; y < rows; ++y) {
      for (uint32_t i = parent_start[y]; i < parent_start[y + 1]; ++i) slice.push(parent_items[i]);
      slice.end_row();
    }
    out[s] = std::move(slice);
  });
  return out;
}

std::vector<Code> code_slices(std::span<const RowSlice> slices, const Space& space, unsigned threads) {
  require_rows_space(space, "code_slices");
  const int dims = space.dims();
  const size_t count = dims == 3 ? space.size(2) : 1;
  if (slices.size() != count) throw MvnError("mvn::code_slices: one slice per theta cell");
  for (const RowSlice& s : slices) {
    if (s.rows() != space.size(1)) throw MvnError("mvn::code_slices: a slice has the wrong row count");
  }
  const std::array<uint8_t, kMaxDims> widths{static_cast<uint8_t>(space.width(0)), static_cast<uint8_t>(space.width(1)),
                                             static_cast<uint8_t>(dims == 3 ? space.width(2) : 0)};
  std::vector<Code> out;
  const auto n = static_cast<size_t>(dims);
  const auto code_one = [&](const RowSlice& slice, uint32_t t_lo, int t_level, std::vector<Code>& sink) {
    for_each_slice_code(slice, space.width(1), [&](uint32_t x, int xl, uint32_t y, int yl) {
      const std::array<uint16_t, kMaxDims> c{static_cast<uint16_t>(x), static_cast<uint16_t>(y), static_cast<uint16_t>(t_lo)};
      const std::array<uint16_t, kMaxDims> v{valid_word(space.width(0), xl), valid_word(space.width(1), yl),
                                             dims == 3 ? valid_word(space.width(2), t_level) : uint16_t{0}};
      sink.emplace_back(std::span<const uint16_t>(c.data(), n), std::span<const uint16_t>(v.data(), n),
                       std::span<const uint8_t>(widths.data(), n));
    });
  };
  if (dims == 2) {
    code_one(slices[0], 0, 0, out);
    return out;
  }
  // Theta first: Y(node) = the cells every theta cell of the node holds; a node codes
  // Y(node) minus Y(parent) (what its parent does not already code).
  const int width_t = space.width(2);
  std::vector<RowSlice> level(slices.begin(), slices.end()), up;
  std::vector<std::vector<Code>> per_node;
  for (int l = 0; l <= width_t; ++l) {
    const size_t nodes = size_t{1} << (width_t - l);
    up.assign(l < width_t ? nodes / 2 : 0, RowSlice());
    parallel_for(up.size(), threads, [&](size_t k) { up[k] = level[2 * k].intersect(level[2 * k + 1]); });
    per_node.assign(nodes, {});
    parallel_for(nodes, threads, [&](size_t k) {
      if (level[k].empty()) return;
      if (l < width_t && !up[k / 2].empty()) {
        code_one(level[k].subtract(up[k / 2]), static_cast<uint32_t>(k << l), l, per_node[k]);
      } else {
        code_one(level[k], static_cast<uint32_t>(k << l), l, per_node[k]);
      }
    });
    for (const auto& codes : per_node) out.insert(out.end(), codes.begin(), codes.end());
    level.swap(up);
  }
  return out;
}

std::vector<Code> fuse_on_rows(std::span<const Code> set, const Space& space, unsigned threads) {
  const auto slices = slices_of(set, space, threads);
  return code_slices(slices, space, threads);
}

}  // namespace mvnplan::mvn
