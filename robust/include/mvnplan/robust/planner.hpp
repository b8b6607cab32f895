// The extended robust planner (`mvnplan plan --planner mvn-robust`), after paper section 8.3, in two steps
// plus a certificate (the paper's own variant, without relocalisations or certificate: paper.hpp):
//
// Step 1: plan a path with the section 7 planner (planners::plan_mvn).
// Step 2: check every track (section 8.2: the quadrilateral / hull of the uncertainty ellipses
//   of two consecutive poses, with the heading spread) against the model, and treat what hits:
//   Case 1 (one tangent hits): slide toward the track axis; the matching point P of the axis
//     becomes an intermediate point; check again.
//   Case 2 (both tangents hit, a doorway): the collision closest to the track's origin is treated
//     as Case 1; if the track still collides, the risk coefficient R = M*/M at P weighs the code
//     holding X_i (its cost multiplied by 1/R, see docs/robust.md) and A* runs again from the
//     trajectory prefix.
//   Case 3 (an obstacle inside the track): handled as Case 1.
//   What the cases cannot free is handed to relocalisation (the pose error returns to the
//   initial one there; the paper relocalises at the start), placed at the start of the track or,
//   by splitting a drive, just before the blocked piece.
// Then the claim is certified: a Monte Carlo of the whole path under the noise model with exact
// collision checks (validation::simulate, fixed seed); while the Wilson lower bound of its
// success rate is below the requested probability, the path is repaired (relocalisation where
// the runs fail first, k raised, the track step run again). `claimed_probability` is the
// requested probability only when the certificate holds; otherwise the certified lower bound.
// With certify = false nothing is certified and nothing claimed (claimed_probability 0).
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "mvnplan/planners/planners.hpp"
#include "mvnplan/robust/track_check.hpp"
#include "mvnplan/robust/uncertainty.hpp"
#include "mvnplan/validation/exact.hpp"

namespace mvnplan::robust {

/// How k (the ellipse's Mahalanobis radius) is chosen.
enum class KRule {
  Paper,       ///< per pose: k^2 = chi-square quantile at p, 2 degrees of freedom (section 8.1)
  UnionBound,  ///< per track: the quantile at 1 - (1 - p) / (number of tracks)
};

enum class Placement { MonteCarloProfiles, CovarianceEstimate };

struct RobustOptions {
  double probability = 0.9;
  Noise noise{};
  KRule k_rule = KRule::Paper;
  /// Longest drive piece between two ellipses of a track (m); longer drives are checked piecewise.
  double max_piece = 0.5;
  /// Intermediate points tried per motion before it is handed to relocalisation.
  int max_intermediate_per_motion = 2;
  /// Re-plans from the prefix after a risk coefficient (Case 2), per query.
  int max_replans = 2;
  /// Codes above which a re-plan (which builds a model without the risk codes) is skipped
  /// (counted in RobustStats::limits_hit, named in the message).
  std::size_t max_codes_for_replan = 400'000;
  /// Step 2 checks each track with the error gathered since the last relocalisation, but over at
  /// most this much travel (m): farther, the error it would have is the relocalisation step's.
  double step2_horizon = 15.0;
  /// Iterations of one pass of step 2; reaching it ends the pass (counted, named).
  int max_step2_iterations = 4000;
  /// The certificate: Monte Carlo runs, seed, rounds. certify = false skips it: the result is
  /// then uncertified (certified = false, claimed_probability 0: no claim is made). The paper's
  /// own variant is plan_robust_paper (paper.hpp).
  bool certify = true;
  /// At most this many runs per certificate (at least the fewest that can certify), in 5
  /// sequential looks.
  uint64_t certificate_runs = 1000;
  uint64_t seed = 1;
  /// Rounds of the relocalisation step (place, then certify); each round that fails raises the
  /// target and doubles profile_runs. The error budget is split over 1 + max_rounds tests.
  int max_rounds = 3;
  /// Monte Carlo runs per segment profile of the relocalisation step (first round).
  uint64_t profile_runs = 128;
  /// A placement whose estimate falls short with profile_runs is made again with the runs its
  /// segments need, up to this many per profile (beyond it the certificate decides alone).
  uint64_t max_profile_runs = 2048;
  /// How the relocalisation step estimates a segment's failure: Monte Carlo profiles
  /// (validation::profile_from), or first the covariance estimate (the pose error's covariance
  /// against the exact nearest obstacle points along the path, no runs), the Monte Carlo
  /// profiles only once a certificate refuses its placement or it finds none.
  Placement placement = Placement::CovarianceEstimate;
  /// Drives longer than twice this (m) offer a relocalisation candidate every split_spacing.
  double split_spacing = 0.5;
  /// An extension before the relocalisation step: rotation positions whose motions keep less
  /// than centre_below m of clearance (ExactWorld::step_margin) move to where they keep more,
  /// each move checked on the model. Off: the path of step 2 as it is.
  bool centre_positions = true;
  double centre_below = 0.3;
  /// The plain planner of step 1: turn-points+mvn (the turn-point layer, then the window search),
  /// without the taut pulling (MvnOptions::shorten): a taut path grazes the corners it turns
  /// around, the opposite of what step 2 and the relocalisations need.
  planners::MvnOptions mvn = [] {
    planners::MvnOptions o = planners::MvnOptions::with_turn_points();
    o.shorten = false;
    return o;
  }();
};

/// One piece of the final track check (for the statistics and the picture).
struct TrackPiece {
  std::size_t motion = 0;  ///< poses[motion] -> poses[motion + 1]
  Ellipse from, to;
  Track track;
  double theta_lo = 0, theta_hi = 0;
  TrackCase result = TrackCase::Free;
};

struct RiskNode {
  std::size_t code = 0;  ///< index into model.codes
  double risk = 1;       ///< R = M*/M
};

struct Certificate {
  bool run = false;
  bool certified = false;  ///< the sequential test's lower bound reached the probability
  uint64_t runs = 0, successes = 0, seed = 0;
  double success_rate = 0;
  std::array<double, 2> wilson95{0, 0};  ///< 95 % Wilson interval of all runs made
  double alpha = 0;        ///< the test's error (its share of kCertificateError)
  int looks = 0;           ///< looks allowed (the first at alpha / 2, the others sharing the rest)
  double look_error = 0;   ///< the error of the last look made
  double lower_bound = 0;  ///< Clopper-Pearson lower bound at look_error of the runs made
};

/// Limits of step 2 that ended or skipped something (named in RobustResult::message).
struct RobustLimitsHit {
  int step2_iterations = 0;         ///< passes of step 2 ended by max_step2_iterations
  int replans_skipped_by_size = 0;  ///< Case 2 re-plans skipped: more than max_codes_for_replan codes
};

/// A segment between two relocalisations of the chosen placement, with its estimated success.
struct SegmentEstimate {
  std::size_t from = 0, to = 0;  ///< pose indices of the returned path
  double success = 1;
};

struct RobustStats {
  double plain_ms = 0, robust_ms = 0, relocalisation_ms = 0, certificate_ms = 0, time_ms = 0;
  double replan_ms = 0;  ///< of robust_ms: the Case 2 re-plans (a model without the risk codes, its cache, A*)
  int cases[4] = {0, 0, 0, 0};  ///< tracks met per TrackCase (Free counts the free ones of the last pass)
  int intermediate_points = 0;
  int replans = 0;
  int relocalisations = 0;  ///< besides start and goal
  int drive_splits = 0;     ///< poses inserted in drives for a relocalisation there
  int positions_moved = 0;  ///< rotation positions moved away from obstacles (centre_positions)
  double centring_ms = 0;   ///< time of centre_positions
  int rounds = 0;           ///< rounds of the relocalisation step
  int tests = 0;            ///< certificates made (the quick one of the plain path included)
  int profiles = 0;         ///< segment profiles of the relocalisation step (Monte Carlo)
  int covariance_profiles = 0;  ///< segment estimates of the covariance placement
  bool placed_by_covariance = false;  ///< the last placement is the covariance estimate's
  uint64_t profile_runs = 0;  ///< runs per profile of the last placement (raised where needed, up to max_profile_runs)
  /// The relocalisation step's estimate of the chosen placement's success.
  double estimated_success = 0;
  std::vector<SegmentEstimate> segments;  ///< of the last placement made
  /// The count of a simple rule: one relocalisation at every intermediate turn position.
  int relocalisations_one_per_turn = 0;
  double k_paper = 0, k_used = 0;
  double plain_length_m = 0, length_m = 0;
  std::size_t plain_poses = 0;
  int unresolved_tracks = 0;  ///< tracks still blocked on the model after the last pass
  Certificate certificate;
  RobustLimitsHit limits_hit;
};

/// What a result's tracks are made with (result_tracks): the noise, k, the drive pieces, step 2's
/// horizon.
struct TrackSettings {
  Noise noise{};
  double k = 0, max_piece = 0.5, horizon = 15.0;
};

struct RobustResult {
  planners::PlanStatus status = planners::PlanStatus::NoPath;
  std::vector<planners::Pose> poses;
  std::vector<int> relocalize;  ///< sorted, with 0 and the last index
  double claimed_probability = 0;
  bool certified = false;
  planners::PlanResult plain;  ///< step 1's result
  RobustStats stats;
  TrackSettings track_settings;  ///< the returned path's tracks: result_tracks
  std::vector<geometry::Vec2> intermediate_points;
  std::vector<RiskNode> risk_nodes;
  std::string message;
  [[nodiscard]] bool solved() const { return status == planners::PlanStatus::Solved; }
};

/// The certificate's stated error: the probability that plan_robust claims a path whose success
/// probability is below the one asked (split over its tests), or that certify_path certifies one.
inline constexpr double kCertificateError = 0.025;

/// The error of plan_robust's test `index` (0: the plain path's quick test; 1, 2, ...: the
/// rounds'): kCertificateError / 8, then 5/8 for the first round, the last 2/8 shared by the
/// other rounds (7/8 for the first when max_rounds <= 1). They sum to kCertificateError.
[[nodiscard]] double test_error(int index, int max_rounds);

/// The certificate alone: `simulate` in up to 8 sequential looks, after n0, 1.5 n0, 1.5^2 n0, ...
/// runs and the last after max(runs, the one before) (at most 200000; n0 the fewest runs that can
/// certify at the first look's error), certified when the Clopper-Pearson lower bound at the
/// look's error (the first kCertificateError / 2, the others kCertificateError / 14) reaches
/// `probability`.
[[nodiscard]] Certificate certify_path(const validation::ExactWorld& world, const std::vector<planners::Pose>& poses,
                                       const std::vector<int>& relocalize, const Noise& noise, double probability,
                                       uint64_t runs, uint64_t seed, const planners::StopCondition& stop = {});

/// The covariance placement's estimate (Placement::CovarianceEstimate): out[j], the estimated
/// failure of the motions from pose `from` to pose j with the pose error drawn afresh at `from`
/// (0 for j < from), from the error's covariance and the exact nearest obstacle points along
/// the path; no Monte Carlo.
[[nodiscard]] std::vector<double> covariance_failures(const validation::ExactWorld& world,
                                                      const std::vector<planners::Pose>& poses, std::size_t from,
                                                      const Noise& noise);

/// The optimisation of plan_robust's relocalisation step. Nodes 0..n-1 along a path: 0 the start
/// and n-1 the goal's arrival, both relocalised and not counted; weight(a, b) (a < b) is -log of
/// the estimated success of the segment a -> b (the pose error drawn afresh at a and at b),
/// infinite when unusable, and once infinite for some b infinite for every later one. Chooses
/// the fewest intermediate nodes whose segments' weights sum to at most `budget`, and among those
/// the least sum; when no choice reaches the budget, the least sum over all counts tried.
struct RelocalisationChoice {
  bool feasible = false;
  int count = -1;                  ///< intermediate relocalisations (-1: the goal is unreachable)
  double total = 0;                ///< the segments' summed weight
  std::vector<std::size_t> nodes;  ///< the chosen intermediate nodes, ascending
};
[[nodiscard]] RelocalisationChoice fewest_relocalisations(std::size_t n,
                                                          const std::function<double(std::size_t, std::size_t)>& weight,
                                                          double budget);

/// plan_robust's centring (RobustOptions::centre_positions, an extension): rotation positions of
/// `poses` whose motions keep less than `below` m of clearance (ExactWorld::step_margin) move to
/// where they keep more; every move passes the model check. Returns the positions moved.
int centre_positions(const validation::ExactWorld& world, const cspace::Model& model, const cspace::GridFrame& frame,
                     std::vector<planners::Pose>& poses, double below,
                     const planners::StopCondition& stop = planners::StopCondition{});

/// k for the rule (n_tracks: the tracks of the path, for the union bound).
[[nodiscard]] double k_for(KRule rule, double probability, std::size_t n_tracks);

/// Section 8.3 on a model (through its cache) with the exact world for the certificate.
/// Throws std::invalid_argument on a probability outside (0, 1) or non-finite poses.
[[nodiscard]] RobustResult plan_robust(const planners::ModelCache& cache, const validation::ExactWorld& world,
                                       const planners::Pose& start, const planners::Pose& goal,
                                       const RobustOptions& options = {});

/// The tracks of a result's path as step 2 sees them (the error of at most its horizon of
/// travel), for the picture and the statistics; made on demand, outside the planning's time.
[[nodiscard]] std::vector<TrackPiece> result_tracks(const cspace::Model& model, const cspace::GridFrame& frame,
                                                    const RobustResult& r);

/// The tracks of a path under a relocalisation set with a given k (what step 2 checks; the error
/// restarts after `horizon` metres of travel, as step 2's does).
[[nodiscard]] std::vector<TrackPiece> path_tracks(const cspace::Model& model, const cspace::GridFrame& frame,
                                                  const std::vector<planners::Pose>& poses,
                                                  const std::vector<int>& relocalize, const Noise& noise, double k,
                                                  double max_piece = 0.5,
                                                  double horizon = std::numeric_limits<double>::infinity());

}  // namespace mvnplan::robust
