// The multivalue tree (section 4.3, Fig. 3): per dimension a binary trie from the most
// significant digit down; where a dimension's digits turn to X, that trie node is the root
// of the next dimension's trie. Unlike an n-tree the dimensions are decomposed one after
// another, so a code can be long in x and short in y. A node can hold stored codes and
// still have children: codes stored inside a code (the image codes of section 7.3).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "mvnplan/mvn/code.hpp"
#include "mvnplan/mvn/setops.hpp"

namespace mvnplan::mvn {

/// Sorts codes in the tree's depth-first order (trie_less), quickly.
void sort_in_trie_order(std::vector<Code>& codes);

class MvnTree {
 public:
  using Value = uint32_t;
  struct Entry {
    Code code;
    Value value = 0;
    friend bool operator==(const Entry&, const Entry&) = default;
  };
  struct Neighbour {
    Face face = Face::West;  ///< the face of the query code the neighbour touches
    Code code;
    Value value = 0;
  };

  explicit MvnTree(const Space& space);

  [[nodiscard]] const Space& space() const { return space_; }
  /// Stores (code, value). The same code may be stored with several values.
  void insert(const Code& code, Value value);
  /// Stores codes[i] with value first_value + i. Equivalent to inserting them one by one;
  /// fast when the codes are in trie order (sort_in_trie_order), since each insertion then
  /// resumes from the path it shares with the previous code.
  void insert_all(std::span<const Code> codes, Value first_value = 0);
  /// Removes one (code, value) pair and prunes nodes left empty; false when absent.
  bool remove(const Code& code, Value value);
  /// Number of stored (code, value) pairs.
  [[nodiscard]] size_t size() const { return size_; }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  /// Trie nodes in use over all dimensions (the node count of Fig. 2 and Fig. 3).
  [[nodiscard]] size_t node_count() const { return nodes_.size() - free_nodes_.size(); }
  void clear();
  /// Reserves room for about `codes` codes (a few trie nodes each).
  void reserve(size_t codes);

  /// Calls `visit` for every stored entry whose code meets `query` (section 5.2, on the
  /// tree: follow the query's digits; below its last fixed digit every stored code meets it).
  void for_each_intersecting(const Code& query, const std::function<void(const Code&, Value)>& visit) const;
  [[nodiscard]] std::vector<Entry> intersecting(const Code& query) const;
  /// True when some stored code meets `query` (stops at the first).
  [[nodiscard]] bool any_intersecting(const Code& query) const;
  /// One stored entry meeting `query`, if any (stops at the first).
  [[nodiscard]] std::optional<Entry> first_intersecting(const Code& query) const;
  /// Point location: the entries whose code contains the cell p.
  [[nodiscard]] std::vector<Entry> locate(const Point& p) const;
  /// Entries whose code touches `code` across one of its faces: they meet the one-cell strip
  /// just outside that face (the theta axis wraps when periodic). An entry touching several
  /// faces is listed once per face.
  [[nodiscard]] std::vector<Neighbour> neighbours(const Code& code) const;
  /// Entries stored inside `code`: codes contained in it, other than `code` itself.
  [[nodiscard]] std::vector<Entry> stored_inside(const Code& code) const;
  /// Entries stored exactly at `code`.
  [[nodiscard]] std::vector<Value> values_at(const Code& code) const;
  /// Every entry, in trie order.
  void for_each(const std::function<void(const Code&, Value)>& visit) const;
  [[nodiscard]] std::vector<Entry> entries() const;

 private:
  static constexpr uint32_t kNone = 0xFFFFFFFFu;
  struct Node {
    uint32_t child[2] = {kNone, kNone};
    uint32_t next = kNone;    ///< root of the next dimension's trie (or kNone)
    uint32_t values = kNone;  ///< head of this node's value list (last dimension only)
  };
  struct ValueCell {
    Value value;
    uint32_t next;
  };

  uint32_t new_node();
  void release_node(uint32_t n);
  void attach_value(uint32_t node, Value value);
  void check_shape(const Code& c, const char* operation) const;
  // Visits stored codes meeting `query` (or, with contained_only, lying inside it); the
  // visitor returns false to stop. Returns false when stopped.
  template <class Visit>
  bool walk(uint32_t node, int dim, const Code& query, bool contained_only, std::array<uint16_t, kMaxDims>& code,
            std::array<uint16_t, kMaxDims>& valid, Visit& visit) const;
  template <class Visit>
  bool walk_below(uint32_t node, int dim, int depth, uint32_t prefix, const Code& query, bool contained_only,
                  std::array<uint16_t, kMaxDims>& code, std::array<uint16_t, kMaxDims>& valid, Visit& visit) const;
  template <class Visit>
  bool emit(uint32_t node, int dim, int depth, uint32_t prefix, const Code& query, bool contained_only,
            std::array<uint16_t, kMaxDims>& code, std::array<uint16_t, kMaxDims>& valid, Visit& visit) const;

  Space space_;
  std::vector<Node> nodes_;
  std::vector<uint32_t> free_nodes_;
  std::vector<ValueCell> values_;
  std::vector<uint32_t> free_values_;
  size_t size_ = 0;
  uint32_t root_ = kNone;
};

}  // namespace mvnplan::mvn
