// From an observation to what the planner reasons over: the cloud in the table frame, the scene
// graph, and a perceived TabletopScene (footprints estimated from points) for the solvers.
#pragma once

#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "spatialcot/core/camera.h"
#include "spatialcot/core/footprint.h"
#include "spatialcot/core/image.h"
#include "spatialcot/core/scene_graph.h"
#include "spatialcot/core/status.h"
#include "spatialcot/core/tabletop.h"

namespace spatialcot::sim {
struct Observation;
}  // namespace spatialcot::sim

namespace spatialcot::planner {

/// How the scene graph is segmented from the simulated cloud.
enum class Perception {
  kLabels,  // instance labels of the simulated sensor (oracle segmentation), geometry from points
  kGeometric,  // the geometric pipeline, labels used only for categories
};

/// Every Perception, in the order of the enum.
inline constexpr Perception kPerceptions[] = {Perception::kLabels, Perception::kGeometric};

/// The perception's name on command lines, in JSON and in reports: "labels" or "geometric".
inline std::string PerceptionName(Perception perception) {
  return perception == Perception::kLabels ? "labels" : "geometric";
}

/// The perception of that name; kInvalidArgument naming the known ones otherwise.
inline Result<Perception> ParsePerception(const std::string& name) {
  for (const Perception p : kPerceptions) {
    if (PerceptionName(p) == name) return p;
  }
  return InvalidArgumentError("perception '" + name + "' is unknown (labels or geometric)");
}

/// The names of every Perception (for a command line's choices).
inline std::vector<std::string> PerceptionNames() {
  std::vector<std::string> names;
  for (const Perception p : kPerceptions) names.push_back(PerceptionName(p));
  return names;
}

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

/// Geometric segmentation cuts one object into parts (a noisy flat top creased by its noisy
/// normals, a mouse split at its ridge), and a part is smaller than its object. Objects on one
/// support stand apart, and one standing on another is higher by its own height: two segments
/// whose footprints touch (at most `touch_m` apart: parts cut at a crease lie a pixel apart) or
/// overlap, with tops within `top_tolerance_m` (the noise of two measured tops), are parts of one
/// object, merged into the larger part (outline hull, heights, points, pixels). Thin objects
/// touching at one height merge too (a phone on a napkin): the merged object covers both, which
/// keeps placements clear of either. Not for instance labels, which are exact.
void MergeFragments(SceneGraph& graph, double top_tolerance_m = 0.008, double touch_m = 0.003);

/// What a view says of where an object was remembered: whether its top face would be seen
/// through. The top face is sampled (a grid over its footprint, eroded by 1 cm, at its top
/// height) and each sample projected into the view; where the view's point at that pixel lies
/// lower than the sample by more than `see_through_m` (at most half the object's own height),
/// the ray passed through the place where the object's top would be, so it is not there.
/// Samples in front of which something stands (covered, or behind a taller object) and samples
/// outside the image or without a return say nothing.
struct ViewCheck {
  int samples_in_view = 0;
  int seen_through = 0;
  /// Whether the view contradicts the object: at least `min_samples` samples in view and at least
  /// `min_fraction` of them seen through.
  bool Contradicts(int min_samples = 3, double min_fraction = 0.5) const {
    return samples_in_view >= min_samples && seen_through >= min_fraction * samples_in_view;
  }
};
ViewCheck CheckAgainstView(const SceneObject& remembered, const PointCloud& cloud_T,
                           const PinholeCamera& camera, double see_through_m = 0.008);

/// What the loop keeps of the last observation: its graph's objects, and for each whether its
/// footprint is a whole view (nothing stood on it, or it kept a footprint seen so).
struct PerceptionMemory {
  std::vector<SceneObject> objects;
  std::vector<bool> whole;
  /// Views averaged into each object's box sides and disc radius (FuseFootprints); empty = 1.
  std::vector<int> views;
  /// Whether the robot placed the object since it was last seen (NoteMove); empty = none.
  std::vector<bool> placed;
  /// The last observation's cloud in the table frame (organized), for checks against the data.
  PointCloud cloud_T;
};

/// What the view's cloud shows where a move is to end (TargetInCloud).
struct CloudTarget {
  /// Height of the surface the object is put on: 0 for the table, else the median height of the
  /// support's pixels.
  double base_z_m = 0.0;
  /// Height and place (table frame) seen at the end pixel (5 x 5 means): where the world's end
  /// ray meets what it shows; NaN when it shows none.
  double end_z_m = 0.0;
  Vector2 end_xy_m = Vector2::Zero();
  /// The lowest height of the 3 x 3 pixels about the end pixel (no averaging): a gap the ray
  /// may fall through.
  double end_min_z_m = 0.0;
  /// Points inside the target footprint, and those of them standing more than the threshold
  /// above the surface the object is put on (none of the moved object's own).
  int points = 0;
  int above = 0;
};

/// Reads the cloud (`memory.cloud_T`, with `graph` the scene graph of the same view) at a move's
/// target, with heights averaged over 5 x 5 pixels (depth noise is drawn per pixel): the surface
/// it is put on (the table, or the graph object `support_id`: the median height of its pixels),
/// the height at the end pixel `end_norm` (normalized image coordinates of `camera`), and the
/// points inside `footprint` at `pose` (table frame) and those more than `above_m` above that
/// surface, leaving out the pixels of the moved object `moved_id` and points within 1 cm of its
/// current footprint `moved_footprint` at `moved_pose`.
CloudTarget TargetInCloud(const PointCloud& cloud_T, const SceneGraph& graph,
                          const PinholeCamera& camera, const Vector2& end_norm,
                          const Footprint& footprint, const Pose2& pose,
                          std::optional<int> support_id, int moved_id,
                          const Footprint& moved_footprint, const Pose2& moved_pose,
                          double above_m = 0.006);

/// Object permanence: the table changes only by the robot's own moves, so an object seen before
/// that is not seen again is still there unless the view contradicts it. Each object of
/// `memory` (the last graph) is matched one to one with an object seen now (same category; top
/// within the category's stacking step, under half its smallest height and at most 12 mm, or
/// 25 mm for an object the robot placed, whose top is predicted; centre within 5 cm or
/// footprints overlapping by more than 1 cm; nearest first), so that a plate put on an equal
/// plate is not taken for the plate below it. Each one left over is added back (new id, no
/// pixels) unless CheckAgainstView(`cloud_T`, `camera`) contradicts it: it is covered (a plate
/// under an equal plate, a napkin under a plate), behind a taller object or out of the image. An
/// object whose bottom is at its top (within 1 cm) and that covers its footprint centre stands on
/// it (unless it stands on something else already). A stack stays a stack: an object that stood
/// on another (or that the robot put there, NoteMove) stands on it while both are there, unless
/// the view puts it on something. Call before CompleteStacking.
void RecallHidden(SceneGraph& graph, const PerceptionMemory& memory, const PointCloud& cloud_T,
                  const PinholeCamera& camera);

/// Perception of one observation: the cloud in the table frame (the robot knows where its table
/// is; what lies more than 3 cm below the top, the floor, is dropped), the scene graph, then what
/// `memory` (the last observation's objects) saw and is now hidden (RecallHidden), the stacking
/// completed, covered objects keeping the footprints they showed when seen whole, and the sizes
/// of objects that stay where they are averaged over the views. Updates `memory`.
Result<SceneGraph> Perceive(const sim::Observation& obs, Perception perception,
                            PerceptionMemory* memory);

/// The robot moved the remembered object `object_id` (an id of `memory.objects`): it now stands
/// with its footprint centre at `to_T` (its outline turned by the change of yaw from `from_T`),
/// its bottom at `bottom_m` and its top at `top_m`, on the remembered object `on_id` (nullopt:
/// the table), so that the next view matches it there, does not take it for what it covers and
/// keeps it standing on its support (RecallHidden). Its view is no longer whole (nor averaged).
/// No-op when the id is unknown.
void NoteMove(PerceptionMemory& memory, int object_id, const Pose2& from_T, const Pose2& to_T,
              double bottom_m, double top_m, std::optional<int> on_id = std::nullopt);

/// Footprint permanence: an object that something stands on shows only part of itself, and
/// CompleteStacking grows it to cover what stands on it, which overestimates it when that
/// overhangs or sits off-centre. Each such object of `graph` that `previous` saw whole at the
/// same place (same category, top within 1 cm, centre within 5 cm and inside the grown
/// footprint; nearest first, each remembered object used once) takes the footprint seen then,
/// when no other object of `graph` explains that view better (nearer top, then centre): a cover
/// seen whole before is the cover again, not what is under it.
/// A view is a lower bound of the object's top (what stood in front may have cut the whole view
/// remembered), so the footprint taken is the union of that view with `seen[i]`, the object as
/// the view shows it now: `graph`'s objects before CompleteStacking grew them, in `graph`'s
/// order (an object whose id differs keeps the remembered footprint alone).
/// Call after CompleteStacking. Returns, per object of `graph`, whether its footprint is now a
/// whole view.
std::vector<bool> RecallCoveredFootprints(SceneGraph& graph, const std::vector<SceneObject>& seen,
                                          const PerceptionMemory& previous);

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
/// Whether a planning-scene object is one of those zones (not a real object): the one test of it.
inline bool IsHiddenZone(const TableObject& object) {
  return object.category == kHiddenZoneCategory;
}

/// PerceivedScene with what the view cannot see marked occupied, for planning placements: an
/// object standing on a support on the table hides the support's extent behind it (from the
/// camera, at X_WC in the table frame) as far back as its shadow on the support's top reaches, so
/// a support seen only in front of a tall object on it may go on there. Each such zone (the hull
/// of the cover's footprint and its shadow, as a box as high as the support's top) is a
/// table-level object "hidden_<cover id>" of category kHiddenZoneCategory that nothing may be
/// placed into; the zone goes when the cover is taken off. An object seen smaller than the
/// smallest of its category (sim::FindCategory; by 5 mm) is partly hidden: its extent there
/// becomes the category's largest, about the seen centre. An object seen with another outline
/// than its category's (a part of a plate is no disc; a segment of a fork may be turned any way)
/// becomes the disc that covers the category's largest at any yaw. An object on the table whose
/// bottom is clearly raised (15 mm or more) with nothing seen under it stands on something
/// unseen: a zone "under_<id>" covers its footprint and its shadow from its bottom on the table,
/// as high as its bottom. An object on the table seen in part (behind a taller one, at the
/// image's edge) may extend wherever the view shows nothing within its category's largest
/// extent of what is seen: a zone "unseen_<id>" covers that (tabletop::UnseenExtentZones).
/// Errors as PerceivedScene.
Result<TabletopScene> PlanningScene(const SceneGraph& graph, const PinholeCamera& camera);

}  // namespace spatialcot::planner
