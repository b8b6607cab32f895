// Monte Carlo execution of a path under the odometry noise model of CONTRACT.md (paper
// section 8.1): the commanded rotations and straight drives are executed open loop from a
// noisy start, every motion checked exactly against the map.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "mvnplan/core/noise.hpp"
#include "mvnplan/geometry/types.hpp"
#include "mvnplan/validation/exact.hpp"

namespace mvnplan::validation {

/// The odometry noise model (its step: at most 5 cm).
using NoiseModel = mvnplan::OdometryNoise;

struct MonteCarloReport {
  uint64_t runs = 0;
  uint64_t successes = 0;
  double success_rate = 0;
  std::array<double, 2> wilson95{};  ///< 95 % Wilson score interval of the success rate
  /// For each commanded primitive, how many runs first collided there.
  std::vector<uint64_t> first_collision_at;
};

/// Runs `runs` executions; run r draws from its own generator seeded by (seed, r), so the
/// result does not depend on the number of threads. At a pose index listed in `relocalize`
/// the pose error is drawn afresh from initial_sigma around the nominal pose. The runs are those
/// numbered first_run .. first_run + runs - 1 (runs of one test made in several calls).
[[nodiscard]] MonteCarloReport simulate(const ExactWorld& world, const std::vector<geometry::Pose>& poses,
                                        const std::vector<int>& relocalize, const NoiseModel& noise, uint64_t runs,
                                        uint64_t seed, unsigned threads = 0, uint64_t first_run = 0);

/// Executions from a fresh start at poses[from] (the pose error drawn from initial_sigma around
/// it), with no relocalisation on the way: the failure counts of the segments from -> j that a
/// relocalisation at pose j would end. Run r draws from the generator seeded by (seed, r), as in
/// simulate. Runs stop at their first collision, and at pose valid_until once more than about
/// max_failures runs failed before it (beyond it the counts are incomplete: the segment is of no use).
struct SegmentProfile {
  std::size_t from = 0;
  uint64_t runs = 0;
  /// failed_before[j] (j > from): runs that collided in a motion starting in [from, j) (or at
  /// the start draw); failed_before[poses.size() - 1] counts every motion.
  std::vector<uint64_t> failed_before;
  std::size_t valid_until = 0;  ///< counts are complete for j <= valid_until
  bool stopped = false;         ///< ended by `stop` before all runs were made
};
/// `stop` (when set) is asked before each run; when it says so the profile ends with
/// `stopped` true (its counts then incomplete).
[[nodiscard]] SegmentProfile profile_from(const ExactWorld& world, const std::vector<geometry::Pose>& poses,
                                          std::size_t from, const NoiseModel& noise, uint64_t runs, uint64_t seed,
                                          uint64_t max_failures, unsigned threads = 0,
                                          const std::function<bool()>& stop = {});

/// Whether on_threads must make every work(t) (Required) or may drop, once work(0) has ended,
/// the helpers that have not begun (Optional: for work whose threads take the next item left,
/// so that work(0) alone ends with every item done).
enum class Helpers { Required, Optional };

/// work(0), ..., work(n - 1) at once, n = threads (0: one per core, at most 16), no more than
/// `tasks`: work(0) on the caller, the others on the Monte Carlo's pool of threads (kept for the
/// process). Returns when all have (or were dropped, Helpers::Optional); an exception thrown by
/// one is thrown again here.
void on_threads(unsigned threads, uint64_t tasks, const std::function<void(unsigned)>& work,
                Helpers helpers = Helpers::Required);

/// The 95 % Wilson score interval for k successes in n runs.
[[nodiscard]] std::array<double, 2> wilson_interval(uint64_t successes, uint64_t runs);

}  // namespace mvnplan::validation
