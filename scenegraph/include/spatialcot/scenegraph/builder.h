// Point cloud -> SceneGraph: the support plane, the objects on it and their relations.
//
// Pipeline (docs/scenegraph.md): valid points -> support plane by seeded RANSAC on a subsample,
// refined by least squares on all inliers -> points above the plane and over the support's hull
// -> segmentation into objects (organized clouds: pixel-grid connected components that do not
// cross depth jumps or concave creases; unorganized: voxel down-sampling and the same rules on a
// radius-neighbour graph; or the instance labels when `segment_by_labels`) -> merging of small
// fragments into their nearest object -> splitting of stacked objects at horizontal support
// surfaces -> per-object geometry in F and S -> relations.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "spatialcot/core/geometry.h"
#include "spatialcot/core/image.h"
#include "spatialcot/core/scene_graph.h"
#include "spatialcot/core/status.h"

namespace spatialcot::scenegraph {

/// Builder settings. All lengths in metres, angles in degrees. Validate() throws
/// std::invalid_argument on inconsistent values.
struct BuilderOptions {
  // --- support plane ---
  /// Max point-to-plane distance of a support inlier.
  double plane_distance_threshold_m = 0.01;
  /// RANSAC iterations and the number of points it samples from the cloud.
  int ransac_iterations = 300;
  int ransac_sample_points = 4000;
  /// Fewest inliers (fraction of the valid points) for a plane to count as a support.
  double min_support_fraction = 0.05;
  /// When up_hint_F is set: the support normal must lie within this angle of it.
  double max_normal_angle_to_up_deg = 35.0;
  uint64_t seed = 1;

  // --- object points ---
  /// Object points lie between these heights above the support plane.
  double min_object_height_m = 0.012;
  double max_object_height_m = 1.0;
  /// Object points must project inside the support hull grown by this margin.
  double support_hull_margin_m = 0.03;

  // --- segmentation ---
  /// Neighbours are connected when closer than this base distance plus `distance_per_m` times
  /// their range from the viewpoint (depth-dependent sensor spacing).
  double cluster_distance_m = 0.006;
  double cluster_distance_per_m = 0.008;
  /// Points on a concave crease whose normals differ by more than this are boundaries
  /// (separates touching objects); <= 0 disables the crease test.
  double concave_angle_deg = 35.0;
  /// Organized clouds are segmented on every `organized_stride`-th pixel of every
  /// `organized_stride`-th row; each input pixel then takes its cell's object when close (1 =
  /// full resolution).
  int organized_stride = 2;
  /// Radius, in working pixels (after the stride), of the organized normal estimate and of the
  /// crease test.
  int normal_radius_px = 2;
  /// Voxel size for unorganized clouds (0 = none).
  double voxel_size_m = 0.004;
  /// Segments with fewer (input) points are grown into a touching object or dropped.
  int min_object_points = 300;
  /// Segments with fewer points than this join the nearest larger segment when within
  /// fragment_merge_distance_m (handles cut off at a crease, veils at depth edges).
  int fragment_max_points = 1200;
  double fragment_merge_distance_m = 0.02;
  /// Stacked objects: split at a horizontal surface at least this high above the support with at
  /// least `min_stack_surface_points` points (< 0 disables stacking splits).
  double min_stack_surface_height_m = 0.03;
  int min_stack_surface_points = 150;
  /// Angle between a horizontal-surface normal and the support normal.
  double horizontal_surface_angle_deg = 15.0;

  // --- labels (oracle mode) and categories ---
  /// Segment by the instance labels instead of geometry (simulated clouds with exact labels).
  /// The plane is still found geometrically, but the labels, not the heights, decide what is an
  /// object: every label that is not a support label (below) and has at least
  /// min(min_object_points, 20) valid points is one object with all its points, however thin it
  /// is (a napkin or a plate lying flat inside the plane band). min_object_height_m,
  /// organized_stride (always 1 here) and the segmentation options then do not decide
  /// membership, nor does plane_distance_threshold_m except through the automatic support-label
  /// test on a labelled table (below). Label 0 is "none" and never an object.
  bool segment_by_labels = false;
  /// segment_by_labels: the labels of the support (mOSD: 1..9). Empty (default) = found from
  /// the cloud: when at least half of the support inliers carry label 0, the support is
  /// unlabelled (simulated clouds: 0 = table or nothing) and every non-zero label is an object;
  /// otherwise (the table is labelled, mOSD) a label of which more than half of the points are
  /// support inliers is the support's. Set it to make thin objects on a labelled table objects.
  std::vector<uint32_t> support_labels;
  std::map<uint32_t, std::string> label_categories;

  /// Organized clouds: radius in pixels of the median filter of ranges (along the rays from
  /// viewpoint_F, within each object, over pixel pairs symmetric about each point) applied
  /// before footprints are measured; 0 = off. Not applied when viewpoint_F lies on the support
  /// plane (no sensor position known).
  int footprint_depth_filter_px = 2;
  /// Organized clouds: an object's top (height_m, the 99th percentile of its heights) is lowered
  /// by this many sigmas of the height noise of the support beside it (measured from the support
  /// points below the plane), never below the median height: on a flat top the 99th percentile
  /// stands 2.326 sigmas above the surface (a napkin at the far end of a simulated table read
  /// 1-2 cm tall); 2.326 undoes that. 0 (the default) = the plain 99th percentile: with 2.326
  /// the labels-perception loop lost 9 and 5 of 240 episodes at sigma 0 / 0.05 (6 seeds x 40,
  /// 2026-12-22; docs/planner.md, "Geometric perception"), and the geometric one gained 1-2 of
  /// 144, within the noise.
  double top_noise_sigmas = 0.0;

  // --- relations ---
  /// Sensor position in the cloud frame F (orients the normal, defines left/right/front/behind).
  Vector3 viewpoint_F = Vector3::Zero();
  /// Optional "up" direction in F: restricts and orients the support normal.
  std::optional<Vector3> up_hint_F;
  /// "near" when footprints are closer than this (edge to edge).
  double near_distance_m = 0.10;
  /// left/right/front/behind only when centres differ by more than this along that axis.
  double direction_margin_m = 0.02;

  /// Also fill SceneGraph::point_object for unorganized clouds (width = n, height = 1), needed to
  /// score them.
  bool assign_points_unorganized = false;

  void Validate() const;
};

/// CPU time of the calling thread per step of a build, in milliseconds (for profiling; sums
/// to about BuildSummary::cpu_ms).
struct BuildStepTimes {
  double work_ms = 0.0;       // working points (stride / voxels, unorganized neighbours)
  double plane_ms = 0.0;      // support plane, heights, support hull
  double normals_ms = 0.0;    // object candidates, normals
  double segment_ms = 0.0;    // creases, components, growth, fragment merging, stacking splits
  double objects_ms = 0.0;    // per-object geometry: point assignment, footprints, heights
  double relations_ms = 0.0;  // on / directions / near, point_object
};

/// What a build did.
struct BuildSummary {
  int n_points = 0;
  int n_valid = 0;
  int n_support_inliers = 0;
  int n_objects = 0;
  double time_ms = 0.0;  // wall
  double cpu_ms = 0.0;   // CPU time of the calling thread
  BuildStepTimes steps;
  std::string message;
  std::string BriefReport() const;
};

/// Builds the scene graph of a cloud in metres. The graph's frame is the cloud's frame F. The
/// support frame S (SupportSurface::X_FS) has z = the plane normal, oriented towards the viewpoint
/// (or along up_hint_F when given). When F's z axis is within 30 degrees of the normal (clouds in
/// a z-up world/table frame), S's origin is the projection of F's origin onto the plane and its x
/// axis the projection of F's x axis, so a cloud in a table frame T (table top z = 0) gives
/// S == T. Otherwise S's origin is the projection of the inliers' centroid and its x axis the
/// viewer's right, normalize((centroid - viewpoint) x normal), so S's y points away from the
/// viewer along the plane.
/// Errors: empty cloud / no valid point (kInvalidArgument), a cloud that looks like millimetres
/// (kInvalidArgument, says to load with units=mm), no support plane (kNotFound).
Result<SceneGraph> BuildSceneGraph(const PointCloud& cloud, const BuilderOptions& options,
                                   BuildSummary* summary = nullptr);

}  // namespace spatialcot::scenegraph
