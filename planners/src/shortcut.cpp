// Optional post-processing: shortcutting on the exact model check (planners.hpp).
#include <cmath>
#include <vector>

#include "mvnplan/planners/planners.hpp"

namespace mvnplan::planners {

std::vector<Pose> shortcut_path(const cspace::Model& model, const cspace::GridFrame& frame,
                                const std::vector<Pose>& poses, const ShortcutOptions& options) {
  if (poses.size() < 3 || !check_path_on_model(model, frame, poses, options.check)) return poses;
  const size_t n = poses.size();
  const size_t span = options.max_span == 0 ? n : options.max_span;
  std::vector<Pose> out{poses.front()};
  std::vector<Pose> seg;
  size_t i = 0;
  while (i + 1 < n) {
    bool replaced = false;
    for (size_t j = std::min(n - 1, i + span); j >= i + 2; --j) {
      const Pose& a = poses[i];
      const Pose& b = poses[j];
      seg.assign({a});
      const double d = std::hypot(b.x - a.x, b.y - a.y);
      if (d > options.check.same_position) {
        const double phi = std::atan2(b.y - a.y, b.x - a.x);
        if (phi != a.theta) seg.push_back({a.x, a.y, phi});
        seg.push_back({b.x, b.y, phi});
      }
      if (!(seg.back() == b)) seg.push_back(b);
      if (seg.size() - 1 < j - i && check_path_on_model(model, frame, seg, options.check)) {
        out.insert(out.end(), seg.begin() + 1, seg.end());
        i = j;
        replaced = true;
        break;
      }
    }
    if (!replaced) {
      out.push_back(poses[i + 1]);
      ++i;
    }
  }
  // Merge consecutive rotations at one point when the merged rotation passes.
  std::vector<Pose> merged{out.front()};
  for (size_t k = 1; k < out.size(); ++k) {
    const Pose& c = out[k];
    if (merged.size() >= 2) {
      const Pose a = merged[merged.size() - 2];
      const Pose& b = merged.back();
      const Pose pair[2] = {a, c};
      if (classify_motion(a, b, options.check) == MotionKind::Rotation &&
          classify_motion(b, c, options.check) == MotionKind::Rotation &&
          check_path_on_model(model, frame, pair, options.check)) {
        merged.back() = c;
        if (merged.back() == a) merged.pop_back();
        continue;
      }
    }
    merged.push_back(c);
  }
  if (!check_path_on_model(model, frame, merged, options.check)) return poses;
  return merged;
}

}  // namespace mvnplan::planners
