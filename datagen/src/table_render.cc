// The ray casting of sim/src/render.cc (Render, CastRayImpl, HitBox, HitCylinder, Shade), its
// arithmetic kept expression for expression so that every pixel gets the same doubles; what
// changes is which tests run. A test whose primitive cannot be on the pixel's ray is skipped:
// an object whose bounding sphere's projection (with a margin of pixels) misses the pixel fails
// sim's bounding-sphere test there, an edge band or a table top whose projection misses it is
// not hit there. Skipping tests that find nothing leaves the first hit, and so the pixel, as it
// was.
#include "table_render.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "spatialcot/sim/categories.h"

namespace spatialcot::datagen::internal {
namespace {

// sim/src/render.cc's constants.
constexpr double kTableThicknessM = 0.04;
constexpr double kEps = 1e-9;
constexpr std::array<uint8_t, 3> kTableRgb{156, 118, 84};
constexpr std::array<uint8_t, 3> kFloorRgb{112, 112, 118};
constexpr std::array<uint8_t, 3> kBackgroundRgb{58, 60, 66};
constexpr std::array<uint8_t, 3> kUnknownRgb{128, 128, 128};

// Culling: tiles of pixels, and the margin around a projected bound (far more than rounding).
constexpr int kTile = 16;
constexpr double kMarginPx = 2.0;

struct LocalHit {
  double t = std::numeric_limits<double>::infinity();
  Vector3 normal_L = Vector3::UnitZ();
  bool top = false;
};

LocalHit HitBox(const Vector3& o, const Vector3& d, const Vector3& lo, const Vector3& hi) {
  LocalHit hit;
  double t_enter = -std::numeric_limits<double>::infinity();
  double t_exit = std::numeric_limits<double>::infinity();
  int enter_axis = -1;
  double enter_sign = 0.0;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (o[k] < lo[k] || o[k] > hi[k]) return hit;
      continue;
    }
    double t1 = (lo[k] - o[k]) / d[k];
    double t2 = (hi[k] - o[k]) / d[k];
    double sign = -1.0;
    if (t1 > t2) {
      std::swap(t1, t2);
      sign = 1.0;
    }
    if (t1 > t_enter) {
      t_enter = t1;
      enter_axis = k;
      enter_sign = sign;
    }
    t_exit = std::min(t_exit, t2);
  }
  if (enter_axis < 0 || t_enter > t_exit || t_enter <= kEps) return hit;
  hit.t = t_enter;
  hit.normal_L = Vector3::Zero();
  hit.normal_L[enter_axis] = enter_sign;
  hit.top = enter_axis == 2 && enter_sign > 0;
  return hit;
}

LocalHit HitCylinder(const Vector3& o, const Vector3& d, double r, double h) {
  LocalHit hit;
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-15) {
    const double b = 2.0 * (o.x() * d.x() + o.y() * d.y());
    const double c = o.x() * o.x() + o.y() * o.y() - r * r;
    const double disc = b * b - 4 * a * c;
    if (disc >= 0.0) {
      const double sq = std::sqrt(disc);
      for (const double t : {(-b - sq) / (2 * a), (-b + sq) / (2 * a)}) {
        if (t <= kEps || t >= hit.t) continue;
        const double z = o.z() + t * d.z();
        if (z < 0.0 || z > h) continue;
        const Vector3 p = o + t * d;
        hit.t = t;
        hit.normal_L = Vector3(p.x(), p.y(), 0.0).normalized();
        hit.top = false;
        break;
      }
    }
  }
  if (std::abs(d.z()) > 1e-15) {
    for (const double zc : {h, 0.0}) {
      const double t = (zc - o.z()) / d.z();
      if (t <= kEps || t >= hit.t) continue;
      const Vector3 p = o + t * d;
      if (p.x() * p.x() + p.y() * p.y() > r * r) continue;
      hit.t = t;
      hit.normal_L = Vector3(0.0, 0.0, zc > 0.0 ? 1.0 : -1.0);
      hit.top = zc > 0.0;
    }
  }
  return hit;
}

// lround for the shaded channels (0 <= x < 2^52): the integer part plus one from a fraction of
// at least a half (x - trunc(x) is exact). std::lround, inlined.
inline uint8_t RoundChannel(double x) {
  const int64_t i = static_cast<int64_t>(x);
  return static_cast<uint8_t>(i + ((x - static_cast<double>(i)) >= 0.5 ? 1 : 0));
}

std::array<uint8_t, 3> Shade(std::array<uint8_t, 3> rgb, const Vector3& n, const Vector3& view) {
  static const Vector3 light = Vector3(-0.35, -0.45, 1.0).normalized();
  const double diffuse = std::max(0.0, n.dot(light));
  const double facing = std::max(0.0, -n.dot(view));
  const double k = std::min(1.0, 0.30 + 0.60 * diffuse + 0.15 * facing);
  std::array<uint8_t, 3> out;
  for (int i = 0; i < 3; ++i) out[i] = RoundChannel(rgb[i] * k);
  return out;
}

bool InsidePolygon(const Polygon2& poly, const Vector2& p) {
  bool inside = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vector2& a = poly[i];
    const Vector2& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

// sim's per-object preparation (Prepared).
struct Prepared {
  double c = 1.0, s = 0.0;
  Vector3 base_W = Vector3::Zero();
  Vector3 sphere_W = Vector3::Zero();
  double sphere_r2 = 0.0;
};

// A table edge: sim's per-pixel values of it, computed once (the same doubles).
struct Edge {
  Vector2 a;
  Vector2 e;
  Vector3 n;
};

// The pixel rectangle [u0, u1] x [v0, v1] that the projection of the points covers, widened by
// the margin; the whole image when a point is not in front of the camera.
struct PixelBox {
  int u0 = 0, v0 = 0, u1 = -1, v1 = -1;
};

PixelBox ProjectedBox(const PinholeCamera& camera, const std::vector<Vector3>& points_W) {
  const int W = camera.width_px();
  const int H = camera.height_px();
  PixelBox whole{0, 0, W - 1, H - 1};
  const Isometry3 X_CW = camera.X_WC().inverse();
  const CameraIntrinsics& K = camera.intrinsics();
  double lo_u = std::numeric_limits<double>::infinity(), hi_u = -lo_u;
  double lo_v = lo_u, hi_v = -lo_u;
  for (const Vector3& p_W : points_W) {
    const Vector3 p = X_CW * p_W;
    if (!(p.z() > 1e-3)) return whole;
    const double u = K.fx_px * p.x() / p.z() + K.cx_px;
    const double v = K.fy_px * p.y() / p.z() + K.cy_px;
    lo_u = std::min(lo_u, u), hi_u = std::max(hi_u, u);
    lo_v = std::min(lo_v, v), hi_v = std::max(hi_v, v);
  }
  // Pixel (u, v) has its centre at (u + 0.5, v + 0.5).
  PixelBox b;
  b.u0 = static_cast<int>(std::max(0.0, std::floor(lo_u - kMarginPx - 0.5)));
  b.v0 = static_cast<int>(std::max(0.0, std::floor(lo_v - kMarginPx - 0.5)));
  b.u1 = static_cast<int>(std::min(W - 1.0, std::ceil(hi_u + kMarginPx - 0.5)));
  b.v1 = static_cast<int>(std::min(H - 1.0, std::ceil(hi_v + kMarginPx - 0.5)));
  return b;
}

bool Overlaps(const PixelBox& b, int u0, int v0, int u1, int v1) {
  return b.u0 <= u1 && u0 <= b.u1 && b.v0 <= v1 && v0 <= b.v1;
}

}  // namespace

PixelRays::PixelRays(const PinholeCamera& camera) : origin_(camera.X_WC().translation()) {
  const Eigen::Matrix3d R = camera.X_WC().linear();
  const CameraIntrinsics& K = camera.intrinsics();
  column_.resize(static_cast<size_t>(camera.width_px()) * 3);
  row_.resize(static_cast<size_t>(camera.height_px()) * 3);
  for (int u = 0; u < camera.width_px(); ++u) {
    const double x = (u + 0.5 - K.cx_px) / K.fx_px;
    for (int i = 0; i < 3; ++i) column_[static_cast<size_t>(u) * 3 + i] = R(i, 0) * x;
  }
  for (int v = 0; v < camera.height_px(); ++v) {
    const double y = (v + 0.5 - K.cy_px) / K.fy_px;
    for (int i = 0; i < 3; ++i) row_[static_cast<size_t>(v) * 3 + i] = R(i, 1) * y;
  }
  for (int i = 0; i < 3; ++i) last_[i] = R(i, 2) * 1.0;
}

TableFrame RenderTable(const TabletopScene& scene, const PinholeCamera& camera, bool draw_floor) {
  const int W = camera.width_px(), H = camera.height_px();
  TableFrame frame;
  frame.rgb = ImageRgb8(W, H);
  frame.label_image.assign(static_cast<size_t>(W) * H, 0);
  std::vector<std::array<uint8_t, 3>> colours;
  std::vector<Prepared> prep;
  std::vector<PixelBox> object_box;
  for (const TableObject& o : scene.objects) {
    const sim::CategoryInfo* c = sim::FindCategory(o.category);
    colours.push_back(c ? c->rgb : kUnknownRgb);
    Prepared p;
    p.c = std::cos(o.pose.yaw_rad);
    p.s = std::sin(o.pose.yaw_rad);
    p.base_W = Vector3(o.pose.x, o.pose.y, scene.BaseHeight(o.id));
    p.sphere_W = p.base_W + Vector3(0, 0, 0.5 * o.size_m.z());
    const double r = o.BoundingRadius();
    p.sphere_r2 = r * r + 0.25 * o.size_m.z() * o.size_m.z() + 1e-12;
    prep.push_back(p);
    // The cube around the bounding sphere holds every point the sphere test lets through.
    const double R = std::sqrt(p.sphere_r2) * (1.0 + 1e-9) + 1e-9;
    std::vector<Vector3> corners;
    for (int k = 0; k < 8; ++k) {
      corners.push_back(p.sphere_W + Vector3((k & 1) ? R : -R, (k & 2) ? R : -R, (k & 4) ? R : -R));
    }
    object_box.push_back(ProjectedBox(camera, corners));
  }
  const Polygon2& poly = scene.table.polygon_T;
  const double area_sign = SignedArea(poly) >= 0 ? 1.0 : -1.0;
  std::vector<Edge> edges;
  std::vector<PixelBox> edge_box;
  std::vector<Vector3> top_corners;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vector2 a = poly[i], b = poly[(i + 1) % poly.size()];
    const Vector2 e = b - a;
    const Vector2 n2 = area_sign * Vector2(e.y(), -e.x()).normalized();
    edges.push_back({a, e, Vector3(n2.x(), n2.y(), 0.0)});
    edge_box.push_back(ProjectedBox(camera, {Vector3(a.x(), a.y(), 0.0), Vector3(b.x(), b.y(), 0.0),
                                             Vector3(a.x(), a.y(), -kTableThicknessM),
                                             Vector3(b.x(), b.y(), -kTableThicknessM)}));
    top_corners.emplace_back(a.x(), a.y(), 0.0);
  }
  const PixelBox top_box = ProjectedBox(camera, top_corners);
  const PixelRays rays(camera);

  std::vector<int> tile_objects;
  std::vector<int> tile_edges;
  for (int tv = 0; tv < H; tv += kTile) {
    for (int tu = 0; tu < W; tu += kTile) {
      const int tu1 = std::min(W, tu + kTile) - 1;
      const int tv1 = std::min(H, tv + kTile) - 1;
      tile_objects.clear();
      tile_edges.clear();
      for (size_t i = 0; i < object_box.size(); ++i) {
        if (Overlaps(object_box[i], tu, tv, tu1, tv1)) tile_objects.push_back(static_cast<int>(i));
      }
      for (size_t i = 0; i < edge_box.size(); ++i) {
        if (Overlaps(edge_box[i], tu, tv, tu1, tv1)) tile_edges.push_back(static_cast<int>(i));
      }
      const bool tile_top = Overlaps(top_box, tu, tv, tu1, tv1);
      for (int v = tv; v <= tv1; ++v) {
        for (int u = tu; u <= tu1; ++u) {
          Ray ray;
          ray.origin = rays.origin();
          ray.direction = rays.Direction(u, v);
          // CastRayImpl: the first hit. kind 0 object, 1 table, 2 floor.
          bool hit = false;
          int kind = 0;
          double best_t = 0.0;
          int object = -1;
          LocalHit object_hit;
          Vector3 normal_W = Vector3::UnitZ();
          Vector3 p_W = Vector3::Zero();
          for (const int i : tile_objects) {
            const TableObject& o = scene.objects[static_cast<size_t>(i)];
            const Prepared& pr = prep[static_cast<size_t>(i)];
            const Vector3 oc = pr.sphere_W - ray.origin;
            const double tc = oc.dot(ray.direction);
            if (oc.squaredNorm() - tc * tc > pr.sphere_r2) continue;
            const Vector3 q = ray.origin - pr.base_W;
            const Vector3 o_L(pr.c * q.x() + pr.s * q.y(), -pr.s * q.x() + pr.c * q.y(), q.z());
            const Vector3 d_L(pr.c * ray.direction.x() + pr.s * ray.direction.y(),
                              -pr.s * ray.direction.x() + pr.c * ray.direction.y(),
                              ray.direction.z());
            LocalHit lh;
            if (o.shape == ShapeType::kBox) {
              const Vector3 half(0.5 * o.size_m.x(), 0.5 * o.size_m.y(), 0.0);
              lh = HitBox(o_L, d_L, Vector3(-half.x(), -half.y(), 0.0),
                          Vector3(half.x(), half.y(), o.size_m.z()));
            } else {
              lh = HitCylinder(o_L, d_L, 0.5 * o.size_m.x(), o.size_m.z());
            }
            if (!std::isfinite(lh.t)) continue;
            if (!hit || lh.t < best_t) {
              hit = true;
              kind = 0;
              best_t = lh.t;
              object = i;
              object_hit = lh;
            }
          }
          if (hit) {
            const Prepared& pr = prep[static_cast<size_t>(object)];
            const Vector3& nl = object_hit.normal_L;
            normal_W = Vector3(pr.c * nl.x() - pr.s * nl.y(), pr.s * nl.x() + pr.c * nl.y(), nl.z());
          }
          if (tile_top && std::abs(ray.direction.z()) > 1e-15) {
            const double t = -ray.origin.z() / ray.direction.z();
            if (t > kEps && (!hit || t < best_t)) {
              const Vector3 p = ray.origin + t * ray.direction;
              if (InsidePolygon(poly, p.head<2>())) {
                hit = true;
                kind = 1;
                best_t = t;
                normal_W = Vector3(0.0, 0.0, ray.origin.z() > 0 ? 1.0 : -1.0);
              }
            }
          }
          for (const int i : tile_edges) {
            const Edge& edge = edges[static_cast<size_t>(i)];
            const Vector3& n = edge.n;
            const double denom = n.dot(ray.direction);
            if (std::abs(denom) < 1e-15) continue;
            const Vector3 a3(edge.a.x(), edge.a.y(), 0.0);
            const double t = (a3 - ray.origin).dot(n) / denom;
            if (t <= kEps || (hit && t >= best_t)) continue;
            const Vector3 p = ray.origin + t * ray.direction;
            const double s = (p.head<2>() - edge.a).dot(edge.e) / edge.e.squaredNorm();
            if (s < 0.0 || s > 1.0 || p.z() > 0.0 || p.z() < -kTableThicknessM) continue;
            hit = true;
            kind = 1;
            best_t = t;
            normal_W = denom < 0 ? n : Vector3(-n);
          }
          if (draw_floor && std::abs(ray.direction.z()) > 1e-15) {
            const double t = (-scene.table.height_m - ray.origin.z()) / ray.direction.z();
            if (t > kEps && (!hit || t < best_t)) {
              hit = true;
              kind = 2;
              best_t = t;
              p_W = ray.origin + t * ray.direction;
              normal_W = Vector3::UnitZ();
            }
          }
          uint8_t* px = frame.rgb.at(u, v);
          if (!hit) {
            px[0] = kBackgroundRgb[0], px[1] = kBackgroundRgb[1], px[2] = kBackgroundRgb[2];
            continue;
          }
          std::array<uint8_t, 3> rgb = kTableRgb;
          uint32_t label = 0;
          if (kind == 0) {
            rgb = colours[static_cast<size_t>(object)];
            label = static_cast<uint32_t>(object + 1);
          } else if (kind == 2) {
            const int tx = static_cast<int>(std::floor(p_W.x() / 0.5));
            const int ty = static_cast<int>(std::floor(p_W.y() / 0.5));
            rgb = kFloorRgb;
            if ((tx + ty) % 2 != 0)
              for (auto& ch : rgb) ch = static_cast<uint8_t>(ch - 10);
          }
          rgb = Shade(rgb, normal_W, ray.direction);
          px[0] = rgb[0], px[1] = rgb[1], px[2] = rgb[2];
          frame.label_image[static_cast<size_t>(v) * W + u] = label;
        }
      }
    }
  }
  return frame;
}

}  // namespace spatialcot::datagen::internal
