// Egocentric RGB-D rendering of the house world by ray tracing (Embree 3, inside
// house_render.cc): RGB, depth, instance and category labels and the organized point cloud of
// the agent's camera (docs/sim.md, "House rendering").
//
// World frame W. House frame F (house.h) has the floor plan in (x, z) and heights in y: as a
// 3D frame it is ProcTHOR's left-handed one. W is right-handed with z up:
//   p_W = (x_F, z_F, height above the floor)
// so the floor plan keeps its coordinates (p_W.head<2>() == p_F), the floor is z_W = 0, and a
// yaw_rad of house.h (counter-clockwise from +x seen from above) is the usual right-handed
// rotation about +z_W. The camera frame C is core/camera.h's (x right, y down, z forward); its
// pose X_WC maps camera points to W, and FloorPointOf() maps them back to the floor plan.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "spatialcot/core/camera.h"
#include "spatialcot/core/image.h"
#include "spatialcot/sim/house.h"
#include "spatialcot/sim/house_agent.h"
#include "spatialcot/sim/render.h"

namespace spatialcot::sim {

/// p_W of a floor point and a height above the floor.
inline Vector3 HouseToWorld(const Vector2& p_F, double height_m) {
  return Vector3(p_F.x(), p_F.y(), height_m);
}
/// The floor-plan point (x, z) under a world point.
inline Vector2 FloorPointOf(const Vector3& p_W) { return p_W.head<2>(); }

/// The agent's camera (defaults: Habitat's ObjectNav RGB-D sensor).
struct HouseCameraOptions {
  int width_px = 640;
  int height_px = 480;
  double hfov_rad = 79.0 * std::numbers::pi / 180.0;
  /// Height of the optical centre above the floor.
  double height_m = 0.88;
  /// |tilt| must stay below this (a vertical view has no image "up").
  double max_abs_tilt_rad = 85.0 * std::numbers::pi / 180.0;
  /// Throws std::invalid_argument naming the bad option.
  void Validate() const;
};

/// The camera of an agent at `pose`: at height_m above pose.p_F, looking along the heading
/// yaw_rad, pitched up by tilt_rad; image x to the agent's right. Throws when the tilt is out
/// of range.
PinholeCamera HouseAgentCamera(const HouseAgentPose& pose, const HouseCameraOptions& options = {});

/// What a surface is. Category ids (HouseScene::categories()) start with these kinds in this
/// order after 0 = nothing: 1 floor, 2 wall, 3 ceiling, 4 door frame; object types follow.
enum class HouseSurface : uint8_t { kNone, kFloor, kWall, kCeiling, kDoorFrame, kObject };

/// One labelled thing of the scene: a room's floor or ceiling, a wall, a door's frame, an
/// object. Its instance label is its index in HouseScene::instances() + 1.
struct HouseInstance {
  HouseSurface surface = HouseSurface::kNone;
  /// Index into House::rooms (floor, ceiling), House::walls, House::doors, House::objects.
  int index = -1;
  /// Index into HouseScene::categories().
  uint16_t category = 0;
  /// The ProcTHOR id of the room, wall, door or object.
  std::string id;
};

struct HouseSceneOptions {
  /// Width of the frame drawn around each door opening, on the wall (walls are zero-thickness).
  double door_frame_width_m = 0.06;
  /// Draw ceilings (at the room's wall height).
  bool ceilings = true;
  /// Throws std::invalid_argument naming the bad option.
  void Validate() const;
};

/// A first hit of a ray in a HouseScene.
struct HouseHit {
  /// Metres along the ray's unit direction (recomputed in double precision on the primitive).
  double t = 0.0;
  Vector3 p_W = Vector3::Zero();
  /// The primitive's unit normal, facing the ray's origin.
  Vector3 normal_W = Vector3::UnitZ();
  /// 1-based instance label (HouseScene::instances()[label - 1]).
  uint32_t label = 0;
};

/// The triangulated geometry of one house in an Embree BVH, built once and rendered many
/// times. Floors are the room polygons (ear-clipped, non-convex allowed) at z_W = 0, ceilings
/// the same at the room's wall height, walls are rectangles with their door and window
/// openings cut out (ProcTHOR's duplicate copies of a wall are drawn once; "empty" walls not
/// at all), door frames a band around each door opening, objects their yawed boxes. Movable,
/// not copyable; thread-safe for concurrent const use.
class HouseScene {
 public:
  static HouseScene Build(const House& house, const HouseSceneOptions& options = {});
  HouseScene(HouseScene&&) noexcept;
  HouseScene& operator=(HouseScene&&) noexcept;
  ~HouseScene();

  const House& house() const;
  const std::vector<HouseInstance>& instances() const;
  /// Category names: "none", "floor", "wall", "ceiling", "door frame", then the house's object
  /// types in alphabetical order.
  const std::vector<std::string>& categories() const;
  /// Category id of an object type; 0 when the house has none of that type.
  uint16_t CategoryOf(const std::string& object_type) const;
  size_t triangle_count() const;

  /// The first hit of `ray` (unit direction) with t in [t_min, t_max], nullopt when none.
  std::optional<HouseHit> Cast(const Ray& ray, double t_min = 1e-6,
                               double t_max = std::numeric_limits<double>::infinity()) const;
  /// Cast() of many rays at once (Embree ray packets: faster for coherent rays, such as the
  /// pixels of an image row); the same hits as one Cast() per ray (but, possibly, for a ray
  /// exactly through an edge shared by two primitives).
  std::vector<std::optional<HouseHit>> CastAll(const std::vector<Ray>& rays,
                                               double t_min = 1e-6) const;

 private:
  struct Impl;
  explicit HouseScene(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

struct HouseRenderOptions {
  HouseCameraOptions camera;
  /// The tabletop world's noise model (render.h): Gaussian depth noise with
  /// sigma = noise_sigma_m_at_1m * depth^2, seeded; same seed => byte-identical output.
  bool depth_noise = true;
  double noise_sigma_m_at_1m = 0.002;
  uint64_t seed = 0;
  /// Depth beyond this is NaN (Habitat's ObjectNav depth sensor: 5 m); RGB and labels still
  /// show what lies farther.
  double max_range_m = 5.0;
  /// Throws std::invalid_argument naming the bad option.
  void Validate() const;
};

/// A rendered frame. Observation's fields: rgb; depth (z in C, metres, noisy when depth_noise,
/// NaN for no hit or beyond max_range_m); cloud (organized, frame C, label = instance label,
/// NaN where depth is); camera (X_WC); labels (instance label, id, category name);
/// label_image (exact instance labels per pixel, 0 = nothing).
struct HouseObservation : Observation {
  /// Exact category id per pixel, row-major (HouseScene::categories()).
  std::vector<uint16_t> category_image;
};

/// Renders the agent's view: one ray per pixel centre.
HouseObservation RenderHouse(const HouseScene& scene, const HouseAgentPose& pose,
                             const HouseRenderOptions& options = {});
/// The same from any camera (its size is the image size).
HouseObservation RenderHouse(const HouseScene& scene, const PinholeCamera& camera,
                             const HouseRenderOptions& options = {});

/// The palette colour (before shading) of a surface: floors tinted by room type, a per-type
/// colour for objects (a fixed table for common types, a hashed hue for the others).
std::array<uint8_t, 3> HouseSurfaceColour(const HouseScene& scene, uint32_t label);

/// What a robot's semantic sensor tells of a scene's instance labels (Habitat's semantic sensor
/// gives instance categories and region categories), for egocentric perception
/// (scenegraph/egocentric.h: EgocentricOptions::label_categories, label_regions).
struct HouseSensorLabels {
  /// Instance label -> category name (HouseScene::categories(): "floor", "wall", "ceiling",
  /// "door frame", object types).
  std::map<uint32_t, std::string> label_categories;
  /// Floor and ceiling instance labels -> the room type of their room.
  std::map<uint32_t, std::string> label_regions;
};
HouseSensorLabels HouseSensorLabelsOf(const HouseScene& scene);

/// Visible pixels of each object in a frame: House::objects index -> pixel count (objects not
/// seen are absent). For "is the target in view" checks.
std::map<int, int> VisibleObjectPixels(const HouseScene& scene,
                                       const HouseObservation& observation);

struct HouseAnnotationOptions {
  /// An object or room is marked when at least this many of its pixels are visible.
  int min_pixels = 150;
  /// Mark rooms (by their floor) and objects.
  bool rooms = true;
  bool objects = true;
  /// Throws std::invalid_argument naming the bad option.
  void Validate() const;
};

/// A set-of-marks mark: the text and where it is drawn (normalized image coordinates).
struct HouseMark {
  uint32_t label = 0;
  std::string text;
  Vector2 xy_norm = Vector2::Zero();
  int pixels = 0;
};

/// The marks of a frame: for each object and each room floor with enough visible pixels, its
/// type at the visible pixel nearest the centroid of its visible pixels. Sorted by label.
std::vector<HouseMark> HouseMarks(const HouseScene& scene, const HouseObservation& observation,
                                  const HouseAnnotationOptions& options = {});
/// The RGB image with the marks drawn (Cairo overlay).
ImageRgb8 AnnotateHouseImage(const HouseScene& scene, const HouseObservation& observation,
                             const HouseAnnotationOptions& options = {});
/// A colour picture of the depth image (near bright, far dark; no return black), for people.
ImageRgb8 DepthPicture(const DepthImage& depth, double max_range_m);

}  // namespace spatialcot::sim
