#include "mvnplan/cspace/cspace.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <atomic>
#include <stdexcept>
#include <thread>

#include "mvnplan/mvn/create.hpp"

namespace mvnplan::cspace {
namespace {

using mvn::Bitmap;
using mvn::Code;
using mvn::Face;
using mvn::Space;

class Stopwatch {
 public:
  explicit Stopwatch(BuildStats& stats) : stats_(stats), last_(std::chrono::steady_clock::now()) {}
  void lap(const char* stage) {
    const auto now = std::chrono::steady_clock::now();
    stats_.stages.push_back({stage, std::chrono::duration<double, std::milli>(now - last_).count()});
    last_ = now;
  }

 private:
  BuildStats& stats_;
  std::chrono::steady_clock::time_point last_;
};

int log2_exact(size_t n) { return std::countr_zero(n); }

void validate(const BlockedGrid& grid, const std::vector<SectorMask>& masks) {
  if (grid.log2_side < 0 || grid.log2_side > mvn::kMaxWidth) {
    throw std::invalid_argument("cspace: grid side 2^" + std::to_string(grid.log2_side) + " is outside [1, 2^16]");
  }
  if (grid.blocked.size() != static_cast<size_t>(grid.side()) * static_cast<size_t>(grid.side())) {
    throw std::invalid_argument("cspace: the blocked grid holds " + std::to_string(grid.blocked.size()) +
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
      if (!grid.blocked[static_cast<size_t>(j) * side_ + i]) clear(i + pad_);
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

bool SectorMask::contains(int a, int b) const {
  if (b < b_min || b > b_max()) return false;
  const auto& [lo, hi] = rows[static_cast<size_t>(b - b_min)];
  return a >= lo && a <= hi;
}

int SectorMask::reach() const {
  int r = std::max(std::abs(b_min), std::abs(b_max()));
  for (const auto& [lo, hi] : rows) r = std::max({r, std::abs(lo), std::abs(hi)});
  return r;
}

Bitmap free_voxels_by_dilation(const BlockedGrid& grid, const std::vector<SectorMask>& masks) {
  validate(grid, masks);
  const int n = grid.log2_side, side = grid.side();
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

Model build(const BlockedGrid& grid, const std::vector<SectorMask>& masks, const BuildOptions& options) {
  validate(grid, masks);
  const int n = grid.log2_side, side = grid.side();
  const int k = log2_exact(masks.size());
  Model model;
  model.space = Space({n, n, k}, {false, false, true});
  Stopwatch watch(model.stats);
  std::vector<Code> config;

  if (options.construction == Construction::Dilation) {
    const Bitmap free = free_voxels_by_dilation(grid, masks);
    watch.lap("dilation");
    config = mvn::code_bitmap(free);
    watch.lap("coding");
  } else {
    for (size_t s = 0; s < masks.size(); ++s) {
      if (!orthogonally_star_shaped(masks[s])) {
        throw std::invalid_argument("cspace: the mask of sector " + std::to_string(s) +
                                    " is not orthogonally star-shaped from (0, 0); the contour construction "
                                    "would miss collisions (use the dilation construction)");
      }
    }
    // Step 1: C_SPACE, the 2D free space with the whole theta interval validated.
    const Space plane({n, n});
    Bitmap free2(plane);
    for (int j = 0; j < side; ++j) {
      for (int i = 0; i < side; ++i) {
        if (!grid.at(i, j)) free2.set({static_cast<uint32_t>(i), static_cast<uint32_t>(j), 0});
      }
    }
    std::vector<Code> c_space;
    for (const Code& c : mvn::code_bitmap(free2)) {
      const std::array<uint16_t, 3> code{c.code(0), c.code(1), 0}, valid{c.validation(0), c.validation(1), 0};
      const std::array<uint8_t, 3> width{static_cast<uint8_t>(n), static_cast<uint8_t>(n), static_cast<uint8_t>(k)};
      c_space.emplace_back(code, valid, width);
    }
    watch.lap("c_space");
    // Step 2: C_CONTOUR, split by the side on which the neighbour is not free.
    model.contour = mvn::detect_edges(c_space, model.space);
    for (Face f : {Face::West, Face::East, Face::South, Face::North}) model.stats.contour_codes += model.contour[f].size();
    watch.lap("contour");
    // Step 3: the robot model and its parts.
    const RobotModel robot = robot_model(masks);
    model.stats.robot_codes = robot.codes.size();
    watch.lap("robot_model");
    // Step 4: TRACK, the reflected robot part placed along each contour: R_SOUTH with
    // C_NORTH, R_NORTH with C_SOUTH, R_WEST with C_EAST, R_EAST with C_WEST. A contour cell c
    // of C_NORTH has its blocked neighbour at c + (0, 1); the track is (c + (0, 1)) + r for
    // r in R_SOUTH, the interval widened by the contour code's extent (the paper's
    // Create Code(Xmin + Trans X, Xmax + Trans X + card(C I), ...)).
    struct Pairing {
      Face contour;
      const std::vector<Code>* part;
      int dx, dy;
    };
    const Pairing pairings[] = {{Face::North, &robot.south, 0, 1},
                                {Face::South, &robot.north, 0, -1},
                                {Face::East, &robot.west, 1, 0},
                                {Face::West, &robot.east, -1, 0}};
    std::vector<Code> track;
    Bitmap track_bits;
    if (!options.complement_on_codes) track_bits = Bitmap(model.space);
    const int64_t size = side;
    for (const Pairing& p : pairings) {
      for (const Code& c : model.contour[p.contour]) {
        for (const Code& r : *p.part) {
          std::array<int64_t, 3> lo{int64_t{c.min(0)} + p.dx + r.min(0) - robot.centre,
                                    int64_t{c.min(1)} + p.dy + r.min(1) - robot.centre, r.min(2)};
          std::array<int64_t, 3> hi{int64_t{c.max(0)} + p.dx + r.max(0) - robot.centre,
                                    int64_t{c.max(1)} + p.dy + r.max(1) - robot.centre, r.max(2)};
          if (options.complement_on_codes) {
            mvn::append_codes_clipped(model.space, lo, hi, track);
            continue;
          }
          for (int d = 0; d < 2; ++d) {
            lo[d] = std::max<int64_t>(lo[d], 0);
            hi[d] = std::min<int64_t>(hi[d], size - 1);
          }
          if (lo[0] > hi[0] || lo[1] > hi[1]) continue;
          track_bits.fill(mvn::Box{{static_cast<uint32_t>(lo[0]), static_cast<uint32_t>(lo[1]), static_cast<uint32_t>(lo[2])},
                                   {static_cast<uint32_t>(hi[0]), static_cast<uint32_t>(hi[1]), static_cast<uint32_t>(hi[2])}});
          ++model.stats.track_codes;
        }
      }
    }
    if (options.complement_on_codes) model.stats.track_codes = track.size();
    watch.lap("track");
    // Step 5: CONFIG = COMPLEMENT(TRACK, C_SPACE).
    if (options.complement_on_codes) {
      config = mvn::difference(c_space, track, model.space);
    } else {
      Bitmap config_bits = mvn::rasterize(c_space, model.space);
      auto out = config_bits.words();
      const auto t = track_bits.words();
      for (size_t w = 0; w < out.size(); ++w) out[w] &= ~t[w];
      config = mvn::code_bitmap(config_bits);
    }
    watch.lap("complement");
  }
  model.stats.codes_before_fusion = config.size();
  // Step 6: fusion. Codes that come out of bitmap coding are already maximal (no two are
  // buddies, none contains another), so fusion only has work after the complement on codes.
  if (options.fuse && options.construction == Construction::Paper && options.complement_on_codes) {
    config = mvn::fuse(config, model.space).codes;
    watch.lap("fusion");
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
