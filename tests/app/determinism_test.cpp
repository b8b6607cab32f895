// Determinism: the same inputs and seed give byte-identical outputs (docs/errors.md
// "Determinism"). Path files are compared with --reproducible (no wall-clock times); without
// it the files may differ only in their "_ms" statistics.
#include <gtest/gtest.h>

#include "../common/files.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using namespace mvnplan::testing_files;
const std::string kData = MVNPLAN_SOURCE_DIR "/data";
const std::string kMaps = MVNPLAN_MAPS_DIR;

fs::path temp_dir() {
  static const fs::path dir = process_dir("mvnplan-determinism-");
  return dir;
}

// prefix + k + ext, appended piece by piece (GCC 12 misreports '"p" + to_string(k)', -Wrestrict).
std::string numbered(const std::string& prefix, int k, const std::string& ext) {
  std::string s = prefix;
  s.append(std::to_string(k));
  s.append(ext);
  return s;
}

struct Outcome {
  int status = -1;
  std::string out;
};

Outcome run(const std::string& args) {
  const fs::path out = temp_dir() / "stdout.txt";
  const std::string cmd = kBinary + " " + args + " >" + out.string() + " 2>&1 </dev/null";
  const int raw = std::system(cmd.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw), slurp(out)};
}

nlohmann::json strip_ms(nlohmann::json j) {
  if (j.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& item : j) out.push_back(strip_ms(item));
    return out;
  }
  if (!j.is_object()) return j;
  nlohmann::json out = nlohmann::json::object();
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    if (k.size() >= 3 && k.compare(k.size() - 3, 3, "_ms") == 0) continue;
    out[k] = strip_ms(*it);
  }
  return out;
}

struct Query {
  std::string map, robot, start, goal, extra;
};

std::vector<Query> queries() {
  std::vector<Query> q = {
      {kData + "/apartment.json", kData + "/wheelchair.json", "1.5,3.5,0", "3.5,7,180deg", "--angles 32"},
      {kData + "/apartment.json", kData + "/wheelchair.json", "1.5,3.5,0", "10,2,90deg", "--angles 16 --shortcut"},
  };
  const std::string depot = kMaps + "/nav2/depot.yaml";
  if (fs::exists(depot)) q.push_back({depot, kData + "/wheelchair.json", "", "", ""});
  return q;
}

TEST(Determinism, ReproduciblePlanFilesAreByteIdentical) {
  for (const std::string planner : {"mvn", "mvn-holonomic", "mvn-robust"}) {
    for (const Query& q : queries()) {
      if (q.start.empty()) continue;  // the depot map is used by the cspace test
      SCOPED_TRACE(planner + " " + q.start + " -> " + q.goal + " " + q.extra);
      std::string files[2], svgs[2], plain[2];
      for (int k = 0; k < 2; ++k) {
        const fs::path out = temp_dir() / numbered("p", k, ".json");
        const fs::path svg = temp_dir() / numbered("p", k, ".svg");
        const fs::path timed = temp_dir() / numbered("t", k, ".json");
        const std::string common = "plan --map " + q.map + " --robot " + q.robot + " --start " + q.start + " --goal " +
                                   q.goal + " --planner " + planner + " " + q.extra;
        const Outcome r = run(common + " --reproducible --out " + out.string() + " --svg " + svg.string());
        ASSERT_EQ(r.status, 0) << r.out;
        const Outcome t = run(common + " --out " + timed.string());
        ASSERT_EQ(t.status, 0) << t.out;
        files[k] = slurp(out);
        svgs[k] = slurp(svg);
        plain[k] = slurp(timed);
      }
      EXPECT_EQ(files[0], files[1]);
      EXPECT_EQ(files[0].find("_ms\""), std::string::npos) << "a timing is left in the reproducible file";
      // Without --reproducible, only the wall-clock entries may differ.
      const auto a = nlohmann::json::parse(plain[0]), b = nlohmann::json::parse(plain[1]);
      EXPECT_TRUE(a["stats"].contains("time_ms"));
      EXPECT_EQ(strip_ms(a), strip_ms(b));
      EXPECT_EQ(strip_ms(a), nlohmann::json::parse(files[0]));
      // The picture too (its caption leaves the times out under --reproducible).
      EXPECT_EQ(svgs[0], svgs[1]);
    }
  }
}

TEST(Determinism, CspaceDumpsAreByteIdentical) {
  for (const Query& q : queries()) {
    SCOPED_TRACE(q.map);
    std::string dumps[2], stats[2];
    for (int k = 0; k < 2; ++k) {
      const fs::path dump = temp_dir() / numbered("d", k, ".json");
      const Outcome r = run("cspace --map " + q.map + " --robot " + q.robot + " --angles 16 --dump " + dump.string());
      ASSERT_EQ(r.status, 0) << r.out;
      dumps[k] = slurp(dump);
      stats[k] = r.out;
    }
    EXPECT_EQ(dumps[0], dumps[1]);
    EXPECT_GT(dumps[0].size(), 100U);
    auto a = strip_ms(nlohmann::json::parse(stats[0])), b = strip_ms(nlohmann::json::parse(stats[1]));
    a.erase("time_ms");
    b.erase("time_ms");
    a.erase("peak_memory_mib");
    b.erase("peak_memory_mib");
    EXPECT_EQ(a, b);
  }
}

TEST(Determinism, SimulateWithTheSameSeedGivesTheSameReport) {
  const fs::path path = temp_dir() / "sim.json";
  const Outcome planned = run("plan --map " + kData + "/apartment.json --robot " + kData +
                              "/wheelchair.json --start 1.5,3.5,0 --goal 3.5,7,180deg --angles 32 --out " + path.string());
  ASSERT_EQ(planned.status, 0) << planned.out;
  const std::string args = "simulate --map " + kData + "/apartment.json --robot " + kData + "/wheelchair.json --path " +
                           path.string() + " --runs 300";
  const Outcome a = run(args + " --seed 7"), b = run(args + " --seed 7"), c = run(args + " --seed 8");
  ASSERT_EQ(a.status, 0) << a.out;
  EXPECT_EQ(a.out, b.out);
  // A different seed draws different executions (the report names its seed, at least).
  EXPECT_NE(a.out, c.out);
}

}  // namespace
