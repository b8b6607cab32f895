// Section 8.3, the robust planner: step 1 (plan), step 2 (tracks, Cases 1-3, intermediate
// points, risk, re-plan, relocalisation), then the Monte Carlo certificate (planner.hpp).
#include "mvnplan/robust/planner.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "mvnplan/core/angle.hpp"
#include "mvnplan/core/stopwatch.hpp"
#include "mvnplan/mvn/code.hpp"
#include "mvnplan/validation/monte_carlo.hpp"

namespace mvnplan::robust {
namespace {

using geometry::Vec2;
using planners::Pose;

bool is_rotation(const Pose& a, const Pose& b) { return std::hypot(b.x - a.x, b.y - a.y) <= 1e-9; }

double path_length(const std::vector<Pose>& poses, std::size_t from = 0) {
  double s = 0;
  for (std::size_t i = from; i + 1 < poses.size(); ++i) s += std::hypot(poses[i + 1].x - poses[i].x, poses[i + 1].y - poses[i].y);
  return s;
}

// The path being made robust: poses with a relocalisation flag and an intermediate-point flag.
struct Work {
  std::vector<Pose> poses;
  std::vector<uint8_t> reloc, intermediate;
  void insert(std::size_t at, const std::vector<Pose>& added, uint8_t as_intermediate) {
    poses.insert(poses.begin() + static_cast<std::ptrdiff_t>(at), added.begin(), added.end());
    reloc.insert(reloc.begin() + static_cast<std::ptrdiff_t>(at), added.size(), 0);
    intermediate.insert(intermediate.begin() + static_cast<std::ptrdiff_t>(at), added.size(), as_intermediate);
  }
};

// The paper relocalises at the goal: at the first pose of the path's final stay at the goal
// position (before the last rotation to the goal heading).
void mark_goal_relocalisation(Work& w) {
  if (w.poses.size() < 2) return;
  std::size_t g = w.poses.size() - 1;
  while (g > 0 && is_rotation(w.poses[g - 1], w.poses[g])) --g;
  if (g > 0) w.reloc[g] = 1;
}

// One checked piece of a motion's track, with the covariances at its ends.
struct Piece {
  double s0 = 0, s1 = 0;  // distances along the drive (0 for a rotation)
  Covariance c0, c1;
  Ellipse e0, e1;
  Track track;
  double lo = 0, hi = 0;
  TrackCheck check;
  [[nodiscard]] bool blocked() const { return !check.region_free; }
};

// The tracks of motion poses[m] -> poses[m + 1] from covariance c (at poses[m]); *c_end gets
// the covariance at poses[m + 1].
std::vector<Piece> motion_pieces(const cspace::Model& model, const cspace::GridFrame& frame, const Pose& a,
                                 const Pose& b, const Covariance& c, const Noise& noise, double k, double max_piece,
                                 Covariance* c_end) {
  std::vector<Piece> out;
  if (is_rotation(a, b)) {
    const double d = wrap_angle(b.theta - a.theta);
    Piece p;
    p.c0 = c;
    p.c1 = after_rotation(c, d, noise);
    p.e0 = position_ellipse(p.c0, {a.x, a.y}, k);
    p.e1 = p.e0;
    p.track = track_between(p.e0, p.e1);
    const double spread = k * std::sqrt(std::max(p.c1(2, 2), 0.0));
    p.lo = std::min(a.theta, a.theta + d) - spread;
    p.hi = std::max(a.theta, a.theta + d) + spread;
    p.check = check_track_on_model(model, frame, p.track.hull, p.track.t1, p.track.t2, p.lo, p.hi);
    *c_end = p.c1;
    out.push_back(std::move(p));
    return out;
  }
  const double dist = std::hypot(b.x - a.x, b.y - a.y);
  const int n = std::max(1, static_cast<int>(std::ceil(dist / max_piece - 1e-9)));
  const double ct = std::cos(a.theta), st = std::sin(a.theta);
  Covariance cur = c;
  for (int i = 0; i < n; ++i) {
    Piece p;
    p.s0 = dist * i / n;
    p.s1 = dist * (i + 1) / n;
    p.c0 = cur;
    p.c1 = after_drive(cur, a.theta, p.s1 - p.s0, noise);
    cur = p.c1;
    p.e0 = position_ellipse(p.c0, {a.x + p.s0 * ct, a.y + p.s0 * st}, k);
    p.e1 = position_ellipse(p.c1, {a.x + p.s1 * ct, a.y + p.s1 * st}, k);
    p.track = track_between(p.e0, p.e1);
    const double spread = k * std::sqrt(std::max(p.c1(2, 2), 0.0));
    p.lo = a.theta - spread;
    p.hi = a.theta + spread;
    p.check = check_track_on_model(model, frame, p.track.hull, p.track.t1, p.track.t2, p.lo, p.hi);
    out.push_back(std::move(p));
  }
  *c_end = cur;
  return out;
}

// The covariance after poses a -> b (as motion_pieces computes it, without the checks).
Covariance propagate(const Pose& a, const Pose& b, const Covariance& c, const Noise& noise, double max_piece) {
  if (is_rotation(a, b)) return after_rotation(c, wrap_angle(b.theta - a.theta), noise);
  const double dist = std::hypot(b.x - a.x, b.y - a.y);
  const int n = std::max(1, static_cast<int>(std::ceil(dist / max_piece - 1e-9)));
  Covariance cur = c;
  for (int i = 0; i < n; ++i) cur = after_drive(cur, a.theta, dist * (i + 1) / n - dist * i / n, noise);
  return cur;
}

std::size_t blocked_cells(const std::vector<Piece>& pieces) {
  std::size_t n = 0;
  for (const auto& p : pieces) n += p.check.blocked_cells.size();
  return n;
}

// The blocked cells of a piece in the frame of the drive from `a` (along, lateral: + left).
struct Local {
  double along, lateral;
  Vec2 world;
};
std::vector<Local> local_cells(const cspace::GridFrame& frame, const Piece& p, const Pose& a) {
  std::vector<Local> out;
  const double ct = std::cos(a.theta), st = std::sin(a.theta);
  for (auto [i, j] : p.check.blocked_cells) {
    const Vec2 w{frame.x_of(i + 0.5), frame.y_of(j + 0.5)};
    out.push_back({(w.x - a.x) * ct + (w.y - a.y) * st, -(w.x - a.x) * st + (w.y - a.y) * ct, w});
  }
  return out;
}

// Which side of the axis a blocked piece is treated on (+1 left = T1, -1 right = T2).
int treated_side(const Piece& p, const std::vector<Local>& cells, const Pose& a) {
  const double ct = std::cos(a.theta), st = std::sin(a.theta);
  switch (p.check.result) {
    case TrackCase::OneSide: return p.check.t1_hit ? 1 : -1;
    case TrackCase::BothSides: {
      // Case 2: "the closest collision point on T1 or T2 from their origin".
      const double a1 = (p.check.t1_point.x - a.x) * ct + (p.check.t1_point.y - a.y) * st;
      const double a2 = (p.check.t2_point.x - a.x) * ct + (p.check.t2_point.y - a.y) * st;
      return a1 <= a2 ? 1 : -1;
    }
    default: {
      // Case 3: the side of the axis the obstacle inside the track lies on.
      double sum = 0;
      for (const auto& c : cells) sum += c.lateral;
      return sum >= 0 ? 1 : -1;
    }
  }
}

class Step2 {
 public:
  Step2(const planners::ModelCache& cache, const RobustOptions& o, Work& work, RobustStats& stats,
        std::vector<RiskNode>& risk)
      : model_(cache.model()), frame_(cache.frame()), o_(o), w_(work), stats_(stats), risk_(risk) {}

  // Section 8.3 step 2 over the whole path with radius k.
  void run(double k, const Pose& goal) {
    k_ = k;
    mark_goal_relocalisation(w_);
    const Covariance initial = initial_covariance(o_.noise);
    Covariance c = initial;
    std::size_t m = 0;
    int tries = 0;
    bool risk_done = false;
    int guard = 0;
    while (m + 1 < w_.poses.size()) {
      if (guard++ >= o_.max_step2_iterations) {
        ++stats_.limits_hit.step2_iterations;  // the cap ended this pass; named in the message
        break;
      }
      if ((guard & 15) == 0 && o_.mvn.limits.stop.reached()) break;  // plan_robust reports the timeout
      if (m > 0 && w_.reloc[m]) c = initial;
      Covariance c_end;
      const auto pieces = pieces_of(m, c, &c_end);
      const auto first = std::find_if(pieces.begin(), pieces.end(), [](const Piece& p) { return p.blocked(); });
      if (first == pieces.end()) {
        ++stats_.cases[static_cast<int>(TrackCase::Free)];
        c = c_end, ++m, tries = 0, risk_done = false;
        continue;
      }
      const TrackCase met = first->check.result;
      ++stats_.cases[static_cast<int>(met)];
      const bool drive = !is_rotation(w_.poses[m], w_.poses[m + 1]);
      // Cases 1, 3 and the first treatment of Case 2: an intermediate point.
      if (drive && tries < o_.max_intermediate_per_motion) {
        ++tries;
        if (intermediate_point(m, c, pieces, *first)) {
          ++stats_.intermediate_points;
          continue;
        }
      }
      // Case 2 still colliding: the risk coefficient and A* again from the prefix.
      if (met == TrackCase::BothSides && !risk_done) {
        risk_done = true;
        if (const auto from = risk_and_replan(m, *first, goal)) {
          m = *from;  // the replaced part is checked from its start
          mark_goal_relocalisation(w_);
          c = covariance_at(m);
          tries = 0;
          risk_done = false;
          continue;
        }
      }
      // Relocalisation at the track's start, else just before the blocked piece.
      if (m > 0 && !w_.reloc[m]) {
        w_.reloc[m] = 1;
        ++stats_.relocalisations;
        continue;
      }
      if (drive && first->s0 >= 2 * frame_.resolution) {
        const Pose a = w_.poses[m];
        const Pose split{a.x + first->s0 * std::cos(a.theta), a.y + first->s0 * std::sin(a.theta), a.theta};
        w_.insert(m + 1, {split}, 0);
        w_.reloc[m + 1] = 1;
        ++stats_.relocalisations;
        ++stats_.drive_splits;
        continue;  // motion m (now shorter) is checked again
      }
      ++stats_.unresolved_tracks;
      c = c_end, ++m, tries = 0, risk_done = false;
    }
  }

 private:
  std::vector<Piece> pieces_of(std::size_t m, const Covariance& c, Covariance* c_end) const {
    return motion_pieces(model_, frame_, w_.poses[m], w_.poses[m + 1], c, o_.noise, k_, o_.max_piece, c_end);
  }

  // Case 1 (and 2, 3): slide toward the track axis until the obstacle leaves the track; the
  // matching point P of the axis becomes an intermediate point between X_{i-1} and X_i.
  bool intermediate_point(std::size_t m, const Covariance& c, const std::vector<Piece>& pieces, const Piece& hit) {
    const Pose a = w_.poses[m], b = w_.poses[m + 1];
    const double dist = std::hypot(b.x - a.x, b.y - a.y);
    if (dist < 6 * frame_.resolution) return false;
    const auto cells = local_cells(frame_, hit, a);
    if (cells.empty()) return false;
    const int side = treated_side(hit, cells, a);
    double along = 1e300;
    for (const auto& l : cells) {
      if (l.lateral * side >= 0) along = std::min(along, l.along);
    }
    if (along == 1e300) along = cells.front().along;
    along = std::clamp(along, 0.2 * dist, 0.8 * dist);
    // The track's half-width across the axis at the blocked piece's end.
    const Eigen::Vector2d normal(-std::sin(a.theta), std::cos(a.theta));
    const double half = k_ * std::sqrt(std::max(normal.dot(hit.c1.topLeftCorner<2, 2>() * normal), 0.0));
    double depth = frame_.resolution;
    for (const auto& l : cells) {
      if (l.lateral * side >= 0) depth = std::max(depth, half - std::abs(l.lateral) + 0.75 * frame_.resolution);
    }
    const std::size_t before = blocked_cells(pieces);
    std::vector<Pose> best;
    std::size_t best_blocked = before;
    Vec2 best_point{};
    for (double f : {1.0, 0.5, 1.5}) {
      const double slide = depth * f;
      const Vec2 p{a.x + along * std::cos(a.theta) - side * slide * normal.x(),
                   a.y + along * std::sin(a.theta) - side * slide * normal.y()};
      const std::vector<Pose> sub = planners::detour_through(a, p.x, p.y, b);
      if (!planners::check_path_on_model(model_, frame_, sub)) continue;
      Covariance cc = c, next;
      std::size_t blocked = 0;
      for (std::size_t i = 0; i + 1 < sub.size(); ++i) {
        blocked += blocked_cells(motion_pieces(model_, frame_, sub[i], sub[i + 1], cc, o_.noise, k_, o_.max_piece, &next));
        cc = next;
      }
      if (blocked < best_blocked) best_blocked = blocked, best = sub, best_point = p;
    }
    if (best.empty()) return false;
    // Replace poses[m] -> poses[m + 1] by the sub-path (its end points are those two poses).
    std::vector<Pose> inner(best.begin() + 1, best.end() - 1);
    w_.insert(m + 1, inner, 0);
    for (std::size_t i = 0; i < inner.size(); ++i) {
      if (std::hypot(inner[i].x - best_point.x, inner[i].y - best_point.y) < 1e-12) {
        w_.intermediate[m + 1 + i] = 1;
        break;
      }
    }
    return true;
  }

  // Case 2: R = M*/M at the blocked piece's end (M: major axis of the ellipse there; M*: the
  // same ellipse scaled to touch T, the blocked point closest to the axis). The code holding X_i
  // is weighed by 1/R and A* runs again from the prefix: from the start of the drive that leads
  // to the blocked piece (for a rotation, the drive into its position). Returns the pose index
  // the path was replaced from.
  std::optional<std::size_t> risk_and_replan(std::size_t m, const Piece& hit, const Pose& goal) {
    const Pose a = w_.poses[m], b = w_.poses[m + 1];
    const auto cells = local_cells(frame_, hit, a);
    if (cells.empty()) return std::nullopt;
    const Eigen::Matrix2d cxy = hit.c1.topLeftCorner<2, 2>();
    const auto mahalanobis = [&](Vec2 t) {
      const Eigen::Vector2d d(t.x - hit.e1.centre.x, t.y - hit.e1.centre.y);
      return cxy.determinant() > 0 ? std::sqrt(std::max(d.dot(cxy.inverse() * d), 0.0)) : 0.0;
    };
    // T: of each blocked cell, its point nearest the ellipse's centre (the obstacle may be
    // anywhere in the cell).
    double closest = 1e300;
    const double h = 0.5 * frame_.resolution;
    for (const auto& l : cells) {
      const Vec2 t{std::clamp(hit.e1.centre.x, l.world.x - h, l.world.x + h),
                   std::clamp(hit.e1.centre.y, l.world.y - h, l.world.y + h)};
      closest = std::min(closest, mahalanobis(t));
    }
    const double risk = std::clamp(closest / k_, 1e-3, 1.0);
    const auto code = code_holding(b);
    if (!code) return std::nullopt;
    const auto known = std::find_if(risk_.begin(), risk_.end(), [&](const RiskNode& r) { return r.code == *code; });
    double weight = risk;
    if (known == risk_.end()) {
      risk_.push_back({*code, risk});
    } else {
      known->risk = weight = std::min(known->risk, risk);
    }
    if (stats_.replans >= o_.max_replans) return std::nullopt;
    if (model_.codes.size() > o_.max_codes_for_replan) {
      ++stats_.limits_hit.replans_skipped_by_size;  // named in the message
      return std::nullopt;
    }
    // The prefix ends where the drive toward X_i starts.
    std::size_t from = m;
    if (is_rotation(a, b)) {
      while (from > 0 && is_rotation(w_.poses[from - 1], w_.poses[from])) --from;
      if (from == 0) return std::nullopt;
      --from;
    }
    if (m + 2 >= w_.poses.size() || code_holding(w_.poses[from]) == code || code_holding(goal) == code) {
      return std::nullopt;
    }
    // A* again from the prefix: the penalised code weighs 1/R on the cost of reaching it; the
    // search on the model without the risk codes finds the best way around, which replaces the
    // rest of the path when it costs less than the way through the code with its penalty.
    cspace::Model reduced;
    reduced.space = model_.space;
    std::vector<std::size_t> removed;
    for (const auto& r : risk_) removed.push_back(r.code);
    std::sort(removed.begin(), removed.end());
    for (std::size_t i = 0; i < model_.codes.size(); ++i) {
      if (!std::binary_search(removed.begin(), removed.end(), i)) reduced.codes.push_back(model_.codes[i]);
    }
    reduced.tree = mvn::MvnTree(reduced.space);
    reduced.tree.insert_all(reduced.codes);
    ++stats_.replans;
    planners::PlanResult alt;
    try {
      const planners::ModelCache cache(reduced, frame_);
      alt = planners::plan_mvn(cache, w_.poses[from], goal, o_.mvn);
    } catch (const std::invalid_argument&) {
      return std::nullopt;
    }
    if (!alt.solved()) return std::nullopt;
    const double into = path_length(std::vector<Pose>(w_.poses.begin() + static_cast<std::ptrdiff_t>(from),
                                                      w_.poses.begin() + static_cast<std::ptrdiff_t>(m + 2)));
    const double through = into / weight + path_length(w_.poses, m + 1);
    if (path_length(alt.poses) >= through) return std::nullopt;
    w_.poses.resize(from + 1);
    w_.reloc.resize(from + 1);
    w_.intermediate.resize(from + 1);
    w_.insert(from + 1, std::vector<Pose>(alt.poses.begin() + 1, alt.poses.end()), 0);
    return from;
  }

  // The covariance at poses[m] under the current relocalisations.
  Covariance covariance_at(std::size_t m) const {
    const Covariance initial = initial_covariance(o_.noise);
    Covariance c = initial;
    for (std::size_t i = 0; i < m; ++i) {
      if (i > 0 && w_.reloc[i]) c = initial;
      c = propagate(w_.poses[i], w_.poses[i + 1], c, o_.noise, o_.max_piece);
    }
    return c;
  }

  std::optional<std::size_t> code_holding(const Pose& p) const {
    const int64_t i = frame_.cell_x(p.x), j = frame_.cell_y(p.y);
    if (i < 0 || j < 0 || i >= frame_.side() || j >= frame_.side()) return std::nullopt;
    const mvn::Code q = mvn::Code::cell(model_.space, {static_cast<uint32_t>(i), static_cast<uint32_t>(j),
                                                       static_cast<uint32_t>(frame_.sector_of(p.theta))});
    std::optional<std::size_t> found;
    model_.tree.for_each_intersecting(q, [&](const mvn::Code&, mvn::MvnTree::Value v) { found = v; });
    return found;
  }

  const cspace::Model& model_;
  const cspace::GridFrame& frame_;
  const RobustOptions& o_;
  Work& w_;
  RobustStats& stats_;
  std::vector<RiskNode>& risk_;
  double k_ = 1;
};

std::vector<int> reloc_indices(const Work& w) {
  std::vector<int> out{0};
  for (std::size_t i = 1; i + 1 < w.poses.size(); ++i) {
    if (w.reloc[i]) out.push_back(static_cast<int>(i));
  }
  if (w.poses.size() > 1) out.push_back(static_cast<int>(w.poses.size() - 1));
  return out;
}

// The Wilson score interval at z.
std::array<double, 2> wilson(uint64_t successes, uint64_t runs, double z) {
  if (runs == 0) return {0.0, 1.0};
  const double n = static_cast<double>(runs), p = static_cast<double>(successes) / n;
  const double denom = 1 + z * z / n;
  const double centre = (p + z * z / (2 * n)) / denom;
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom;
  return {successes == 0 ? 0.0 : std::max(0.0, centre - half), successes == runs ? 1.0 : std::min(1.0, centre + half)};
}

// The certificate, sequential: up to kLooks batches (10, 25, 50, 75, 100 % of the runs in all);
// after each, the Wilson interval of all runs so far at z = 2.576 (one-sided 0.5 % per look, so at most
// 2.5 % over the looks, as the one-sided error of a single 95 % interval). It stops as soon as
// the lower bound reaches p (certified) or the upper bound falls below it (not certifiable).
// The interval reported is the plain 95 % Wilson interval of all runs made.
constexpr int kLooks = 5;
constexpr double kLookZ = 2.5758293035489;

Certificate certify_runs(const validation::ExactWorld& world, const std::vector<Pose>& path,
                         const std::vector<int>& relocalize, const Noise& model_noise, double probability,
                         uint64_t runs, uint64_t seed, const planners::StopCondition& stop,
                         std::vector<uint64_t>* first_collisions) {
  // Enough runs that a path never failing can be certified: n >= 2 z^2 / (1 - p).
  const auto needed = static_cast<uint64_t>(std::ceil(2 * kLookZ * kLookZ / (1 - probability)));
  const uint64_t total = std::min<uint64_t>(std::max(runs, needed), 200'000);
  // Cumulative runs after each look: 10, 25, 50, 75 and 100 % of the total (a clear path is
  // certified after the first look).
  constexpr double kShare[kLooks] = {0.10, 0.25, 0.50, 0.75, 1.0};
  Certificate c;
  c.run = true;
  c.seed = seed;
  bool certified = false;
  first_collisions->clear();
  for (int look = 0; look < kLooks; ++look) {
    if (look > 0 && stop.reached()) break;  // the claim then rests on the runs made
    const uint64_t until = std::max<uint64_t>(c.runs + 1, static_cast<uint64_t>(std::ceil(kShare[look] * static_cast<double>(total))));
    const auto r = validation::simulate(world, path, relocalize, model_noise, until - c.runs,
                                        seed + 7919ULL * static_cast<uint64_t>(look));
    c.runs += r.runs;
    c.successes += r.successes;
    first_collisions->resize(r.first_collision_at.size(), 0);
    for (std::size_t i = 0; i < r.first_collision_at.size(); ++i) (*first_collisions)[i] += r.first_collision_at[i];
    const auto bounds = wilson(c.successes, c.runs, kLookZ);
    if (bounds[0] >= probability) {
      certified = true;
      break;
    }
    if (bounds[1] < probability) break;
  }
  c.success_rate = static_cast<double>(c.successes) / static_cast<double>(c.runs);
  c.wilson95 = validation::wilson_interval(c.successes, c.runs);
  c.certified = certified;
  return c;
}

Certificate certify(const validation::ExactWorld& world, const Work& w, const RobustOptions& o,
                    std::vector<uint64_t>* first_collisions) {
  return certify_runs(world, w.poses, reloc_indices(w), o.noise, o.probability, o.certificate_runs, o.seed,
                      o.mvn.limits.stop, first_collisions);
}

}  // namespace

Certificate certify_path(const validation::ExactWorld& world, const std::vector<Pose>& poses,
                         const std::vector<int>& relocalize, const Noise& noise, double probability, uint64_t runs,
                         uint64_t seed, const planners::StopCondition& stop) {
  if (!(probability > 0 && probability < 1)) throw std::invalid_argument("certify_path: the probability must be in (0, 1)");
  std::vector<uint64_t> first;
  return certify_runs(world, poses, relocalize, noise, probability, runs, seed, stop, &first);
}

double k_for(KRule rule, double probability, std::size_t n_tracks) {
  if (rule == KRule::Paper || n_tracks <= 1) return std::sqrt(chi_square_quantile(probability, 2));
  return std::sqrt(chi_square_quantile(1.0 - (1.0 - probability) / static_cast<double>(n_tracks), 2));
}

std::vector<TrackPiece> path_tracks(const cspace::Model& model, const cspace::GridFrame& frame,
                                    const std::vector<Pose>& poses, const std::vector<int>& relocalize,
                                    const Noise& noise, double k, double max_piece) {
  std::vector<TrackPiece> out;
  std::vector<uint8_t> reset(poses.size(), 0);
  for (int i : relocalize) {
    if (i > 0 && static_cast<std::size_t>(i) < poses.size()) reset[static_cast<std::size_t>(i)] = 1;
  }
  const Covariance initial = initial_covariance(noise);
  Covariance c = initial;
  for (std::size_t m = 0; m + 1 < poses.size(); ++m) {
    if (reset[m]) c = initial;
    Covariance next;
    for (auto& p : motion_pieces(model, frame, poses[m], poses[m + 1], c, noise, k, max_piece, &next)) {
      out.push_back({m, p.e0, p.e1, p.track, p.lo, p.hi, p.check.result});
    }
    c = next;
  }
  return out;
}

RobustResult plan_robust(const planners::ModelCache& cache, const validation::ExactWorld& world, const Pose& start,
                         const Pose& goal, const RobustOptions& options) {
  if (!(options.probability > 0 && options.probability < 1)) {
    throw std::invalid_argument("plan_robust: the probability must be in (0, 1)");
  }
  const auto t0 = std::chrono::steady_clock::now();
  RobustResult out;
  auto& st = out.stats;
  const planners::StopCondition& stop = options.mvn.limits.stop;
  // Step 1: the path of section 7.
  out.plain = planners::plan_mvn(cache, start, goal, options.mvn);
  st.plain_ms = ms_since(t0);
  out.status = out.plain.status;
  out.message = out.plain.message;
  if (!out.plain.solved()) {
    st.time_ms = ms_since(t0);
    return out;
  }
  Work w;
  w.poses = planners::without_repeats(out.plain.poses);
  w.reloc.assign(w.poses.size(), 0);
  w.intermediate.assign(w.poses.size(), 0);
  st.plain_poses = w.poses.size();
  st.plain_length_m = path_length(w.poses);
  st.k_paper = k_for(KRule::Paper, options.probability, 1);
  double k = k_for(options.k_rule, options.probability, w.poses.size() - 1);
  Step2 step2(cache, options, w, st, out.risk_nodes);
  const auto t1 = std::chrono::steady_clock::now();
  step2.run(k, goal);
  st.robust_ms = ms_since(t1);
  if (options.certify) {
    const auto t2 = std::chrono::steady_clock::now();
    std::vector<uint64_t> first;
    st.certificate = certify(world, w, options, &first);
    while (!st.certificate.certified && st.rounds < options.max_rounds && !stop.reached()) {
      ++st.rounds;
      // Repair where the runs fail first: relocalise at the start of that motion (or split it
      // and relocalise before its second half), then a wider k and step 2 again.
      const auto worst = std::max_element(first.begin(), first.end());
      if (worst != first.end() && *worst > 0) {
        const auto m = static_cast<std::size_t>(worst - first.begin());
        if (m > 0 && !w.reloc[m]) {
          w.reloc[m] = 1;
          ++st.relocalisations;
        } else if (m + 1 < w.poses.size() && !is_rotation(w.poses[m], w.poses[m + 1]) &&
                   std::hypot(w.poses[m + 1].x - w.poses[m].x, w.poses[m + 1].y - w.poses[m].y) >
                       4 * cache.frame().resolution) {
          const Pose a = w.poses[m], b = w.poses[m + 1];
          w.insert(m + 1, {Pose{(a.x + b.x) / 2, (a.y + b.y) / 2, a.theta}}, 0);
          w.reloc[m + 1] = 1;
          ++st.relocalisations;
          ++st.drive_splits;
        }
      }
      k *= options.k_growth;
      const auto t3 = std::chrono::steady_clock::now();
      step2.run(k, goal);
      st.robust_ms += ms_since(t3);
      st.certificate = certify(world, w, options, &first);
    }
    if (!st.certificate.certified && !stop.reached()) {
      // Last resort: drives split into pieces of at most max_piece, a relocalisation at every pose.
      for (std::size_t i = 0; i + 1 < w.poses.size(); ++i) {
        const Pose a = w.poses[i], b = w.poses[i + 1];
        const double d = std::hypot(b.x - a.x, b.y - a.y);
        if (is_rotation(a, b) || d <= options.max_piece) continue;
        const int n = static_cast<int>(std::ceil(d / options.max_piece - 1e-9));
        std::vector<Pose> splits;
        for (int j = 1; j < n; ++j) {
          const double t = d * j / n;
          splits.push_back({a.x + t * std::cos(a.theta), a.y + t * std::sin(a.theta), a.theta});
        }
        w.insert(i + 1, splits, 0);
        st.drive_splits += static_cast<int>(splits.size());
        i += splits.size();
      }
      for (std::size_t i = 1; i + 1 < w.poses.size(); ++i) {
        if (!w.reloc[i]) w.reloc[i] = 1, ++st.relocalisations;
      }
      ++st.rounds;
      st.certificate = certify(world, w, options, &first);
    }
    bool selected = st.rounds > 0;
    if (options.prune_relocalisations && st.certificate.certified && !stop.reached()) {
      // Drop added relocalisations one by one (the latest first) while the certificate holds.
      std::size_t arrival = w.poses.size() - 1;
      while (arrival > 0 && is_rotation(w.poses[arrival - 1], w.poses[arrival])) --arrival;
      for (std::size_t i = w.poses.size() - 1; i-- > 1;) {
        if (!w.reloc[i] || i == arrival) continue;
        w.reloc[i] = 0;
        const Certificate c = certify(world, w, options, &first);
        if (c.certified) {
          st.certificate = c;
          --st.relocalisations;
          ++st.pruned_relocalisations;
          selected = true;
        } else {
          w.reloc[i] = 1;
        }
      }
    }
    if (selected && !stop.reached()) {
      // The path was chosen among several by their certificates: the claim rests on a fresh
      // one, with another seed, of the path finally chosen.
      RobustOptions fresh = options;
      fresh.seed = options.seed + 1'000'003;
      st.certificate = certify(world, w, fresh, &first);
      st.confirmed = true;
    }
    st.certificate_ms = ms_since(t2);
    if (selected && !st.confirmed) st.certificate.certified = false;  // chosen, never confirmed: no claim
    out.certified = st.certificate.certified;
    out.claimed_probability =
        out.certified ? options.probability : std::floor(wilson(st.certificate.successes, st.certificate.runs, kLookZ)[0] * 1000.0) / 1000.0;
  } else {
    // Uncertified: no claim is made (claimed_probability stays 0, certified false).
    out.certified = false;
    out.claimed_probability = 0;
  }
  st.k_used = k;
  // The whole path must still pass the model check (every motion was checked when it was made).
  const auto check = planners::check_path_on_model(cache.model(), cache.frame(), w.poses);
  if (!check) {
    out.status = planners::PlanStatus::NoPath;
    out.message = "robust path failed the model check: " + check.reason;
    out.poses.clear();
    st.time_ms = ms_since(t0);
    return out;
  }
  if (stop.reached() && !out.certified) {
    // The time limit ended the repairs: the path so far with the claim its runs support.
    out.status = planners::PlanStatus::Timeout;
    out.message = "timeout: the time limit ended the robust planning; the claim is the certificate's lower bound";
  }
  // Limits that ended or skipped something, named.
  if (st.limits_hit.step2_iterations > 0) {
    out.message += std::string(out.message.empty() ? "" : "; ") + "step 2 ended " +
                   std::to_string(st.limits_hit.step2_iterations) + " pass(es) at its iteration cap (" +
                   std::to_string(options.max_step2_iterations) + ")";
  }
  if (st.limits_hit.replans_skipped_by_size > 0) {
    out.message += std::string(out.message.empty() ? "" : "; ") + std::to_string(st.limits_hit.replans_skipped_by_size) +
                   " Case 2 re-plan(s) skipped: the model has more than max_codes_for_replan = " +
                   std::to_string(options.max_codes_for_replan) + " codes";
  }
  if (!options.certify) {
    out.message += std::string(out.message.empty() ? "" : "; ") + "uncertified (certify = false): no probability claimed";
  }
  out.poses = w.poses;
  out.relocalize = reloc_indices(w);
  for (std::size_t i = 0; i < w.poses.size(); ++i) {
    if (w.intermediate[i]) out.intermediate_points.push_back({w.poses[i].x, w.poses[i].y});
  }
  st.length_m = path_length(w.poses);
  out.tracks = path_tracks(cache.model(), cache.frame(), w.poses, out.relocalize, options.noise, k, options.max_piece);
  st.time_ms = ms_since(t0);
  return out;
}

}  // namespace mvnplan::robust
