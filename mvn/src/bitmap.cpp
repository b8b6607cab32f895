#include "mvnplan/mvn/bitmap.hpp"

#include <algorithm>
#include <bit>
#include <string>

#include "mvnplan/mvn/create.hpp"

namespace mvnplan::mvn {
namespace {

constexpr uint64_t kMaxBitmapCells = uint64_t{1} << 34;

// Sets (or clears) bits [from, to] of a word array.
void set_range(std::span<uint64_t> words, uint64_t from, uint64_t to, bool value) {
  uint64_t w0 = from >> 6, w1 = to >> 6;
  const uint64_t first = ~uint64_t{0} << (from & 63);
  const uint64_t last = ~uint64_t{0} >> (63 - (to & 63));
  auto apply = [&](uint64_t w, uint64_t mask) {
    if (value) {
      words[w] |= mask;
    } else {
      words[w] &= ~mask;
    }
  };
  if (w0 == w1) {
    apply(w0, first & last);
    return;
  }
  apply(w0, first);
  for (uint64_t w = w0 + 1; w < w1; ++w) apply(w, ~uint64_t{0});
  apply(w1, last);
}

uint64_t count_range(std::span<const uint64_t> words, uint64_t from, uint64_t to) {
  uint64_t w0 = from >> 6, w1 = to >> 6;
  const uint64_t first = ~uint64_t{0} << (from & 63);
  const uint64_t last = ~uint64_t{0} >> (63 - (to & 63));
  if (w0 == w1) return static_cast<uint64_t>(std::popcount(words[w0] & first & last));
  uint64_t n = static_cast<uint64_t>(std::popcount(words[w0] & first)) +
               static_cast<uint64_t>(std::popcount(words[w1] & last));
  for (uint64_t w = w0 + 1; w < w1; ++w) n += static_cast<uint64_t>(std::popcount(words[w]));
  return n;
}

// Calls f(row_start_index, x_lo, x_hi) for every x-row of the box.
template <class F>
void for_each_row(const Space& space, const Box& box, F&& f) {
  const int dims = space.dims();
  const uint32_t y_lo = dims > 1 ? box.lo[1] : 0, y_hi = dims > 1 ? box.hi[1] : 0;
  const uint32_t t_lo = dims > 2 ? box.lo[2] : 0, t_hi = dims > 2 ? box.hi[2] : 0;
  const int wx = space.width(0), wy = dims > 1 ? space.width(1) : 0;
  for (uint64_t t = t_lo; t <= t_hi; ++t) {
    for (uint64_t y = y_lo; y <= y_hi; ++y) {
      const uint64_t row = (y << wx) | (t << (wx + wy));
      f(row, box.lo[0], box.hi[0]);
    }
  }
}

// Codes a packed bit set over dimensions 0..d of `space`, dimension d slowest (the bitmap's
// layout), as the multivalue tree decomposes: each cell goes to the largest dyadic interval I
// of dimension d such that I x {rest} lies in the set, then the rest is coded recursively.
class BitmapCoder {
 public:
  BitmapCoder(const Space& space, std::vector<Code>& out) : space_(space), out_(out) {
    for (int d = 0; d < space.dims(); ++d) widths_[d] = static_cast<uint8_t>(space.width(d));
  }

  void code(std::span<const uint64_t> bits, int d) {
    if (d == 0) {
      code_runs(bits);
      return;
    }
    const uint64_t slice_bits = uint64_t{1} << below_bits(d);
    const uint64_t slice_words = (slice_bits + 63) / 64;
    const int width = space_.width(d);
    // Y at level 0: the slices themselves.
    std::vector<uint64_t> level(static_cast<size_t>(slice_words << width), 0);
    for (uint64_t i = 0; i < (uint64_t{1} << width); ++i) extract(bits, i * slice_bits, slice_bits, &level[i * slice_words]);
    std::vector<uint64_t> up, z(slice_words);
    for (int l = 0; l <= width; ++l) {
      const uint64_t count = uint64_t{1} << (width - l);
      // Y(parent) = Y(left child) AND Y(right child).
      if (l < width) {
        up.assign((count / 2) * slice_words, 0);
        for (uint64_t k = 0; k < count / 2; ++k) {
          for (uint64_t w = 0; w < slice_words; ++w) {
            up[k * slice_words + w] = level[2 * k * slice_words + w] & level[(2 * k + 1) * slice_words + w];
          }
        }
      }
      for (uint64_t k = 0; k < count; ++k) {
        bool any = false;
        for (uint64_t w = 0; w < slice_words; ++w) {
          const uint64_t y = level[k * slice_words + w];
          z[w] = l < width ? y & ~up[(k / 2) * slice_words + w] : y;
          any = any || z[w] != 0;
        }
        if (!any) continue;
        fixed_[d] = DyadicInterval{static_cast<uint32_t>(k << l), l};
        code(z, d - 1);
      }
      level.swap(up);
    }
  }

 private:
  int below_bits(int d) const {
    int b = 0;
    for (int e = 0; e < d; ++e) b += space_.width(e);
    return b;
  }

  static void extract(std::span<const uint64_t> bits, uint64_t from, uint64_t n, uint64_t* dst) {
    if ((from & 63) == 0) {
      for (uint64_t w = 0; w < (n + 63) / 64; ++w) dst[w] = bits[(from >> 6) + w];
      if (n < 64) dst[0] &= (uint64_t{1} << n) - 1;
      return;
    }
    // n < 64 here: slices that do not start on a word boundary are shorter than a word.
    dst[0] = (bits[from >> 6] >> (from & 63)) & ((uint64_t{1} << n) - 1);
  }

  // Runs of set bits, found a word at a time.
  void code_runs(std::span<const uint64_t> bits) {
    const uint64_t n = space_.size(0);
    const uint64_t words = (n + 63) / 64;
    uint64_t x = 0;
    while (x < n) {
      // Next set bit at or after x.
      uint64_t w = x >> 6;
      uint64_t word = bits[w] & (~uint64_t{0} << (x & 63));
      while (word == 0 && ++w < words) word = bits[w];
      if (word == 0) break;
      const uint64_t start = (w << 6) + static_cast<uint64_t>(std::countr_zero(word));
      if (start >= n) break;
      // Next clear bit after start.
      w = start >> 6;
      word = ~bits[w] & (~uint64_t{0} << (start & 63));
      while (word == 0 && ++w < words) word = ~bits[w];
      const uint64_t end = std::min<uint64_t>(word == 0 ? n : (w << 6) + static_cast<uint64_t>(std::countr_zero(word)), n) - 1;
      for_each_dyadic_interval(static_cast<uint32_t>(start), static_cast<uint32_t>(end), [&](DyadicInterval iv) {
        fixed_[0] = iv;
        emit();
      });
      x = end + 1;
    }
  }

  void emit() {
    std::array<uint16_t, kMaxDims> c{}, v{};
    for (int d = 0; d < space_.dims(); ++d) {
      c[d] = static_cast<uint16_t>(fixed_[d].lo);
      v[d] = static_cast<uint16_t>(((uint32_t{1} << space_.width(d)) - 1) & ~((uint32_t{1} << fixed_[d].level) - 1));
    }
    const auto n = static_cast<size_t>(space_.dims());
    out_.emplace_back(std::span<const uint16_t>(c.data(), n), std::span<const uint16_t>(v.data(), n),
                      std::span<const uint8_t>(widths_.data(), n));
  }

  const Space& space_;
  std::vector<Code>& out_;
  std::array<DyadicInterval, kMaxDims> fixed_{};
  std::array<uint8_t, kMaxDims> widths_{};
};

}  // namespace

Bitmap::Bitmap(const Space& space) : space_(space) {
  const uint64_t cells = space.cell_count();
  if (cells > kMaxBitmapCells) {
    throw MvnError("mvn::Bitmap: a space of " + std::to_string(cells) + " cells is larger than 2^34");
  }
  words_.assign(static_cast<size_t>((cells + 63) / 64), 0);
}

uint64_t Bitmap::index(const Point& p) const {
  uint64_t i = 0;
  int shift = 0;
  for (int d = 0; d < space_.dims(); ++d) {
    i |= uint64_t{p[d]} << shift;
    shift += space_.width(d);
  }
  return i;
}

void Bitmap::set(const Point& p, bool value) {
  if (!space_.contains(p)) throw MvnError("mvn::Bitmap::set: point outside the space");
  const uint64_t i = index(p);
  if (value) {
    words_[i >> 6] |= uint64_t{1} << (i & 63);
  } else {
    words_[i >> 6] &= ~(uint64_t{1} << (i & 63));
  }
}

void Bitmap::fill(const Box& box, bool value) {
  for (int d = 0; d < space_.dims(); ++d) {
    if (box.lo[d] > box.hi[d] || box.hi[d] >= space_.size(d)) {
      throw MvnError("mvn::Bitmap::fill: box [" + std::to_string(box.lo[d]) + ", " + std::to_string(box.hi[d]) +
                     "] of dimension " + std::to_string(d) + " is empty or leaves the space");
    }
  }
  for_each_row(space_, box, [&](uint64_t row, uint32_t lo, uint32_t hi) { set_range(words_, row + lo, row + hi, value); });
}

uint64_t Bitmap::count() const {
  uint64_t n = 0;
  for (uint64_t w : words_) n += static_cast<uint64_t>(std::popcount(w));
  return n;
}

std::vector<Code> code_bitmap(const Bitmap& bitmap) {
  std::vector<Code> out;
  BitmapCoder coder(bitmap.space(), out);
  coder.code(bitmap.words(), bitmap.space().dims() - 1);
  return out;
}

std::vector<Code> code_bitmap(const Bitmap& bitmap, std::span<const int> order) {
  const Space& space = bitmap.space();
  const int dims = space.dims();
  if (static_cast<int>(order.size()) != dims) throw MvnError("mvn::code_bitmap: the order must name every axis once");
  std::array<bool, kMaxDims> seen{};
  for (int a : order) {
    if (a < 0 || a >= dims || seen[a]) throw MvnError("mvn::code_bitmap: the order must name every axis once");
    seen[a] = true;
  }
  // The transposed bitmap stores axis order[0] slowest: its axis d is the original axis
  // order[dims - 1 - d].
  std::array<int, kMaxDims> from{};  // transposed axis d <- original axis from[d]
  std::array<int, kMaxDims> widths{};
  std::array<bool, kMaxDims> periodic{};
  for (int d = 0; d < dims; ++d) {
    from[d] = order[dims - 1 - d];
    widths[d] = space.width(from[d]);
    periodic[d] = space.periodic(from[d]);
  }
  const Space tspace(std::span<const int>(widths.data(), dims), std::span<const bool>(periodic.data(), dims));
  Bitmap transposed(tspace);
  Point p{}, q{};
  const Box all = Code::whole(space).box();
  for (p[2] = all.lo[2]; p[2] <= all.hi[2]; ++p[2]) {
    for (p[1] = all.lo[1]; p[1] <= all.hi[1]; ++p[1]) {
      for (p[0] = all.lo[0]; p[0] <= all.hi[0]; ++p[0]) {
        if (!bitmap.test(p)) continue;
        for (int d = 0; d < dims; ++d) q[d] = p[from[d]];
        transposed.set(q);
      }
    }
  }
  std::vector<Code> out;
  for (const Code& c : code_bitmap(transposed)) {
    std::array<uint16_t, kMaxDims> code{}, valid{};
    std::array<uint8_t, kMaxDims> w{};
    for (int d = 0; d < dims; ++d) {
      code[from[d]] = c.code(d);
      valid[from[d]] = c.validation(d);
      w[from[d]] = static_cast<uint8_t>(c.width(d));
    }
    const auto n = static_cast<size_t>(dims);
    out.emplace_back(std::span<const uint16_t>(code.data(), n), std::span<const uint16_t>(valid.data(), n),
                     std::span<const uint8_t>(w.data(), n));
  }
  return out;
}

std::vector<Code> code_bitmap_fewest(const Bitmap& bitmap) {
  const int dims = bitmap.space().dims();
  std::array<int, kMaxDims> order{};
  for (int d = 0; d < dims; ++d) order[d] = dims - 1 - d;  // the default: slowest first
  std::vector<Code> best = code_bitmap(bitmap);
  std::sort(order.begin(), order.begin() + dims);
  do {
    auto codes = code_bitmap(bitmap, std::span<const int>(order.data(), static_cast<size_t>(dims)));
    if (codes.size() < best.size()) best = std::move(codes);
  } while (std::next_permutation(order.begin(), order.begin() + dims));
  return best;
}

Bitmap rasterize(std::span<const Code> set, const Space& space) {
  Bitmap bitmap(space);
  for (const Code& c : set) {
    if (!c.fits(space)) {
      throw MvnError("mvn::rasterize: code " + c.to_string() + " does not have the space's dimensions and widths");
    }
    bitmap.fill(c);
  }
  return bitmap;
}

namespace {

uint64_t ntree_leaves_of(const Bitmap& bitmap, const Box& box) {
  const Space& space = bitmap.space();
  uint64_t set = 0, volume = 1;
  for (int d = 0; d < space.dims(); ++d) volume *= uint64_t{box.hi[d] - box.lo[d] + 1};
  for_each_row(space, box, [&](uint64_t row, uint32_t lo, uint32_t hi) { set += count_range(bitmap.words(), row + lo, row + hi); });
  if (set == 0) return 0;
  if (set == volume) return 1;
  // Split every dimension still longer than one cell.
  std::array<int, kMaxDims> halves{};
  int splits = 0;
  for (int d = 0; d < space.dims(); ++d) {
    halves[d] = box.hi[d] > box.lo[d] ? 2 : 1;
    splits += halves[d] == 2;
  }
  uint64_t leaves = 0;
  for (int child = 0; child < (1 << splits); ++child) {
    Box sub = box;
    int bit = 0;
    for (int d = 0; d < space.dims(); ++d) {
      if (halves[d] == 1) continue;
      const uint32_t mid = box.lo[d] + (box.hi[d] - box.lo[d] + 1) / 2;
      if ((child >> bit++) & 1) {
        sub.lo[d] = mid;
      } else {
        sub.hi[d] = mid - 1;
      }
    }
    leaves += ntree_leaves_of(bitmap, sub);
  }
  return leaves;
}

}  // namespace

uint64_t ntree_leaves(const Bitmap& bitmap) {
  return ntree_leaves_of(bitmap, Code::whole(bitmap.space()).box());
}

}  // namespace mvnplan::mvn
