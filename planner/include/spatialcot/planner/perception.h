// From an observation to what the planner reasons over: the cloud in the table frame, the scene
// graph, and a perceived TabletopScene (footprints estimated from points) for the solvers.
#pragma once

#include <limits>
#include <map>
#include <string>
#include <vector>

#include "spatialcot/core/camera.h"
#include "spatialcot/core/image.h"
#include "spatialcot/core/scene_graph.h"
#include "spatialcot/core/status.h"
#include "spatialcot/core/tabletop.h"

namespace spatialcot::planner {

/// Expresses every valid point of `cloud_C` (camera frame) in the frame T of X_TC. Points lower
/// than min_z_T (e.g. the floor below a table whose top is z = 0 in T) become invalid (NaN), so
/// the support found is the table, not the floor.
PointCloud TransformCloud(const PointCloud& cloud_C, const Isometry3& X_TC,
                          double min_z_T = -std::numeric_limits<double>::infinity());

/// A convex CCW polygon with every edge moved inwards by `d` metres (clipped by the inward
/// half-planes, so never reaching outside it); the polygon itself when it would vanish.
Polygon2 ErodeConvex(const Polygon2& polygon, double d);

/// Re-derives the graph's stacking from footprints, robust to noisy bottoms and thin objects:
/// objects on one support never overlap, so an object whose footprint overlaps (by more than
/// 1 cm, or covers the centre of) lower objects stands on the highest of them (overriding the
/// builder); one clearly raised (bottom >= 15 mm) and touching (within 1 cm) an object whose top
/// is at its bottom stands on it (a support partly hidden under it shows only a sliver); else
/// the builder's support stays. Never closes a cycle; `on` / `supports` relations follow. A
/// support's footprint then grows to the hull of its own and of the footprints of what stands on
/// it (what covers it hides its extent).
void CompleteStacking(SceneGraph& graph);

/// Object permanence: every object of the `previous` observation's graph that is not seen again
/// (no object of its category within 5 cm or overlapping its old footprint) while an object whose
/// bottom is at its top (within 1 cm) now covers its footprint centre is added back (new id, no
/// pixels), and the covering object stands on it (unless it stands on something else already). Call
/// before CompleteStacking.
void RecallHidden(SceneGraph& graph, const std::vector<SceneObject>& previous);

/// What the loop keeps of the last observation: its graph's objects, and for each whether its
/// footprint is a whole view (nothing stood on it, or it kept a footprint seen so).
struct PerceptionMemory {
  std::vector<SceneObject> objects;
  std::vector<bool> whole;
  /// Views averaged into each object's box sides and disc radius (FuseFootprints); empty = 1.
  std::vector<int> views;
};

/// Footprint permanence: an object that something stands on shows only part of itself, and
/// CompleteStacking grows it to cover what stands on it, which overestimates it when that
/// overhangs or sits off-centre. Each such object of `graph` that `previous` saw whole at the
/// same place (same category, top within 1 cm, centre within 5 cm and inside the grown
/// footprint; nearest first, each remembered object used once) takes the footprint seen then,
/// when no other object of `graph` explains that view better (nearer top, then centre): a cover
/// seen whole before is the cover again, not what is under it.
/// Call after CompleteStacking. Returns, per object of `graph`, whether its footprint is now a
/// whole view.
std::vector<bool> RecallCoveredFootprints(SceneGraph& graph, const PerceptionMemory& previous);

/// Footprint averaging: depth noise is drawn anew in each view, so an object that stays where it
/// is gets steadier sizes from several views. Each object of `graph` seen whole (`whole[i]`, and
/// nothing stands on it) that `previous` saw whole at the same place (same category, footprint
/// centre within 1 cm, top within 5 mm, box axes within 0.15 rad, sides matched across a quarter
/// turn) takes the mean, over at most `max_views` views, of its box sides and disc radius; its
/// outline and centre stay as seen now. Returns, per object of `graph`, the views averaged.
std::vector<int> FuseFootprints(SceneGraph& graph, const std::vector<bool>& whole,
                                const PerceptionMemory& previous, int max_views = 8);

/// The scene graph object id as a perceived-scene object id: 7 -> "o7".
std::string PerceivedId(int scene_object_id);

/// A TabletopScene estimated from a scene graph whose support frame is the table frame: the
/// table outline from the support hull; each object's footprint: a disc when the hull is round
/// (area close to pi/4 of its enclosing box, and the disc to its farthest vertex smaller than
/// that box), sized by the graph's fitted disc (`disc_radius_m`, unless larger than that farthest
/// vertex), else the graph's fitted oriented box; its own height (top minus bottom; for a stacked
/// object its top minus its support's top) and its support. kFailedPrecondition when the graph
/// has no support outline.
Result<TabletopScene> PerceivedScene(const SceneGraph& graph);

/// Category of the zones PlanningScene adds.
inline constexpr const char* kHiddenZoneCategory = "hidden";

/// PerceivedScene with what the view cannot see marked occupied, for planning placements: an
/// object standing on a support on the table hides the support's extent behind it (from the
/// camera, at X_WC in the table frame) as far back as its shadow on the support's top reaches, so
/// a support seen only in front of a tall object on it may go on there. Each such zone (the hull
/// of the cover's footprint and its shadow, as a box as high as the support's top) is a
/// table-level object "hidden_<cover id>" of category kHiddenZoneCategory that nothing may be
/// placed into; the zone goes when the cover is taken off. An object seen smaller than the
/// smallest of its category (sim::FindCategory; by 5 mm) is partly hidden: its extent there
/// becomes the category's largest, about the seen centre. Errors as PerceivedScene.
Result<TabletopScene> PlanningScene(const SceneGraph& graph, const PinholeCamera& camera);

}  // namespace spatialcot::planner
