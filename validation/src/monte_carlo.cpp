#include "mvnplan/core/random.hpp"
#include "mvnplan/validation/monte_carlo.hpp"

#include <boost/random/normal_distribution.hpp>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <deque>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <cmath>
#include <thread>
#include <utility>

#include "mvnplan/core/angle.hpp"
#include "mvnplan/core/spin.hpp"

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

  // The nominal poses' free margins (ExactWorld::step_margin at the pose before each step of each
  // drive, as commanded), each made when a run first needs it (-1 until then; any thread may
  // make it: always the same value), rounded down to float.
  std::vector<size_t> first_step;  // per primitive: its first step's index in nominal_margin
  std::unique_ptr<std::atomic<float>[]> nominal_margin;

  Executor(const ExactWorld& w, const std::vector<Pose>& p, const std::vector<int>& relocalize, const NoiseModel& n)
      : world(w), poses(p), prims(primitives(p)), reset(p.size(), 0), noise(n), step(std::clamp(n.step, 1e-4, 0.05)),
        radius(w.footprint_radius()) {
    for (int i : relocalize) {
      if (i > 0 && static_cast<size_t>(i) < poses.size()) reset[static_cast<size_t>(i)] = 1;
    }
    size_t steps = 0;
    for (const Primitive& m : prims) {
      first_step.push_back(steps);
      if (!m.rotate) steps += static_cast<size_t>(steps_of(m));
    }
    nominal_margin = std::make_unique<std::atomic<float>[]>(steps);
    for (size_t i = 0; i < steps; ++i) nominal_margin[i].store(-1.0F, std::memory_order_relaxed);
  }

  int steps_of(const Primitive& m) const { return std::max(1, static_cast<int>(std::ceil(m.amount / step - 1e-12))); }

  double margin_at_nominal(size_t index, const Pose& nominal) const {
    float v = nominal_margin[index].load(std::memory_order_relaxed);
    if (v < 0) {
      const double m = world.step_margin(nominal);
      v = static_cast<float>(m);
      if (static_cast<double>(v) > m) v = std::nextafter(v, 0.0F);
      nominal_margin[index].store(v, std::memory_order_relaxed);
    }
    return static_cast<double>(v);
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
      // and beyond the commanded pose's margin (ExactWorld::step_margin: within either,
      // step_free would say free; same outcomes).
      const int n = steps_of(m);
      const double piece = m.amount / n;
      const Pose& from = poses[m.pose];
      const double cos_from = std::cos(from.theta), sin_from = std::sin(from.theta);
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
        const double step_move = (std::abs(dd) + radius * std::abs(dt)) * (1 + 1e-9);
        moved += step_move;
        if (moved >= margin) {
          // Else the nominal pose before this step: its margin holds the chain nominal -> at
          // (each footprint point within |at - nominal| + R |heading difference| of its place
          // there) -> next.
          const Pose nominal{from.x + s * piece * cos_from, from.y + s * piece * sin_from, from.theta};
          const double ex = at.x - nominal.x, ey = at.y - nominal.y;
          const double off = (std::sqrt(ex * ex + ey * ey) +
                              radius * std::abs(wrap_angle(at.theta - nominal.theta))) * (1 + 1e-9);
          if (off + step_move >= margin_at_nominal(first_step[k] + static_cast<size_t>(s), nominal)) {
            if (!world.step_free(at, next, cos_at, sin_at)) return k;
            margin = world.step_margin(next, cos_next, sin_next), moved = 0;
          }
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

// Worker threads taking tasks from one queue. A worker that has run out of tasks keeps looking
// for new ones for kSpin (yielding its core to any other thread that wants it) before it sleeps:
// a query calls the Monte Carlo and the other parallel parts every millisecond or so, and a
// sleeping thread woke here only 0.05 to 0.25 ms after being asked (longer than many of those
// calls take on one core).
class SpinningPool {
 public:
  static constexpr std::chrono::microseconds kSpin{3000};
  explicit SpinningPool(unsigned workers) {
    for (unsigned i = 0; i < workers; ++i) std::thread([this] { loop(); }).detach();
  }
  void post(std::function<void()> task) {
    {
      const std::lock_guard<std::mutex> lock(queue_lock_);
      queue_.push_back(std::move(task));
    }
    pending_.fetch_add(1, std::memory_order_release);
    pending_.notify_one();
  }

 private:
  bool take(std::function<void()>& task) {
    const std::lock_guard<std::mutex> lock(queue_lock_);
    if (queue_.empty()) return false;
    task = std::move(queue_.front());
    queue_.pop_front();
    pending_.fetch_sub(1, std::memory_order_relaxed);
    return true;
  }
  [[noreturn]] void loop() {
    std::function<void()> task;
    for (;;) {
      if (take(task)) {
        task();
        task = nullptr;
        continue;
      }
      const auto until = std::chrono::steady_clock::now() + kSpin;
      bool found = false;
      unsigned turns = 0;
      while (!found && std::chrono::steady_clock::now() < until) {
        found = pending_.load(std::memory_order_acquire) > 0 && take(task);
        if (!found) spin_pause(turns);
      }
      if (found) {
        task();
        task = nullptr;
        continue;
      }
      pending_.wait(0, std::memory_order_acquire);  // asleep until a task is posted
    }
  }
  std::mutex queue_lock_;
  std::deque<std::function<void()>> queue_;
  std::atomic<uint64_t> pending_{0};
};

// work(0), ..., work(n - 1) at once: work(0) on the caller, the others on the workers of one
// pool kept for the process (starting and joining a thread costs about 60 us here, and a query
// calls the Monte Carlo of a short path dozens of times). A pool made before a fork has no
// threads in the child, which makes its own; while the pool serves another caller, threads of
// their own. Helpers::Optional: work that shares its items dynamically (each thread takes the
// next item left) lets the caller, once its work(0) ends, drop the helpers that have not begun
// (a worker woken late then finds nothing to do, and the caller does not wait for it).
void on_threads(unsigned n, const std::function<void(unsigned)>& work, Helpers helpers = Helpers::Required) {
  if (n <= 1) {
    work(0);
    return;
  }
  struct Pool {
    explicit Pool(unsigned workers) : pid(::getpid()), threads(workers) {}
    pid_t pid;
    SpinningPool threads;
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
    // Each helper's state, shared with its worker (which may run after this call returned when
    // dropped): 0 not begun, 1 begun, 2 dropped; `done` once a begun helper has ended.
    struct Helper {
      std::atomic<int> state{0};
      std::atomic<bool> done{false};
    };
    const auto states = std::shared_ptr<Helper[]>(new Helper[n - 1]);
    for (unsigned t = 1; t < n; ++t) {
      p->threads.post([&guarded, states, t] {
        Helper& h = states[t - 1];
        int idle = 0;
        if (!h.state.compare_exchange_strong(idle, 1)) return;  // dropped: the caller has gone on
        guarded(t);
        h.done.store(true);
        h.done.notify_one();
      });
    }
    guarded(0);
    for (unsigned t = 1; t < n; ++t) {
      Helper& h = states[t - 1];
      int idle = 0;
      if (helpers == Helpers::Optional && h.state.compare_exchange_strong(idle, 2)) continue;
      h.done.wait(false);
    }
  } else {
    std::vector<std::thread> own;
    for (unsigned t = 1; t < n; ++t) own.emplace_back(guarded, t);
    guarded(0);
    for (auto& t : own) t.join();
  }
  if (failed) std::rethrow_exception(failed);
}

}  // namespace

void on_threads(unsigned threads, uint64_t tasks, const std::function<void(unsigned)>& work, Helpers helpers) {
  on_threads(thread_count(threads, tasks), work, helpers);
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
  on_threads(
      thread_count(threads, runs),
      [&](unsigned) {
        for (uint64_t r = next++; r < runs; r = next++) outcome[r] = one_run(r);
      },
      Helpers::Optional);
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
