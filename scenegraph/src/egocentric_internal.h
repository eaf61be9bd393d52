// Internals of egocentric.cc shared with egocentric_geometric.cc (geometric segmentation).
#pragma once

#include <cstdint>
#include <vector>

#include "spatialcot/scenegraph/egocentric.h"

namespace spatialcot::scenegraph::egocentric_internal {

/// What a label names (from EgocentricOptions::label_categories).
enum class LabelKind : uint8_t { kUnknown, kFloor, kWall, kCeiling, kDoor, kObject };

/// The sampled view: a grid of gw x gh samples, sample (c, r) at pixel (c * stride, r * stride).
struct Samples {
  int gw = 0;
  int gh = 0;
  int stride = 1;
  std::vector<uint8_t> valid;
  std::vector<Vector3> p_W;
  std::vector<float> range_m;
  std::vector<uint32_t> label;
  /// Height above the floor plane (after the floor is found).
  std::vector<float> h_m;
  std::vector<PixelClass> cls;
  size_t size() const { return valid.size(); }
};

/// Geometric mode: marks wall samples (cls = kWall) of tall vertical planar patches.
void MarkGeometricWalls(Samples& s, const EgocentricOptions& o);

/// Geometric mode: pixel-grid Euclidean clusters of the non-floor, non-wall samples at or above
/// obstacle_min_height_m; returns per sample its cluster (-1 none). Clusters whose lowest sample
/// stands above robot_height_m (ceilings, hanging things) are left out.
std::vector<int> GeometricClusters(const Samples& s, const EgocentricOptions& o, int* n_clusters);

}  // namespace spatialcot::scenegraph::egocentric_internal
