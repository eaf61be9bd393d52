// Rendering a HouseScene into a frame (RGB, depth, labels, cloud), its palette, the
// set-of-marks annotation and the depth picture.
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "spatialcot/core/random.h"
#include "spatialcot/sim/house_render.h"
#include "spatialcot/sim/overlay.h"

namespace spatialcot::sim {
namespace {

using Rgb = std::array<uint8_t, 3>;

// Seen only through windows and open doors to the outside: a sky.
constexpr Rgb kBackgroundRgb{176, 204, 228};
constexpr Rgb kWallRgb{222, 214, 196};
constexpr Rgb kCeilingRgb{244, 244, 240};
constexpr Rgb kDoorFrameRgb{118, 70, 36};
constexpr Rgb kOtherFloorRgb{150, 140, 128};

Rgb FloorColour(const std::string& room_type) {
  static const std::map<std::string, Rgb> kFloors{
      {"Kitchen", {168, 160, 138}},    // stone
      {"LivingRoom", {156, 112, 74}},  // wood
      {"Bedroom", {132, 120, 156}},    // carpet
      {"Bathroom", {128, 158, 168}},   // tiles
  };
  const auto it = kFloors.find(room_type);
  return it == kFloors.end() ? kOtherFloorRgb : it->second;
}

Rgb HsvToRgb(double h, double s, double v) {
  h = std::fmod(h, 1.0) * 6.0;
  const int i = static_cast<int>(h);
  const double f = h - i, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (i) {
    case 1:
      r = q, g = v, b = p;
      break;
    case 2:
      r = p, g = v, b = t;
      break;
    case 3:
      r = p, g = q, b = v;
      break;
    case 4:
      r = t, g = p, b = v;
      break;
    case 5:
      r = v, g = p, b = q;
      break;
    default:
      break;
  }
  return {static_cast<uint8_t>(std::lround(255 * r)), static_cast<uint8_t>(std::lround(255 * g)),
          static_cast<uint8_t>(std::lround(255 * b))};
}

Rgb ObjectColour(const std::string& type) {
  static const std::map<std::string, Rgb> kObjects{
      {"Bed", {60, 100, 176}},          {"Sofa", {170, 52, 52}},
      {"ArmChair", {190, 84, 60}},      {"Chair", {206, 140, 40}},
      {"DiningTable", {120, 74, 30}},   {"CoffeeTable", {140, 90, 44}},
      {"SideTable", {150, 100, 56}},    {"Desk", {110, 80, 50}},
      {"Dresser", {96, 64, 40}},        {"Fridge", {200, 210, 220}},
      {"Toilet", {250, 250, 250}},      {"Television", {20, 20, 24}},
      {"CounterTop", {90, 90, 96}},     {"Sink", {180, 190, 200}},
      {"ShelvingUnit", {100, 120, 70}}, {"HousePlant", {40, 150, 60}},
      {"GarbageCan", {70, 80, 70}},     {"Painting", {210, 60, 140}},
      {"Window", {140, 190, 230}},      {"Doorway", {118, 70, 36}},
  };
  const auto it = kObjects.find(type);
  if (it != kObjects.end()) return it->second;
  // FNV-1a of the name: a stable hue for every other type.
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : type) h = (h ^ c) * 1099511628211ull;
  return HsvToRgb(double(h % 1000) / 1000.0, 0.60, 0.82);
}

// Lambert from a fixed light above plus a head light, so vertical walls of different
// orientations and the floor/ceiling read differently.
Rgb Shade(const Rgb& rgb, const Vector3& normal_W, const Vector3& view_W) {
  static const Vector3 light = Vector3(0.45, 0.25, 1.0).normalized();
  const double sun = std::max(0.0, normal_W.dot(light));
  const double head = std::max(0.0, -normal_W.dot(view_W));
  const double k = std::min(1.0, 0.22 + 0.45 * sun + 0.40 * head);
  Rgb out;
  for (int i = 0; i < 3; ++i) out[i] = static_cast<uint8_t>(std::lround(rgb[i] * k));
  return out;
}

void InitObservation(HouseObservation& obs, const HouseScene& scene, const PinholeCamera& camera) {
  const int W = camera.width_px(), H = camera.height_px();
  const size_t n = size_t(W) * H;
  obs.camera = camera;
  obs.rgb = ImageRgb8(W, H);
  obs.depth.width = W;
  obs.depth.height = H;
  obs.depth.depth_m.assign(n, std::numeric_limits<float>::quiet_NaN());
  obs.cloud.width = W;
  obs.cloud.height = H;
  obs.cloud.frame = "camera";
  obs.cloud.points.assign(n, CloudPoint{});
  obs.label_image.assign(n, 0);
  obs.category_image.assign(n, 0);
  const auto& instances = scene.instances();
  for (size_t i = 0; i < instances.size(); ++i) {
    obs.labels.push_back(
        {static_cast<uint32_t>(i + 1), instances[i].id, scene.categories()[instances[i].category]});
  }
}

}  // namespace

void HouseRenderOptions::Validate() const {
  camera.Validate();
  if (!(noise_sigma_m_at_1m >= 0.0) || !std::isfinite(noise_sigma_m_at_1m))
    throw std::invalid_argument("HouseRenderOptions: noise_sigma_m_at_1m must be >= 0 and finite");
  if (!(max_range_m > 0.0))
    throw std::invalid_argument("HouseRenderOptions: max_range_m must be > 0");
}

void HouseAnnotationOptions::Validate() const {
  if (min_pixels < 1)
    throw std::invalid_argument("HouseAnnotationOptions: min_pixels must be >= 1");
}

Rgb HouseSurfaceColour(const HouseScene& scene, uint32_t label) {
  if (label == 0 || label > scene.instances().size()) return kBackgroundRgb;
  const HouseInstance& inst = scene.instances()[label - 1];
  const House& house = scene.house();
  switch (inst.surface) {
    case HouseSurface::kFloor:
      return FloorColour(house.rooms[inst.index].type);
    case HouseSurface::kWall:
      return kWallRgb;
    case HouseSurface::kCeiling:
      return kCeilingRgb;
    case HouseSurface::kDoorFrame:
      return kDoorFrameRgb;
    case HouseSurface::kObject:
      return ObjectColour(house.objects[inst.index].type);
    case HouseSurface::kNone:
      break;
  }
  return kBackgroundRgb;
}

HouseObservation RenderHouse(const HouseScene& scene, const HouseAgentPose& pose,
                             const HouseRenderOptions& options) {
  options.Validate();
  return RenderHouse(scene, HouseAgentCamera(pose, options.camera), options);
}

HouseObservation RenderHouse(const HouseScene& scene, const PinholeCamera& camera,
                             const HouseRenderOptions& options) {
  options.Validate();
  HouseObservation obs;
  InitObservation(obs, scene, camera);
  std::vector<Rgb> palette(scene.instances().size() + 1);
  for (size_t l = 0; l < palette.size(); ++l) palette[l] = HouseSurfaceColour(scene, uint32_t(l));
  const int W = camera.width_px(), H = camera.height_px();
  const Isometry3& X_WC = camera.X_WC();
  const Vector3 z_W = X_WC.linear().col(2);
  const CameraIntrinsics& K = camera.intrinsics();
  RandomGenerator rng(options.seed);
  std::vector<Ray> rays(W);
  for (int v = 0; v < H; ++v) {
    // One image row per batch: coherent rays for Embree's packets.
    for (int u = 0; u < W; ++u) rays[u] = camera.RayThroughPixel(Vector2(u + 0.5, v + 0.5));
    const std::vector<std::optional<HouseHit>> hits = scene.CastAll(rays);
    for (int u = 0; u < W; ++u) {
      const size_t idx = size_t(v) * W + u;
      const Ray& ray = rays[u];
      // One draw per pixel whatever is hit, so the noise of a pixel depends only on the seed.
      const double noise = options.depth_noise ? rng.Normal() : 0.0;
      const std::optional<HouseHit>& hit = hits[u];
      uint8_t* px = obs.rgb.at(u, v);
      if (!hit) {
        px[0] = kBackgroundRgb[0], px[1] = kBackgroundRgb[1], px[2] = kBackgroundRgb[2];
        continue;
      }
      const Rgb rgb = Shade(palette[hit->label], hit->normal_W, ray.direction);
      px[0] = rgb[0], px[1] = rgb[1], px[2] = rgb[2];
      obs.label_image[idx] = hit->label;
      obs.category_image[idx] = scene.instances()[hit->label - 1].category;
      const double depth = (hit->p_W - X_WC.translation()).dot(z_W);
      if (depth > options.max_range_m) continue;
      const double z =
          depth + (options.depth_noise ? noise * options.noise_sigma_m_at_1m * depth * depth : 0.0);
      if (!(z > 0.0)) continue;
      obs.depth.depth_m[idx] = static_cast<float>(z);
      CloudPoint& cp = obs.cloud.points[idx];
      cp.x = static_cast<float>((u + 0.5 - K.cx_px) / K.fx_px * z);
      cp.y = static_cast<float>((v + 0.5 - K.cy_px) / K.fy_px * z);
      cp.z = static_cast<float>(z);
      cp.r = rgb[0], cp.g = rgb[1], cp.b = rgb[2];
      cp.label = hit->label;
    }
  }
  return obs;
}

HouseSensorLabels HouseSensorLabelsOf(const HouseScene& scene) {
  HouseSensorLabels out;
  const std::vector<HouseInstance>& instances = scene.instances();
  for (size_t i = 0; i < instances.size(); ++i) {
    const HouseInstance& inst = instances[i];
    const uint32_t label = static_cast<uint32_t>(i + 1);
    out.label_categories[label] = scene.categories()[inst.category];
    const bool room_surface =
        inst.surface == HouseSurface::kFloor || inst.surface == HouseSurface::kCeiling;
    if (room_surface && inst.index >= 0 && inst.index < int(scene.house().rooms.size())) {
      out.label_regions[label] = scene.house().rooms[inst.index].type;
    }
  }
  return out;
}

std::map<int, int> VisibleObjectPixels(const HouseScene& scene, const HouseObservation& obs) {
  std::map<int, int> pixels;
  for (const uint32_t l : obs.label_image) {
    if (l == 0) continue;
    const HouseInstance& inst = scene.instances()[l - 1];
    if (inst.surface == HouseSurface::kObject) ++pixels[inst.index];
  }
  return pixels;
}

std::vector<HouseMark> HouseMarks(const HouseScene& scene, const HouseObservation& obs,
                                  const HouseAnnotationOptions& options) {
  options.Validate();
  const int W = obs.rgb.width, H = obs.rgb.height;
  struct Sum {
    int n = 0;
    double u = 0.0, v = 0.0;
  };
  std::map<uint32_t, Sum> sums;
  auto wanted = [&](uint32_t label) {
    if (label == 0) return false;
    const HouseSurface s = scene.instances()[label - 1].surface;
    return (options.objects && s == HouseSurface::kObject) ||
           (options.rooms && s == HouseSurface::kFloor);
  };
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const uint32_t l = obs.label_image[size_t(v) * W + u];
      if (!wanted(l)) continue;
      Sum& s = sums[l];
      ++s.n, s.u += u + 0.5, s.v += v + 0.5;
    }
  }
  // The visible pixel nearest each centroid (a centroid may fall outside an L-shaped region).
  std::map<uint32_t, std::pair<double, Vector2>> nearest;
  for (auto& [l, s] : sums) {
    if (s.n >= options.min_pixels)
      nearest[l] = {std::numeric_limits<double>::infinity(), Vector2::Zero()};
  }
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const uint32_t l = obs.label_image[size_t(v) * W + u];
      const auto it = nearest.find(l);
      if (it == nearest.end()) continue;
      const Sum& s = sums[l];
      const Vector2 p(u + 0.5, v + 0.5);
      const double d = (p - Vector2(s.u / s.n, s.v / s.n)).squaredNorm();
      if (d < it->second.first) it->second = {d, p};
    }
  }
  std::vector<HouseMark> marks;
  const House& house = scene.house();
  for (const auto& [l, best] : nearest) {
    const HouseInstance& inst = scene.instances()[l - 1];
    HouseMark m;
    m.label = l;
    m.text = inst.surface == HouseSurface::kFloor ? house.rooms[inst.index].type
                                                  : house.objects[inst.index].type;
    m.xy_norm = Vector2(best.second.x() / W, best.second.y() / H);
    m.pixels = sums[l].n;
    marks.push_back(m);
  }
  return marks;
}

ImageRgb8 AnnotateHouseImage(const HouseScene& scene, const HouseObservation& obs,
                             const HouseAnnotationOptions& options) {
  Overlay overlay(obs.rgb);
  // Text starts right of its anchor: move it left when it would run off the image (about
  // 9 px per character of the 13 px bold font at 480 rows).
  const double char_norm = 9.0 * obs.rgb.height / 480.0 / std::max(1, obs.rgb.width);
  auto text_at = [&](const Vector2& xy, const std::string& text, double gap_norm) {
    const double width = char_norm * static_cast<double>(text.size());
    return Vector2(std::clamp(xy.x() + gap_norm, 0.0, std::max(0.0, 1.0 - width)), xy.y());
  };
  for (const HouseMark& m : HouseMarks(scene, obs, options)) {
    const HouseInstance& inst = scene.instances()[m.label - 1];
    if (inst.surface == HouseSurface::kFloor) {
      overlay.Text(text_at(m.xy_norm, m.text, 0.0), m.text, {255, 236, 120});
    } else {
      Rgb c = HouseSurfaceColour(scene, m.label);
      for (auto& ch : c) ch = static_cast<uint8_t>(std::min(255, 80 + ch));
      overlay.Point(m.xy_norm, c);
      overlay.Text(text_at(m.xy_norm, m.text, char_norm) - Vector2(0.0, 0.012), m.text, c);
    }
  }
  return overlay.Finish();
}

ImageRgb8 DepthPicture(const DepthImage& depth, double max_range_m) {
  if (!(max_range_m > 0.0)) throw std::invalid_argument("DepthPicture: max_range_m must be > 0");
  ImageRgb8 img(depth.width, depth.height);
  const Vector3 near(255, 236, 160), far(30, 40, 110);
  for (int v = 0; v < depth.height; ++v) {
    for (int u = 0; u < depth.width; ++u) {
      const float d = depth.depth_m[size_t(v) * depth.width + u];
      uint8_t* px = img.at(u, v);
      if (!std::isfinite(d)) continue;  // black
      const double f = std::clamp(double(d) / max_range_m, 0.0, 1.0);
      const Vector3 c = near + f * (far - near);
      for (int k = 0; k < 3; ++k) px[k] = static_cast<uint8_t>(std::lround(c[k]));
    }
  }
  return img;
}

}  // namespace spatialcot::sim
