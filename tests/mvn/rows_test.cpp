// Row intervals (rows.hpp): slice operations against brute-force cell sets, and fusion on
// rows against code_bitmap of the rasterised set (the same codes).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "mvnplan/mvn/bitmap.hpp"
#include "mvnplan/mvn/create.hpp"
#include "mvnplan/mvn/rows.hpp"
#include "reference.hpp"

namespace mvnplan::mvn {
namespace {

std::vector<Code> sorted(std::vector<Code> codes) {
  std::sort(codes.begin(), codes.end(), trie_less);
  return codes;
}

// A random 2D slice of `rows` rows and `width` columns, and its cells.
RowSlice random_slice(std::mt19937& rng, uint32_t rows, uint32_t width, std::vector<uint8_t>& cells) {
  cells.assign(static_cast<size_t>(rows) * width, 0);
  std::vector<uint32_t> row_of;
  std::vector<XInterval> ivs;
  for (int i = ref::uniform_int(rng, 0, 3 * static_cast<int>(rows)); i-- > 0;) {
    const uint32_t y = ref::uniform_u32(rng, 0, rows - 1);
    const uint32_t lo = ref::uniform_u32(rng, 0, width - 1);
    const uint32_t hi = std::min(width - 1, lo + ref::uniform_u32(rng, 0, width / 3));
    row_of.push_back(y);
    ivs.push_back({lo, hi});
    for (uint32_t x = lo; x <= hi; ++x) cells[static_cast<size_t>(y) * width + x] = 1;
  }
  return RowSlice::from_unsorted(rows, row_of, ivs);
}

std::vector<uint8_t> cells_of(const RowSlice& s, uint32_t width) {
  std::vector<uint8_t> cells(static_cast<size_t>(s.rows()) * width, 0);
  for (uint32_t y = 0; y < s.rows(); ++y) {
    const auto row = s.row(y);
    for (size_t i = 0; i < row.size(); ++i) {
      EXPECT_LE(row[i].lo, row[i].hi);
      if (i > 0) {
        EXPECT_GT(row[i].lo, row[i - 1].hi + 1) << "not normalised";
      }
      for (uint32_t x = row[i].lo; x <= row[i].hi; ++x) cells[static_cast<size_t>(y) * width + x] = 1;
    }
  }
  return cells;
}

TEST(Rows, SliceOperationsMatchCellSets) {
  for (int seed = 0; seed < 300; ++seed) {
    std::mt19937 rng(static_cast<unsigned>(seed));
    const uint32_t rows = 1U << ref::uniform_int(rng, 0, 5), width = 1U << ref::uniform_int(rng, 0, 7);
    std::vector<uint8_t> a, b;
    const RowSlice sa = random_slice(rng, rows, width, a), sb = random_slice(rng, rows, width, b);
    ASSERT_EQ(cells_of(sa, width), a) << seed;
    std::vector<uint8_t> u(a.size()), n(a.size()), d(a.size());
    for (size_t i = 0; i < a.size(); ++i) {
      u[i] = a[i] | b[i];
      n[i] = a[i] & b[i];
      d[i] = a[i] & !b[i];
    }
    EXPECT_EQ(cells_of(sa.unite(sb), width), u) << seed;
    EXPECT_EQ(cells_of(sa.intersect(sb), width), n) << seed;
    EXPECT_EQ(cells_of(sa.subtract(sb), width), d) << seed;
  }
}

TEST(Rows, FusionOnRowsEqualsBitmapCoding) {
  for (int seed = 0; seed < 400; ++seed) {
    std::mt19937 rng(static_cast<unsigned>(seed));
    const int dims = ref::uniform_int(rng, 2, 3);
    const Space space = ref::random_space(rng, dims, 0, 5, 0.5);
    std::vector<Code> set;
    for (int i = ref::uniform_int(rng, 0, 30); i-- > 0;) {
      if (ref::coin(rng)) {
        set.push_back(ref::random_code(rng, space, true));
      } else {
        append_codes(space, ref::random_box(rng, space), set);
      }
    }
    const auto fused = fuse_on_rows(set, space);
    const Bitmap bits = rasterize(set, space);
    EXPECT_EQ(rasterize(fused, space), bits) << seed;
    EXPECT_EQ(sorted(fused), sorted(code_bitmap(bits))) << seed;
    EXPECT_EQ(fuse_on_rows(set, space, 3), fused) << seed << ": threads change the result";
  }
}

TEST(Rows, RejectsWrongShapes) {
  const Space line({4});
  EXPECT_THROW((void)fuse_on_rows({}, line), MvnError);
  const Space plane({3, 3});
  std::vector<RowSlice> two(2, RowSlice(8));
  for (auto& s : two) {
    for (int y = 0; y < 8; ++y) s.end_row();
  }
  EXPECT_THROW((void)code_slices(two, plane), MvnError);
  const std::vector<uint32_t> row{9};
  const std::vector<XInterval> iv{{0, 1}};
  EXPECT_THROW((void)RowSlice::from_unsorted(8, row, iv), MvnError);
}

}  // namespace
}  // namespace mvnplan::mvn
