#include "mvnplan/baselines/lower_bound.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include "mvnplan/planners/best_first.hpp"

namespace mvnplan::baselines {

using geometry::Vec2;

namespace {

constexpr double kSqrt2 = std::numbers::sqrt2;

struct Corner {
  int i = 0;
  int j = 0;
  double offset = 0;  // |point - corner| in metres
};

bool cell_free(const geometry::BlockedGrid& grid, int i, int j) {
  return i >= 0 && j >= 0 && i < grid.side() && j < grid.side() && !grid.blocked(i, j);
}

// The corner nearest to p among the corners of the free closed cells holding p.
bool attach(const geometry::BlockedGrid& grid, Vec2 p, Corner& out) {
  const auto& spec = grid.spec;
  const double r = spec.resolution;
  const double fx = (p.x - spec.x0) / r, fy = (p.y - spec.y0) / r;
  if (!std::isfinite(fx) || !std::isfinite(fy)) return false;
  const double tol = 1e-9;  // in cells: p on a cell edge belongs to both cells
  const int i0 = static_cast<int>(std::floor(fx)), j0 = static_cast<int>(std::floor(fy));
  bool found = false;
  for (int j = j0 - 1; j <= j0 + 1; ++j) {
    for (int i = i0 - 1; i <= i0 + 1; ++i) {
      if (fx < i - tol || fx > i + 1 + tol || fy < j - tol || fy > j + 1 + tol) continue;
      if (!cell_free(grid, i, j)) continue;
      for (int cj = j; cj <= j + 1; ++cj) {
        for (int ci = i; ci <= i + 1; ++ci) {
          const double d = std::hypot(p.x - (spec.x0 + ci * r), p.y - (spec.y0 + cj * r));
          if (!found || d < out.offset) out = {ci, cj, d};
          found = true;
        }
      }
    }
  }
  return found;
}

// Dijkstra with the octile heuristic (A*) on the corner lattice of the free cells: a corner
// joins its 8 neighbours through an edge of a free cell (axis) or across a free cell (diagonal);
// costs in cells (axis 1, diagonal sqrt 2).
class CornerSearch {
 public:
  using Item = std::pair<double, size_t>;  // (f = g + h, vertex)
  using Open = planners::search::BinaryHeap<Item>;
  using Search = planners::search::BestFirst<CornerSearch>;

  CornerSearch(const geometry::BlockedGrid& grid, const Corner& goal)
      : grid_(grid), n_(grid.side() + 1), goal_(goal), target_(index(goal.i, goal.j)) {}
  void seed(const Corner& start, Search& search) const {
    search.improve(index(start.i, start.j), 0.0);
    search.push({octile(goal_.i - start.i, goal_.j - start.j), index(start.i, start.j)});
  }
  [[nodiscard]] size_t target() const { return target_; }

  [[nodiscard]] static size_t id(const Item& item) { return item.second; }
  static planners::search::Visit visit(const Item&, Search&) { return planners::search::Visit::Accepted; }
  [[nodiscard]] bool is_goal(const Item& item) const { return item.second == target_; }
  void expand(const Item& item, Search& search) {
    const size_t v = item.second;
    const int i = static_cast<int>(v % static_cast<size_t>(n_)), j = static_cast<int>(v / static_cast<size_t>(n_));
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        if (di == 0 && dj == 0) continue;
        const int ni = i + di, nj = j + dj;
        if (ni < 0 || nj < 0 || ni >= n_ || nj >= n_ || !usable(i, j, di, dj)) continue;
        const size_t w = index(ni, nj);
        const double g = search.best_g(v) + ((di != 0 && dj != 0) ? kSqrt2 : 1.0);
        if (search.improve(w, g)) search.push({g + octile(goal_.i - ni, goal_.j - nj), w});
      }
    }
  }

 private:
  [[nodiscard]] size_t index(int i, int j) const {
    return static_cast<size_t>(j) * static_cast<size_t>(n_) + static_cast<size_t>(i);
  }
  [[nodiscard]] static double octile(int di, int dj) {
    const int a = std::abs(di), b = std::abs(dj);
    return std::max(a, b) + (kSqrt2 - 1) * std::min(a, b);
  }
  [[nodiscard]] bool usable(int i, int j, int di, int dj) const {
    if (di != 0 && dj != 0) return cell_free(grid_, i + std::min(di, 0), j + std::min(dj, 0));
    if (dj == 0) {
      const int ci = i + std::min(di, 0);
      return cell_free(grid_, ci, j) || cell_free(grid_, ci, j - 1);
    }
    const int cj = j + std::min(dj, 0);
    return cell_free(grid_, i, cj) || cell_free(grid_, i - 1, cj);
  }

  const geometry::BlockedGrid& grid_;
  int n_;
  Corner goal_;
  size_t target_;
};

}  // namespace

LowerBound grid_lower_bound_detail(const geometry::BlockedGrid& grid, Vec2 start, Vec2 goal) {
  LowerBound lb;
  lb.euclidean = std::hypot(goal.x - start.x, goal.y - start.y);
  lb.bound = std::numeric_limits<double>::infinity();
  Corner cs, cg;
  if (!attach(grid, start, cs) || !attach(grid, goal, cg)) return lb;

  CornerSearch corners(grid, cg);
  CornerSearch::Search search(corners, {});
  corners.seed(cs, search);
  search.run();
  lb.expanded = search.expanded();
  const double distance = search.best_g(corners.target());
  if (!std::isfinite(distance)) return lb;
  lb.reachable = true;
  lb.lattice_length = distance * grid.spec.resolution;
  // Rounded towards smaller values: a bound must not grow by rounding.
  const double from_lattice = lb.lattice_length / kOctileRatio * (1 - 1e-12) - cs.offset - cg.offset;
  lb.bound = std::max(lb.euclidean * (1 - 1e-15), from_lattice);
  return lb;
}

double grid_lower_bound(const geometry::BlockedGrid& grid, Vec2 start, Vec2 goal) {
  return grid_lower_bound_detail(grid, start, goal).bound;
}

double grid_lower_bound(const geometry::BlockedGrid& grid, const geometry::Pose& start,
                        const geometry::Pose& goal) {
  return grid_lower_bound(grid, Vec2{start.x, start.y}, Vec2{goal.x, goal.y});
}

double inscribed_radius_about_p(const geometry::Robot& robot) {
  const auto& fp = robot.footprint();  // convex, counter-clockwise
  double r = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < fp.size(); ++i) {
    const Vec2 a = fp[i], b = fp[(i + 1) % fp.size()];
    const double ex = b.x - a.x, ey = b.y - a.y;
    // Signed distance of the origin to the edge's line, positive on the inner (left) side.
    r = std::min(r, (ex * (0 - a.y) - ey * (0 - a.x)) / std::hypot(ex, ey));
  }
  return r;
}

bool lower_bound_applies(const geometry::Robot& robot, const geometry::GridSpec& spec) {
  return inscribed_radius_about_p(robot) >= spec.resolution * kSqrt2 * (1 + 1e-12);
}

}  // namespace mvnplan::baselines
