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
#include <queue>
#include <vector>

#include "common.hpp"
#include "mvnplan/mvn/create.hpp"
#include "mvnplan/mvn/tree.hpp"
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
  const cspace::Model& model = cache.model();
  const cspace::GridFrame& frame = cache.frame();
  PlanResult result;
  PlanStats& stats = result.stats;
  stats.planner = planner_name(PlannerKind::Mvn);
  Stopwatch clock(stats);
  Engine engine(data, start, goal, options.check);
  std::vector<uint32_t> start_codes;
  if (auto early = locate(engine, start, goal, result, start_codes)) {
    clock.lap("locate");
    clock.total();
    return result;  // (filled by locate; the laps above are in it)
  }
  clock.lap("locate");

  // The heuristic of both stages: the distance field of the cells free in some sector toward
  // the goal (octile, 8-connected), out to twice the start's distance; computed when a stage
  // needs it (the turn-point layer after a few hundred expansions, the window search always).
  DistanceField field;
  field.cache = &data;
  field.goal = engine.goal_point();
  field.from = engine.start_point();

  // The turn-point layer (an acceleration; the window search below decides completeness).
  if (options.turn_points) {
    TurnLayerOptions to;
    to.radius = options.turn_radius;
    to.rotation_weight = options.rotation_weight;
    to.turn_cost = options.turn_cost;
    to.heuristic_weight = options.limits.heuristic_weight;
    to.stop = options.limits.stop;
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
        if (poses && check_path_on_model(model, frame, *poses, options.check)) {
          result.poses = std::move(*poses);
          stats.smoothed = pts == &straight ? changes : 0;
          break;
        }
      }
      if (!result.poses.empty()) {
        result.status = PlanStatus::Solved;
        stats.method = "turn-points";
        measure_path(result.poses, stats);
        clock.lap("turn-points");
        clock.total();
        return result;
      }
    }
    clock.lap("turn-points");
    if (!options.windows) {
      // "turn-points": the layer alone proves nothing when it finds no path.
      result.status = layer_timed_out ? PlanStatus::Timeout : PlanStatus::Incomplete;
      stats.limit = layer_timed_out ? "time" : "turn_points";
      result.message = layer_timed_out ? "timeout: the time limit ended the turn-point layer"
                                       : "incomplete: the turn-point layer found no path (it drives only between points "
                                         "where every heading is free, so it proves nothing)";
      clock.total();
      return result;
    }
  }
  if (options.component_split) {
    if (auto split = split_components(engine, result)) {
      clock.lap("components");
      clock.total();
      return result;  // (filled by split_components)
    }
    clock.lap("components");
  }

  const V2 pg = engine.goal_point();
  // h*(i): the length of the shortest 8-connected chain of cells free in some sector from the
  // crossing point's cell to the goal's (the distance field above).
  field.ensure();
  clock.lap("field");
  auto h_of = [&](uint32_t code, V2 p) { return field.at(p, engine.info(code).rect); };
  const double lambda = options.rotation_weight;
  const double tau = options.turn_cost;
  const double hw = options.limits.heuristic_weight;
  NodeStore nodes;  // (references stay valid while it grows)
  // The image codes, stored inside the cell codes (7.3). A code's stored windows are also kept
  // in a list (slots.head(code), Node::next_in_code); while a code holds at most kListed windows the
  // list is what "i ∈ C ∪ O" consults (the same answer: the tree only narrows the candidates
  // down to the images meeting MVN[i]); beyond that, its images go into the tree and the tree
  // answers.
  constexpr uint32_t kListed = 8;
  mvn::MvnTree images(model.space);
  CodeSlots slots;  // per code met: windows stored, the list's head
  using Item = std::pair<double, uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  std::vector<mvn::Code> codes, image_codes;
  std::vector<uint32_t> seen, near;
  const ModelIndex& idx = data.index();

  auto crossing_of = [](const Region& w) { return w.size() == 2 ? 0.5 * (w[0] + w[1]) : centroid(w); };
  // Im(Wi) of a stored node, computed on first use (7.3): when the node is expanded, when a
  // window of its code is offered or stored, or when its code's images go into the tree. Most
  // codes the search meets get one window that is never expanded, so most images never are.
  RegionStore images_of;  // Node::image
  auto image_of = [&](uint32_t id) -> const Region& {
    Node& n = nodes[id];
    if (n.image == kNoNode) n.image = images_of.push_back(engine.reach_of(n.code, n.window));
    return images_of.get(n.image);
  };
  auto insert_image = [&](uint32_t id) {
    const Node& n = nodes[id];
    region_codes(model.space, model.codes[n.code], engine.info(n.code), image_of(id), image_codes);
    for (const mvn::Code& c : image_codes) images.insert(c, id);
    stats.image_codes += image_codes.size();
  };
  // The stored nodes of `code` whose images may hold `region` (ids, sorted, unique).
  auto stored_meeting = [&](uint32_t code, const Region& region) {
    seen.clear();
    if (slots.count(code) <= kListed) {
      for (uint32_t v = slots.head(code); v != kNoNode; v = nodes[v].next_in_code) seen.push_back(v);
    } else {
      region_codes(model.space, model.codes[code], engine.info(code), region, codes);
      for (const mvn::Code& c : codes) {
        images.for_each_intersecting(c, [&](const mvn::Code&, mvn::MvnTree::Value v) { seen.push_back(v); });
      }
    }
    std::sort(seen.begin(), seen.end());
    seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
  };
  auto store = [&](Node&& n) {  // (by reference: a Node is large)
    const auto id = static_cast<uint32_t>(nodes.size());
    // Open nodes of the same code whose windows lie in the new image are redundant now (the
    // image is needed here only when the code holds such a node).
    bool open_in_code = false;
    for (uint32_t v = slots.head(n.code); v != kNoNode && !open_in_code; v = nodes[v].next_in_code) {
      open_in_code = !nodes[v].closed && !nodes[v].superseded;
    }
    if (open_in_code) {
      n.image = images_of.push_back(engine.reach_of(n.code, n.window));
      const Region& image = images_of.get(n.image);
      stored_meeting(n.code, image);
      for (uint32_t other : seen) {
        Node& o = nodes[other];
        if (o.code == n.code && !o.closed && !o.superseded && contains(image, o.window, 1e-9))
          o.superseded = true;
      }
    }
    const uint32_t code = n.code;
    CodeSlots::Slot& slot = slots.at(code);
    n.next_in_code = slot.head;
    slot.head = id;
    const uint32_t stored = ++slot.count;
    open.push({n.f, id});
    nodes.push_back(std::move(n));
    ++stats.generated;
    if (stored == 1) ++stats.codes_visited;
    if (stored == kListed + 1) {
      for (uint32_t v = slots.head(code); v != kNoNode; v = nodes[v].next_in_code) insert_image(v);
    } else if (stored > kListed + 1) {
      insert_image(id);
    }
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
    s.f = hw * h_of(c, s.crossing);
    s.in_dir = cspace::GridFrame::wrap(start.theta);
    s.anchor = s.crossing;
    s.cone = intersect_arcs({engine.info(c).arc}, {Arc{s.in_dir, 0.0}});
    s.entry = Entry::Start;
    store(std::move(s));
  }
  // "C = {∅}; /* Initialize a Closed list C including no element */" (Node::closed)
  std::optional<uint32_t> success;
  bool timed_out = false;
  std::vector<Candidate> children;
  // "WHILE O ≠ ∅ DO"
  while (!open.empty()) {
    // "Choose a MVN n from O such the F*(n) is minimum;"
    const auto [f, n_id] = open.top();
    open.pop();
    if (nodes[n_id].closed || nodes[n_id].superseded || f != nodes[n_id].f) continue;  // stale entry
    ++stats.expanded;
    // "IF G ∩ n THEN Return(Success)": the goal configuration lies in n' and its image holds it.
    if (engine.meets_goal(nodes[n_id].code, image_of(n_id))) {
      success = n_id;
      break;
    }
    if (stats.expanded >= options.limits.max_expansions) {
      stats.expansions_cut = true;
      break;
    }
    if ((stats.expanded & 63) == 1 && options.limits.stop.reached()) {
      timed_out = true;
      break;
    }
    // "ELSE { Put n in C;"
    nodes[n_id].closed = true;
    // "FOR Each neighbour n' of n DO": n' is the code the window n enters (nodes[n_id].code).
    // "FOR Each neighbour m of n' DO { Compute the Image window Im(n'); Compute the codes
    //  MVN[Im(n')];" -- Engine::children: Im(n') met with the output window toward each m.
    const uint32_t via = nodes[n_id].code;
    engine.children(via, image_of(n_id), children);
    // "FOR each Code i of MVN[Im(n')] DO { f(i) = g*(n) + cost(n, i) + h*(i);
    //  IF i ∉ (C ∪ O) THEN { Add i to O with f*(i) = f; Attach a pointer from i to n; }
    //  ELSE IF f(i) < f*(i) DO { f*(i) = f(i); Modify the pointer toward n;
    //  IF i ∈ C THEN put it in O; Erase i from C; }"
    // i is in C ∪ O when a stored image of the same code holds its window (the image tree
    // finds the stored image codes meeting MVN[i]): every point of i is reachable through
    // that node already. A stored window equal to i takes the better f.
    // `theta_limited`: the theta-return limit drops i unless a stored image holds it (counted
    // only then: a dominated window loses nothing).
    auto offer = [&](Node&& i, bool theta_limited) {
      if (slots.count(i.code) > 0) {
        stored_meeting(i.code, i.window);
        for (uint32_t other : seen) {
          Node& o = nodes[other];
          if (o.code != i.code || !contains(image_of(other), i.window, 1e-9)) continue;
          if (!o.superseded && i.entry == o.entry && contains(i.window, o.window, 1e-9) &&
              contains(o.window, i.window, 1e-9) && i.f < o.f - 1e-9 && i.g < o.g - 1e-9) {
            o.g = i.g;
            o.f = i.f;
            o.parent = n_id;
            o.anchor = i.anchor;
            o.cone = std::move(i.cone);
            o.jump_heading = i.jump_heading;
            o.goal_turn = i.goal_turn;
            if (o.closed) ++stats.reopened;
            o.closed = false;
            open.push({o.f, other});
          } else {
            ++stats.pruned;
          }
          return;
        }
      }
      if (theta_limited) {
        ++stats.theta_cut;
        return;
      }
      if (slots.count(i.code) >= options.limits.max_windows_per_code) {
        ++stats.capped;
        return;
      }
      store(std::move(i));
    };
    const Arcs via_arc{engine.info(via).arc};
    for (Candidate& cand : children) {
      const Node& n = nodes[n_id];
      const int returns =
          theta_returns(n, [&](uint32_t id) -> const Node* { return &nodes[id]; }, cand.code, cand.entry);
      const CodeInfo& to = engine.info(cand.code);
      // cost(n, i), evaluated at the crossing points (window middles): their distance, plus
      // turn_cost + rotation_weight x the angle wherever the straight line from the last turn
      // can no longer cross the windows with a heading every code crossed allows (the turn
      // the straight drawing will make there; a THETA window is a turn unless the line's
      // headings reach the new sectors).
      const V2 cp = crossing_of(cand.window);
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
      Node i;
      i.code = cand.code;
      i.parent = n_id;
      i.window = std::move(cand.window);
      i.crossing = cp;
      i.g = n.g + norm(cp - n.crossing) + turn;
      i.f = i.g + hw * h_of(i.code, cp);
      i.anchor = anchor;
      i.cone = std::move(cone);
      i.entry = cand.entry;
      i.theta_returns = returns;
      offer(std::move(i), returns > static_cast<int>(options.limits.max_theta_returns));
    }
    // Jumps (an acceleration; docs/planners.md): in a full-rotation code the robot can reach the
    // centre and turn there to any heading, so a strict straight drive from the centre to a
    // turn point (the centre of another full-rotation code) or into the goal is a move too.
    if (options.jumps && engine.info(via).full(data.sectors())) {
      const Arcs n_cone = nodes[n_id].cone;  // (nodes grows below)
      const V2 n_crossing = nodes[n_id].crossing;
      const double n_g = nodes[n_id].g;
      const Rect& r = engine.info(via).rect;
      const double cx = idx.x_of(0.5 * (r.x0 + r.x1)), cy = idx.y_of(0.5 * (r.y0 + r.y1));
      const V2 c = cell_point(idx, cx, cy);
      const double g0 = n_g + norm(c - n_crossing);
      auto jump_cost = [&](double phi) {
        const Arcs line{Arc{phi, 0.0}};
        return intersect_arcs(n_cone, line).empty() ? tau + lambda * arc_gap(n_cone, line) : 0.0;
      };
      auto jump_node = [&](uint32_t code, V2 p, double wx, double wy, double phi, Entry entry) {
        Node i;
        i.code = code;
        i.parent = n_id;
        i.window = {p};
        i.crossing = p;
        i.g = g0 + norm(p - c) + jump_cost(phi);
        i.f = i.g + hw * h_of(code, p);
        i.anchor = c;
        i.cone = {Arc{phi, 0.0}};
        i.entry = entry;
        i.jump_heading = phi;
        i.world = {wx, wy};
        return i;
      };
      const double phi_goal = std::atan2(goal.y - cy, goal.x - cx);
      if (data.strict_drive(c, pg, phi_goal)) {
        if (const auto t = strict_turn(data, pg, phi_goal, goal.theta)) {
          for (uint32_t gc : engine.goal_codes()) {
            Node i = jump_node(gc, pg, goal.x, goal.y, phi_goal, Entry::JumpGoal);
            i.goal_turn = *t;
            i.g += std::abs(*t) > 0 ? tau + lambda * std::abs(*t) : 0.0;
            i.f = i.g;
            offer(std::move(i), false);
            break;
          }
        }
      }
      data.turn_points_near(c, options.turn_radius, near);
      for (uint32_t t : near) {
        const TurnPoint& tp = data.turn_points()[t];
        if (tp.code == via) continue;
        const double phi = std::atan2(tp.y - cy, tp.x - cx);
        if (!data.strict_drive(c, tp.p, phi)) continue;
        offer(jump_node(tp.code, tp.p, tp.x, tp.y, phi, Entry::Jump), false);
      }
    }
  }
  clock.lap("search");
  // "Return(NO SOLUTION);"
  if (!success) {
    report_not_found(result, "the window search", timed_out, options.limits);
    clock.total();
    return result;
  }
  std::vector<const Node*> chain;
  for (uint32_t v = *success; v != kNoNode && chain.size() <= nodes.size(); v = nodes[v].parent) {
    chain.push_back(&nodes[v]);
  }
  std::reverse(chain.begin(), chain.end());
  finish(engine, chain, Drawing::Straight, model, frame, options.check, options.smooth, result, clock);
  if (result.solved()) stats.method = "windows";
  clock.total();
  return result;
}

}  // namespace mvnplan::planners
