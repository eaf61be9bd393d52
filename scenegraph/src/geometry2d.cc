// 2-D hull and rectangle helpers.
#include <algorithm>
#include <cmath>
#include <limits>

#include "internal.h"

namespace spatialcot::scenegraph::internal {

Polygon2 ConvexHull(std::vector<Vector2> pts) {
  std::sort(pts.begin(), pts.end(), [](const Vector2& a, const Vector2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  auto cross = [](const Vector2& o, const Vector2& a, const Vector2& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Vector2> h(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  return h;
}

Polygon2 ConvexHullBinned(const std::vector<Vector2>& points, double bin_m) {
  if (points.size() < 64) return ConvexHull(points);
  double y0 = points[0].y(), y1 = y0;
  for (const auto& p : points) {
    y0 = std::min(y0, p.y());
    y1 = std::max(y1, p.y());
  }
  const size_t nb = std::min<size_t>(static_cast<size_t>((y1 - y0) / bin_m) + 1, 100000);
  const double inv = (nb - 1) / std::max(y1 - y0, 1e-12);
  std::vector<int> lo(nb, -1), hi(nb, -1);
  for (size_t i = 0; i < points.size(); ++i) {
    const size_t b = std::min(nb - 1, static_cast<size_t>((points[i].y() - y0) * inv));
    if (lo[b] < 0 || points[i].x() < points[lo[b]].x()) lo[b] = static_cast<int>(i);
    if (hi[b] < 0 || points[i].x() > points[hi[b]].x()) hi[b] = static_cast<int>(i);
  }
  std::vector<Vector2> extreme;
  for (size_t b = 0; b < nb; ++b) {
    if (lo[b] >= 0) extreme.push_back(points[lo[b]]);
    if (hi[b] >= 0 && hi[b] != lo[b]) extreme.push_back(points[hi[b]]);
  }
  return ConvexHull(std::move(extreme));
}

bool InsideConvexGrown(const Polygon2& hull, const Vector2& p, double margin) {
  const size_t n = hull.size();
  for (size_t i = 0; i < n; ++i) {
    const Vector2& a = hull[i];
    const Vector2& b = hull[(i + 1) % n];
    const Vector2 e = b - a;
    const double len = e.norm();
    if (len < 1e-12) continue;
    // CCW: inside is to the left; outward distance = cross(e, p - a) < 0.
    const double cross = e.x() * (p.y() - a.y()) - e.y() * (p.x() - a.x());
    if (cross < -margin * len) return false;
  }
  return true;
}

void MinAreaRectangle(const Polygon2& hull, Pose2* pose, Vector2* size_m) {
  if (hull.empty()) {
    *pose = Pose2{};
    *size_m = Vector2::Zero();
    return;
  }
  double best_area = std::numeric_limits<double>::infinity();
  const size_t n = hull.size();
  for (size_t i = 0; i < std::max<size_t>(n, 1); ++i) {
    Vector2 e = n >= 2 ? Vector2(hull[(i + 1) % n] - hull[i]) : Vector2(1, 0);
    if (e.norm() < 1e-12) e = Vector2(1, 0);
    e.normalize();
    const Vector2 f(-e.y(), e.x());
    double a0 = 1e300, a1 = -1e300, b0 = 1e300, b1 = -1e300;
    for (const auto& p : hull) {
      a0 = std::min(a0, p.dot(e));
      a1 = std::max(a1, p.dot(e));
      b0 = std::min(b0, p.dot(f));
      b1 = std::max(b1, p.dot(f));
    }
    const double area = (a1 - a0) * (b1 - b0);
    if (area < best_area - 1e-15) {
      best_area = area;
      const Vector2 c = e * (0.5 * (a0 + a1)) + f * (0.5 * (b0 + b1));
      double yaw = std::atan2(e.y(), e.x());
      Vector2 size(a1 - a0, b1 - b0);
      // Canonical: yaw in (-pi/2, pi/2].
      while (yaw > M_PI / 2) yaw -= M_PI;
      while (yaw <= -M_PI / 2) yaw += M_PI;
      *pose = Pose2{c.x(), c.y(), yaw};
      *size_m = size;
    }
  }
}

}  // namespace spatialcot::scenegraph::internal
