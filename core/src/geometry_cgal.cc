// The geometry helpers of geometry.h that CGAL has the algorithm for. Only the inexact-
// construction kernel (exact predicates) is used here: a hull's vertices are input points, and a
// rectangle's corners are only used to choose its side directions (its extents are measured from
// the polygon's own vertices).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/min_quadrilateral_2.h>

#include <algorithm>
#include <cmath>
#include <iterator>

#include "spatialcot/core/geometry.h"

namespace spatialcot {

Polygon2 ConvexHull(std::vector<Vector2> points) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<Kernel::Point_2> in;
  in.reserve(points.size());
  for (const Vector2& p : points) in.emplace_back(p.x(), p.y());
  // Fewer than 3 distinct points: what there is, sorted (as the hull of collinear points, which
  // convex_hull_2 gives as its two ends).
  std::sort(in.begin(), in.end());
  in.erase(std::unique(in.begin(), in.end()), in.end());
  Polygon2 out;
  if (in.size() < 3) {
    for (const auto& p : in) out.emplace_back(p.x(), p.y());
    return out;
  }
  std::vector<Kernel::Point_2> hull;
  hull.reserve(in.size());
  // Counter-clockwise from the lexicographically smallest point, extreme points only.
  CGAL::convex_hull_2(in.begin(), in.end(), std::back_inserter(hull));
  const auto first = std::min_element(hull.begin(), hull.end());
  std::rotate(hull.begin(), first, hull.end());
  out.reserve(hull.size());
  for (const auto& p : hull) out.emplace_back(p.x(), p.y());
  return out;
}

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

// The rectangle with first axis along the unit vector `e` that encloses `points` tightly, its
// yaw made canonical in (-pi/2, pi/2].
OrientedRectangle EnclosingAlong(const Polygon2& points, Vector2 e) {
  e.normalize();
  const Vector2 f(-e.y(), e.x());
  double a0 = 1e300, a1 = -1e300, b0 = 1e300, b1 = -1e300;
  for (const Vector2& p : points) {
    a0 = std::min(a0, p.dot(e));
    a1 = std::max(a1, p.dot(e));
    b0 = std::min(b0, p.dot(f));
    b1 = std::max(b1, p.dot(f));
  }
  const Vector2 c = e * (0.5 * (a0 + a1)) + f * (0.5 * (b0 + b1));
  double yaw = std::atan2(e.y(), e.x());
  while (yaw > M_PI / 2) yaw -= M_PI;
  while (yaw <= -M_PI / 2) yaw += M_PI;
  OrientedRectangle r;
  r.pose = Pose2{c.x(), c.y(), yaw};
  r.size_m = Vector2(a1 - a0, b1 - b0);
  return r;
}

// Relative tolerance for "this polygon edge lies on that rectangle side": the rectangle's corners
// are inexact constructions, a few ulps off the lines through the polygon's vertices.
constexpr double kOnSideTolerance = 1e-9;

}  // namespace

OrientedRectangle MinAreaRectangle(const Polygon2& polygon) {
  if (polygon.empty()) return OrientedRectangle{};
  const Polygon2 hull = ConvexHull(polygon);
  if (hull.size() < 3) {
    // A point or a segment: the segment's direction (x for a point), zero width.
    const Vector2 e = hull.size() == 2 ? Vector2(hull[1] - hull[0]) : Vector2(1, 0);
    return EnclosingAlong(polygon, e.norm() < 1e-12 ? Vector2(1, 0) : e);
  }
  std::vector<Kernel::Point_2> in;
  in.reserve(hull.size());
  for (const Vector2& p : hull) in.emplace_back(p.x(), p.y());
  std::vector<Kernel::Point_2> corners;
  CGAL::min_rectangle_2(in.begin(), in.end(), std::back_inserter(corners));
  if (corners.size() != 4) return EnclosingAlong(polygon, hull[1] - hull[0]);
  // CGAL's rectangle has a side on a hull edge. Of the edges of `polygon` (in its own order) that
  // lie on a side, the first gives the first axis, so that a rectangle's own outline comes back
  // with its own yaw and sides (the two readings of one rectangle differ only in that choice).
  Vector2 c[4];
  for (int k = 0; k < 4; ++k)
    c[k] = Vector2(CGAL::to_double(corners[k].x()), CGAL::to_double(corners[k].y()));
  const double scale = std::max((c[2] - c[0]).norm(), 1e-300);
  const auto on_side = [&](const Vector2& p, const Vector2& q) {
    for (int k = 0; k < 4; ++k) {
      const Vector2 a = c[k], b = c[(k + 1) % 4];
      const Vector2 d = (b - a).normalized();
      const auto off = [&](const Vector2& x) {
        return std::abs(d.x() * (x - a).y() - d.y() * (x - a).x());
      };
      if (off(p) <= kOnSideTolerance * scale && off(q) <= kOnSideTolerance * scale) return true;
    }
    return false;
  };
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    const Vector2 e = polygon[(i + 1) % n] - polygon[i];
    if (e.norm() < 1e-12) continue;
    if (on_side(polygon[i], polygon[(i + 1) % n])) return EnclosingAlong(polygon, e);
  }
  return EnclosingAlong(polygon, c[1] - c[0]);
}

}  // namespace spatialcot
