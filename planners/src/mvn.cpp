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
// Here a search node is an input window Wi (exact, a convex set in cell units) of a code C1,
// labelled by the face it entered through (EAST, WEST, NORTH, SOUTH, or THETA for a turn into a
// code of adjacent sectors over the same cells: the paper's codes are 3D, so its neighbours
// include these; its labels name the 2D faces only). Its image Im(Wi) = Reach(C1, Wi), every
// point a straight drive from Wi with a heading of C1 reaches, is computed once and stored in a
// multivalue tree of image codes over the model's space (the cells of C1 the image covers, with
// C1's sectors; value = node id). The tree answers "is i already in C ∪ O?": a candidate window
// lying inside a stored image adds no point the search can reach (docs/planners.md).
//
// With MvnOptions::turn_points (the planners "turn-points" and "turn-points+mvn", not "mvn"),
// plan_mvn first tries the turn-point layer (turns.hpp): straight drives between points of
// codes where every heading is free. It is an acceleration: when it finds nothing the window
// search below runs (unless `windows` is off), and the window search decides.
#include <algorithm>
#include <utility>
#include <vector>

#include "common.hpp"
#include "mvnplan/mvn/create.hpp"
#include "mvnplan/mvn/tree.hpp"
#include "mvnplan/planners/best_first.hpp"
#include "mvnplan/planners/planners.hpp"
#include "smooth.hpp"
#include "turns.hpp"

namespace mvnplan::planners {
namespace {


using namespace detail;

// MVN[R]: the codes of the cells of `code` that a region R (a window or an image) covers: its
// cell bounding box inside the code's rectangle, with the code's sectors (7.3: "stored in the
// MVN tree by set of codes contained in C1"). An image covering the whole rectangle is the
// code itself.
void region_codes(const mvn::Space& space, const mvn::Code& code, const CodeInfo& ci, const Region& region,
                  std::vector<mvn::Code>& out) {
  out.clear();
  auto cell_range = [](double lo, double hi, double min, double max) {
    auto a = static_cast<int64_t>(std::floor(lo)), b = static_cast<int64_t>(std::ceil(hi)) - 1;
    a = std::clamp<int64_t>(a, static_cast<int64_t>(min), static_cast<int64_t>(max) - 1);
    b = std::clamp<int64_t>(b, a, static_cast<int64_t>(max) - 1);
    return std::pair<uint32_t, uint32_t>(static_cast<uint32_t>(a), static_cast<uint32_t>(b));
  };
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (V2 p : region) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  const Rect& r = ci.rect;
  const auto [i0, i1] = cell_range(x0, x1, r.x0, r.x1);
  const auto [j0, j1] = cell_range(y0, y1, r.y0, r.y1);
  if (i0 == code.min(0) && i1 == code.max(0) && j0 == code.min(1) && j1 == code.max(1)) {
    out.push_back(code);
    return;
  }
  mvn::Box box;
  box.lo = {i0, j0, static_cast<uint32_t>(ci.s_lo)};
  box.hi = {i1, j1, static_cast<uint32_t>(ci.s_hi)};
  mvn::append_codes(space, box, out);
}

// The smallest angle between two arc lists (0 when they meet).
double arc_gap(const Arcs& a, const Arcs& b) {
  if (!intersect_arcs(a, b).empty()) return 0.0;
  double best = std::numbers::pi;
  for (const Arc& x : a) {
    for (const Arc& y : b) {
      for (double p : {x.lo, x.hi()}) {
        for (double q : {y.lo, y.hi()}) best = std::min(best, std::abs(wrap_angle(p - q)));
      }
    }
  }
  return best;
}

void validate(const MvnOptions& o) {
  auto finite_nonneg = [](double v) { return v >= 0 && std::isfinite(v); };
  if (!finite_nonneg(o.rotation_weight)) throw std::invalid_argument("planners: rotation_weight must be a finite number >= 0");
  if (!finite_nonneg(o.turn_cost)) throw std::invalid_argument("planners: turn_cost must be a finite number >= 0");
  if (!(o.turn_radius >= 1) || !std::isfinite(o.turn_radius)) {
    throw std::invalid_argument("planners: turn_radius must be a finite number >= 1");
  }
}


// A window node of the search (7.3: an input window Wi of a code C1) with its bookkeeping.
struct WindowNode : Node {
  /// Im(Wi) = Reach(code, window): its index in ImageStore's regions (kNoNode: not computed
  /// yet). Kept out of the node, which is written for every window generated while far fewer
  /// images are needed.
  uint32_t image = kNoNode;
  double g = 0, f = 0;
  /// The turn estimate: the straight line from `anchor` (where the last turn was) can cross
  /// every window since with a heading of `cone` (allowed in every code crossed).
  V2 anchor;
  Arcs cone;
  /// The cost up to `anchor` (its turn included): with MvnOptions::line_cost, g is this plus the
  /// straight line from the anchor, the drive the drawing makes, not the sum over the middles.
  double g_anchor = 0;
  bool superseded = false;          ///< an image stored later holds this window: never expanded
  uint32_t next_in_code = kNoNode;  ///< the node stored before it in the same code
};

// The stored windows and their image codes, stored inside the cell codes (7.3). A code's stored
// windows are also kept in a list (CodeSlots::head, WindowNode::next_in_code); while a code
// holds at most kListed windows the list is what "i ∈ C ∪ O" consults (the same answer: the
// tree only narrows the candidates down to the images meeting MVN[i]); beyond that, its images
// go into the tree and the tree answers.
class ImageStore {
 public:
  ImageStore(const cspace::Model& model, const Engine& engine, PlanStats& stats)
      : model_(model), engine_(engine), stats_(stats), tree_(model.space) {}

  WindowNode& operator[](uint32_t id) { return nodes_[id]; }
  [[nodiscard]] size_t size() const { return nodes_.size(); }
  [[nodiscard]] uint32_t count(uint32_t code) const { return slots_.count(code); }

  // Im(Wi) of a stored node, computed on first use (7.3): when the node is expanded, when a
  // window of its code is offered or stored, or when its code's images go into the tree. Most
  // codes the search meets get one window that is never expanded, so most images never are.
  const Region& image_of(uint32_t id) {
    WindowNode& n = nodes_[id];
    if (n.image == kNoNode) n.image = images_.push_back(engine_.reach_of(n.code, n.window));
    return images_.get(n.image);
  }

  // The stored nodes of `code` whose images may hold `region` (ids, sorted, unique; valid until
  // the next call).
  const std::vector<uint32_t>& meeting(uint32_t code, const Region& region) {
    seen_.clear();
    if (slots_.count(code) <= kListed) {
      for (uint32_t v = slots_.head(code); v != kNoNode; v = nodes_[v].next_in_code) seen_.push_back(v);
    } else {
      region_codes(model_.space, model_.codes[code], engine_.info(code), region, codes_);
      for (const mvn::Code& c : codes_) {
        tree_.for_each_intersecting(c, [&](const mvn::Code&, mvn::MvnTree::Value v) { seen_.push_back(v); });
      }
    }
    std::sort(seen_.begin(), seen_.end());
    seen_.erase(std::unique(seen_.begin(), seen_.end()), seen_.end());
    return seen_;
  }

  // Adds a node (by reference: a WindowNode is large); `closed(id)` tells the closed nodes.
  // Returns its id.
  template <class Closed>
  uint32_t store(WindowNode&& n, const Closed& closed) {
    const auto id = static_cast<uint32_t>(nodes_.size());
    // Open nodes of the same code whose windows lie in the new image are redundant now (the
    // image is needed here only when the code holds such a node).
    bool open_in_code = false;
    for (uint32_t v = slots_.head(n.code); v != kNoNode && !open_in_code; v = nodes_[v].next_in_code) {
      open_in_code = !closed(v) && !nodes_[v].superseded;
    }
    if (open_in_code) {
      n.image = images_.push_back(engine_.reach_of(n.code, n.window));
      const Region& image = images_.get(n.image);
      for (uint32_t other : meeting(n.code, image)) {
        WindowNode& o = nodes_[other];
        if (o.code == n.code && !closed(other) && !o.superseded && contains(image, o.window, 1e-9)) o.superseded = true;
      }
    }
    const uint32_t code = n.code;
    CodeSlots::Slot& slot = slots_.at(code);
    n.next_in_code = slot.head;
    slot.head = id;
    const uint32_t stored = ++slot.count;
    nodes_.push_back(std::move(n));
    ++stats_.generated;
    if (stored == 1) ++stats_.codes_visited;
    if (stored == kListed + 1) {
      for (uint32_t v = slots_.head(code); v != kNoNode; v = nodes_[v].next_in_code) insert_image(v);
    } else if (stored > kListed + 1) {
      insert_image(id);
    }
    return id;
  }

 private:
  static constexpr uint32_t kListed = 8;

  void insert_image(uint32_t id) {
    const WindowNode& n = nodes_[id];
    region_codes(model_.space, model_.codes[n.code], engine_.info(n.code), image_of(id), image_codes_);
    for (const mvn::Code& c : image_codes_) tree_.insert(c, id);
    stats_.image_codes += image_codes_.size();
  }

  const cspace::Model& model_;
  const Engine& engine_;
  PlanStats& stats_;
  NodeStore<WindowNode> nodes_;  // (references stay valid while it grows)
  RegionStore images_;           // WindowNode::image
  mvn::MvnTree tree_;            // the image codes (value: node id)
  CodeSlots slots_;              // per code met: windows stored, the list's head
  std::vector<mvn::Code> codes_, image_codes_;
  std::vector<uint32_t> seen_;
};

// PLANNING(S, G) of 7.3 as a best-first search over window nodes: f = g + w h*, the open list
// of (f, node), the closed list in the search.
class WindowSearch {
 public:
  using Item = std::pair<double, uint32_t>;  // (f, node)
  using Open = search::BinaryHeap<Item>;
  using Search = search::BestFirst<WindowSearch>;

  WindowSearch(const CacheData& data, const Engine& engine, const Pose& goal, const MvnOptions& options,
               const DistanceField& field, ImageStore& nodes, PlanStats& stats)
      : data_(data),
        engine_(engine),
        goal_(goal),
        options_(options),
        field_(field),
        field_guide_penalty_(options.field_guide ? options.field_guide_penalty : 0.0),
        nodes_(nodes),
        stats_(stats) {}

  // "O = {S}; /* Initialize an Open list O with the code S */  Compute f*(S);"
  void seed(const std::vector<uint32_t>& start_codes, double start_theta, Search& search) {
    for (uint32_t c : start_codes) {
      WindowNode s;
      s.code = c;
      s.window = engine_.start_window(c);
      s.crossing = engine_.start_point();
      s.g = 0;
      s.f = options_.limits.heuristic_weight * h(c, s.crossing);
      s.anchor = s.crossing;
      s.g_anchor = 0;
      s.cone = intersect_arcs({engine_.info(c).arc}, {Arc{wrap_angle(start_theta), 0.0}});
      s.entry = Entry::Start;
      store(std::move(s), search);
    }
  }

  [[nodiscard]] static uint32_t id(const Item& item) { return item.second; }
  // "Choose a MVN n from O such the F*(n) is minimum;" (an entry whose node improved since, or
  // whose window a later image holds, is stale).
  search::Visit visit(const Item& item, Search&) {
    const WindowNode& n = nodes_[item.second];
    return n.superseded || item.first != n.f ? search::Visit::Stale : search::Visit::Accepted;
  }
  // "IF G ∩ n THEN Return(Success)": the goal configuration lies in n' and its image holds it.
  bool is_goal(const Item& item) { return engine_.meets_goal(nodes_[item.second].code, nodes_.image_of(item.second)); }
  // "ELSE { Put n in C;" (the search closed it) "FOR Each neighbour n' of n DO": n' is the code
  // the window n enters.
  void expand(const Item& item, Search& search) {
    expand_windows(item.second, search);
    if (options_.jumps && engine_.info(nodes_[item.second].code).full(data_.sectors())) expand_jumps(item.second, search);
  }

 private:
  // h*(i): the length of the shortest 8-connected chain of cells free in some sector from the
  // crossing point's cell to the goal's (the distance field).
  // MvnOptions::field_guide: plus the penalty outside the guide's corridor.
  [[nodiscard]] double h(uint32_t code, V2 p) const {
    const Rect& r = engine_.info(code).rect;
    return field_.at(p, r) + (field_.in_guide(p, r) ? 0.0 : field_guide_penalty_);
  }

  // The crossing point of a candidate window: its middle (a segment; the paper's "x at the face,
  // y at the middle"), the vertex mean of a region. With the guide, a segment whose middle lies
  // outside the corridor takes the point of kCrossingSamples + 1 evenly spaced along it with the
  // least distance from n's crossing point plus weighted heuristic (7.3 leaves it open).
  [[nodiscard]] V2 crossing_of(const Candidate& cand, const WindowNode& n, const Rect& rect) const {
    if (cand.window.size() != 2) return centroid(cand.window);
    const V2 a = cand.window[0], b = cand.window[1];
    const V2 middle = 0.5 * (a + b);
    if (!options_.field_guide || field_.in_guide(middle, rect)) return middle;
    const double hw = options_.limits.heuristic_weight;
    V2 best = middle;
    double best_value = norm(middle - n.crossing) + hw * h(cand.code, middle);
    for (int k = 0; k <= kCrossingSamples; ++k) {
      const V2 q = a + (static_cast<double>(k) / kCrossingSamples) * (b - a);
      const double v = norm(q - n.crossing) + hw * h(cand.code, q);
      if (v < best_value) best_value = v, best = q;
    }
    return best;
  }
  static constexpr int kCrossingSamples = 8;

  void store(WindowNode&& n, Search& search) {
    const double f = n.f;
    const uint32_t id = nodes_.store(std::move(n), [&](uint32_t v) { return search.closed(v); });
    search.push({f, id});
  }

  // "FOR Each neighbour m of n' DO { Compute the Image window Im(n'); Compute the codes
  //  MVN[Im(n')];" -- Engine::children: Im(n') met with the output window toward each m.
  void expand_windows(uint32_t n_id, Search& search) {
    const double lambda = options_.rotation_weight, tau = options_.turn_cost;
    const uint32_t via = nodes_[n_id].code;
    engine_.children(via, nodes_.image_of(n_id), children_);
    const Arcs via_arc{engine_.info(via).arc};
    for (Candidate& cand : children_) {
      const WindowNode& n = nodes_[n_id];
      const int returns =
          theta_returns(n, [&](uint32_t id) -> const Node* { return &nodes_[id]; }, cand.code, cand.entry);
      const CodeInfo& to = engine_.info(cand.code);
      // cost(n, i), evaluated at the crossing points (window middles): their distance, plus
      // turn_cost + rotation_weight x the angle wherever the straight line from the last turn
      // can no longer cross the windows with a heading every code crossed allows (the turn
      // the straight drawing will make there; a THETA window is a turn unless the line's
      // headings reach the new sectors).
      const V2 cp = crossing_of(cand, n, to.rect);
      V2 anchor = n.anchor;
      Arcs cone;
      double turn = 0.0;
      if (cand.entry == Entry::Theta) {
        cone = intersect_arcs(intersect_arcs(n.cone, via_arc), {to.arc});
        if (!cone.empty()) cone = intersect_arcs(cone, {directions_to(cand.window, anchor)});
        if (cone.empty()) {
          turn = tau + lambda * arc_gap(n.cone, {to.arc});
          anchor = cp;
          cone = {to.arc};
        }
      } else {
        cone = intersect_arcs(intersect_arcs(n.cone, via_arc), {directions_to(cand.window, anchor)});
        if (cone.empty()) {
          anchor = n.crossing;
          cone = intersect_arcs(via_arc, {directions_to(cand.window, anchor)});
          if (cone.empty()) cone = via_arc;
          turn = tau + lambda * arc_gap(n.cone, cone);
        }
      }
      WindowNode i;
      i.code = cand.code;
      i.parent = n_id;
      i.window = std::move(cand.window);
      i.crossing = cp;
      i.g = n.g + norm(cp - n.crossing) + turn;
      // line_cost: the length of the straight line the drawing makes from the last turn (any
      // angle through the windows crossed since), no longer than the chain of middles; the turn
      // at the previous crossing point or here starts a new line.
      if (options_.line_cost) {
        if (turn == 0.0) {
          i.g = std::min(i.g, n.g_anchor + norm(cp - n.anchor));
          i.g_anchor = n.g_anchor;
        } else {
          i.g_anchor = cand.entry == Entry::Theta ? i.g : n.g + turn;
        }
      }
      i.f = i.g + options_.limits.heuristic_weight * h(i.code, cp);
      i.anchor = anchor;
      i.cone = std::move(cone);
      i.entry = cand.entry;
      i.theta_returns = returns;
      offer(std::move(i), returns > static_cast<int>(options_.limits.max_theta_returns), search);
    }
  }

  // Jumps (an acceleration; docs/planners.md): in a full-rotation code the robot can reach the
  // centre and turn there to any heading, so a strict straight drive from the centre to a turn
  // point (the centre of another full-rotation code) or into the goal is a move too.
  void expand_jumps(uint32_t n_id, Search& search) {
    const double lambda = options_.rotation_weight, tau = options_.turn_cost, hw = options_.limits.heuristic_weight;
    const ModelIndex& idx = data_.index();
    const V2 pg = engine_.goal_point();
    const uint32_t via = nodes_[n_id].code;
    const Arcs n_cone = nodes_[n_id].cone;  // (nodes grow below)
    const V2 n_crossing = nodes_[n_id].crossing;
    const double n_g = nodes_[n_id].g;
    const Rect& r = engine_.info(via).rect;
    const double cx = idx.x_of(0.5 * (r.x0 + r.x1)), cy = idx.y_of(0.5 * (r.y0 + r.y1));
    const V2 c = cell_point(idx, cx, cy);
    const double g0 = n_g + norm(c - n_crossing);
    auto jump_cost = [&](double phi) {
      const Arcs line{Arc{phi, 0.0}};
      return intersect_arcs(n_cone, line).empty() ? tau + lambda * arc_gap(n_cone, line) : 0.0;
    };
    auto jump_node = [&](uint32_t code, V2 p, double wx, double wy, double phi, Entry entry) {
      WindowNode i;
      i.code = code;
      i.parent = n_id;
      i.window = {p};
      i.crossing = p;
      i.g = g0 + norm(p - c) + jump_cost(phi);
      i.f = i.g + hw * h(code, p);
      i.anchor = c;
      i.g_anchor = g0 + jump_cost(phi);
      i.cone = {Arc{phi, 0.0}};
      i.entry = entry;
      i.jump_heading = phi;
      i.world = {wx, wy};
      return i;
    };
    const double phi_goal = std::atan2(goal_.y - cy, goal_.x - cx);
    if (data_.strict_drive(c, pg, phi_goal)) {
      if (const auto t = strict_turn(data_, pg, phi_goal, goal_.theta)) {
        for (uint32_t gc : engine_.goal_codes()) {
          WindowNode i = jump_node(gc, pg, goal_.x, goal_.y, phi_goal, Entry::JumpGoal);
          i.goal_turn = *t;
          i.g += std::abs(*t) > 0 ? tau + lambda * std::abs(*t) : 0.0;
          i.f = i.g;
          offer(std::move(i), false, search);
          break;
        }
      }
    }
    data_.turn_points_near(c, options_.turn_radius, near_);
    for (uint32_t t : near_) {
      const TurnPoint& tp = data_.turn_points()[t];
      if (tp.code == via) continue;
      const double phi = std::atan2(tp.y - cy, tp.x - cx);
      if (!data_.strict_drive(c, tp.p, phi)) continue;
      offer(jump_node(tp.code, tp.p, tp.x, tp.y, phi, Entry::Jump), false, search);
    }
  }

  // "FOR each Code i of MVN[Im(n')] DO { f(i) = g*(n) + cost(n, i) + h*(i);
  //  IF i ∉ (C ∪ O) THEN { Add i to O with f*(i) = f; Attach a pointer from i to n; }
  //  ELSE IF f(i) < f*(i) DO { f*(i) = f(i); Modify the pointer toward n;
  //  IF i ∈ C THEN put it in O; Erase i from C; }"
  // i is in C ∪ O when a stored image of the same code holds its window (the image tree finds
  // the stored image codes meeting MVN[i]): every point of i is reachable through that node
  // already. A stored window equal to i takes the better f. `theta_limited`: the theta-return
  // limit drops i unless a stored image holds it (counted only then: a dominated window loses
  // nothing).
  void offer(WindowNode&& i, bool theta_limited, Search& search) {
    if (nodes_.count(i.code) > 0) {
      for (uint32_t other : nodes_.meeting(i.code, i.window)) {
        WindowNode& o = nodes_[other];
        if (o.code != i.code || !contains(nodes_.image_of(other), i.window, 1e-9)) continue;
        if (!o.superseded && i.entry == o.entry && contains(i.window, o.window, 1e-9) &&
            contains(o.window, i.window, 1e-9) && i.f < o.f - 1e-9 && i.g < o.g - 1e-9) {
          o.g = i.g;
          o.f = i.f;
          o.parent = i.parent;
          o.anchor = i.anchor;
          o.g_anchor = i.g_anchor;
          o.cone = std::move(i.cone);
          o.jump_heading = i.jump_heading;
          o.goal_turn = i.goal_turn;
          if (search.reopen(other)) ++stats_.reopened;
          search.push({o.f, other});
        } else {
          ++stats_.pruned;
        }
        return;
      }
    }
    if (theta_limited) {
      ++stats_.theta_cut;
      return;
    }
    if (nodes_.count(i.code) >= options_.limits.max_windows_per_code) {
      ++stats_.capped;
      return;
    }
    store(std::move(i), search);
  }

  const CacheData& data_;
  const Engine& engine_;
  const Pose& goal_;
  const MvnOptions& options_;
  const DistanceField& field_;
  const double field_guide_penalty_;  ///< cells: MvnOptions::field_guide_penalty with the field guide, else 0
  ImageStore& nodes_;
  PlanStats& stats_;
  std::vector<Candidate> children_;
  std::vector<uint32_t> near_;
};

// The turn-point layer (turns.hpp; an acceleration, the window search decides completeness).
// True when it finished the query: a path, or ("turn-points") no window search after it.
bool try_turn_points(const ModelCache& cache, const Pose& start, const Pose& goal,
                     const MvnOptions& options, DistanceField& field, PlanResult& result, Stopwatch& clock) {
  const CacheData& data = cache.data();
  PlanStats& stats = result.stats;
  const TurnLayerOptions to{.radius = options.turn_radius,
                            .rotation_weight = options.rotation_weight,
                            .turn_cost = options.turn_cost,
                            .heuristic_weight = options.limits.heuristic_weight,
                            .stop = options.limits.stop};
  TurnLayerStats ts;
  auto stations = plan_turn_points(data, start, goal, to, field, ts);
  stats.turn_layer_expanded = ts.expanded;
  stats.turn_layer_edges = ts.edges_checked;
  const bool layer_timed_out = !stations && options.limits.stop.reached();
  if (stations) {
    std::vector<Station> straight = *stations;
    const size_t changes = options.smooth ? straighten_polyline(data, start, goal, straight) : 0;
    for (const auto* pts : {&straight, &*stations}) {
      if (pts == &*stations && changes == 0) break;
      auto poses = realise_polyline(data, start, goal, *pts);
      if (poses && check_path_on_model(cache.model(), cache.frame(), *poses, options.check)) {
        result.poses = std::move(*poses);
        stats.smoothed = pts == &straight ? changes : 0;
        break;
      }
    }
    if (!result.poses.empty()) {
      result.status = PlanStatus::Solved;
      if (options.shorten) shorten_result(data, cache.model(), cache.frame(), options.check, result);
      stats.method = "turn-points";
      measure_path(result.poses, stats);
      clock.lap("turn-points");
      return true;
    }
  }
  clock.lap("turn-points");
  if (options.windows) return false;
  // "turn-points": the layer alone proves nothing when it finds no path.
  result.status = layer_timed_out ? PlanStatus::Timeout : PlanStatus::Incomplete;
  stats.limit = layer_timed_out ? "time" : "turn_points";
  result.message = layer_timed_out ? "timeout: the time limit ended the turn-point layer"
                                   : "incomplete: the turn-point layer found no path (it drives only between points "
                                     "where every heading is free, so it proves nothing)";
  return true;
}

// The window search's path: the node chain from the goal node back to a start node, drawn with
// one straight line through as many windows as one heading crosses (7.3) and checked.
void draw_path(Engine& engine, ImageStore& nodes, uint32_t goal_node, const ModelCache& cache,
               const MvnOptions& options, PlanResult& result, Stopwatch& clock) {
  std::vector<const Node*> chain;
  for (uint32_t v = goal_node; v != kNoNode && chain.size() <= nodes.size(); v = nodes[v].parent) {
    chain.push_back(&nodes[v]);
  }
  std::reverse(chain.begin(), chain.end());
  finish(engine, chain, Drawing::Straight, cache.model(), cache.frame(), options.check, options.smooth, options.shorten,
         result, clock);
  if (result.solved()) result.stats.method = "windows";
}

}  // namespace

PlanResult plan_mvn(const cspace::Model& model, const cspace::GridFrame& frame, const Pose& start, const Pose& goal,
                    const MvnOptions& options) {
  require_finite(start, goal);
  validate(options);
  const ModelCache cache(model, frame);
  PlanResult result = plan_mvn(cache, start, goal, options);
  result.stats.stages.insert(result.stats.stages.begin(), {"cache", cache.build_ms()});
  result.stats.time_ms += cache.build_ms();
  return result;
}

PlanResult plan_mvn(const ModelCache& cache, const Pose& start, const Pose& goal, const MvnOptions& options) {
  require_finite(start, goal);
  validate(options);
  const CacheData& data = cache.data();
  PlanResult result;
  PlanStats& stats = result.stats;
  stats.planner = planner_name(PlannerKind::Mvn);
  Stopwatch clock(stats);
  Engine engine(data, start, goal, options.check);
  std::vector<uint32_t> start_codes;
  if (finished_by_locate(engine, start, goal, result, start_codes, clock)) return result;

  // The heuristic of both stages: the distance field of the cells free in some sector toward
  // the goal (octile, 8-connected), out to twice the start's distance; computed when a stage
  // needs it (the turn-point layer after a few hundred expansions, the window search always).
  DistanceField field;
  field.cache = &data;
  field.goal = engine.goal_point();
  field.from = engine.start_point();
  if (options.turn_points && try_turn_points(cache, start, goal, options, field, result, clock)) {
    clock.total();
    return result;
  }
  if (finished_by_components(options.component_split, engine, result, clock)) return result;
  field.ensure();
  clock.lap("field");
  if (options.field_guide) {
    const int block = data.field_block();
    const double cells = std::max(options.field_guide_radius,
                                  options.field_guide_diameters * options.robot_diameter_m / cache.frame().resolution);
    const auto radius = static_cast<int>(std::ceil(cells / block));
    stats.field_guide_steps = field.make_guide(engine.start_point(), radius);
    stats.field_guide_radius = radius * block;
    clock.lap("field-guide");
  }

  // PLANNING(S, G), S = the image codes holding the source configuration; "C = {∅};" (the
  // search's closed set). "WHILE O ≠ ∅ DO" ... "Return(NO SOLUTION);"
  ImageStore nodes(cache.model(), engine, stats);
  WindowSearch policy(data, engine, goal, options, field, nodes, stats);
  WindowSearch::Search search(policy, {options.limits.max_expansions, options.limits.stop});
  policy.seed(start_codes, start.theta, search);
  const auto outcome = search.run();
  stats.expanded = search.expanded();
  stats.expansions_cut = outcome.stop == search::Stop::MaxExpansions;
  clock.lap("search");
  if (!outcome.goal) {
    report_not_found(result, "the window search", outcome.stop == search::Stop::Time, options.limits);
    clock.total();
    return result;
  }
  draw_path(engine, nodes, outcome.goal->second, cache, options, result, clock);
  clock.total();
  return result;
}

}  // namespace mvnplan::planners
