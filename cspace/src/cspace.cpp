#include "mvnplan/cspace/cspace.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <ctime>
#include <atomic>
#include <stdexcept>
#include <thread>

#include "mvnplan/mvn/rows.hpp"

namespace mvnplan::cspace {
namespace {

using mvn::Bitmap;
using mvn::Code;
using mvn::Face;
using mvn::Space;

int log2_exact(size_t n) { return std::countr_zero(n); }

double process_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

void validate(const BlockedGrid& grid, const std::vector<SectorMask>& masks) {
  if (grid.spec.log2_side < 0 || grid.spec.log2_side > mvn::kMaxWidth) {
    throw std::invalid_argument("cspace: grid side 2^" + std::to_string(grid.spec.log2_side) + " is outside [1, 2^16]");
  }
  if (grid.cells.size() != static_cast<size_t>(grid.side()) * static_cast<size_t>(grid.side())) {
    throw std::invalid_argument("cspace: the blocked grid holds " + std::to_string(grid.cells.size()) +
                                " cells, expected " + std::to_string(grid.side()) + "^2");
  }
  if (masks.empty() || !std::has_single_bit(masks.size()) || masks.size() > (size_t{1} << mvn::kMaxWidth)) {
    throw std::invalid_argument("cspace: " + std::to_string(masks.size()) +
                                " sector masks; the sector count must be a power of two up to 65536");
  }
  for (size_t s = 0; s < masks.size(); ++s) {
    if (!masks[s].contains(0, 0)) {
      throw std::invalid_argument("cspace: the mask of sector " + std::to_string(s) +
                                  " does not contain offset (0, 0), the reference point's own cell");
    }
    for (const auto& [lo, hi] : masks[s].rows) {
      if (lo > hi) throw std::invalid_argument("cspace: sector " + std::to_string(s) + " has an empty mask row");
    }
  }
}

// Every cell of the mask is reached from (0, 0) by a monotone 4-connected path inside the
// mask: what makes the contour construction exact (docs/cspace.md).
bool orthogonally_star_shaped(const SectorMask& m) {
  for (int sx : {-1, 1}) {
    for (int sy : {-1, 1}) {
      // reach[b][a] for the quadrant (sx * a, sy * b), a, b >= 0.
      const int span = m.reach() + 1;
      std::vector<uint8_t> reach(static_cast<size_t>(span * span), 0);
      for (int b = 0; b < span; ++b) {
        for (int a = 0; a < span; ++a) {
          if (!m.contains(sx * a, sy * b)) continue;
          const bool from = (a == 0 && b == 0) || (a > 0 && reach[static_cast<size_t>(b * span + a - 1)]) ||
                            (b > 0 && reach[static_cast<size_t>((b - 1) * span + a)]);
          if (!from) return false;
          reach[static_cast<size_t>(b * span + a)] = 1;
        }
      }
    }
  }
  return true;
}

// A row of bits with padding on both sides; bit x of the padded row is cell x - pad.
class PaddedRow {
 public:
  PaddedRow(int side, int pad) : side_(side), pad_(pad), words_((static_cast<size_t>(side + 2 * pad) + 63) / 64) {}
  void assign_blocked_row(const BlockedGrid& grid, int j) {
    std::fill(words_.begin(), words_.end(), ~uint64_t{0});
    if (j < 0 || j >= side_) return;  // a row outside the grid: all blocked
    for (int i = 0; i < side_; ++i) {
      if (!grid.cells[static_cast<size_t>(j) * side_ + i]) clear(i + pad_);
    }
  }
  void clear(int x) { words_[x >> 6] &= ~(uint64_t{1} << (x & 63)); }
  [[nodiscard]] bool test(int x) const { return (words_[x >> 6] >> (x & 63)) & 1U; }
  void set(int x) { words_[x >> 6] |= uint64_t{1} << (x & 63); }
  [[nodiscard]] uint64_t word(int w) const { return words_[static_cast<size_t>(w)]; }
  // this[x] |= this[x + t] for t >= 1, in place: ascending words read only words not yet
  // written (bits beyond the end read as 1).
  void or_shifted_self(int t) {
    const int ws = t >> 6, bs = t & 63;
    const size_t n = words_.size();
    for (size_t w = 0; w < n; ++w) {
      const size_t a = w + ws, b = a + 1;
      const uint64_t lo = a < n ? words_[a] : ~uint64_t{0};
      const uint64_t hi = b < n ? words_[b] : ~uint64_t{0};
      words_[w] |= bs == 0 ? lo : (lo >> bs) | (hi << (64 - bs));
    }
  }
  // this[x] |= other[x + t] for t >= 0 (bits beyond the end read as 1: outside is blocked).
  void or_shifted(const PaddedRow& other, int t) {
    const int ws = t >> 6, bs = t & 63;
    const size_t n = words_.size();
    for (size_t w = 0; w < n; ++w) {
      const size_t a = w + ws, b = a + 1;
      const uint64_t lo = a < n ? other.words_[a] : ~uint64_t{0};
      const uint64_t hi = b < n ? other.words_[b] : ~uint64_t{0};
      words_[w] |= bs == 0 ? lo : (lo >> bs) | (hi << (64 - bs));
    }
  }
  std::vector<uint64_t>& words() { return words_; }
  void swap(PaddedRow& other) noexcept { words_.swap(other.words_); }

 private:
  int side_, pad_;
  std::vector<uint64_t> words_;
};

}  // namespace

Bitmap free_voxels_by_dilation(const BlockedGrid& grid, const std::vector<SectorMask>& masks) {
  validate(grid, masks);
  const int n = grid.spec.log2_side, side = grid.side();
  const int k = log2_exact(masks.size());
  const Space space({n, n, k}, {false, false, true});
  Bitmap free(space);
  int reach = 0;
  for (const auto& m : masks) reach = std::max(reach, m.reach());
  const int pad = reach + 1;
  // The padded source rows, once (rows outside the grid are all blocked), and their kind:
  // all free inside the grid, all blocked, or mixed.
  enum class Kind : uint8_t { Free, Blocked, Mixed };
  std::vector<PaddedRow> source;
  std::vector<Kind> kind;
  source.reserve(static_cast<size_t>(side + 2 * pad));
  for (int j = -pad; j < side + pad; ++j) {
    source.emplace_back(side, pad);
    source.back().assign_blocked_row(grid, j);
    int blocked = 0;
    for (int i = 0; i < side; ++i) blocked += grid.at(i, j);
    kind.push_back(blocked == 0 ? Kind::Free : blocked == side ? Kind::Blocked : Kind::Mixed);
  }
  const uint64_t plane = static_cast<uint64_t>(side) * static_cast<uint64_t>(side);
  auto out = free.words();
  const auto dilate_sector = [&](size_t s) {
    const SectorMask& mask = masks[s];
    std::vector<PaddedRow> blocked_rows(static_cast<size_t>(side), PaddedRow(side, pad));
    std::vector<uint8_t> full(static_cast<size_t>(side), 0);
    PaddedRow window(side, pad);
    for (int b = mask.b_min; b <= mask.b_max(); ++b) {
      const auto [lo, hi] = mask.rows[static_cast<size_t>(b - mask.b_min)];
      const int length = hi - lo + 1;
      for (int j = 0; j < side; ++j) {
        if (full[static_cast<size_t>(j)]) continue;
        PaddedRow& row = blocked_rows[static_cast<size_t>(j)];
        const size_t src = static_cast<size_t>(j + b + pad);
        if (kind[src] == Kind::Blocked) {
          full[static_cast<size_t>(j)] = 1;
          continue;
        }
        if (kind[src] == Kind::Free) {
          // Only the cells whose window reaches outside the grid are blocked.
          for (int i = 0; i < std::min(side, -lo); ++i) row.set(i);
          for (int i = std::max(0, side - hi); i < side; ++i) row.set(i);
          continue;
        }
        // Row j of the blocked voxels gets source row j + b dilated by the interval [lo, hi]:
        // out[i] = OR_{a = lo..hi} src[i + a], by doubling the window (log(length) shifts).
        window = source[src];
        int have = 1;
        while (2 * have <= length) {
          window.or_shifted_self(have);
          have *= 2;
        }
        if (have < length) window.or_shifted_self(length - have);
        // Cell i reads the window at padded position i + pad + lo.
        row.or_shifted(window, pad + lo);
      }
    }
    for (int j = 0; j < side; ++j) {
      const PaddedRow& row = blocked_rows[static_cast<size_t>(j)];
      const uint64_t start = s * plane + static_cast<uint64_t>(j) * static_cast<uint64_t>(side);
      if (full[static_cast<size_t>(j)]) continue;  // the bitmap starts all blocked (zero)
      if (side >= 64) {
        for (int w = 0; w < side / 64; ++w) out[start / 64 + static_cast<uint64_t>(w)] = ~row.word(w);
        continue;
      }
      for (int i = 0; i < side; ++i) {
        if (!row.test(i)) free.set({static_cast<uint32_t>(i), static_cast<uint32_t>(j), static_cast<uint32_t>(s)});
      }
    }
  };
  // Sectors are independent and write disjoint words (a plane is a multiple of 64 bits once
  // the side is 64 or more): spread them over the cores.
  const unsigned workers = side >= 64 ? std::clamp(std::thread::hardware_concurrency(), 1U, 8U) : 1U;
  std::vector<std::thread> pool;
  std::atomic<size_t> next{0};
  const auto work = [&] {
    for (size_t s = next++; s < masks.size(); s = next++) dilate_sector(s);
  };
  for (unsigned t = 1; t < std::min<size_t>(workers, masks.size()); ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  return free;
}

RobotModel robot_model(const std::vector<SectorMask>& masks) {
  int reach = 0;
  for (const auto& m : masks) reach = std::max(reach, m.reach());
  // Section 6.1: P at the centre cell 2^(m-1) of a 2^m robot grid.
  int m = 1;
  while ((1 << (m - 1)) < reach + 1) ++m;
  RobotModel model;
  model.centre = 1 << (m - 1);
  const int k = log2_exact(masks.size());
  model.space = Space({m, m, k}, {false, false, true});
  Bitmap bits(model.space);
  for (size_t s = 0; s < masks.size(); ++s) {
    const SectorMask& mask = masks[s];
    for (int b = mask.b_min; b <= mask.b_max(); ++b) {
      const auto [lo, hi] = mask.rows[static_cast<size_t>(b - mask.b_min)];
      // The reflected robot R = -D: offset (a, b) goes to robot cell (centre - a, centre - b).
      bits.fill(mvn::Box{{static_cast<uint32_t>(model.centre - hi), static_cast<uint32_t>(model.centre - b),
                          static_cast<uint32_t>(s)},
                         {static_cast<uint32_t>(model.centre - lo), static_cast<uint32_t>(model.centre - b),
                          static_cast<uint32_t>(s)}});
    }
  }
  // Coding the 3D bitmap directly (the alternative of section 6.1), then fusion along theta.
  model.codes = mvn::fuse(mvn::code_bitmap_fewest(bits), model.space).codes;
  // Step 3: the parts. Dyadic codes never straddle the centre unless they span the whole
  // axis, so each part is the code intersected with one half.
  const auto half = [&](int dim, bool upper) {
    const mvn::Point lo{dim == 0 && upper ? static_cast<uint32_t>(model.centre) : 0,
                        dim == 1 && upper ? static_cast<uint32_t>(model.centre) : 0, 0};
    const std::array<int, 3> free_bits{dim == 0 ? m - 1 : m, dim == 1 ? m - 1 : m, k};
    return Code::dyadic(model.space, lo, free_bits);
  };
  const Code west = half(0, false), east = half(0, true), south = half(1, false), north = half(1, true);
  for (const Code& c : model.codes) {
    if (auto p = mvn::intersection(c, west)) model.west.push_back(*p);
    if (auto p = mvn::intersection(c, east)) model.east.push_back(*p);
    if (auto p = mvn::intersection(c, south)) model.south.push_back(*p);
    if (auto p = mvn::intersection(c, north)) model.north.push_back(*p);
  }
  return model;
}

namespace {

// Runs `work(i)` for i in [0, count) on up to `workers` threads.
template <class Work>
void parallel_for(size_t count, unsigned workers, Work&& work) {
  std::atomic<size_t> next{0};
  const auto run = [&] {
    for (size_t i = next++; i < count; i = next++) work(i);
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < std::min<size_t>(workers, count); ++t) pool.emplace_back(run);
  run();
  for (auto& t : pool) t.join();
}

unsigned worker_count(const BuildOptions& options) {
  return options.threads != 0 ? options.threads : std::clamp(std::thread::hardware_concurrency(), 1U, 8U);
}

// A run of a robot part in one row: offsets [lo, hi] from P in x, `at` in y (step 4).
struct Run {
  int32_t at, lo, hi;
};

// Merges runs that share `at` and touch or overlap.
std::vector<Run> merge_runs(std::vector<Run> runs) {
  std::sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) { return a.at != b.at ? a.at < b.at : a.lo < b.lo; });
  std::vector<Run> out;
  for (const Run& r : runs) {
    if (!out.empty() && out.back().at == r.at && out.back().hi + 1 >= r.lo) {
      out.back().hi = std::max(out.back().hi, r.hi);
    } else {
      out.push_back(r);
    }
  }
  return out;
}

// The theta trie node of a code's dyadic theta interval, numbered as a heap: the root is 1,
// node v has children 2v and 2v + 1; the leaves (one sector each) are 2^k .. 2^(k+1) - 1.
uint32_t theta_node(const Code& c, int k) {
  const int level = c.free_bits(2);
  return (uint32_t{1} << (k - level)) + (c.min(2) >> level);
}

// Adds an interval to a normalised row (sorted, neither overlapping nor touching).
void add_interval(std::vector<mvn::XInterval>& row, mvn::XInterval iv) {
  // First interval that overlaps or touches iv, or lies after it.
  auto it = std::lower_bound(row.begin(), row.end(), iv.lo,
                             [](const mvn::XInterval& r, uint32_t lo) { return uint64_t{r.hi} + 1 < lo; });
  if (it == row.end() || uint64_t{iv.hi} + 1 < it->lo) {
    row.insert(it, iv);
    return;
  }
  auto last = it;
  while (last + 1 != row.end() && (last + 1)->lo <= uint64_t{iv.hi} + 1) ++last;
  it->lo = std::min(it->lo, iv.lo);
  it->hi = std::max(last->hi, iv.hi);
  row.erase(it + 1, last + 1);
}

}  // namespace

Model build(const BlockedGrid& grid, const std::vector<SectorMask>& masks, const BuildOptions& options) {
  validate(grid, masks);
  const int n = grid.spec.log2_side, side = grid.side();
  const int k = log2_exact(masks.size());
  Model model;
  model.space = Space({n, n, k}, {false, false, true});
  Stopwatch watch(model.stats.stages);
  auto step_clock = std::chrono::steady_clock::now();
  double step_cpu = process_cpu_ms();
  const auto step = [&](const char* name, const char* method, size_t codes) {
    const auto now = std::chrono::steady_clock::now();
    const double cpu = process_cpu_ms();
    model.stats.steps.push_back(
        {name, method, std::chrono::duration<double, std::milli>(now - step_clock).count(), cpu - step_cpu, codes});
    step_clock = now;
    step_cpu = cpu;
  };
  const unsigned workers = side >= 64 ? worker_count(options) : 1U;
  std::vector<Code> config;

  if (options.construction == Construction::Dilation) {
    const Bitmap free = free_voxels_by_dilation(grid, masks);
    watch.lap("dilation");
    step("dilation", "bitmap", 0);
    config = mvn::code_bitmap(free);
    watch.lap("coding");
    step("coding", "bitmap", config.size());
    model.stats.codes_before_fusion = config.size();
  } else {
    for (size_t s = 0; s < masks.size(); ++s) {
      if (!orthogonally_star_shaped(masks[s])) {
        throw std::invalid_argument("cspace: the mask of sector " + std::to_string(s) +
                                    " is not orthogonally star-shaped from (0, 0); the contour construction "
                                    "would miss collisions (use the dilation construction)");
      }
    }
    // Step 1: C_SPACE, the 2D free space with the whole theta interval validated. The input
    // is a grid, so its codes come from coding that grid once.
    const Space plane({n, n});
    Bitmap free2(plane);
    for (int j = 0; j < side; ++j) {
      for (int i = 0; i < side; ++i) {
        if (!grid.at(i, j)) free2.set({static_cast<uint32_t>(i), static_cast<uint32_t>(j), 0});
      }
    }
    const std::vector<Code> c_space2 = mvn::code_bitmap(free2);
    std::vector<Code> c_space;
    for (const Code& c : c_space2) {
      const std::array<uint16_t, 3> code{c.code(0), c.code(1), 0}, valid{c.validation(0), c.validation(1), 0};
      const std::array<uint8_t, 3> width{static_cast<uint8_t>(n), static_cast<uint8_t>(n), static_cast<uint8_t>(k)};
      c_space.emplace_back(code, valid, width);
    }
    watch.lap("c_space");
    step("c_space", "codes", c_space.size());
    // Step 2: C_CONTOUR, split by the side on which the neighbour is not free.
    model.contour = mvn::detect_edges(c_space, model.space);
    for (Face f : {Face::West, Face::East, Face::South, Face::North}) model.stats.contour_codes += model.contour[f].size();
    watch.lap("contour");
    step("contour", "codes", model.stats.contour_codes);
    // Step 3: the robot model and its parts.
    const RobotModel robot = robot_model(masks);
    model.stats.robot_codes = robot.codes.size();
    watch.lap("robot_model");
    step("robot_model", "codes", robot.codes.size());

    // Step 4: TRACK, the reflected robot part placed along each contour: R_SOUTH with
    // C_NORTH, R_NORTH with C_SOUTH, R_WEST with C_EAST, R_EAST with C_WEST. A contour cell c
    // of C_NORTH has its blocked neighbour at c + (0, 1); the track is (c + (0, 1)) + r for
    // r in R_SOUTH, the interval widened by the contour code's extent (the paper's
    // Create Code(Xmin + Trans X, Xmax + Trans X + card(C I), ...)).
    // Held as row intervals: a code's cells in row y are [Xmin, Xmax], so TRACK row Y at a
    // theta trie node (robot codes are dyadic in theta; TRACK is not translated in theta) is
    // the union over robot rows b of C_row(Y - dy - b) + R_b + dx: each contour interval
    // widened by the robot part's interval in row b. Robot part codes are merged per node and
    // row first, so R_b is a few intervals; each box is added to its row's union, a short
    // sorted list, so the boxes are never stored or sorted.
    struct Pairing {
      Face contour;
      const std::vector<Code>* part;
      int dx, dy;
    };
    const Pairing pairings[] = {{Face::North, &robot.south, 0, 1},
                                {Face::South, &robot.north, 0, -1},
                                {Face::East, &robot.west, 1, 0},
                                {Face::West, &robot.east, -1, 0}};
    const size_t nodes = size_t{2} << k;  // heap numbering, index 0 unused
    std::array<mvn::RowSlice, 4> contour_rows;
    std::array<std::vector<std::vector<Run>>, 4> robot_runs;  // [pairing][node]: at = row offset b
    for (int p = 0; p < 4; ++p) {
      std::vector<uint32_t> row_of;
      std::vector<mvn::XInterval> ivs;
      for (const Code& c : model.contour[pairings[p].contour]) {
        for (uint32_t y = c.min(1); y <= c.max(1); ++y) {
          row_of.push_back(y);
          ivs.push_back({c.min(0), c.max(0)});
        }
      }
      contour_rows[p] = mvn::RowSlice::from_unsorted(static_cast<uint32_t>(side), row_of, ivs);
      model.stats.contour_runs += contour_rows[p].intervals();
      robot_runs[p].assign(nodes, {});
      for (const Code& r : *pairings[p].part) {
        auto& list = robot_runs[p][theta_node(r, k)];
        for (uint32_t v = r.min(1); v <= r.max(1); ++v) {
          list.push_back({static_cast<int32_t>(v) - robot.centre, static_cast<int32_t>(r.min(0)) - robot.centre,
                          static_cast<int32_t>(r.max(0)) - robot.centre});
        }
      }
      for (auto& list : robot_runs[p]) {
        list = merge_runs(std::move(list));
        model.stats.robot_runs += list.size();
      }
    }
    // Per theta node, the union of its TRACK rows.
    std::vector<mvn::RowSlice> track(nodes);
    std::vector<size_t> boxes(nodes, 0);
    parallel_for(nodes - 1, workers, [&](size_t i) {
      const size_t node = i + 1;
      mvn::RowSlice out(static_cast<uint32_t>(side));
      std::vector<mvn::XInterval> acc;
      size_t placed = 0;
      for (int y = 0; y < side; ++y) {
        acc.clear();
        for (int p = 0; p < 4; ++p) {
          const auto& runs = robot_runs[p][node];
          for (size_t g = 0; g < runs.size();) {
            size_t e = g;
            while (e < runs.size() && runs[e].at == runs[g].at) ++e;
            const int src = y - pairings[p].dy - runs[g].at;
            const auto contour = src >= 0 && src < side ? contour_rows[p].row(static_cast<uint32_t>(src))
                                                        : std::span<const mvn::XInterval>{};
            for (; g < e && !contour.empty(); ++g) {
              // The boxes (c + (dx, dy)) + r of this row, clipped, added to the row's union.
              placed += contour.size();
              const int64_t lo_shift = int64_t{pairings[p].dx} + runs[g].lo, hi_shift = int64_t{pairings[p].dx} + runs[g].hi;
              for (const mvn::XInterval& c : contour) {
                const int64_t lo = std::max<int64_t>(c.lo + lo_shift, 0);
                const int64_t hi = std::min<int64_t>(c.hi + hi_shift, side - 1);
                if (lo <= hi) add_interval(acc, {static_cast<uint32_t>(lo), static_cast<uint32_t>(hi)});
              }
            }
            g = e;
          }
        }
        for (const mvn::XInterval& iv : acc) out.push(iv);
        out.end_row();
      }
      track[node] = std::move(out);
      boxes[node] = placed;
    });
    for (size_t v = 1; v < nodes; ++v) {
      model.stats.track_boxes += boxes[v];
      model.stats.track_intervals += track[v].intervals();
    }
    watch.lap("track");
    step("track", "codes", model.stats.track_boxes);

    // Step 5: CONFIG = COMPLEMENT(TRACK, C_SPACE), per sector slab and row: a sector s is
    // blocked by the TRACK of every theta node holding it (its ancestors), and its CONFIG
    // rows are the C_SPACE rows minus those intervals; each slab is then coded (y, then x).
    const mvn::RowSlice c_rows = std::move(mvn::slices_of(c_space2, plane).front());
    for (size_t v = 2; v < nodes; ++v) track[v] = track[v].unite(track[v / 2]);  // parents first
    std::vector<std::vector<Code>> per_sector(masks.size());
    const std::array<uint8_t, 3> widths{static_cast<uint8_t>(n), static_cast<uint8_t>(n), static_cast<uint8_t>(k)};
    parallel_for(masks.size(), workers, [&](size_t s) {
      const mvn::RowSlice free_rows = c_rows.subtract(track[(size_t{1} << k) + s]);
      mvn::for_each_slice_code(free_rows, n, [&](uint32_t x, int xl, uint32_t y, int yl) {
        const auto valid = [&](int level) { return static_cast<uint16_t>(((1U << n) - 1) & ~((1U << level) - 1)); };
        const std::array<uint16_t, 3> c{static_cast<uint16_t>(x), static_cast<uint16_t>(y), static_cast<uint16_t>(s)};
        const std::array<uint16_t, 3> v{valid(xl), valid(yl), static_cast<uint16_t>((1U << k) - 1)};
        per_sector[s].emplace_back(c, v, widths);
      });
    });
    track.clear();
    size_t total = 0;
    for (const auto& codes : per_sector) total += codes.size();
    config.reserve(total);
    for (auto& codes : per_sector) {
      config.insert(config.end(), codes.begin(), codes.end());
      std::vector<Code>().swap(codes);
    }
    model.stats.codes_before_fusion = config.size();
    watch.lap("complement");
    step("complement", "codes", config.size());
    // Step 6: fusion. The complement's codes are one sector thick; fusion recodes them theta
    // first, so a code holds every sector in which its (x, y) box is free (mvn/rows.hpp).
    if (options.fuse) {
      config = mvn::fuse_on_rows(config, model.space, workers);
      watch.lap("fusion");
      step("fusion", "codes", config.size());
    }
  }
  // Inserting in trie order keeps the tree's nodes in depth-first order in memory.
  mvn::sort_in_trie_order(config);
  watch.lap("sort");
  model.codes = std::move(config);
  model.stats.codes_after_fusion = model.codes.size();
  model.tree = mvn::MvnTree(model.space);
  model.tree.insert_all(model.codes);
  for (const auto& c : model.codes) model.stats.free_voxels += c.cardinality();
  model.stats.tree_nodes = model.tree.node_count();
  watch.lap("tree");
  return model;
}

}  // namespace mvnplan::cspace
