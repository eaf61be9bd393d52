#include "spatialcot/core/footprint.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace spatialcot {
namespace {

// Distance from p to a box (0 inside), and the signed distance (negative inside).
double BoxSignedDistance(const Vector2& half, const Pose2& pose, const Vector2& p_P) {
  const Vector2 p = pose.InverseTransform(p_P);
  const Vector2 q = p.cwiseAbs() - half;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(std::max(q.x(), q.y()), 0.0);
  return outside + inside;
}

double BoxBox(const Footprint& a, const Pose2& pa, const Footprint& b, const Pose2& pb) {
  const Polygon2 ca = RectangleCorners(pa, a.size_m);
  const Polygon2 cb = RectangleCorners(pb, b.size_m);
  // Separating axes: the edge normals of both rectangles. The largest separation along an axis
  // decides overlap; when all overlap, the smallest overlap is the penetration depth (exact for
  // convex polygons).
  double max_sep = -std::numeric_limits<double>::infinity();
  for (const double yaw : {pa.yaw_rad, pb.yaw_rad}) {
    for (int k = 0; k < 2; ++k) {
      const double ang = yaw + k * M_PI / 2;
      max_sep =
          std::max(max_sep, SeparationAlongAxis(ca, cb, Vector2(std::cos(ang), std::sin(ang))));
    }
  }
  if (max_sep < 0.0) return max_sep;  // overlapping: minus the penetration depth
  // Apart: the distance is attained between a vertex and an edge.
  double d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      d = std::min(d, DistanceToSegment(cb[j], ca[i], ca[(i + 1) % 4]));
      d = std::min(d, DistanceToSegment(ca[j], cb[i], cb[(i + 1) % 4]));
    }
  }
  return d;
}

}  // namespace

double Footprint::BoundingRadius() const {
  return shape == ShapeType::kCylinder ? radius_m() : 0.5 * size_m.norm();
}

double Footprint::Area() const {
  return shape == ShapeType::kCylinder ? M_PI * radius_m() * radius_m() : size_m.x() * size_m.y();
}

double FootprintSignedDistance(const Footprint& a, const Pose2& pa, const Footprint& b,
                               const Pose2& pb) {
  const bool disc_a = a.shape == ShapeType::kCylinder;
  const bool disc_b = b.shape == ShapeType::kCylinder;
  if (disc_a && disc_b) return (pa.p() - pb.p()).norm() - a.radius_m() - b.radius_m();
  if (disc_a) return FootprintPointSignedDistance(b, pb, pa.p()) - a.radius_m();
  if (disc_b) return FootprintPointSignedDistance(a, pa, pb.p()) - b.radius_m();
  return BoxBox(a, pa, b, pb);
}

bool FootprintsOverlap(const Footprint& a, const Pose2& pa, const Footprint& b, const Pose2& pb,
                       double clearance_m) {
  return FootprintSignedDistance(a, pa, b, pb) < clearance_m;
}

double FootprintExcursion(const Footprint& f, const Pose2& pose, const Polygon2& region) {
  if (f.shape == ShapeType::kCylinder) {
    return SignedDistanceToPolygon(region, pose.p()) + f.radius_m();
  }
  double worst = -std::numeric_limits<double>::infinity();
  for (const auto& c : RectangleCorners(pose, f.size_m)) {
    worst = std::max(worst, SignedDistanceToPolygon(region, c));
  }
  return worst;
}

double FootprintRegionSeparation(const Footprint& f, const Pose2& pose, const Polygon2& region) {
  if (f.shape == ShapeType::kCylinder)
    return SignedDistanceToPolygon(region, pose.p()) - f.radius_m();
  const Polygon2 box = RectangleCorners(pose, f.size_m);
  if (IsConvexPolygon(region)) return ConvexPolygonSeparation(box, region);
  // Non-convex region: a boolean test; the negative measure is the deepest box corner inside.
  double deepest = 0.0;
  bool inside = false;
  for (const auto& c : box) {
    const double sd = SignedDistanceToPolygon(region, c);
    if (sd < 0) {
      inside = true;
      deepest = std::min(deepest, sd);
    }
  }
  for (const auto& v : region) {
    const Vector2 q = pose.InverseTransform(v);
    if (std::abs(q.x()) < 0.5 * f.size_m.x() && std::abs(q.y()) < 0.5 * f.size_m.y()) inside = true;
  }
  for (size_t i = 0; i < 4 && !inside; ++i)
    for (size_t j = 0; j < region.size() && !inside; ++j)
      if (SegmentsCrossProperly(box[i], box[(i + 1) % 4], region[j],
                                region[(j + 1) % region.size()]))
        inside = true;
  return inside ? std::min(deepest, -1e-6) : 0.0;
}

bool FootprintContainsPoint(const Footprint& f, const Pose2& pose, const Vector2& p) {
  if (f.shape == ShapeType::kCylinder) return (p - pose.p()).norm() <= f.radius_m();
  const Vector2 q = pose.InverseTransform(p);
  return std::abs(q.x()) <= 0.5 * f.size_m.x() && std::abs(q.y()) <= 0.5 * f.size_m.y();
}

double FootprintPointSignedDistance(const Footprint& f, const Pose2& pose, const Vector2& p) {
  if (f.shape == ShapeType::kCylinder) return (p - pose.p()).norm() - f.radius_m();
  return BoxSignedDistance(0.5 * f.size_m, pose, p);
}

Vector2 FootprintHalfExtents(const Footprint& f, const Pose2& pose) {
  if (f.shape == ShapeType::kCylinder) return Vector2::Constant(f.radius_m());
  const double c = std::abs(std::cos(pose.yaw_rad)), s = std::abs(std::sin(pose.yaw_rad));
  const double hx = 0.5 * f.size_m.x(), hy = 0.5 * f.size_m.y();
  return {c * hx + s * hy, s * hx + c * hy};
}

Polygon2 FootprintOutline(const Footprint& f, const Pose2& pose, int segments) {
  if (f.shape == ShapeType::kBox) return RectangleCorners(pose, f.size_m);
  Polygon2 out;
  for (int i = 0; i < segments; ++i) {
    const double t = 2.0 * M_PI * i / segments;
    out.emplace_back(pose.x + f.radius_m() * std::cos(t), pose.y + f.radius_m() * std::sin(t));
  }
  return out;
}

}  // namespace spatialcot
