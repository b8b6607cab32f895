// The OMPL baselines on the apartment with the wheelchair: paths pass the exact checker and the
// independent one (tools/check_path.py), the lower bound holds, runs are reproducible and isolated.
// Fixed seeds, short time limits.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "mvnplan/baselines/baselines.hpp"
#include "mvnplan/baselines/lower_bound.hpp"
#include "mvnplan/geometry/geometry.hpp"
#include "mvnplan/validation/exact.hpp"

namespace mvnplan::baselines {
namespace {

namespace fs = std::filesystem;
using geometry::Pose;
constexpr double kPi = std::numbers::pi;
const std::string kMap = MVNPLAN_SOURCE_DIR "/data/apartment.json";
const std::string kRobot = MVNPLAN_SOURCE_DIR "/data/wheelchair.json";

struct Query {
  const char* name;
  Pose start;
  Pose goal;
};

// Open space in one room to open space in another (the footprint is clear of everything at both
// ends; the doors are 0.95 to 1.10 m wide for a 0.66 m wide chair).
const std::vector<Query> kQueries = {
    {"kitchen-living", {1.2, 1.6, 0.0}, {9.5, 4.0, kPi / 2}},
    {"bedroom-living", {3.5, 5.8, 0.0}, {6.5, 7.8, 0.0}},
    {"kitchen-bedroom", {1.0, 3.5, kPi / 2}, {3.8, 5.6, 0.0}},
};

class Apartment : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    map_ = new geometry::Map(geometry::Map::load(kMap));
    robot_ = new geometry::Robot(geometry::Robot::load(kRobot));
    world_ = new BaselineWorld(*map_, *robot_);
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(temp_dir(), ec);
    delete world_;
    delete robot_;
    delete map_;
  }
  static const BaselineWorld& world() { return *world_; }

  static BaselineOptions options(const std::string& space, const std::string& planner, double seconds = 1.0) {
    BaselineOptions o;
    o.space = space;
    o.planner = planner;
    o.time_limit_s = seconds;
    o.seed = 7;
    o.simplify_time_s = 0.2;
    return o;
  }

  static fs::path temp_dir() {
    return fs::temp_directory_path() / ("mvnplan-baselines-" + std::to_string(::getpid()));
  }
  static fs::path temp_file(const std::string& name) {
    fs::create_directories(temp_dir());
    return temp_dir() / name;
  }

 private:
  static geometry::Map* map_;
  static geometry::Robot* robot_;
  static BaselineWorld* world_;
};
geometry::Map* Apartment::map_ = nullptr;
geometry::Robot* Apartment::robot_ = nullptr;
BaselineWorld* Apartment::world_ = nullptr;

std::string pose_arg(const Pose& p) {
  std::ostringstream s;
  s.precision(17);
  s << p.x << "," << p.y << "," << p.theta;
  return s.str();
}

void expect_consistent(const BaselineResult& r) {
  EXPECT_FALSE(std::isnan(r.time_to_first_s));
  EXPECT_LE(r.time_to_first_s, r.time_total_s + 1e-9);
  EXPECT_GT(r.length_m, 0);
  ASSERT_FALSE(r.progress.empty());
  for (size_t i = 1; i < r.progress.size(); ++i) {
    EXPECT_GE(r.progress[i].first, r.progress[i - 1].first);
    EXPECT_LT(r.progress[i].second, r.progress[i - 1].second);
  }
  EXPECT_LE(r.cost, r.progress.back().second + 1e-9);  // simplification never makes it worse
  EXPECT_GT(r.checks.poses, 0U);
}

TEST_F(Apartment, TurnInPlaceRRTConnectPassesBothCheckers) {
  for (const Query& q : kQueries) {
    SCOPED_TRACE(q.name);
    const BaselineResult r = plan_ompl(world(), q.start, q.goal, options("turn_in_place", "RRTConnect"));
    ASSERT_EQ(r.status, "solved") << r.detail;
    ASSERT_TRUE(r.success()) << r.check_problem;
    expect_consistent(r);
    EXPECT_EQ(r.cusps, 0);
    // Our exact checker, again, and the numbers it measures.
    const validation::PathReport report = validation::check_path(world().exact(), r.poses);
    ASSERT_TRUE(report.valid) << report.problem;
    EXPECT_NEAR(report.length_m, r.length_m, 1e-9);
    EXPECT_NEAR(report.rotation_rad, r.turned_rad, 1e-9);
    EXPECT_EQ(report.rotations, r.rotations);
    // The independent checker (Shapely), on the CONTRACT.md path file.
    const fs::path file = temp_file(std::string(q.name) + ".json");
    std::ofstream(file) << contract_path_json(r);
    const std::string cmd = std::string(MVNPLAN_CHECKER) + " --map " + kMap +
                            " --robot " + kRobot + " --path " + file.string() + " --start " +
                            pose_arg(q.start) + " --goal " + pose_arg(q.goal) + " > " + file.string() +
                            ".out 2>&1";
    const int status = std::system(cmd.c_str());
    std::ifstream out(file.string() + ".out");
    const std::string verdict((std::istreambuf_iterator<char>(out)), std::istreambuf_iterator<char>());
    EXPECT_EQ(status, 0) << verdict;
    EXPECT_NE(verdict.find("\"valid\": true"), std::string::npos) << verdict;
  }
}

TEST_F(Apartment, ReedsSheppRRTConnectIsValidExact) {
  for (const Query& q : kQueries) {
    SCOPED_TRACE(q.name);
    const BaselineResult r = plan_ompl(world(), q.start, q.goal, options("reeds_shepp", "RRTConnect"));
    ASSERT_EQ(r.status, "solved") << r.detail;
    ASSERT_TRUE(r.valid_exact) << r.check_problem;
    expect_consistent(r);
    // Dense samples: from the start to the goal, steps no longer than the post-check step.
    ASSERT_GE(r.poses.size(), 2U);
    EXPECT_EQ(r.poses.front().x, q.start.x);
    EXPECT_NEAR(r.poses.back().x, q.goal.x, 1e-9);
    EXPECT_NEAR(r.poses.back().y, q.goal.y, 1e-9);
    for (size_t i = 1; i < r.poses.size(); ++i) {
      ASSERT_LE(std::hypot(r.poses[i].x - r.poses[i - 1].x, r.poses[i].y - r.poses[i - 1].y), 0.02 + 1e-9);
    }
    EXPECT_LE(r.reverse_m, r.length_m);
    if (r.cusps == 0) {
      EXPECT_EQ(r.reverse_m, 0);
    }
  }
}

TEST_F(Apartment, DiscreteMotionChecksArePostChecked) {
  // OMPL's own discrete motion check: the post-check reports what it missed; never a crash, and
  // valid_exact agrees with re-checking the dense samples.
  for (const Query& q : kQueries) {
    BaselineOptions o = options("reeds_shepp", "RRTConnect");
    o.motion_check = "discrete";
    o.motion_resolution = 0.05;
    const BaselineResult r = plan_ompl(world(), q.start, q.goal, o);
    ASSERT_TRUE(r.solved) << r.status;
    bool valid = true;
    for (size_t i = 0; i + 1 < r.poses.size(); ++i)
      valid &= world().checker().inflated().step_free(r.poses[i], r.poses[i + 1]);
    EXPECT_EQ(valid, r.valid_exact) << q.name;
  }
}

TEST_F(Apartment, LowerBoundIsBelowEveryPath) {
  ASSERT_TRUE(lower_bound_applies(world().robot(), world().grid().spec));
  for (const Query& q : kQueries) {
    const double bound = grid_lower_bound(world().grid(), q.start, q.goal);
    EXPECT_GT(bound, std::hypot(q.goal.x - q.start.x, q.goal.y - q.start.y) - 1e-9);
    for (const char* space : {"turn_in_place", "reeds_shepp", "dubins"}) {
      const BaselineResult r = plan_ompl(world(), q.start, q.goal, options(space, "RRTConnect", 0.5));
      if (!r.success()) continue;
      EXPECT_LE(bound, r.length_m + 1e-9) << q.name << " " << space;
      EXPECT_LE(r.length_m, r.length_raw_m + 1e-9);
    }
  }
}

TEST_F(Apartment, LowerBoundIsTheStraightLineInFreeSpace) {
  // Across the living room, clear of the tables: the straight drive is the shortest path.
  const Pose start{6.0, 3.5, 0.0}, goal{9.0, 3.5, 0.0};
  EXPECT_NEAR(grid_lower_bound(world().grid(), start, goal), 3.0, 1e-12);
  const BaselineResult r = plan_ompl(world(), start, goal, options("turn_in_place", "RRTConnect"));
  ASSERT_TRUE(r.success()) << r.status << " " << r.check_problem;
  EXPECT_GE(r.length_m, 3.0 - 1e-9);
}

TEST_F(Apartment, SameSeedSamePath) {
  const Query& q = kQueries[0];
  for (const char* space : {"turn_in_place", "reeds_shepp"}) {
    const BaselineResult a = plan_ompl(world(), q.start, q.goal, options(space, "RRTConnect"));
    const BaselineResult b = plan_ompl(world(), q.start, q.goal, options(space, "RRTConnect"));
    const BaselineResult c = plan_ompl_isolated(world(), q.start, q.goal, options(space, "RRTConnect"));
    ASSERT_TRUE(a.success() && b.success() && c.success()) << space;
    ASSERT_EQ(a.poses.size(), b.poses.size()) << space;
    ASSERT_EQ(a.poses.size(), c.poses.size()) << space;
    for (size_t i = 0; i < a.poses.size(); ++i) {
      EXPECT_EQ(a.poses[i], b.poses[i]);
      EXPECT_EQ(a.poses[i], c.poses[i]);
    }
    EXPECT_EQ(a.length_m, c.length_m);
  }
}

TEST_F(Apartment, IsolatedRunsReturnNormalResults) {
  const Query& q = kQueries[1];
  const BaselineResult r =
      plan_ompl_isolated(world(), q.start, q.goal, options("turn_in_place", "RRTConnect"));
  EXPECT_EQ(r.status, "solved");
  EXPECT_TRUE(r.success());
  EXPECT_EQ(r.space, "turn_in_place");
  EXPECT_GT(r.poses.size(), 2U);
  // An unknown planner parameter is refused inside the child: status "error".
  BaselineOptions o = options("turn_in_place", "RRTConnect");
  o.params["no_such_parameter"] = "1";
  const BaselineResult e = plan_ompl_isolated(world(), q.start, q.goal, o);
  EXPECT_EQ(e.status, "error");
  EXPECT_NE(e.detail.find("no_such_parameter"), std::string::npos) << e.detail;
}

TEST_F(Apartment, TheFivePlannersRunInEverySpace) {
  // Each planner by name, isolated, briefly: Dubins may crash inside OMPL (then "crashed"), the
  // others must not; whatever is reported as a success is exactly valid.
  const Query& q = kQueries[1];
  for (const char* space : {"turn_in_place", "reeds_shepp", "dubins"}) {
    for (const char* planner : {"RRTConnect", "RRTstar", "BITstar", "PRMstar", "BFMT"}) {
      SCOPED_TRACE(std::string(space) + " " + planner);
      BaselineOptions o = options(space, planner, 0.3);
      o.simplify_time_s = 0.05;
      const BaselineResult r = plan_ompl_isolated(world(), q.start, q.goal, o, {.margin_s = 5});
      EXPECT_EQ(r.planner, planner);
      if (std::string(space) != "dubins") {
        EXPECT_NE(r.status, "crashed") << r.detail;
        EXPECT_NE(r.status, "timeout");
      }
      // Planners that use roadmap or reverse-tree edges backwards cannot promise valid paths in
      // the asymmetric spaces (docs/baselines.md "Planners"); every other exact path is valid.
      const std::string s = space, p = planner;
      const bool backwards =
          (s == "dubins" && (p == "PRMstar" || p == "BFMT")) || (s == "turn_in_place" && p == "BFMT");
      if (r.exact && !backwards) {
        EXPECT_TRUE(r.valid_exact) << r.check_problem;
      }
      if (r.success()) {
        EXPECT_GE(r.length_m, grid_lower_bound(world().grid(), q.start, q.goal) - 1e-9);
      }
    }
  }
}

TEST_F(Apartment, RRTstarReportsProgress) {
  const Query& q = kQueries[0];
  const BaselineResult r = plan_ompl(world(), q.start, q.goal, options("reeds_shepp", "RRTstar", 0.5));
  ASSERT_TRUE(r.success()) << r.status << " " << r.check_problem;
  expect_consistent(r);
  EXPECT_GE(r.time_total_s, 0.5);  // an optimising planner uses its whole time
  EXPECT_LT(r.time_to_first_s, r.time_total_s);
}

TEST_F(Apartment, OutcomesAndMisuse) {
  const Query& q = kQueries[0];
  const Pose in_wall{5.06, 4.0, 0.0};
  EXPECT_EQ(plan_ompl(world(), in_wall, q.goal, options("turn_in_place", "RRTConnect")).status,
            "invalid_start");
  EXPECT_EQ(plan_ompl(world(), q.start, in_wall, options("turn_in_place", "RRTConnect")).status,
            "invalid_goal");
  const auto expect_input_error = [&](const BaselineOptions& o, const std::string& place) {
    try {
      (void)plan_ompl(world(), q.start, q.goal, o);
      ADD_FAILURE() << "expected InputError for " << place;
    } catch (const geometry::InputError& e) {
      EXPECT_EQ(e.place(), place) << e.what();
    }
  };
  BaselineOptions o = options("turn_in_place", "RRTConnect");
  o.planner = "NoSuchPlanner";
  expect_input_error(o, "planner");
  o = options("flying", "RRTConnect");
  expect_input_error(o, "space");
  o = options("reeds_shepp", "RRTConnect");
  o.seed = 0;
  expect_input_error(o, "seed");
  o = options("reeds_shepp", "RRTConnect");
  o.params["range"] = "not a number";
  expect_input_error(o, "params.range");
  o = options("reeds_shepp", "RRTConnect");
  o.params["range"] = "0.5";  // a real parameter is accepted
  EXPECT_TRUE(plan_ompl(world(), q.start, q.goal, o).success());
  const BaselineResult rs = plan_ompl(world(), q.start, q.goal, options("reeds_shepp", "RRTConnect"));
  EXPECT_THROW((void)contract_path_json(rs), std::invalid_argument);
}

}  // namespace
}  // namespace mvnplan::baselines
