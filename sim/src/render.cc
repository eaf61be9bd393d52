#include "spatialcot/sim/render.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "spatialcot/core/random.h"
#include "spatialcot/sim/categories.h"
#include "spatialcot/sim/ray_primitives.h"

namespace spatialcot::sim {
namespace {

using ray::HitBox;
using ray::HitCylinder;
using ray::InsidePolygon;
using ray::kBackgroundRgb;
using ray::kEps;
using ray::kFloorRgb;
using ray::kTableRgb;
using ray::kTableThicknessM;
using ray::kUnknownRgb;
using ray::LocalHit;
using ray::Shade;

}  // namespace

Result<CameraView> ParseCameraView(const std::string& text) {
  if (text == "oblique") return CameraView::kOblique;
  if (text == "top" || text == "top_down" || text == "topdown") return CameraView::kTopDown;
  return InvalidArgumentError("unknown view '" + text + "' (expected oblique or top)");
}

PinholeCamera TabletopCamera(const TabletopScene& scene, CameraView view, int width_px,
                             int height_px) {
  if (width_px < 16 || height_px < 16)
    throw std::invalid_argument("TabletopCamera: image must be at least 16 x 16 pixels");
  if (scene.table.polygon_T.size() < 3)
    throw std::invalid_argument("TabletopCamera: the table polygon needs 3 vertices");
  const auto [lo, hi] = PolygonBounds(scene.table.polygon_T);
  const Vector3 target(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), 0.0);
  const CameraIntrinsics K =
      CameraIntrinsics::FromFieldOfView(width_px, height_px, 60.0 * M_PI / 180.0);
  Vector3 dir;
  Vector3 up;
  if (view == CameraView::kOblique) {
    const double pitch = 55.0 * M_PI / 180.0;
    dir = Vector3(0.0, -std::cos(pitch), std::sin(pitch));
    up = Vector3::UnitZ();
  } else {
    dir = Vector3::UnitZ();
    up = Vector3::UnitY();
  }
  std::vector<Vector3> corners;
  for (const auto& p : scene.table.polygon_T) {
    corners.emplace_back(p.x(), p.y(), 0.0);
    corners.emplace_back(p.x(), p.y(), 0.25);
  }
  const double m = 0.03;  // margin in normalized coordinates
  for (int i = 0; i <= 2000; ++i) {
    const double d = 0.4 + 0.005 * i;
    const PinholeCamera cam = PinholeCamera::LookAt(K, target + d * dir, target, up);
    bool fits = true;
    for (const auto& c : corners) {
      const auto xy = cam.ProjectToNormalized(c);
      if (!xy.ok() || xy->x() < m || xy->x() > 1 - m || xy->y() < m || xy->y() > 1 - m) {
        fits = false;
        break;
      }
    }
    if (fits) return cam;
  }
  return PinholeCamera::LookAt(K, target + 10.4 * dir, target, up);
}

void RenderOptions::Validate() const {
  if (!(noise_sigma_m_at_1m >= 0.0) || !std::isfinite(noise_sigma_m_at_1m))
    throw std::invalid_argument("RenderOptions: noise_sigma_m_at_1m must be >= 0 and finite");
  if (!(max_range_m > 0.0)) throw std::invalid_argument("RenderOptions: max_range_m must be > 0");
}

namespace {
// Per-object data prepared once per scene (trigonometry, base height, bounding sphere).
struct Prepared {
  double c = 1.0, s = 0.0;
  Vector3 base_W = Vector3::Zero();
  Vector3 sphere_W = Vector3::Zero();
  double sphere_r2 = 0.0;
};

struct PreparedScene {
  std::vector<Prepared> objects;
  double table_area_sign = 1.0;
  const Prepared& operator[](size_t i) const { return objects[i]; }
};

PreparedScene Prepare(const TabletopScene& scene) {
  PreparedScene ps;
  ps.table_area_sign = SignedArea(scene.table.polygon_T) >= 0 ? 1.0 : -1.0;
  std::vector<Prepared>& out = ps.objects;
  for (const auto& o : scene.objects) {
    Prepared p;
    p.c = std::cos(o.pose.yaw_rad);
    p.s = std::sin(o.pose.yaw_rad);
    p.base_W = Vector3(o.pose.x, o.pose.y, scene.BaseHeight(o.id));
    p.sphere_W = p.base_W + Vector3(0, 0, 0.5 * o.size_m.z());
    const double r = o.BoundingRadius();
    p.sphere_r2 = r * r + 0.25 * o.size_m.z() * o.size_m.z() + 1e-12;
    out.push_back(p);
  }
  return ps;
}

std::optional<SceneHit> CastRayImpl(const TabletopScene& scene, const PreparedScene& prep,
                                    const Ray& ray, int ignore_object, bool floor) {
  std::optional<SceneHit> best;
  auto consider = [&](const SceneHit& h) {
    if (!best || h.t < best->t) best = h;
  };
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    if (static_cast<int>(i) == ignore_object) continue;
    const TableObject& o = scene.objects[i];
    const Prepared& pr = prep[i];
    // Bounding-sphere rejection.
    const Vector3 oc = pr.sphere_W - ray.origin;
    const double tc = oc.dot(ray.direction);
    if (oc.squaredNorm() - tc * tc > pr.sphere_r2) continue;
    const Vector3 q = ray.origin - pr.base_W;
    const Vector3 o_L(pr.c * q.x() + pr.s * q.y(), -pr.s * q.x() + pr.c * q.y(), q.z());
    const Vector3 d_L(pr.c * ray.direction.x() + pr.s * ray.direction.y(),
                      -pr.s * ray.direction.x() + pr.c * ray.direction.y(), ray.direction.z());
    LocalHit lh;
    if (o.shape == ShapeType::kBox) {
      const Vector3 half(0.5 * o.size_m.x(), 0.5 * o.size_m.y(), 0.0);
      lh = HitBox(o_L, d_L, Vector3(-half.x(), -half.y(), 0.0),
                  Vector3(half.x(), half.y(), o.size_m.z()));
    } else {
      lh = HitCylinder(o_L, d_L, 0.5 * o.size_m.x(), o.size_m.z());
    }
    if (!std::isfinite(lh.t)) continue;
    SceneHit h;
    h.kind = SceneHit::Kind::kObject;
    h.t = lh.t;
    h.p_W = ray.origin + lh.t * ray.direction;
    h.normal_W = Vector3(pr.c * lh.normal_L.x() - pr.s * lh.normal_L.y(),
                         pr.s * lh.normal_L.x() + pr.c * lh.normal_L.y(), lh.normal_L.z());
    h.object_index = static_cast<int>(i);
    h.top_surface = lh.top;
    if (lh.top) h.p_W.z() = pr.base_W.z() + o.size_m.z();  // exact top height
    consider(h);
  }
  // Table top and its edge band.
  const Polygon2& poly = scene.table.polygon_T;
  if (std::abs(ray.direction.z()) > 1e-15) {
    const double t = -ray.origin.z() / ray.direction.z();
    if (t > kEps && (!best || t < best->t)) {
      Vector3 p = ray.origin + t * ray.direction;
      if (InsidePolygon(poly, p.head<2>())) {
        SceneHit h;
        h.kind = SceneHit::Kind::kTable;
        h.t = t;
        p.z() = 0.0;
        h.p_W = p;
        h.normal_W = Vector3(0.0, 0.0, ray.origin.z() > 0 ? 1.0 : -1.0);
        h.top_surface = ray.origin.z() > 0;
        consider(h);
      }
    }
  }
  const double area_sign = prep.table_area_sign;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vector2 a = poly[i], b = poly[(i + 1) % poly.size()];
    const Vector2 e = b - a;
    const Vector2 n2 = area_sign * Vector2(e.y(), -e.x()).normalized();  // outward
    const Vector3 n(n2.x(), n2.y(), 0.0);
    const double denom = n.dot(ray.direction);
    if (std::abs(denom) < 1e-15) continue;
    const double t = (Vector3(a.x(), a.y(), 0.0) - ray.origin).dot(n) / denom;
    if (t <= kEps || (best && t >= best->t)) continue;
    const Vector3 p = ray.origin + t * ray.direction;
    const double s = (p.head<2>() - a).dot(e) / e.squaredNorm();
    if (s < 0.0 || s > 1.0 || p.z() > 0.0 || p.z() < -kTableThicknessM) continue;
    SceneHit h;
    h.kind = SceneHit::Kind::kTable;
    h.t = t;
    h.p_W = p;
    h.normal_W = denom < 0 ? n : -n;
    consider(h);
  }
  if (floor && std::abs(ray.direction.z()) > 1e-15) {
    const double t = (-scene.table.height_m - ray.origin.z()) / ray.direction.z();
    if (t > kEps && (!best || t < best->t)) {
      SceneHit h;
      h.kind = SceneHit::Kind::kFloor;
      h.t = t;
      h.p_W = ray.origin + t * ray.direction;
      h.normal_W = Vector3::UnitZ();
      h.top_surface = true;
      consider(h);
    }
  }
  return best;
}

}  // namespace

std::optional<SceneHit> CastRay(const TabletopScene& scene, const Ray& ray, int ignore_object,
                                bool floor) {
  return CastRayImpl(scene, Prepare(scene), ray, ignore_object, floor);
}

Observation Render(const TabletopScene& scene, const PinholeCamera& camera,
                   const RenderOptions& options) {
  options.Validate();
  const int W = camera.width_px(), H = camera.height_px();
  Observation obs;
  obs.camera = camera;
  obs.rgb = ImageRgb8(W, H);
  obs.depth.width = W;
  obs.depth.height = H;
  obs.depth.depth_m.assign(size_t(W) * H, std::numeric_limits<float>::quiet_NaN());
  obs.cloud.width = W;
  obs.cloud.height = H;
  obs.cloud.frame = "camera";
  obs.cloud.points.assign(size_t(W) * H, CloudPoint{});
  obs.label_image.assign(size_t(W) * H, 0);
  std::vector<std::array<uint8_t, 3>> colours;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const TableObject& o = scene.objects[i];
    obs.labels.push_back({static_cast<uint32_t>(i + 1), o.id, o.category});
    const CategoryInfo* c = FindCategory(o.category);
    colours.push_back(c ? c->rgb : kUnknownRgb);
  }
  // Base heights once (BaseHeight walks the support chain).
  const PreparedScene prep = Prepare(scene);
  const Isometry3& X_WC = camera.X_WC();
  const Vector3 z_W = X_WC.linear().col(2);
  const CameraIntrinsics& K = camera.intrinsics();
  RandomGenerator rng(options.seed);
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const size_t idx = size_t(v) * W + u;
      const Ray ray = camera.RayThroughPixel(Vector2(u + 0.5, v + 0.5));
      const auto hit = CastRayImpl(scene, prep, ray, -1, options.draw_floor);
      uint8_t* px = obs.rgb.at(u, v);
      std::array<uint8_t, 3> rgb = kBackgroundRgb;
      const double noise = options.depth_noise ? rng.Normal() : 0.0;
      if (!hit) {
        px[0] = rgb[0], px[1] = rgb[1], px[2] = rgb[2];
        continue;
      }
      uint32_t label = 0;
      switch (hit->kind) {
        case SceneHit::Kind::kObject:
          rgb = colours[static_cast<size_t>(hit->object_index)];
          label = static_cast<uint32_t>(hit->object_index + 1);
          break;
        case SceneHit::Kind::kTable:
          rgb = kTableRgb;
          break;
        case SceneHit::Kind::kFloor: {
          // A faint tile pattern so the floor reads as a surface.
          const int tx = static_cast<int>(std::floor(hit->p_W.x() / 0.5));
          const int ty = static_cast<int>(std::floor(hit->p_W.y() / 0.5));
          rgb = kFloorRgb;
          if ((tx + ty) % 2 != 0)
            for (auto& ch : rgb) ch = static_cast<uint8_t>(ch - 10);
          break;
        }
      }
      rgb = Shade(rgb, hit->normal_W, ray.direction);
      px[0] = rgb[0], px[1] = rgb[1], px[2] = rgb[2];
      obs.label_image[idx] = label;
      const double depth = (hit->p_W - X_WC.translation()).dot(z_W);
      if (depth > options.max_range_m) continue;
      double z = depth;
      if (options.depth_noise) z += noise * options.noise_sigma_m_at_1m * depth * depth;
      if (!(z > 0.0)) continue;
      obs.depth.depth_m[idx] = static_cast<float>(z);
      CloudPoint& cp = obs.cloud.points[idx];
      cp.x = static_cast<float>((u + 0.5 - K.cx_px) / K.fx_px * z);
      cp.y = static_cast<float>((v + 0.5 - K.cy_px) / K.fy_px * z);
      cp.z = static_cast<float>(z);
      cp.r = rgb[0], cp.g = rgb[1], cp.b = rgb[2];
      cp.label = label;
    }
  }
  return obs;
}

ImageRgb8 LabelImage(const Observation& obs) {
  ImageRgb8 img(obs.rgb.width, obs.rgb.height);
  for (int v = 0; v < img.height; ++v) {
    for (int u = 0; u < img.width; ++u) {
      const uint32_t l = obs.label_image[size_t(v) * img.width + u];
      uint8_t* px = img.at(u, v);
      if (l == 0) {
        px[0] = px[1] = px[2] = 0;
        continue;
      }
      // A fixed, well-spread palette (golden-ratio hue steps).
      const double h = std::fmod(l * 0.618033988749895, 1.0) * 6.0;
      const int i = static_cast<int>(h);
      const double f = h - i;
      const double q = 1 - f;
      double r = 0, g = 0, b = 0;
      switch (i % 6) {
        case 0:
          r = 1, g = f, b = 0;
          break;
        case 1:
          r = q, g = 1, b = 0;
          break;
        case 2:
          r = 0, g = 1, b = f;
          break;
        case 3:
          r = 0, g = q, b = 1;
          break;
        case 4:
          r = f, g = 0, b = 1;
          break;
        default:
          r = 1, g = 0, b = q;
          break;
      }
      px[0] = static_cast<uint8_t>(55 + 200 * r);
      px[1] = static_cast<uint8_t>(55 + 200 * g);
      px[2] = static_cast<uint8_t>(55 + 200 * b);
    }
  }
  return img;
}

}  // namespace spatialcot::sim
