// Internal helpers of the scenegraph module (not installed).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "spatialcot/core/geometry.h"

namespace spatialcot::scenegraph::internal {

using spatialcot::ConvexHull;

/// Hull of the leftmost and rightmost point of each `bin_m` row of the points: the convex hull
/// up to the row quantization, in linear time.
Polygon2 ConvexHullBinned(const std::vector<Vector2>& points, double bin_m);

/// True when p lies inside the convex CCW polygon with every edge moved outwards by margin.
bool InsideConvexGrown(const Polygon2& hull, const Vector2& p, double margin);

/// Indices of the neighbours within `radius_m` of each point (kd-tree, PCL), self excluded.
std::vector<std::vector<int>> RadiusNeighbours(const std::vector<Eigen::Vector3f>& points,
                                               double radius_m, int max_neighbours);

}  // namespace spatialcot::scenegraph::internal
