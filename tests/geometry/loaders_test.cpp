// Loaders on the public maps (data/maps/) (checked against independent reads of the raw files) and the
// ROS / MovingAI / polygon-map semantics on small files the tests write.
#include <gtest/gtest.h>

#include "../common/names.hpp"

#include <array>
#include <cmath>
#include <sstream>

#include "mvnplan/geometry/map.hpp"
#include "mvnplan/geometry/scenario.hpp"
#include "test_util.hpp"

namespace mvnplan::geometry {
namespace {

using test::public_map;
using test::TempDir;

// ---- Independent readers of the raw files ------------------------------------------------

struct RawPgm {
  int w = 0, h = 0, maxval = 0;
  std::vector<int> v;  // row 0 = top
};

RawPgm read_raw_pgm(const std::filesystem::path& p) {
  const std::string s = test::read_bytes(p);
  std::size_t pos = 2;
  std::vector<int> header;
  while (header.size() < 3) {
    while (std::isspace(static_cast<unsigned char>(s[pos]))) ++pos;
    if (s[pos] == '#') {
      while (s[pos] != '\n') ++pos;
      continue;
    }
    int v = 0;
    while (std::isdigit(static_cast<unsigned char>(s[pos]))) v = v * 10 + (s[pos++] - '0');
    header.push_back(v);
  }
  ++pos;
  RawPgm img{header[0], header[1], header[2], {}};
  for (int k = 0; k < img.w * img.h; ++k)
    img.v.push_back(static_cast<unsigned char>(s[pos + static_cast<std::size_t>(k)]));
  return img;
}

struct RawMovingAi {
  int w = 0, h = 0;
  std::vector<std::string> rows;  // row 0 = top
};

RawMovingAi read_raw_movingai(const std::filesystem::path& p) {
  std::istringstream in(test::read_bytes(p));
  RawMovingAi m;
  std::string key;
  in >> key >> key;  // type octile
  in >> key >> m.h >> key >> m.w >> key;
  std::string row;
  while (static_cast<int>(m.rows.size()) < m.h && in >> row) m.rows.push_back(row);
  return m;
}

// ---- map_server maps -----------------------------------------------------------------------

struct Nav2Case {
  const char* name;
  double free_thresh;
  double ox, oy;
};

class geometry_nav2 : public ::testing::TestWithParam<Nav2Case> {};

TEST_P(geometry_nav2, MatchesIndependentReadOfThePgm) {
  const Nav2Case c = GetParam();
  const Map map = Map::load(public_map(std::string("nav2/") + c.name + ".yaml"));
  const RawPgm raw = read_raw_pgm(public_map(std::string("nav2/") + c.name + ".pgm"));
  ASSERT_NE(map.raster(), nullptr);
  const Raster& r = *map.raster();
  EXPECT_EQ(map.name(), c.name);
  EXPECT_EQ(r.width, raw.w);
  EXPECT_EQ(r.height, raw.h);
  EXPECT_EQ(map.native_resolution(), 0.05);
  EXPECT_DOUBLE_EQ(map.bounds().xmin, c.ox);
  EXPECT_DOUBLE_EQ(map.bounds().ymin, c.oy);
  EXPECT_NEAR(map.bounds().xmax, c.ox + raw.w * 0.05, 1e-9);
  EXPECT_NEAR(map.bounds().ymax, c.oy + raw.h * 0.05, 1e-9);
  std::size_t blocked = 0;
  std::size_t mismatches = 0;
  for (int row = 0; row < raw.h; ++row) {
    for (int col = 0; col < raw.w; ++col) {
      const int v = raw.v[static_cast<std::size_t>(row * raw.w + col)];
      const bool b = !((255.0 - v) / 255.0 < c.free_thresh);
      blocked += b ? 1 : 0;
      if (r.is_blocked(col, raw.h - 1 - row) != b) ++mismatches;
    }
  }
  EXPECT_EQ(mismatches, 0U);
  EXPECT_EQ(r.blocked_count(), blocked);
  EXPECT_GT(blocked, 0U);
  EXPECT_LT(blocked, static_cast<std::size_t>(raw.w * raw.h));
  // The merged rectangles cover exactly the blocked cells.
  double area = 0.0;
  for (const Polygon& p : map.obstacles()) {
    ASSERT_EQ(p.size(), 4U);
    area += (p[2].x - p[0].x) * (p[2].y - p[0].y);
  }
  EXPECT_NEAR(area, static_cast<double>(blocked) * 0.05 * 0.05, 1e-6);
  EXPECT_LT(map.obstacles().size(), blocked);
}

INSTANTIATE_TEST_SUITE_P(PublicMaps, geometry_nav2,
                         ::testing::Values(Nav2Case{"depot", 0.25, 0.0, 0.0},
                                           Nav2Case{"tb3_sandbox", 0.196, -10.0, -10.0},
                                           Nav2Case{"map_circular", 0.196, -10.0, -10.0},
                                           Nav2Case{"smoothers_world", 0.196, 0.0, 0.0}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

// ---- MovingAI maps and scenarios -------------------------------------------------------------

class geometry_movingai : public ::testing::TestWithParam<const char*> {};

TEST_P(geometry_movingai, MatchesIndependentReadOfTheMap) {
  const auto path = public_map(GetParam());
  const RawMovingAi raw = read_raw_movingai(path);
  for (const double s : {1.0, 0.5}) {
    const Map map = Map::load(path, {.cell_size = s});
    ASSERT_NE(map.raster(), nullptr);
    const Raster& r = *map.raster();
    EXPECT_EQ(r.width, raw.w);
    EXPECT_EQ(r.height, raw.h);
    EXPECT_EQ(map.native_resolution(), s);
    EXPECT_EQ(map.bounds(), (Bounds{0.0, 0.0, raw.w * s, raw.h * s}));
    std::size_t blocked = 0;
    std::size_t mismatches = 0;
    for (int row = 0; row < raw.h; ++row) {
      for (int col = 0; col < raw.w; ++col) {
        const char ch = raw.rows[static_cast<std::size_t>(row)][static_cast<std::size_t>(col)];
        const bool b = !(ch == '.' || ch == 'G' || ch == 'S');
        blocked += b ? 1 : 0;
        // cell (col, row) covers y in [(H-1-row) s, (H-row) s]
        if (r.is_blocked(col, raw.h - 1 - row) != b) ++mismatches;
      }
    }
    EXPECT_EQ(mismatches, 0U);
    EXPECT_EQ(r.blocked_count(), blocked);
  }
}

TEST_P(geometry_movingai, CrlfFileReadsTheSame) {
  TempDir dir;
  std::string text = test::read_bytes(public_map(GetParam()));
  std::string crlf;
  for (const char c : text) {
    if (c == '\n')
      crlf += "\r\n";
    else
      crlf += c;
  }
  const Map a = Map::load(public_map(GetParam()));
  const Map b = Map::load(dir.write("crlf.map", crlf));
  EXPECT_EQ(a.raster()->blocked, b.raster()->blocked);
}

TEST_P(geometry_movingai, ScenarioPointsFollowTheContract) {
  const auto map_path = public_map(GetParam());
  const auto scen_path = std::filesystem::path(map_path.string() + ".scen");
  for (const double s : {1.0, 0.25}) {
    const Map map = Map::load(map_path, {.cell_size = s});
    const auto qs = read_scen(scen_path, map);
    const int H = map.raster()->height;
    // Independent parse of the scenario lines.
    std::istringstream in(test::read_bytes(scen_path));
    std::string line;
    std::getline(in, line);
    ASSERT_EQ(line.rfind("version", 0), 0U);
    std::size_t k = 0;
    while (std::getline(in, line)) {
      if (line.empty() || line == "\r") continue;
      std::istringstream f(line);
      int bucket, w, h, sx, sy, gx, gy;
      std::string name;
      double opt;
      f >> bucket >> name >> w >> h >> sx >> sy >> gx >> gy >> opt;
      ASSERT_LT(k, qs.size());
      const ScenarioQuery& q = qs[k++];
      EXPECT_EQ(q.bucket, bucket);
      EXPECT_EQ(q.map_name, name);
      EXPECT_EQ(q.start_col, sx);
      EXPECT_EQ(q.goal_row, gy);
      EXPECT_DOUBLE_EQ(q.start.x, (sx + 0.5) * s);
      EXPECT_DOUBLE_EQ(q.start.y, (H - sy - 0.5) * s);
      EXPECT_DOUBLE_EQ(q.goal.x, (gx + 0.5) * s);
      EXPECT_DOUBLE_EQ(q.goal.y, (H - gy - 0.5) * s);
      EXPECT_DOUBLE_EQ(q.optimal_length_cells, opt);
      EXPECT_DOUBLE_EQ(q.optimal_length, opt * s);
      // MovingAI problems start and end on free cells.
      EXPECT_FALSE(map.raster()->is_blocked(sx, H - 1 - sy)) << line;
      EXPECT_FALSE(map.raster()->is_blocked(gx, H - 1 - gy)) << line;
    }
    EXPECT_EQ(k, qs.size());
    EXPECT_GT(qs.size(), 100U);
    const auto qs2 = read_scen(scen_path, H, s);
    ASSERT_EQ(qs2.size(), qs.size());
    EXPECT_EQ(qs2.back().goal, qs.back().goal);
  }
}

INSTANTIATE_TEST_SUITE_P(PublicMaps, geometry_movingai,
                         ::testing::Values("movingai/arena2.map", "movingai/8room_000.map",
                                           "bench-mr/moving_ai_scenarios/Berlin_0_256.map",
                                           "bench-mr/moving_ai_scenarios/Denver_1_256.map"),
                         mvnplan::testing_names::map_stem);

TEST(geometry_movingai_semantics, FreeCharactersAndRowOrder) {
  TempDir dir;
  const auto p = dir.write("tiny.map", "type octile\nheight 3\nwidth 4\nmap\n.GST\n@...\nW.TO\n");
  const Map map = Map::load(p, {.cell_size = 2.0});
  const Raster& r = *map.raster();
  // Top row ".GST" is j = 2.
  EXPECT_FALSE(r.is_blocked(0, 2));
  EXPECT_FALSE(r.is_blocked(1, 2));
  EXPECT_FALSE(r.is_blocked(2, 2));
  EXPECT_TRUE(r.is_blocked(3, 2));
  EXPECT_TRUE(r.is_blocked(0, 1));
  EXPECT_FALSE(r.is_blocked(1, 1));
  EXPECT_TRUE(r.is_blocked(0, 0));
  EXPECT_FALSE(r.is_blocked(1, 0));
  EXPECT_TRUE(r.is_blocked(2, 0));
  EXPECT_TRUE(r.is_blocked(3, 0));
  EXPECT_EQ(map.bounds(), (Bounds{0, 0, 8, 6}));
  EXPECT_EQ(map.name(), "tiny");
}

// ---- ROS semantics on images the test writes --------------------------------------------------

// Pixel values spanning the thresholds; 205 is map_server's "unknown" gray.
const std::vector<int> kLevels = {0, 50, 100, 150, 200, 204, 205, 206, 230, 254, 255, 128};

bool expected_blocked(int v, int maxval, bool negate, double free_thresh) {
  const double p = negate ? static_cast<double>(v) / maxval : static_cast<double>(maxval - v) / maxval;
  return !(p < free_thresh);
}

void check_levels(const Map& map, int w, const std::vector<int>& values, int maxval, bool negate,
                  double free_thresh) {
  const Raster& r = *map.raster();
  ASSERT_EQ(r.width, w);
  const int h = static_cast<int>(values.size()) / w;
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      const int v = values[static_cast<std::size_t>(row * w + col)];
      EXPECT_EQ(r.is_blocked(col, h - 1 - row), expected_blocked(v, maxval, negate, free_thresh))
          << "value " << v << " negate " << negate << " free " << free_thresh;
    }
  }
}

TEST(geometry_ros_semantics, PgmThresholdsNegateAndRowOrder) {
  TempDir dir;
  const int w = 4;  // 3 rows of 4
  dir.write("img.pgm", test::pgm_p5(w, 3, kLevels));
  dir.write("img2.pgm", test::pgm_p2(w, 3, kLevels));
  for (const char* image : {"img.pgm", "img2.pgm"}) {
    for (const int negate : {0, 1}) {
      for (const double free_thresh : {0.196, 0.25, 0.0, 1.0}) {
        const auto yaml = dir.write("m.yaml", test::ros_yaml(image, 0.5, "[1.5, -2.0, 0.0]", negate, 0.65,
                                                             free_thresh, "mode: trinary\n"));
        const Map map = Map::load(yaml);
        check_levels(map, w, kLevels, 255, negate != 0, free_thresh);
        EXPECT_EQ(map.bounds(), (Bounds{1.5, -2.0, 3.5, -0.5}));
      }
    }
  }
  // free_thresh 0.196 (nav2): 205 (unknown) blocks, 206 is free; 0.25 (depot): 192 is free.
  const Map map =
      Map::load(dir.write("n.yaml", test::ros_yaml("img.pgm", 0.05, "[0, 0, 0]", 0, 0.65, 0.196)));
  EXPECT_TRUE(map.raster()->is_blocked(2, 1));   // 205 (row 1, col 2)
  EXPECT_FALSE(map.raster()->is_blocked(3, 1));  // 206
}

TEST(geometry_ros_semantics, SixteenBitPgm) {
  TempDir dir;
  const std::vector<int> v = {0, 1000, 50000, 52000, 60000, 65535};
  dir.write("img.pgm", test::pgm_p5(3, 2, v, 65535));
  const Map map = Map::load(dir.write("m.yaml", test::ros_yaml("img.pgm", 1.0, "[0, 0, 0]", 0, 0.65, 0.196)));
  check_levels(map, 3, v, 65535, false, 0.196);
}

TEST(geometry_ros_semantics, PngGrayRgbAlphaAnd16Bit) {
  TempDir dir;
  const int w = 4;
  // Gray 8-bit: same as the PGM.
  dir.write("g.png", test::png_image(w, 3, 0, 8, kLevels));
  // RGB: map_server averages the channels.
  std::vector<int> rgb;
  std::vector<int> mean_times3;
  for (std::size_t k = 0; k < kLevels.size(); ++k) {
    const int r = kLevels[k];
    const int g = kLevels[(k + 5) % kLevels.size()];
    const int b = kLevels[(k + 7) % kLevels.size()];
    rgb.insert(rgb.end(), {r, g, b});
    mean_times3.push_back(r + g + b);
  }
  dir.write("rgb.png", test::png_image(w, 3, 2, 8, rgb));
  // Gray + alpha, trinary mode: map_server averages alpha in with the (three equal) colour
  // channels, so the brightness is (3 gray + alpha) / (4 * 255).
  std::vector<int> ga, ga_mean_times4;
  for (std::size_t k = 0; k < kLevels.size(); ++k) {
    const int a = 255 - static_cast<int>(k * 20);
    ga.insert(ga.end(), {kLevels[k], a});
    ga_mean_times4.push_back(3 * kLevels[k] + a);
  }
  dir.write("ga.png", test::png_image(w, 3, 4, 8, ga));
  // 16-bit gray: the same levels at 16 bits.
  std::vector<int> g16;
  for (const int v : kLevels) g16.push_back(v * 257);
  dir.write("g16.png", test::png_image(w, 3, 0, 16, g16));

  for (const int negate : {0, 1}) {
    for (const double ft : {0.196, 0.3}) {
      const auto load = [&](const char* image) {
        return Map::load(dir.write("m.yaml", test::ros_yaml(image, 0.1, "[0, 0, 0]", negate, 0.65, ft)));
      };
      check_levels(load("g.png"), w, kLevels, 255, negate != 0, ft);
      check_levels(load("ga.png"), w, ga_mean_times4, 4 * 255, negate != 0, ft);
      check_levels(load("g16.png"), w, g16, 65535, negate != 0, ft);
      check_levels(load("rgb.png"), w, mean_times3, 765, negate != 0, ft);
    }
  }
}

// 16 bits are read at full precision: levels one apart on either side of the threshold, which
// an 8-bit reading (v / 257) would put on the same side.
TEST(geometry_ros_semantics, SixteenBitPngAtFullPrecision) {
  TempDir dir;
  // free_thresh 0.196: free when (65535 - v) / 65535 < 0.196, i.e. v >= 52691.
  const std::vector<int> v = {52689, 52690, 52691, 52692, 0, 65535};
  dir.write("g16.png", test::png_image(3, 2, 0, 16, v));
  std::vector<int> rgb16;
  for (const int x : v) rgb16.insert(rgb16.end(), {x, x, x});
  dir.write("rgb16.png", test::png_image(3, 2, 2, 16, rgb16));
  const auto load = [&](const char* image) {
    return Map::load(dir.write("m.yaml", test::ros_yaml(image, 1.0, "[0, 0, 0]", 0, 0.65, 0.196)));
  };
  const Map gray = load("g16.png");
  check_levels(gray, 3, v, 65535, false, 0.196);
  const auto& r = *gray.raster();
  EXPECT_TRUE(r.is_blocked(1, 1)) << "52690 must block";
  EXPECT_FALSE(r.is_blocked(2, 1)) << "52691 must be free (an 8-bit reading blocks it)";
  std::vector<int> sums;
  for (const int x : v) sums.push_back(3 * x);
  check_levels(load("rgb16.png"), 3, sums, 3 * 65535, false, 0.196);
}

// RGBA in trinary mode (alpha averaged in) and in scale mode (a pixel that is not fully opaque
// is unknown, so it blocks; an opaque one is judged by its colour alone).
TEST(geometry_ros_semantics, RgbaTrinaryAndScaleFollowMapServer) {
  TempDir dir;
  // white opaque, white half transparent, white transparent, gray opaque, black opaque, light transparent
  const std::vector<std::array<int, 4>> px = {{255, 255, 255, 255}, {255, 255, 255, 128}, {255, 255, 255, 0},
                                              {230, 230, 230, 255}, {0, 0, 0, 255},       {250, 250, 250, 254}};
  std::vector<int> samples;
  for (const auto& p : px) samples.insert(samples.end(), p.begin(), p.end());
  dir.write("rgba.png", test::png_image(3, 2, 6, 8, samples));
  const auto load = [&](const char* mode) {
    return Map::load(dir.write("m.yaml", "image: rgba.png\nresolution: 1.0\norigin: [0, 0, 0]\nnegate: 0\n"
                                         "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: " + std::string(mode) + "\n"));
  };
  const Map trinary = load("trinary"), scale = load("scale");
  for (std::size_t k = 0; k < px.size(); ++k) {
    const int col = static_cast<int>(k % 3), row = static_cast<int>(k / 3);
    const auto& p = px[k];
    const double tri = static_cast<double>(4 * 255 - (p[0] + p[1] + p[2] + p[3])) / (4 * 255);
    const double sca = static_cast<double>(3 * 255 - (p[0] + p[1] + p[2])) / (3 * 255);
    EXPECT_EQ(trinary.raster()->is_blocked(col, 1 - row), !(tri < 0.196)) << "trinary pixel " << k;
    EXPECT_EQ(scale.raster()->is_blocked(col, 1 - row), p[3] != 255 || !(sca < 0.196)) << "scale pixel " << k;
  }
  // Opaque white: free in both modes. Half-transparent white: trinary averages alpha in
  // ((765 + 128) / 1020, occupancy 0.125: free), scale mode calls it unknown. Fully transparent
  // white: occupancy 0.25 in trinary, unknown in scale: blocked in both.
  EXPECT_FALSE(trinary.raster()->is_blocked(0, 1));
  EXPECT_FALSE(scale.raster()->is_blocked(0, 1));
  EXPECT_FALSE(trinary.raster()->is_blocked(1, 1));
  EXPECT_TRUE(scale.raster()->is_blocked(1, 1));
  EXPECT_TRUE(trinary.raster()->is_blocked(2, 1));
  EXPECT_TRUE(scale.raster()->is_blocked(2, 1));
  // Almost opaque (254): scale mode calls it unknown, trinary averages it in (free).
  EXPECT_TRUE(scale.raster()->is_blocked(2, 0));
  EXPECT_FALSE(trinary.raster()->is_blocked(2, 0));
}

TEST(geometry_ros_semantics, ImagePathRelativeToYamlAndBoolNegate) {
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "sub" / "img");
  dir.write("sub/img/a.pgm", test::pgm_p5(2, 1, {0, 255}));
  const auto yaml = dir.write("sub/a.yml",
                              "image: img/a.pgm\nresolution: 0.25\norigin: [0.0, 0.0, 0.0]\nnegate: true\n"
                              "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: scale\n");
  const Map map = Map::load(yaml);
  EXPECT_FALSE(map.raster()->is_blocked(0, 0));  // negate: black is free
  EXPECT_TRUE(map.raster()->is_blocked(1, 0));
  EXPECT_EQ(map.name(), "a");
}

// ---- Polygon maps ---------------------------------------------------------------------------

TEST(geometry_polygon_map, ReadsNameBoundsAndNormalisesOrientation) {
  TempDir dir;
  const auto p = dir.write("room.json", R"({"format": "mvnplan-map/1", "name": "apartment",
      "bounds": [-1, -2, 10, 5.5],
      "obstacles": [[[0, 0], [0, 1], [1, 1], [1, 0]],
                    [[2, 2], [4, 2], [3, 3.5]],
                    [[5, 0], [7, 0], [7, 3], [6, 1], [5, 3]]],
      "extra": "ignored"})");
  const Map map = Map::load(p);
  EXPECT_EQ(map.name(), "apartment");
  EXPECT_EQ(map.bounds(), (Bounds{-1, -2, 10, 5.5}));
  EXPECT_FALSE(map.native_resolution().has_value());
  EXPECT_EQ(map.raster(), nullptr);
  ASSERT_EQ(map.obstacles().size(), 3U);
  for (const Polygon& poly : map.obstacles()) {
    double area2 = 0.0;
    for (std::size_t k = 0; k < poly.size(); ++k) {
      const Vec2 a = poly[k];
      const Vec2 b = poly[(k + 1) % poly.size()];
      area2 += a.x * b.y - a.y * b.x;
    }
    EXPECT_GT(area2, 0.0);  // counter-clockwise
  }
  // The clockwise square was reversed.
  EXPECT_EQ(map.obstacles()[0][0], (Vec2{1, 0}));
  // Without a name: the file stem.
  const Map unnamed = Map::load(
      dir.write("hall.JSON", R"({"format": "mvnplan-map/1", "bounds": [0, 0, 1, 1], "obstacles": []})"));
  EXPECT_EQ(unnamed.name(), "hall");
  EXPECT_TRUE(unnamed.obstacles().empty());
}

}  // namespace
}  // namespace mvnplan::geometry
