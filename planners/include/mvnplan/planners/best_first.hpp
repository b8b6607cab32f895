// One best-first search (A*, weighted A*, lazy A*, Dijkstra) for every planner that searches a
// graph: the window search of 7.2-7.4 (mvn), the A* over codes of 7.1 (mvn-holonomic), the
// turn-point layer and the grid lower bound of the baselines.
//
// The search owns the open list, the closed set, the best g per node (best_g, improve; a policy
// with its own rule for equal costs keeps g in its nodes), the counters and the stop checks; a
// policy (the node type and its expansion) supplies the rest:
//
//   struct Policy {
//     using Open = search::BinaryHeap<Item>;          // or DAryHeap, any open list below
//     size_t id(const Item&);                         // the node an open-list item stands for
//     search::Visit visit(const Item&, Search&);      // Stale (skip, uncounted), Rejected (a
//                                                     // lazy check failed) or Accepted
//     bool is_goal(const Item&);
//     void expand(const Item&, Search&);              // pushes successors (Search::push)
//     void before_pop(Search&);                       // optional: re-keying the open list
//   };
//
// A popped item is skipped when its node is closed; an accepted one closes its node (reopen()
// puts it back). The loop, in order: open list empty -> Exhausted; [BeforePop: limits]; pop;
// skip closed and Stale; count a check; skip Rejected; close, count an expansion; goal -> Goal;
// [AfterGoalTest: limits]; expand. The limits: max_expansions, then the stop condition every 64
// counts (expansions after the goal test, checks before the pop).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <queue>
#include <utility>
#include <vector>

#include "mvnplan/planners/types.hpp"

namespace mvnplan::planners::search {

/// What ended a search.
enum class Stop : uint8_t {
  Goal,           ///< a goal node was accepted
  Exhausted,      ///< the open list ran empty
  MaxExpansions,  ///< the expansion budget
  Time,           ///< the stop condition (deadline or cancellation)
};

[[nodiscard]] constexpr const char* stop_name(Stop s) {
  switch (s) {
    case Stop::Goal: return "goal";
    case Stop::Exhausted: return "exhausted";
    case Stop::MaxExpansions: return "max_expansions";
    case Stop::Time: return "time";
  }
  return "";
}

/// Where the loop asks the limits.
enum class LimitCheck : uint8_t {
  /// After an accepted node that is not the goal, before its expansion; the stop condition at
  /// expansions 1, 65, 129, ...
  AfterGoalTest,
  /// Before every pop; the stop condition when the checks so far are 0, 64, 128, ... (lazy
  /// searches, whose popped items may fail their check).
  BeforePop,
};

struct Limits {
  std::size_t max_expansions = std::numeric_limits<std::size_t>::max();
  StopCondition stop{};
  LimitCheck check = LimitCheck::AfterGoalTest;
};

/// A popped item's fate (the policy's visit).
enum class Visit : uint8_t {
  Stale,     ///< superseded by a later push or dropped: skipped, not counted
  Rejected,  ///< its lazy check failed: counted as a check, not an expansion
  Accepted,  ///< its node is closed and counted as an expanded node
};

/// std::priority_queue with `Greater` (smallest first; ties as libstdc++'s heap breaks them).
template <class Item, class Greater = std::greater<>>
class BinaryHeap {
 public:
  using value_type = Item;
  void push(Item item) { q_.push(std::move(item)); }
  [[nodiscard]] const Item& top() const { return q_.top(); }
  void pop() { q_.pop(); }
  [[nodiscard]] bool empty() const { return q_.empty(); }
  [[nodiscard]] std::size_t size() const { return q_.size(); }
  /// Pops every item (in order), applies `f` to it and rebuilds the heap from them (make_heap).
  template <class F>
  void rekey(F&& f) {
    std::vector<Item> items;
    items.reserve(q_.size());
    while (!q_.empty()) {
      Item x = q_.top();
      q_.pop();
      f(x);
      items.push_back(std::move(x));
    }
    q_ = Queue(Greater(), std::move(items));
  }

 private:
  using Queue = std::priority_queue<Item, std::vector<Item>, Greater>;
  Queue q_;
};

/// A d-ary heap comparing keys only (`key(item)`, smallest first), breaking ties exactly as
/// boost::d_ary_heap_indirect (the open list of Boost.Graph's astar_search, arity 4): a pushed
/// item rises while strictly smaller than its parent; the root's replacement sinks toward the
/// first smallest child while that child is strictly smaller.
template <class Item, class KeyOf, std::size_t Arity = 4>
class DAryHeap {
 public:
  using value_type = Item;
  void push(Item item) {
    std::size_t k = data_.size();
    data_.push_back(std::move(item));
    const auto key = KeyOf{}(data_[k]);
    Item moving = std::move(data_[k]);
    while (k > 0 && key < KeyOf{}(data_[(k - 1) / Arity])) {
      data_[k] = std::move(data_[(k - 1) / Arity]);
      k = (k - 1) / Arity;
    }
    data_[k] = std::move(moving);
  }
  [[nodiscard]] const Item& top() const { return data_.front(); }
  void pop() {
    if (data_.size() == 1) {
      data_.pop_back();
      return;
    }
    data_.front() = std::move(data_.back());
    data_.pop_back();
    const std::size_t n = data_.size();
    const auto key = KeyOf{}(data_[0]);
    for (std::size_t k = 0;;) {
      const std::size_t first = k * Arity + 1;
      if (first >= n) break;
      std::size_t best = first;
      auto best_key = KeyOf{}(data_[first]);
      const std::size_t end = first + Arity <= n ? first + Arity : n;
      for (std::size_t c = first + 1; c < end; ++c) {
        if (const auto ck = KeyOf{}(data_[c]); ck < best_key) best = c, best_key = ck;
      }
      if (!(best_key < key)) break;
      std::swap(data_[best], data_[k]);
      k = best;
    }
  }
  [[nodiscard]] bool empty() const { return data_.empty(); }
  [[nodiscard]] std::size_t size() const { return data_.size(); }

 private:
  std::vector<Item> data_;
};

/// The first member of a pair (the key of (f, id) items).
struct First {
  template <class P>
  auto operator()(const P& p) const {
    return p.first;
  }
};

template <class Policy>
class BestFirst {
 public:
  using Open = typename Policy::Open;
  using Item = typename Open::value_type;

  struct Outcome {
    Stop stop = Stop::Exhausted;
    std::optional<Item> goal;  ///< the accepted goal item (Stop::Goal)
  };

  BestFirst(Policy& policy, Limits limits) : policy_(policy), limits_(limits) {}

  void push(Item item) { open_.push(std::move(item)); }
  [[nodiscard]] Open& open() { return open_; }
  [[nodiscard]] bool closed(std::size_t id) const { return id < closed_.size() && closed_[id] != 0; }
  /// Marks a node closed (seeds that are never pushed).
  void close(std::size_t id) {
    if (id >= closed_.size()) closed_.resize(std::max<std::size_t>(id + 1, 2 * closed_.size()), 0);
    closed_[id] = 1;
  }
  /// Opens a closed node again (the caller pushes it); true when it was closed.
  bool reopen(std::size_t id) {
    const bool was = closed(id);
    if (was) closed_[id] = 0;
    return was;
  }
  /// The lowest g recorded for a node (infinity when none).
  [[nodiscard]] double best_g(std::size_t id) const { return id < best_g_.size() ? best_g_[id] : kInf; }
  /// Records g as the node's best when it is lower (true then).
  bool improve(std::size_t id, double g) {
    if (!(g < best_g(id))) return false;
    if (id >= best_g_.size()) best_g_.resize(std::max<std::size_t>(id + 1, 2 * best_g_.size()), kInf);
    best_g_[id] = g;
    return true;
  }
  /// Forgets the node's best g (a lazy search whose best item failed its check).
  void forget(std::size_t id) {
    if (id < best_g_.size()) best_g_[id] = kInf;
  }
  /// Accepted items (nodes closed by the loop).
  [[nodiscard]] std::size_t expanded() const { return expanded_; }
  /// Popped items that were not stale (accepted or rejected).
  [[nodiscard]] std::size_t checked() const { return checked_; }

  Outcome run() {
    for (;;) {
      if (open_.empty()) return {Stop::Exhausted, std::nullopt};
      if (limits_.check == LimitCheck::BeforePop) {
        if (expanded_ >= limits_.max_expansions) return {Stop::MaxExpansions, std::nullopt};
        if ((checked_ & 63) == 0 && limits_.stop.reached()) return {Stop::Time, std::nullopt};
      }
      if constexpr (requires { policy_.before_pop(*this); }) policy_.before_pop(*this);
      Item item = open_.top();
      open_.pop();
      const std::size_t id = policy_.id(item);
      if (closed(id)) continue;
      const Visit visit = policy_.visit(item, *this);
      if (visit == Visit::Stale) continue;
      ++checked_;
      if (visit == Visit::Rejected) continue;
      close(id);
      ++expanded_;
      if (policy_.is_goal(item)) return {Stop::Goal, std::move(item)};
      if (limits_.check == LimitCheck::AfterGoalTest) {
        if (expanded_ >= limits_.max_expansions) return {Stop::MaxExpansions, std::nullopt};
        if ((expanded_ & 63) == 1 && limits_.stop.reached()) return {Stop::Time, std::nullopt};
      }
      policy_.expand(item, *this);
    }
  }

 private:
  Policy& policy_;
  Limits limits_;
  Open open_;
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<uint8_t> closed_;
  std::vector<double> best_g_;  // (infinity: none)
  std::size_t expanded_ = 0, checked_ = 0;
};

}  // namespace mvnplan::planners::search
