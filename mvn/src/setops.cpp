#include "mvnplan/mvn/setops.hpp"

#include <algorithm>
#include <unordered_set>

#include "mvnplan/mvn/bitmap.hpp"
#include "mvnplan/mvn/create.hpp"
#include "mvnplan/mvn/tree.hpp"

namespace mvnplan::mvn {
namespace {

MvnTree tree_of(std::span<const Code> set, const Space& space) {
  MvnTree tree(space);
  for (size_t i = 0; i < set.size(); ++i) tree.insert(set[i], static_cast<MvnTree::Value>(i));
  return tree;
}

// The code equal to `c` but in dimension d, where it has the words (code, valid).
Code with_dimension(const Code& c, int d, uint32_t code_word, uint32_t valid_word) {
  std::array<uint16_t, kMaxDims> code{}, valid{};
  std::array<uint8_t, kMaxDims> width{};
  for (int e = 0; e < c.dims(); ++e) {
    code[e] = c.code(e);
    valid[e] = c.validation(e);
    width[e] = static_cast<uint8_t>(c.width(e));
  }
  code[d] = static_cast<uint16_t>(code_word);
  valid[d] = static_cast<uint16_t>(valid_word);
  const auto n = static_cast<size_t>(c.dims());
  return Code({code.data(), n}, {valid.data(), n}, {width.data(), n});
}

// The code equal to `c` except that dimension d is the single cell `cell`.
Code with_cell(const Code& c, int d, uint32_t cell) {
  return with_dimension(c, d, cell, (uint32_t{1} << c.width(d)) - 1);
}

// The two halves of a dyadic interval are buddies: equal but in the last fixed digit.
Code buddy_of(const Code& c, int d) {
  return with_dimension(c, d, c.code(d) ^ (1U << c.free_bits(d)), c.validation(d));
}

Code parent_of(const Code& c, int d) {
  const uint32_t drop = 1U << c.free_bits(d);
  return with_dimension(c, d, c.code(d) & ~drop, c.validation(d) & ~drop);
}

void require_space(std::span<const Code> set, const Space& space, const char* operation) {
  for (const Code& c : set) {
    if (!c.fits(space)) {
      throw MvnError(std::string("mvn::") + operation + ": code " + c.to_string() +
                     " does not have the space's dimensions and widths");
    }
  }
}

// Cells of `piece` outside every code of `tree`, appended to `out` as disjoint codes.
void subtract_tree(const Code& piece, const MvnTree& tree, std::vector<Code>& out) {
  std::vector<Code> stack{piece};
  while (!stack.empty()) {
    const Code p = stack.back();
    stack.pop_back();
    const auto hit = tree.first_intersecting(p);
    if (!hit) {
      out.push_back(p);
      continue;
    }
    for (const Code& rest : complement(hit->code, p)) stack.push_back(rest);
  }
}

// Drops duplicates and codes contained in another code of the set.
std::vector<Code> drop_contained(std::span<const Code> set, const Space& space) {
  std::vector<Code> sorted(set.begin(), set.end());
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const Code& a, const Code& b) { return a.cardinality() > b.cardinality(); });
  MvnTree kept(space);
  std::vector<Code> out;
  for (const Code& c : sorted) {
    bool inside = false;
    kept.for_each_intersecting(c, [&](const Code& k, MvnTree::Value) { inside = inside || k.contains(c); });
    if (inside) continue;
    kept.insert(c, static_cast<MvnTree::Value>(out.size()));
    out.push_back(c);
  }
  return out;
}

// Repeatedly merges buddies into their parent until none is left.
std::vector<Code> merge_buddies(std::vector<Code> codes) {
  std::unordered_set<Code, CodeHash> set(codes.begin(), codes.end());
  std::vector<Code> work = std::move(codes);
  while (!work.empty()) {
    const Code c = work.back();
    work.pop_back();
    if (!set.contains(c)) continue;
    for (int d = c.dims() - 1; d >= 0; --d) {
      if (c.fixed_bits(d) == 0) continue;
      const Code b = buddy_of(c, d);
      auto it = set.find(b);
      if (it == set.end()) continue;
      set.erase(it);
      set.erase(c);
      const Code p = parent_of(c, d);
      if (set.insert(p).second) work.push_back(p);
      break;
    }
  }
  std::vector<Code> out(set.begin(), set.end());
  std::sort(out.begin(), out.end(), trie_less);
  return out;
}

}  // namespace

const char* face_name(Face f) {
  switch (f) {
    case Face::West: return "west";
    case Face::East: return "east";
    case Face::South: return "south";
    case Face::North: return "north";
    case Face::ThetaLow: return "theta-low";
    case Face::ThetaHigh: return "theta-high";
  }
  return "?";
}

// Section 5.3: per dimension, Create Code on what is left of the outer interval on either
// side of the intersection; in k dimensions, the slabs of a box minus a box.
std::vector<Code> complement(const Code& removed, const Code& outer) {
  const auto inter = intersection(removed, outer);
  if (!inter) return {outer};
  std::vector<Code> out;
  const int dims = outer.dims();
  std::array<uint16_t, kMaxDims> code{}, valid{};
  std::array<uint8_t, kMaxDims> width{};
  for (int d = 0; d < dims; ++d) {
    code[d] = outer.code(d);
    valid[d] = outer.validation(d);
    width[d] = static_cast<uint8_t>(outer.width(d));
  }
  const auto n = static_cast<size_t>(dims);
  for (int d = 0; d < dims; ++d) {
    // The intersection is a dyadic sub-interval of outer's interval: the rest is the sibling
    // of each trie node between them, one code per level.
    const int from = outer.free_bits(d), to = inter->free_bits(d);
    for (int level = from - 1; level >= to; --level) {
      const uint32_t bit = 1U << level;
      std::array<uint16_t, kMaxDims> c = code, v = valid;
      const uint32_t fixed_mask = ((uint32_t{1} << outer.width(d)) - 1) & ~(bit - 1);
      c[d] = static_cast<uint16_t>(((inter->code(d) & fixed_mask) ^ bit));
      v[d] = static_cast<uint16_t>(fixed_mask);
      out.emplace_back(std::span<const uint16_t>(c.data(), n), std::span<const uint16_t>(v.data(), n),
                       std::span<const uint8_t>(width.data(), n));
    }
    code[d] = inter->code(d);
    valid[d] = inter->validation(d);
  }
  return out;
}

std::vector<Code> difference(std::span<const Code> a, std::span<const Code> b, const Space& space) {
  require_space(a, space, "difference");
  require_space(b, space, "difference");
  const MvnTree tree = tree_of(b, space);
  std::vector<Code> out;
  // Pieces of different codes of `a` may overlap where `a` does; make them disjoint by also
  // subtracting the codes of `a` already emitted.
  MvnTree done(space);
  for (const Code& c : a) {
    std::vector<Code> rest;
    subtract_tree(c, tree, rest);
    for (const Code& r : rest) {
      if (done.empty()) {
        out.push_back(r);
        continue;
      }
      subtract_tree(r, done, out);
    }
    done.insert(c, 0);
  }
  return out;
}

std::vector<Code> intersect_sets(std::span<const Code> a, std::span<const Code> b, const Space& space) {
  require_space(a, space, "intersect_sets");
  require_space(b, space, "intersect_sets");
  const MvnTree tree = tree_of(b, space);
  std::vector<Code> out;
  for (const Code& c : a) {
    tree.for_each_intersecting(c, [&](const Code& other, MvnTree::Value) { out.push_back(*intersection(c, other)); });
  }
  return out;
}

// Section 5.4, as section 6.2 uses it: for each code and face, the one-cell strip just
// outside the face (the paper's boundary code) minus the set, moved back inside.
EdgeSets detect_edges(std::span<const Code> set, const Space& space) {
  require_space(set, space, "detect_edges");
  const MvnTree tree = tree_of(set, space);
  EdgeSets edges;
  std::vector<Code> outside;
  for (const Code& c : set) {
    for (int d = 0; d < space.dims(); ++d) {
      const uint32_t size = space.size(d);
      if (c.extent(d) == size && space.periodic(d)) continue;  // wraps onto itself: no face
      for (bool high : {false, true}) {
        auto& face = edges.faces[face_index(d, high)];
        const uint32_t inner = high ? c.max(d) : c.min(d);
        int64_t outer = high ? int64_t{inner} + 1 : int64_t{inner} - 1;
        if (outer < 0 || outer >= size) {
          if (!space.periodic(d)) {
            face.push_back(with_cell(c, d, inner));  // the grid's border: nothing outside is in the set
            continue;
          }
          outer = (outer + size) % size;
        }
        outside.clear();
        subtract_tree(with_cell(c, d, static_cast<uint32_t>(outer)), tree, outside);
        for (const Code& o : outside) face.push_back(with_cell(o, d, inner));
      }
    }
  }
  return edges;
}

FusionResult fuse(std::span<const Code> set, const Space& space, FusionOptions options) {
  require_space(set, space, "fuse");
  FusionResult result;
  result.input_count = set.size();
  if (set.empty()) return result;
  result.codes = merge_buddies(drop_contained(set, space));
  // Buddy merging can create a code that swallows others; drop those too.
  if (result.codes.size() > 1) result.codes = drop_contained(result.codes, space);
  const uint64_t cells = space.cell_count();
  // Recoding from the bitmap costs about cells/64 word operations: worth it only when that is
  // not far more than the work on the codes themselves.
  if (options.max_bitmap_cells != 0 && cells <= options.max_bitmap_cells && cells / 64 <= 64 * set.size() + 4096) {
    auto recoded = code_bitmap(rasterize(set, space));
    if (recoded.size() < result.codes.size()) result.codes = std::move(recoded);
  }
  return result;
}

uint64_t covered_cells(std::span<const Code> set, const Space& space) {
  require_space(set, space, "covered_cells");
  MvnTree seen(space);
  uint64_t total = 0;
  std::vector<Code> fresh;
  for (const Code& c : set) {
    fresh.clear();
    subtract_tree(c, seen, fresh);
    for (const Code& f : fresh) total += f.cardinality();
    seen.insert(c, 0);
  }
  return total;
}

}  // namespace mvnplan::mvn
