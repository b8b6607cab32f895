// Malformed input: every case must throw InputError whose one-line message names the file,
// the place and the problem -- never crash, hang or allocate absurdly.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mvnplan/geometry/grid.hpp"
#include "mvnplan/geometry/map.hpp"
#include "mvnplan/geometry/robot.hpp"
#include "mvnplan/geometry/robot_model.hpp"
#include "mvnplan/geometry/scenario.hpp"
#include "mvnplan/geometry/sectors.hpp"
#include "test_util.hpp"

namespace mvnplan::geometry {
namespace {

using test::expect_input_error;
using test::TempDir;

struct Case {
  const char* file;                // written into the temp dir
  std::string content;             // file content
  std::vector<std::string> parts;  // expected in the message
};

void run_map_cases(const std::vector<Case>& cases,
                   const std::vector<std::pair<std::string, std::string>>& aux = {}) {
  TempDir dir;
  for (const auto& [name, bytes] : aux) dir.write(name, bytes);
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string(c.file) + ": " + c.content.substr(0, 80));
    const auto p = dir.write(c.file, c.content);
    expect_input_error([&] { (void)Map::load(p); }, c.file, c.parts);
  }
}

const char* kSquare = "[[0, 0], [1, 0], [1, 1], [0, 1]]";

std::string json_map(const std::string& bounds, const std::string& obstacles) {
  return R"({"format": "mvnplan-map/1", "name": "m", "bounds": )" + bounds + R"(, "obstacles": )" +
         obstacles + "}";
}

TEST(geometry_malformed, JsonMaps) {
  run_map_cases({
      {"empty.json", "", {"file", "is empty"}},
      {"syntax.json",
       "{\"format\": \"mvnplan-map/1\",\n \"bounds\": [0, 0, 1, 1],,}",
       {"line 2", "malformed JSON"}},
      {"truncated.json", "{\"format\": \"mvnplan-map/1\", \"bounds\": [0, 0,", {"malformed JSON"}},
      {"array.json", "[1, 2, 3]", {"top level", "expected an object"}},
      {"format.json",
       R"({"format": "mvnplan-map/2", "bounds": [0,0,1,1], "obstacles": []})",
       {"key 'format'", "mvnplan-map/1"}},
      {"noformat.json", R"({"bounds": [0,0,1,1], "obstacles": []})", {"key 'format'", "is missing"}},
      {"nobounds.json", R"({"format": "mvnplan-map/1", "obstacles": []})", {"key 'bounds'", "is missing"}},
      {"bounds3.json", json_map("[0, 0, 1]", "[]"), {"key 'bounds'", "[xmin, ymin, xmax, ymax]"}},
      {"boundsrev.json", json_map("[0, 0, -1, 1]", "[]"), {"key 'bounds'", "xmin < xmax"}},
      {"boundsempty.json", json_map("[0, 1, 5, 1]", "[]"), {"key 'bounds'", "ymin < ymax"}},
      {"boundsinf.json", json_map("[0, 0, 1e999, 1]", "[]"), {"number", "1e999"}},
      {"boundsstr.json", json_map("[0, 0, \"1\", 1]", "[]"), {"bounds[2]", "expected a number"}},
      {"noobstacles.json",
       R"({"format": "mvnplan-map/1", "bounds": [0,0,1,1]})",
       {"key 'obstacles'", "is missing"}},
      {"obsobj.json", json_map("[0,0,1,1]", "{}"), {"key 'obstacles'", "expected an array"}},
      {"twovertices.json",
       json_map("[0,0,1,1]", "[[[0, 0], [1, 1]]]"),
       {"obstacles[0]", "at least 3 vertices"}},
      {"bowtie.json",
       json_map("[0,0,9,9]", std::string("[") + kSquare + ", [[0, 0], [2, 2], [2, 0], [0, 2]]]"),
       {"obstacles[1]", "not simple"}},
      {"collinear.json", json_map("[0,0,9,9]", "[[[0, 0], [1, 1], [3, 3]]]"), {"obstacles[0]", "collinear"}},
      {"repeated.json",
       json_map("[0,0,9,9]", "[[[0, 0], [1, 0], [1, 0], [0, 1]]]"),
       {"obstacles[0]", "coincide"}},
      {"touching.json",
       json_map("[0,0,9,9]", "[[[0, 0], [4, 0], [4, 4], [2, 0.0], [0, 4]]]"),
       {"obstacles[0]", "not simple"}},
      {"point3.json", json_map("[0,0,9,9]", "[[[0, 0], [1, 0, 2], [0, 1]]]"), {"obstacles[0][1]", "[x, y]"}},
      {"pointstr.json",
       json_map("[0,0,9,9]", "[[[0, 0], [1, \"a\"], [0, 1]]]"),
       {"obstacles[0][1][1]", "expected a number"}},
      {"pointnull.json", json_map("[0,0,9,9]", "[[[0, 0], null, [0, 1]]]"), {"obstacles[0][1]", "got null"}},
      {"name.json",
       R"({"format": "mvnplan-map/1", "name": 7, "bounds": [0,0,1,1], "obstacles": []})",
       {"key 'name'", "string"}},
      {"map.txt", "whatever", {"file name", "unknown map format", ".txt"}},
  });
  expect_input_error([] { (void)Map::load("/nonexistent/dir/none.json"); }, "none.json", {"cannot open"});
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "d.json");
  expect_input_error([&] { (void)Map::load(dir.path() / "d.json"); }, "d.json", {"directory"});
}

TEST(geometry_malformed, RosYaml) {
  const std::string good_image = test::pgm_p5(2, 2, {0, 255, 255, 0});
  const std::string tail = "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  run_map_cases(
      {
          {"syntax.yaml", "image: a.pgm\nresolution: [0.05\norigin: [0,0,0]\n", {"malformed YAML", "line"}},
          {"scalar.yaml", "just a string", {"top level", "expected a mapping"}},
          {"empty.yaml", "\n", {"expected a mapping"}},
          {"noimage.yaml", "resolution: 0.05\norigin: [0,0,0]\n" + tail, {"key 'image'", "is missing"}},
          {"nores.yaml", "image: a.pgm\norigin: [0,0,0]\n" + tail, {"key 'resolution'", "is missing"}},
          {"negres.yaml",
           "image: a.pgm\nresolution: -1\norigin: [0,0,0]\n" + tail,
           {"key 'resolution'", "positive", "-1"}},
          {"nanres.yaml",
           "image: a.pgm\nresolution: .nan\norigin: [0,0,0]\n" + tail,
           {"key 'resolution'", "finite"}},
          {"strres.yaml",
           "image: a.pgm\nresolution: fine\norigin: [0,0,0]\n" + tail,
           {"key 'resolution'", "expected a number", "fine"}},
          {"listres.yaml",
           "image: a.pgm\nresolution: [1]\norigin: [0,0,0]\n" + tail,
           {"key 'resolution'", "expected a number"}},
          {"yaw.yaml",
           "image: a.pgm\nresolution: 0.05\norigin: [0,0,0.5]\n" + tail,
           {"origin[2]", "yaw", "not supported"}},
          {"origin1.yaml",
           "image: a.pgm\nresolution: 0.05\norigin: [0]\n" + tail,
           {"key 'origin'", "[x, y, yaw]"}},
          {"originstr.yaml",
           "image: a.pgm\nresolution: 0.05\norigin: [a, 0, 0]\n" + tail,
           {"origin[0]", "expected a number"}},
          {"negate2.yaml",
           "image: a.pgm\nresolution: 0.05\norigin: [0,0,0]\nnegate: 2\noccupied_thresh: 0.65\nfree_thresh: "
           "0.2\n",
           {"key 'negate'", "0 or 1"}},
          {"nonegate.yaml",
           "image: a.pgm\nresolution: 0.05\norigin: [0,0,0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n",
           {"key 'negate'", "is missing"}},
          {"thresh.yaml",
           "image: a.pgm\nresolution: 0.05\norigin: [0,0,0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: "
           "1.5\n",
           {"key 'free_thresh'", "[0, 1]"}},
          {"raw.yaml",
           "image: a.pgm\nresolution: 0.05\norigin: [0,0,0]\n" + tail + "mode: raw\n",
           {"key 'mode'", "raw"}},
          {"mode.yaml",
           "image: a.pgm\nresolution: 0.05\norigin: [0,0,0]\n" + tail + "mode: fancy\n",
           {"key 'mode'", "trinary"}},
      },
      {{"a.pgm", good_image}});
  // The error names the image when the image is bad or missing.
  TempDir dir;
  const auto missing = dir.write("m0.yaml", "image: none.pgm\nresolution: 0.05\norigin: [0,0,0]\n" + tail);
  expect_input_error([&] { (void)Map::load(missing); }, "none.pgm", {"cannot open"});
  dir.write("bad.pgm", "P5\n2 2\n255\n\x01");
  const auto y = dir.write("m.yaml", "image: bad.pgm\nresolution: 0.05\norigin: [0,0,0]\n" + tail);
  expect_input_error([&] { (void)Map::load(y); }, "bad.pgm", {"pixel data", "truncated"});
}

// Images are checked through a YAML that points at them; the message names the image.
void run_image_cases(const std::vector<Case>& cases) {
  TempDir dir;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    dir.write(c.file, c.content);
    const auto y = dir.write("m.yaml", test::ros_yaml(c.file, 0.05, "[0, 0, 0]", 0, 0.65, 0.196));
    expect_input_error([&] { (void)Map::load(y); }, c.file, c.parts);
  }
}

TEST(geometry_malformed, PgmImages) {
  run_image_cases({
      {"magic.pgm", "P6\n2 2\n255\n0000", {"not a PGM (P5 or P2) or PNG"}},
      {"text.pgm", "hello", {"header"}},
      {"empty.pgm", "", {"is empty"}},
      {"truncated.pgm",
       "P5\n4 4\n255\n0123456789",
       {"pixel data", "truncated", "expected 16 bytes", "found 10"}},
      {"truncated16.pgm", "P5\n2 2\n65535\n\x01\x02\x03", {"pixel data", "truncated"}},
      {"huge.pgm", "P5\n1000000 1000000\n255\n\x01", {"header", "too large"}},
      {"absurd.pgm", "P5\n99999999999999 1\n255\n", {"header", "absurdly large"}},
      {"zerow.pgm", "P5\n0 5\n255\n", {"header", "empty"}},
      {"maxval0.pgm", "P5\n1 1\n0\n\x01", {"header", "maxval"}},
      {"maxvalbig.pgm", "P5\n1 1\n70000\n\x01", {"header", "maxval"}},
      {"noheight.pgm", "P5\n2", {"header", "height"}},
      {"garbage.pgm", "P5\nab cd\n255\n", {"header", "width"}},
      {"overmax.pgm", "P5\n2 1\n100\n\x05\xff", {"pixel 1", "exceeds maxval"}},
      {"p2trunc.pgm", "P2\n3 3\n255\n1 2 3 4", {"pixel data", "truncated", "found 4"}},
      {"p2bad.pgm", "P2\n2 1\n255\n1 x", {"pixel 1"}},
      {"p2over.pgm", "P2\n2 1\n15\n1 16", {"pixel 1", "[0, 15]"}},
  });
}

TEST(geometry_malformed, PngImages) {
  const std::string good = test::png_image(3, 2, 0, 8, {0, 1, 2, 3, 4, 5});
  std::string bad_crc = good;
  bad_crc[good.size() - 20] = static_cast<char>(bad_crc[good.size() - 20] ^ 0x55);  // inside IDAT
  std::string huge = test::png_image(1, 1, 0, 8, {0});
  // IHDR width = 10^6, height = 10^6 (CRC fixed up).
  {
    std::string ihdr = huge.substr(12, 17);
    for (int k = 0; k < 2; ++k) {
      const uint32_t v = 1000000;
      for (int b = 0; b < 4; ++b)
        ihdr[static_cast<std::size_t>(4 + 4 * k + b)] = static_cast<char>((v >> (8 * (3 - b))) & 0xff);
    }
    std::string crc;
    test::put_be32(crc, test::crc32(ihdr));
    huge = huge.substr(0, 12) + ihdr + crc + huge.substr(33);
  }
  run_image_cases({
      {"cut.png", good.substr(0, 30), {"PNG"}},
      {"cut2.png", good.substr(0, good.size() - 25), {"PNG"}},
      {"crc.png", bad_crc, {"PNG"}},
      {"huge.png", huge, {"PNG header"}},
      {"sig.png", std::string("\x89PNG\r\n\x1a\n", 8), {"PNG"}},
  });
}

TEST(geometry_malformed, MovingAiMaps) {
  run_map_cases({
      {"short.map",
       "type octile\nheight 2\nwidth 3\nmap\n...\n..\n",
       {"line 6", "has 2 characters", "width 3"}},
      {"long.map", "type octile\nheight 2\nwidth 3\nmap\n....\n...\n", {"line 5", "has 4 characters"}},
      {"fewrows.map",
       "type octile\nheight 3\nwidth 3\nmap\n...\n...\n",
       {"map rows", "expected 3 rows", "found 2"}},
      {"manyrows.map", "type octile\nheight 1\nwidth 3\nmap\n...\n@@@\n", {"line 6", "more map rows"}},
      {"noheight.map", "type octile\nwidth 3\nmap\n...\n", {"header", "height"}},
      {"nomap.map", "type octile\nheight 1\nwidth 3\n...\n", {"line 4"}},
      {"badheight.map",
       "type octile\nheight two\nwidth 3\nmap\n...\n",
       {"line 2", "height must be a positive integer"}},
      {"negheight.map", "type octile\nheight -3\nwidth 3\nmap\n...\n", {"line 2", "positive integer"}},
      {"unknown.map",
       "type octile\ncolour red\nheight 1\nwidth 1\nmap\n.\n",
       {"line 2", "unknown header key"}},
      {"huge.map", "type octile\nheight 1000000\nwidth 1000000\nmap\n.\n", {"header", "too large"}},
      {"empty.map", "", {"is empty"}},
      {"binary.map", std::string("\x00\x01\x02\xff", 4), {"line 1"}},
  });
  TempDir dir;
  const auto p = dir.write("ok.map", "type octile\nheight 1\nwidth 1\nmap\n.\n");
  for (const double s : {0.0, -1.0, double{NAN}, double{INFINITY}}) {
    expect_input_error([&] { (void)Map::load(p, {.cell_size = s}); }, "ok.map", {"cell size", "positive"});
  }
}

TEST(geometry_malformed, Scenarios) {
  TempDir dir;
  const Map map = Map::load(dir.write("m.map", "type octile\nheight 2\nwidth 3\nmap\n...\n...\n"));
  const std::vector<Case> cases = {
      {"fields.scen", "version 1\n0\tm.map\t3\t2\t0\t0\t1\n", {"line 2", "expected 9 fields"}},
      {"outside.scen",
       "version 1\n0\tm.map\t3\t2\t3\t0\t1\t1\t2.0\n",
       {"line 2", "start cell (3, 0) is outside"}},
      {"goaly.scen", "version 1\n0\tm.map\t3\t2\t0\t0\t1\t2\t2.0\n", {"line 2", "goal cell (1, 2)"}},
      {"dims.scen", "version 1\n0\tm.map\t4\t2\t0\t0\t1\t1\t2.0\n", {"line 2", "4 x 2 map", "3 x 2"}},
      {"nan.scen", "version 1\n0\tm.map\t3\t2\t0\t0\t1\t1\tnan\n", {"line 2", "optimal length"}},
      {"word.scen", "version 1\nx\tm.map\t3\t2\t0\t0\t1\t1\t1\n", {"line 2", "bucket"}},
      {"empty.scen", "", {"is empty"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const auto p = dir.write(c.file, c.content);
    expect_input_error([&] { (void)read_scen(p, map); }, c.file, c.parts);
  }
  const Map poly = Map::from_polygons("poly", {0, 0, 1, 1}, {});
  const auto p = dir.write("ok.scen", "version 1\n0\tm.map\t3\t2\t0\t0\t1\t1\t1\n");
  expect_input_error([&] { (void)read_scen(p, poly); }, "ok.scen", {"grid map"});
  EXPECT_EQ(read_scen(p, map).size(), 1U);
}

TEST(geometry_malformed, Robots) {
  TempDir dir;
  const auto robot = [](const std::string& footprint, const std::string& extra = "") {
    return R"({"format": "mvnplan-robot/1", "name": "r", "footprint": )" + footprint + extra + "}";
  };
  const std::vector<Case> cases = {
      {"nonconvex.json",
       robot("[[0,0],[2,0],[1,0.5],[2,2],[0,2]]"),
       {"footprint", "not convex", "reflex vertex 2"}},
      {"bowtie.json", robot("[[0,0],[2,2],[2,0],[0,2]]"), {"footprint", "not a simple polygon"}},
      {"flat.json", robot("[[0,0],[1,0],[3,0]]"), {"footprint", "zero area"}},
      {"two.json", robot("[[0,0],[1,0]]"), {"footprint", "at least 3 vertices"}},
      {"repeat.json", robot("[[0,0],[1,0],[1,1],[1,0],[0,1]]"), {"footprint", "vertices 1 and 3 coincide"}},
      {"star.json", robot("[[0,2],[0.6,-1.6],[-1.9,0.6],[1.9,0.6],[-0.6,-1.6]]"), {"footprint", "simple"}},
      {"inf.json", robot("[[0,0],[1e999,0],[0,1]]"), {"number", "1e999"}},
      {"nofoot.json", R"({"format": "mvnplan-robot/1"})", {"key 'footprint'", "is missing"}},
      {"format.json",
       R"({"format": "mvnplan-map/1", "footprint": [[0,0],[1,0],[0,1]]})",
       {"key 'format'", "mvnplan-robot/1"}},
      {"sigma.json",
       robot("[[0,0],[1,0],[0,1]]", R"(, "odometry": {"sigma_d": -0.1})"),
       {"odometry.sigma_d", ">= 0"}},
      {"init.json",
       robot("[[0,0],[1,0],[0,1]]", R"(, "odometry": {"initial_sigma": [0.1, 0.1]})"),
       {"odometry.initial_sigma"}},
      {"model.json",
       robot("[[0,0],[1,0],[0,1]]", R"(, "kinematics": {"model": "car"})"),
       {"kinematics.model", "car"}},
      {"fwd.json",
       robot("[[0,0],[1,0],[0,1]]", R"(, "kinematics": {"forward_only": "yes"})"),
       {"kinematics.forward_only"}},
      {"syntax.json", "{\"format\": \"mvnplan-robot/1\" \"footprint\": []}", {"line 1", "malformed JSON"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const auto p = dir.write(c.file, c.content);
    expect_input_error([&] { (void)Robot::load(p); }, c.file, c.parts);
  }
  expect_input_error(
      [] {
        (void)Robot::from_footprint("mem", {{0, 0}, {1, 0}, {NAN, 1}});
      },
      "mem", {"footprint[2]", "finite"});
}

TEST(geometry_malformed, OptionsAndSizes) {
  const Map map = Map::from_polygons("room.json", {0, 0, 30, 15}, {});
  for (const double r : {0.0, -0.05, double{NAN}, double{INFINITY}}) {
    expect_input_error([&] { (void)choose_grid(map, r); }, "room.json", {"resolution", "positive finite"});
  }
  expect_input_error([&] { (void)choose_grid(map, 0.001); }, "room.json",
                     {"resolution 0.001 m needs 30000 x 15000 cells", "2^15", "limit of 2^12 = 4096"});
  expect_input_error([&] { (void)choose_grid(map, 1e-300); }, "room.json", {"more than"});
  for (const int n : {0, 3, 6, 512, -4}) {
    expect_input_error([&] { (void)sector_of(0.0, n); }, "command line",
                       {"sectors", "power of two", std::to_string(n)});
  }
  expect_input_error([&] { (void)sector_lo(8, 8); }, "command line", {"sector 8 is outside [0, 8)"});
  const Robot robot = Robot::from_footprint("bot", {{-0.2, -0.2}, {0.5, -0.2}, {0.5, 0.2}, {-0.2, 0.2}});
  expect_input_error([&] { (void)robot_sector_mask(robot, 0, 8, -1.0); }, "command line", {"resolution"});
  expect_input_error([&] { (void)robot_sector_mask(robot, 0, 8, 1e-9); }, "bot", {"too fine"});
  expect_input_error([&] { (void)rasterize(map, GridSpec{0, 0, 0.0, 4}); }, "room.json", {"resolution"});
  expect_input_error([&] { (void)rasterize(map, GridSpec{0, 0, 1.0, 20}); }, "room.json", {"log2_side"});
  const Robot big = Robot::from_footprint("big.json", {{0, 0}, {40, 0}, {40, 20}, {0, 20}});
  expect_input_error([&] { check_robot_fits(big, map); }, "big.json", {"footprint", "cannot fit", "room"});
}

// Random corruption of valid files: the loaders either succeed or throw InputError.
TEST(geometry_malformed, FuzzedFilesNeverCrash) {
  TempDir dir;
  std::mt19937 rng(20240607);
  const std::vector<std::pair<std::string, std::string>> seeds = {
      {"f.json",
       R"({"format": "mvnplan-map/1", "name": "m", "bounds": [0, 0, 4, 3], "obstacles": [[[0, 0], [1, 0], [1, 1]], [[2, 2], [3, 2], [3, 3], [2, 3]]]})"},
      {"f.map", "type octile\nheight 3\nwidth 4\nmap\n..@.\n.@@.\n....\n"},
      {"f.pgm", test::pgm_p5(4, 3, {0, 10, 255, 205, 1, 2, 3, 4, 5, 6, 7, 8})},
      {"g.pgm", test::pgm_p2(4, 3, {0, 10, 255, 205, 1, 2, 3, 4, 5, 6, 7, 8})},
      {"f.png", test::png_image(4, 3, 2, 8, std::vector<int>(36, 100))},
  };
  int accepted = 0;
  int refused = 0;
  for (int iter = 0; iter < 300; ++iter) {
    const auto& [name, seed] = seeds[static_cast<std::size_t>(iter) % seeds.size()];
    std::string bytes = seed;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits && !bytes.empty(); ++e) {
      const std::size_t pos = rng() % bytes.size();
      switch (rng() % 4) {
        case 0:
          bytes[pos] = static_cast<char>(rng() % 256);
          break;
        case 1:
          bytes.erase(pos, 1 + rng() % 8);
          break;
        case 2:
          bytes.insert(pos, 1, "0123456789-.e[]{},\"@\n "[rng() % 22]);
          break;
        default:
          bytes.resize(pos);
          break;
      }
    }
    const std::string ext = std::filesystem::path(name).extension().string();
    try {
      if (ext == ".pgm" || ext == ".png") {
        dir.write(name, bytes);
        (void)Map::load(dir.write("y.yaml", test::ros_yaml(name, 0.1, "[0, 0, 0]", 0, 0.65, 0.196)));
      } else {
        (void)Map::load(dir.write(name, bytes));
      }
      ++accepted;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
      ++refused;
    }
  }
  EXPECT_GT(refused, 50);
  EXPECT_GT(accepted, 5);
}

}  // namespace
}  // namespace mvnplan::geometry
