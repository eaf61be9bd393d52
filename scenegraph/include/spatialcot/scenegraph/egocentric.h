// Egocentric perception for navigation: one organized RGB-D cloud of a robot's camera -> the floor
// plane, the navigable floor and the obstacles in view, the visible objects (with category and
// position), the floor regions (rooms) and the doors in view, all in the world frame W of the
// camera's pose X_WC (the robot's odometry). The tabletop analogue is builder.h.
//
// Pipeline (docs/scenegraph.md, "Egocentric perception and the navigation map"): every
// `pixel_stride`-th pixel within `max_range_m` -> W -> floor plane by seeded RANSAC on the points
// about the camera mount's height below the camera, planes within max_floor_tilt_deg of level
// (the lowest well-supported one; fallback: the level plane camera_height_m below the camera) ->
// per pixel: floor, wall, door, above the robot, or an obstacle (in the height band
// [obstacle_min_height_m, robot_height_m] above the floor) -> objects: labels mode, one per object
// instance label; geometric mode, pixel-grid Euclidean clusters of the obstacle points that are not
// walls (walls: vertical planar patches reaching wall_min_top_m), each named by the majority
// category of its labels -> regions by floor instance label -> doors by door-frame label.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "spatialcot/core/camera.h"
#include "spatialcot/core/geometry.h"
#include "spatialcot/core/image.h"
#include "spatialcot/core/scene_graph.h"
#include "spatialcot/core/status.h"

namespace spatialcot::scenegraph {

/// What a pixel of the view shows (EgocentricView::pixel_class).
enum class PixelClass : uint8_t {
  /// No valid point, beyond max_range_m, below the floor, or not sampled (pixel_stride).
  kNone = 0,
  /// Navigable floor (within floor_tolerance_m of the floor plane).
  kFloor,
  /// An obstacle point (in the robot's height band) that belongs to no ViewObject.
  kObstacle,
  /// A point of a ViewObject (in or out of the height band).
  kObject,
  /// A wall (labels: the "wall" category; geometry: a tall vertical planar patch).
  kWall,
  /// A door frame ("door frame" label).
  kDoor,
  /// Above the robot's height and no object's (ceilings, the top of walls), or between the floor
  /// band and the obstacle band: neither floor nor obstacle.
  kOther,
};

/// Settings. Lengths in metres, angles in degrees. Validate() throws std::invalid_argument naming
/// the bad field.
struct EgocentricOptions {
  // --- sampling ---
  /// Every pixel_stride-th pixel of every pixel_stride-th row is used (1 = all); each sample
  /// counts for pixel_stride^2 pixels in every pixel count below.
  int pixel_stride = 2;
  /// Points farther than this from the camera are ignored (Habitat's ObjectNav depth: 5 m).
  double max_range_m = 5.0;

  // --- floor plane ---
  /// The robot's camera mount: the optical centre stands camera_height_m above the floor (the
  /// ObjectNav agent: 0.88 m), known to within camera_height_tolerance_m (wheels, a bump). RANSAC
  /// candidates are the samples that far below the camera, and the plane found must pass under
  /// the camera that far down: a bed top or the foot of a wall close in front is not the floor.
  double camera_height_m = 0.88;
  double camera_height_tolerance_m = 0.1;
  /// A plane whose normal is more than this from +z_W is not a floor.
  double max_floor_tilt_deg = 10.0;
  /// Candidates also lie on a locally near-horizontal surface: the normal from the samples
  /// floor_normal_step_samples away (left/right, up/down) within floor_max_local_tilt_deg of
  /// +z_W (leaves out the foot of a wall or a box side filling the view).
  double floor_max_local_tilt_deg = 30.0;
  int floor_normal_step_samples = 2;
  /// The plane's tilt is fitted only when its inliers spread at least this much (standard
  /// deviation across their narrowest horizontal direction); a narrower patch (a sliver of floor
  /// between furniture) does not determine the tilt, and the floor is fitted level through it.
  double floor_min_spread_for_tilt_m = 0.5;
  /// RANSAC inlier band, iterations, sample of candidate points, seed.
  double ransac_distance_m = 0.02;
  int ransac_iterations = 100;
  int ransac_sample_points = 1500;
  uint64_t seed = 1;
  /// Among planes with at least this fraction of the best plane's inliers, the lowest is the
  /// floor (the floor is the lowest horizontal surface).
  double lowest_plane_min_fraction = 0.5;
  /// Fewest inlier samples for a plane found by RANSAC; with fewer, the floor is the level plane
  /// camera_height_m below the camera and EgocentricView::floor_found is false.
  int min_floor_samples = 150;

  // --- classification (heights above the floor plane) ---
  /// Floor points: |height| <= floor_tolerance_m (depth noise on the floor at 5 m is ~1 cm).
  double floor_tolerance_m = 0.04;
  /// Obstacle band: what the robot (Habitat's 0.88 m cylinder) would hit.
  double obstacle_min_height_m = 0.04;
  double robot_height_m = 0.88;
  /// A pixel without a return whose ray meets the floor plane nearer than max_range_m minus
  /// this looks where floor would have answered: there is none (the open outside beyond an
  /// exterior door, a drop). Its floor-plane point joins the obstacle samples, so the map
  /// closes it instead of keeping an unknown frontier that no view can resolve. Negative:
  /// off.
  double missing_floor_margin_m = 0.5;

  // --- segmentation ---
  /// Objects by instance labels (simulated clouds with exact labels), else by geometry.
  bool segment_by_labels = true;
  /// Instance label -> category ("floor", "wall", "ceiling", "door frame", object types), and for
  /// floor instances the region (room type) they belong to (the semantic sensor's region label).
  /// Both may be empty (no labels: nothing is named, one unnamed region).
  std::map<uint32_t, std::string> label_categories;
  std::map<uint32_t, std::string> label_regions;
  /// Objects, regions and doors with fewer (input) pixels are dropped.
  int min_object_pixels = 150;
  int min_region_pixels = 400;
  int min_door_pixels = 60;
  /// Geometric mode: neighbouring samples join a cluster when closer than this plus
  /// cluster_distance_per_m times their range (the spacing of samples grows with range).
  double cluster_distance_m = 0.05;
  double cluster_distance_per_m = 0.02;
  /// Geometric walls: samples whose normal is nearly horizontal (|n_z| < wall_max_normal_z),
  /// 4-connected when their normals differ by less than wall_normal_angle_deg and they are
  /// coplanar within the cluster distance, form a wall patch; a patch of at least
  /// wall_min_pixels is a wall when it reaches wall_min_top_m above the floor (furniture stays
  /// lower); or when it is at least wall_min_width_m wide and reaches wall_min_top_wide_m
  /// (wider and taller than a counter or a sofa's back); or, cut by the image's top edge (a wall
  /// close in front, whose top the camera cannot see), when it is at least wall_min_cut_width_m
  /// wide and rises above the robot (tall furniture close by, cut the same way, is then taken
  /// for a wall: still an obstacle on the map, but not an object).
  double wall_max_normal_z = 0.2;
  double wall_normal_angle_deg = 12.0;
  double wall_min_top_m = 2.05;
  double wall_min_width_m = 1.5;
  double wall_min_top_wide_m = 1.3;
  double wall_min_cut_width_m = 0.6;
  int wall_min_pixels = 800;
  /// Normals: the samples are box-filtered over (2 r + 1)^2 samples (r =
  /// normal_smoothing_samples) against the depth noise (2 mm x depth^2), then differenced
  /// normal_step_samples apart.
  int normal_smoothing_samples = 2;
  int normal_step_samples = 3;

  void Validate() const;
};

/// A visible object.
struct ViewObject {
  /// Category from label_categories (by majority of its pixels' labels in geometric mode); empty
  /// when unknown.
  std::string category;
  /// Its instance label (labels mode) or its pixels' majority label (geometric mode; 0 none).
  uint32_t label = 0;
  /// Mean and axis-aligned bounds of its points in W, metres.
  Vector3 centroid_W = Vector3::Zero();
  Vector3 bbox_min_W = Vector3::Zero();
  Vector3 bbox_max_W = Vector3::Zero();
  /// A visible pixel of it (normalized image coordinates, pixel centre) whose neighbours are its
  /// too, the one nearest the centroid of its pixels: a point to name it by.
  Vector2 image_point_norm = Vector2::Zero();
  /// Input pixels (samples x pixel_stride^2).
  int pixels = 0;
};

/// The floor of one region (room) in view.
struct ViewRegion {
  /// Room type from label_regions; empty when unknown.
  std::string room_type;
  /// The floor instance label (0 when the floor has no label).
  uint32_t label = 0;
  /// A floor pixel of it (normalized), the one nearest the centroid of its floor pixels.
  Vector2 image_point_norm = Vector2::Zero();
  int floor_pixels = 0;
  Vector3 centroid_W = Vector3::Zero();
};

/// A door in view (its frame).
struct ViewDoor {
  uint32_t label = 0;
  /// Mean of the frame's points, W.
  Vector3 centroid_W = Vector3::Zero();
  /// Mean of the frame's points at floor height (the opening's middle), W.
  Vector3 floor_point_W = Vector3::Zero();
  Vector2 image_point_norm = Vector2::Zero();
  int pixels = 0;
};

/// One perceived view, world frame W.
struct EgocentricView {
  /// The floor plane in W (SupportSurface::X_FS is W -> the floor frame; hull_S of the floor
  /// samples).
  SupportSurface floor;
  /// False when RANSAC found no floor and the fallback plane was used.
  bool floor_found = false;
  /// The camera centre, W.
  Vector3 p_WC = Vector3::Zero();
  /// Floor-plane points (x, y) of the floor samples and of the obstacle samples (every sample in
  /// the obstacle band that is not floor: walls, doors, objects and the rest; in labels mode never
  /// a floor- or ceiling-labelled one), W, metres. floor_region is parallel to floor_xy_W: the
  /// floor instance label of each floor sample (0 none). obstacle_xy_W also holds the missing-floor
  /// points (missing_floor_margin_m).
  std::vector<Vector2> floor_xy_W;
  std::vector<uint32_t> floor_region;
  std::vector<Vector2> obstacle_xy_W;
  std::vector<ViewObject> objects;
  std::vector<ViewRegion> regions;
  std::vector<ViewDoor> doors;
  /// Per input pixel (row-major width x height) a PixelClass; samples' classes are copied to the
  /// pixel_stride x pixel_stride block they stand for.
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixel_class;
  /// Number of samples used (valid, within range).
  int n_samples = 0;
  /// The objects came from instance labels (EgocentricOptions::segment_by_labels), so their
  /// labels identify them across views.
  bool segmented_by_labels = false;

  PixelClass ClassAt(int u, int v) const {
    return static_cast<PixelClass>(pixel_class[size_t(v) * width + u]);
  }
};

/// Perceives one view. `cloud_C` is the organized cloud in the camera frame C (core/camera.h: x
/// right, y down, z forward; label = instance label), `camera` its intrinsics (image size = cloud
/// size) and pose X_WC. Errors (kInvalidArgument): an empty or unorganized cloud, a cloud whose
/// size is not the camera's, a non-finite camera pose; no valid point within range is not an
/// error (an empty view, floor by the fallback).
Result<EgocentricView> PerceiveEgocentric(const PointCloud& cloud_C, const PinholeCamera& camera,
                                          const EgocentricOptions& options);

/// The pixel of class `c` nearest `xy_norm` (normalized image coordinates, pixel centres; e.g. the
/// floor pixel nearest a proposed point that is not on the floor); nullopt when the view has
/// none.
std::optional<Vector2> NearestPixelOfClass(const EgocentricView& view, const Vector2& xy_norm,
                                           PixelClass c);

/// The name of a pixel class ("none", "floor", "obstacle", "object", "wall", "door", "other").
const char* PixelClassName(PixelClass c);

}  // namespace spatialcot::scenegraph
