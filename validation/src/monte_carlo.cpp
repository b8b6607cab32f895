#include "mvnplan/core/random.hpp"
#include "mvnplan/validation/monte_carlo.hpp"

#include <boost/asio/post.hpp>
#include <boost/asio/thread_pool.hpp>
#include <boost/random/normal_distribution.hpp>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <latch>
#include <mutex>
#include <cmath>
#include <thread>
#include <utility>

#include "mvnplan/core/angle.hpp"

namespace mvnplan::validation {
namespace {

using geometry::Pose;

struct Primitive {
  bool rotate;
  size_t pose;   // index of the pose it starts from
  double amount; // rad (signed) or m
};

std::vector<Primitive> primitives(const std::vector<Pose>& poses) {
  std::vector<Primitive> out;
  for (size_t i = 0; i + 1 < poses.size(); ++i) {
    const double dx = poses[i + 1].x - poses[i].x, dy = poses[i + 1].y - poses[i].y;
    const double d = std::hypot(dx, dy);
    const double dth = wrap_angle(poses[i + 1].theta - poses[i].theta);
    if (d <= 1e-6 && std::abs(dth) <= 1e-6) continue;
    if (d <= 1e-6) {
      out.push_back({true, i, dth});
    } else {
      out.push_back({false, i, dx * std::cos(poses[i].theta) + dy * std::sin(poses[i].theta)});
    }
  }
  return out;
}

uint64_t mix(uint64_t x) { return splitmix64(x); }

// cos and sin of a small angle by their series (|h| < 0.01: the first omitted terms are below
// 1e-18 of the result), else by the library.
std::pair<double, double> cos_sin(double h) {
  if (std::abs(h) >= 0.01) return {std::cos(h), std::sin(h)};
  const double h2 = h * h;
  return {1 - h2 / 2 * (1 - h2 / 12 * (1 - h2 / 30)), h * (1 - h2 / 6 * (1 - h2 / 20))};
}

}  // namespace

std::array<double, 2> wilson_interval(uint64_t successes, uint64_t runs) {
  if (runs == 0) return {0.0, 1.0};
  const double n = static_cast<double>(runs), p = static_cast<double>(successes) / n, z = 1.959963984540054;
  const double denom = 1 + z * z / n;
  const double centre = (p + z * z / (2 * n)) / denom;
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom;
  // At k = 0 or k = n the interval ends exactly at 0 or 1 (rounding would leave it short).
  return {successes == 0 ? 0.0 : std::max(0.0, centre - half), successes == runs ? 1.0 : std::min(1.0, centre + half)};
}

namespace {

// One execution under the noise model: from a fresh draw at the first primitive's pose, the
// primitives first..prims.size() (a relocalisation where `reset` says), until a collision or
// until a primitive that starts at pose `stop_pose` or later. Returns the primitive index of the
// first collision, prims.size() on success, SIZE_MAX - 1 when stopped.
struct Executor {
  const ExactWorld& world;
  const std::vector<Pose>& poses;
  std::vector<Primitive> prims;
  std::vector<uint8_t> reset;
  const NoiseModel& noise;
  double step;
  double radius;  // the footprint's largest distance from P

  Executor(const ExactWorld& w, const std::vector<Pose>& p, const std::vector<int>& relocalize, const NoiseModel& n)
      : world(w), poses(p), prims(primitives(p)), reset(p.size(), 0), noise(n), step(std::clamp(n.step, 1e-4, 0.05)),
        radius(w.footprint_radius()) {
    for (int i : relocalize) {
      if (i > 0 && static_cast<size_t>(i) < poses.size()) reset[static_cast<size_t>(i)] = 1;
    }
  }

  static constexpr size_t kStopped = SIZE_MAX - 1;
  static constexpr size_t kStartBlocked = SIZE_MAX - 2;

  size_t run(uint64_t seed, uint64_t r, size_t first, size_t start_pose, size_t stop_pose) const {
    SplitMix64 rng(mix(seed ^ mix(r)));
    boost::random::normal_distribution<double> gauss(0.0, 1.0);  // ziggurat
    const auto draw_around = [&](const Pose& p) {
      return Pose{p.x + noise.initial_sigma[0] * gauss(rng), p.y + noise.initial_sigma[1] * gauss(rng),
                  p.theta + noise.initial_sigma[2] * gauss(rng)};
    };
    Pose at = draw_around(poses[start_pose]);
    if (!world.pose_free(at)) return kStartBlocked;
    for (size_t k = first; k < prims.size(); ++k) {
      const Primitive& m = prims[k];
      if (m.pose >= stop_pose) return kStopped;
      if (reset[m.pose] && m.pose != start_pose) at = draw_around(poses[m.pose]);
      if (m.rotate) {
        // A rotation by dtheta adds N(0, sigma_rot^2 |dtheta|) to the heading.
        const double turn = m.amount + noise.sigma_rot * std::sqrt(std::abs(m.amount)) * gauss(rng);
        if (!world.rotation_free(at.x, at.y, at.theta, turn)) return k;
        at.theta += turn;
        continue;
      }
      // A drive of d in n steps of d/n <= step: each adds N(0, sigma_d^2 d/n) to the distance
      // and N(0, sigma_drift^2 d/n) to the heading; the position advances along the mid-step
      // heading (x_n = x_{n-1} + dD cos(theta_{n-1} + dtheta/2)).
      // Steps are checked one by one only beyond the free margin around the last checked pose
      // (ExactWorld::step_margin: within it step_free would say free; same outcomes).
      const int n = std::max(1, static_cast<int>(std::ceil(m.amount / step - 1e-12)));
      const double piece = m.amount / n;
      const double sigma_piece = noise.sigma_d * std::sqrt(piece), drift_piece = noise.sigma_drift * std::sqrt(piece);
      // The heading's cosine and sine carried from step to step by the half-step turns (one
      // sin/cos at the drive's start, not one per step).
      double cos_at = std::cos(at.theta), sin_at = std::sin(at.theta);
      double margin = world.step_margin(at, cos_at, sin_at), moved = 0;
      for (int s = 0; s < n; ++s) {
        const double dd = piece + sigma_piece * gauss(rng);
        const double dt = drift_piece * gauss(rng);
        const auto [ch, sh] = cos_sin(dt / 2);
        const double cos_mid = cos_at * ch - sin_at * sh, sin_mid = sin_at * ch + cos_at * sh;
        const Pose next{at.x + dd * cos_mid, at.y + dd * sin_mid, at.theta + dt};
        const double cos_next = cos_mid * ch - sin_mid * sh, sin_next = sin_mid * ch + cos_mid * sh;
        moved += (std::abs(dd) + radius * std::abs(dt)) * (1 + 1e-9);
        if (moved >= margin) {
          if (!world.step_free(at, next, cos_at, sin_at)) return k;
          margin = world.step_margin(next, cos_next, sin_next), moved = 0;
        }
        cos_at = cos_next, sin_at = sin_next;
        at = next;
      }
    }
    return prims.size();
  }
};

// The cores, asked once (std::thread::hardware_concurrency is a system call here, and a query
// runs the Monte Carlo dozens of times).
unsigned cores() {
  static const unsigned n = std::thread::hardware_concurrency();
  return n;
}

unsigned thread_count(unsigned threads, uint64_t runs) {
  const unsigned n = threads ? threads : std::clamp(cores(), 1U, 16U);
  return static_cast<unsigned>(std::max<uint64_t>(1, std::min<uint64_t>(n, runs)));
}

// work(0), ..., work(n - 1) at once: work(0) on the caller, the others on the workers of one
// pool kept for the process (starting and joining a thread costs about 60 us here, and a query
// calls the Monte Carlo of a short path dozens of times). A pool made before a fork has no
// threads in the child, which makes its own; while the pool serves another caller, threads of
// their own.
void on_threads(unsigned n, const std::function<void(unsigned)>& work) {
  if (n <= 1) {
    work(0);
    return;
  }
  struct Pool {
    explicit Pool(unsigned workers) : pid(::getpid()), threads(workers) {}
    pid_t pid;
    boost::asio::thread_pool threads;
    std::mutex busy;
  };
  static std::mutex made;
  static Pool* pool = nullptr;  // never destroyed: at exit its workers simply end with the process
  Pool* p = nullptr;
  {
    const std::lock_guard<std::mutex> lock(made);
    if (!pool || pool->pid != ::getpid()) {
      pool = new Pool(std::clamp(cores(), 2U, 16U) - 1);
    }
    p = pool;
  }
  std::unique_lock<std::mutex> mine(p->busy, std::try_to_lock);
  std::exception_ptr failed;
  std::mutex failed_lock;
  const auto guarded = [&](unsigned t) {
    try {
      work(t);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(failed_lock);
      if (!failed) failed = std::current_exception();
    }
  };
  if (mine.owns_lock()) {
    std::latch done(static_cast<std::ptrdiff_t>(n - 1));
    for (unsigned t = 1; t < n; ++t) {
      boost::asio::post(p->threads, [&, t] {
        guarded(t);
        done.count_down();
      });
    }
    guarded(0);
    done.wait();
  } else {
    std::vector<std::thread> own;
    for (unsigned t = 1; t < n; ++t) own.emplace_back(guarded, t);
    guarded(0);
    for (auto& t : own) t.join();
  }
  if (failed) std::rethrow_exception(failed);
}

}  // namespace

void on_threads(unsigned threads, uint64_t tasks, const std::function<void(unsigned)>& work) {
  on_threads(thread_count(threads, tasks), work);
}

MonteCarloReport simulate(const ExactWorld& world, const std::vector<Pose>& poses, const std::vector<int>& relocalize,
                          const NoiseModel& noise, uint64_t runs, uint64_t seed, unsigned threads, uint64_t first_run) {
  const Executor exec(world, poses, relocalize, noise);
  const std::vector<Primitive>& prims = exec.prims;
  const auto one_run = [&](uint64_t r) -> size_t {
    const size_t o = exec.run(seed, first_run + r, 0, 0, SIZE_MAX);
    if (o == Executor::kStartBlocked) return prims.empty() ? SIZE_MAX : 0;
    return o;
  };
  MonteCarloReport report;
  report.runs = runs;
  report.first_collision_at.assign(prims.size(), 0);
  std::vector<size_t> outcome(runs);
  std::atomic<uint64_t> next{0};
  on_threads(thread_count(threads, runs), [&](unsigned) {
    for (uint64_t r = next++; r < runs; r = next++) outcome[r] = one_run(r);
  });
  for (size_t o : outcome) {
    if (o == prims.size()) {
      ++report.successes;
    } else if (o < prims.size()) {
      ++report.first_collision_at[o];
    }
  }
  report.success_rate = runs ? static_cast<double>(report.successes) / static_cast<double>(runs) : 0.0;
  report.wilson95 = wilson_interval(report.successes, runs);
  return report;
}

SegmentProfile profile_from(const ExactWorld& world, const std::vector<Pose>& poses, std::size_t from,
                            const NoiseModel& noise, uint64_t runs, uint64_t seed, uint64_t max_failures,
                            unsigned threads, const std::function<bool()>& stop) {
  SegmentProfile out;
  out.from = from;
  out.runs = runs;
  out.failed_before.assign(poses.size(), 0);
  out.valid_until = poses.size() - 1;
  if (from + 1 >= poses.size() || runs == 0) return out;
  const Executor exec(world, poses, {}, noise);
  size_t first = 0;
  while (first < exec.prims.size() && exec.prims[first].pose < from) ++first;
  const unsigned n = thread_count(threads, runs);
  // Each thread keeps its own counts and stops its runs at the first pose before which more than
  // its share of max_failures runs failed: beyond that pose the segment is of no use.
  struct Local {
    std::vector<uint64_t> failed_at;  // by the start pose of the failed motion
    size_t cutoff = SIZE_MAX;
    uint64_t failed = 0;
    bool stopped = false;
  };
  std::vector<Local> local(n);
  const uint64_t share = max_failures / n + 1;
  const auto work = [&](unsigned t) {
    Local& l = local[t];
    l.failed_at.assign(poses.size(), 0);
    for (uint64_t r = t; r < runs; r += n) {
      if (stop && stop()) {
        l.stopped = true;
        return;
      }
      const size_t o = exec.run(seed, r, first, from, l.cutoff);
      if (o == Executor::kStopped || o == exec.prims.size()) continue;
      ++l.failed;
      ++l.failed_at[o == Executor::kStartBlocked ? from : exec.prims[o].pose];
      // The cutoff: the first pose j with more than `share` failures in motions before it.
      uint64_t sum = 0;
      for (size_t j = from; j + 1 < poses.size() && j + 1 < l.cutoff; ++j) {
        sum += l.failed_at[j];
        if (sum > share) {
          l.cutoff = j + 1;
          break;
        }
      }
    }
  };
  on_threads(n, work);
  std::vector<uint64_t> failed_at(poses.size(), 0);
  for (const Local& l : local) {
    out.valid_until = std::min(out.valid_until, l.cutoff);
    out.stopped = out.stopped || l.stopped;
    for (size_t j = 0; j < poses.size(); ++j) failed_at[j] += l.failed_at[j];
  }
  // failed_before[j]: failures in motions starting in [from, j).
  for (size_t j = from + 1; j < poses.size(); ++j) out.failed_before[j] = out.failed_before[j - 1] + failed_at[j - 1];
  return out;
}

}  // namespace mvnplan::validation
