// 2-D hull and rectangle helpers.
#include <algorithm>
#include <cmath>
#include <limits>

#include "internal.h"

namespace spatialcot::scenegraph::internal {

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

}  // namespace spatialcot::scenegraph::internal
