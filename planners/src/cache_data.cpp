#include "cache_data.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <numeric>

#include "mvnplan/core/angle.hpp"

namespace mvnplan::planners::detail {
namespace {

constexpr double kCellTol = 1e-7;    // cells: "comes within" for the strict motions
constexpr double kSectorTol = 1e-7;  // sector widths


// Cells [i, i + 1] meeting [lo, hi].
inline int64_t first_cell(double lo) { return static_cast<int64_t>(std::ceil(lo - 1.0)); }
inline int64_t last_cell(double hi) { return static_cast<int64_t>(std::floor(hi)); }

uint32_t find(std::vector<uint32_t>& parent, uint32_t a) {
  while (parent[a] != a) {
    parent[a] = parent[parent[a]];
    a = parent[a];
  }
  return a;
}
void unite(std::vector<uint32_t>& parent, uint32_t a, uint32_t b) {
  a = find(parent, a);
  b = find(parent, b);
  if (a != b) parent[std::max(a, b)] = std::min(a, b);
}

}  // namespace

CacheData::CacheData(const cspace::Model& model, const cspace::GridFrame& frame)
    : idx_(model, frame), side_(idx_.side()), sectors_(idx_.sectors()) {
  words_ = static_cast<size_t>((sectors_ + 63) / 64);
  const size_t cells = static_cast<size_t>(side_) * static_cast<size_t>(side_);
  bits_.assign(cells * words_, 0);
  std::vector<uint64_t> mask(words_, 0);
  for (size_t k = 0; k < model.codes.size(); ++k) {
    const mvn::Code& c = model.codes[k];
    const CodeInfo ci = make_info(static_cast<uint32_t>(k));
    // The code's voxels into the bitset, word by word.
    std::fill(mask.begin(), mask.end(), 0);
    for (int s = ci.s_lo; s <= ci.s_hi; ++s) mask[static_cast<size_t>(s >> 6)] |= uint64_t{1} << (s & 63);
    for (uint32_t j = c.min(1); j <= c.max(1); ++j) {
      for (uint32_t i = c.min(0); i <= c.max(0); ++i) {
        uint64_t* cell = &bits_[cell_word(i, j)];
        for (size_t q = 0; q < words_; ++q) cell[q] |= mask[q];
      }
    }
    if (ci.count >= sectors_) {
      TurnPoint t;
      t.x = idx_.x_of(0.5 * (ci.rect.x0 + ci.rect.x1));
      t.y = idx_.y_of(0.5 * (ci.rect.y0 + ci.rect.y1));
      t.p = {idx_.u_of(t.x), idx_.v_of(t.y)};
      t.code = static_cast<uint32_t>(k);
      turn_points_.push_back(t);
    }
  }
  // The codes over each cell, by a count and a fill pass (codes are disjoint, so a cell holds
  // at most one code per sector).
  cell_begin_.assign(cells + 1, 0);
  for (const mvn::Code& c : model.codes) {
    for (uint32_t j = c.min(1); j <= c.max(1); ++j) {
      for (uint32_t i = c.min(0); i <= c.max(0); ++i)
        ++cell_begin_[static_cast<size_t>(j) * static_cast<size_t>(side_) + i + 1];
    }
  }
  std::partial_sum(cell_begin_.begin(), cell_begin_.end(), cell_begin_.begin());
  cell_codes_.resize(cell_begin_.back());
  {
    std::vector<uint32_t> at(cell_begin_.begin(), cell_begin_.end() - 1);
    for (size_t k = 0; k < model.codes.size(); ++k) {
      const mvn::Code& c = model.codes[k];
      for (uint32_t j = c.min(1); j <= c.max(1); ++j) {
        for (uint32_t i = c.min(0); i <= c.max(0); ++i) {
          cell_codes_[at[static_cast<size_t>(j) * static_cast<size_t>(side_) + i]++] =
              static_cast<uint32_t>(k);
        }
      }
    }
  }
  full_.assign(cells, 0);
  any_.assign(cells, 0);
  for (size_t c = 0; c < cells; ++c) {
    int n = 0;
    for (size_t q = 0; q < words_; ++q) n += std::popcount(bits_[c * words_ + q]);
    full_[c] = n == sectors_ ? 1 : 0;
    any_[c] = n > 0 ? 1 : 0;
  }

  // Bucket grid of the turn points.
  bucket_cells_ = 16;
  buckets_ = std::max(1, (side_ + bucket_cells_ - 1) / bucket_cells_);
  const auto nb = static_cast<size_t>(buckets_) * static_cast<size_t>(buckets_);
  bucket_begin_.assign(nb + 1, 0);
  auto bucket_of = [&](const TurnPoint& t) {
    const int bx = std::clamp(static_cast<int>(std::floor(t.p.x / bucket_cells_)), 0, buckets_ - 1);
    const int by = std::clamp(static_cast<int>(std::floor(t.p.y / bucket_cells_)), 0, buckets_ - 1);
    return static_cast<size_t>(by) * static_cast<size_t>(buckets_) + static_cast<size_t>(bx);
  };
  for (const TurnPoint& t : turn_points_) ++bucket_begin_[bucket_of(t) + 1];
  std::partial_sum(bucket_begin_.begin(), bucket_begin_.end(), bucket_begin_.begin());
  bucket_items_.resize(turn_points_.size());
  std::vector<uint32_t> fill(bucket_begin_.begin(), bucket_begin_.end() - 1);
  for (size_t k = 0; k < turn_points_.size(); ++k) bucket_items_[fill[bucket_of(turn_points_[k])]++] = static_cast<uint32_t>(k);
  // Every search reads the infos of the codes it meets: built with the cache.
  std::call_once(infos_once_, [this] { build_infos(); });
}

CodeInfo CacheData::make_info(uint32_t code) const {
  const mvn::Code& c = model().codes[code];
  CodeInfo ci;
  ci.rect = {static_cast<double>(c.min(0)), static_cast<double>(c.min(1)), static_cast<double>(c.max(0)) + 1.0,
             static_cast<double>(c.max(1)) + 1.0};
  ci.s_lo = static_cast<int>(c.min(2));
  ci.s_hi = static_cast<int>(c.max(2));
  ci.count = ci.s_hi - ci.s_lo + 1;
  const double w = idx_.sector_width();
  ci.arc = {(ci.s_lo - 0.5) * w, ci.count >= sectors_ ? kTwoPi : ci.count * w};
  return ci;
}

void CacheData::build_infos() const {
  const size_t n = model().codes.size();
  info_.resize(n);
  for (size_t k = 0; k < n; ++k) info_[k] = make_info(static_cast<uint32_t>(k));
  adjacent_.resize(n);
  adjacent_ready_ = std::make_unique<std::atomic<uint8_t>[]>(n);
  for (size_t k = 0; k < n; ++k) adjacent_ready_[k].store(0, std::memory_order_relaxed);
}

std::vector<Adjacent> CacheData::neighbours_of(uint32_t code) const {
  // MvnTree::neighbours (faces in the order x low, x high, y low, y high, theta low, theta high;
  // per face the codes meeting the one-cell strip just outside it, theta wrapping, in trie
  // order = index order), read from the per-cell code lists: across an x or y face the codes
  // over the strip's cells sharing a sector, across a theta face the codes over the code's
  // cells holding the sector beyond.
  const mvn::Code& c = model().codes[code];
  const CodeInfo& ci = info_[code];
  std::vector<Adjacent> out;
  std::vector<uint32_t> face;
  auto flush = [&](mvn::Face f) {
    std::sort(face.begin(), face.end());
    face.erase(std::unique(face.begin(), face.end()), face.end());
    for (uint32_t v : face) out.push_back({v, f});
    face.clear();
  };
  auto cell = [&](int64_t i, int64_t j) {
    const size_t k = static_cast<size_t>(j) * static_cast<size_t>(side_) + static_cast<size_t>(i);
    return std::pair<const uint32_t*, const uint32_t*>(cell_codes_.data() + cell_begin_[k],
                                                       cell_codes_.data() + cell_begin_[k + 1]);
  };
  for (int d = 0; d < 2; ++d) {
    const int64_t lo = c.min(d), hi = c.max(d);
    if (hi - lo + 1 == side_) continue;
    const int e = 1 - d;
    for (const bool high : {false, true}) {
      const int64_t at = high ? hi + 1 : lo - 1;
      if (at >= 0 && at < side_) {
        for (int64_t t = c.min(e); t <= c.max(e); ++t) {
          const auto [b, end] = d == 0 ? cell(at, t) : cell(t, at);
          for (const uint32_t* p = b; p != end; ++p) {
            const CodeInfo& o = info_[*p];
            if (o.s_lo <= ci.s_hi && ci.s_lo <= o.s_hi) face.push_back(*p);
          }
        }
      }
      flush(static_cast<mvn::Face>(mvn::face_index(d, high)));
    }
  }
  if (ci.count < sectors_) {
    for (const bool high : {false, true}) {
      const int s = idx_.wrap_sector(high ? ci.s_hi + 1 : ci.s_lo - 1);
      for (int64_t j = c.min(1); j <= c.max(1); ++j) {
        for (int64_t i = c.min(0); i <= c.max(0); ++i) {
          const auto [b, end] = cell(i, j);
          for (const uint32_t* p = b; p != end; ++p) {
            const CodeInfo& o = info_[*p];
            if (o.s_lo <= s && s <= o.s_hi) face.push_back(*p);
          }
        }
      }
      flush(high ? mvn::Face::ThetaHigh : mvn::Face::ThetaLow);
    }
  }
  return out;
}

const std::vector<Adjacent>& CacheData::adjacent(uint32_t code) const {
  std::call_once(infos_once_, [this] { build_infos(); });
  if (adjacent_ready_[code].load(std::memory_order_acquire) != 0) return adjacent_[code];
  const std::lock_guard<std::mutex> lock(adjacent_mutex_);
  if (adjacent_ready_[code].load(std::memory_order_relaxed) != 0) return adjacent_[code];
  std::vector<Adjacent> out;
  for (const Adjacent& n : neighbours_of(code)) {
    if (n.code == code) continue;
    const bool theta = mvn::face_dim(n.face) == 2;
    const bool dup = std::any_of(out.begin(), out.end(), [&](const Adjacent& a) {
      return a.code == n.code && (a.face == n.face || (theta && mvn::face_dim(a.face) == 2));
    });
    if (!dup) out.push_back(n);
  }
#ifdef MVNPLAN_CHECK_ADJACENCY
  {  // (a debugging aid: the lists equal MvnTree::neighbours', order included)
    std::vector<Adjacent> ref;
    for (const auto& n : model().tree.neighbours(model().codes[code])) {
      if (n.value == code) continue;
      const bool theta = mvn::face_dim(n.face) == 2;
      const bool dup = std::any_of(ref.begin(), ref.end(), [&](const Adjacent& a) {
        return a.code == n.value && (a.face == n.face || (theta && mvn::face_dim(a.face) == 2));
      });
      if (!dup) ref.push_back({n.value, n.face});
    }
    bool same = ref.size() == out.size();
    for (size_t k = 0; same && k < ref.size(); ++k)
      same = ref[k].code == out[k].code && ref[k].face == out[k].face;
    if (!same) std::abort();
  }
#endif
  adjacent_[code] = std::move(out);
  adjacent_ready_[code].store(1, std::memory_order_release);
  return adjacent_[code];
}

bool CacheData::free_range(int64_t i, int64_t j, int64_t s_lo, int64_t s_hi) const {
  if (i < 0 || j < 0 || i >= side_ || j >= side_) return false;
  if (s_hi - s_lo + 1 >= sectors_) return full_cell(i, j);
  const uint64_t* m = bits_.data() + cell_word(i, j);
  // Sectors lo..hi (0 <= lo <= hi < N) all set: word by word under a mask.
  const auto all_set = [m](int64_t lo, int64_t hi) {
    for (int64_t w = lo >> 6; w <= hi >> 6; ++w) {
      const int64_t from = w == lo >> 6 ? lo & 63 : 0, to = w == hi >> 6 ? hi & 63 : 63;
      const uint64_t mask = to - from == 63 ? ~uint64_t{0} : ((uint64_t{1} << (to - from + 1)) - 1) << from;
      if ((m[w] & mask) != mask) return false;
    }
    return true;
  };
  const int64_t a = idx_.wrap_sector(s_lo), b = a + (s_hi - s_lo);
  if (b < sectors_) return all_set(a, b);
  return all_set(a, sectors_ - 1) && all_set(0, b - sectors_);
}

void CacheData::blocked_in_row(int64_t j, int64_t i0, int64_t i1, int64_t s_lo, int64_t s_hi,
                               std::vector<std::pair<int, int>>& blocked) const {
  const auto block = [&](int64_t i) { blocked.emplace_back(static_cast<int>(i), static_cast<int>(j)); };
  const bool all = s_hi - s_lo + 1 >= sectors_;
  // The sectors asked as a mask over a cell's words (wrapped modulo N).
  std::vector<uint64_t> mask(all ? 0 : words_, 0);
  if (!all) {
    for (int64_t s = s_lo; s <= s_hi; ++s) {
      const int w = idx_.wrap_sector(s);
      mask[static_cast<size_t>(w >> 6)] |= uint64_t{1} << (w & 63);
    }
  }
  for (int64_t i = i0; i <= i1; ++i) {
    if (i < 0 || j < 0 || i >= side_ || j >= side_) {
      block(i);
      continue;
    }
    if (all) {
      if (!full_cell(i, j)) block(i);
      continue;
    }
    const uint64_t* m = bits_.data() + cell_word(i, j);
    for (size_t w = 0; w < words_; ++w) {
      if ((m[w] & mask[w]) != mask[w]) {
        block(i);
        break;
      }
    }
  }
}

void CacheData::build_components() const {
  const size_t cells = static_cast<size_t>(side_) * static_cast<size_t>(side_);
  run_begin_.assign(cells + 1, 0);
  runs_.clear();
  for (size_t c = 0; c < cells; ++c) {
    run_begin_[c] = static_cast<uint32_t>(runs_.size());
    if (words_ == 1) {
      // Runs of set bits, by counting zeros.
      uint64_t x = bits_[c];
      int base = 0;
      while (x != 0) {
        const int lo = base + std::countr_zero(x);
        x >>= (lo - base);
        const int len = std::countr_one(x);
        runs_.push_back({static_cast<uint16_t>(lo), static_cast<uint16_t>(lo + len - 1), 0});
        if (lo + len >= 64) break;
        x >>= len;
        base = lo + len;
      }
      continue;
    }
    int s = 0;
    while (s < sectors_) {
      const bool f = ((bits_[c * words_ + static_cast<size_t>(s >> 6)] >> (s & 63)) & 1U) != 0;
      if (!f) {
        ++s;
        continue;
      }
      const int lo = s;
      while (s < sectors_ && ((bits_[c * words_ + static_cast<size_t>(s >> 6)] >> (s & 63)) & 1U) != 0) ++s;
      runs_.push_back({static_cast<uint16_t>(lo), static_cast<uint16_t>(s - 1), 0});
    }
  }
  run_begin_[cells] = static_cast<uint32_t>(runs_.size());
  std::vector<uint32_t> parent(runs_.size());
  std::iota(parent.begin(), parent.end(), 0U);
  auto join_cells = [&](size_t a, size_t b) {
    uint32_t p = run_begin_[a], q = run_begin_[b];
    const uint32_t pe = run_begin_[a + 1], qe = run_begin_[b + 1];
    while (p < pe && q < qe) {
      if (runs_[p].lo <= runs_[q].hi && runs_[q].lo <= runs_[p].hi) unite(parent, p, q);
      if (runs_[p].hi < runs_[q].hi) {
        ++p;
      } else {
        ++q;
      }
    }
  };
  for (int j = 0; j < side_; ++j) {
    for (int i = 0; i < side_; ++i) {
      const size_t c = static_cast<size_t>(j) * static_cast<size_t>(side_) + static_cast<size_t>(i);
      const uint32_t b = run_begin_[c], e = run_begin_[c + 1];
      // The theta axis wraps: sector N - 1 touches sector 0.
      if (e - b >= 2 && runs_[b].lo == 0 && runs_[e - 1].hi == sectors_ - 1) unite(parent, b, e - 1);
      if (i + 1 < side_) join_cells(c, c + 1);
      if (j + 1 < side_) join_cells(c, c + static_cast<size_t>(side_));
    }
  }
  for (uint32_t r = 0; r < runs_.size(); ++r) runs_[r].component = find(parent, r);
}

uint32_t CacheData::component(int64_t i, int64_t j, int s) const {
  if (i < 0 || j < 0 || i >= side_ || j >= side_) return kNoComponent;
  std::call_once(components_once_, [this] { build_components(); });
  const size_t c = static_cast<size_t>(j) * static_cast<size_t>(side_) + static_cast<size_t>(i);
  for (uint32_t r = run_begin_[c]; r < run_begin_[c + 1]; ++r) {
    if (runs_[r].lo <= s && s <= runs_[r].hi) return runs_[r].component;
  }
  return kNoComponent;
}

std::vector<CacheData::ComponentSummary> CacheData::component_summaries() const {
  std::call_once(components_once_, [this] { build_components(); });
  std::vector<ComponentSummary> by_root(runs_.size());
  std::vector<int> best_run(runs_.size(), -1);
  std::vector<size_t> last_cell(runs_.size(), SIZE_MAX);
  const size_t cells = static_cast<size_t>(side_) * static_cast<size_t>(side_);
  for (size_t c = 0; c < cells; ++c) {
    for (uint32_t r = run_begin_[c]; r < run_begin_[c + 1]; ++r) {
      const Run& run = runs_[r];
      ComponentSummary& sum = by_root[run.component];
      const int len = run.hi - run.lo + 1;
      sum.voxels += static_cast<size_t>(len);
      if (last_cell[run.component] != c) ++sum.cells, last_cell[run.component] = c;
      if (len > best_run[run.component]) {
        best_run[run.component] = len;
        sum.i = static_cast<int64_t>(c % static_cast<size_t>(side_));
        sum.j = static_cast<int64_t>(c / static_cast<size_t>(side_));
        sum.sector = (run.lo + run.hi) / 2;
      }
    }
  }
  std::vector<ComponentSummary> out;
  for (uint32_t r = 0; r < runs_.size(); ++r) {
    if (by_root[r].voxels == 0) continue;
    by_root[r].id = r;
    out.push_back(by_root[r]);
  }
  std::sort(out.begin(), out.end(), [](const ComponentSummary& a, const ComponentSummary& b) {
    return a.voxels != b.voxels ? a.voxels > b.voxels : a.id < b.id;
  });
  return out;
}

void CacheData::build_blocks() const {
  const int b = field_block(), n = field_side();
  block_free_.assign(static_cast<size_t>(n) * static_cast<size_t>(n), 0);
  for (int j = 0; j < side_; ++j) {
    for (int i = 0; i < side_; ++i) {
      const size_t c = (static_cast<size_t>(j) * static_cast<size_t>(side_) + static_cast<size_t>(i)) * words_;
      bool any = false;
      for (size_t q = 0; q < words_ && !any; ++q) any = bits_[c + q] != 0;
      if (any) block_free_[static_cast<size_t>(j / b) * static_cast<size_t>(n) + static_cast<size_t>(i / b)] = 1;
    }
  }
}

void CacheData::flood_begin(V2 goal, V2 from, std::vector<uint32_t>& out, Flood& f, bool fine) const {
  const int bs = field_block(fine);
  if (bs > 1) std::call_once(blocks_once_, [this] { build_blocks(); });
  const size_t n = static_cast<size_t>(field_side(fine));
  // The blocks' values are set to kFar a page of them at a time, when the search first reaches
  // that page (Flood::page_ready): a query writes only the part of the field it explores.
  out.resize(n * n);
  f = Flood{};
  f.fine = fine;
  f.page_ready.assign((n * n + Flood::kPage - 1) / Flood::kPage, 0);
  f.size = n * n;
  const uint8_t* const free_of = bs > 1 ? block_free_.data() : any_.data();
  auto blocks_of = [&](V2 p, std::vector<size_t>& cells) {
    cells.clear();
    for (int64_t i = first_cell(p.x); i <= last_cell(p.x); ++i) {
      for (int64_t j = first_cell(p.y); j <= last_cell(p.y); ++j) {
        if (i < 0 || j < 0 || i >= side_ || j >= side_) continue;
        const size_t c = static_cast<size_t>(j / bs) * n + static_cast<size_t>(i / bs);
        if (free_of[c] != 0 && std::find(cells.begin(), cells.end(), c) == cells.end()) cells.push_back(c);
      }
    }
  };
  std::vector<size_t> seeds;
  blocks_of(goal, seeds);
  blocks_of(from, f.targets);
  for (auto& b : f.bucket) b.reserve(4 * n);
  for (size_t g : seeds) {
    f.ready(out, g);
    out[g] = 0;
    f.bucket[0].push_back(static_cast<uint32_t>(g));
    ++f.pending;
  }
  f.done = f.pending == 0;
}

void CacheData::flood_run(std::vector<uint32_t>& out, Flood& f, uint32_t through) const {
  // Dial's algorithm: edge costs 2 and 3, so four rotating buckets; a call processes whole
  // levels, `through` the last.
  const bool fine = f.fine;
  const int bs = field_block(fine);
  const int64_t side = field_side(fine);
  const size_t n = static_cast<size_t>(side);
  const uint8_t* const free_of = bs > 1 ? block_free_.data() : any_.data();
  // Neighbour offsets and step costs (2 along an axis, 3 diagonally), for blocks away from the
  // border; blocks on it take the checked loop.
  const auto sn = static_cast<int64_t>(n);
  const std::array<int64_t, 8> off{-sn - 1, -sn, -sn + 1, -1, 1, sn - 1, sn, sn + 1};
  const std::array<uint32_t, 8> step{3, 2, 3, 2, 2, 3, 2, 3};
  const bool pow2 = std::has_single_bit(n);
  const int shift = std::countr_zero(n);
  for (; f.pending > 0 && f.level <= f.limit && f.level <= through; ++f.level) {
    const uint32_t d = f.level;
    auto& b = f.bucket[d % 4];
    for (size_t k = 0; k < b.size(); ++k) {
      const uint32_t c = b[k];
      --f.pending;
      if (out[c] != d) continue;
      if (f.limit == kFar && std::find(f.targets.begin(), f.targets.end(), c) != f.targets.end())
        f.limit = 2 * d + 64;
      // (n is a power of two, the grid's side over a power-of-two block, in every model)
      const auto i = static_cast<int64_t>(pow2 ? c & (n - 1) : c % n),
                 j = static_cast<int64_t>(pow2 ? c >> shift : c / n);
      if (i > 0 && j > 0 && i + 1 < side && j + 1 < side) {
        for (size_t q = 0; q < 8; ++q) {
          const auto e = static_cast<size_t>(static_cast<int64_t>(c) + off[q]);
          const uint32_t nd = d + step[q];
          if (free_of[e] == 0) continue;
          f.ready(out, e);
          if (nd >= out[e]) continue;
          out[e] = nd;
          f.bucket[nd % 4].push_back(static_cast<uint32_t>(e));
          ++f.pending;
        }
        continue;
      }
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          if (di == 0 && dj == 0) continue;
          const int64_t a = i + di, bj = j + dj;
          if (a < 0 || bj < 0 || a >= side || bj >= side) continue;
          const size_t e = static_cast<size_t>(bj) * n + static_cast<size_t>(a);
          const uint32_t nd = d + (di != 0 && dj != 0 ? 3U : 2U);
          if (free_of[e] == 0) continue;
          f.ready(out, e);
          if (nd >= out[e]) continue;
          out[e] = nd;
          f.bucket[nd % 4].push_back(static_cast<uint32_t>(e));
          ++f.pending;
        }
      }
    }
    b.clear();
  }
  if (!(f.pending > 0 && f.level <= f.limit)) f.done = true;
}

uint32_t CacheData::distance_field(V2 goal, V2 from, std::vector<uint32_t>& out, bool fine) const {
  Flood f;
  flood_begin(goal, from, out, f, fine);
  flood_run(out, f, kFar);
  for (size_t k = 0; k < f.size; k += Flood::kPage) f.ready(out, k);
  return f.limit == kFar ? 0 : f.limit;
}

void CacheData::turn_points_near(V2 p, double radius, std::vector<uint32_t>& out) const {
  out.clear();
  const auto b = static_cast<double>(bucket_cells_);
  const int bx0 = std::clamp(static_cast<int>(std::floor((p.x - radius) / b)), 0, buckets_ - 1);
  const int bx1 = std::clamp(static_cast<int>(std::floor((p.x + radius) / b)), 0, buckets_ - 1);
  const int by0 = std::clamp(static_cast<int>(std::floor((p.y - radius) / b)), 0, buckets_ - 1);
  const int by1 = std::clamp(static_cast<int>(std::floor((p.y + radius) / b)), 0, buckets_ - 1);
  const double r2 = radius * radius;
  for (int by = by0; by <= by1; ++by) {
    for (int bx = bx0; bx <= bx1; ++bx) {
      const size_t k = static_cast<size_t>(by) * static_cast<size_t>(buckets_) + static_cast<size_t>(bx);
      for (uint32_t q = bucket_begin_[k]; q < bucket_begin_[k + 1]; ++q) {
        const uint32_t t = bucket_items_[q];
        const V2 d = turn_points_[t].p - p;
        if (dot(d, d) <= r2) out.push_back(t);
      }
    }
  }
}

bool CacheData::strict_pose(V2 p, double theta) const {
  const double sg = idx_.sigma(wrap_angle(theta));
  const int64_t k0 = first_cell(sg - kSectorTol), k1 = last_cell(sg + kSectorTol);
  for (int64_t i = first_cell(p.x - kCellTol); i <= last_cell(p.x + kCellTol); ++i) {
    for (int64_t j = first_cell(p.y - kCellTol); j <= last_cell(p.y + kCellTol); ++j) {
      if (!free_range(i, j, k0, k1)) return false;
    }
  }
  return true;
}

bool CacheData::strict_rotation(V2 p, double from, double delta) const {
  if (!(std::abs(delta) <= 2 * std::numbers::pi)) return false;
  const double a = idx_.sigma(wrap_angle(from));
  const double b = a + delta / idx_.sector_width();
  const int64_t k0 = first_cell(std::min(a, b) - kSectorTol), k1 = last_cell(std::max(a, b) + kSectorTol);
  for (int64_t i = first_cell(p.x); i <= last_cell(p.x); ++i) {
    for (int64_t j = first_cell(p.y); j <= last_cell(p.y); ++j) {
      if (free_range(i, j, k0, k1)) return true;
    }
  }
  return false;
}

bool CacheData::strict_drive(V2 a, V2 b, double theta) const {
  int s = 0;
  if (sectors_ > 1) {
    const double sg = idx_.sigma(wrap_angle(theta));
    const double k = std::floor(sg);
    const double f = sg - k;
    if (f < kSectorTol || f > 1.0 - kSectorTol) return false;
    s = idx_.wrap_sector(static_cast<int64_t>(k));
  }
  const double du = b.x - a.x, dv = b.y - a.y;
  const int64_t i0 = first_cell(std::min(a.x, b.x) - kCellTol), i1 = last_cell(std::max(a.x, b.x) + kCellTol);
  for (int64_t i = i0; i <= i1; ++i) {
    if (i < 0 || i >= side_) return false;
    double t0 = 0.0, t1 = 1.0;
    if (du != 0.0) {
      double ta = (static_cast<double>(i) - kCellTol - a.x) / du;
      double tb = (static_cast<double>(i + 1) + kCellTol - a.x) / du;
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 > t1) continue;
    }
    const double va = a.y + t0 * dv, vb = a.y + t1 * dv;
    const int64_t j0 = first_cell(std::min(va, vb) - kCellTol), j1 = last_cell(std::max(va, vb) + kCellTol);
    for (int64_t j = j0; j <= j1; ++j) {
      if (!free(i, j, s)) return false;
    }
  }
  return true;
}

namespace {
// The field's buffer of the last search on this thread: a query's field is as large as the
// grid, and a fresh allocation of that size is fresh pages (a page fault per 4 KiB) each time.
thread_local std::vector<uint32_t> spare_field;
}  // namespace

DistanceField::~DistanceField() {
  if (d.capacity() > spare_field.capacity()) spare_field = std::move(d);
}

void DistanceField::ensure() {
  if (ready) return;
  const auto t0 = std::chrono::steady_clock::now();
  if (d.capacity() == 0) d = std::move(spare_field);
  cache->flood_begin(goal, from, d, flood, fine);
  ready = true;
  ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void DistanceField::settle(size_t k) const {
  // A value v is final once every level below v - 1 is processed (a later level L >= v - 1
  // offers at least L + 2 > v); a block not reached yet may be reached by any later level.
  const auto t0 = std::chrono::steady_clock::now();
  while (!flood.done && (flood.value(d, k) == CacheData::kFar || d[k] > flood.level + 1)) {
    const uint32_t through = flood.value(d, k) == CacheData::kFar ? flood.level : d[k] - 2;
    cache->flood_run(d, flood, through);
  }
  if (flood.done) far = 0.5 * (flood.limit == CacheData::kFar ? 0 : flood.limit);
  ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// The descent steps to the lowest of the 8 neighbours while that is lower: the field is the
// length of a shortest 8-connected chain, so some neighbour of every reached block but the
// goal's is lower, and the descent ends in the goal's block.
size_t DistanceField::make_guide(V2 p, int radius) {
  ensure();
  const int b = cache->field_block(fine);
  const int64_t n = cache->field_side(fine);
  // Only p's block is settled: once a block's value v is final, every value below v is final
  // too (levels below v - 1 are processed), so a neighbour read below v needs no settling, and
  // settling a blocked neighbour (never reached) would run the flood to its end.
  auto value = [&](int64_t i, int64_t j) { return flood.value(d, static_cast<size_t>(j * n + i)); };
  int64_t i = std::clamp(static_cast<int64_t>(std::floor(p.x)) / b, int64_t{0}, n - 1);
  int64_t j = std::clamp(static_cast<int64_t>(std::floor(p.y)) / b, int64_t{0}, n - 1);
  const auto k0 = static_cast<size_t>(j * n + i);
  if (!flood.done && (flood.value(d, k0) == CacheData::kFar || d[k0] > flood.level + 1)) settle(k0);
  uint32_t v = value(i, j);
  if (v == CacheData::kFar) return 0;
  tube.assign(static_cast<size_t>(n * n), 0);
  size_t steps = 0;
  auto stamp = [&] {
    for (int64_t y = std::max<int64_t>(0, j - radius); y <= std::min(n - 1, j + radius); ++y) {
      std::fill_n(tube.begin() + static_cast<ptrdiff_t>(y * n + std::max<int64_t>(0, i - radius)),
                  std::min(n - 1, i + radius) - std::max<int64_t>(0, i - radius) + 1, uint8_t{1});
    }
  };
  stamp();
  while (v > 0) {
    int64_t bi = i, bj = j;
    uint32_t bv = v;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int64_t x = i + di, y = j + dj;
        if ((di == 0 && dj == 0) || x < 0 || y < 0 || x >= n || y >= n) continue;
        const uint32_t w = value(x, y);
        if (w < bv) bv = w, bi = x, bj = y;
      }
    }
    if (bv >= v) break;
    i = bi, j = bj, v = bv;
    if (++steps % static_cast<size_t>(std::max(1, radius / 2)) == 0 || v == 0) stamp();
  }
  return steps;
}

size_t CacheData::bytes() const {
  return bits_.size() * sizeof(uint64_t) + full_.size() + any_.size() +
         turn_points_.size() * sizeof(TurnPoint) +
         (bucket_begin_.size() + bucket_items_.size() + cell_begin_.size() + cell_codes_.size()) *
             sizeof(uint32_t);
}

}  // namespace mvnplan::planners::detail
