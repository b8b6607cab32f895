// Local refinement near tight spots: planners/refine.hpp, docs/narrow_passages.md.
#include "mvnplan/planners/refine.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <optional>
#include <utility>

#include "cache_data.hpp"

namespace mvnplan::planners {
namespace {

using detail::CacheData;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// The footprint moved inward by `delta` along every edge (a convex polygon's inward offset),
/// or nullopt when it would collapse. Used only for the guide model, which is optimistic.
std::optional<std::vector<geometry::Vec2>> shrunk(const std::vector<geometry::Vec2>& poly, double delta) {
  const size_t n = poly.size();
  double area2 = 0;
  for (size_t k = 0; k < n; ++k) {
    const auto& a = poly[k];
    const auto& b = poly[(k + 1) % n];
    area2 += a.x * b.y - b.x * a.y;
  }
  const double side = area2 > 0 ? 1.0 : -1.0;  // the interior is on the left of counter-clockwise edges
  struct Line {
    double nx, ny, c;  // n . p = c, n the unit inward normal
  };
  std::vector<Line> lines;
  for (size_t k = 0; k < n; ++k) {
    const auto& a = poly[k];
    const auto& b = poly[(k + 1) % n];
    const double dx = b.x - a.x, dy = b.y - a.y, len = std::hypot(dx, dy);
    if (len <= 0) return std::nullopt;
    const double nx = -side * dy / len, ny = side * dx / len;
    lines.push_back({nx, ny, nx * a.x + ny * a.y + delta});
  }
  std::vector<geometry::Vec2> out;
  for (size_t k = 0; k < n; ++k) {
    const Line& l1 = lines[(k + n - 1) % n];
    const Line& l2 = lines[k];
    const double det = l1.nx * l2.ny - l1.ny * l2.nx;
    if (std::abs(det) < 1e-12) return std::nullopt;
    out.push_back({(l1.c * l2.ny - l1.ny * l2.c) / det, (l1.nx * l2.c - l1.c * l2.nx) / det});
  }
  // The offset keeps every edge's direction unless the polygon collapsed.
  for (size_t k = 0; k < n; ++k) {
    const auto& a0 = poly[k];
    const auto& b0 = poly[(k + 1) % n];
    const auto& a1 = out[k];
    const auto& b1 = out[(k + 1) % n];
    if ((b0.x - a0.x) * (b1.x - a1.x) + (b0.y - a0.y) * (b1.y - a1.y) <= 0) return std::nullopt;
  }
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
  into.smoothed += from.smoothed;
}

class Refiner {
 public:
  Refiner(const geometry::Map& map, const geometry::Robot& robot, const cspace::BuiltModel& base,
          const cspace::ModelOptions& base_options, const ModelCache& base_cache, const MvnOptions& options,
          const RefineOptions& refine)
      : map_(map), robot_(robot), base_options_(base_options), cache_(base_cache), options_(options),
        refine_(refine), data_(base_cache.data()), frame_(base.frame) {
    for (const auto& v : robot.footprint()) reach_m_ = std::max(reach_m_, std::hypot(v.x, v.y));
    window_options_ = options;
    window_options_.limits.max_expansions = std::min<std::size_t>(options.limits.max_expansions, 200'000);
  }

  RefinedPlan run(const Pose& start, const Pose& goal) {
    const auto t0 = Clock::now();
    RefinedPlan out;
    out.result = plan_mvn(cache_, start, goal, options_);
    if (out.result.status != PlanStatus::NoPath || refine_.levels <= 0) return out;
    const PlanResult base_answer = out.result;
    auto give_up = [&](std::string why) {
      out.result = base_answer;
      out.message = std::move(why);
      out.result.stats.time_ms = ms_since(t0);
      return out;
    };

    // Step 1: a guide path in an optimistic model (the footprint shrunk by what the base
    // model's cells and sectors can cost: two cells, and a sector's sweep at the robot's reach).
    const double shrink = 2 * frame_.resolution + reach_m_ * std::sin(frame_.sector_width() / 2);
    std::optional<std::vector<geometry::Vec2>> small;
    for (double d = shrink; d > frame_.resolution / 4 && !small; d /= 2) small = shrunk(robot_.footprint(), d);
    if (!small) return give_up("refinement: the footprint is too small to shrink for a guide path");
    std::optional<cspace::BuiltModel> optimistic;
    try {
      optimistic.emplace(cspace::build_model(
          map_, geometry::Robot::from_footprint(robot_.name() + " (guide)", *small), base_options_));
    } catch (const std::exception& e) {
      return give_up(std::string("refinement: no guide model: ") + e.what());
    }
    const PlanResult guide = plan_mvn(optimistic->model, optimistic->frame, start, goal, window_options_);
    if (!guide.solved()) return give_up("refinement: the optimistic guide model has no path either");

    // Step 2: the stretches of the guide path the base model does not hold (the tight spots).
    const auto samples = sample(guide.poses);
    std::vector<std::pair<size_t, size_t>> stretches;  // [first, last] not free
    for (size_t k = 0; k < samples.size(); ++k) {
      if (samples[k].free) continue;
      size_t e = k;
      while (e + 1 < samples.size() && !samples[e + 1].free) ++e;
      // Tight spots closer than twice the robot's reach share one window.
      if (!stretches.empty() && samples[k].along - samples[stretches.back().second].along < 2 * reach_m_) {
        stretches.back().second = e;
      } else {
        stretches.emplace_back(k, e);
      }
      k = e;
    }
    out.links = stretches.size();
    if (stretches.empty()) return give_up("refinement: the base model holds the whole guide path, yet found no path");
    if (static_cast<int>(stretches.size()) > refine_.max_links) {
      return give_up("refinement: " + std::to_string(stretches.size()) + " tight spots, more than max_links");
    }

    // Steps 3 and 4: a window per tight spot; the base model between them.
    std::vector<Pose> path;
    PlanStats total;
    Pose at = start;
    for (const auto& [first, last] : stretches) {
      bool crossed = false;
      for (const double backoff : {2 * frame_.resolution, reach_m_}) {
        for (int level = 1; level <= refine_.levels && !crossed; ++level) {
          crossed = cross(samples, first, last, backoff, level, at, path, total, out);
        }
        if (crossed) break;
      }
      if (!crossed) {
        return give_up("refinement: no window model crosses the tight spot near (" +
                       std::to_string(samples[first].pose.x) + ", " + std::to_string(samples[first].pose.y) + ")");
      }
    }
    const PlanResult last = plan_mvn(cache_, at, goal, options_);
    if (!last.solved()) return give_up("refinement: the base model does not join the last window to the goal");
    append_piece(path, last.poses);
    add_counts(total, last.stats);

    out.result = PlanResult{};
    out.result.status = PlanStatus::Solved;
    out.result.poses = std::move(path);
    out.result.poses.front() = start;
    out.result.poses.back() = goal;
    out.result.stats = total;
    out.result.stats.planner = "mvn";
    out.result.stats.method = "refined";
    measure_path(out.result.poses, out.result.stats);
    out.result.stats.time_ms = ms_since(t0);
    return out;
  }

 private:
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
      const double turn = cspace::GridFrame::wrap(b.theta - a.theta);
      const int steps = std::max(1, static_cast<int>(std::ceil(std::max(dist / (frame_.resolution / 4),
                                                                         std::abs(turn) / (frame_.sector_width() / 4)))));
      for (int q = 1; q <= steps; ++q) {
        const double t = static_cast<double>(q) / steps;
        const Pose p{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), cspace::GridFrame::wrap(a.theta + t * turn)};
        out.push_back({p, along + t * dist, base_free(p)});
      }
      along += dist;
    }
    return out;
  }

  /// A window around samples[first..last], entered `backoff` metres of guide path before it
  /// and left as far after it, at `level`: on success appends the base piece from `at` to the
  /// entry and the fine piece across, and moves `at` to the exit.
  bool cross(const std::vector<Sample>& samples, size_t first, size_t last, double backoff, int level, Pose& at,
             std::vector<Pose>& path, PlanStats& total, RefinedPlan& out) {
    size_t in = first, ex = last;
    while (in > 0 && samples[in - 1].free && samples[first].along - samples[in - 1].along <= backoff) --in;
    while (ex + 1 < samples.size() && samples[ex + 1].free && samples[ex + 1].along - samples[last].along <= backoff) {
      ++ex;
    }
    if (in == first || ex == last) return false;  // the guide leaves the base model right at the start or goal
    const Pose entry = samples[in].pose;
    const Pose exit = samples[ex].pose;

    // The window: the samples from entry to exit and the robot's reach around them, in base cells.
    double xmin = entry.x, xmax = entry.x, ymin = entry.y, ymax = entry.y;
    for (size_t k = in; k <= ex; ++k) {
      xmin = std::min(xmin, samples[k].pose.x);
      xmax = std::max(xmax, samples[k].pose.x);
      ymin = std::min(ymin, samples[k].pose.y);
      ymax = std::max(ymax, samples[k].pose.y);
    }
    const double pad = reach_m_ + refine_.margin_m;
    const int64_t side = frame_.side();
    const int64_t ci0 = std::clamp<int64_t>(frame_.cell_x(xmin - pad), 0, side - 1);
    const int64_t cj0 = std::clamp<int64_t>(frame_.cell_y(ymin - pad), 0, side - 1);
    const int64_t ci1 = std::clamp<int64_t>(frame_.cell_x(xmax + pad) + 1, 1, side);
    const int64_t cj1 = std::clamp<int64_t>(frame_.cell_y(ymax + pad) + 1, 1, side);
    const geometry::Bounds& mb = map_.bounds();
    const geometry::Bounds window{frame_.x_of(static_cast<double>(ci0)), frame_.y_of(static_cast<double>(cj0)),
                                  std::min(mb.xmax, frame_.x_of(static_cast<double>(ci1))),
                                  std::min(mb.ymax, frame_.y_of(static_cast<double>(cj1)))};
    if (!(window.xmax > window.xmin && window.ymax > window.ymin)) return false;

    // Cells 2^-level as wide and 2^level times the sectors, in the window only.
    cspace::ModelOptions fine_options = base_options_;
    fine_options.resolution = frame_.resolution / static_cast<double>(1 << level);
    fine_options.sectors = std::min(geometry::kMaxSectors, frame_.sectors << level);
    fine_options.window = window;
    const auto t0 = Clock::now();
    std::optional<cspace::BuiltModel> fine;
    try {
      fine.emplace(cspace::build_model(map_, robot_, fine_options));
    } catch (const std::exception&) {
      return false;  // e.g. the window's grid would exceed the side limit
    }
    const ModelCache fine_cache(fine->model, fine->frame);
    ++out.windows_tried;
    const double build_ms = ms_since(t0);

    const PlanResult across = plan_mvn(fine_cache, entry, exit, window_options_);
    if (!across.solved()) return false;
    const PlanResult before = plan_mvn(cache_, at, entry, options_);
    if (!before.solved()) return false;
    append_piece(path, before.poses);
    add_counts(total, before.stats);
    append_piece(path, across.poses);
    add_counts(total, across.stats);
    at = exit;
    out.windows.push_back({window, fine->frame.resolution, fine->frame.sectors, level, fine->model.codes.size(),
                           build_ms, entry, exit});
    return true;
  }

  const geometry::Map& map_;
  const geometry::Robot& robot_;
  const cspace::ModelOptions& base_options_;
  const ModelCache& cache_;
  const MvnOptions& options_;
  MvnOptions window_options_;
  const RefineOptions& refine_;
  const CacheData& data_;
  const cspace::GridFrame& frame_;
  double reach_m_ = 0;
};

}  // namespace

RefinedPlan plan_refined(const geometry::Map& map, const geometry::Robot& robot, const cspace::BuiltModel& base,
                         const cspace::ModelOptions& base_options, const ModelCache& base_cache, const Pose& start,
                         const Pose& goal, const MvnOptions& options, const RefineOptions& refine) {
  Refiner refiner(map, robot, base, base_options, base_cache, options, refine);
  return refiner.run(start, goal);
}

}  // namespace mvnplan::planners
