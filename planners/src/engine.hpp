// Internal: the search structure both planners share (docs/planners.md).
//
// A node is a CONFIG code A with a window E: a convex set of points of A's rectangle that the
// robot can stand on, having come from the start, with a heading it can turn (inside A's arc)
// to any heading of A. From (A, E) the robot reaches Reach(A, E) = (E + cone(arc A)) clipped to
// A's rectangle (straight drives; A's rectangle is convex and every voxel of A is free, so any
// such drive stays inside CONFIG). The children of (A, E):
// - across an x or y face of A, a face-adjacent code B (they share sectors): the window
//   Reach(A, E) on the shared face segment (the image window of 7.3 met with the output window);
// - across a theta face, a code B of adjacent sectors over the same cells: Reach(A, E) met with
//   the common rectangle, where the robot rotates from A's sectors into B's.
// The goal is met at (A, E) when A holds the goal configuration and Reach(A, E) holds its point.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "model_index.hpp"
#include "mvnplan/mvn/setops.hpp"
#include "mvnplan/planners/planners.hpp"
#include "region.hpp"

namespace mvnplan::planners::detail {

inline constexpr uint32_t kNoNode = 0xFFFFFFFFu;

struct CodeInfo {
  Rect rect;       ///< cell units
  int s_lo = 0;    ///< sector range [s_lo, s_hi]
  int s_hi = 0;
  int count = 1;   ///< sectors in the range
  Arc arc;         ///< the closed headings of those sectors
};

struct Adjacent {
  uint32_t code = 0;
  mvn::Face face = mvn::Face::West;  ///< face of the current code
};

/// How a window was entered.
enum class Entry : uint8_t { Start, West, East, South, North, Theta };

struct Node {
  uint32_t code = 0;
  uint32_t parent = kNoNode;
  Region window;
  V2 crossing;
  double g = 0, f = 0;
  double in_dir = std::numeric_limits<double>::quiet_NaN();  ///< heading of the crossing leg into it
  Entry entry = Entry::Start;
  bool closed = false;
};

struct Candidate {
  uint32_t code = 0;
  Region window;
  Entry entry = Entry::West;
};

/// The realisation policy of a node chain.
enum class Drawing {
  Waypoints,  ///< a stop at every window, aiming at its crossing point (7.1)
  Straight,   ///< one straight line through as many windows as one heading crosses (7.3)
};

class Engine {
 public:
  Engine(const ModelIndex& index, const Pose& start, const Pose& goal, const CheckOptions& check);

  [[nodiscard]] const ModelIndex& index() const { return idx_; }
  [[nodiscard]] V2 start_point() const { return ps_; }
  [[nodiscard]] V2 goal_point() const { return pg_; }
  const CodeInfo& info(uint32_t code);
  const std::vector<Adjacent>& adjacent(uint32_t code);

  /// Codes that hold the configuration (point in the closed rectangle, heading in the closed
  /// arc, within the check tolerances).
  [[nodiscard]] std::vector<uint32_t> codes_holding(const Pose& pose) const;
  /// The start nodes' windows are the start point, clamped into the code's rectangle.
  [[nodiscard]] Region start_window(uint32_t code);
  void set_goal_codes(const std::vector<uint32_t>& codes);
  [[nodiscard]] bool is_goal_code(uint32_t code) const;

  [[nodiscard]] Region reach_of(uint32_t code, const Region& window);
  /// The children of (code, window) (duplicates and dominance are the caller's business).
  void children(uint32_t code, const Region& window, std::vector<Candidate>& out);
  /// True when the goal is met at (code, window).
  [[nodiscard]] bool meets_goal(uint32_t code, const Region& window);

  /// The CONTRACT poses of a node chain (root first). nullopt (with `why`) when drawing fails,
  /// which the windows' construction rules out up to rounding.
  [[nodiscard]] std::optional<std::vector<Pose>> draw(const std::vector<const Node*>& chain, Drawing drawing,
                                                      std::string& why);

 private:
  const ModelIndex& idx_;
  Pose start_, goal_;
  V2 ps_, pg_;
  CheckOptions check_;
  std::unordered_map<uint32_t, CodeInfo> info_;
  std::unordered_map<uint32_t, std::vector<Adjacent>> adjacent_;
  std::vector<uint32_t> goal_codes_;
};

}  // namespace mvnplan::planners::detail
