// Section 8.3, the robust planner: step 1 (plan), step 2 (tracks, Cases 1-3, intermediate
// points, risk, re-plan, relocalisation), then the Monte Carlo certificate (planner.hpp).
#include "mvnplan/robust/planner.hpp"

#include <Eigen/LU>
#include <boost/math/distributions/binomial.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <thread>
#include <tuple>
#include <stdexcept>

#include "mvnplan/core/angle.hpp"
#include "mvnplan/core/number_text.hpp"
#include "mvnplan/core/spin.hpp"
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
std::vector<Piece> motion_pieces(SectorLookup& lookup, const Pose& a, const Pose& b, const Covariance& c,
                                 const Noise& noise, double k, double max_piece, Covariance* c_end) {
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
    p.check = check_track_on_model(lookup, p.track.hull, p.track.t1, p.track.t2, p.lo, p.hi);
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
    p.check = check_track_on_model(lookup, p.track.hull, p.track.t1, p.track.t2, p.lo, p.hi);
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

// The next motion's track pieces made on a second thread while step 2 checks the current one
// (the pieces depend only on the motion's poses and the covariance at its start, so those made
// ahead are the ones step 2 would make). One job at a time: step 2 posts the motion that follows
// with the covariance it will start from if the current motion is free, and takes the result
// when it reaches that motion with the same poses and covariance; else (the path changed, or the
// helper has not begun the job) it makes the pieces itself.
class PiecesAhead {
 public:
  PiecesAhead(const planners::ModelCache& cache, const Noise& noise, double max_piece)
      : lookup_(cache), noise_(noise), max_piece_(max_piece) {}

  // The helper's loop, until quit(): it makes each job posted that step 2 has not taken back.
  void serve() {
    unsigned turns = 0;
    while (!quit_.load(std::memory_order_acquire)) {
      int posted = kPosted;
      if (!state_.compare_exchange_strong(posted, kRunning, std::memory_order_acq_rel)) {
        spin_pause(turns);
        continue;
      }
      pieces_ = motion_pieces(lookup_, a_, b_, c_, noise_, k_, max_piece_, &c_end_);
      state_.store(kDone, std::memory_order_release);
    }
  }
  void quit() { quit_.store(true, std::memory_order_release); }

  // Step 2's side. post: the motion a -> b from covariance c (the last job is dropped first).
  void post(const Pose& a, const Pose& b, const Covariance& c, double k) {
    drop();
    a_ = a, b_ = b, c_ = c, k_ = k;
    state_.store(kPosted, std::memory_order_release);
  }
  // The posted job's pieces when it is a -> b from c (waiting while the helper makes them).
  std::optional<std::vector<Piece>> take(const Pose& a, const Pose& b, const Covariance& c, double k, Covariance* c_end) {
    int posted = kPosted;
    if (state_.load(std::memory_order_acquire) == kIdle) return std::nullopt;
    const bool same = a_.x == a.x && a_.y == a.y && a_.theta == a.theta && b_.x == b.x && b_.y == b.y &&
                      b_.theta == b.theta && c_ == c && k_ == k;
    if (!same) return std::nullopt;
    if (state_.compare_exchange_strong(posted, kIdle, std::memory_order_acq_rel)) return std::nullopt;  // not begun
    for (unsigned turns = 0; state_.load(std::memory_order_acquire) != kDone;) spin_pause(turns);
    state_.store(kIdle, std::memory_order_release);
    *c_end = c_end_;
    return std::move(pieces_);
  }

 private:
  // A job not begun is taken back; one begun is waited for.
  void drop() {
    int posted = kPosted;
    if (state_.compare_exchange_strong(posted, kIdle, std::memory_order_acq_rel)) return;
    for (unsigned turns = 0; state_.load(std::memory_order_acquire) == kRunning;) spin_pause(turns);
    state_.store(kIdle, std::memory_order_release);
  }
  static constexpr int kIdle = 0, kPosted = 1, kRunning = 2, kDone = 3;
  SectorLookup lookup_;  // the helper's own (answers from the cache: read only)
  const Noise& noise_;
  double max_piece_;
  std::atomic<int> state_{kIdle};
  std::atomic<bool> quit_{false};
  Pose a_{}, b_{};
  Covariance c_ = Covariance::Zero(), c_end_ = Covariance::Zero();
  double k_ = 0;
  std::vector<Piece> pieces_;
};

class Step2 {
 public:
  Step2(const planners::ModelCache& cache, const RobustOptions& o, Work& work, RobustStats& stats,
        std::vector<RiskNode>& risk, PiecesAhead* ahead = nullptr)
      : model_(cache.model()), frame_(cache.frame()), lookup_(cache), o_(o), w_(work), stats_(stats), risk_(risk),
        ahead_(ahead) {}

  // Section 8.3 step 2 over the whole path with radius k.
  // replans: whether Case 2 may run A* again from the prefix (else the risk is recorded only).
  void run(double k, const Pose& goal, bool replans) {
    k_ = k;
    replans_ = replans;
    mark_goal_relocalisation(w_);
    const Covariance initial = initial_covariance(o_.noise);
    Covariance c = initial;
    double travelled = 0;  // since the last relocalisation or horizon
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
      if (m > 0 && (w_.reloc[m] || travelled >= o_.step2_horizon)) c = initial, travelled = 0;
      Covariance c_end;
      std::optional<std::vector<Piece>> made;
      if (ahead_) made = ahead_->take(w_.poses[m], w_.poses[m + 1], c, k_, &c_end);
      if (ahead_ && m + 2 < w_.poses.size()) {
        // The next motion from the covariance it starts from when this one is free.
        Covariance next = propagate(w_.poses[m], w_.poses[m + 1], c, o_.noise, o_.max_piece);
        if (w_.reloc[m + 1] || travelled + drive_length(m) >= o_.step2_horizon) next = initial;
        ahead_->post(w_.poses[m + 1], w_.poses[m + 2], next, k_);
      }
      const auto pieces = made ? std::move(*made) : pieces_of(m, c, &c_end);
      const auto first = std::find_if(pieces.begin(), pieces.end(), [](const Piece& p) { return p.blocked(); });
      if (first == pieces.end()) {
        ++stats_.cases[static_cast<int>(TrackCase::Free)];
        travelled += drive_length(m);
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
          std::tie(c, travelled) = state_at(m);
          tries = 0;
          risk_done = false;
          continue;
        }
      }
      // What the cases cannot free is left to the relocalisation step (plan_robust).
      ++stats_.unresolved_tracks;
      travelled += drive_length(m);
      c = c_end, ++m, tries = 0, risk_done = false;
    }
  }

 private:
  std::vector<Piece> pieces_of(std::size_t m, const Covariance& c, Covariance* c_end) {
    return motion_pieces(lookup_, w_.poses[m], w_.poses[m + 1], c, o_.noise, k_, o_.max_piece, c_end);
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
        blocked += blocked_cells(motion_pieces(lookup_, sub[i], sub[i + 1], cc, o_.noise, k_, o_.max_piece, &next));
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
    if (!replans_ || stats_.replans >= o_.max_replans) return std::nullopt;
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
    const auto replan_start = std::chrono::steady_clock::now();
    struct Timed {
      std::chrono::steady_clock::time_point t0;
      double& ms;
      ~Timed() { ms += ms_since(t0); }
    } timed{replan_start, stats_.replan_ms};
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
  // The covariance at poses[m] and the distance since its last reset, as run() carries them.
  std::pair<Covariance, double> state_at(std::size_t m) const {
    const Covariance initial = initial_covariance(o_.noise);
    Covariance c = initial;
    double travelled = 0;
    for (std::size_t i = 0; i < m; ++i) {
      if (i > 0 && (w_.reloc[i] || travelled >= o_.step2_horizon)) c = initial, travelled = 0;
      c = propagate(w_.poses[i], w_.poses[i + 1], c, o_.noise, o_.max_piece);
      travelled += drive_length(i);
    }
    return {c, travelled};
  }
  double drive_length(std::size_t m) const {
    return std::hypot(w_.poses[m + 1].x - w_.poses[m].x, w_.poses[m + 1].y - w_.poses[m].y);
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
  SectorLookup lookup_;  // the model's free sectors per cell, for every track of this query
  const RobustOptions& o_;
  Work& w_;
  RobustStats& stats_;
  std::vector<RiskNode>& risk_;
  double k_ = 1;
  bool replans_ = true;
  PiecesAhead* ahead_ = nullptr;
};

// Positions moved away from obstacles (an extension, RobustOptions::centre_positions; section
// 8's purpose, before any relocalisation is placed): each rotation position of the path whose
// neighbouring positions are rotation positions too (so every drive can keep heading along its
// line) moves by a pattern search (8 directions, the smallest step from 2 cm to 0.32 m that helps) to where its
// two drives and the three rotations they meet keep the most clearance (ExactWorld::step_margin
// counted up to `below` m: first the least, then the mean, over poses every 0.1 m of the drives
// and every 0.1 rad of the rotations; then the shorter). A move is kept only when the changed
// motions pass the model check (so the exact checks too), and only at positions whose least
// clearance is below `below`.
class Centring {
 public:
  Centring(const validation::ExactWorld& world, const cspace::Model& model, const cspace::GridFrame& frame)
      : world_(world), model_(model), frame_(frame) {}

  // Returns the positions moved.
  int run(Work& w, double below, const planners::StopCondition& stop) {
    below_ = below;
    std::vector<std::pair<std::size_t, std::size_t>> g;  // [first, last] pose of each position
    for (std::size_t i = 0; i < w.poses.size(); ++i) {
      if (i > 0 && is_rotation(w.poses[i - 1], w.poses[i])) {
        g.back().second = i;
      } else {
        g.emplace_back(i, i);
      }
    }
    std::vector<uint8_t> moved(g.size(), 0);
    // A position's trial reads and writes only the poses of positions k - 1 .. k + 1, which a
    // move of positions k - 2 .. k + 2 changes (a move turns its neighbours' drives): a position
    // that made no move is tried again only once one of those has moved since (its trial would
    // end the same).
    std::vector<uint64_t> moved_at(g.size(), 0), idle_since(g.size(), 0);
    uint64_t clock = 0;
    const auto unchanged_since_idle = [&](std::size_t k) {
      if (idle_since[k] == 0) return false;
      for (std::size_t j = k >= 2 ? k - 2 : 0; j <= std::min(g.size() - 1, k + 2); ++j) {
        if (moved_at[j] >= idle_since[k]) return false;
      }
      return true;
    };
    // Sweeps over the positions; each position makes the smallest step (2 cm, doubled up to
    // 0.32 m while none helps) that improves its score: moves as short as will do.
    for (int sweep = 0; sweep < 16; ++sweep) {
      bool any = false;
      for (std::size_t k = 1; k + 1 < g.size(); ++k) {
        if (stop.reached()) return count(moved);
        if (unchanged_since_idle(k)) continue;
        // A rotation position between rotation positions (the start's and the goal's count
        // when they turn): its drives can turn with it.
        if (g[k].second == g[k].first || g[k - 1].second == g[k - 1].first || g[k + 1].second == g[k + 1].first) continue;
        const Score now = score(w, g, k);
        if (now.least >= below) {
          idle_since[k] = ++clock;
          continue;
        }
        const Vec2 from{w.poses[g[k].first].x, w.poses[g[k].first].y};
        const std::vector<Pose> saved(w.poses.begin() + static_cast<std::ptrdiff_t>(g[k - 1].first),
                                      w.poses.begin() + static_cast<std::ptrdiff_t>(g[k + 1].second) + 1);
        const auto restore = [&] {
          std::copy(saved.begin(), saved.end(), w.poses.begin() + static_cast<std::ptrdiff_t>(g[k - 1].first));
        };
        bool made = false;
        for (double step = 0.02; step <= 0.32 + 1e-12 && !made; step *= 2) {
          // The 8 moves scored, then model-checked best first: the first that passes is made.
          std::vector<std::pair<Score, Vec2>> tries;
          for (int d = 0; d < 8; ++d) {
            const double a = d * std::numbers::pi / 4;
            const Vec2 at{from.x + step * std::cos(a), from.y + step * std::sin(a)};
            place(w, g, k, at);
            const Score s = score(w, g, k);
            if (s.better_than(now)) tries.emplace_back(s, at);
            restore();
          }
          // Best first by the exact order (better_than's tolerances are not a strict weak order).
          std::sort(tries.begin(), tries.end(), [](const auto& a, const auto& b) { return a.first.key() > b.first.key(); });
          for (const auto& [s, at] : tries) {
            place(w, g, k, at);
            if (local_check(w, g, k)) {
              made = true;
              break;
            }
            restore();
          }
        }
        ++clock;
        if (made) {
          moved[k] = 1, any = true;
          moved_at[k] = clock, idle_since[k] = 0;
        } else {
          idle_since[k] = clock;
        }
      }
      if (!any) break;
    }
    return count(moved);
  }

 private:
  // Clearances counted up to `below` only (more room is of no use, and longer). Better: a
  // larger least clearance, else (the same least) a larger mean, else a shorter pair of drives.
  struct Score {
    double least = 1e300, mean = 0, length = 0;
    [[nodiscard]] bool better_than(const Score& o) const {
      if (least > o.least + 1e-4) return true;
      if (least < o.least - 1e-12) return false;
      if (mean > o.mean + 1e-4) return true;
      if (mean < o.mean - 1e-12) return false;
      return length < o.length - 1e-4;
    }
    [[nodiscard]] std::tuple<double, double, double> key() const { return {least, mean, -length}; }
  };

  static int count(const std::vector<uint8_t>& moved) {
    return static_cast<int>(std::count(moved.begin(), moved.end(), uint8_t{1}));
  }

  // Position k at `at`: its poses there, the headings of the drives into and out of it (the
  // neighbours' exit and entry headings with them), each the nearest turn of the old heading.
  static void place(Work& w, const std::vector<std::pair<std::size_t, std::size_t>>& g, std::size_t k, Vec2 at) {
    for (std::size_t i = g[k].first; i <= g[k].second; ++i) w.poses[i].x = at.x, w.poses[i].y = at.y;
    const auto aim = [&](std::size_t i, std::size_t j) {  // the drive poses[i] -> poses[j]
      const double h = std::atan2(w.poses[j].y - w.poses[i].y, w.poses[j].x - w.poses[i].x);
      w.poses[i].theta += wrap_angle(h - w.poses[i].theta);
      w.poses[j].theta = w.poses[i].theta;
    };
    aim(g[k - 1].second, g[k].first);
    aim(g[k].second, g[k + 1].first);
  }

  Score score(const Work& w, const std::vector<std::pair<std::size_t, std::size_t>>& g, std::size_t k) const {
    Score s;
    int n = 0;
    const auto add = [&](const Pose& p) {
      const double m = std::min(world_.step_margin(p), below_);
      s.least = std::min(s.least, m);
      s.mean += m;
      ++n;
    };
    const auto drive = [&](const Pose& a, const Pose& b) {
      const double d = std::hypot(b.x - a.x, b.y - a.y);
      s.length += d;
      const int steps = std::max(1, static_cast<int>(std::ceil(d / 0.1)));
      for (int i = 0; i <= steps; ++i) {
        const double t = static_cast<double>(i) / steps;
        add({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.theta});
      }
    };
    const auto rotations = [&](std::size_t first, std::size_t last) {
      for (std::size_t i = first; i < last; ++i) {
        const double turn = wrap_angle(w.poses[i + 1].theta - w.poses[i].theta);
        const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(turn) / 0.1)));
        for (int j = 0; j <= steps; ++j) add({w.poses[i].x, w.poses[i].y, w.poses[i].theta + turn * j / steps});
      }
    };
    rotations(g[k - 1].first, g[k - 1].second);
    drive(w.poses[g[k - 1].second], w.poses[g[k].first]);
    rotations(g[k].first, g[k].second);
    drive(w.poses[g[k].second], w.poses[g[k + 1].first]);
    rotations(g[k + 1].first, g[k + 1].second);
    s.mean /= std::max(1, n);
    return s;
  }

  bool local_check(const Work& w, const std::vector<std::pair<std::size_t, std::size_t>>& g, std::size_t k) const {
    const std::span<const Pose> part(w.poses.data() + g[k - 1].first, g[k + 1].second - g[k - 1].first + 1);
    return static_cast<bool>(planners::check_path_on_model(model_, frame_, part));
  }

  const validation::ExactWorld& world_;
  const cspace::Model& model_;
  const cspace::GridFrame& frame_;
  double below_ = 0;
};

std::vector<int> reloc_indices(const Work& w) {
  std::vector<int> out{0};
  for (std::size_t i = 1; i + 1 < w.poses.size(); ++i) {
    if (w.reloc[i]) out.push_back(static_cast<int>(i));
  }
  if (w.poses.size() > 1) out.push_back(static_cast<int>(w.poses.size() - 1));
  return out;
}

// Relocalisations besides the start and the goal's (its arrival, when a rotation follows).
int counted_relocalisations(const Work& w) {
  int n = 0;
  for (std::size_t i = 1; i + 1 < w.poses.size(); ++i) n += w.reloc[i] ? 1 : 0;
  std::size_t arrival = w.poses.size() - 1;
  while (arrival > 0 && is_rotation(w.poses[arrival - 1], w.poses[arrival])) --arrival;
  if (arrival > 0 && arrival + 1 < w.poses.size() && w.reloc[arrival]) --n;
  return n;
}

// The most segments a covariance placement may have (each then has at least a 20th of the
// budget: 0.25 % for p = 0.9, where the estimate was compared with the Monte Carlo).
constexpr std::size_t kMostCovarianceSegments = 20;

// Clopper-Pearson (exact) one-sided bounds of a success probability at error alpha.
double lower_bound_on_p(uint64_t successes, uint64_t runs, double alpha) {
  if (runs == 0 || successes == 0) return 0.0;
  return boost::math::binomial_distribution<>::find_lower_bound_on_p(static_cast<double>(runs),
                                                                     static_cast<double>(successes), alpha);
}
double upper_bound_on_p(uint64_t successes, uint64_t runs, double alpha) {
  if (runs == 0 || successes == runs) return 1.0;
  return boost::math::binomial_distribution<>::find_upper_bound_on_p(static_cast<double>(runs),
                                                                     static_cast<double>(successes), alpha);
}

// The fewest runs with which a path that never fails is certified at p with error alpha:
// p^n <= alpha.
uint64_t fewest_runs(double probability, double alpha) {
  return static_cast<uint64_t>(std::ceil(std::log(alpha) / std::log(probability) - 1e-9));
}

// The certificate's looks (one sequential test): the first look takes half the test's error, the
// others share the rest; they are made after n0, 1.5 n0, 1.5^2 n0, ... runs in all (n0 the fewest
// runs that can certify at the first look's error), the last after max(runs, the one before).
// (docs/robust.md: the expected runs of this design against even shares and doubling.)
constexpr int kLooks = 8;
constexpr double kLookGrowth = 1.5;
double look_error(double alpha, int looks, int look) {
  if (looks <= 1) return alpha;
  return look == 0 ? alpha / 2 : alpha / (2.0 * (looks - 1));
}

// The certificate, one sequential test with error at most alpha: up to `looks` looks (above);
// after each, the Clopper-Pearson bounds at that look's error (so at most alpha over the looks).
// Certified as soon as the lower bound reaches p; stops when the upper bound falls below it.
// threads: for the runs (0: every core; the runs and so the result do not depend on it).
Certificate certify_runs(const validation::ExactWorld& world, const std::vector<Pose>& path,
                         const std::vector<int>& relocalize, const Noise& model_noise, double probability,
                         uint64_t runs, uint64_t seed, const planners::StopCondition& stop, double alpha, int looks,
                         unsigned threads = 0) {
  const uint64_t n0 = fewest_runs(probability, look_error(alpha, looks, 0));
  const uint64_t total = std::min<uint64_t>(std::max(runs, n0), 200'000);
  Certificate c;
  c.run = true;
  c.seed = seed;
  c.alpha = alpha;
  c.looks = looks;
  for (int look = 0; look < looks; ++look) {
    if (look > 0 && stop.reached()) break;  // the claim then rests on the runs made
    const double error = look_error(alpha, looks, look);
    const uint64_t until = look + 1 == looks ? total
                                             : std::min<uint64_t>(total, static_cast<uint64_t>(std::llround(
                                                                             static_cast<double>(n0) * std::pow(kLookGrowth, look))));
    if (until <= c.runs) continue;
    // The last look's runs in chunks of 8, 16, ... up to n0/2 (at least 16); it ends early once
    // even all its remaining runs succeeding could not certify (it would not, run to its end:
    // the error is unchanged). A path that fails often is seen so after a few runs.
    const uint64_t look_seed = seed + 7919ULL * static_cast<uint64_t>(look), look_start = c.runs;
    bool futile = false;
    uint64_t chunk_size = 8;
    while (c.runs < until && !futile) {
      const uint64_t chunk = look + 1 == looks ? std::min({until - c.runs, chunk_size, std::max<uint64_t>(n0 / 2, 16)}) : until - c.runs;
      chunk_size *= 2;
      // Run r of the look is run (c.runs - look_start + r): the chunks make the same runs as one call.
      const auto r = validation::simulate(world, path, relocalize, model_noise, chunk, look_seed, threads, c.runs - look_start);
      c.runs += r.runs;
      c.successes += r.successes;
      futile = look + 1 == looks && c.runs < until &&
               lower_bound_on_p(c.successes + (until - c.runs), until, error) < probability;
    }
    c.lower_bound = lower_bound_on_p(c.successes, c.runs, error);
    c.look_error = error;
    if (futile) break;
    if (c.lower_bound >= probability) {
      c.certified = true;
      break;
    }
    if (upper_bound_on_p(c.successes, c.runs, error) < probability) break;
  }
  c.success_rate = c.runs ? static_cast<double>(c.successes) / static_cast<double>(c.runs) : 0.0;
  c.wilson95 = validation::wilson_interval(c.successes, c.runs);
  return c;
}

// The covariance placement's estimate (RobustOptions::placement = Placement::CovarianceEstimate):
// a segment's failure from the pose error's covariance (propagated as the noise model draws it,
// uncertainty.hpp) and the exact nearest points of the obstacles along the nominal path
// (ExactWorld::contacts), no runs. At each sample pose (every odometry step of a drive, every
// 0.1 rad of a rotation) a contact fails when the error moves the footprint's nearest point
// toward the obstacle by more than its distance, linearised: Phi(-d / sigma), sigma^2 = g' C g,
// g the distance's gradient in (x, y, theta). Each contact lies on the robot's left or right; on
// each side the segment fails as its worst sample so far (one error moves the robot toward one
// side all along: the samples of a side are nearly one event), the two sides independently. An
// estimate only: the certificate decides. Against profiles of 4000 runs on the 40 apartment
// queries of docs/robust.md: median 0.9-1.2x their failure for segments failing 0.2-15 %; below
// them along even corridors (docs/robust.md "Covariance placement").
class CovarianceProfile {
 public:
  CovarianceProfile(const validation::ExactWorld& world, const std::vector<Pose>& poses, const Noise& noise)
      : world_(world), poses_(poses), noise_(noise), samples_(poses.size()) {}

  // failed[j]: the estimated failure of the motions from `from` to pose j (the error drawn afresh
  // at `from`, the start pose's own check included), j >= from; 0 before.
  // Beyond a failure of `of_use` the rest is left at 1, not measured (no segment is of use there).
  std::vector<double> failed_before(std::size_t from, double of_use = 1.0) {
    std::vector<double> out(poses_.size(), 0.0);
    Covariance c = initial_covariance(noise_);
    std::array<double, kSides> worst{};
    std::array<double, kSides> worst_z2;  // the z^2 / 2 of each side's worst contact so far
    worst_z2.fill(std::numeric_limits<double>::infinity());
    const auto fold = [&](Sample& sample, const Covariance& cc) {
      // Contacts as far as the error may reach: 4 sigma of the position and of the heading at
      // the footprint's radius; measured again farther when this error reaches beyond them.
      const double reach = 4 * (std::sqrt(std::max(cc(0, 0) + cc(1, 1), 0.0)) +
                                world_.footprint_radius() * std::sqrt(std::max(cc(2, 2), 0.0)));
      if (reach > sample.within) {
        sample.within = std::min(std::max(reach, 2 * sample.within), kFarthest);
        if (sample.within > sample.measured) measure(sample, sample.within);
      }
      for (std::size_t i = 0; i < sample.contacts.size(); ++i) {
        const auto& k = sample.contacts[i];
        if (k.distance > sample.within) continue;  // measured farther than this fold looks
        const std::size_t side = sample.side[i];
        double z2 = 0;  // (d / sigma)^2 / 2; touching: no direction, an even chance (z = 0)
        if (k.distance > 0) {
          const Eigen::Vector3d g(-k.normal.x, -k.normal.y, k.normal.x * k.arm.y - k.normal.y * k.arm.x);
          const double var = g.dot(cc * g);
          if (!(var > 0)) continue;
          z2 = k.distance * k.distance / (2 * var);
        }
        // erfc falls with z: only a contact nearer (in sigmas) than the side's worst can raise it.
        if (!(z2 < worst_z2[side])) continue;
        worst_z2[side] = z2;
        worst[side] = std::max(worst[side], 0.5 * std::erfc(std::sqrt(z2)));
      }
    };
    const auto failure = [&] {
      double survive = 1;
      for (double p : worst) survive *= 1 - p;
      return 1 - survive;
    };
    fold(start_sample(from), c);
    out[from] = failure();
    const auto past_use = [&](std::size_t j) {
      if (out[j] <= of_use) return false;
      std::fill(out.begin() + static_cast<std::ptrdiff_t>(j), out.end(), 1.0);
      return true;
    };
    if (past_use(from)) return out;
    std::vector<Covariance> steps;
    for (std::size_t m = from; m + 1 < poses_.size(); ++m) {
      auto& samples = motion_samples(m);
      const Pose& a = poses_[m];
      const Pose& b = poses_[m + 1];
      if (is_rotation(a, b)) {
        const double piece = wrap_angle(b.theta - a.theta) / static_cast<double>(samples.size());
        for (auto& sample : samples) {
          c = after_rotation(c, piece, noise_);
          fold(sample, c);
        }
      } else {
        steps.clear();
        c = after_drive(c, a.theta, std::hypot(b.x - a.x, b.y - a.y), noise_, &steps);
        for (std::size_t i = 0; i < samples.size() && i < steps.size(); ++i) fold(samples[i], steps[i]);
      }
      out[m + 1] = failure();
      if (past_use(m + 1)) break;
    }
    return out;
  }

  // Every motion's samples made at once, the motions spread over the cores (the same samples
  // as made one by one when first needed: failed_before from every candidate needs them all).
  void measure_all() {
    std::vector<std::size_t> todo;
    for (std::size_t m = 0; m + 1 < poses_.size(); ++m) {
      if (!samples_[m]) todo.push_back(m);
    }
    std::atomic<std::size_t> next{0};
    validation::on_threads(
        0, todo.size(),
        [&](unsigned) {
          for (std::size_t i = next++; i < todo.size(); i = next++) make_samples(todo[i]);
        },
        validation::Helpers::Optional);
  }

 private:
  // The sides of the robot a contact's obstacle lies on (in the robot's frame at the sample).
  static constexpr std::size_t kSides = 2;
  static constexpr double kWithin = 0.6;     // contacts looked at first within this (m)
  static constexpr double kMeasured = 1.2;   // and measured first within this (most samples need it)
  static constexpr double kFarthest = 20.0;  // and never beyond this
  struct Sample {
    Pose pose;
    double within = 0;    // the folds look at the contacts within this
    double measured = 0;  // contacts holds every contact within this (>= within)
    std::vector<validation::ExactWorld::Contact> contacts;
    std::vector<uint8_t> side;
  };

  Sample sample_at(const Pose& p) const {
    Sample s;
    s.pose = p;
    measure(s, kMeasured);
    s.within = kWithin;
    return s;
  }

  // The sample's contacts within `within` m.
  void measure(Sample& s, double within) const { set_contacts(s, world_.contacts(s.pose, within), within); }

  void set_contacts(Sample& s, std::vector<validation::ExactWorld::Contact> contacts, double within) const {
    s.measured = within;
    s.contacts = std::move(contacts);
    s.side.clear();
    const Pose& p = s.pose;
    const double c = std::cos(p.theta), sn = std::sin(p.theta);
    for (const auto& k : s.contacts) {
      // The normal points from the obstacle toward the robot: an obstacle on the left, a normal
      // to the right (negative lateral component in the robot's frame).
      const uint8_t side = -k.normal.x * sn + k.normal.y * c < 0 ? 0 : 1;
      s.side.push_back(side);
    }
  }

  Sample& start_sample(std::size_t from) {
    auto it = start_.find(from);
    if (it == start_.end()) it = start_.emplace(from, sample_at(poses_[from])).first;
    return it->second;
  }

  // The samples of motion m (made once per path).
  std::vector<Sample>& motion_samples(std::size_t m) {
    if (!samples_[m]) make_samples(m);
    return *samples_[m];
  }

  void make_samples(std::size_t m) {
    const Pose& a = poses_[m];
    const Pose& b = poses_[m + 1];
    std::vector<Pose> at;
    if (is_rotation(a, b)) {
      const double d = wrap_angle(b.theta - a.theta);
      const int n = std::max(1, static_cast<int>(std::ceil(std::abs(d) / 0.1)));
      for (int i = 1; i <= n; ++i) at.push_back({a.x, a.y, a.theta + d * i / n});
    } else {
      // The poses after each odometry step (after_drive's steps).
      const double dist = std::hypot(b.x - a.x, b.y - a.y);
      const double step = std::clamp(noise_.step, 1e-4, 0.05);
      const int n = std::max(1, static_cast<int>(std::ceil(dist / step - 1e-12)));
      for (int i = 1; i <= n; ++i) {
        const double t = static_cast<double>(i) / n;
        at.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.theta});
      }
    }
    // The contacts of the motion's samples together (the pieces near the motion found once).
    auto contacts = world_.contacts_along(at, kMeasured);
    auto& s = samples_[m];
    s.emplace();
    for (std::size_t i = 0; i < at.size(); ++i) {
      Sample sample;
      sample.pose = at[i];
      set_contacts(sample, std::move(contacts[i]), kMeasured);
      sample.within = kWithin;
      s->push_back(std::move(sample));
    }
  }

  const validation::ExactWorld& world_;
  const std::vector<Pose>& poses_;
  const Noise& noise_;
  std::vector<std::optional<std::vector<Sample>>> samples_;
  std::map<std::size_t, Sample> start_;
};

// The relocalisation step: the fewest relocalisations whose segments (start -> relocalisation ->
// ... -> goal) reach the success asked, by dynamic programming over candidate poses. The
// segments between relocalisations are independent under the noise model (the pose error is
// drawn afresh at each), so the path's success is the product of the segments' successes; each
// segment's failure is estimated from the Monte Carlo of validation::profile_from.
class Relocaliser {
 public:
  Relocaliser(const validation::ExactWorld& world, const RobustOptions& o, RobustStats& stats)
      : world_(world), o_(o), stats_(stats) {}

  struct Choice {
    bool feasible = false;      ///< the estimated success reaches the target
    double estimated = 0;       ///< estimated success of the chosen placement
    int one_per_turn = 0;       ///< a simple rule: one at every intermediate turn position
    uint64_t runs_needed = 0;   ///< profile runs a placement of this many segments needs
  };

  // Places the relocalisations of `w` (split poses inserted in long drives where chosen) for
  // the target success `target`, with `runs` runs per segment profile.
  // by_covariance: the segments' failures from CovarianceProfile instead of Monte Carlo profiles.
  Choice place(Work& w, double target, uint64_t runs, uint64_t seed, bool by_covariance = false) {
    // The candidate path: the drives longer than 2 split_spacing cut at every split_spacing.
    Work cand;
    std::vector<uint8_t> split;
    for (std::size_t i = 0; i < w.poses.size(); ++i) {
      cand.poses.push_back(w.poses[i]);
      cand.intermediate.push_back(w.intermediate[i]);
      split.push_back(0);
      if (i + 1 == w.poses.size()) break;
      const Pose a = w.poses[i], b = w.poses[i + 1];
      const double d = std::hypot(b.x - a.x, b.y - a.y);
      if (is_rotation(a, b) || d <= 2 * o_.split_spacing) continue;
      const int n = static_cast<int>(std::floor(d / o_.split_spacing));
      for (int k = 1; k < n; ++k) {
        const double t = d * k / n;
        cand.poses.push_back({a.x + t * std::cos(a.theta), a.y + t * std::sin(a.theta), a.theta});
        cand.intermediate.push_back(0);
        split.push_back(1);
      }
    }
    const std::size_t n = cand.poses.size();
    cand.reloc.assign(n, 0);
    // The goal's relocalisation (at the arrival) is the paper's and always made.
    std::size_t goal = n - 1;
    while (goal > 0 && is_rotation(cand.poses[goal - 1], cand.poses[goal])) --goal;
    // Candidates: the start, the first pose of every later position before the goal's arrival
    // (a relocalisation there also serves the rotation that follows), the splits, the arrival.
    std::vector<std::size_t> nodes{0};
    Choice choice;
    for (std::size_t i = 1; i < goal; ++i) {
      if (is_rotation(cand.poses[i - 1], cand.poses[i])) continue;
      nodes.push_back(i);
      if (!split[i]) ++choice.one_per_turn;
    }
    if (goal > 0) nodes.push_back(goal);
    const std::size_t k = nodes.size();
    // Segment profiles, made when first needed: from a node, runs until more than max_failures
    // of them failed (no segment that fails more often is of use to the pass that asks).
    uint64_t max_failures = static_cast<uint64_t>(std::ceil(static_cast<double>(runs) * (1 - target)));
    std::vector<std::optional<validation::SegmentProfile>> profile(k);
    const auto profiled = [&](std::size_t a) -> const validation::SegmentProfile& {
      if (!profile[a]) {
        profile[a] = validation::profile_from(world_, cand.poses, nodes[a], o_.noise, runs, seed + 104'729ULL * nodes[a],
                                              max_failures, 0, [this] { return o_.mvn.limits.stop.reached(); });
        if (profile[a]->stopped) stopped_ = true;
        ++stats_.profiles;
      }
      return *profile[a];
    };
    // The weight of a segment: -log of its estimated success, the posterior mean under Jeffreys'
    // prior ((failures + 1/2) / (runs + 1)). A segment the passes choose ends where its runs begin
    // to fail, so its true failure is of the order of 1/(2 runs) even with no failure seen: the
    // estimate counts that, and a path of many segments needs more runs.
    // The covariance estimate's profiles (by_covariance), each made when first needed.
    std::optional<CovarianceProfile> covariance;
    if (by_covariance) {
      covariance.emplace(world_, cand.poses, o_.noise);
      covariance->measure_all();
    }
    std::vector<std::optional<std::vector<double>>> estimate(k);
    const auto estimated_from = [&](std::size_t a) -> const std::vector<double>& {
      if (!estimate[a]) {
        // (A segment failing more than the whole budget allows is of no use.)
        estimate[a] = covariance->failed_before(nodes[a], std::min(0.5, 2 * (1 - target)));
        ++stats_.covariance_profiles;
      }
      return *estimate[a];
    };
    const auto made = [&](std::size_t a) { return by_covariance ? estimate[a].has_value() : profile[a].has_value(); };
    const double floor_weight = by_covariance ? 0.0 : -std::log1p(-0.5 / (static_cast<double>(runs) + 1.0));
    const auto weight_to_pose = [&](std::size_t a, std::size_t end_pose) {
      if (end_pose == nodes[a]) return 0.0;
      if (by_covariance) {
        const double f = estimated_from(a)[end_pose];
        return f >= 1 ? std::numeric_limits<double>::infinity() : -std::log1p(-f);
      }
      const auto& pr = profiled(a);
      if (pr.stopped) return std::numeric_limits<double>::infinity();
      if (end_pose > pr.valid_until) return std::numeric_limits<double>::infinity();
      const auto fails = static_cast<double>(pr.failed_before[end_pose]);
      return -std::log1p(-(fails + 0.5) / (static_cast<double>(runs) + 1.0));
    };
    const double budget = -std::log(target);
    const double last = weight_to_pose(k - 1, n - 1);  // the arrival -> the goal heading
    // Greedy passes (linear in the route: each profiles only from the nodes it chooses): from
    // each relocalisation the farthest node whose segment weighs at most `allowance`; the
    // allowance shrinks until the segments' sum fits the budget.
    RelocalisationChoice best;
    bool hopeless = false;
    // The first pass's allowance: the whole budget; on a placement again with more runs, the
    // budget spread over one more segment than the last placement had (its passes need not be
    // made again).
    double allowance = budget - last;
    if (last_count_ >= 0) {
      allowance = std::min(allowance, std::max((budget - last) / (last_count_ + 2), 2 * floor_weight));
      max_failures = allowed_failures(runs, allowance);
    }
    // (No pass when even the first allowance is below twice the floor: the goal's own rotation
    // then leaves no budget a segment could fit.)
    for (int pass = 0; pass < 12 && allowance >= 2 * floor_weight * (1 - 1e-9) && !o_.mvn.limits.stop.reached();
         ++pass) {
      RelocalisationChoice g;
      g.count = 0;
      g.total = 0;
      std::size_t a = 0;
      while (a + 1 < k) {
        std::size_t b = a + 1;
        for (std::size_t c = a + 1; c < k; ++c) {
          const double wc = weight_to_pose(a, nodes[c]);
          if (wc == std::numeric_limits<double>::infinity()) break;
          if (wc <= allowance) b = c;
        }
        const double wab = weight_to_pose(a, nodes[b]);
        // A segment between neighbouring candidates that fails more often than the whole budget
        // allows, on more than a few runs: no placement and no number of runs mends that.
        if (!by_covariance) {
          const auto& pr = *profile[a];
          if (b == a + 1 && nodes[b] <= pr.valid_until && pr.failed_before[nodes[b]] >= 3 && wab > budget - last) {
            hopeless = true;
          }
        }
        g.total += wab;
        if (b + 1 < k) g.nodes.push_back(b), ++g.count;
        a = b;
        if (o_.mvn.limits.stop.reached()) break;
      }
      g.feasible = g.total <= budget - last;
      if (best.count < 0 || (g.feasible && (!best.feasible || g.count < best.count)) ||
          (!g.feasible && !best.feasible && g.total < best.total)) {
        best = g;
      }
      if (g.feasible) break;
      // More segments than plan_robust takes from the estimate: later passes only add more.
      if (by_covariance && g.count >= 0 && static_cast<std::size_t>(g.count) + 2 > kMostCovarianceSegments) break;
      // Spread the budget over one more segment than this pass used; new profiles then stop
      // once the allowance is spent.
      // Not below twice the estimates' floor (segments with no failure seen): one pass there,
      // the last.
      const double next = std::min(allowance * 0.7, (budget - last) / (g.count + 2));
      if (next < 2 * floor_weight && allowance <= 2 * floor_weight * (1 + 1e-9)) break;
      allowance = std::max(next, 2 * floor_weight);
      max_failures = allowed_failures(runs, allowance);
    }
    // The covariance estimates cost little: made from every candidate, so that the optimum below
    // is over all of them (fewest, then the least estimated failure).
    // (Not for a placement of more segments than plan_robust takes from the estimate.)
    if (by_covariance && best.count >= 0 && static_cast<std::size_t>(best.count) + 2 <= kMostCovarianceSegments) {
      for (std::size_t a = 0; a + 1 < k && !o_.mvn.limits.stop.reached(); ++a) (void)estimated_from(a);
    }
    // Then the exact optimum over the nodes profiled so far (fewest, then least weight).
    const RelocalisationChoice dp = fewest_relocalisations(
        k,
        [&](std::size_t a, std::size_t b) {
          return made(a) ? weight_to_pose(a, nodes[b]) : std::numeric_limits<double>::infinity();
        },
        budget - last);
    if (dp.count >= 0 && (best.count < 0 || (dp.feasible && (!best.feasible || dp.count <= best.count)) ||
                          (!dp.feasible && !best.feasible && dp.total < best.total))) {
      best = dp;
    }
    if (stopped_) return choice;  // the time limit: no placement (plan_robust reports the timeout)
    choice.feasible = best.feasible;
    // The runs with which the estimates' floor would take at most half the budget over the
    // segments of this placement.
    choice.runs_needed =
        hopeless || by_covariance ? 0 : static_cast<uint64_t>(std::ceil(static_cast<double>(std::max(best.count, 0) + 2) / (budget - last)));
    choice.estimated = best.count >= 0 && std::isfinite(best.total + last) ? std::exp(-(best.total + last)) : 0.0;
    if (best.count < 0) return choice;  // no placement reaches the goal at all
    if (!by_covariance) last_count_ = best.count;  // (the Monte Carlo's own placements only)
    for (std::size_t b : best.nodes) cand.reloc[nodes[b]] = 1;
    if (goal > 0) cand.reloc[goal] = 1;
    // Back to the path: the chosen splits kept, the others dropped.
    Work out;
    std::vector<std::size_t> index_in_out(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      index_in_out[i] = out.poses.size();
      if (split[i] && !cand.reloc[i]) continue;
      out.poses.push_back(cand.poses[i]);
      out.reloc.push_back(cand.reloc[i]);
      out.intermediate.push_back(cand.intermediate[i]);
      if (split[i]) ++stats_.drive_splits;
    }
    // The segments chosen with their estimated successes (in the returned path's indices).
    stats_.segments.clear();
    std::size_t a = 0;
    std::vector<std::size_t> ends(best.nodes.begin(), best.nodes.end());
    ends.push_back(k - 1);
    for (std::size_t b : ends) {
      stats_.segments.push_back({index_in_out[nodes[a]], index_in_out[nodes[b]], std::exp(-weight_to_pose(a, nodes[b]))});
      a = b;
    }
    if (nodes[k - 1] + 1 < n) stats_.segments.push_back({index_in_out[nodes[k - 1]], out.poses.size() - 1, std::exp(-last)});
    w = std::move(out);
    return choice;
  }

 private:
  const validation::ExactWorld& world_;
  const RobustOptions& o_;
  // The failures after which a profile's runs stop at `allowance` per segment: the allowance's
  // share of the runs, and at least 3 (a segment a pass stands on must be measured through the
  // next candidates, not cut at its first failures).
  static uint64_t allowed_failures(uint64_t runs, double allowance) {
    return std::max<uint64_t>(3, static_cast<uint64_t>(std::ceil(static_cast<double>(runs) * -std::expm1(-allowance))));
  }

  RobustStats& stats_;
  bool stopped_ = false;
  int last_count_ = -1;  // intermediate relocalisations of the last placement
};

}  // namespace

RelocalisationChoice fewest_relocalisations(std::size_t n, const std::function<double(std::size_t, std::size_t)>& weight,
                                            double budget) {
  RelocalisationChoice out;
  if (n < 2) return out;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // best[r][b]: the least weight reaching node b (a relocalisation there) with r intermediate
  // nodes before it; the last node (the goal's arrival) adds none.
  std::vector<std::vector<double>> best;
  std::vector<std::vector<uint32_t>> from;
  const auto row = [&](std::size_t r) {
    while (best.size() <= r) best.emplace_back(n, kInf), from.emplace_back(n, 0);
  };
  row(0);
  best[0][0] = 0;
  int fallback = -1;
  double fallback_total = kInf;
  for (std::size_t r = 0; r + 1 < n; ++r) {
    row(r + 1);
    bool advanced = false;  // some node reached with r + 1 intermediate ones (else no row follows)
    for (std::size_t a = 0; a + 1 < n; ++a) {
      if (best[r][a] == kInf) continue;
      for (std::size_t b = a + 1; b < n; ++b) {
        const double w = weight(a, b);
        if (w == kInf) break;  // a segment from a only fails more often further on
        const std::size_t rb = b + 1 == n ? r : r + 1;
        if (best[r][a] + w < best[rb][b]) {
          best[rb][b] = best[r][a] + w, from[rb][b] = static_cast<uint32_t>(a);
          advanced = advanced || rb == r + 1;
        }
      }
    }
    const double total = best[r][n - 1];
    if (total < fallback_total) fallback_total = total, fallback = static_cast<int>(r);
    if (total <= budget) {
      out.feasible = true;
      fallback = static_cast<int>(r);
      fallback_total = total;
      break;
    }
    if (!advanced) break;
  }
  if (fallback < 0) return out;
  out.count = fallback;
  out.total = fallback_total;
  std::size_t b = n - 1, r = static_cast<std::size_t>(fallback);
  while (b > 0) {
    const std::size_t a = from[r][b];
    if (b + 1 != n) {
      out.nodes.push_back(b);
      --r;
    }
    b = a;
  }
  std::reverse(out.nodes.begin(), out.nodes.end());
  return out;
}

int centre_positions(const validation::ExactWorld& world, const cspace::Model& model, const cspace::GridFrame& frame,
                     std::vector<Pose>& poses, double below, const planners::StopCondition& stop) {
  Work w;
  w.poses = std::move(poses);
  w.reloc.assign(w.poses.size(), 0);
  w.intermediate.assign(w.poses.size(), 0);
  const int moved = Centring(world, model, frame).run(w, below, stop);
  poses = std::move(w.poses);
  return moved;
}

std::vector<double> covariance_failures(const validation::ExactWorld& world, const std::vector<Pose>& poses,
                                        std::size_t from, const Noise& noise) {
  if (from >= poses.size()) return std::vector<double>(poses.size(), 0.0);
  CovarianceProfile profile(world, poses, noise);
  return profile.failed_before(from);
}

Certificate certify_path(const validation::ExactWorld& world, const std::vector<Pose>& poses,
                         const std::vector<int>& relocalize, const Noise& noise, double probability, uint64_t runs,
                         uint64_t seed, const planners::StopCondition& stop) {
  if (!(probability > 0 && probability < 1)) throw std::invalid_argument("certify_path: the probability must be in (0, 1)");
  return certify_runs(world, poses, relocalize, noise, probability, runs, seed, stop, kCertificateError, kLooks);
}

double k_for(KRule rule, double probability, std::size_t n_tracks) {
  if (rule == KRule::Paper || n_tracks <= 1) return std::sqrt(chi_square_quantile(probability, 2));
  return std::sqrt(chi_square_quantile(1.0 - (1.0 - probability) / static_cast<double>(n_tracks), 2));
}

namespace {

std::vector<TrackPiece> tracks_on(SectorLookup& lookup, const std::vector<Pose>& poses, const std::vector<int>& relocalize,
                                  const Noise& noise, double k, double max_piece, double horizon) {
  std::vector<TrackPiece> out;
  std::vector<uint8_t> reset(poses.size(), 0);
  for (int i : relocalize) {
    if (i > 0 && static_cast<std::size_t>(i) < poses.size()) reset[static_cast<std::size_t>(i)] = 1;
  }
  const Covariance initial = initial_covariance(noise);
  Covariance c = initial;
  double travelled = 0;
  for (std::size_t m = 0; m + 1 < poses.size(); ++m) {
    if (reset[m] || (m > 0 && travelled >= horizon)) c = initial, travelled = 0;
    Covariance next;
    for (auto& p : motion_pieces(lookup, poses[m], poses[m + 1], c, noise, k, max_piece, &next)) {
      out.push_back({m, p.e0, p.e1, p.track, p.lo, p.hi, p.check.result});
    }
    c = next;
    travelled += std::hypot(poses[m + 1].x - poses[m].x, poses[m + 1].y - poses[m].y);
  }
  return out;
}

}  // namespace

double test_error(int index, int max_rounds) {
  if (index <= 0) return kCertificateError / 8;
  if (max_rounds <= 1) return kCertificateError * 7 / 8;
  if (index == 1) return kCertificateError * 5 / 8;
  return kCertificateError * 2 / 8 / (max_rounds - 1);
}

std::vector<TrackPiece> path_tracks(const cspace::Model& model, const cspace::GridFrame& frame,
                                    const std::vector<Pose>& poses, const std::vector<int>& relocalize,
                                    const Noise& noise, double k, double max_piece, double horizon) {
  SectorLookup lookup(model, frame);
  return tracks_on(lookup, poses, relocalize, noise, k, max_piece, horizon);
}

std::vector<TrackPiece> result_tracks(const cspace::Model& model, const cspace::GridFrame& frame, const RobustResult& r) {
  if (r.poses.size() < 2) return {};
  const TrackSettings& t = r.track_settings;
  return path_tracks(model, frame, r.poses, r.relocalize, t.noise, t.k, t.max_piece, t.horizon);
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
  const double p = options.probability;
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
  mark_goal_relocalisation(w);
  st.plain_poses = w.poses.size();
  st.plain_length_m = path_length(w.poses);
  st.k_paper = k_for(KRule::Paper, p, 1);
  const double k = k_for(options.k_rule, p, w.poses.size() - 1);
  // The error budget: at most 1 + max_rounds tests (the plain path's quick one, then one per
  // round): the quick one at kCertificateError / 8, the first round's at 5/8 (most paths are
  // certified there), the later rounds sharing the last 2/8 (with one round, it takes 7/8). The
  // claim rests on the first test that certifies, so the chance that any certifies a path below
  // p is at most kCertificateError (the union bound).
  uint64_t next_seed = options.seed;
  std::optional<Work> best;  // the path with the best certified lower bound so far
  Certificate best_certificate;
  // The quick test (one look, the fewest runs that can certify: every run must succeed) or a
  // round's test.
  const auto test = [&](const Work& path, bool quick, unsigned threads) {
    const auto t = std::chrono::steady_clock::now();
    const double alpha = test_error(st.tests, options.max_rounds);
    const Certificate c = certify_runs(world, path.poses, reloc_indices(path), options.noise, p,
                                       quick ? fewest_runs(p, alpha) : options.certificate_runs, next_seed, stop,
                                       alpha, quick ? 1 : kLooks, threads);
    next_seed += 1'000'003;
    ++st.tests;
    st.certificate_ms += ms_since(t);
    if (!best || c.lower_bound > best_certificate.lower_bound) best = path, best_certificate = c;
    return c.certified;
  };
  bool certified = false;
  // Step 2 (section 8.3): the tracks checked, the intermediate points and the risk re-plans
  // move the path away from obstacles before any relocalisation is added.
  // First without the Case 2 re-plans (they build a model without the risk codes and its
  // cache); with them only when the first round is not certified.
  const Work plain_path = w;
  const auto shift = [&](bool replans, RobustStats& stats, std::vector<RiskNode>& risk, PiecesAhead* ahead = nullptr) {
    Work x = plain_path;
    Step2 step2(cache, options, x, stats, risk, ahead);
    const auto t1 = std::chrono::steady_clock::now();
    step2.run(k, goal, replans);
    stats.robust_ms += ms_since(t1);
    return x;
  };
  Work shifted;
  if (options.certify) {
    // Stage 0, the plain path as it is, one quick look, on one core; beside it on the other,
    // step 2's first pass, whose work (path, statistics, risk codes) is dropped when the plain
    // path is certified. (Their times overlap: certificate_ms and step2_ms both count them.)
    // Once the quick look has ended, its core makes step 2's next track pieces ahead.
    RobustStats step2_stats = st;
    std::vector<RiskNode> step2_risk;
    PiecesAhead ahead(cache, options.noise, options.max_piece);
    validation::on_threads(2, 2, [&](unsigned t) {
      if (t == 1) {
        certified = test(w, true, 1);
        ahead.serve();
      } else {
        struct Quit {
          PiecesAhead& ahead;
          ~Quit() { ahead.quit(); }  // also when step 2 throws: the helper must not wait on
        } quit{ahead};
        shifted = shift(false, step2_stats, step2_risk, &ahead);
      }
    });
    if (!certified) {
      st.robust_ms = step2_stats.robust_ms, st.replan_ms = step2_stats.replan_ms;
      std::copy(std::begin(step2_stats.cases), std::end(step2_stats.cases), std::begin(st.cases));
      st.intermediate_points = step2_stats.intermediate_points, st.replans = step2_stats.replans;
      st.unresolved_tracks = step2_stats.unresolved_tracks, st.limits_hit = step2_stats.limits_hit;
      out.risk_nodes = std::move(step2_risk);
    }
  }
  if (!certified && !stop.reached()) {
    // (Uncertified, nothing decides between the two: the re-plans at once.)
    if (!options.certify) shifted = shift(true, st, out.risk_nodes);
    const auto centre = [&](Work& x) {
      const auto t3 = std::chrono::steady_clock::now();
      st.positions_moved = Centring(world, cache.model(), cache.frame()).run(x, options.centre_below, stop);
      st.centring_ms += ms_since(t3);
    };
    bool centred = false;
    bool replanned = !options.certify || options.max_replans == 0;
    // The relocalisations, rounds of: place (estimated success at least the target), test.
    Relocaliser relocaliser(world, options, st);
    bool covariance_refused = false;
    double target = options.certify ? 1 - (1 - p) / 2 : p;
    uint64_t runs = options.profile_runs;
    for (int round = 0; round < std::max(1, options.max_rounds) && !stop.reached(); ++round) {
      ++st.rounds;
      w = shifted;
      const auto t2 = std::chrono::steady_clock::now();
      const double centring_before = st.centring_ms;
      // The covariance placement first (Placement::CovarianceEstimate), until a certificate refuses one
      // of its placements or it finds none: then the Monte Carlo profiles.
      const bool by_covariance = options.placement == Placement::CovarianceEstimate && !covariance_refused;
      const uint64_t round_seed = options.seed + 31ULL * static_cast<uint64_t>(round + 1);
      // A placement; centring, once, when the path as step 2 left it has none that reaches the
      // target with these runs, then placed again.
      const auto place_centring_once = [&](bool by_estimate) {
        auto placed = relocaliser.place(w, target, runs, round_seed, by_estimate);
        if (!placed.feasible && options.centre_positions && !centred && !stop.reached()) {
          centred = true;
          centre(shifted);
          w = shifted;
          placed = relocaliser.place(w, target, runs, round_seed, by_estimate);
        }
        return placed;
      };
      auto choice = place_centring_once(by_covariance);
      bool placed_by_covariance = by_covariance;
      // No placement by the estimate, or one of so many segments that each may fail only less
      // often than the estimate was seen to follow the Monte Carlo (1/kMostCovarianceSegments of
      // the budget; docs/robust.md): the Monte Carlo profiles place, no test spent.
      const std::size_t segments = reloc_indices(w).size() - 1;
      if (by_covariance && (!choice.feasible || segments > kMostCovarianceSegments) && !stop.reached()) {
        covariance_refused = true;
        placed_by_covariance = false;
        w = shifted;
        choice = place_centring_once(false);
      }
      // Not feasible with this few runs per profile: again with as many as the placement needs
      // (no test is spent on it), up to max_profile_runs.
      const uint64_t most = std::max(options.max_profile_runs, options.profile_runs);
      while (!choice.feasible && choice.runs_needed > runs && runs < most && !stop.reached()) {
        runs = std::min(most, std::max(2 * runs, choice.runs_needed));
        w = shifted;
        choice = relocaliser.place(w, target, runs, options.seed + 31ULL * static_cast<uint64_t>(round + 1) + runs);
      }
      st.profile_runs = placed_by_covariance ? 0 : runs;
      st.placed_by_covariance = placed_by_covariance;
      st.relocalisation_ms += ms_since(t2) - (st.centring_ms - centring_before);  // centring apart
      st.estimated_success = choice.estimated;
      st.relocalisations_one_per_turn = choice.one_per_turn;
      if (!options.certify || stop.reached()) break;
      certified = test(w, false, 0);
      if (certified) break;
      if (placed_by_covariance) {  // refused: the next round places by the Monte Carlo profiles
        covariance_refused = true;
        continue;
      }
      if (!replanned) {  // the next round on the path the re-plans change
        replanned = true;
        shifted = shift(true, st, out.risk_nodes);
        if (centred) centre(shifted);
        continue;
      }
      // Not certified. When even the estimate stays below p, more runs will not find a placement
      // on this path: no more rounds.
      if (!choice.feasible && choice.estimated < p) break;
      // Else a higher target and more runs per segment.
      target = 1 - (1 - target) / 3;
      runs *= 2;
    }
  }
  if (options.certify) {
    if (!certified && best) w = *best;  // the best path tried, with the lower bound it reached
    st.certificate = best_certificate;
    out.certified = certified;
    out.claimed_probability = certified ? p : std::floor(best_certificate.lower_bound * 1000.0) / 1000.0;
  } else {
    // Uncertified: no claim is made (claimed_probability stays 0, certified false).
    out.certified = false;
    out.claimed_probability = 0;
  }
  st.relocalisations = counted_relocalisations(w);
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
  if (options.certify && !certified) {
    if (stop.reached()) {
      out.status = planners::PlanStatus::Timeout;
      out.message = "timeout: the time limit ended the robust planning; the claim is the best certified lower bound";
    } else {
      out.status = planners::PlanStatus::Incomplete;
      out.message = "incomplete: no placement of relocalisations was certified at p = " + shortest_text(p) + " in " +
                    std::to_string(st.rounds) + " round(s) (max_rounds); the claim is the best certified lower bound";
    }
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
  // What the returned path's tracks are made with (result_tracks, for the picture: not planning).
  out.track_settings = {options.noise, k, options.max_piece, options.step2_horizon};
  st.time_ms = ms_since(t0);
  return out;
}

}  // namespace mvnplan::robust
