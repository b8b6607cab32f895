// check_path_on_model against references on random models: an exact reference written
// differently (every cell of the bounding box clipped on its own; rotations split at sector
// boundaries) and dense sampling (a reference for soundness only).
#include <gtest/gtest.h>

#include <random>

#include "helpers.hpp"
#include "mvnplan/planners/check.hpp"

namespace mvnplan::planners {
namespace {

using namespace testing;

struct World {
  cspace::BlockedGrid grid;
  std::vector<cspace::SectorMask> masks;
  cspace::Model model;
  cspace::GridFrame frame;
  Voxels vox;
};

World make_world(std::mt19937& rng, int log2_side, int sectors, double x0, double y0, double r) {
  World w;
  w.grid = random_grid(rng, log2_side, 3, 1 << log2_side);
  w.masks = random_masks(rng, sectors, 1.5);
  w.model = cspace::build(w.grid, w.masks);
  w.frame = frame_for(log2_side, sectors, x0, y0, r);
  w.vox = brute_voxels(w.grid, w.masks);
  return w;
}

std::vector<int> sectors_of(const World& w, double theta, double e) {
  const double sg = cspace::GridFrame::wrap(theta) / w.frame.sector_width() + 0.5;
  std::vector<int> out;
  for (int k = static_cast<int>(std::floor(sg)) - 1; k <= static_cast<int>(std::floor(sg)) + 1; ++k) {
    if (k - e <= sg && sg <= k + 1 + e) out.push_back(((k % w.vox.sectors) + w.vox.sectors) % w.vox.sectors);
  }
  return out;
}

bool point_free(const World& w, double u, double v, const std::vector<int>& sectors, double e) {
  for (int i = static_cast<int>(std::floor(u)) - 1; i <= static_cast<int>(std::floor(u)) + 1; ++i) {
    for (int j = static_cast<int>(std::floor(v)) - 1; j <= static_cast<int>(std::floor(v)) + 1; ++j) {
      if (u < i - e || u > i + 1 + e || v < j - e || v > j + 1 + e) continue;
      for (int s : sectors) {
        if (w.vox.at(i, j, s)) return true;
      }
    }
  }
  return false;
}

// Exact reference for a drive: each cell of the bounding box clipped separately.
bool reference_drive(const World& w, double u0, double v0, double u1, double v1, double theta, double e) {
  const auto sectors = sectors_of(w, theta, e);
  std::vector<std::pair<double, double>> iv;
  for (int i = static_cast<int>(std::floor(std::min(u0, u1))) - 1; i <= static_cast<int>(std::floor(std::max(u0, u1))) + 1; ++i) {
    for (int j = static_cast<int>(std::floor(std::min(v0, v1))) - 1; j <= static_cast<int>(std::floor(std::max(v0, v1))) + 1; ++j) {
      bool any = false;
      for (int s : sectors) any = any || w.vox.at(i, j, s);
      if (!any) continue;
      double lo = 0, hi = 1;
      const double p[2] = {u0, v0}, d[2] = {u1 - u0, v1 - v0}, a[2] = {i - e, j - e}, b[2] = {i + 1 + e, j + 1 + e};
      bool ok = true;
      for (int k = 0; k < 2 && ok; ++k) {
        if (d[k] == 0) {
          ok = a[k] <= p[k] && p[k] <= b[k];
        } else {
          const double ta = (a[k] - p[k]) / d[k], tb = (b[k] - p[k]) / d[k];
          lo = std::max(lo, std::min(ta, tb));
          hi = std::min(hi, std::max(ta, tb));
          ok = lo <= hi;
        }
      }
      if (ok) iv.emplace_back(lo, hi);
    }
  }
  std::sort(iv.begin(), iv.end());
  double reach = 0;
  bool any = false;
  for (auto [a, b] : iv) {
    if (a > reach) return false;
    any = true;
    reach = std::max(reach, b);
  }
  return any && reach >= 1;
}

// Exact reference for a rotation: the sweep split at sector boundaries; the open pieces need
// their sector, the end points one of theirs, free in some cell holding the point.
bool reference_rotation(const World& w, double u, double v, double from, double delta, double e) {
  const double ws = w.frame.sector_width();
  const double a = cspace::GridFrame::wrap(from) / ws + 0.5, b = a + delta / ws;
  const double lo = std::min(a, b), hi = std::max(a, b);
  std::vector<double> cuts{lo};
  for (double k = std::ceil(lo); k < hi; k += 1) cuts.push_back(k);
  cuts.push_back(hi);
  auto covered_sigma = [&](double sg, bool exact) {
    std::vector<int> ks;
    for (int k = static_cast<int>(std::floor(sg)) - 1; k <= static_cast<int>(std::floor(sg)) + 1; ++k) {
      const bool in = exact ? (k - e <= sg && sg <= k + 1 + e) : (k < sg && sg < k + 1);
      if (in) ks.push_back(((k % w.vox.sectors) + w.vox.sectors) % w.vox.sectors);
    }
    return point_free(w, u, v, ks, 1e-9 * 0 + (e > 0 ? 1e-9 : 0));
  };
  if (!covered_sigma(lo, true) || !covered_sigma(hi, true)) return false;
  for (size_t k = 0; k + 1 < cuts.size(); ++k) {
    if (cuts[k + 1] - cuts[k] <= 2 * e) continue;
    if (!covered_sigma(0.5 * (cuts[k] + cuts[k + 1]), false)) return false;
  }
  return true;
}

TEST(planners_check, DrivesAgreeWithTheCellByCellReference) {
  std::mt19937 rng(101);
  int accepted = 0, total = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const World w = make_world(rng, 3 + trial % 3, 1 << (trial % 5), -1.25 + trial * 0.1, 0.75, 0.05 + 0.01 * (trial % 4));
    const double side = w.frame.side();
    std::uniform_real_distribution<double> pos(-0.5, side + 0.5);
    for (int q = 0; q < 150; ++q) {
      const double u0 = pos(rng), v0 = pos(rng);
      double u1 = pos(rng), v1 = pos(rng);
      if (q % 3 == 0) {  // short drives, mostly inside free space
        u1 = u0 + (pos(rng) - side / 2) / 8;
        v1 = v0 + (pos(rng) - side / 2) / 8;
      }
      const double theta = std::atan2(v1 - v0, u1 - u0);
      const Pose a{w.frame.x_of(u0), w.frame.y_of(v0), theta};
      const Pose b{w.frame.x_of(u1), w.frame.y_of(v1), theta};
      for (double e : {0.0, 1e-9}) {
        const CheckOptions opt{.cell_tolerance = e, .sector_tolerance = e};
        const bool got = drive_in_model(w.model, w.frame, a.x, a.y, b.x, b.y, theta, theta, opt);
        const CellPose ca = cell_pose(w.frame, a), cb = cell_pose(w.frame, b);
        const bool want = reference_drive(w, ca.u, ca.v, cb.u, cb.v, theta, e);
        ASSERT_EQ(got, want) << "trial " << trial << " query " << q << " e " << e;
        accepted += got ? 1 : 0;
        ++total;
      }
    }
  }
  EXPECT_GT(accepted, total / 20);  // both outcomes exercised
  EXPECT_LT(accepted, total);
}

TEST(planners_check, AcceptedDrivesPassDenseSamplingAndSampledFailuresAreRejected) {
  std::mt19937 rng(202);
  for (int trial = 0; trial < 30; ++trial) {
    const World w = make_world(rng, 3 + trial % 3, 1 << (trial % 5), 0.3, -2.0, 0.1);
    const double side = w.frame.side();
    std::uniform_real_distribution<double> pos(0.0, side);
    for (int q = 0; q < 60; ++q) {
      const double u0 = pos(rng), v0 = pos(rng);
      const double u1 = u0 + (pos(rng) - side / 2) / 4, v1 = v0 + (pos(rng) - side / 2) / 4;
      const double theta = std::atan2(v1 - v0, u1 - u0);
      const bool got = drive_in_model(w.model, w.frame, w.frame.x_of(u0), w.frame.y_of(v0), w.frame.x_of(u1),
                                      w.frame.y_of(v1), theta, theta);
      const auto sectors = sectors_of(w, theta, 1e-9);
      bool sampled = true;
      for (int k = 0; k <= 4000 && sampled; ++k) {
        const double t = k / 4000.0;
        sampled = point_free(w, u0 + t * (u1 - u0), v0 + t * (v1 - v0), sectors, 1e-9);
      }
      if (got) {
        EXPECT_TRUE(sampled) << "trial " << trial << " query " << q;
      }
      if (!sampled) {
        EXPECT_FALSE(got) << "trial " << trial << " query " << q;
      }
    }
  }
}

TEST(planners_check, RotationsAgreeWithTheSectorByAngleReference) {
  std::mt19937 rng(303);
  for (int trial = 0; trial < 40; ++trial) {
    const World w = make_world(rng, 3 + trial % 2, 1 << (trial % 6), 2.0, 1.0, 0.05);
    std::uniform_real_distribution<double> pos(0.0, w.frame.side());
    std::uniform_real_distribution<double> ang(-kPi, kPi);
    for (int q = 0; q < 120; ++q) {
      double u = pos(rng), v = pos(rng);
      if (q % 4 == 0) u = std::floor(u);              // on a vertical cell boundary
      if (q % 8 == 0) v = std::floor(v);              // ... and on a corner
      const double from = ang(rng);
      double delta = ang(rng);
      if (q % 5 == 0) delta = 2 * kPi * (pos(rng) / w.frame.side()) - kPi;  // any length
      for (double e : {0.0, 1e-9}) {
        const CheckOptions opt{.cell_tolerance = e, .sector_tolerance = e};
        const double x = w.frame.x_of(u), y = w.frame.y_of(v);
        const bool got = rotation_in_model(w.model, w.frame, x, y, from, delta, opt);
        const CellPose c = cell_pose(w.frame, {x, y, from});
        const bool want = reference_rotation(w, c.u, c.v, from, delta, e);
        ASSERT_EQ(got, want) << "trial " << trial << " query " << q << " e " << e << " u " << c.u << " v " << c.v
                             << " from " << from << " delta " << delta;
      }
    }
  }
}

// A 4 x 4 grid with one sector and a point robot: only the cells listed are free.
World diagonal_world() {
  World w;
  w.grid.spec.log2_side = 2;
  w.grid.cells.assign(16, 1);
  for (int c : {0, 1, 5, 10, 11, 15}) w.grid.cells[static_cast<size_t>(c)] = 0;  // (0,0) (1,0) (1,1) (2,2) (3,2) (3,3)
  cspace::SectorMask point;
  point.b_min = 0;
  point.rows = {{0, 0}};
  w.masks = {point, point, point, point};
  w.model = cspace::build(w.grid, w.masks);
  w.frame = frame_for(2, 4, -0.35, 0.2, 0.05);
  w.vox = brute_voxels(w.grid, w.masks);
  return w;
}

TEST(planners_check, BoundariesAndCornersBelongToEveryCellHoldingThem) {
  const World w = diagonal_world();
  const auto& f = w.frame;
  // Along the line y = 1 between free (0,0), (1,0) and blocked (0,1), free (1,1): valid.
  EXPECT_TRUE(drive_in_model(w.model, f, f.x_of(0.2), f.y_of(1.0), f.x_of(1.8), f.y_of(1.0), 0.0, 0.0));
  // Through the corner (2, 2) from (1,1) into (2,2): the diagonal cells are blocked, the corner is not.
  EXPECT_TRUE(drive_in_model(w.model, f, f.x_of(1.5), f.y_of(1.5), f.x_of(2.5), f.y_of(2.5), kPi / 4, kPi / 4));
  // A little off the corner crosses a blocked cell.
  EXPECT_FALSE(drive_in_model(w.model, f, f.x_of(1.5), f.y_of(1.5), f.x_of(2.5), f.y_of(2.51), kPi / 4, kPi / 4));
  // Strict (no tolerance) on exact binary fractions: same answers.
  const cspace::GridFrame exact = frame_for(2, 4, 0.0, 0.0, 0.5);
  const CheckOptions strict{.cell_tolerance = 0, .sector_tolerance = 0};
  EXPECT_TRUE(drive_in_model(w.model, exact, 0.75, 0.75, 1.25, 1.25, kPi / 4, kPi / 4, strict));
  EXPECT_FALSE(drive_in_model(w.model, exact, 0.75, 0.75, 1.25, 1.26, kPi / 4, kPi / 4, strict));
  // Rotating on the corner (2, 2): all sectors free in (1,1) or (2,2).
  EXPECT_TRUE(rotation_in_model(w.model, f, f.x_of(2.0), f.y_of(2.0), 0.0, 2 * kPi));
}

TEST(planners_check, PathsMustFollowTheContractMotions) {
  const World w = diagonal_world();
  const auto& f = w.frame;
  const Pose a{f.x_of(0.5), f.y_of(0.5), 0.0};
  const Pose b{f.x_of(1.5), f.y_of(0.5), 0.0};
  EXPECT_TRUE(check_path_on_model(w.model, f, std::vector<Pose>{a}));
  EXPECT_TRUE(check_path_on_model(w.model, f, std::vector<Pose>{a, b}));
  EXPECT_FALSE(check_path_on_model(w.model, f, std::vector<Pose>{b, {b.x - 0.05, b.y, 0.0}}));  // backward
  EXPECT_FALSE(check_path_on_model(w.model, f, std::vector<Pose>{a, {b.x, b.y, 0.1}}));  // turning while driving
  EXPECT_FALSE(check_path_on_model(w.model, f, std::vector<Pose>{a, {a.x, a.y + 0.01, kPi / 2}}));  // not along 0
  const Pose up{a.x, a.y, kPi / 2};
  EXPECT_TRUE(check_path_on_model(w.model, f, std::vector<Pose>{a, up}));
  EXPECT_FALSE(check_path_on_model(w.model, f, std::vector<Pose>{a, up, {a.x, a.y + 0.05, kPi / 2}}));  // into (0,1)
  const auto verdict = check_path_on_model(w.model, f, std::vector<Pose>{a, up, {a.x, a.y + 0.05, kPi / 2}});
  EXPECT_EQ(verdict.motion, 2U);  // the end pose is checked first
  EXPECT_NE(verdict.reason.find("pose 2"), std::string::npos) << verdict.reason;
  EXPECT_FALSE(check_path_on_model(w.model, f, std::vector<Pose>{}));
  EXPECT_FALSE(check_path_on_model(w.model, f, std::vector<Pose>{{f.x_of(-0.5), a.y, 0.0}}));  // outside the grid
  EXPECT_THROW((void)check_path_on_model(w.model, frame_for(3, 4, 0, 0, 1), std::vector<Pose>{a}),
               std::invalid_argument);
  EXPECT_THROW((void)check_path_on_model(w.model, frame_for(2, 8, 0, 0, 1), std::vector<Pose>{a}),
               std::invalid_argument);
}

}  // namespace
}  // namespace mvnplan::planners
