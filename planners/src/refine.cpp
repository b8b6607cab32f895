// Local refinement near tight spots: planners/refine.hpp, docs/narrow_passages.md.
#include "mvnplan/planners/refine.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <numbers>
#include <optional>
#include <utility>

#include "cache_data.hpp"
#include "engine.hpp"
#include "mvnplan/core/angle.hpp"
#include "mvnplan/core/stopwatch.hpp"
#include "mvnplan/mvn/create.hpp"
#include "mvnplan/mvn/setops.hpp"

namespace mvnplan::planners {
namespace {

using detail::CacheData;
using Clock = std::chrono::steady_clock;

/// The footprint eroded by `delta`: the intersection of its edges' half-planes each moved
/// inward by `delta` (short edges such as chamfers may vanish; the result stays convex), or
/// nullopt when nothing is left. Used only for the guide model, which is optimistic.
std::optional<std::vector<geometry::Vec2>> shrunk(const std::vector<geometry::Vec2>& poly, double delta) {
  const size_t n = poly.size();
  if (n < 3) return std::nullopt;
  double area2 = 0;
  for (size_t k = 0; k < n; ++k) {
    const auto& a = poly[k];
    const auto& b = poly[(k + 1) % n];
    area2 += a.x * b.y - b.x * a.y;
  }
  const double side = area2 > 0 ? 1.0 : -1.0;  // the interior is on the left of counter-clockwise edges
  std::vector<geometry::Vec2> out = poly;
  for (size_t k = 0; k < n && !out.empty(); ++k) {
    const auto& a = poly[k];
    const auto& b = poly[(k + 1) % n];
    const double dx = b.x - a.x, dy = b.y - a.y, len = std::hypot(dx, dy);
    if (len <= 0) continue;
    const double nx = -side * dy / len, ny = side * dx / len;  // unit inward normal
    const double c = nx * a.x + ny * a.y + delta;               // keep n . p >= c
    // Sutherland-Hodgman: clip `out` by the half-plane.
    std::vector<geometry::Vec2> clipped;
    for (size_t q = 0; q < out.size(); ++q) {
      const auto& p0 = out[q];
      const auto& p1 = out[(q + 1) % out.size()];
      const double s0 = nx * p0.x + ny * p0.y - c, s1 = nx * p1.x + ny * p1.y - c;
      if (s0 >= 0) clipped.push_back(p0);
      if ((s0 >= 0) != (s1 >= 0)) {
        const double t = s0 / (s0 - s1);
        clipped.push_back({p0.x + t * (p1.x - p0.x), p0.y + t * (p1.y - p0.y)});
      }
    }
    out = std::move(clipped);
  }
  // Points the clipping put (almost) on top of each other count once.
  std::vector<geometry::Vec2> unique;
  for (const auto& p : out) {
    if (unique.empty() || std::hypot(p.x - unique.back().x, p.y - unique.back().y) > 1e-9) unique.push_back(p);
  }
  while (unique.size() > 1 && std::hypot(unique.front().x - unique.back().x, unique.front().y - unique.back().y) <= 1e-9) {
    unique.pop_back();
  }
  out = std::move(unique);
  if (out.size() < 3) return std::nullopt;
  double left2 = 0;
  for (size_t k = 0; k < out.size(); ++k) {
    const auto& a = out[k];
    const auto& b = out[(k + 1) % out.size()];
    left2 += a.x * b.y - b.x * a.y;
  }
  if (std::abs(left2) < 1e-9) return std::nullopt;
  return out;
}

/// A pose of the guide path and whether the base model's voxel holding it is free.
struct Sample {
  Pose pose;
  double along = 0;  ///< driven distance from the start, metres
  bool free = false;
};

/// Joins path pieces whose ends coincide (the next piece starts where the last one ended).
void append_piece(std::vector<Pose>& path, const std::vector<Pose>& piece) {
  if (piece.empty()) return;
  if (path.empty()) {
    path = piece;
    return;
  }
  path.insert(path.end(), piece.begin() + 1, piece.end());
}

void add_counts(PlanStats& into, const PlanStats& from) {
  into.expanded += from.expanded;
  into.generated += from.generated;
  into.pruned += from.pruned;
  into.capped += from.capped;
  into.reopened += from.reopened;
  into.codes_visited += from.codes_visited;
  into.image_codes += from.image_codes;
  into.corridor_codes += from.corridor_codes;
  into.turn_layer_expanded += from.turn_layer_expanded;
  into.turn_layer_edges += from.turn_layer_edges;
  into.field_guide_steps += from.field_guide_steps;
  into.field_guide_radius = std::max(into.field_guide_radius, from.field_guide_radius);
  into.smoothed += from.smoothed;
  into.shortened += from.shortened;
  // The searches that made the pieces ("windows", "turn-points"), each once.
  if (from.method.empty()) return;
  size_t at = 0;
  while (at <= into.method.size()) {
    const size_t end = std::min(into.method.find('+', at), into.method.size());
    if (into.method.compare(at, end - at, from.method) == 0) return;
    at = end + 1;
  }
  if (!into.method.empty()) into.method.push_back('+');
  into.method.append(from.method);
}

class Refiner {
 public:
  Refiner(const geometry::Map& map, const geometry::Robot& robot, const cspace::BuiltModel& base,
          const cspace::ModelOptions& base_options, const ModelCache& base_cache, const MvnOptions& options,
          const RefineOptions& refine, const PreparedRefinement* prepared = nullptr)
      : map_(map), robot_(robot), base_options_(base_options), cache_(base_cache), options_(options),
        refine_(refine), data_(base_cache.data()), frame_(base.frame),
        prepared_(prepared != nullptr && prepared->guide ? prepared : nullptr) {
    for (const auto& v : robot.footprint()) reach_m_ = std::max(reach_m_, std::hypot(v.x, v.y));
    window_options_ = options;
    window_options_.limits.max_expansions = std::min<std::size_t>(options.limits.max_expansions, 200'000);
    // In a prepared window (a search that fails there is followed by a window built for the
    // query): fewer expansions.
    prepared_options_ = window_options_;
    prepared_options_.limits.max_expansions = std::min<std::size_t>(options.limits.max_expansions, kPreparedExpansions);
  }

  RefinedPlan run(const Pose& start, const Pose& goal) {
    const auto t0 = Clock::now();
    RefinedPlan out;
    out.result = plan_mvn(cache_, start, goal, options_);
    if (out.result.status != PlanStatus::Incomplete || refine_.levels <= 0) return out;
    const PlanResult base_answer = out.result;
    auto give_up = [&](std::string why) {
      out.result = base_answer;
      if (!out.result.stats.limit.empty()) out.result.stats.limit.append(",");
      out.result.stats.limit.append("refinement");
      out.message = std::move(why);
      out.result.stats.time_ms = ms_since(t0);
      return out;
    };
    auto timed_out = [&](const std::string& why, const std::vector<std::string>& spots) {
      out.result = base_answer;
      out.result.status = PlanStatus::Timeout;
      out.result.poses.clear();
      out.message = "timeout: " + why + (spots.empty() ? std::string() : "; corridors closed at " + join(spots));
      out.result.message = out.message;
      out.result.stats.time_ms = ms_since(t0);
      return out;
    };

    // Step 1: the optimistic model (made once per model when prepared).
    std::shared_ptr<const cspace::BuiltModel> guide_built;
    std::shared_ptr<const ModelCache> guide_cache0;
    bool optimistic_model = false;
    if (prepared_ != nullptr) {
      guide_built = prepared_->guide;
      guide_cache0 = prepared_->guide_cache;
      shrink_m_ = prepared_->shrink_m;
      optimistic_model = prepared_->optimistic;
    } else {
      std::string why;
      if (!make_guide(guide_built, optimistic_model, why)) return give_up(why);
      guide_cache0 = std::make_shared<const ModelCache>(guide_built->model, guide_built->frame);
    }
    // The proof: start and goal in different components of the optimistic model's voxel graph
    // (6-connected; the slack above lets a free path avoid crossing cell edges and corners), so
    // no collision-free path joins them.
    if (optimistic_model) {
      const detail::Engine engine(guide_cache0->data(), start, goal, options_.check);
      const auto a = engine.components_holding(start), b = engine.components_holding(goal);
      std::vector<uint32_t> common;
      std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(common));
      if (!a.empty() && !b.empty() && common.empty()) {
        out.proven_no_path = true;
        RefinedPlan proven = give_up(
            "no path: the start and the goal lie in different components of the optimistic model (the footprint "
            "eroded by 3 cells and two sector sweeps at its reach), so no collision-free path joins them");
        proven.result.status = PlanStatus::NoPath;
        proven.result.stats.limit.clear();
        proven.result.message = proven.message;
        return proven;
      }
    }
    // Steps 2-4 along one guide path after another: when a tight spot of the guide is crossed
    // by no window, that corridor is closed in the guide model (its reference points there are
    // removed) and the next guide path takes another corridor, until one is crossed all along,
    // the guide model has no path left, or a limit ends it.
    // The guide model with the corridors closed so far (a copy, made at the first closing).
    const cspace::GridFrame guide_frame = guide_built->frame;
    std::optional<cspace::Model> closed;
    std::optional<ModelCache> closed_cache;
    std::vector<std::string> blocked_spots;
    for (int attempt = 0;; ++attempt) {
      if (window_options_.limits.stop.reached()) return timed_out("refinement: the time limit ended it", blocked_spots);
      const ModelCache& guide_cache = closed_cache ? *closed_cache : *guide_cache0;
      const PlanResult guide = plan_mvn(guide_cache, start, goal, window_options_);
      ++out.guides;
      if (guide.status == PlanStatus::Timeout) return timed_out("refinement: the time limit ended a guide search", blocked_spots);
      if (!guide.solved()) {
        if (attempt == 0) {
          return give_up("incomplete: refinement: the guide search found no path in the optimistic model (" +
                         guide.message + ")");
        }
        return give_up("incomplete: the optimistic model has no corridor left; " + std::to_string(attempt) +
                       " corridor(s) closed at tight spots no window crossed (at refinement level " +
                       std::to_string(refine_.levels) + "): " + join(blocked_spots));
      }
      // The prepared crossings, when they join the start's component to the goal's by a path
      // at most kLinkedLength times the guide path's length.
      if (attempt == 0 && prepared_ != nullptr && !prepared_->links.empty()) {
        if (auto joined = join_by_links(start, goal, t0, kLinkedLength * guide.stats.length_m)) {
          joined->guides = out.guides;
          return std::move(*joined);
        }
      }
      const auto samples = sample(guide.poses);
      const auto stretches = tight_stretches(samples);
      out.links = stretches.size();
      if (stretches.empty()) {
        return give_up("incomplete: refinement: the base model holds the whole guide path, yet found no path");
      }
      if (static_cast<int>(stretches.size()) > refine_.max_links) {
        return give_up("incomplete: " + std::to_string(stretches.size()) +
                       " tight spots along the guide path, more than max_links");
      }
      std::optional<std::pair<size_t, size_t>> failed;
      std::vector<Pose> path;
      PlanStats total;
      Pose at = start;
      out.windows.clear();
      for (const auto& [first, last] : stretches) {
        // The prepared windows first; then built ones, the coarser level first at both entry
        // distances (a finer window model costs about 2^(3 level) times as much to build), and
        // entered a robot's reach before the spot first (more room to turn than 2 cells).
        bool crossed = false;
        for (const bool use_prepared : {true, false}) {
          if (use_prepared && prepared_ == nullptr) continue;
          for (int level = 1; level <= refine_.levels && !crossed; ++level) {
            for (const double backoff : {reach_m_, 2 * frame_.resolution}) {
              if (window_options_.limits.stop.reached()) return timed_out("refinement: the time limit ended it", blocked_spots);
              crossed = cross(samples, first, last, backoff, level, use_prepared, at, path, total, out);
              if (crossed) break;
            }
          }
          if (crossed) break;
        }
        if (!crossed) {
          failed = std::pair{first, last};
          break;
        }
      }
      if (failed && (window_options_.limits.stop.reached() || no_time_for_window_)) {
        return timed_out(no_time_for_window_ ? "refinement: the time left is shorter than the next window model's build"
                                             : "refinement: the time limit ended a window",
                         blocked_spots);
      }
      if (!failed) {
        const PlanResult last = plan_mvn(cache_, at, goal, options_);
        if (last.status == PlanStatus::Timeout) return timed_out("refinement: the time limit ended the last piece", blocked_spots);
        if (last.solved()) {
          append_piece(path, last.poses);
          add_counts(total, last.stats);
          solved(out, std::move(path), total, start, goal, "");
          out.result.stats.time_ms = ms_since(t0);
          return out;
        }
        // The last window's exit does not join the goal: close the corridor at the last spot.
        failed = stretches.back();
      }
      const Pose& spot = samples[failed->first].pose;
      out.spots.push_back({spot.x, spot.y});
      blocked_spots.push_back("(" + format_m(spot.x) + ", " + format_m(spot.y) + ")");
      if (attempt + 1 >= refine_.max_guides) {
        return give_up("incomplete: max_guides (" + std::to_string(refine_.max_guides) +
                       ") corridors tried; each is blocked at a tight spot no window crossed: " + join(blocked_spots));
      }
      closed_cache.reset();  // it refers to the model about to change
      if (!closed) closed = guide_built->model;
      close_corridor(*closed, guide_frame, samples, failed->first, failed->second);
      closed_cache.emplace(*closed, guide_frame);
    }
  }

 private:
  /// The stretches [first, last] of samples the base model does not hold; tight spots closer
  /// than twice the robot's reach share one.
  [[nodiscard]] std::vector<std::pair<size_t, size_t>> tight_stretches(const std::vector<Sample>& samples) const {
    std::vector<std::pair<size_t, size_t>> stretches;
    for (size_t k = 0; k < samples.size(); ++k) {
      if (samples[k].free) continue;
      size_t e = k;
      while (e + 1 < samples.size() && !samples[e + 1].free) ++e;
      if (!stretches.empty() && samples[k].along - samples[stretches.back().second].along < 2 * reach_m_) {
        stretches.back().second = e;
      } else {
        stretches.emplace_back(k, e);
      }
      k = e;
    }
    return stretches;
  }

  /// Removes from the guide model every configuration whose reference point lies within
  /// `2 * shrink + 2 cells` of the stretch samples[first..last] (all headings): the optimistic
  /// robot's extra room on each side is at most the shrink, so no guide path passes that tight
  /// spot again.
  void close_corridor(cspace::Model& model, const cspace::GridFrame& frame, const std::vector<Sample>& samples,
                      size_t first, size_t last) const {
    double xmin = samples[first].pose.x, xmax = xmin, ymin = samples[first].pose.y, ymax = ymin;
    for (size_t k = first; k <= last; ++k) {
      xmin = std::min(xmin, samples[k].pose.x);
      xmax = std::max(xmax, samples[k].pose.x);
      ymin = std::min(ymin, samples[k].pose.y);
      ymax = std::max(ymax, samples[k].pose.y);
    }
    const double pad = 2 * shrink_m_ + 2 * frame.resolution;
    const int64_t side = frame.side();
    const auto cell = [&](int64_t v) { return static_cast<uint32_t>(std::clamp<int64_t>(v, 0, side - 1)); };
    const uint32_t i0 = cell(frame.cell_x(xmin - pad)), i1 = cell(frame.cell_x(xmax + pad));
    const uint32_t j0 = cell(frame.cell_y(ymin - pad)), j1 = cell(frame.cell_y(ymax + pad));
    std::vector<mvn::Code> removed;
    const int theta_bits = model.space.width(2);
    mvn::for_each_dyadic_interval(i0, i1, [&](mvn::DyadicInterval ix) {
      mvn::for_each_dyadic_interval(j0, j1, [&](mvn::DyadicInterval iy) {
        removed.push_back(mvn::Code::dyadic(model.space, {ix.lo, iy.lo, 0}, std::array<int, 3>{ix.level, iy.level, theta_bits}));
      });
    });
    std::vector<mvn::Code> kept = mvn::difference(model.codes, removed, model.space);
    model.codes = std::move(kept);
    model.tree = mvn::MvnTree(model.space);
    model.tree.insert_all(model.codes);
  }

  static std::string join(const std::vector<std::string>& parts) {
    std::string s;
    for (const auto& p : parts) s += (s.empty() ? "" : ", ") + p;
    return s;
  }

  /// The joined path as the refinement's answer: its pieces' counts, the planner's name, the
  /// method "refine(<searches><suffix>)", measured (the time is the caller's).
  void solved(RefinedPlan& out, std::vector<Pose> path, const PlanStats& total, const Pose& start, const Pose& goal,
              const char* suffix) const {
    out.result = PlanResult{};
    out.result.status = PlanStatus::Solved;
    out.result.poses = std::move(path);
    out.result.poses.front() = start;
    out.result.poses.back() = goal;
    out.result.stats = total;
    out.result.stats.planner = options_.turn_points ? "turn-points+mvn+refine" : "mvn+refine";
    out.result.stats.method = "refine(";
    out.result.stats.method.append(total.method).append(suffix).append(")");
    measure_path(out.result.poses, out.result.stats);
  }

  [[nodiscard]] uint32_t base_component(const Pose& p) const {
    return data_.component(frame_.cell_x(p.x), frame_.cell_y(p.y), frame_.sector_of(p.theta));
  }

  void add_link(PreparedRefinement& out, size_t window, const Pose& a, const Pose& b, const PlanResult& across) const {
    const uint32_t ca = base_component(a), cb = base_component(b);
    if (ca == detail::CacheData::kNoComponent || cb == detail::CacheData::kNoComponent || ca == cb) return;
    out.links.push_back({ca, cb, a, b, across.poses, across.stats.length_m, window});
  }

  /// The prepared crossings joining the start's base component to the goal's: the chain of
  /// least length counted along straight lines between them (Dijkstra over the crossings),
  /// with base pieces between them; nullopt when they do not join them, a base piece is not
  /// found or the path is longer than `max_length` (the guide path then refines as without
  /// them).
  std::optional<RefinedPlan> join_by_links(const Pose& start, const Pose& goal, std::chrono::steady_clock::time_point t0,
                                           double max_length) {
    const uint32_t cs = base_component(start), cg = base_component(goal);
    if (cs == detail::CacheData::kNoComponent || cg == detail::CacheData::kNoComponent || cs == cg) return std::nullopt;
    const auto& links = prepared_->links;
    const auto gap = [](const Pose& p, const Pose& q) { return std::hypot(q.x - p.x, q.y - p.y); };
    // Node l: arrived at links[l].to; dist: the straight-line length so far.
    const size_t n = links.size();
    constexpr double kInf = std::numeric_limits<double>::infinity();
    std::vector<double> dist(n, kInf);
    std::vector<size_t> parent(n, SIZE_MAX);
    std::vector<uint8_t> done(n, 0);
    for (size_t l = 0; l < n; ++l) {
      if (links[l].from_component == cs) dist[l] = gap(start, links[l].from) + links[l].length_m;
    }
    double best = kInf;
    size_t last = SIZE_MAX;
    for (;;) {
      size_t u = SIZE_MAX;
      for (size_t l = 0; l < n; ++l) {
        if (!done[l] && dist[l] < kInf && (u == SIZE_MAX || dist[l] < dist[u])) u = l;
      }
      if (u == SIZE_MAX || dist[u] >= best) break;
      done[u] = 1;
      if (links[u].to_component == cg && dist[u] + gap(links[u].to, goal) < best) {
        best = dist[u] + gap(links[u].to, goal);
        last = u;
      }
      for (size_t l = 0; l < n; ++l) {
        if (done[l] || links[l].from_component != links[u].to_component) continue;
        const double d = dist[u] + gap(links[u].to, links[l].from) + links[l].length_m;
        if (d < dist[l]) dist[l] = d, parent[l] = u;
      }
    }
    if (last == SIZE_MAX || best > max_length) return std::nullopt;
    std::vector<size_t> chain;
    for (size_t l = last; l != SIZE_MAX; l = parent[l]) chain.push_back(l);
    std::reverse(chain.begin(), chain.end());
    RefinedPlan out;
    std::vector<Pose> path;
    PlanStats total;
    Pose at = start;
    for (const size_t l : chain) {
      const PreparedLink& link = links[l];
      const PlanResult before = plan_mvn(cache_, at, link.from, options_);
      if (!before.solved()) return std::nullopt;
      append_piece(path, before.poses);
      add_counts(total, before.stats);
      append_piece(path, link.poses);
      at = link.to;
      const PreparedWindow& w = prepared_->windows[link.window];
      out.windows.push_back({w.bounds, w.built->frame.resolution, w.built->frame.sectors, w.level,
                             w.built->model.codes.size(), 0.0, true, link.from, link.to});
    }
    const PlanResult final_piece = plan_mvn(cache_, at, goal, options_);
    if (!final_piece.solved()) return std::nullopt;
    append_piece(path, final_piece.poses);
    add_counts(total, final_piece.stats);
    out.links_used = chain.size();
    solved(out, std::move(path), total, start, goal, "+prepared");
    if (out.result.stats.length_m > max_length) return std::nullopt;
    out.result.stats.time_ms = ms_since(t0);
    return out;
  }

  /// Metres with two decimals, no trailing dot.
  static std::string format_m(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    return buf;
  }

  [[nodiscard]] bool base_free(const Pose& p) const {
    return data_.free(frame_.cell_x(p.x), frame_.cell_y(p.y), frame_.sector_of(p.theta));
  }

  /// The guide path sampled every quarter cell of driving and every quarter sector of turning.
  [[nodiscard]] std::vector<Sample> sample(const std::vector<Pose>& poses) const {
    std::vector<Sample> out;
    double along = 0;
    out.push_back({poses.front(), 0, base_free(poses.front())});
    for (size_t k = 1; k < poses.size(); ++k) {
      const Pose& a = poses[k - 1];
      const Pose& b = poses[k];
      const double dist = std::hypot(b.x - a.x, b.y - a.y);
      const double turn = wrap_angle(b.theta - a.theta);
      const int steps = std::max(1, static_cast<int>(std::ceil(std::max(dist / (frame_.resolution / 4),
                                                                         std::abs(turn) / (frame_.sector_width() / 4)))));
      for (int q = 1; q <= steps; ++q) {
        const double t = static_cast<double>(q) / steps;
        const Pose p{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), wrap_angle(a.theta + t * turn)};
        out.push_back({p, along + t * dist, base_free(p)});
      }
      along += dist;
    }
    return out;
  }

  /// Step 1's optimistic model: the footprint eroded by d > 2 sqrt(2) r + 2 reach sin(w / 2)
  /// (r: cell side, w: sector width). A configuration (P, theta) free in the map has its voxel
  /// (the cell holding P, the sector holding theta) free in it: a blocked cell within the
  /// voxel's mask holds an obstacle point within sqrt(2) r of a point of the eroded robot at
  /// some P' of the cell (|P - P'| <= sqrt(2) r) and some heading of the sector (a point moves
  /// at most 2 reach sin(w / 2) turning through it), so that obstacle point would lie inside the
  /// whole robot at (P, theta). d = 3 r + 2 reach sin(w / 2) also covers the hull's arc
  /// enclosure and leaves slack, so every configuration near a free one is in the model. A
  /// footprint too small for that is eroded by less (`optimistic` false: nothing is proven).
  bool make_guide(std::shared_ptr<const cspace::BuiltModel>& guide, bool& optimistic, std::string& why) {
    const double required = 3 * frame_.resolution + 2 * reach_m_ * std::sin(frame_.sector_width() / 2);
    std::optional<std::vector<geometry::Vec2>> small;
    for (double d = required; d > frame_.resolution / 4 && !small; d /= 2) {
      small = shrunk(robot_.footprint(), d);
      shrink_m_ = d;
    }
    if (!small) {
      why = "incomplete: refinement: the footprint is too small to erode for a guide model";
      return false;
    }
    optimistic = shrink_m_ == required;
    try {
      const auto tg = Clock::now();
      guide = std::make_shared<const cspace::BuiltModel>(cspace::build_model(
          map_, geometry::Robot::from_footprint(robot_.name() + " (guide)", *small), base_options_));
      learn_build_rate(ms_since(tg), guide->frame.side(), guide->frame.sectors);
    } catch (const std::exception& e) {
      why = std::string("incomplete: refinement: no guide model: ") + e.what();
      return false;
    }
    return true;
  }

  /// Where a window around samples[first..last] is entered and left (`backoff` metres of guide
  /// path before and after it) and its bounds: the samples between and the robot's reach plus
  /// margin_m (plus `extra`) around them, in base cells, within the map.
  struct Span {
    size_t in = 0, ex = 0;
    geometry::Bounds bounds;
  };
  [[nodiscard]] std::optional<Span> window_around(const std::vector<Sample>& samples, size_t first, size_t last,
                                                  double backoff, double extra = 0) const {
    size_t in = first, ex = last;
    while (in > 0 && samples[in - 1].free && samples[first].along - samples[in - 1].along <= backoff) --in;
    while (ex + 1 < samples.size() && samples[ex + 1].free && samples[ex + 1].along - samples[last].along <= backoff) {
      ++ex;
    }
    if (in == first || ex == last) return std::nullopt;  // the guide leaves the base model right at the start or goal
    double xmin = samples[in].pose.x, xmax = xmin, ymin = samples[in].pose.y, ymax = ymin;
    for (size_t k = in; k <= ex; ++k) {
      xmin = std::min(xmin, samples[k].pose.x);
      xmax = std::max(xmax, samples[k].pose.x);
      ymin = std::min(ymin, samples[k].pose.y);
      ymax = std::max(ymax, samples[k].pose.y);
    }
    const double pad = reach_m_ + refine_.margin_m + extra;
    const int64_t side = frame_.side();
    const int64_t ci0 = std::clamp<int64_t>(frame_.cell_x(xmin - pad), 0, side - 1);
    const int64_t cj0 = std::clamp<int64_t>(frame_.cell_y(ymin - pad), 0, side - 1);
    const int64_t ci1 = std::clamp<int64_t>(frame_.cell_x(xmax + pad) + 1, 1, side);
    const int64_t cj1 = std::clamp<int64_t>(frame_.cell_y(ymax + pad) + 1, 1, side);
    const geometry::Bounds& mb = map_.bounds();
    const geometry::Bounds window{frame_.x_of(static_cast<double>(ci0)), frame_.y_of(static_cast<double>(cj0)),
                                  std::min(mb.xmax, frame_.x_of(static_cast<double>(ci1))),
                                  std::min(mb.ymax, frame_.y_of(static_cast<double>(cj1)))};
    if (!(window.xmax > window.xmin && window.ymax > window.ymin)) return std::nullopt;
    return Span{in, ex, window};
  }

  static bool holds(const geometry::Bounds& outer, const geometry::Bounds& inner) {
    constexpr double eps = 1e-9;
    return outer.xmin <= inner.xmin + eps && outer.ymin <= inner.ymin + eps && inner.xmax <= outer.xmax + eps &&
           inner.ymax <= outer.ymax + eps;
  }

  /// The window model at `level` over `window`: cells 2^-level as wide and 2^level times the
  /// sectors, in the window only. Null when the time left cannot hold its build (as predicted
  /// from the builds so far: time per voxel, the grid a power of two of the cells) or it cannot
  /// be built (e.g. the grid would exceed the side limit).
  std::shared_ptr<const cspace::BuiltModel> build_window(const geometry::Bounds& window, int level, double& build_ms) {
    cspace::ModelOptions fine_options = base_options_;
    fine_options.resolution = frame_.resolution / static_cast<double>(1 << level);
    fine_options.sectors = std::min(geometry::kMaxSectors, frame_.sectors << level);
    fine_options.window = window;
    const auto& stop = window_options_.limits.stop;
    if (stop.limited() && ms_per_voxel_ > 0) {
      const double cells = std::max(window.width(), window.height()) / *fine_options.resolution;
      const double grid_side = std::exp2(std::ceil(std::log2(std::max(1.0, cells))));
      const double predicted_ms = ms_per_voxel_ * grid_side * grid_side * fine_options.sectors;
      if (Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(predicted_ms)) >
          stop.deadline) {
        no_time_for_window_ = true;
        return nullptr;
      }
    }
    const auto t0 = Clock::now();
    try {
      auto fine = std::make_shared<const cspace::BuiltModel>(cspace::build_model(map_, robot_, fine_options));
      build_ms = ms_since(t0);
      learn_build_rate(build_ms, fine->frame.side(), fine->frame.sectors);
      return fine;
    } catch (const std::exception&) {
      return nullptr;
    }
  }

  /// A window around samples[first..last], entered `backoff` metres of guide path before it
  /// and left as far after it, at `level`: a prepared window holding it (`use_prepared`) or one
  /// built now. On success appends the base piece from `at` to the entry and the fine piece
  /// across, and moves `at` to the exit.
  bool cross(const std::vector<Sample>& samples, size_t first, size_t last, double backoff, int level,
             bool use_prepared, Pose& at, std::vector<Pose>& path, PlanStats& total, RefinedPlan& out) {
    const std::optional<Span> span = window_around(samples, first, last, backoff);
    if (!span) return false;
    const Pose entry = samples[span->in].pose;
    const Pose exit = samples[span->ex].pose;
    std::shared_ptr<const cspace::BuiltModel> fine;
    std::shared_ptr<const ModelCache> fine_cache;
    double build_ms = 0;
    geometry::Bounds window = span->bounds;
    if (use_prepared) {
      for (const PreparedWindow& w : prepared_->windows) {
        if (w.level == level && holds(w.bounds, span->bounds)) {
          fine = w.built, fine_cache = w.cache, window = w.bounds;
          break;
        }
      }
      if (!fine) return false;
    } else {
      fine = build_window(span->bounds, level, build_ms);
      if (!fine) return false;
      fine_cache = std::make_shared<const ModelCache>(fine->model, fine->frame);
      ++out.windows_tried;
    }
    const PlanResult across = plan_mvn(*fine_cache, entry, exit, use_prepared ? prepared_options_ : window_options_);
    if (use_prepared && across.stats.expansions_cut) ++out.prepared_searches_cut;
    if (!across.solved()) return false;
    const PlanResult before = plan_mvn(cache_, at, entry, options_);
    if (!before.solved()) return false;
    append_piece(path, before.poses);
    add_counts(total, before.stats);
    append_piece(path, across.poses);
    add_counts(total, across.stats);
    at = exit;
    out.windows.push_back({window, fine->frame.resolution, fine->frame.sectors, level, fine->model.codes.size(),
                           build_ms, use_prepared, entry, exit});
    return true;
  }

 public:
  /// prepare_refinement (refine.hpp).
  PreparedRefinement prepare() {
    const auto t0 = Clock::now();
    PreparedRefinement out;
    out.levels = refine_.levels;
    const auto finish = [&] {
      out.prepare_ms = ms_since(t0);
      return std::move(out);
    };
    if (refine_.levels <= 0) return finish();
    // The components of the base model worth joining.
    const double cell_m2 = frame_.resolution * frame_.resolution;
    std::vector<detail::CacheData::ComponentSummary> parts;
    for (const auto& c : data_.component_summaries()) {
      if (static_cast<double>(c.cells) * cell_m2 >= PreparedRefinement::min_component_m2) parts.push_back(c);
    }
    out.components = parts.size();
    if (parts.size() < 2) return finish();
    std::shared_ptr<const cspace::BuiltModel> guide;
    std::string why;
    const auto tg = Clock::now();
    if (!make_guide(guide, out.optimistic, why)) {
      out.message = why;
      return finish();
    }
    out.guide = guide;
    out.guide_cache = std::make_shared<const ModelCache>(guide->model, guide->frame);
    out.shrink_m = shrink_m_;
    out.guide_ms = ms_since(tg);
    const detail::CacheData& guide_data = out.guide_cache->data();
    const auto pose_of = [&](const detail::CacheData::ComponentSummary& c) {
      return Pose{frame_.x_of(static_cast<double>(c.i) + 0.5), frame_.y_of(static_cast<double>(c.j) + 0.5),
                  wrap_angle(c.sector * frame_.sector_width())};
    };
    const auto guide_component = [&](const Pose& p) {
      return guide_data.component(frame_.cell_x(p.x), frame_.cell_y(p.y), frame_.sector_of(p.theta));
    };
    // Pairs of components, the nearest first (their poses' distance), that the guide model
    // joins: a guide path from the larger one's pose to the other's.
    std::vector<std::pair<double, std::pair<size_t, size_t>>> pairs;
    std::vector<Pose> poses;
    std::vector<uint32_t> in_guide;
    for (const auto& c : parts) poses.push_back(pose_of(c)), in_guide.push_back(guide_component(poses.back()));
    for (size_t a = 0; a < parts.size(); ++a) {
      for (size_t b = a + 1; b < parts.size(); ++b) {
        if (in_guide[a] != in_guide[b] || in_guide[a] == detail::CacheData::kNoComponent) continue;
        pairs.push_back({std::hypot(poses[b].x - poses[a].x, poses[b].y - poses[a].y), {a, b}});
      }
    }
    std::sort(pairs.begin(), pairs.end());
    if (pairs.size() > kPreparedGuides) pairs.resize(kPreparedGuides);
    for (const auto& [d, ab] : pairs) {
      const Pose from = poses[ab.first], to = poses[ab.second];
      const PlanResult g = plan_mvn(*out.guide_cache, from, to, window_options_);
      ++out.guides;
      if (!g.solved()) continue;
      const auto samples = sample(g.poses);
      const auto stretches = tight_stretches(samples);
      for (size_t q = 0; q < stretches.size() && static_cast<int>(q) < refine_.max_links; ++q) {
        const auto [first, last] = stretches[q];
        for (int level = 1; level <= refine_.levels; ++level) {
          const double backoffs[] = {reach_m_, 2 * frame_.resolution};
          std::optional<Span> span, grown;
          double used_backoff = 0;
          for (const double b : backoffs) {
            span = window_around(samples, first, last, b);
            if (span) {
              used_backoff = b;
              break;
            }
          }
          if (!span) break;
          // Grown by as much of kPreparedMargin as the side limit allows (none: not prepared).
          const double most = PreparedRefinement::max_side_cells * frame_.resolution * (1 + 1e-9);
          for (const double f : {1.0, 0.5, 0.0}) {
            grown = window_around(samples, first, last, used_backoff, f * PreparedRefinement::kPreparedMargin);
            if (grown && std::max(grown->bounds.width(), grown->bounds.height()) <= most) break;
            grown.reset();
          }
          if (!grown) break;
          const PreparedWindow* have = nullptr;
          for (const PreparedWindow& w : out.windows) {
            if (w.level == level && holds(w.bounds, span->bounds)) have = &w;
          }
          if (have != nullptr) {
            if (have->crossed) break;
            continue;
          }
          if (static_cast<int>(out.windows.size()) >= refine_.max_prepared) {
            out.message = "max_prepared (" + std::to_string(refine_.max_prepared) + ") window models prepared; " +
                          "other tight spots are refined when a query needs them";
            return finish();
          }
          PreparedWindow w;
          w.bounds = grown->bounds;
          w.level = level;
          w.built = build_window(grown->bounds, level, w.build_ms);
          if (!w.built) break;
          w.cache = std::make_shared<const ModelCache>(w.built->model, w.built->frame);
          const Pose a = samples[grown->in].pose, b = samples[grown->ex].pose;
          const PlanResult across = plan_mvn(*w.cache, a, b, prepared_options_);
          w.crossed = across.solved();
          if (w.crossed) {
            add_link(out, out.windows.size(), a, b, across);
            // The other way: from the exit turned round to the entry turned round.
            const Pose ra{b.x, b.y, wrap_angle(b.theta + std::numbers::pi)}, rb{a.x, a.y, wrap_angle(a.theta + std::numbers::pi)};
            if (base_free(ra) && base_free(rb)) {
              const PlanResult back = plan_mvn(*w.cache, ra, rb, prepared_options_);
              if (back.solved()) add_link(out, out.windows.size(), ra, rb, back);
            }
          }
          out.windows.push_back(std::move(w));
          if (out.windows.back().crossed) break;
        }
      }
    }
    return finish();
  }

 private:
  const geometry::Map& map_;
  const geometry::Robot& robot_;
  const cspace::ModelOptions& base_options_;
  const ModelCache& cache_;
  const MvnOptions& options_;
  MvnOptions window_options_;
  MvnOptions prepared_options_;
  static constexpr std::size_t kPreparedExpansions = 10'000;
  /// A path through prepared crossings is taken when at most this times the guide path's length.
  static constexpr double kLinkedLength = 1.05;
  /// Guide paths planned at most by the preparation (between the nearest pairs of components).
  static constexpr std::size_t kPreparedGuides = 48;
  const RefineOptions& refine_;
  const CacheData& data_;
  const cspace::GridFrame& frame_;
  const PreparedRefinement* prepared_ = nullptr;
  double reach_m_ = 0;
  double shrink_m_ = 0;  ///< what the guide footprint was shrunk by, metres
  double ms_per_voxel_ = 0;  ///< the slowest model build so far, per voxel (predicts the next)
  bool no_time_for_window_ = false;

  void learn_build_rate(double ms, int side, int sectors) {
    const double voxels = static_cast<double>(side) * side * sectors;
    if (voxels > 0) ms_per_voxel_ = std::max(ms_per_voxel_, ms / voxels);
  }
};

}  // namespace

RefinedPlan plan_refined(const geometry::Map& map, const geometry::Robot& robot, const cspace::BuiltModel& base,
                         const cspace::ModelOptions& base_options, const ModelCache& base_cache, const Pose& start,
                         const Pose& goal, const MvnOptions& options, const RefineOptions& refine,
                         const PreparedRefinement* prepared) {
  Refiner refiner(map, robot, base, base_options, base_cache, options, refine, prepared);
  return refiner.run(start, goal);
}

PreparedRefinement prepare_refinement(const geometry::Map& map, const geometry::Robot& robot,
                                      const cspace::BuiltModel& base, const cspace::ModelOptions& base_options,
                                      const ModelCache& base_cache, const MvnOptions& options,
                                      const RefineOptions& refine) {
  Refiner refiner(map, robot, base, base_options, base_cache, options, refine);
  return refiner.prepare();
}

}  // namespace mvnplan::planners
