// The mvnplan program as a user runs it: outputs, formats, and bad input (exit 2, one line on
// stderr naming the file and the problem, no output file).
#include <gtest/gtest.h>

#include <algorithm>

#include "../common/files.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace {

namespace fs = std::filesystem;
using namespace mvnplan::testing_files;
const std::string kData = MVNPLAN_SOURCE_DIR "/data";
const std::string kChecker = MVNPLAN_CHECKER;  // the project's independent checker (tools/)

struct Outcome {
  int status = -1;
  std::string out, err;
};

fs::path temp_dir() {
  static const fs::path dir = process_dir("mvnplan-cli-test-");
  return dir;
}

Outcome run(const std::string& args) {
  const fs::path out = temp_dir() / "stdout.txt", err = temp_dir() / "stderr.txt";
  const std::string cmd = kBinary + " " + args + " >" + out.string() + " 2>" + err.string() + " </dev/null";
  const int raw = std::system(cmd.c_str());
  Outcome r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST(Cli, CspaceStatisticsAndDump) {
  const fs::path dump = temp_dir() / "free.json";
  const Outcome r = run("cspace --map " + kData + "/apartment.json --robot " + kData + "/wheelchair.json --angles 16 --dump " +
                    dump.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto stats = nlohmann::json::parse(r.out);
  EXPECT_EQ(stats["format"], "mvnplan-cspace-stats/1");
  EXPECT_EQ(stats["sectors"], 16);
  EXPECT_GT(stats["codes"]["after_fusion"].get<int>(), 0);
  EXPECT_GT(stats["tree_nodes"].get<int>(), stats["codes"]["after_fusion"].get<int>());
  const double fraction = stats["voxels"]["free_fraction"];
  EXPECT_GT(fraction, 0.0);
  EXPECT_LT(fraction, 1.0);
  const auto doc = nlohmann::json::parse(slurp(dump));
  EXPECT_EQ(doc["format"], "mvnplan-cspace/1");
  ASSERT_GE(doc["boxes"].size(), stats["codes"]["after_fusion"].get<size_t>());
  double volume = 0;
  for (const auto& b : doc["boxes"]) {
    ASSERT_EQ(b.size(), 6U);
    EXPECT_LT(b[0].get<double>(), b[1].get<double>());
    EXPECT_LT(b[2].get<double>(), b[3].get<double>());
    EXPECT_LT(b[4].get<double>(), b[5].get<double>());
    EXPECT_GE(b[4].get<double>(), -std::numbers::pi);
    EXPECT_LE(b[5].get<double>(), std::numbers::pi);
    EXPECT_GE(b[0].get<double>(), 0.0);
    EXPECT_LE(b[1].get<double>(), 12.0);
    volume += (b[1].get<double>() - b[0].get<double>()) * (b[3].get<double>() - b[2].get<double>()) *
              (b[5].get<double>() - b[4].get<double>());
  }
  const double total = std::pow(stats["grid"]["side"].get<double>() * stats["grid"]["resolution"].get<double>(), 2) *
                       2 * std::numbers::pi;
  EXPECT_NEAR(volume / total, fraction, 1e-9);
}

// Configurations sampled from the dump's boxes, each checked by the independent Shapely
// checker as a tiny rotation in place (it checks the footprint along the rotation).
TEST(Cli, DumpedBoxesAreFreeForTheIndependentChecker) {
  const fs::path dump = temp_dir() / "free16.json";
  ASSERT_EQ(run("cspace --map " + kData + "/apartment.json --robot " + kData + "/wheelchair.json --angles 16 --dump " +
                dump.string()).status, 0);
  const auto doc = nlohmann::json::parse(slurp(dump));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 25; ++k) {
    const auto& b = doc["boxes"][rng() % doc["boxes"].size()];
    const double x = b[0].get<double>() + u(rng) * (b[1].get<double>() - b[0].get<double>());
    const double y = b[2].get<double>() + u(rng) * (b[3].get<double>() - b[2].get<double>());
    const double t0 = b[4].get<double>(), t1 = b[5].get<double>();
    const double t = t0 + u(rng) * (t1 - t0);
    const double dt = std::min(1e-3, t1 - t);
    nlohmann::json path = {{"format", "mvnplan-path/1"}, {"status", "solved"}, {"poses", {{x, y, t}, {x, y, t + dt}}}};
    const fs::path p = temp_dir() / "probe.json";
    write(p, path.dump());
    const std::string cmd = kChecker + " --map " + kData + "/apartment.json --robot " + kData +
                            "/wheelchair.json --path " + p.string() + " > " + (temp_dir() / "verify.txt").string();
    const int raw = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(raw));
    EXPECT_EQ(WEXITSTATUS(raw), 0) << "configuration " << x << ", " << y << ", " << t << ": "
                                   << slurp(temp_dir() / "verify.txt");
  }
}

TEST(Cli, PaperConstructionAgreesWithDilation) {
  const std::string common = "cspace --map " + kData + "/apartment.json --robot " + kData + "/wheelchair.json --angles 16";
  const Outcome a = run(common + " --construction dilation");
  const Outcome b = run(common + " --construction paper");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja["voxels"]["free"], jb["voxels"]["free"]);
  EXPECT_EQ(ja["codes"]["after_fusion"], jb["codes"]["after_fusion"]);
  EXPECT_GT(jb["paper"]["track_boxes"].get<int>(), 0);
  // Section 6.2 steps 4-6 run on codes, and the statistics say so.
  for (const char* step : {"contour", "track", "complement", "fusion"}) {
    EXPECT_EQ(jb["steps"][step]["method"], "codes") << step;
    EXPECT_GE(jb["steps"][step]["wall_ms"].get<double>(), 0.0) << step;
  }
  EXPECT_EQ(jb["steps"]["fusion"]["codes"], jb["codes"]["after_fusion"]);
  EXPECT_EQ(ja["steps"]["dilation"]["method"], "bitmap");
}

TEST(Cli, OracleFindsNoViolation) {
  const Outcome r = run("cspace --map " + kData + "/apartment.json --robot " + kData + "/wheelchair.json --angles 8 --resolution 0.1 --check");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["oracle"]["violations"], 0);
  EXPECT_EQ(j["oracle"]["codes_checked"], j["oracle"]["codes"]);
}

TEST(Cli, DemoWritesItsOutputs) {
  const fs::path out = temp_dir() / "demo";
  const Outcome r = run("demo --data " + kData + " --out-dir " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("MVN codes"), std::string::npos);
  for (const char* f : {"demo_free_codes.svg", "demo_cspace.json", "demo_cspace_sector0.svg"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
    EXPECT_GT(fs::file_size(out / f), 100U) << f;
  }
}

struct BadCase {
  std::string name;
  std::string args;
  std::string must_mention;
};

TEST(Cli, BadInputGivesOneLineAndExitTwoAndNoOutput) {
  const fs::path dir = temp_dir();
  write(dir / "broken.json", "{\"format\": \"mvnplan-map/1\", \"bounds\": [0, 0, 1");
  write(dir / "empty.json", "");
  write(dir / "wrongformat.json", "{\"format\": \"something/1\", \"bounds\": [0, 0, 1, 1], \"obstacles\": []}");
  write(dir / "bowtie.json",
        "{\"format\": \"mvnplan-map/1\", \"bounds\": [0, 0, 10, 10], \"obstacles\": [[[1,1],[3,3],[3,1],[1,3]]]}");
  write(dir / "concave_robot.json",
        "{\"format\": \"mvnplan-robot/1\", \"footprint\": [[0,0],[1,0],[0.2,0.2],[0,1]]}");
  write(dir / "huge_robot.json",
        "{\"format\": \"mvnplan-robot/1\", \"footprint\": [[-50,-50],[50,-50],[50,50],[-50,50]]}");
  const std::string map = kData + "/apartment.json", robot = kData + "/wheelchair.json";
  const std::vector<BadCase> cases = {
      {"missing map", "cspace --map " + (dir / "nope.json").string() + " --robot " + robot, "nope.json"},
      {"truncated json", "cspace --map " + (dir / "broken.json").string() + " --robot " + robot, "broken.json"},
      {"empty file", "cspace --map " + (dir / "empty.json").string() + " --robot " + robot, "empty.json"},
      {"wrong format tag", "cspace --map " + (dir / "wrongformat.json").string() + " --robot " + robot, "format"},
      {"self-intersecting obstacle", "cspace --map " + (dir / "bowtie.json").string() + " --robot " + robot, "bowtie.json"},
      {"non-convex robot", "cspace --map " + map + " --robot " + (dir / "concave_robot.json").string(), "concave_robot.json"},
      {"robot larger than the map", "cspace --map " + map + " --robot " + (dir / "huge_robot.json").string(), "huge_robot.json"},
      {"three sectors", "cspace --map " + map + " --robot " + robot + " --angles 3", "--angles"},
      {"zero sectors", "cspace --map " + map + " --robot " + robot + " --angles 0", "--angles"},
      {"too many sectors", "cspace --map " + map + " --robot " + robot + " --angles 512", "--angles"},
      {"negative resolution", "cspace --map " + map + " --robot " + robot + " --resolution -0.1", "resolution"},
      {"grid over the cap", "cspace --map " + map + " --robot " + robot + " --resolution 0.0001", "resolution"},
      {"not a number", "cspace --map " + map + " --robot " + robot + " --angles many", "--angles"},
      {"resolution flag", "cspace --map " + map + " --robot " + robot + " --resolution 0", "--resolution"},
      {"memory limit", "cspace --map " + map + " --robot " + robot + " --max-memory 1MiB", "the --max-memory limit"},
      {"unknown option", "cspace --map " + map + " --robot " + robot + " --frobnicate", "frobnicate"},
      {"unknown construction", "cspace --map " + map + " --robot " + robot + " --construction magic", "construction"},
      {"missing robot option", "cspace --map " + map, "robot"},
  };
  for (const auto& c : cases) {
    const fs::path dump = dir / "should_not_exist.json";
    fs::remove(dump);
    const Outcome r = run(c.args + " --dump " + dump.string());
    EXPECT_EQ(r.status, 2) << c.name << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.must_mention), std::string::npos) << c.name << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.name;
    EXPECT_FALSE(fs::exists(dump)) << c.name;
  }
}

// The libraries name values; the command line's message names the flag that gave one.
TEST(Cli, LibraryErrorsNameTheFlag) {
  const fs::path dir = temp_dir();
  const Outcome r = run("bench-report --results " MVNPLAN_SOURCE_DIR "/docs/results/data --out " +
                        (dir / "report").string() + " --verify --checker " + (dir / "none.py").string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("file: the independent checker is not there (--checker FILE)"), std::string::npos) << r.err;
}

}  // namespace

namespace {

// Random rotate/drive paths in the apartment, valid and not: `mvnplan validate` and the
// independent Shapely checker must agree on every one.
TEST(Cli, ValidateAgreesWithTheIndependentChecker) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> ux(1.0, 11.0), uy(1.0, 8.0), ut(-std::numbers::pi, std::numbers::pi),
      ud(0.1, 2.5);
  int valid = 0, invalid = 0;
  for (int k = 0; k < 24; ++k) {
    double x = ux(rng), y = uy(rng), t = ut(rng);
    nlohmann::json poses = nlohmann::json::array();
    poses.push_back({x, y, t});
    for (int step = 0; step < 4; ++step) {
      if (step % 2 == 0) {
        t += ut(rng) / 2;
        t = std::remainder(t, 2 * std::numbers::pi);
      } else {
        const double d = ud(rng) * (k % 2 == 0 ? 0.2 : 1.0);
        x += d * std::cos(t);
        y += d * std::sin(t);
      }
      poses.push_back({x, y, t});
    }
    const nlohmann::json path = {{"format", "mvnplan-path/1"}, {"status", "solved"}, {"poses", poses}};
    const fs::path p = temp_dir() / ("random" + std::to_string(k) + ".json");
    write(p, path.dump());
    const Outcome ours = run("validate --map " + kData + "/apartment.json --robot " + kData + "/wheelchair.json --path " +
                             p.string());
    ASSERT_TRUE(ours.status == 0 || ours.status == 1) << ours.err;
    const std::string cmd = kChecker + " --map " + kData + "/apartment.json --robot " + kData +
                            "/wheelchair.json --path " + p.string() + " > " + (temp_dir() / "verify.txt").string();
    const int raw = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(raw));
    EXPECT_EQ(ours.status, WEXITSTATUS(raw)) << "path " << k << ": ours " << ours.out << " checker "
                                             << slurp(temp_dir() / "verify.txt");
    (ours.status == 0 ? valid : invalid)++;
  }
  EXPECT_GE(valid, 3);
  EXPECT_GE(invalid, 3);
}

TEST(Cli, SimulateIsDeterministicAndBounded) {
  const fs::path p = temp_dir() / "straight.json";
  write(p, R"({"format": "mvnplan-path/1", "status": "solved",
               "poses": [[6.0, 4.0, 0.0], [9.7, 4.0, 0.0], [9.7, 4.0, 1.5707963267948966]]})");
  const std::string args = "simulate --map " + kData + "/apartment.json --robot " + kData + "/wheelchair.json --path " +
                           p.string() + " --runs 300 --seed 7";
  const Outcome a = run(args), b = run(args);
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  const auto j = nlohmann::json::parse(a.out);
  EXPECT_EQ(j["runs"], 300);
  EXPECT_LE(j["wilson95"][0].get<double>(), j["success_rate"].get<double>());
  EXPECT_GE(j["wilson95"][1].get<double>(), j["success_rate"].get<double>());
  // Without noise the nominal (valid) path always succeeds.
  const Outcome quiet = run(args + " --sigma-d 0 --sigma-drift 0 --sigma-rot 0 --initial-sigma 0,0,0");
  ASSERT_EQ(quiet.status, 0) << quiet.err;
  EXPECT_EQ(nlohmann::json::parse(quiet.out)["successes"], 300);
}

}  // namespace

namespace {

TEST(Cli, PlanWritesAPathBothCheckersAccept) {
  for (const char* planner : {"mvn", "mvn-holonomic"}) {
    const fs::path out = temp_dir() / (std::string("plan_") + planner + ".json");
    const fs::path svg = temp_dir() / (std::string("plan_") + planner + ".svg");
    const Outcome r = run("plan --map " + kData + "/apartment.json --robot " + kData +
                          "/wheelchair.json --start 1.5,3.5,0 --goal 3.5,7.0,180deg --planner " + planner + " --out " +
                          out.string() + " --svg " + svg.string() + " --angles 32");
    ASSERT_EQ(r.status, 0) << planner << ": " << r.err;
    const auto path = nlohmann::json::parse(slurp(out));
    EXPECT_EQ(path["format"], "mvnplan-path/1");
    EXPECT_EQ(path["status"], "solved");
    EXPECT_EQ(path["stats"]["planner"], planner);
    EXPECT_GT(fs::file_size(svg), 1000U);
    const auto& poses = path["poses"];
    EXPECT_NEAR(poses.front()[0].get<double>(), 1.5, 1e-9);
    EXPECT_NEAR(poses.back()[1].get<double>(), 7.0, 1e-9);
    const Outcome ours = run("validate --map " + kData + "/apartment.json --robot " + kData + "/wheelchair.json --path " +
                             out.string());
    EXPECT_EQ(ours.status, 0) << ours.out;
    const std::string cmd = kChecker + " --map " + kData + "/apartment.json --robot " + kData +
                            "/wheelchair.json --path " + out.string() +
                            " --start 1.5,3.5,0 --goal 3.5,7.0,3.141592653589793 --goal-tol 1e-6 > " +
                            (temp_dir() / "verify.txt").string();
    const int raw = std::system(cmd.c_str());
    EXPECT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0) << slurp(temp_dir() / "verify.txt");
  }
}

// Every planner of the registry is reached by `plan --planner`: OMPL's turn-in-place planner
// writes a CONTRACT path both checkers accept; a planner without CONTRACT paths is refused with
// one line and exit status 2, and no file.
TEST(Cli, PlanReachesEveryPlannerOfTheRegistry) {
  const std::string common = "plan --map " + kData + "/apartment.json --robot " + kData +
                             "/wheelchair.json --start 1.5,3.5,0 --goal 3.5,7.0,180deg --time-limit 2 --out ";
  const fs::path out = temp_dir() / "plan_ompl.json";
  const Outcome r = run(common + out.string() + " --planner ompl --param space=turn_in_place --param algorithm=RRTConnect");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto path = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(path["status"], "solved");
  EXPECT_EQ(path["stats"]["planner"], "ompl");
  const Outcome ours = run("validate --map " + kData + "/apartment.json --robot " + kData + "/wheelchair.json --path " +
                           out.string());
  EXPECT_EQ(ours.status, 0) << ours.out;
  const std::string cmd = kChecker + " --map " + kData + "/apartment.json --robot " + kData + "/wheelchair.json --path " +
                          out.string() + " > " + (temp_dir() / "verify_ompl.txt").string();
  const int raw = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0) << slurp(temp_dir() / "verify_ompl.txt");
  const fs::path none = temp_dir() / "plan_bound.json";
  const Outcome bound = run(common + none.string() + " --planner grid-lower-bound");
  EXPECT_EQ(bound.status, 2);
  EXPECT_EQ(std::count(bound.err.begin(), bound.err.end(), '\n'), 1) << bound.err;
  EXPECT_NE(bound.err.find("--planner"), std::string::npos) << bound.err;
  EXPECT_FALSE(fs::exists(none));
}

TEST(Cli, PlanSaysNoPathWithExitThreeOnADisconnectedMap) {
  const fs::path map = temp_dir() / "split.json";
  write(map, R"({"format": "mvnplan-map/1", "name": "split", "bounds": [0, 0, 8, 4],
                 "obstacles": [[[3.9, 0], [4.1, 0], [4.1, 4], [3.9, 4]]]})");
  const fs::path out = temp_dir() / "nopath.json";
  fs::remove(out);
  const Outcome r = run("plan --map " + map.string() + " --robot " + kData +
                        "/wheelchair.json --start 1.5,2,0 --goal 6.5,2,0 --angles 16 --out " + out.string());
  EXPECT_EQ(r.status, 3) << r.err;
  ASSERT_TRUE(fs::exists(out));
  EXPECT_EQ(nlohmann::json::parse(slurp(out))["status"], "no_path");
}

TEST(Cli, PlanRefusesAStartInCollision) {
  const fs::path out = temp_dir() / "refused.json";
  fs::remove(out);
  const Outcome r = run("plan --map " + kData + "/apartment.json --robot " + kData +
                        "/wheelchair.json --start 7.5,5.0,0 --goal 3.5,7.0,180deg --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("--start"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  const Outcome bad = run("plan --map " + kData + "/apartment.json --robot " + kData +
                          "/wheelchair.json --start 1,2 --goal 3.5,7.0,180deg --out " + out.string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--start"), std::string::npos) << bad.err;
  const Outcome unknown = run("plan --map " + kData + "/apartment.json --robot " + kData +
                              "/wheelchair.json --start 1.5,3.5,0 --goal 3.5,7.0,180deg --planner rrt --out " + out.string());
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.err.find("--planner"), std::string::npos) << unknown.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace

namespace {

// A generated flat: a grid of rooms (3 x 2 rooms of 3-4 m), walls 0.1 m thick, every wall
// between neighbouring rooms with one door of 1.0-1.2 m at a random place, so every room is
// reachable by construction (the defaults pass doors of 0.90 m: docs/narrow_passages.md).
struct Flat {
  std::string json;
  std::vector<std::array<double, 2>> room_centres;
};

Flat generate_flat(std::mt19937& rng) {
  std::uniform_real_distribution<double> room(3.0, 4.0), door(1.0, 1.2), where(0.0, 1.0);
  const int nx = 3, ny = 2;
  std::vector<double> xs{0}, ys{0};
  for (int i = 0; i < nx; ++i) xs.push_back(xs.back() + room(rng));
  for (int j = 0; j < ny; ++j) ys.push_back(ys.back() + room(rng));
  nlohmann::json obstacles = nlohmann::json::array();
  const double t = 0.05;  // half wall thickness
  auto rect = [&](double x0, double y0, double x1, double y1) {
    obstacles.push_back({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}});
  };
  // Vertical walls between rooms (i-1, j) and (i, j), each with a door.
  for (int i = 1; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const double y0 = ys[j] + (j > 0 ? t : 0), y1 = ys[j + 1] - (j + 1 < ny ? t : 0);
      const double w = door(rng), d0 = y0 + 0.3 + where(rng) * (y1 - y0 - 0.6 - w);
      rect(xs[i] - t, y0, xs[i] + t, d0);
      rect(xs[i] - t, d0 + w, xs[i] + t, y1);
    }
  }
  for (int j = 1; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const double x0 = xs[i] + (i > 0 ? t : 0), x1 = xs[i + 1] - (i + 1 < nx ? t : 0);
      const double w = door(rng), d0 = x0 + 0.3 + where(rng) * (x1 - x0 - 0.6 - w);
      rect(x0, ys[j] - t, d0, ys[j] + t);
      rect(d0 + w, ys[j] - t, x1, ys[j] + t);
    }
  }
  // Wall crossings.
  for (int i = 1; i < nx; ++i) {
    for (int j = 1; j < ny; ++j) rect(xs[i] - t, ys[j] - t, xs[i] + t, ys[j] + t);
  }
  Flat f;
  f.json = nlohmann::json{{"format", "mvnplan-map/1"}, {"name", "generated-flat"}, {"bounds", {0, 0, xs.back(), ys.back()}},
                          {"obstacles", obstacles}}.dump();
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) f.room_centres.push_back({(xs[i] + xs[i + 1]) / 2, (ys[j] + ys[j + 1]) / 2});
  }
  return f;
}

TEST(Cli, GeneratedFlatsArePlannedAndBothCheckersAccept) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> heading(-std::numbers::pi, std::numbers::pi);
  for (int trial = 0; trial < 3; ++trial) {
    const Flat flat = generate_flat(rng);
    const fs::path map = temp_dir() / ("flat" + std::to_string(trial) + ".json");
    write(map, flat.json);
    // From a room to the farthest room.
    const auto a = flat.room_centres.front(), b = flat.room_centres.back();
    const double ta = heading(rng), tb = heading(rng);
    char start[96], goal[96];
    std::snprintf(start, sizeof start, "%.6f,%.6f,%.6f", a[0], a[1], ta);
    std::snprintf(goal, sizeof goal, "%.6f,%.6f,%.6f", b[0], b[1], tb);
    for (const char* planner : {"mvn", "mvn-holonomic"}) {
      const fs::path out = temp_dir() / ("flat_path_" + std::to_string(trial) + planner + ".json");
      const Outcome r = run("plan --map " + map.string() + " --robot " + kData + "/wheelchair.json --start " + start +
                            " --goal " + goal + " --planner " + planner + " --angles 32 --out " + out.string());
      ASSERT_EQ(r.status, 0) << "flat " << trial << " " << planner << ": " << r.err << r.out;
      const Outcome ours = run("validate --map " + map.string() + " --robot " + kData + "/wheelchair.json --path " +
                               out.string());
      EXPECT_EQ(ours.status, 0) << ours.out;
      const std::string cmd = kChecker + " --map " + map.string() + " --robot " + kData +
                              "/wheelchair.json --path " + out.string() + " --start " + start + " --goal " + goal +
                              " --goal-tol 1e-5 > " + (temp_dir() / "verify.txt").string();
      const int raw = std::system(cmd.c_str());
      EXPECT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0) << slurp(temp_dir() / "verify.txt");
    }
  }
}

}  // namespace

namespace {

// Our Monte Carlo and the independent checker's, on the same path and noise model: the two
// 95 % intervals must overlap (each run uses its own random numbers).
TEST(Cli, SimulateAgreesWithTheIndependentMonteCarlo) {
  const fs::path p = temp_dir() / "noisy.json";
  write(p, R"({"format": "mvnplan-path/1", "status": "solved",
               "poses": [[6.0, 4.0, 0.0], [9.7, 4.0, 0.0], [9.7, 4.0, 1.5707963267948966], [9.7, 5.2, 1.5707963267948966]],
               "uncertainty": {"probability": 0.9, "sigma_d": 0.02, "sigma_drift": 0.0349, "sigma_rot": 0.0349,
                               "initial_sigma": [0.01, 0.01, 0.0175]}})");
  const Outcome ours = run("simulate --map " + kData + "/apartment.json --robot " + kData + "/wheelchair.json --path " +
                           p.string() + " --runs 1000 --seed 3");
  ASSERT_EQ(ours.status, 0) << ours.err;
  const auto j = nlohmann::json::parse(ours.out);
  const std::string cmd = kChecker + " --map " + kData + "/apartment.json --robot " + kData +
                          "/wheelchair.json --path " + p.string() + " --mc 400 --seed 5 > " +
                          (temp_dir() / "verify_mc.txt").string();
  const int raw = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(raw));
  const auto theirs = nlohmann::json::parse(slurp(temp_dir() / "verify_mc.txt"))["monte_carlo"];
  const double lo = j["wilson95"][0], hi = j["wilson95"][1];
  const double tlo = theirs["wilson95"][0], thi = theirs["wilson95"][1];
  EXPECT_LE(lo, thi) << ours.out << slurp(temp_dir() / "verify_mc.txt");
  EXPECT_LE(tlo, hi) << ours.out << slurp(temp_dir() / "verify_mc.txt");
  EXPECT_GT(j["success_rate"].get<double>(), 0.05);
  EXPECT_LT(j["success_rate"].get<double>(), 0.95);
}

}  // namespace

namespace {

// A wall with one door narrower than the wheelchair's 0.66 m: the no-path output says why and
// where, in the summary, the path file and the picture (with a legend for every colour).
TEST(Cli, NoPathSaysWhyAndWhere) {
  const fs::path map = temp_dir() / "narrow_door.json";
  write(map, R"({"format": "mvnplan-map/1", "name": "narrow door", "bounds": [0, 0, 6.4, 4.0], "obstacles": [
               [[3.0, 0], [3.1, 0], [3.1, 1.68], [3.0, 1.68]], [[3.0, 2.32], [3.1, 2.32], [3.1, 4.0], [3.0, 4.0]]]})");
  const fs::path out = temp_dir() / "narrow_path.json", svg = temp_dir() / "narrow_path.svg";
  const Outcome r = run("plan --map " + map.string() + " --robot " + kData + "/wheelchair.json --start 1,2,0 --goal 5,2,0 --out " +
                        out.string() + " --svg " + svg.string());
  ASSERT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.out.find("mvnplan plan: why: incomplete:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("blocked near ("), std::string::npos) << r.out;
  const auto doc = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(doc["status"], "no_path");
  EXPECT_EQ(doc["stats"]["reason"].get<std::string>().rfind("incomplete:", 0), 0U);
  ASSERT_TRUE(doc["stats"]["refinement"].contains("blocked_at"));
  const double y = doc["stats"]["refinement"]["blocked_at"][0][1];
  EXPECT_NEAR(y, 2.0, 0.5);
  const std::string picture = slurp(svg);
  EXPECT_NE(picture.find("id=\"blocked-spots\""), std::string::npos);
  EXPECT_NE(picture.find("why: incomplete"), std::string::npos);
  EXPECT_NE(picture.find("free configurations (CONFIG codes)"), std::string::npos);
  EXPECT_NE(picture.find("tight spot no refinement window crossed"), std::string::npos);
  // No number printed with a stray dot ("10376. ms").
  EXPECT_EQ(r.out.find(". ms"), std::string::npos) << r.out;
  EXPECT_EQ(picture.find(". ms"), std::string::npos);
}

// --time-limit ends the query: exit 3, the path file and the summary say timeout.
TEST(Cli, TimeLimitEndsTheQuery) {
  const fs::path map = temp_dir() / "narrow_door2.json";
  write(map, R"({"format": "mvnplan-map/1", "name": "narrow door", "bounds": [0, 0, 6.4, 4.0], "obstacles": [
               [[3.0, 0], [3.1, 0], [3.1, 1.68], [3.0, 1.68]], [[3.0, 2.32], [3.1, 2.32], [3.1, 4.0], [3.0, 4.0]]]})");
  const fs::path out = temp_dir() / "limited.json";
  const Outcome r = run("plan --map " + map.string() + " --robot " + kData +
                        "/wheelchair.json --start 1,2,0 --goal 5,2,0 --time-limit 0.05 --out " + out.string());
  ASSERT_EQ(r.status, 3) << r.err;
  const auto doc = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(doc["status"], "no_path");
  EXPECT_EQ(doc["stats"]["reason"].get<std::string>().rfind("timeout:", 0), 0U) << doc["stats"]["reason"];
  EXPECT_DOUBLE_EQ(doc["stats"]["time_limit_s"].get<double>(), 0.05);
  EXPECT_NE(r.out.find("why: timeout"), std::string::npos) << r.out;
  // A bad limit is a usage error.
  EXPECT_EQ(run("plan --map " + map.string() + " --robot " + kData +
                "/wheelchair.json --start 1,2,0 --goal 5,2,0 --time-limit -1 --out " + out.string())
                .status,
            2);
}

}  // namespace
