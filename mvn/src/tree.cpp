#include "mvnplan/mvn/tree.hpp"

#include <algorithm>
#include <string>

namespace mvnplan::mvn {
namespace {

uint16_t valid_of_depth(int width, int depth) {
  const uint32_t mask = (uint32_t{1} << width) - 1;
  return static_cast<uint16_t>(mask & ~((uint32_t{1} << (width - depth)) - 1));
}

}  // namespace

MvnTree::MvnTree(const Space& space) : space_(space) { clear(); }

void MvnTree::clear() {
  nodes_.clear();
  free_nodes_.clear();
  values_.clear();
  free_values_.clear();
  size_ = 0;
  nodes_.emplace_back();
  root_ = 0;
}

void MvnTree::reserve(size_t codes) {
  nodes_.reserve(nodes_.size() + 6 * codes);
  values_.reserve(values_.size() + codes);
}

uint32_t MvnTree::new_node() {
  if (!free_nodes_.empty()) {
    const uint32_t n = free_nodes_.back();
    free_nodes_.pop_back();
    nodes_[n] = Node{};
    return n;
  }
  nodes_.emplace_back();
  return static_cast<uint32_t>(nodes_.size() - 1);
}

void MvnTree::release_node(uint32_t n) { free_nodes_.push_back(n); }

void MvnTree::attach_value(uint32_t node, Value value) {
  uint32_t cell;
  if (!free_values_.empty()) {
    cell = free_values_.back();
    free_values_.pop_back();
  } else {
    values_.emplace_back();
    cell = static_cast<uint32_t>(values_.size() - 1);
  }
  values_[cell] = ValueCell{value, nodes_[node].values};
  nodes_[node].values = cell;
  ++size_;
}

void MvnTree::check_shape(const Code& c, const char* operation) const {
  if (!c.fits(space_)) {
    throw MvnError(std::string("mvn::MvnTree::") + operation + ": code " + c.to_string() +
                   " does not have the tree's dimensions and widths");
  }
}

void MvnTree::insert(const Code& code, Value value) {
  check_shape(code, "insert");
  uint32_t n = root_;
  const int last = space_.dims() - 1;
  for (int d = 0; d <= last; ++d) {
    const int w = space_.width(d);
    for (int depth = 0; depth < code.fixed_bits(d); ++depth) {
      const unsigned bit = (code.code(d) >> (w - 1 - depth)) & 1U;
      if (nodes_[n].child[bit] == kNone) {
        const uint32_t c = new_node();
        nodes_[n].child[bit] = c;
      }
      n = nodes_[n].child[bit];
    }
    if (d < last) {
      if (nodes_[n].next == kNone) {
        const uint32_t c = new_node();
        nodes_[n].next = c;
      }
      n = nodes_[n].next;
    }
  }
  attach_value(n, value);
}

void MvnTree::insert_all(std::span<const Code> codes, Value first_value) {
  reserve(codes.size());
  // The previous code's path: token t (a digit 0/1, or 2 for "next dimension") leads from
  // path[t] to path[t + 1].
  constexpr int kMaxTokens = kMaxDims * (kMaxWidth + 1);
  std::array<uint8_t, kMaxTokens> prev_tokens{}, tokens{};
  std::array<uint32_t, kMaxTokens + 1> path{};
  int prev_length = 0;
  path[0] = root_;
  const int last = space_.dims() - 1;
  for (size_t i = 0; i < codes.size(); ++i) {
    const Code& code = codes[i];
    check_shape(code, "insert_all");
    int length = 0;
    for (int d = 0; d <= last; ++d) {
      const int w = space_.width(d);
      for (int depth = 0; depth < code.fixed_bits(d); ++depth) {
        tokens[length++] = static_cast<uint8_t>((code.code(d) >> (w - 1 - depth)) & 1U);
      }
      if (d < last) tokens[length++] = 2;
    }
    int common = 0;
    while (common < length && common < prev_length && tokens[common] == prev_tokens[common]) ++common;
    uint32_t n = path[common];
    for (int t = common; t < length; ++t) {
      uint32_t& link = tokens[t] == 2 ? nodes_[n].next : nodes_[n].child[tokens[t]];
      if (link == kNone) {
        const uint32_t c = new_node();
        (tokens[t] == 2 ? nodes_[n].next : nodes_[n].child[tokens[t]]) = c;
      }
      n = tokens[t] == 2 ? nodes_[n].next : nodes_[n].child[tokens[t]];
      path[t + 1] = n;
    }
    attach_value(n, first_value + static_cast<Value>(i));
    prev_tokens = tokens;
    prev_length = length;
  }
}

void sort_in_trie_order(std::vector<Code>& codes) {
  if (codes.empty()) return;
  struct Key {
    uint64_t high;
    uint32_t low;
    uint32_t index;
  };
  std::vector<Key> keys(codes.size());
  for (size_t i = 0; i < codes.size(); ++i) {
    const Code& c = codes[i];
    uint64_t k[kMaxDims] = {};
    for (int d = 0; d < c.dims(); ++d) k[d] = (uint64_t{c.code(d)} << 16) | c.validation(d);
    keys[i] = Key{(k[0] << 32) | k[1], static_cast<uint32_t>(k[2]), static_cast<uint32_t>(i)};
  }
  std::sort(keys.begin(), keys.end(),
            [](const Key& a, const Key& b) { return a.high != b.high ? a.high < b.high : a.low < b.low; });
  std::vector<Code> sorted;
  sorted.reserve(codes.size());
  for (const Key& k : keys) sorted.push_back(codes[k.index]);
  codes.swap(sorted);
}

bool MvnTree::remove(const Code& code, Value value) {
  check_shape(code, "remove");
  struct Link {
    uint32_t parent;
    int slot;  // 0, 1: child; 2: next
  };
  std::array<Link, kMaxDims*(kMaxWidth + 1)> path{};
  int length = 0;
  uint32_t n = root_;
  const int last = space_.dims() - 1;
  for (int d = 0; d <= last; ++d) {
    const int w = space_.width(d);
    for (int depth = 0; depth < code.fixed_bits(d); ++depth) {
      const unsigned bit = (code.code(d) >> (w - 1 - depth)) & 1U;
      if (nodes_[n].child[bit] == kNone) return false;
      path[length++] = Link{n, static_cast<int>(bit)};
      n = nodes_[n].child[bit];
    }
    if (d < last) {
      if (nodes_[n].next == kNone) return false;
      path[length++] = Link{n, 2};
      n = nodes_[n].next;
    }
  }
  uint32_t* link = &nodes_[n].values;
  while (*link != kNone && values_[*link].value != value) link = &values_[*link].next;
  if (*link == kNone) return false;
  const uint32_t cell = *link;
  *link = values_[cell].next;
  free_values_.push_back(cell);
  --size_;
  // Prune the nodes left with no children, no next dimension and no values.
  while (length > 0) {
    const Node& node = nodes_[n];
    if (node.child[0] != kNone || node.child[1] != kNone || node.next != kNone || node.values != kNone) break;
    const Link up = path[--length];
    if (up.slot == 2) {
      nodes_[up.parent].next = kNone;
    } else {
      nodes_[up.parent].child[up.slot] = kNone;
    }
    release_node(n);
    n = up.parent;
  }
  return true;
}

template <class Visit>
bool MvnTree::emit(uint32_t node, int dim, int depth, uint32_t prefix, const Code& query, bool contained_only,
                   std::array<uint16_t, kMaxDims>& code, std::array<uint16_t, kMaxDims>& valid,
                   Visit& visit) const {
  const int w = space_.width(dim);
  code[dim] = static_cast<uint16_t>(w == depth ? prefix : prefix << (w - depth));
  valid[dim] = valid_of_depth(w, depth);
  const Node& n = nodes_[node];
  if (dim == space_.dims() - 1) {
    if (n.values == kNone) return true;
    std::array<uint8_t, kMaxDims> widths{};
    for (int d = 0; d < space_.dims(); ++d) widths[d] = static_cast<uint8_t>(space_.width(d));
    const auto dims = static_cast<size_t>(space_.dims());
    const Code found({code.data(), dims}, {valid.data(), dims}, {widths.data(), dims});
    for (uint32_t v = n.values; v != kNone; v = values_[v].next) {
      if (!visit(found, values_[v].value)) return false;
    }
    return true;
  }
  if (n.next == kNone) return true;
  return walk(n.next, dim + 1, query, contained_only, code, valid, visit);
}

template <class Visit>
bool MvnTree::walk_below(uint32_t node, int dim, int depth, uint32_t prefix, const Code& query, bool contained_only,
                         std::array<uint16_t, kMaxDims>& code, std::array<uint16_t, kMaxDims>& valid,
                         Visit& visit) const {
  if (!emit(node, dim, depth, prefix, query, contained_only, code, valid, visit)) return false;
  for (unsigned bit = 0; bit < 2; ++bit) {
    const uint32_t c = nodes_[node].child[bit];
    if (c != kNone &&
        !walk_below(c, dim, depth + 1, (prefix << 1) | bit, query, contained_only, code, valid, visit)) {
      return false;
    }
  }
  return true;
}

// Section 5.2 on the tree: follow the query's digits of this dimension. Stored codes that end
// on the way are coarser and meet the query in this dimension; below the query's last fixed
// digit, every stored code does.
template <class Visit>
bool MvnTree::walk(uint32_t node, int dim, const Code& query, bool contained_only,
                   std::array<uint16_t, kMaxDims>& code, std::array<uint16_t, kMaxDims>& valid,
                   Visit& visit) const {
  const int w = space_.width(dim);
  const int fixed = query.fixed_bits(dim);
  uint32_t n = node;
  uint32_t prefix = 0;
  for (int depth = 0; depth < fixed; ++depth) {
    if (!contained_only && !emit(n, dim, depth, prefix, query, contained_only, code, valid, visit)) return false;
    const unsigned bit = (query.code(dim) >> (w - 1 - depth)) & 1U;
    n = nodes_[n].child[bit];
    if (n == kNone) return true;
    prefix = (prefix << 1) | bit;
  }
  return walk_below(n, dim, fixed, prefix, query, contained_only, code, valid, visit);
}

void MvnTree::for_each_intersecting(const Code& query,
                                    const std::function<void(const Code&, Value)>& visit) const {
  check_shape(query, "for_each_intersecting");
  std::array<uint16_t, kMaxDims> code{}, valid{};
  auto wrapper = [&](const Code& c, Value v) {
    visit(c, v);
    return true;
  };
  walk(root_, 0, query, false, code, valid, wrapper);
}

std::vector<MvnTree::Entry> MvnTree::intersecting(const Code& query) const {
  check_shape(query, "intersecting");
  std::vector<Entry> out;
  std::array<uint16_t, kMaxDims> code{}, valid{};
  auto collect = [&](const Code& c, Value v) {
    out.push_back(Entry{c, v});
    return true;
  };
  walk(root_, 0, query, false, code, valid, collect);
  return out;
}

bool MvnTree::any_intersecting(const Code& query) const {
  check_shape(query, "any_intersecting");
  std::array<uint16_t, kMaxDims> code{}, valid{};
  bool found = false;
  auto stop = [&](const Code&, Value) {
    found = true;
    return false;
  };
  walk(root_, 0, query, false, code, valid, stop);
  return found;
}

std::optional<MvnTree::Entry> MvnTree::first_intersecting(const Code& query) const {
  check_shape(query, "first_intersecting");
  std::array<uint16_t, kMaxDims> code{}, valid{};
  std::optional<Entry> found;
  auto stop = [&](const Code& c, Value v) {
    found = Entry{c, v};
    return false;
  };
  walk(root_, 0, query, false, code, valid, stop);
  return found;
}

std::vector<MvnTree::Entry> MvnTree::locate(const Point& p) const {
  if (!space_.contains(p)) return {};
  return intersecting(Code::cell(space_, p));
}

std::vector<MvnTree::Neighbour> MvnTree::neighbours(const Code& code) const {
  check_shape(code, "neighbours");
  std::vector<Neighbour> out;
  for (int d = 0; d < space_.dims(); ++d) {
    const uint32_t size = space_.size(d);
    if (code.extent(d) == size) continue;  // spans the dimension: no face inside the grid
    for (bool high : {false, true}) {
      int64_t cell = high ? int64_t{code.max(d)} + 1 : int64_t{code.min(d)} - 1;
      if (cell < 0 || cell >= size) {
        if (!space_.periodic(d)) continue;
        cell = (cell + size) % size;
      }
      // The one-cell strip just outside this face: the code with dimension d fixed to `cell`.
      std::array<uint16_t, kMaxDims> c{}, v{};
      std::array<uint8_t, kMaxDims> w{};
      for (int e = 0; e < space_.dims(); ++e) {
        c[e] = code.code(e);
        v[e] = code.validation(e);
        w[e] = static_cast<uint8_t>(space_.width(e));
      }
      c[d] = static_cast<uint16_t>(cell);
      v[d] = static_cast<uint16_t>(size - 1);
      const auto dims = static_cast<size_t>(space_.dims());
      const Code strip({c.data(), dims}, {v.data(), dims}, {w.data(), dims});
      const Face face = static_cast<Face>(face_index(d, high));
      for (const Entry& e : intersecting(strip)) out.push_back(Neighbour{face, e.code, e.value});
    }
  }
  return out;
}

std::vector<MvnTree::Entry> MvnTree::stored_inside(const Code& code) const {
  check_shape(code, "stored_inside");
  std::vector<Entry> out;
  std::array<uint16_t, kMaxDims> c{}, v{};
  auto collect = [&](const Code& found, Value value) {
    if (!(found == code)) out.push_back(Entry{found, value});
    return true;
  };
  walk(root_, 0, code, true, c, v, collect);
  return out;
}

std::vector<MvnTree::Value> MvnTree::values_at(const Code& code) const {
  check_shape(code, "values_at");
  std::vector<Value> out;
  uint32_t n = root_;
  const int last = space_.dims() - 1;
  for (int d = 0; d <= last; ++d) {
    const int w = space_.width(d);
    for (int depth = 0; depth < code.fixed_bits(d); ++depth) {
      n = nodes_[n].child[(code.code(d) >> (w - 1 - depth)) & 1U];
      if (n == kNone) return out;
    }
    if (d < last) {
      n = nodes_[n].next;
      if (n == kNone) return out;
    }
  }
  for (uint32_t v = nodes_[n].values; v != kNone; v = values_[v].next) out.push_back(values_[v].value);
  return out;
}

void MvnTree::for_each(const std::function<void(const Code&, Value)>& visit) const {
  for_each_intersecting(Code::whole(space_), visit);
}

std::vector<MvnTree::Entry> MvnTree::entries() const { return intersecting(Code::whole(space_)); }

}  // namespace mvnplan::mvn
