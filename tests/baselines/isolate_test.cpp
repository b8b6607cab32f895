// Fork isolation: a child that aborts, crashes, hangs, throws or exits early is recorded and the
// caller goes on; a normal child's result arrives intact (also when it is large).
#include "mvnplan/baselines/isolate.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <thread>

#include "mvnplan/baselines/baselines.hpp"

namespace mvnplan::baselines {
namespace {

BaselineResult sample_result() {
  BaselineResult r;
  r.space = "reeds_shepp";
  r.planner = "RRTstar";
  r.status = "solved";
  r.detail = "Exact solution \"quoted\"\n second line";
  r.solved = r.exact = r.valid_exact = true;
  r.time_setup_s = 0.001;
  r.time_to_first_s = 0.1 / 3;
  r.time_total_s = 1.0 / 7;
  r.cost = 12.345678901234567;
  r.length_raw_m = 14.0;
  r.length_m = 12.345678901234567;
  r.reverse_m = 0.5;
  r.cusps = 2;
  r.turned_rad = 3.25;
  r.rotations = 4;
  r.ompl_states = 9;
  r.poses = {{1, 2, 3}, {-0.1, 1e-17, -3.141592653589793}};
  r.progress = {{0.01, 20}, {0.5, 12.5}};
  r.checks = {1, 2, 3, 4, 5, 6, 7, 8};
  return r;
}

void expect_same(const BaselineResult& a, const BaselineResult& b) {
  EXPECT_EQ(a.space, b.space);
  EXPECT_EQ(a.planner, b.planner);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.detail, b.detail);
  EXPECT_EQ(a.solved, b.solved);
  EXPECT_EQ(a.exact, b.exact);
  EXPECT_EQ(a.valid_exact, b.valid_exact);
  EXPECT_EQ(a.time_to_first_s, b.time_to_first_s);
  EXPECT_EQ(a.time_total_s, b.time_total_s);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.length_m, b.length_m);
  EXPECT_EQ(a.cusps, b.cusps);
  EXPECT_EQ(a.rotations, b.rotations);
  EXPECT_EQ(a.turned_rad, b.turned_rad);
  ASSERT_EQ(a.poses.size(), b.poses.size());
  for (size_t i = 0; i < a.poses.size(); ++i) EXPECT_EQ(a.poses[i], b.poses[i]);
  EXPECT_EQ(a.progress, b.progress);
  EXPECT_EQ(a.checks.steps_fast, b.checks.steps_fast);
}

TEST(ResultJson, RoundTripsExactly) {
  const BaselineResult r = sample_result();
  expect_same(result_from_json(to_json(r)), r);
}

TEST(ResultJson, NonFiniteNumbersBecomeNaN) {
  BaselineResult r;  // unsolved: NaN lengths and times
  r.status = "no_solution";
  const BaselineResult back = result_from_json(to_json(r));
  EXPECT_TRUE(std::isnan(back.length_m));
  EXPECT_TRUE(std::isnan(back.time_to_first_s));
  EXPECT_THROW((void)result_from_json("{\"space\": 1"), std::runtime_error);
}

TEST(Isolation, ReturnsTheChildsResult) { expect_same(run_isolated(sample_result, 10), sample_result()); }

TEST(Isolation, LargeResultsArriveWhole) {
  BaselineResult big = sample_result();
  big.poses.assign(200000, {1.0 / 3, 2.0 / 3, -1.0 / 7});  // several MB: more than a pipe holds
  const BaselineResult back = run_isolated([&] { return big; }, 20);
  EXPECT_EQ(back.status, "solved");
  ASSERT_EQ(back.poses.size(), big.poses.size());
  EXPECT_EQ(back.poses.back(), big.poses.back());
}

TEST(Isolation, AnAbortIsACrash) {
  const BaselineResult r = run_isolated([]() -> BaselineResult { std::abort(); }, 10);
  EXPECT_EQ(r.status, "crashed");
  EXPECT_NE(r.detail.find("signal 6"), std::string::npos) << r.detail;
  EXPECT_FALSE(r.solved);
}

TEST(Isolation, ASegfaultIsACrash) {
  const BaselineResult r = run_isolated(
      []() -> BaselineResult {
        std::raise(SIGSEGV);
        return {};
      },
      10);
  EXPECT_EQ(r.status, "crashed");
  EXPECT_NE(r.detail.find("signal 11"), std::string::npos) << r.detail;
}

TEST(Isolation, AnEarlyExitIsACrash) {
  const BaselineResult r = run_isolated([]() -> BaselineResult { ::_exit(3); }, 10);
  EXPECT_EQ(r.status, "crashed");
  EXPECT_NE(r.detail.find("exit status 3"), std::string::npos) << r.detail;
}

TEST(Isolation, AnExceptionIsAnError) {
  const BaselineResult r = run_isolated([]() -> BaselineResult { throw std::runtime_error("boom"); }, 10);
  EXPECT_EQ(r.status, "error");
  EXPECT_EQ(r.detail, "boom");
}

TEST(Isolation, AHangIsKilledAtTheTimeout) {
  const auto t0 = std::chrono::steady_clock::now();
  const BaselineResult r = run_isolated(
      []() -> BaselineResult {
        std::this_thread::sleep_for(std::chrono::seconds(30));
        return {};
      },
      0.3);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, "timeout");
  EXPECT_LT(s, 5.0);
  EXPECT_GE(s, 0.29);
}

TEST(Isolation, TheCallerGoesOnAfterACrash) {
  // Crash, then normal runs in the same process: nothing is left behind.
  EXPECT_EQ(run_isolated([]() -> BaselineResult { std::abort(); }, 10).status, "crashed");
  for (int k = 0; k < 3; ++k) EXPECT_EQ(run_isolated(sample_result, 10).status, "solved");
  EXPECT_THROW((void)run_isolated(sample_result, 0), std::invalid_argument);
}

}  // namespace
}  // namespace mvnplan::baselines
