// The geometry helpers of geometry.h that CGAL has the algorithm for. Only the inexact-
// construction kernel (exact predicates) is used here: a hull's vertices are input points.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_2.h>

#include <algorithm>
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

}  // namespace spatialcot
