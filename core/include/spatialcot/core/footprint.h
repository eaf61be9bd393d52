// Exact 2D footprint geometry shared by the world (collision checks), the solvers (feasibility
// checks) and the scene graph: boxes (rotated rectangles) and cylinders (discs), metres.
#pragma once

#include "spatialcot/core/geometry.h"

namespace spatialcot {

enum class ShapeType { kBox, kCylinder };

/// A footprint shape: a box's extents along its own x and y, or a cylinder's diameter (both
/// entries equal).
struct Footprint {
  ShapeType shape = ShapeType::kBox;
  Vector2 size_m = Vector2::Constant(0.1);

  static Footprint Box(double size_x_m, double size_y_m) {
    return {ShapeType::kBox, {size_x_m, size_y_m}};
  }
  static Footprint Disc(double diameter_m) {
    return {ShapeType::kCylinder, {diameter_m, diameter_m}};
  }
  double radius_m() const { return 0.5 * size_m.x(); }
  /// Radius of the circle that encloses the footprint.
  double BoundingRadius() const;
  double Area() const;
};

/// Signed distance between two placed footprints: the gap when they are apart (> 0), minus the
/// penetration depth (the shortest translation that separates them) when they overlap (< 0), 0
/// when they touch. Exact for box-box (separating axes), box-disc and disc-disc at any yaw.
double FootprintSignedDistance(const Footprint& a, const Pose2& pose_a, const Footprint& b,
                               const Pose2& pose_b);

/// True when the footprints overlap or come closer than clearance_m.
bool FootprintsOverlap(const Footprint& a, const Pose2& pose_a, const Footprint& b,
                       const Pose2& pose_b, double clearance_m = 0.0);

/// How far the footprint sticks out of a polygon region: max over its boundary of the signed
/// distance to the region (<= 0 when inside). Exact for boxes (corners) and discs on convex
/// regions; for a disc in a non-convex region it is exact up to the region's reflex vertices.
double FootprintExcursion(const Footprint& f, const Pose2& pose, const Polygon2& region);

/// Separation of a placed footprint from a polygon region (either orientation): >= 0 when they
/// do not overlap (touching allowed), < 0 when they do. Discs: the exact signed distance (the gap,
/// or minus the penetration depth). Boxes on a convex region: ConvexPolygonSeparation of the
/// corners and the region (> 0: a lower bound on the gap; < 0: minus the penetration depth).
/// Boxes on a non-convex region: 0 when apart, else the signed distance of the deepest box corner
/// inside the region, at most -1e-6 (also when only edges cross or a region vertex is inside).
double FootprintRegionSeparation(const Footprint& f, const Pose2& pose, const Polygon2& region);

/// True when p (parent frame) lies on the placed footprint, boundary included: |x| <= size_x / 2
/// and |y| <= size_y / 2 in the box's frame, or |p - centre| <= radius for a disc.
bool FootprintContainsPoint(const Footprint& f, const Pose2& pose, const Vector2& p);

/// Signed distance from p (parent frame) to the placed footprint: the distance when outside
/// (> 0), minus the distance to the boundary when inside (< 0), 0 on it. Exact.
double FootprintPointSignedDistance(const Footprint& f, const Pose2& pose, const Vector2& p);

/// Half extents, along the parent frame's axes, of the axis-aligned box that bounds the placed
/// footprint (a disc: its radius on both axes).
Vector2 FootprintHalfExtents(const Footprint& f, const Pose2& pose);

/// The footprint's outline (4 corners for a box, `segments` points for a disc), CCW.
Polygon2 FootprintOutline(const Footprint& f, const Pose2& pose, int segments = 32);

}  // namespace spatialcot
