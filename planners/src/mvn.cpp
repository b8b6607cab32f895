// Paper sections 7.2-7.4: path planning for the non-holonomic robot (forward drives, turns on
// the spot) with input, output and image windows.
//
// 7.3: "Let two neighbour cells in the configuration space C1 and C2, we call 'Input Window' Wi
// an area situated on a C1 face. [...] 'Output Window' Wo the contact area between the two cells
// C1 and C2. [...] 'Image Window' Im(Wi) the Wi projection on the C1 faces according to the
// allowed angular interval in C1. If Im(Wi) ∩ Wo ≠ ∅ a motion without manoeuvre from C1 to C2
// is then possible. The image Im(Wi) is stored in the MVN tree by set of codes contained in C1
// [...] labeled by NORTH, SOUTH, EAST and WEST indicating the face on which the window is."
//
// Here a search node is an image code: the window (exact, a convex set in cell units) and the
// code it enters. Its MVN codes (the cells of C1 along the labelled face that the window covers,
// with the sectors C1 and C2 share) are stored in a multivalue tree of image codes over the
// model's space, value = node id; the tree answers "is i already in C ∪ O?". Windows where the
// robot turns into a code of adjacent sectors over the same cells are labelled THETA (the paper's
// codes are 3D, so its neighbours include these; its labels name the 2D faces only).
#include <queue>
#include <unordered_map>
#include <vector>

#include "common.hpp"
#include "mvnplan/mvn/create.hpp"
#include "mvnplan/mvn/tree.hpp"
#include "mvnplan/planners/planners.hpp"

namespace mvnplan::planners {
namespace {

using namespace detail;

// MVN[Im]: the image codes of a window entering `to` from `from`, inside `from` (7.3).
std::vector<mvn::Code> image_codes(const mvn::Space& space, const CodeInfo& from, const CodeInfo& to,
                                   const Region& window, Entry entry) {
  auto cell_range = [](double lo, double hi, double min, double max) {
    auto a = static_cast<int64_t>(std::floor(lo)), b = static_cast<int64_t>(std::ceil(hi)) - 1;
    a = std::clamp<int64_t>(a, static_cast<int64_t>(min), static_cast<int64_t>(max) - 1);
    b = std::clamp<int64_t>(b, a, static_cast<int64_t>(max) - 1);
    return std::pair<uint32_t, uint32_t>(static_cast<uint32_t>(a), static_cast<uint32_t>(b));
  };
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (V2 p : window) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  const Rect& r = from.rect;
  auto [i0, i1] = cell_range(x0, x1, r.x0, r.x1);
  auto [j0, j1] = cell_range(y0, y1, r.y0, r.y1);
  switch (entry) {
    case Entry::East: i0 = i1 = static_cast<uint32_t>(r.x1) - 1; break;
    case Entry::West: i0 = i1 = static_cast<uint32_t>(r.x0); break;
    case Entry::North: j0 = j1 = static_cast<uint32_t>(r.y1) - 1; break;
    case Entry::South: j0 = j1 = static_cast<uint32_t>(r.y0); break;
    default: break;
  }
  int s0 = from.s_lo, s1 = from.s_hi;
  if (entry != Entry::Theta && entry != Entry::Start) {
    s0 = std::max(from.s_lo, to.s_lo);
    s1 = std::min(from.s_hi, to.s_hi);
    if (s0 > s1) s0 = from.s_lo, s1 = from.s_hi;
  }
  mvn::Box box;
  box.lo = {i0, j0, static_cast<uint32_t>(s0)};
  box.hi = {i1, j1, static_cast<uint32_t>(s1)};
  return mvn::create_codes(space, box);
}

double angular_gap(const Arc& arc, double t) {
  if (in_arc(arc, t, 0.0)) return 0.0;
  const double a = std::abs(cspace::GridFrame::wrap(t - arc.lo));
  const double b = std::abs(cspace::GridFrame::wrap(t - arc.hi()));
  return std::min(a, b);
}

}  // namespace

PlanResult plan_mvn(const cspace::Model& model, const cspace::GridFrame& frame, const Pose& start, const Pose& goal,
                    const MvnOptions& options) {
  require_finite(start, goal);
  if (!(options.rotation_weight >= 0) || !std::isfinite(options.rotation_weight)) {
    throw std::invalid_argument("planners: rotation_weight must be a finite number >= 0");
  }
  const ModelIndex idx(model, frame);
  PlanResult result;
  PlanStats& stats = result.stats;
  stats.planner = planner_name(PlannerKind::Mvn);
  Stopwatch clock(stats);
  Engine engine(idx, start, goal, options.check);
  std::vector<uint32_t> start_codes;
  if (auto early = locate(idx, engine, start, goal, options.check, result, start_codes)) {
    clock.lap("locate");
    clock.total();
    return *early;
  }
  clock.lap("locate");

  const V2 pg = engine.goal_point();
  const double lambda = options.rotation_weight;
  const double hw = options.limits.heuristic_weight;
  std::vector<Node> nodes;
  mvn::MvnTree images(model.space);  // the image codes, stored inside the cell codes (7.3)
  std::unordered_map<uint32_t, size_t> per_code;
  using Item = std::pair<double, uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;

  auto crossing_of = [](const Region& w) { return w.size() == 2 ? 0.5 * (w[0] + w[1]) : centroid(w); };
  auto store = [&](Node n, const std::vector<mvn::Code>& codes) {
    const auto id = static_cast<uint32_t>(nodes.size());
    for (const mvn::Code& c : codes) images.insert(c, id);
    stats.image_codes += codes.size();
    if (per_code[n.code]++ == 0) ++stats.codes_visited;
    open.push({n.f, id});
    nodes.push_back(std::move(n));
    ++stats.generated;
    return id;
  };

  // PLANNING(S, G), S = the image codes holding the source configuration.
  // "O = {S}; /* Initialize an Open list O with the code S */  Compute f*(S);"
  for (uint32_t c : start_codes) {
    Node s;
    s.code = c;
    s.window = engine.start_window(c);
    s.crossing = engine.start_point();
    s.g = 0;
    s.f = hw * norm(s.crossing - pg);
    s.in_dir = cspace::GridFrame::wrap(start.theta);
    s.entry = Entry::Start;
    store(std::move(s), image_codes(model.space, engine.info(c), engine.info(c), engine.start_window(c),
                                    Entry::Start));
  }
  // "C = {∅}; /* Initialize a Closed list C including no element */" (Node::closed)
  std::optional<uint32_t> success;
  std::vector<Candidate> children;
  std::vector<uint32_t> seen;
  // "WHILE O ≠ ∅ DO"
  while (!open.empty()) {
    // "Choose a MVN n from O such the F*(n) is minimum;"
    const auto [f, n_id] = open.top();
    open.pop();
    if (nodes[n_id].closed || f != nodes[n_id].f) continue;  // stale queue entry
    ++stats.expanded;
    // "IF G ∩ n THEN Return(Success)": the goal configuration lies in n' and its image holds it.
    if (engine.meets_goal(nodes[n_id].code, nodes[n_id].window)) {
      success = n_id;
      break;
    }
    if (stats.expanded >= options.limits.max_expansions) break;
    // "ELSE { Put n in C;"
    nodes[n_id].closed = true;
    // "FOR Each neighbour n' of n DO": n' is the code the window n enters (nodes[n_id].code).
    // "FOR Each neighbour m of n' DO { Compute the Image window Im(n'); Compute the codes
    //  MVN[Im(n')];" -- Engine::children: Im(n') met with the output window toward each m.
    const uint32_t via = nodes[n_id].code;
    engine.children(via, nodes[n_id].window, children);
    for (Candidate& cand : children) {
      const Node& n = nodes[n_id];
      const std::vector<mvn::Code> codes =
          image_codes(model.space, engine.info(via), engine.info(cand.code), cand.window, cand.entry);
      // "FOR each Code i of MVN[Im(n')] DO { f(i) = g*(n) + cost(n, i) + h*(i);"
      // cost(n, i): evaluated at the crossing points (window middles): their distance plus
      // rotation_weight times the turn there (into the new sectors for a THETA window).
      const V2 cp = crossing_of(cand.window);
      const double dist = norm(cp - n.crossing);
      double out_dir = n.in_dir, turn = 0.0;
      if (cand.entry == Entry::Theta) {
        const Arc& arc = engine.info(cand.code).arc;
        turn = angular_gap(arc, n.in_dir);
        if (turn > 0) {
          const double a = std::abs(cspace::GridFrame::wrap(n.in_dir - arc.lo));
          out_dir = a <= std::abs(cspace::GridFrame::wrap(n.in_dir - arc.hi())) ? arc.lo : arc.hi();
        }
      }
      if (dist > 1e-9) {
        const double d = std::atan2(cp.y - n.crossing.y, cp.x - n.crossing.x);
        turn += std::abs(cspace::GridFrame::wrap(d - out_dir));
        out_dir = d;
      }
      const double g = n.g + dist + lambda * turn;
      const double fi = g + hw * norm(cp - pg);
      // "IF i ∉ (C ∪ O) THEN { Add i to O with f*(i) = f; Attach a pointer from i to n; }
      //  ELSE IF f(i) < f*(i) DO { f*(i) = f(i); Modify the pointer toward n;
      //  IF i ∈ C THEN put it in O; Erase i from C; }"
      // i is in C ∪ O when a stored window into the same code contains it (the image tree
      // finds the stored image codes it meets). A stored window equal to it takes the better f;
      // a larger one makes i redundant (every point of i is reachable through it).
      seen.clear();
      for (const mvn::Code& c : codes) {
        images.for_each_intersecting(c, [&](const mvn::Code&, mvn::MvnTree::Value v) { seen.push_back(v); });
      }
      std::sort(seen.begin(), seen.end());
      seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
      bool known = false;
      for (uint32_t other : seen) {
        Node& o = nodes[other];
        if (o.code != cand.code || !contains(o.window, cand.window, 1e-9)) continue;
        known = true;
        if (contains(cand.window, o.window, 1e-9) && fi < o.f - 1e-9 && g < o.g - 1e-9) {
          o.g = g;
          o.f = fi;
          o.parent = n_id;
          o.in_dir = out_dir;
          if (o.closed) ++stats.reopened;
          o.closed = false;
          open.push({o.f, other});
        } else {
          ++stats.pruned;
        }
        break;
      }
      if (known) continue;
      if (per_code[cand.code] >= options.limits.max_windows_per_code) {
        ++stats.capped;
        continue;
      }
      Node i;
      i.code = cand.code;
      i.parent = n_id;
      i.window = std::move(cand.window);
      i.crossing = cp;
      i.g = g;
      i.f = fi;
      i.in_dir = out_dir;
      i.entry = cand.entry;
      store(std::move(i), codes);
    }
  }
  clock.lap("search");
  // "Return(NO SOLUTION);"
  if (!success) {
    result.status = PlanStatus::NoPath;
    result.message = stats.expanded >= options.limits.max_expansions ? "no path found within max_expansions"
                                                                     : "no path: the open list is exhausted";
    clock.total();
    return result;
  }
  std::vector<const Node*> chain;
  for (uint32_t v = *success; v != kNoNode && chain.size() <= nodes.size(); v = nodes[v].parent) {
    chain.push_back(&nodes[v]);
  }
  std::reverse(chain.begin(), chain.end());
  finish(engine, chain, Drawing::Straight, model, frame, options.check, result, clock);
  clock.total();
  return result;
}

}  // namespace mvnplan::planners
