// Cameras and exact analytic ray-cast rendering of a tabletop scene: RGB, depth, organized point
// cloud with instance labels. World frame W = table frame T (z = 0 on the table top, floor at
// z = -table.height_m).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "spatialcot/core/camera.h"
#include "spatialcot/core/image.h"
#include "spatialcot/core/tabletop.h"

namespace spatialcot::sim {

enum class CameraView {
  kOblique,  // a robot in front of the table (y < 0 side), looking down at about 55 degrees
  kTopDown,  // straight down, image up = +y (the back of the table)
};

/// Parses "oblique" / "top" (also "top_down", "topdown").
Result<CameraView> ParseCameraView(const std::string& text);

/// The fixed camera for a scene's table: the whole table top (plus 0.25 m above it) in view.
/// Depends only on the table polygon, view and size. Throws on width/height < 16.
PinholeCamera TabletopCamera(const TabletopScene& scene, CameraView view = CameraView::kOblique,
                             int width_px = 640, int height_px = 480);

struct RenderOptions {
  /// Depth noise: Gaussian with sigma = noise_sigma_m_at_1m * depth^2 (a structured-light model).
  bool depth_noise = true;
  double noise_sigma_m_at_1m = 0.002;
  /// Seed of the noise; same seed => byte-identical output.
  uint64_t seed = 0;
  /// Returns farther than this are dropped (NaN).
  double max_range_m = 8.0;
  /// Draw the floor below the table (else background).
  bool draw_floor = true;
  void Validate() const;
};

struct LabelInfo {
  /// Instance label in the cloud (index in scene.objects + 1).
  uint32_t label = 0;
  std::string object_id;
  std::string category;
};

struct Observation {
  ImageRgb8 rgb;
  DepthImage depth;
  /// Organized (width x height), camera frame C, label = instance label, 0 = table or nothing;
  /// NaN where there is no return.
  PointCloud cloud;
  PinholeCamera camera{CameraIntrinsics{}, Isometry3::Identity()};
  std::vector<LabelInfo> labels;
  /// Exact (noise-free) labels per pixel, row-major (ground truth for tests and tools).
  std::vector<uint32_t> label_image;
};

/// Renders RGB, depth and the organized cloud by casting one ray per pixel centre.
Observation Render(const TabletopScene& scene, const PinholeCamera& camera,
                   const RenderOptions& options = {});

/// What a ray hits first.
struct SceneHit {
  enum class Kind { kObject, kTable, kFloor };
  Kind kind = Kind::kTable;
  /// Ray parameter (metres along the unit direction).
  double t = 0.0;
  Vector3 p_W = Vector3::Zero();
  Vector3 normal_W = Vector3::UnitZ();
  /// Index into scene.objects for kObject, else -1.
  int object_index = -1;
  /// True when the hit is on the object's (or table's) upward-facing top surface.
  bool top_surface = false;
};

/// The first hit of a ray (objects, table top/edges, floor when `floor`), nullopt when nothing is
/// hit. `ignore_object` (an index) is skipped (e.g. the object held by the gripper).
std::optional<SceneHit> CastRay(const TabletopScene& scene, const Ray& ray, int ignore_object = -1,
                                bool floor = true);

/// Writes a colour image of the exact label image (for --labels output).
ImageRgb8 LabelImage(const Observation& observation);

}  // namespace spatialcot::sim
