// Local refinement near tight spots (docs/narrow_passages.md).
//
// A conservative model at one resolution can lose a passage the robot fits through with a few
// centimetres to spare: the reference point may lie anywhere in its cell and the heading
// anywhere in its sector. Dyadic codes allow finer cells and sectors where they are needed
// instead of everywhere. When the base model has no path, plan_refined:
//   1. plans a guide path in an optimistic model (the footprint shrunk by what the base model's
//      cells and sectors can cost); no guide path: no path;
//   2. marks the stretches of the guide path the base model does not hold (the tight spots);
//   3. around each, builds a model of a window only, with cells 2^-l as wide and 2^l times the
//      sectors (l = 1, then up to `levels`), and crosses the window in it from an entry pose
//      before the stretch to an exit pose after it (both free in the base model);
//   4. joins the start, the windows and the goal in the base model;
//   5. when no window crosses a tight spot, closes that corridor in the optimistic model and
//      goes back to 1 for another guide path (at most max_guides), so a passage the first
//      guide missed is tried too; the optimistic model running out of paths ends it.
// Every piece passes the model check of the model it was planned in, and every model is
// conservative for the whole map (a window model's robot may not leave the window's grid), so
// the joined path is collision-free exactly as an unrefined one is. The refinement only adds
// paths: a query the base model solves is answered by the base model alone.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "mvnplan/cspace/from_geometry.hpp"
#include "mvnplan/planners/planners.hpp"

namespace mvnplan::planners {

struct RefineOptions {
  /// Finest level tried in a window: cells 2^-levels of the base size, sectors 2^levels times
  /// as many (at most 256 sectors). 0 turns the refinement off.
  int levels = 2;
  /// Room around a contact, beyond the robot's reach (the largest distance from the reference
  /// point to a footprint vertex), in metres.
  double margin_m = 0.3;
  /// Tight spots (windows) along the guide path at most.
  int max_links = 8;
  /// Guide paths (corridors) tried at most: when a tight spot of one is crossed by no window,
  /// the corridor is closed there in the guide model and the next guide path is planned.
  int max_guides = 8;  /// Prepared refinement (an acceleration; prepare_refinement below): the catalog planners
  /// make it once per workspace, at model build, and the queries use it. 0: every window model
  /// is built when a query needs it.
  bool prepare = true;
  /// Window models prepared at most.
  int max_prepared = 24;
};

/// One window a refined path crosses.
struct RefineWindow {
  geometry::Bounds bounds;
  double resolution = 0;
  int sectors = 0;
  int level = 0;
  std::size_t codes = 0;   ///< CONFIG codes of the window's model
  double build_ms = 0;     ///< its model build (0 when prepared)
  bool prepared = false;   ///< the model was made by prepare_refinement
  Pose entry, exit;        ///< where the path enters and leaves the fine model
};

struct RefinedPlan {
  PlanResult result;  ///< the joined path; stats summed over the pieces, method "refined"
  std::vector<RefineWindow> windows;  ///< empty when the base model answered
  std::size_t windows_tried = 0;      ///< window models built (including those that failed)
  std::size_t links = 0;              ///< tight spots found along the last guide path
  std::size_t guides = 0;             ///< guide paths planned (one per corridor tried)
  std::vector<geometry::Vec2> spots;  ///< tight spots no window crossed (world, metres)
  /// Searches across a prepared window ended by their expansion limit (10,000; a window is then
  /// built for the query as without preparation).
  std::size_t prepared_searches_cut = 0;
  /// Prepared crossings the path uses (0 when it was refined along a guide path).
  std::size_t links_used = 0;
  /// The first guide search ended with the optimistic model's open list exhausted: no path in
  /// the optimistic model (the footprint shrunk by the base model's cell and sector losses).
  bool proven_no_path = false;
  std::string message;                ///< why the refinement gave up, when it did
};

/// A window model made before any query (prepare_refinement).
struct PreparedWindow {
  geometry::Bounds bounds;
  int level = 0;
  std::shared_ptr<const cspace::BuiltModel> built;
  std::shared_ptr<const ModelCache> cache;
  double build_ms = 0;
  bool crossed = false;  ///< the guide path that found it crossed it in this model
};

/// A crossing prepared in a window model: from a pose of one base component to a pose of
/// another (both free in the base model), the path between them planned in the window.
struct PreparedLink {
  uint32_t from_component = 0, to_component = 0;  ///< base model components (its voxel graph)
  Pose from, to;
  std::vector<Pose> poses;  ///< from .. to, checked on the window's model
  double length_m = 0;      ///< of `poses`
  std::size_t window = 0;   ///< index into PreparedRefinement::windows
};

/// What the refinement can make once per model, for every query: the guide model (the
/// optimistic one of step 1, with its cache) and window models at the tight spots that join
/// the base model's components. The tight spots are found by step 2 itself, along guide paths
/// from a pose of the largest component of the base model (its 6-connected voxel graph) to a
/// pose of each other component holding at least `min_component_m2` of reference points; each
/// spot gets a window as a query would (entered a robot's reach before it) grown by up to
/// `kPreparedMargin` (at most max_side_cells base cells wide), at level 1, and at the next levels while the guide path does not cross
/// it. A query first tries to join its start and goal through the prepared crossings (links);
/// else, along its guide path, a window that lies inside a prepared one of its level uses that
/// model instead of building one (RefineWindow::prepared); others are built as without
/// preparation. Nothing is
/// made when the base model has one such component only (a query then refines rarely).
struct PreparedRefinement {
  /// Metres added around a query's window (half or none when the side limit needs it).
  static constexpr double kPreparedMargin = 0.8;
  static constexpr double min_component_m2 = 0.25;  ///< smaller components are not joined
  /// Windows wider than this many base cells (a level-1 grid of 256 cells) are left to the
  /// queries (a long stretch: the guide path along walls the base model keeps it from).
  static constexpr int max_side_cells = 128;
  std::shared_ptr<const cspace::BuiltModel> guide;  ///< null when nothing was prepared
  std::shared_ptr<const ModelCache> guide_cache;
  double shrink_m = 0;       ///< what the guide footprint was shrunk by
  bool optimistic = false;   ///< shrunk by the whole erosion (the guide model proves no-paths)
  std::vector<PreparedWindow> windows;
  /// The crossings of the windows that crossed, each way where the reversed poses are free: a
  /// query whose start and goal components they join is answered by base pieces to and from
  /// them (RefinedPlan::links_used) before any guide path.
  std::vector<PreparedLink> links;
  std::size_t components = 0;  ///< base components holding at least min_component_m2
  std::size_t guides = 0;      ///< guide paths planned between them
  int levels = 0;              ///< RefineOptions::levels it was made for
  double guide_ms = 0;         ///< the guide model and its cache
  double prepare_ms = 0;       ///< all of it
  std::string message;         ///< what ended the preparation early (max_prepared), if anything
};

/// Makes the PreparedRefinement of `base` (RefineOptions::levels, margin_m, max_links,
/// max_prepared apply; `options` are the planner's, for the guide searches).
[[nodiscard]] PreparedRefinement prepare_refinement(const geometry::Map& map, const geometry::Robot& robot,
                                                    const cspace::BuiltModel& base,
                                                    const cspace::ModelOptions& base_options,
                                                    const ModelCache& base_cache, const MvnOptions& options = {},
                                                    const RefineOptions& refine = {});

/// Plans with plan_mvn on `base`; on NoPath, refines as above (RefineOptions::levels > 0).
/// `base_options` are the options `base` was built with (construction, max side). `prepared`
/// (optional, made by prepare_refinement for this base model and map) replaces the guide
/// model's build and the window models it holds.
[[nodiscard]] RefinedPlan plan_refined(const geometry::Map& map, const geometry::Robot& robot,
                                       const cspace::BuiltModel& base, const cspace::ModelOptions& base_options,
                                       const ModelCache& base_cache, const Pose& start, const Pose& goal,
                                       const MvnOptions& options = {}, const RefineOptions& refine = {},
                                       const PreparedRefinement* prepared = nullptr);

}  // namespace mvnplan::planners
