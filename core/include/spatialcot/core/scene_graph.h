// The scene graph value type: a support surface, the objects on it and their relations. Built from
// point clouds by the scenegraph module (spatialcot/scenegraph/builder.h); read by the reasoners
// (vlm) and the planner. Plain data: no PCL or CGAL types.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "spatialcot/core/geometry.h"
#include "spatialcot/core/io.h"

namespace spatialcot {

/// The support surface (table top or floor) in the cloud's frame F.
struct SupportSurface {
  /// Plane {p : normal.dot(p) + offset = 0}, normal pointing up (towards the objects / sensor).
  Vector3 normal = Vector3::UnitZ();
  double offset = 0.0;
  int n_inliers = 0;
  /// Support frame S in F: origin on the plane, z = normal. Footprints are in S's xy plane.
  Isometry3 X_FS = Isometry3::Identity();
  /// Outline of the support's inlier points in S (convex hull, CCW).
  Polygon2 hull_S;
};

/// One segmented object.
struct SceneObject {
  int id = 0;
  /// Known category (from instance labels that map to categories), else empty.
  std::string category;
  /// Instance label that dominated the object's points (0 when the cloud has none).
  uint32_t label = 0;
  /// Centroid and axis-aligned bounds in the cloud frame F, metres.
  Vector3 centroid_F = Vector3::Zero();
  Vector3 bbox_min_F = Vector3::Zero();
  Vector3 bbox_max_F = Vector3::Zero();
  /// Oriented footprint in S: centre, extents along its own axes and yaw. Fitted to the edges of
  /// `footprint_S` (FitRectangleToOutline), so it may cut that outline by a few millimetres.
  Pose2 footprint_pose_S;
  Vector2 footprint_size_m = Vector2::Zero();
  /// Convex footprint polygon in S (CCW): the outline of the points seen, noise included.
  Polygon2 footprint_S;
  /// The footprint as a disc, for round objects: the least-squares circle through the outline,
  /// grown to cover it within 4 mm (FitCoveringCircle), S, metres; radius 0 when the outline
  /// has fewer than 3 vertices.
  Vector2 disc_centre_S = Vector2::Zero();
  double disc_radius_m = 0.0;
  /// Lowest and highest point above the support plane.
  double bottom_m = 0.0;
  double height_m = 0.0;
  int n_points = 0;
  /// Mean colour, 0-255.
  Vector3 mean_rgb = Vector3::Zero();
  /// Id of the object this one stands on; nullopt when it stands on the support.
  std::optional<int> on;
};

/// A relation between two objects ("support" as object id -1 for on-the-support relations).
struct SceneRelation {
  int subject = 0;
  /// "on", "supports", "left_of", "right_of", "in_front_of", "behind", "near".
  std::string relation;
  int object = 0;
  /// Centre distance in the support plane for "near", else 0.
  double distance_m = 0.0;
};

/// A region of the floor (a room as far as it has been seen), in the graph's frame F with the
/// floor in F's xy plane (navigation maps: F = the world frame W, z up).
struct SceneRegion {
  int id = 0;
  /// What the region is, e.g. a room type ("Kitchen"); empty when unknown.
  std::string label;
  /// Mean of the region's floor points (cell centres), metres.
  Vector3 centroid_F = Vector3::Zero();
  double area_m2 = 0.0;
  /// Outline in F's xy plane (CCW): the convex hull of the region's cells.
  Polygon2 outline_F;
};

/// A frontier: a cluster of seen free floor next to unseen space, where exploring may continue.
struct SceneFrontier {
  int id = 0;
  /// Mean of the frontier's cells (it may lie off the free floor for a curved frontier).
  Vector3 centroid_F = Vector3::Zero();
  /// A free point of the frontier, the one nearest its centroid: a place to go to.
  Vector3 free_point_F = Vector3::Zero();
  /// Number of frontier cells, and their count times the cell size (its length, roughly).
  int size_cells = 0;
  double size_m = 0.0;
  /// Label (room type) of the region the frontier's cells lie in, by majority; empty if unknown.
  std::string region_label;
};

/// Lookups follow Has/Find (nullptr)/Get (throws std::out_of_range).
struct SceneGraph {
  std::string frame = "camera";
  SupportSurface support;
  /// The floor, when the scene has one apart from the support (navigation: the floor is also
  /// the support; tabletop graphs leave it empty).
  std::optional<SupportSurface> floor;
  /// Floor regions (rooms) and frontiers; empty for tabletop graphs.
  std::vector<SceneRegion> regions;
  std::vector<SceneFrontier> frontiers;
  std::vector<SceneObject> objects;
  std::vector<SceneRelation> relations;
  /// For organized clouds: per input point, the object id, -1 for the support, -2 for nothing.
  /// Row-major width x height; empty for unorganized clouds.
  int width = 0;
  int height = 0;
  std::vector<int> point_object;

  bool Has(int id) const { return Find(id) != nullptr; }
  const SceneObject* Find(int id) const;
  const SceneObject& Get(int id) const;
};

/// A point of the image where `object_id` is seen, for pointing at it: among the object's pixels
/// whose (2 margin_px + 1)^2 neighbourhood all belong to it (a ray through it meets the object,
/// not an edge or what covers it), the one nearest `near_norm`; normalized image coordinates
/// (pixel centres). nullopt when the graph is not organized or the object shows no such pixel.
std::optional<Vector2> VisiblePointOf(const SceneGraph& graph, int object_id,
                                      const Vector2& near_norm, int margin_px = 2);

/// Sets an object's footprint from its outline in S: `footprint_S`, the rectangle fitted to the
/// outline's edges (FitRectangleToOutline of its MinAreaRectangle) and the covering disc
/// (FitCoveringCircle).
void SetFootprint(SceneObject& object, Polygon2 outline_S);
/// SetFootprint with the rectangle and the disc fitted to `edge_S`, points of the object's
/// silhouette in S (where it meets what lies behind or below it, not what hides it): each is
/// off the true edge by its own noise, not by the largest noise of all like the outline's
/// vertices. With fewer than 12 points, as SetFootprint(object, outline_S).
void SetFootprint(SceneObject& object, Polygon2 outline_S, const std::vector<Vector2>& edge_S);

/// The JSON of `spatialcot scenegraph --json` (docs/formats.md).
Json ToJson(const SceneGraph& graph);

}  // namespace spatialcot
