// Paper section 7.1: "The multivalue tree (MCT) is used as a research tree. The A* algorithm
// allows to determine the sequence of MVN from a MVN including the source configuration to the
// MVN including the goal configuration."
//
// A* (best_first.hpp, with the open list of Boost.Graph's astar_search: a 4-ary heap on f) runs
// on an implicit graph whose vertices are the search nodes (code, window) of engine.hpp, created
// when a vertex is expanded: one per face-adjacent code (MvnTree::neighbours, theta wrapping)
// that the window's image reaches. A virtual root (vertex 0, never expanded) is the parent of the
// nodes of the codes holding the start configuration. Edge weight: the distance between crossing
// points (window middles); heuristic: the distance field toward the goal at the crossing point.
// The corridor is then drawn as in 7.1's holonomic reading: at every window the robot stops,
// turns toward the next crossing point (the reachable point of the next window nearest to it),
// and drives.
#include <algorithm>
#include <limits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "common.hpp"
#include "mvnplan/planners/best_first.hpp"
#include "mvnplan/planners/planners.hpp"

namespace mvnplan::planners {
namespace {

using namespace detail;

// A node of the A* over codes (7.1): a window with its image and the edge weight into it (its g
// is the search's best_g).
struct CodeNode : Node {
  uint32_t image = kNoNode;  ///< Im(Wi) = Reach(code, window) (7.3): its index in the graph's regions
  double step = 0.0;         ///< the edge weight from its parent (0 from the root)
};

// The implicit graph of search nodes and the A* policy over it: each node is created by the
// expansion of its parent (a tree), so a node is pushed once and no item goes stale.
class WindowGraph {
 public:
  using Item = std::pair<double, uint32_t>;  // (f, node)
  using Open = search::DAryHeap<Item, search::First, 4>;
  using Search = search::BestFirst<WindowGraph>;

  WindowGraph(const Engine& engine, const DistanceField& field, const SearchLimits& limits, PlanStats& stats)
      : engine_(engine), field_(field), limits_(limits), stats_(stats) {
    CodeNode& root = nodes_.emplace_back();  // vertex 0: the virtual root (the start point)
    root.window = {engine.start_point()};
    root.crossing = engine.start_point();
  }

  [[nodiscard]] const CodeNode& node(uint32_t v) const { return nodes_[v]; }

  // The nodes of the codes holding the start (children of the root), then their edges relaxed.
  void seed(const std::vector<uint32_t>& start_codes, Search& search) {
    fresh_.clear();
    for (uint32_t c : start_codes) fresh_.push_back(make(c, engine_.start_window(c), Entry::Start, 0));
    search.improve(0, 0.0);
    relax(0, search);
  }

  [[nodiscard]] static uint32_t id(const Item& item) { return item.second; }
  static search::Visit visit(const Item&, Search&) { return search::Visit::Accepted; }
  bool is_goal(const Item& item) {
    const CodeNode& n = nodes_[item.second];
    return engine_.meets_goal(n.code, images_.get(n.image));
  }
  void expand(const Item& item, Search& search) {
    const uint32_t v = item.second;
    fresh_.clear();
    engine_.children(nodes_[v].code, images_.get(nodes_[v].image), scratch_);
    for (Candidate& c : scratch_) {
      const CodeNode& n = nodes_[v];
      const int returns = theta_returns(
          n, [&](uint32_t id) -> const Node* { return id == 0 ? nullptr : &nodes_[id]; }, c.code, c.entry);
      auto& list = by_code_[c.code];
      bool dominated = false;
      // A window inside the image of a stored window of the same code adds no reachable point.
      for (uint32_t other : list) {
        if (contains(images_.get(nodes_[other].image), c.window, 1e-9)) {
          dominated = true;
          break;
        }
      }
      if (dominated) {
        ++stats_.pruned;
        continue;
      }
      // The limits, counted only for windows that would add reachable points.
      if (returns > static_cast<int>(limits_.max_theta_returns)) {
        ++stats_.theta_cut;
        continue;
      }
      if (list.size() >= limits_.max_windows_per_code) {
        ++stats_.capped;
        continue;
      }
      const uint32_t id = make(c.code, std::move(c.window), c.entry, v);
      nodes_[id].theta_returns = returns;
      fresh_.push_back(id);
    }
    relax(v, search);
  }

 private:
  uint32_t make(uint32_t code, Region window, Entry entry, uint32_t parent) {
    CodeNode n;
    n.code = code;
    n.window = std::move(window);
    n.crossing = n.window.size() == 2 ? 0.5 * (n.window[0] + n.window[1]) : centroid(n.window);
    n.image = images_.push_back(engine_.reach_of(code, n.window));
    n.entry = entry;
    n.parent = parent;
    n.step = parent == 0 ? 0.0 : norm(n.crossing - nodes_[parent].crossing);
    const auto id = static_cast<uint32_t>(nodes_.size());
    auto& list = by_code_[code];
    if (list.empty()) ++stats_.codes_visited;
    list.push_back(id);
    nodes_.push_back(std::move(n));
    ++stats_.generated;
    return id;
  }

  // The edges from u to the nodes it just created: g = g(u) + step, f = g + w h (pushed when g
  // drops, as Boost.Graph's relax does).
  void relax(uint32_t u, Search& search) {
    for (uint32_t w : fresh_) {
      CodeNode& n = nodes_[w];
      const double g = search.best_g(u) + n.step;
      if (!search.improve(w, g)) continue;
      n.parent = u;
      search.push({g + limits_.heuristic_weight * field_.at(n.crossing, engine_.info(n.code).rect), w});
    }
  }

  const Engine& engine_;
  const DistanceField& field_;
  SearchLimits limits_;
  PlanStats& stats_;
  NodeStore<CodeNode> nodes_;
  RegionStore images_;  // CodeNode::image
  std::unordered_map<uint32_t, std::vector<uint32_t>> by_code_;
  std::vector<Candidate> scratch_;
  std::vector<uint32_t> fresh_;
};

}  // namespace

PlanResult plan_holonomic(const cspace::Model& model, const cspace::GridFrame& frame, const Pose& start,
                          const Pose& goal, const HolonomicOptions& options) {
  require_finite(start, goal);
  const ModelCache cache(model, frame);
  PlanResult result = plan_holonomic(cache, start, goal, options);
  result.stats.stages.insert(result.stats.stages.begin(), {"cache", cache.build_ms()});
  result.stats.time_ms += cache.build_ms();
  return result;
}

PlanResult plan_holonomic(const ModelCache& cache, const Pose& start, const Pose& goal,
                          const HolonomicOptions& options) {
  require_finite(start, goal);
  const cspace::Model& model = cache.model();
  const cspace::GridFrame& frame = cache.frame();
  PlanResult result;
  result.stats.planner = planner_name(PlannerKind::MvnHolonomic);
  Stopwatch clock(result.stats);
  Engine engine(cache.data(), start, goal, options.check);
  std::vector<uint32_t> start_codes;
  if (finished_by_locate(engine, start, goal, result, start_codes, clock)) return result;
  if (finished_by_components(options.component_split, engine, result, clock)) return result;

  // Heuristic: the distance field of the cells free in some sector toward the goal (octile,
  // 8-connected), out to twice the start's distance (docs/planners.md).
  DistanceField field;
  field.cache = &cache.data();
  field.goal = engine.goal_point();
  field.from = engine.start_point();
  field.fine = true;  // plain A* (weight 1) needs the tighter bound
  field.ensure();
  clock.lap("field");
  WindowGraph graph(engine, field, options.limits, result.stats);
  WindowGraph::Search search(graph, {options.limits.max_expansions, options.limits.stop});
  graph.seed(start_codes, search);
  const auto outcome = search.run();
  result.stats.expanded = search.expanded();
  result.stats.expansions_cut = outcome.stop == search::Stop::MaxExpansions;
  clock.lap("search");
  if (!outcome.goal) {
    report_not_found(result, "the search", outcome.stop == search::Stop::Time, options.limits);
    clock.total();
    return result;
  }
  std::vector<const Node*> chain;
  for (uint32_t v = outcome.goal->second; v != 0; v = graph.node(v).parent) chain.push_back(&graph.node(v));
  std::reverse(chain.begin(), chain.end());
  finish(engine, chain, Drawing::Waypoints, model, frame, options.check, options.smooth, false, result, clock);
  if (result.solved()) result.stats.method = "codes";  // 7.1: A* over CONFIG codes
  clock.total();
  return result;
}

}  // namespace mvnplan::planners
