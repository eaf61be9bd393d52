// The ray casting of sim/src/render.cc (Render, CastRayImpl), with sim's own ray tests and shading
// (sim/ray_primitives.h), the rest of its arithmetic kept expression for expression so that every
// pixel gets the same doubles; what changes is which tests run. A test whose primitive cannot be on
// the pixel's ray is skipped: an object whose bounding sphere's projection (with a margin of
// pixels) misses the pixel fails sim's bounding-sphere test there, an edge band or a table top
// whose projection misses it is not hit there. Skipping tests that find nothing leaves the first
// hit, and so the pixel, as it was.
#include "table_render.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "spatialcot/sim/categories.h"
#include "spatialcot/sim/ray_primitives.h"

namespace spatialcot::datagen::internal {
namespace {

using sim::ray::HitBox;
using sim::ray::HitCylinder;
using sim::ray::InsidePolygon;
using sim::ray::kBackgroundRgb;
using sim::ray::kEps;
using sim::ray::kFloorRgb;
using sim::ray::kTableRgb;
using sim::ray::kTableThicknessM;
using sim::ray::kUnknownRgb;
using sim::ray::LocalHit;
using sim::ray::ShadeFactor;

// Culling: tiles of pixels, and the margin around a projected bound (far more than rounding).
constexpr int kTile = 16;
constexpr double kMarginPx = 2.0;

// static_cast<int>(std::floor(x)), without a call where |x| < 2^31 (the floor tiles near the
// table; sim's expression for the rest).
inline int FloorToInt(double x) {
  if (!(std::abs(x) < 2147483647.0)) return static_cast<int>(std::floor(x));
  const int i = static_cast<int>(x);
  return static_cast<double>(i) > x ? i - 1 : i;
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

__attribute__((target_clones("avx2", "default"))) void ShadeRow(const uint8_t* __restrict base,
                                                                const double* __restrict factor,
                                                                uint8_t* __restrict out, size_t n) {
  for (size_t j = 0; j < n; ++j) {
    // std::lround(x) for 0 <= x < 2^31: the integer part plus one from a fraction of at least
    // a half (x - trunc(x) is exact).
    const double x = base[j] * factor[j];
    const int i = static_cast<int>(x);
    out[j] = static_cast<uint8_t>(i + ((x - static_cast<double>(i)) >= 0.5 ? 1 : 0));
  }
}

namespace {

std::vector<double> Centres(int n) {
  std::vector<double> c(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) c[static_cast<size_t>(i)] = i + 0.5;
  return c;
}

// ((i + 0.5) / image) * camera: PixelCentre, then PinholeCamera::NormalizedToPixel.
std::vector<double> NormalizedCentres(int image, int camera) {
  std::vector<double> c(static_cast<size_t>(image));
  for (int i = 0; i < image; ++i) c[static_cast<size_t>(i)] = ((i + 0.5) / image) * camera;
  return c;
}

}  // namespace

PixelRays::PixelRays(const PinholeCamera& camera)
    : PixelRays(camera, Centres(camera.width_px()), Centres(camera.height_px())) {}

PixelRays::PixelRays(const PinholeCamera& camera, int image_width, int image_height)
    : PixelRays(camera, NormalizedCentres(image_width, camera.width_px()),
                NormalizedCentres(image_height, camera.height_px())) {}

PixelRays::PixelRays(const PinholeCamera& camera, const std::vector<double>& u_px,
                     const std::vector<double>& v_px)
    : origin_(camera.X_WC().translation()) {
  // RayThroughPixel: d_C = ((u - cx) / fx, (v - cy) / fy, 1).
  const Eigen::Matrix3d R = camera.X_WC().linear();
  const CameraIntrinsics& K = camera.intrinsics();
  for (auto& c : column_) c.resize(u_px.size());
  row_.resize(v_px.size() * 3);
  for (size_t u = 0; u < u_px.size(); ++u) {
    const double x = (u_px[u] - K.cx_px) / K.fx_px;
    for (int i = 0; i < 3; ++i) column_[i][u] = R(i, 0) * x;
  }
  for (size_t v = 0; v < v_px.size(); ++v) {
    const double y = (v_px[v] - K.cy_px) / K.fy_px;
    for (int i = 0; i < 3; ++i) row_[v * 3 + i] = R(i, 1) * y;
  }
  for (int i = 0; i < 3; ++i) last_[i] = R(i, 2) * 1.0;
}

// Built also for AVX2 (chosen at run time where the processor has it): 4 divisions at a time
// instead of 2. Divisions, square roots and sums are correctly rounded either way, and ISO C++
// contracts nothing into FMAs: the same doubles.
__attribute__((target_clones("avx2", "default"))) void PixelRays::Row(int v, double* __restrict dx,
                                                                      double* __restrict dy,
                                                                      double* __restrict dz) const {
  const size_t r = static_cast<size_t>(v) * 3;
  const double ry = row_[r], ry1 = row_[r + 1], ry2 = row_[r + 2];
  const double l0 = last_[0], l1 = last_[1], l2 = last_[2];
  const double* __restrict c0 = column_[0].data();
  const double* __restrict c1 = column_[1].data();
  const double* __restrict c2 = column_[2].data();
  const size_t n = column_[0].size();
  for (size_t u = 0; u < n; ++u) {
    const double x = (c0[u] + ry) + l0;
    const double y = (c1[u] + ry1) + l1;
    const double z = (c2[u] + ry2) + l2;
    const double norm = std::sqrt((x * x + y * y) + z * z);
    dx[u] = x / norm;
    dy[u] = y / norm;
    dz[u] = z / norm;
  }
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

  // Per tile (kTile x kTile pixels): the objects and edges whose box overlaps it, in scene
  // order, and whether the table top's does.
  const int tiles_u = (W + kTile - 1) / kTile;
  const int tiles_v = (H + kTile - 1) / kTile;
  std::vector<std::vector<int>> tile_objects(static_cast<size_t>(tiles_u) * tiles_v);
  std::vector<std::vector<int>> tile_edges(tile_objects.size());
  std::vector<uint8_t> tile_top(tile_objects.size(), 0);
  for (int tv = 0; tv < tiles_v; ++tv) {
    for (int tu = 0; tu < tiles_u; ++tu) {
      const int u0 = tu * kTile, v0 = tv * kTile;
      const int u1 = std::min(W, u0 + kTile) - 1, v1 = std::min(H, v0 + kTile) - 1;
      const size_t t = static_cast<size_t>(tv) * tiles_u + tu;
      for (size_t i = 0; i < object_box.size(); ++i) {
        if (Overlaps(object_box[i], u0, v0, u1, v1)) tile_objects[t].push_back(static_cast<int>(i));
      }
      for (size_t i = 0; i < edge_box.size(); ++i) {
        if (Overlaps(edge_box[i], u0, v0, u1, v1)) tile_edges[t].push_back(static_cast<int>(i));
      }
      tile_top[t] = Overlaps(top_box, u0, v0, u1, v1) ? 1 : 0;
    }
  }
  // One row at a time: the rays, and the floor's and table plane's ray parameters, for every
  // pixel of the row in vectorized loops (the same operations as per pixel), then each pixel.
  std::vector<double> dir_x(static_cast<size_t>(W)), dir_y(dir_x.size()), dir_z(dir_x.size());
  std::vector<double> floor_t(dir_x.size()), top_t(dir_x.size());
  // Per channel of the row: the colour before shading and the shading factor (1 for the
  // background, which is not shaded).
  std::vector<uint8_t> base(dir_x.size() * 3);
  std::vector<double> factor(base.size());
  const Vector3 origin = rays.origin();
  const double floor_num = -scene.table.height_m - origin.z();
  const double top_num = -origin.z();
  for (int v = 0; v < H; ++v) {
    rays.Row(v, dir_x.data(), dir_y.data(), dir_z.data());
    {
      const double* __restrict dz = dir_z.data();
      double* __restrict ft = floor_t.data();
      double* __restrict tt = top_t.data();
      for (size_t u = 0; u < dir_z.size(); ++u) {
        ft[u] = floor_num / dz[u];
        tt[u] = top_num / dz[u];
      }
    }
    const size_t tile_row = static_cast<size_t>(v / kTile) * tiles_u;
    for (int u = 0; u < W; ++u) {
      const size_t tile = tile_row + static_cast<size_t>(u / kTile);
      Ray ray;
      ray.origin = origin;
      ray.direction = Vector3(dir_x[static_cast<size_t>(u)], dir_y[static_cast<size_t>(u)],
                              dir_z[static_cast<size_t>(u)]);
      // CastRayImpl: the first hit. kind 0 object, 1 table, 2 floor.
      bool hit = false;
      int kind = 0;
      double best_t = 0.0;
      int object = -1;
      LocalHit object_hit;
      Vector3 normal_W = Vector3::UnitZ();
      Vector3 p_W = Vector3::Zero();
      for (const int i : tile_objects[tile]) {
        const TableObject& o = scene.objects[static_cast<size_t>(i)];
        const Prepared& pr = prep[static_cast<size_t>(i)];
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
      const bool vertical = std::abs(ray.direction.z()) > 1e-15;
      if (tile_top[tile] && vertical) {
        const double t = top_t[static_cast<size_t>(u)];  // -ray.origin.z() / ray.direction.z()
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
      for (const int i : tile_edges[tile]) {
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
      if (draw_floor && vertical) {
        // (-table.height_m - ray.origin.z()) / ray.direction.z()
        const double t = floor_t[static_cast<size_t>(u)];
        if (t > kEps && (!hit || t < best_t)) {
          hit = true;
          kind = 2;
          best_t = t;
          p_W = ray.origin + t * ray.direction;
          normal_W = Vector3::UnitZ();
        }
      }
      uint8_t* px = base.data() + static_cast<size_t>(u) * 3;
      double* k = factor.data() + static_cast<size_t>(u) * 3;
      if (!hit) {
        px[0] = kBackgroundRgb[0], px[1] = kBackgroundRgb[1], px[2] = kBackgroundRgb[2];
        k[0] = k[1] = k[2] = 1.0;  // x * 1.0 is x: the background as it is
        continue;
      }
      std::array<uint8_t, 3> rgb = kTableRgb;
      uint32_t label = 0;
      if (kind == 0) {
        rgb = colours[static_cast<size_t>(object)];
        label = static_cast<uint32_t>(object + 1);
      } else if (kind == 2) {
        const int tx = FloorToInt(p_W.x() / 0.5);
        const int ty = FloorToInt(p_W.y() / 0.5);
        rgb = kFloorRgb;
        if ((tx + ty) % 2 != 0)
          for (auto& ch : rgb) ch = static_cast<uint8_t>(ch - 10);
      }
      px[0] = rgb[0], px[1] = rgb[1], px[2] = rgb[2];
      k[0] = k[1] = k[2] = ShadeFactor(normal_W, ray.direction);
      frame.label_image[static_cast<size_t>(v) * W + u] = label;
    }
    ShadeRow(base.data(), factor.data(), frame.rgb.at(0, v), base.size());
  }
  return frame;
}

}  // namespace spatialcot::datagen::internal
