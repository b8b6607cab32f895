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
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "cache_data.hpp"
#include "model_index.hpp"
#include "mvnplan/mvn/setops.hpp"
#include "mvnplan/planners/planners.hpp"
#include "region.hpp"

namespace mvnplan::planners::detail {

inline constexpr uint32_t kNoNode = 0xFFFFFFFFu;

/// How a window was entered.
enum class Entry : uint8_t {
  Start, West, East, South, North, Theta,
  Jump,      ///< a straight drive from the centre of a full-rotation code to a turn point
  JumpGoal,  ///< the same into the goal point (then the last rotation, goal_turn)
};

/// A search node as the drawing reads it (Engine::draw): a window of a code, how it was entered
/// and, for a jump, the drive. Each search extends it with its own bookkeeping (mvn.cpp's
/// WindowNode, holonomic.cpp's CodeNode).
struct Node {
  uint32_t code = 0;
  uint32_t parent = kNoNode;
  Region window;
  V2 crossing;  ///< the window's middle (where cost and heuristic are evaluated)
  Entry entry = Entry::Start;
  int theta_returns = 0;  ///< returns (SearchLimits::max_theta_returns) in the run of THETA windows ending here
  // Jumps (mvn): the heading of the drive, the world point it ends at, the last rotation (JumpGoal).
  double jump_heading = 0.0;
  V2 world;
  double goal_turn = 0.0;
};

/// The theta_returns of a child of node `n` entering `code` with `entry`; `node(id)` gives the
/// nodes of the search (parents), kNoNode-terminated.
template <class Nodes>
int theta_returns(const Node& n, const Nodes& node, uint32_t code, Entry entry) {
  if (entry != Entry::Theta) return 0;
  const int before = n.entry == Entry::Theta ? n.theta_returns : 0;
  for (const Node* v = &n;;) {
    if (v->code == code) return before + 1;
    if (v->entry != Entry::Theta || v->parent == kNoNode) return before;
    const Node* p = node(v->parent);
    if (p == nullptr) return before;
    v = p;
  }
}

/// Nodes in chunks: references stay valid while it grows, and a push allocates once per chunk.
template <class T>
class NodeStore {
 public:
  [[nodiscard]] size_t size() const { return size_; }
  T& operator[](size_t k) { return chunks_[k >> kShift][k & kMask]; }
  const T& operator[](size_t k) const { return chunks_[k >> kShift][k & kMask]; }
  T& push_back(T&& n) {
    if ((size_ >> kShift) == chunks_.size()) chunks_.push_back(std::make_unique<T[]>(kChunk));
    T& slot = (*this)[size_];
    slot = std::move(n);
    ++size_;
    return slot;
  }
  T& emplace_back() { return push_back(T{}); }

 private:
  // 128 nodes a chunk (about 60 KiB): below malloc's mmap threshold, so a search reuses the
  // heap's pages instead of faulting in fresh ones.
  static constexpr size_t kShift = 7, kChunk = size_t{1} << kShift, kMask = kChunk - 1;
  std::vector<std::unique_ptr<T[]>> chunks_;
  size_t size_ = 0;
};

/// Regions in chunks (the images of the nodes): references stay valid while it grows.
class RegionStore {
 public:
  uint32_t push_back(Region r) {
    if ((size_ >> kShift) == chunks_.size()) chunks_.push_back(std::make_unique<Region[]>(kChunk));
    chunks_[size_ >> kShift][size_ & kMask] = std::move(r);
    return static_cast<uint32_t>(size_++);
  }
  /// The region k (an empty one for kNoNode).
  [[nodiscard]] const Region& get(uint32_t k) const {
    static const Region kEmpty;
    return k == 0xFFFFFFFFu ? kEmpty : chunks_[k >> kShift][k & kMask];
  }

 private:
  static constexpr size_t kShift = 8, kChunk = size_t{1} << kShift, kMask = kChunk - 1;
  std::vector<std::unique_ptr<Region[]>> chunks_;
  size_t size_ = 0;
};

/// Per code met by a search: the windows stored in it and the last one stored (the head of its
/// list through WindowNode::next_in_code). A small open-addressing table over the codes met (a few
/// hundred to thousands), instead of two arrays over every code of the model: a query then
/// writes a few pages of memory, not the arrays' hundreds of kilobytes.
class CodeSlots {
 public:
  struct Slot {
    uint32_t key = 0;  ///< code + 1; 0: empty
    uint32_t count = 0;
    uint32_t head = kNoNode;
  };
  CodeSlots() : slots_(kInitial) {}
  [[nodiscard]] uint32_t count(uint32_t code) const {
    const Slot* s = find(code);
    return s != nullptr ? s->count : 0;
  }
  [[nodiscard]] uint32_t head(uint32_t code) const {
    const Slot* s = find(code);
    return s != nullptr ? s->head : kNoNode;
  }
  /// The code's slot, added when missing (valid until the next call).
  Slot& at(uint32_t code) {
    if (2 * (used_ + 1) > slots_.size()) grow();
    Slot& s = probe(code);
    if (s.key == 0) {
      s.key = code + 1;
      ++used_;
    }
    return s;
  }

 private:
  static constexpr size_t kInitial = 1024;  // (a power of two)
  [[nodiscard]] static size_t hash(uint32_t code) {
    return static_cast<size_t>(code) * 0x9E3779B97F4A7C15ull >> 20;
  }
  [[nodiscard]] const Slot* find(uint32_t code) const {
    const size_t mask = slots_.size() - 1;
    for (size_t k = hash(code) & mask;; k = (k + 1) & mask) {
      if (slots_[k].key == code + 1) return &slots_[k];
      if (slots_[k].key == 0) return nullptr;
    }
  }
  Slot& probe(uint32_t code) {
    const size_t mask = slots_.size() - 1;
    for (size_t k = hash(code) & mask;; k = (k + 1) & mask) {
      if (slots_[k].key == code + 1 || slots_[k].key == 0) return slots_[k];
    }
  }
  void grow() {
    std::vector<Slot> old(2 * slots_.size());
    old.swap(slots_);
    for (const Slot& s : old) {
      if (s.key != 0) probe(s.key - 1) = s;
    }
  }
  std::vector<Slot> slots_;
  size_t used_ = 0;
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
  Engine(const CacheData& cache, const Pose& start, const Pose& goal, const CheckOptions& check);

  [[nodiscard]] const ModelIndex& index() const { return idx_; }
  [[nodiscard]] const CacheData& cache() const { return cache_; }
  [[nodiscard]] V2 start_point() const { return ps_; }
  [[nodiscard]] V2 goal_point() const { return pg_; }
  [[nodiscard]] const CodeInfo& info(uint32_t code) const { return cache_.info(code); }
  [[nodiscard]] const std::vector<Adjacent>& adjacent(uint32_t code) const { return cache_.adjacent(code); }

  /// Codes that hold the configuration (point in the closed rectangle, heading in the closed
  /// arc, within the check tolerances).
  [[nodiscard]] std::vector<uint32_t> codes_holding(const Pose& pose) const;
  /// Calls f(i, j, sector) for each voxel holding the pose (the tolerances of the check).
  template <class F>
  void for_each_voxel_holding(const Pose& pose, F&& f) const;
  /// The start nodes' windows are the start point, clamped into the code's rectangle.
  [[nodiscard]] Region start_window(uint32_t code) const;
  void set_goal_codes(const std::vector<uint32_t>& codes);
  [[nodiscard]] bool is_goal_code(uint32_t code) const;
  [[nodiscard]] const std::vector<uint32_t>& goal_codes() const { return goal_codes_; }

  /// The S components (CacheData::component) of the voxels holding a configuration (within
  /// the check tolerances), sorted.
  [[nodiscard]] std::vector<uint32_t> components_holding(const Pose& pose) const;

  [[nodiscard]] Region reach_of(uint32_t code, const Region& window) const;
  /// The children of (code, image), image = reach_of(code, window) (duplicates and dominance
  /// are the caller's business).
  void children(uint32_t code, const Region& image, std::vector<Candidate>& out) const;
  /// True when the goal is met at (code, image).
  [[nodiscard]] bool meets_goal(uint32_t code, const Region& image) const;

  /// The CONTRACT poses of a node chain (root first). nullopt (with `why`) when drawing fails,
  /// which the windows' construction rules out up to rounding.
  [[nodiscard]] std::optional<std::vector<Pose>> draw(const std::vector<const Node*>& chain, Drawing drawing,
                                                      std::string& why) const;
  [[nodiscard]] const Pose& start() const { return start_; }
  [[nodiscard]] const Pose& goal() const { return goal_; }

 private:
  /// One window chain without jumps, from a pose in its first window to a pose in the image
  /// of its last node.
  [[nodiscard]] std::optional<std::vector<Pose>> draw_segment(const std::vector<const Node*>& chain,
                                                              const Pose& from, const Pose& to, Drawing drawing,
                                                              std::string& why) const;

  const CacheData& cache_;
  const ModelIndex& idx_;
  Pose start_, goal_;
  V2 ps_, pg_;
  CheckOptions check_;
  std::vector<uint32_t> goal_codes_;
};

}  // namespace mvnplan::planners::detail
