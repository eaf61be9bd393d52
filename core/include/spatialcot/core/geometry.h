// Basic geometry in metric frames. Naming follows Drake: p_AB is the position of B in frame A,
// X_AB the pose of frame B in frame A, R_AB its rotation. All lengths in metres, angles in radians.
#pragma once

#include <Eigen/Geometry>
#include <vector>

namespace spatialcot {

using Vector2 = Eigen::Vector2d;
using Vector3 = Eigen::Vector3d;
using Isometry3 = Eigen::Isometry3d;
/// A simple polygon as a counter-clockwise list of vertices (no repeated last vertex).
using Polygon2 = std::vector<Vector2>;

/// A planar pose: position (x, y) in metres and heading yaw in radians (counter-clockwise from +x).
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw_rad = 0.0;

  Vector2 p() const { return {x, y}; }
  /// Maps a point from this pose's body frame into the parent frame.
  Vector2 Transform(const Vector2& p_B) const;
  /// Maps a point from the parent frame into this pose's body frame.
  Vector2 InverseTransform(const Vector2& p_P) const;
  friend bool operator==(const Pose2&, const Pose2&) = default;
};

/// Wraps an angle to (-pi, pi].
double WrapAngle(double angle_rad);

/// The plane {p : n.dot(p) + offset = 0}, with unit normal n.
struct Plane {
  Vector3 normal = Vector3::UnitZ();
  double offset = 0.0;

  /// The plane through `point` with (not necessarily unit) normal `normal`; throws on a zero
  /// normal.
  static Plane FromPointNormal(const Vector3& point, const Vector3& normal);
  double SignedDistance(const Vector3& p) const { return normal.dot(p) + offset; }
};

/// A ray origin + t * direction, t >= 0, direction unit length.
struct Ray {
  Vector3 origin = Vector3::Zero();
  Vector3 direction = Vector3::UnitZ();
};

// Polygon helpers (simple polygons, either orientation unless stated).
double SignedArea(const Polygon2& polygon);
/// Reverses the vertex order when the polygon is clockwise.
Polygon2 MakeCounterClockwise(Polygon2 polygon);
/// True when p is inside or on the boundary (within `tolerance` metres).
bool PolygonContains(const Polygon2& polygon, const Vector2& p, double tolerance = 0.0);
/// Signed distance from p to the polygon boundary: negative inside, positive outside.
double SignedDistanceToPolygon(const Polygon2& polygon, const Vector2& p);
Vector2 PolygonCentroid(const Polygon2& polygon);
/// The four corners (CCW) of a rectangle of size size_m centred at pose.
Polygon2 RectangleCorners(const Pose2& pose, const Vector2& size_m);
/// Axis-aligned bounds of a polygon: {min, max}.
std::pair<Vector2, Vector2> PolygonBounds(const Polygon2& polygon);
/// Euclidean distance from p to the segment ab (a point when a == b).
double DistanceToSegment(const Vector2& p, const Vector2& a, const Vector2& b);
/// True when every vertex turns the same way (either orientation); turns with |cross| < 1e-15
/// (collinear or repeated vertices) are ignored, so fewer than 3 distinct vertices count as convex.
bool IsConvexPolygon(const Polygon2& polygon);
/// True when the segments ab and cd cross at one point interior to both: touching at an end
/// point, and collinear overlap, do not count.
bool SegmentsCrossProperly(const Vector2& a, const Vector2& b, const Vector2& c, const Vector2& d);
/// Gap between the projections of the vertex sets a and b onto `axis` (unit length): > 0 when
/// the intervals are apart, 0 when they touch, minus their overlap otherwise.
double SeparationAlongAxis(const Polygon2& a, const Polygon2& b, const Vector2& axis);
/// Separating-axis test of two convex polygons (either orientation): the largest
/// SeparationAlongAxis over the edge normals of both (edges shorter than 1e-15 skipped). > 0 when
/// they are apart (a lower bound on their distance, exact when the closest features are parallel
/// edges), 0 when they touch, minus the penetration depth (the shortest separating translation)
/// when they overlap. -infinity when neither polygon has an edge.
double ConvexPolygonSeparation(const Polygon2& a, const Polygon2& b);

/// The part of `polygon` where normal . p <= offset (one Sutherland-Hodgman step): the vertices
/// on the kept side, in order, and where an edge crosses the line, the crossing. Exact for a
/// convex polygon; a non-convex one may come back with edges along the line. Fewer than 3
/// vertices kept means nothing of area is left.
Polygon2 ClipToHalfPlane(const Polygon2& polygon, const Vector2& normal, double offset);

/// Convex hull (CCW, no repeated vertex) of 2-D points (Andrew's monotone chain); fewer than 3
/// distinct points give what there is.
Polygon2 ConvexHull(std::vector<Vector2> points);

/// A rectangle: centre pose (yaw of its first axis, in (-pi/2, pi/2]) and side lengths.
struct OrientedRectangle {
  Pose2 pose;
  Vector2 size_m = Vector2::Zero();
};

/// Minimum-area enclosing rectangle of a polygon's vertices (CGAL's min_rectangle_2 on their
/// convex hull: one side lies on a hull edge). The first axis is the direction of the first edge
/// of `polygon`, in its order, that lies on a side, so a rectangle's corners give back its own
/// pose (yaw canonical in (-pi/2, pi/2]) and sides; when different rectangles tie in area (a
/// regular polygon), which one comes back is CGAL's choice. One or two distinct points give a
/// zero-width rectangle along them; the empty polygon a zero rectangle.
OrientedRectangle MinAreaRectangle(const Polygon2& polygon);

/// `rect` (a rectangle enclosing `outline`, e.g. MinAreaRectangle) with each side moved to the
/// median offset of the outline vertices nearest to it and within `band_m` of it. The vertices
/// of a hull of noisy points stand out of the true edge by the noise, and the enclosing rectangle
/// touches the farthest of them; the median is closer to the edge (on the simulator's depth
/// noise the rms side error of object footprints fell from 3.6 to 2.2 mm). The result may cut
/// the outline by a few millimetres.
/// No side moves by more than `max_inset_m`; sides with no vertex in the band stay. Throws
/// std::invalid_argument for band_m <= 0 or max_inset_m < 0.
OrientedRectangle FitRectangleToOutline(const Polygon2& outline, const OrientedRectangle& rect,
                                        double band_m = 0.006, double max_inset_m = 0.004);

/// A circle in the plane.
struct Circle {
  Vector2 centre = Vector2::Zero();
  double radius_m = 0.0;
};

/// Least-squares (algebraic, Kasa) circle through points: for the vertices of a hull of noisy
/// points around a round object, its radius exceeds the true one by a fraction of the noise,
/// where the farthest vertex exceeds it by several times the noise. Fewer than 3 points or
/// (nearly) collinear ones give radius 0.
Circle FitCircle(const std::vector<Vector2>& points);

/// FitCircle, its radius grown where needed so that every point lies within `tolerance_m` of
/// the circle (an outline that is not round, e.g. a plate's visible crescent joined with what
/// stands on it, is still covered). Throws std::invalid_argument for tolerance_m < 0.
Circle FitCoveringCircle(const std::vector<Vector2>& points, double tolerance_m = 0.004);

}  // namespace spatialcot
