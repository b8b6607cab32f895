// `mvnplan plan --planner mvn-robust` end to end: the file carries `uncertainty` and
// `relocalize` (CONTRACT.md), `mvnplan validate` accepts the path, `mvnplan simulate` (2000 runs)
// and the independent checker (`tools/check_path.py --mc`, fewer runs: it is slower) confirm the
// claim: the lower end of their 95 % Wilson interval reaches the claim minus a stated tolerance
// (their own "holds" only asks the upper end to reach it, which a path below the claim passes);
// bad input exits 2 with one line.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

namespace {

const std::string kBin = MVNPLAN_BINARY_DIR "/app/mvnplan";
const std::string kData = MVNPLAN_SOURCE_DIR "/data";

struct Outcome {
  int status;
  std::string out;
};

/// A folder of this process's own: ctest runs the tests of this file in parallel processes.
std::string scratch() {
  static const std::string dir = [] {
    const std::string d = testing::TempDir() + "/mvnplan-robust-cli-" + std::to_string(::getpid());
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

Outcome run(const std::string& command) {
  const std::string file = scratch() + "/robust_cli_out.txt";
  const int raw = std::system((command + " > " + file + " 2>&1").c_str());
  std::ifstream in(file);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, text};
}

nlohmann::json json_tail(const std::string& text) { return nlohmann::json::parse(text.substr(text.find('{'))); }

// The lower 95 % bound must reach claim - tolerance: 0.01 at 2000 runs (under a 0.9 claim a path
// whose true rate is 0.887 passes with probability 0.8 %, one at 0.92 with 99.6 %), 0.03 at the
// checker's 300 runs (0.887 passes with 12 %, 0.95 with 99.9 %: 300 runs tell less apart).
constexpr double kTolerance2000 = 0.01, kTolerance300 = 0.03;

TEST(RobustCli, PlanValidateSimulateVerify) {
  const std::string path = scratch() + "/robust_cli_path.json";
  const std::string common = " --map " + kData + "/apartment.json --robot " + kData + "/wheelchair.json";
  const Outcome plan = run(kBin + " plan" + common + " --start 2,2,90deg --goal 10.5,4.5,90deg --planner mvn-robust " +
                       "--probability 0.9 --out " + path + " --svg " + scratch() + "/robust_cli.svg");
  ASSERT_EQ(plan.status, 0) << plan.out;
  std::ifstream in(path);
  const auto doc = nlohmann::json::parse(in);
  ASSERT_EQ(doc["status"], "solved");
  ASSERT_TRUE(doc.contains("uncertainty"));
  ASSERT_TRUE(doc.contains("relocalize"));
  const double claim = doc["uncertainty"]["probability"];
  EXPECT_GT(claim, 0.0);
  EXPECT_EQ(doc["relocalize"].front(), 0);
  EXPECT_EQ(doc["relocalize"].back(), doc["poses"].size() - 1);
  EXPECT_EQ(doc["stats"]["planner"], "mvn-robust");
  EXPECT_TRUE(doc["stats"]["robust"].contains("certificate"));

  const Outcome validate = run(kBin + " validate" + common + " --path " + path);
  EXPECT_EQ(validate.status, 0) << validate.out;
  const Outcome simulate = run(kBin + " simulate" + common + " --path " + path + " --runs 2000 --seed 31");
  ASSERT_EQ(simulate.status, 0) << simulate.out;
  const auto sim = json_tail(simulate.out);
  EXPECT_GE(sim["wilson95"][0].get<double>(), claim - kTolerance2000) << simulate.out;

  // The independent checker (Shapely), 300 runs: a claim above the truth would show.
  if (std::system("/usr/bin/python3 -c 'import shapely, numpy' > /dev/null 2>&1") != 0) GTEST_SKIP() << "no shapely";
  const Outcome verify = run("/usr/bin/python3 " MVNPLAN_CHECKER + common + " --path " + path +
                         " --mc 300 --seed 5");
  EXPECT_EQ(verify.status, 0) << verify.out;
  const auto v = json_tail(verify.out);
  EXPECT_TRUE(v["valid"].get<bool>()) << verify.out;
  EXPECT_GE(v["monte_carlo"]["wilson95"][0].get<double>(), claim - kTolerance300) << verify.out;
}

// More queries (the wheelchair's own noise): both exact checkers accept each robust path, and
// `mvnplan simulate` (2000 runs) holds its claim.
TEST(RobustCli, MoreQueriesBothCheckers) {
  const std::string common = " --map " + kData + "/apartment.json --robot " + kData + "/wheelchair.json";
  const bool shapely = std::system("/usr/bin/python3 -c 'import shapely, numpy' > /dev/null 2>&1") == 0;
  const char* queries[][2] = {{"1.5,3.5,0", "10.5,4.5,1.5707963267948966"}, {"3.5,1.5,0", "8.5,7.5,1.5707963267948966"}, {"6,7.5,0", "2,1.8,3.141592653589793"}};
  int index = 0;
  for (const auto& q : queries) {
    const std::string path = scratch() + "/robust_cli_q" + std::to_string(index++) + ".json";
    const Outcome plan = run(kBin + " plan" + common + " --start " + q[0] + " --goal " + q[1] +
                             " --planner mvn-robust --out " + path);
    if (plan.status == 3) continue;  // no path: nothing to check
    ASSERT_EQ(plan.status, 0) << plan.out;
    const Outcome validate = run(kBin + " validate" + common + " --path " + path);
    EXPECT_EQ(validate.status, 0) << q[0] << " -> " << q[1] << ": " << validate.out;
    const Outcome simulate = run(kBin + " simulate" + common + " --path " + path + " --runs 2000 --seed 11");
    ASSERT_EQ(simulate.status, 0) << simulate.out;
    std::ifstream doc_in(path);
    const double claim = nlohmann::json::parse(doc_in)["uncertainty"]["probability"];
    EXPECT_GE(json_tail(simulate.out)["wilson95"][0].get<double>(), claim - kTolerance2000)
        << q[0] << " -> " << q[1] << ": " << simulate.out;
    if (!shapely) continue;
    const Outcome verify = run("/usr/bin/python3 " MVNPLAN_CHECKER + common + " --path " +
                               path + " --start " + q[0] + " --goal " + q[1]);
    EXPECT_EQ(verify.status, 0) << q[0] << " -> " << q[1] << ": " << verify.out;
  }
}

TEST(RobustCli, BadProbabilityExits2) {
  const Outcome r = run(kBin + " plan --map " + kData + "/apartment.json --robot " + kData +
                    "/wheelchair.json --start 2,2,0 --goal 10,4,0 --planner mvn-robust --probability 1.5 --out " +
                    scratch() + "/never.json");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("--probability"), std::string::npos) << r.out;
  const Outcome p = run(kBin + " plan --map " + kData + "/apartment.json --robot " + kData +
                    "/wheelchair.json --start 2,2,0 --goal 10,4,0 --planner mvn-robust --param certificate_runs=5 --out " +
                    scratch() + "/never.json");
  EXPECT_EQ(p.status, 2);
}

}  // namespace
