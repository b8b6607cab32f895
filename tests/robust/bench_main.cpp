// Not a test: the robust planners against the plain one (section 8 against section 7) on the
// shared maps: planning time, Monte Carlo success of the paths, waypoints and relocalisations
// added, length overhead (docs/robust.md, "Benchmark"); the extended planner's table first, then
// the paper's variant (plan_robust_paper) on the same queries.
//
//   build/tests/robust/robust_bench [--maps apartment,flat0,flat1,flat2,flat3,tb3,depot,8room,arena2]
//                                   [--queries N] [--seed S]
//                                   [--max-distance M] [--runs R] [--repeat N] [--no-paper] [--no-centring]
//
// Queries: random start and goal poses inside CONFIG with 0.1 m / 0.1 rad of room around them
// (a pose touching a wall fails under any initial error), 2 m to --max-distance apart (the
// Monte Carlo cost grows with the length), kept when the plain planner solves them.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "mvnplan/cspace/from_geometry.hpp"
#include "mvnplan/robust/paper.hpp"
#include "mvnplan/robust/planner.hpp"
#include "mvnplan/validation/monte_carlo.hpp"

namespace {

using namespace mvnplan;

struct MapSpec {
  std::string name, file, robot_note;
  double cell_size = 1.0;
  std::optional<double> resolution;
  bool small_robot = false;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}
double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

}  // namespace

int main(int argc, char** argv) {
  std::string maps = "apartment,flat0,flat1,flat2,flat3,tb3,depot,8room,arena2";
  int queries = 5;
  unsigned seed = 1;
  double max_distance = 12.0;
  uint64_t runs = 1000;
  bool paper = true;
  bool centring = true;
  auto placement = robust::Placement::CovarianceEstimate;
  bool calibrate = false;
  std::vector<std::pair<double, double>> calibration;  // (Monte Carlo failure, covariance estimate)
  int repeat = 1;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    const bool more = a + 1 < argc;
    if (arg == "--maps" && more) {
      maps = argv[++a];
    } else if (arg == "--queries" && more) {
      queries = std::atoi(argv[++a]);
    } else if (arg == "--seed" && more) {
      seed = static_cast<unsigned>(std::atoi(argv[++a]));
    } else if (arg == "--max-distance" && more) {
      max_distance = std::atof(argv[++a]);
    } else if (arg == "--runs" && more) {
      runs = static_cast<uint64_t>(std::atoll(argv[++a]));
    } else if (arg == "--repeat" && more) {
      repeat = std::max(1, std::atoi(argv[++a]));  // each robust query planned this many times: median times
    } else if (arg == "--no-paper") {
      paper = false;  // the extended planner alone (for profiling it)
    } else if (arg == "--monte-carlo-placement") {
      placement = robust::Placement::MonteCarloProfiles;  // the relocalisation step by Monte Carlo profiles only
    } else if (arg == "--calibrate") {
      calibrate = true;  // the covariance estimate against 4000-run profiles on every returned path
    } else if (arg == "--no-centring") {
      centring = false;  // the extension centre_positions off: its own rows
    } else {
      std::fprintf(stderr, "usage: robust_bench [--maps a,b] [--queries N] [--seed S] [--max-distance M] [--runs R] [--repeat N] [--no-paper] [--no-centring] [--monte-carlo-placement] [--calibrate]\n");
      return 2;
    }
  }
  const std::string dir = MVNPLAN_MAPS_DIR "/";
  const std::string data = MVNPLAN_SOURCE_DIR "/data/";
  const std::vector<MapSpec> specs{
      {"apartment", data + "apartment.json", "wheelchair", 1.0, std::nullopt, false},
      {"flat0", data + "generated/apartment_00.json", "wheelchair", 1.0, std::nullopt, false},
      {"flat1", data + "generated/apartment_01.json", "wheelchair", 1.0, std::nullopt, false},
      {"flat2", data + "generated/apartment_02.json", "wheelchair", 1.0, std::nullopt, false},
      {"flat3", data + "generated/apartment_03.json", "wheelchair", 1.0, std::nullopt, false},
      {"tb3", dir + "nav2/tb3_sandbox.yaml", "0.3 x 0.3 m robot (P at its centre)", 1.0, std::nullopt, true},
      {"depot", dir + "nav2/depot.yaml", "wheelchair", 1.0, std::nullopt, false},
      {"8room", dir + "movingai/8room_000.map", "wheelchair", 1.6, 0.4, false},
      {"arena2", dir + "movingai/arena2.map", "wheelchair", 1.6, 0.4, false}};
  std::vector<std::string> paper_rows;
  // Over every map's queries: the ratios, robust minus step 1, the relocalisations, certificate runs.
  std::vector<double> all_ratio, all_overhead;
  double all_relocs = 0, all_certificate_runs = 0;
  std::printf("| map | robot | queries | solved (certified) | not certified: incomplete / timeout | plain ms (median) | "
              "robust ms (median) | ratio (median) | step 2 ms | centring ms | relocalisation ms | certificate ms | plain MC | robust MC | "
              "claim confirmed | relocalisations | one-per-turn rule | waypoints added | intermediate | length overhead |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (const auto& spec : specs) {
    if (("," + maps + ",").find("," + spec.name + ",") == std::string::npos) continue;
    const auto map = geometry::Map::load(spec.file, {.cell_size = spec.cell_size});
    const auto robot = spec.small_robot
                           ? geometry::Robot::from_footprint("small", {{-0.15, -0.15}, {0.15, -0.15}, {0.15, 0.15}, {-0.15, 0.15}})
                           : geometry::Robot::load(MVNPLAN_SOURCE_DIR "/data/wheelchair.json");
    const auto built = cspace::build_model(map, robot, cspace::ModelOptions{.sectors = 64, .resolution = spec.resolution,
                                                                            .construction = cspace::Construction::Dilation,
                                                                            .max_log2_side = 12});
    const validation::ExactWorld world(map, robot);
    const planners::ModelCache cache(built.model, built.frame);
    const auto& f = built.frame;
    std::mt19937 rng(seed);
    const auto b = map.bounds();
    std::uniform_real_distribution<double> ux(b.xmin, b.xmax), uy(b.ymin, b.ymax), ut(-std::numbers::pi, std::numbers::pi);
    const auto roomy = [&](const planners::Pose& p) {
      for (double dx : {-0.1, 0.0, 0.1}) {
        for (double dy : {-0.1, 0.0, 0.1}) {
          for (double dt : {-0.1, 0.0, 0.1}) {
            if (!planners::pose_in_model(built.model, f, {p.x + dx, p.y + dy, p.theta + dt})) return false;
          }
        }
      }
      return true;
    };
    robust::RobustOptions options;
    const auto& odo = robot.odometry();
    options.noise = odo;
    options.centre_positions = centring;
    options.placement = placement;
    const std::string label = spec.name + (centring ? "" : " (centre_positions 0)") +
                              (placement == robust::Placement::MonteCarloProfiles ? " (placement 0)" : "");
    const validation::NoiseModel& noise = odo;
    std::vector<double> plain_ms, robust_ms, ratio, step2_ms, centring_ms, reloc_ms, cert_ms, plain_mc, robust_mc, added, relocs, rule,
        inter, overhead;
    int solved = 0, certified = 0, confirmed = 0, made = 0, incomplete = 0, timeouts = 0;
    int paper_status[7] = {0, 0, 0, 0, 0, 0, 0};
    std::vector<double> paper_ms, paper_mc, paper_blocked, paper_inter, paper_replans, paper_overhead, paper_plain_mc;
    for (int trial = 0; trial < 200000 && made < queries; ++trial) {
      const planners::Pose s{ux(rng), uy(rng), ut(rng)}, g{ux(rng), uy(rng), ut(rng)};
      const double d = std::hypot(g.x - s.x, g.y - s.y);
      if (d < 2 || d > max_distance || !roomy(s) || !roomy(g)) continue;
      const auto plain = planners::plan_mvn(cache, s, g);
      if (!plain.solved()) continue;
      ++made;
      if (paper) {
        robust::PaperRobustOptions po;
        po.noise = options.noise;
        const auto pr = robust::plan_robust_paper(cache, s, g, po);
        ++paper_status[static_cast<int>(pr.status)];
        paper_ms.push_back(pr.stats.time_ms);
        if (pr.has_path()) {
          const auto mc = validation::simulate(world, pr.poses, pr.relocalize, noise, runs, seed + 1000);
          const auto mcp = validation::simulate(world, pr.plain.poses, {}, noise, runs, seed + 1000);
          paper_mc.push_back(mc.success_rate);
          paper_plain_mc.push_back(mcp.success_rate);
          paper_blocked.push_back(pr.tracks.empty() ? 0.0 : static_cast<double>(pr.stats.final_blocked_tracks) / static_cast<double>(pr.tracks.size()));
          paper_inter.push_back(pr.stats.intermediate_points);
          paper_replans.push_back(pr.stats.replans);
          paper_overhead.push_back(pr.stats.plain_length_m > 0 ? pr.stats.length_m / pr.stats.plain_length_m - 1 : 0);
        }
        std::fprintf(stderr, "%s query %d: paper variant %s (%s), %.0f ms, %d/%zu tracks blocked\n", spec.name.c_str(), made,
                     robust::to_string(pr.status), robust::to_string(pr.limit), pr.stats.time_ms, pr.stats.final_blocked_tracks,
                     pr.tracks.size());
      }
      auto r = robust::plan_robust(cache, world, s, g, options);
      if (repeat > 1) {
        // The same query again (the same seeds: the same path, checked), the median of each time.
        std::vector<robust::RobustStats> again{r.stats};
        for (int k = 1; k < repeat; ++k) {
          const auto r2 = robust::plan_robust(cache, world, s, g, options);
          if (r2.poses != r.poses || r2.relocalize != r.relocalize) {
            std::fprintf(stderr, "%s query %d: a repeat planned another path\n", spec.name.c_str(), made);
            return 1;
          }
          again.push_back(r2.stats);
        }
        const auto median_of = [&](double robust::RobustStats::*field) {
          std::vector<double> v;
          for (const auto& st : again) v.push_back(st.*field);
          std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
          return v[v.size() / 2];
        };
        for (auto field : {&robust::RobustStats::time_ms, &robust::RobustStats::plain_ms, &robust::RobustStats::robust_ms,
                           &robust::RobustStats::replan_ms, &robust::RobustStats::centring_ms, &robust::RobustStats::relocalisation_ms,
                           &robust::RobustStats::certificate_ms}) {
          r.stats.*field = median_of(field);
        }
      }
      incomplete += r.status == planners::PlanStatus::Incomplete;
      timeouts += r.status == planners::PlanStatus::Timeout;
      if (!r.solved()) {
        std::fprintf(stderr, "%s query %d: %s (%s)\n", spec.name.c_str(), made, planners::to_string(r.status), r.message.c_str());
        continue;
      }
      ++solved;
      certified += r.certified;
      if (calibrate) {
        // From each relocalisation (the error drawn afresh there), every later pose while the
        // 4000 runs' profile holds (until a third of them failed).
        for (std::size_t i = 0; i + 1 < r.relocalize.size(); ++i) {
          const auto from = static_cast<std::size_t>(r.relocalize[i]);
          const auto est = robust::covariance_failures(world, r.poses, from, noise);
          const auto ref = validation::profile_from(world, r.poses, from, noise, 4000, seed + 77 + from, 1333);
          for (std::size_t j = from + 1; j < r.poses.size() && j <= ref.valid_until; ++j) {
            calibration.emplace_back(static_cast<double>(ref.failed_before[j]) / 4000.0, est[j]);
          }
        }
      }
      // Both times inside the same call: step 1 (the plain plan) and the whole robust planning.
      plain_ms.push_back(r.stats.plain_ms);
      robust_ms.push_back(r.stats.time_ms);
      ratio.push_back(r.stats.time_ms / std::max(r.stats.plain_ms, 1e-3));
      all_ratio.push_back(ratio.back());
      all_overhead.push_back(r.stats.time_ms - r.stats.plain_ms);
      all_relocs += r.stats.relocalisations;
      all_certificate_runs += static_cast<double>(r.stats.certificate.runs);
      step2_ms.push_back(r.stats.robust_ms);
      centring_ms.push_back(r.stats.centring_ms);
      reloc_ms.push_back(r.stats.relocalisation_ms);
      cert_ms.push_back(r.stats.certificate_ms);
      const auto mc_plain = validation::simulate(world, r.plain.poses, {}, noise, runs, seed + 1000);
      const auto mc_robust = validation::simulate(world, r.poses, r.relocalize, noise, runs, seed + 1000);
      plain_mc.push_back(mc_plain.success_rate);
      robust_mc.push_back(mc_robust.success_rate);
      confirmed += mc_robust.wilson95[0] >= r.claimed_probability - 0.01;  // the claim confirmed (lower bound)
      added.push_back(static_cast<double>(r.poses.size()) - static_cast<double>(r.stats.plain_poses));
      relocs.push_back(r.stats.relocalisations);
      rule.push_back(r.stats.relocalisations_one_per_turn);
      inter.push_back(r.stats.intermediate_points);
      overhead.push_back(r.stats.plain_length_m > 0 ? r.stats.length_m / r.stats.plain_length_m - 1 : 0);
      std::fprintf(stderr, "%s query %d: %.1f m, plain %.2f ms MC %.3f; robust %.2f ms (step 2 %.2f of which re-plans %.2f, centring %.2f, "
                   "relocalisation %.2f, certificate %.2f) MC %.3f claim %.3f, +%zu poses, %d relocalisations (rule %d); %d rounds, %d tests, %d profiles of %llu runs, %llu certificate runs\n",
                   spec.name.c_str(), made, r.stats.plain_length_m, r.stats.plain_ms, mc_plain.success_rate, r.stats.time_ms,
                   r.stats.robust_ms, r.stats.replan_ms, r.stats.centring_ms, r.stats.relocalisation_ms, r.stats.certificate_ms, mc_robust.success_rate,
                   r.claimed_probability, r.poses.size() - r.stats.plain_poses, r.stats.relocalisations,
                   r.stats.relocalisations_one_per_turn, r.stats.rounds, r.stats.tests, r.stats.profiles,
                   static_cast<unsigned long long>(r.stats.profile_runs),
                   static_cast<unsigned long long>(r.stats.certificate.runs));
    }
    std::fprintf(stderr, "%s: claim confirmed (Monte Carlo lower 95 %% bound >= claim - 0.01) on %d of %d\n",
                 spec.name.c_str(), confirmed, solved);
    std::printf("| %s | %s | %d | %d (%d) | %d / %d | %.1f | %.1f | %.1fx | %.1f | %.1f | %.1f | %.1f | %.3f | %.3f | %d/%d | %.1f | %.1f | "
                "%.1f | %.1f | %.1f %% |\n",
                label.c_str(), spec.robot_note.c_str(), made, solved, certified, incomplete, timeouts, median(plain_ms),
                median(robust_ms), median(ratio), mean(step2_ms), mean(centring_ms), mean(reloc_ms), mean(cert_ms), mean(plain_mc),
                mean(robust_mc), confirmed, solved, mean(relocs), mean(rule), mean(added), mean(inter), 100 * mean(overhead));
    std::fflush(stdout);
    char row[512];
    std::snprintf(row, sizeof row, "| %s | %d | %d | %d | %d | %d | %.0f | %.3f | %.3f | %.1f %% | %.1f | %.1f | %.1f %% |",
                  spec.name.c_str(), made, paper_status[0], paper_status[1], paper_status[2], paper_status[3], median(paper_ms),
                  mean(paper_plain_mc), mean(paper_mc), 100 * mean(paper_blocked), mean(paper_inter), mean(paper_replans),
                  100 * mean(paper_overhead));
    paper_rows.emplace_back(row);
  }
  std::printf("\nOver the %zu solved queries: median ratio %.2fx, robust minus step 1 %.2f ms (median); "
              "%.0f relocalisations, %.0f certificate runs in all.\n",
              all_ratio.size(), median(all_ratio), median(all_overhead), all_relocs, all_certificate_runs);
  std::printf("\nThe paper's variant (plan_robust_paper) on the same queries:\n\n"
              "| map | queries | robust | not robust | incomplete | timeout | ms (median) | plain MC | paper MC | "
              "tracks blocked | intermediate | re-plans | length overhead |\n"
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (const auto& row : paper_rows) std::printf("%s\n", row.c_str());
  if (calibrate) {
    std::printf("\nThe covariance estimate against profiles of 4000 Monte Carlo runs (from every relocalisation of "
                "the returned paths to each later pose):\n\n"
                "| Monte Carlo failure | pairs | estimate / Monte Carlo: median | 10 %% | 25 %% | 75 %% | 90 %% |\n"
                "| --- | --- | --- | --- | --- | --- | --- |\n");
    const std::array<double, 6> edges{0.002, 0.01, 0.03, 0.06, 0.15, 1.0};
    for (std::size_t b = 0; b + 1 < edges.size(); ++b) {
      std::vector<double> q;
      for (const auto& [mc, est] : calibration) {
        if (mc >= edges[b] && mc < edges[b + 1]) q.push_back(est / mc);
      }
      if (q.empty()) continue;
      std::sort(q.begin(), q.end());
      const auto at = [&](double f) { return q[static_cast<std::size_t>(f * static_cast<double>(q.size() - 1))]; };
      std::printf("| %.1f-%.0f %% | %zu | %.2f | %.2f | %.2f | %.2f | %.2f |\n", 100 * edges[b], 100 * edges[b + 1], q.size(),
                  at(0.5), at(0.1), at(0.25), at(0.75), at(0.9));
    }
    std::size_t quiet = 0, loud = 0;
    for (const auto& [mc, est] : calibration) {
      if (mc < 0.002) ++quiet, loud += est > 0.01;
    }
    std::printf("\nBelow 0.2 %% in the Monte Carlo: %zu pairs, %zu of them estimated above 1 %%.\n", quiet, loud);
  }
  return 0;
}
