// The exact model check (check.hpp; docs/planners.md "The check rule").
#include "mvnplan/planners/check.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

#include "model_index.hpp"

#include "mvnplan/core/angle.hpp"

namespace mvnplan::planners {
namespace {

using detail::ModelIndex;
constexpr double kPi = std::numbers::pi;


// Cells (i range x j range) whose tolerance-grown closed square contains (u, v).
struct CellSpan {
  int64_t i0, i1, j0, j1;
};
CellSpan cells_containing(double u, double v, double eps) {
  // cell i holds u iff i - eps <= u <= i + 1 + eps
  return {static_cast<int64_t>(std::ceil(u - 1 - eps)), static_cast<int64_t>(std::floor(u + eps)),
          static_cast<int64_t>(std::ceil(v - 1 - eps)), static_cast<int64_t>(std::floor(v + eps))};
}

// Sectors k (not wrapped) whose tolerance-grown closed interval [k - e, k + 1 + e] holds all of
// [lo, hi] (sector units).
std::vector<int64_t> sectors_holding(double lo, double hi, double e) {
  std::vector<int64_t> out;
  const auto base = static_cast<int64_t>(std::floor(lo));
  for (int64_t k = base - 1; k <= base + 1; ++k) {
    const auto kd = static_cast<double>(k);
    if (kd - e <= lo && hi <= kd + 1 + e) out.push_back(k);
  }
  return out;
}

bool in_ranges(const std::vector<std::pair<int, int>>& ranges, int s) {
  for (const auto& [lo, hi] : ranges) {
    if (lo <= s && s <= hi) return true;
  }
  return false;
}

bool point_in_model(const ModelIndex& idx, double u, double v, double theta, const CheckOptions& o) {
  const double sg = idx.sigma(wrap_angle(theta));
  const auto ks = sectors_holding(sg, sg, o.sector_tolerance);
  const CellSpan c = cells_containing(u, v, o.cell_tolerance);
  for (int64_t i = c.i0; i <= c.i1; ++i) {
    for (int64_t j = c.j0; j <= c.j1; ++j) {
      for (int64_t k : ks) {
        if (idx.free(i, j, idx.wrap_sector(k))) return true;
      }
    }
  }
  return false;
}

bool rotation_ok(const ModelIndex& idx, double u, double v, double from, double delta, const CheckOptions& o) {
  const double a = idx.sigma(wrap_angle(from));
  const double b = a + delta / idx.sector_width();
  const double lo = std::min(a, b), hi = std::max(a, b);
  const double e = o.sector_tolerance;
  // Sectors whose interior meets (lo, hi) shrunk by the tolerance; each must be free in some
  // cell containing the point. Headings on a sector boundary between two required sectors are
  // covered by closedness. A sweep inside one (grown) sector needs that sector only.
  std::vector<int64_t> required;
  const auto k0 = static_cast<int64_t>(std::floor(lo + e));
  const auto k1 = static_cast<int64_t>(std::ceil(hi - e)) - 1;
  if (k1 >= k0) {
    if (k1 - k0 + 1 > 2 * static_cast<int64_t>(idx.sectors()) + 2) return false;  // |delta| > 2 pi
    for (int64_t k = k0; k <= k1; ++k) required.push_back(k);
  }
  const CellSpan c = cells_containing(u, v, o.cell_tolerance);
  std::vector<std::pair<int, int>> ranges;
  std::vector<std::vector<std::pair<int, int>>> per_cell;
  for (int64_t i = c.i0; i <= c.i1; ++i) {
    for (int64_t j = c.j0; j <= c.j1; ++j) {
      idx.free_sectors(i, j, ranges);
      per_cell.push_back(ranges);
    }
  }
  auto free_somewhere = [&](int64_t k) {
    const int s = idx.wrap_sector(k);
    return std::any_of(per_cell.begin(), per_cell.end(), [&](const auto& r) { return in_ranges(r, s); });
  };
  if (required.empty()) {
    const auto ks = sectors_holding(lo, hi, e);
    return std::any_of(ks.begin(), ks.end(), free_somewhere);
  }
  return std::all_of(required.begin(), required.end(), free_somewhere);
}

// t-interval of the segment p + t (q - p), t in [0, 1], inside [lo, hi] along one axis.
bool clip_axis(double p, double d, double lo, double hi, double& t0, double& t1) {
  if (d == 0.0) return lo <= p && p <= hi;
  double a = (lo - p) / d, b = (hi - p) / d;
  if (a > b) std::swap(a, b);
  t0 = std::max(t0, a);
  t1 = std::min(t1, b);
  return t0 <= t1;
}

bool drive_ok(const ModelIndex& idx, double u0, double v0, double u1, double v1, double th0, double th1,
              const CheckOptions& o) {
  // The sectors that hold the whole heading interval (the short way from th0 to th1).
  const double s0 = idx.sigma(wrap_angle(th0));
  const double s1 = s0 + wrap_angle(th1 - th0) / idx.sector_width();
  std::vector<int> sectors;
  for (int64_t k : sectors_holding(std::min(s0, s1), std::max(s0, s1), o.sector_tolerance)) {
    sectors.push_back(idx.wrap_sector(k));
  }
  if (sectors.empty()) return false;
  const double eps = o.cell_tolerance;
  const double du = u1 - u0, dv = v1 - v0;
  auto cell_free = [&](int64_t i, int64_t j) {
    return std::any_of(sectors.begin(), sectors.end(), [&](int s) { return idx.free(i, j, s); });
  };
  if (du == 0.0 && dv == 0.0) {
    const CellSpan c = cells_containing(u0, v0, eps);
    for (int64_t i = c.i0; i <= c.i1; ++i) {
      for (int64_t j = c.j0; j <= c.j1; ++j) {
        if (cell_free(i, j)) return true;
      }
    }
    return false;
  }
  // Walk the columns the segment meets; in each, the rows its part in that column meets.
  std::vector<std::pair<double, double>> covered;
  const auto i_lo = static_cast<int64_t>(std::ceil(std::min(u0, u1) - 1 - eps));
  const auto i_hi = static_cast<int64_t>(std::floor(std::max(u0, u1) + eps));
  for (int64_t i = std::max<int64_t>(i_lo, 0); i <= std::min<int64_t>(i_hi, idx.side() - 1); ++i) {
    double t0 = 0.0, t1 = 1.0;
    if (!clip_axis(u0, du, static_cast<double>(i) - eps, static_cast<double>(i + 1) + eps, t0, t1)) continue;
    const double va = v0 + t0 * dv, vb = v0 + t1 * dv;
    const auto j_lo = static_cast<int64_t>(std::floor(std::min(va, vb) - eps)) - 1;
    const auto j_hi = static_cast<int64_t>(std::floor(std::max(va, vb) + eps)) + 1;
    for (int64_t j = std::max<int64_t>(j_lo, 0); j <= std::min<int64_t>(j_hi, idx.side() - 1); ++j) {
      double c0 = t0, c1 = t1;
      if (!clip_axis(v0, dv, static_cast<double>(j) - eps, static_cast<double>(j + 1) + eps, c0, c1)) continue;
      if (cell_free(i, j)) covered.emplace_back(c0, c1);
    }
  }
  std::sort(covered.begin(), covered.end());
  double reach = 0.0;
  bool started = false;
  for (const auto& [a, b] : covered) {
    if (a > reach) break;
    started = true;
    reach = std::max(reach, b);
    if (reach >= 1.0) return true;
  }
  return started && reach >= 1.0;
}

}  // namespace

void require_consistent(const cspace::Model& model, const cspace::GridFrame& frame) {
  if (model.space.dims() != 3) throw std::invalid_argument("planners: the model space is not 3-dimensional");
  if (frame.log2_side != model.space.width(0) || frame.log2_side != model.space.width(1)) {
    throw std::invalid_argument("planners: the frame's grid side 2^" + std::to_string(frame.log2_side) +
                                " does not match the model's 2^" + std::to_string(model.space.width(0)));
  }
  if (frame.sectors != static_cast<int>(model.space.size(2))) {
    throw std::invalid_argument("planners: the frame has " + std::to_string(frame.sectors) +
                                " sectors, the model " + std::to_string(model.space.size(2)));
  }
  if (!(frame.resolution > 0) || !std::isfinite(frame.resolution) || !std::isfinite(frame.x0) ||
      !std::isfinite(frame.y0)) {
    throw std::invalid_argument("planners: the frame's origin or resolution is not a finite positive number");
  }
}

MotionKind classify_motion(const Pose& from, const Pose& to, const CheckOptions& o) {
  const double dx = to.x - from.x, dy = to.y - from.y;
  if (std::hypot(dx, dy) <= o.same_position) return MotionKind::Rotation;
  if (std::abs(wrap_angle(to.theta - from.theta)) > o.same_heading) return MotionKind::Invalid;
  const double c = std::cos(from.theta), s = std::sin(from.theta);
  const double along = dx * c + dy * s, side = -dx * s + dy * c;
  if (along <= o.same_position || std::abs(side) > o.lateral) return MotionKind::Invalid;
  return MotionKind::Drive;
}

bool pose_in_model(const cspace::Model& model, const cspace::GridFrame& frame, const Pose& pose,
                   const CheckOptions& options) {
  const ModelIndex idx(model, frame);
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta)) return false;
  return point_in_model(idx, idx.u_of(pose.x), idx.v_of(pose.y), pose.theta, options);
}

bool rotation_in_model(const cspace::Model& model, const cspace::GridFrame& frame, double x, double y,
                       double from, double delta, const CheckOptions& options) {
  const ModelIndex idx(model, frame);
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(from) || !std::isfinite(delta)) return false;
  if (std::abs(delta) > 2 * kPi) return false;
  return rotation_ok(idx, idx.u_of(x), idx.v_of(y), from, delta, options);
}

bool drive_in_model(const cspace::Model& model, const cspace::GridFrame& frame, double x0, double y0,
                    double x1, double y1, double theta0, double theta1, const CheckOptions& options) {
  const ModelIndex idx(model, frame);
  for (double d : {x0, y0, x1, y1, theta0, theta1}) {
    if (!std::isfinite(d)) return false;
  }
  return drive_ok(idx, idx.u_of(x0), idx.v_of(y0), idx.u_of(x1), idx.v_of(y1), theta0, theta1, options);
}

PathCheck check_path_on_model(const cspace::Model& model, const cspace::GridFrame& frame,
                              std::span<const Pose> poses, const CheckOptions& o) {
  const ModelIndex idx(model, frame);
  PathCheck out;
  if (poses.empty()) {
    out.reason = "the path has no pose";
    return out;
  }
  for (size_t k = 0; k < poses.size(); ++k) {
    const Pose& p = poses[k];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta)) {
      out.motion = k;
      out.reason = "pose " + std::to_string(k) + " is not finite";
      return out;
    }
    if (!point_in_model(idx, idx.u_of(p.x), idx.v_of(p.y), p.theta, o)) {
      out.motion = k;
      out.reason = "pose " + std::to_string(k) + " is outside CONFIG";
      return out;
    }
  }
  for (size_t k = 0; k + 1 < poses.size(); ++k) {
    const Pose& a = poses[k];
    const Pose& b = poses[k + 1];
    out.motion = k;
    switch (classify_motion(a, b, o)) {
      case MotionKind::Invalid:
        out.reason = "motion " + std::to_string(k) + " is neither a rotation in place nor a forward drive";
        return out;
      case MotionKind::Rotation:
        if (!rotation_ok(idx, idx.u_of(a.x), idx.v_of(a.y), a.theta, wrap_angle(b.theta - a.theta), o)) {
          out.reason = "rotation " + std::to_string(k) + " leaves CONFIG";
          return out;
        }
        break;
      case MotionKind::Drive:
        if (!drive_ok(idx, idx.u_of(a.x), idx.v_of(a.y), idx.u_of(b.x), idx.v_of(b.y), a.theta, b.theta, o)) {
          out.reason = "drive " + std::to_string(k) + " leaves CONFIG";
          return out;
        }
        break;
    }
  }
  out.valid = true;
  out.motion = 0;
  return out;
}

}  // namespace mvnplan::planners
