// Paper section 7.1: "The multivalue tree (MCT) is used as a research tree. The A* algorithm
// allows to determine the sequence of MVN from a MVN including the source configuration to the
// MVN including the goal configuration."
//
// Boost.Graph's A* (astar_search_no_init_tree) runs on an implicit graph whose vertices are the
// search nodes (code, window) of engine.hpp, created when A* first asks for a vertex's out-edges:
// one per face-adjacent code (MvnTree::neighbours, theta wrapping) that the window's image
// reaches. A virtual root joins the codes holding the start configuration. Edge weight: the
// distance between crossing points (window middles); heuristic: straight-line distance from the
// crossing point to the goal. The corridor is then drawn as in 7.1's holonomic reading: at every
// window the robot stops, turns toward the next crossing point (the reachable point of the next
// window nearest to it), and drives.
#include <boost/graph/astar_search.hpp>
#include <boost/graph/graph_traits.hpp>
#include <boost/property_map/property_map.hpp>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include "common.hpp"
#include "mvnplan/planners/planners.hpp"

namespace mvnplan::planners::detail {

/// The implicit graph of search nodes.
class WindowGraph {
 public:
  using Edge = std::pair<uint32_t, uint32_t>;

  WindowGraph(const Engine& engine, const SearchLimits& limits, PlanStats& stats)
      : engine_(engine), limits_(limits), stats_(stats) {
    nodes_.emplace_back();  // vertex 0: the virtual root (the start point)
    nodes_[0].window = {engine.start_point()};
    nodes_[0].crossing = engine.start_point();
    edges_.emplace_back();
    ready_.push_back(true);
  }

  void add_start(uint32_t code) {
    const uint32_t id = make(code, engine_.start_window(code), Entry::Start, 0);
    edges_[0].push_back({0, id});
  }

  const std::vector<Edge>& out(uint32_t v) {
    if (!ready_[v]) expand(v);
    return edges_[v];
  }
  [[nodiscard]] const Node& node(uint32_t v) const { return nodes_[v]; }
  /// Im(Wi) of vertex v (7.3; empty for the virtual root).
  [[nodiscard]] const Region& image(uint32_t v) const { return images_.get(nodes_[v].image); }
  Node& node(uint32_t v) { return nodes_[v]; }
  [[nodiscard]] double step(uint32_t v) const { return steps_[v]; }
  [[nodiscard]] size_t size() const { return nodes_.size(); }
  /// The distance field toward the goal at the crossing point (straight line until computed).
  [[nodiscard]] double h(uint32_t v) const {
    return field_ == nullptr ? norm(nodes_[v].crossing - engine_.goal_point())
                             : field_->at(nodes_[v].crossing, engine_.info(nodes_[v].code).rect);
  }
  void set_field(const DistanceField* field) { field_ = field; }

 private:
  uint32_t make(uint32_t code, Region window, Entry entry, uint32_t parent) {
    Node n;
    n.code = code;
    n.window = std::move(window);
    n.crossing = n.window.size() == 2 ? 0.5 * (n.window[0] + n.window[1]) : centroid(n.window);
    n.image = images_.push_back(engine_.reach_of(code, n.window));
    n.entry = entry;
    n.parent = parent;
    n.g = std::numeric_limits<double>::infinity();
    n.f = n.g;
    const auto id = static_cast<uint32_t>(nodes_.size());
    steps_.resize(id + 1, 0.0);
    steps_[id] = parent == 0 ? 0.0 : norm(n.crossing - nodes_[parent].crossing);
    auto& list = by_code_[code];
    if (list.empty()) ++stats_.codes_visited;
    list.push_back(id);
    nodes_.push_back(std::move(n));
    edges_.emplace_back();
    ready_.push_back(false);
    ++stats_.generated;
    return id;
  }

  void expand(uint32_t v) {
    ready_[v] = true;
    engine_.children(nodes_[v].code, image(v), scratch_);
    for (Candidate& c : scratch_) {
      const Node& n = nodes_[v];
      const int returns = theta_returns(
          n, [&](uint32_t id) -> const Node* { return id == 0 ? nullptr : &nodes_[id]; }, c.code, c.entry);
      auto& list = by_code_[c.code];
      bool dominated = false;
      // A window inside the image of a stored window of the same code adds no reachable point.
      for (uint32_t other : list) {
        if (contains(image(other), c.window, 1e-9)) {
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
      edges_[v].push_back({v, id});
    }
  }

  const Engine& engine_;
  SearchLimits limits_;
  PlanStats& stats_;
  NodeStore nodes_;
  RegionStore images_;  // Node::image
  std::vector<double> steps_{0.0};
  std::vector<std::vector<Edge>> edges_;
  std::vector<bool> ready_;
  std::unordered_map<uint32_t, std::vector<uint32_t>> by_code_;
  std::vector<Candidate> scratch_;
  const DistanceField* field_ = nullptr;
};

// Boost.Graph free functions (found by argument-dependent lookup).
inline std::pair<std::vector<WindowGraph::Edge>::const_iterator, std::vector<WindowGraph::Edge>::const_iterator>
out_edges(uint32_t v, const WindowGraph& g) {
  const auto& e = const_cast<WindowGraph&>(g).out(v);
  return {e.begin(), e.end()};
}
inline uint32_t source(const WindowGraph::Edge& e, const WindowGraph&) { return e.first; }
inline uint32_t target(const WindowGraph::Edge& e, const WindowGraph&) { return e.second; }
inline size_t out_degree(uint32_t v, const WindowGraph& g) { return const_cast<WindowGraph&>(g).out(v).size(); }

// Property maps over the node table (which grows while A* runs, hence no iterator maps).
struct DistanceMap {
  WindowGraph* g;
};
struct RankMap {
  WindowGraph* g;
};
struct ParentMap {
  WindowGraph* g;
};
struct WeightMap {
  const WindowGraph* g;
};
inline double get(const DistanceMap& m, uint32_t v) { return m.g->node(v).g; }
inline void put(const DistanceMap& m, uint32_t v, double d) { m.g->node(v).g = d; }
inline double get(const RankMap& m, uint32_t v) { return m.g->node(v).f; }
inline void put(const RankMap& m, uint32_t v, double d) { m.g->node(v).f = d; }
inline uint32_t get(const ParentMap& m, uint32_t v) { return m.g->node(v).parent; }
inline void put(const ParentMap& m, uint32_t v, uint32_t p) { m.g->node(v).parent = p; }
inline double get(const WeightMap& m, const WindowGraph::Edge& e) { return m.g->step(e.second); }

}  // namespace mvnplan::planners::detail

namespace boost {
template <>
struct graph_traits<mvnplan::planners::detail::WindowGraph> {
  using vertex_descriptor = uint32_t;
  using edge_descriptor = mvnplan::planners::detail::WindowGraph::Edge;
  using out_edge_iterator = std::vector<edge_descriptor>::const_iterator;
  using directed_category = directed_tag;
  using edge_parallel_category = allow_parallel_edge_tag;
  struct traversal_category : incidence_graph_tag {};
  using degree_size_type = size_t;
  using vertices_size_type = size_t;
  using edges_size_type = size_t;
  static vertex_descriptor null_vertex() { return 0xFFFFFFFFu; }
};
template <>
struct property_traits<mvnplan::planners::detail::DistanceMap> {
  using key_type = uint32_t;
  using value_type = double;
  using reference = double;
  using category = read_write_property_map_tag;
};
template <>
struct property_traits<mvnplan::planners::detail::RankMap> : property_traits<mvnplan::planners::detail::DistanceMap> {
};
template <>
struct property_traits<mvnplan::planners::detail::ParentMap> {
  using key_type = uint32_t;
  using value_type = uint32_t;
  using reference = uint32_t;
  using category = read_write_property_map_tag;
};
template <>
struct property_traits<mvnplan::planners::detail::WeightMap> {
  using key_type = mvnplan::planners::detail::WindowGraph::Edge;
  using value_type = double;
  using reference = double;
  using category = readable_property_map_tag;
};
}  // namespace boost

namespace mvnplan::planners {
namespace {

using namespace detail;

struct Found {
  uint32_t vertex;
};
struct OutOfBudget {};
struct OutOfTime {};

class Heuristic : public boost::astar_heuristic<WindowGraph, double> {
 public:
  Heuristic(const WindowGraph& g, double weight) : g_(&g), weight_(weight) {}
  double operator()(uint32_t v) const { return v == 0 ? 0.0 : weight_ * g_->h(v); }

 private:
  const WindowGraph* g_;
  double weight_;
};

class GoalVisitor : public boost::default_astar_visitor {
 public:
  GoalVisitor(Engine& engine, WindowGraph& graph, const SearchLimits& limits, PlanStats& stats)
      : engine_(&engine), graph_(&graph), limits_(limits), stats_(&stats) {}
  void examine_vertex(uint32_t v, const WindowGraph&) {
    if (v == 0) return;
    ++stats_->expanded;
    const Node& n = graph_->node(v);
    if (engine_->meets_goal(n.code, graph_->image(v))) throw Found{v};
    if (stats_->expanded >= limits_.max_expansions) throw OutOfBudget{};
    if ((stats_->expanded & 63) == 1 && limits_.stop.reached()) throw OutOfTime{};
  }

 private:
  Engine* engine_;
  WindowGraph* graph_;
  SearchLimits limits_;
  PlanStats* stats_;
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
  if (auto early = locate(engine, start, goal, result, start_codes)) {
    clock.lap("locate");
    clock.total();
    return result;  // (filled by locate; the laps above are in it)
  }
  clock.lap("locate");
  if (options.component_split) {
    if (auto split = split_components(engine, result)) {
      clock.lap("components");
      clock.total();
      return result;  // (filled by split_components)
    }
    clock.lap("components");
  }

  // Heuristic: the distance field of the cells free in some sector toward the goal (octile,
  // 8-connected), out to twice the start's distance (docs/planners.md).
  DistanceField field;
  field.cache = &cache.data();
  field.goal = engine.goal_point();
  field.from = engine.start_point();
  field.fine = true;  // plain A* (weight 1) needs the tighter bound
  field.ensure();
  clock.lap("field");
  WindowGraph graph(engine, options.limits, result.stats);
  graph.set_field(&field);
  for (uint32_t c : start_codes) graph.add_start(c);
  graph.node(0).g = 0;
  graph.node(0).f = 0;
  std::optional<uint32_t> found;
  bool timed_out = false;
  try {
    boost::astar_search_no_init_tree(graph, uint32_t{0}, Heuristic(graph, options.limits.heuristic_weight),
                                     GoalVisitor(engine, graph, options.limits, result.stats), ParentMap{&graph},
                                     RankMap{&graph}, DistanceMap{&graph}, WeightMap{&graph}, std::less<double>(),
                                     std::plus<double>(), std::numeric_limits<double>::infinity(), 0.0);
  } catch (const Found& f) {
    found = f.vertex;
  } catch (const OutOfBudget&) {
    result.stats.expansions_cut = true;
  } catch (const OutOfTime&) {
    timed_out = true;
  }
  clock.lap("search");
  if (!found) {
    report_not_found(result, "the search", timed_out, options.limits);
    clock.total();
    return result;
  }
  std::vector<const Node*> chain;
  for (uint32_t v = *found; v != 0; v = graph.node(v).parent) chain.push_back(&graph.node(v));
  std::reverse(chain.begin(), chain.end());
  finish(engine, chain, Drawing::Waypoints, model, frame, options.check, options.smooth, result, clock);
  if (result.solved()) result.stats.method = "codes";  // 7.1: A* over CONFIG codes
  clock.total();
  return result;
}

}  // namespace mvnplan::planners
