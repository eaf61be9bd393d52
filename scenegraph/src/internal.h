// Internal helpers of the scenegraph module (not installed).
#pragma once

#include <Eigen/Cholesky>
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

namespace spatialcot::scenegraph::internal {

/// The pixels of one segment of an organized W x H image over its bounding box: the position of
/// each pixel in the segment's list, -1 for pixels not in it. Segment-sized scratch instead of
/// image-sized: first touches of fresh pages cost about 10 us each on this machine kind, and
/// image-sized buffers made a cold build several times a warm one.
struct PixelBox {
  int W = 0, u0 = 0, v0 = 0, w = 0, h = 0;
  std::vector<int> index;
  /// Fills the box for `pixels` (indices v * W + u).
  void Set(int width, const std::vector<int>& pixels);
  /// The position of image pixel k in the segment's list, or -1.
  int At(int k) const {
    const int u = k % W - u0, v = k / W - v0;
    if (u < 0 || v < 0 || u >= w || v >= h) return -1;
    return index[size_t(v) * w + u];
  }
};

/// The range, at a pixel of one segment of an organized W x H image, of the plane fitted (least
/// squares, range linear in the pixel offsets du, dv) to the ranges of the segment's pixels
/// within `radius_px` of it: the builder's footprint depth filter. Window sums come from
/// integral images over the segment's bounding box, so a point costs a few lookups whatever the
/// radius (the direct sum read (2r + 1)^2 pixels per point and was half of a build on mOSD
/// test55). The normal matrix has integer entries and is the same as the direct sum's exactly.
class SegmentRangePlaneFit {
 public:
  SegmentRangePlaneFit(int width, int height, int radius_px);
  /// The segment: its pixel indices (v * width + u) and their ranges (`range[j]` of
  /// `pixels[j]`); both must outlive the fits.
  void SetSegment(const std::vector<int>& pixels, const std::vector<double>& range);
  /// The fitted range at the segment's `j`-th pixel, or NaN when the window has fewer than 6 of the
  /// segment's pixels or the fit is degenerate (then the point is not moved). A slope is fitted
  /// only along a direction the window spans at least 3 pixels of.
  double FittedRange(int j) const;

 private:
  static constexpr int kChannels = 9;  // 1, x, y, xx, yy, xy, r, xr, yr (x, y from the box corner)
  struct Sums {
    double s[kChannels];
  };
  int W_, H_, r_;
  int bu_ = 0, bv_ = 0, bw_ = 0, bh_ = 0;  // bounding box
  double r_ref_ = 0.0;                     // ranges are summed relative to this
  const std::vector<int>* pixels_ = nullptr;
  const std::vector<double>* range_ = nullptr;
  std::vector<Sums> integral_;    // (bw + 1) x (bh + 1)
  std::vector<int> cols_prefix_;  // per row, prefix count of columns present in the window
  std::vector<int> rows_prefix_;  // per column, prefix count of rows present in the window
  // The last normal matrix and its factorization: most windows are whole (the same matrix).
  mutable Eigen::Matrix3d last_ata_ = Eigen::Matrix3d::Zero();
  mutable Eigen::LDLT<Eigen::Matrix3d> last_ldlt_;
  mutable bool last_ok_ = false;
  mutable bool have_last_ = false;
};

}  // namespace spatialcot::scenegraph::internal
