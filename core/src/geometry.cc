#include "spatialcot/core/geometry.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace spatialcot {

Vector2 Pose2::Transform(const Vector2& p_B) const {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  return {x + c * p_B.x() - s * p_B.y(), y + s * p_B.x() + c * p_B.y()};
}

Vector2 Pose2::InverseTransform(const Vector2& p_P) const {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  const double dx = p_P.x() - x, dy = p_P.y() - y;
  return {c * dx + s * dy, -s * dx + c * dy};
}

double WrapAngle(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

Plane Plane::FromPointNormal(const Vector3& point, const Vector3& normal) {
  const double n = normal.norm();
  if (!(n > 0.0) || !std::isfinite(n)) {
    throw std::invalid_argument("Plane::FromPointNormal: the normal must be non-zero and finite");
  }
  Plane plane;
  plane.normal = normal / n;
  plane.offset = -plane.normal.dot(point);
  return plane;
}

double SignedArea(const Polygon2& polygon) {
  double a = 0.0;
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    const Vector2& p = polygon[i];
    const Vector2& q = polygon[(i + 1) % n];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

Polygon2 MakeCounterClockwise(Polygon2 polygon) {
  if (SignedArea(polygon) < 0.0) std::reverse(polygon.begin(), polygon.end());
  return polygon;
}

double DistanceToSegment(const Vector2& p, const Vector2& a, const Vector2& b) {
  const Vector2 ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (a + t * ab - p).norm();
}

namespace {
bool InsideStrict(const Polygon2& polygon, const Vector2& p) {
  bool inside = false;
  const size_t n = polygon.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vector2& a = polygon[i];
    const Vector2& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x = (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x();
      if (p.x() < x) inside = !inside;
    }
  }
  return inside;
}
}  // namespace

double SignedDistanceToPolygon(const Polygon2& polygon, const Vector2& p) {
  if (polygon.empty()) return std::numeric_limits<double>::infinity();
  double d = std::numeric_limits<double>::infinity();
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i)
    d = std::min(d, DistanceToSegment(p, polygon[i], polygon[(i + 1) % n]));
  return InsideStrict(polygon, p) ? -d : d;
}

bool PolygonContains(const Polygon2& polygon, const Vector2& p, double tolerance) {
  if (polygon.size() < 3) return false;
  return SignedDistanceToPolygon(polygon, p) <= tolerance;
}

Vector2 PolygonCentroid(const Polygon2& polygon) {
  const double a = SignedArea(polygon);
  if (std::abs(a) < 1e-15) {
    Vector2 c = Vector2::Zero();
    for (const auto& p : polygon) c += p;
    return polygon.empty() ? c : Vector2(c / static_cast<double>(polygon.size()));
  }
  Vector2 c = Vector2::Zero();
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    const Vector2& p = polygon[i];
    const Vector2& q = polygon[(i + 1) % n];
    const double cross = p.x() * q.y() - q.x() * p.y();
    c += (p + q) * cross;
  }
  return c / (6.0 * a);
}

Polygon2 RectangleCorners(const Pose2& pose, const Vector2& size_m) {
  const double hx = 0.5 * size_m.x(), hy = 0.5 * size_m.y();
  return {pose.Transform({-hx, -hy}), pose.Transform({hx, -hy}), pose.Transform({hx, hy}),
          pose.Transform({-hx, hy})};
}

std::pair<Vector2, Vector2> PolygonBounds(const Polygon2& polygon) {
  Vector2 lo = Vector2::Constant(std::numeric_limits<double>::infinity());
  Vector2 hi = -lo;
  for (const auto& p : polygon) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {lo, hi};
}

bool IsConvexPolygon(const Polygon2& polygon) {
  const size_t n = polygon.size();
  int sign = 0;
  for (size_t i = 0; i < n; ++i) {
    const Vector2 a = polygon[(i + 1) % n] - polygon[i];
    const Vector2 b = polygon[(i + 2) % n] - polygon[(i + 1) % n];
    const double cross = a.x() * b.y() - a.y() * b.x();
    if (std::abs(cross) < 1e-15) continue;
    const int s = cross > 0 ? 1 : -1;
    if (sign == 0) sign = s;
    if (s != sign) return false;
  }
  return true;
}

bool SegmentsCrossProperly(const Vector2& a, const Vector2& b, const Vector2& c, const Vector2& d) {
  auto orient = [](const Vector2& p, const Vector2& q, const Vector2& r) {
    return (q - p).x() * (r - p).y() - (q - p).y() * (r - p).x();
  };
  const double d1 = orient(c, d, a), d2 = orient(c, d, b), d3 = orient(a, b, c),
               d4 = orient(a, b, d);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

double SeparationAlongAxis(const Polygon2& a, const Polygon2& b, const Vector2& axis) {
  double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
  for (const auto& c : a) {
    amin = std::min(amin, c.dot(axis));
    amax = std::max(amax, c.dot(axis));
  }
  for (const auto& c : b) {
    bmin = std::min(bmin, c.dot(axis));
    bmax = std::max(bmax, c.dot(axis));
  }
  return std::max(bmin - amax, amin - bmax);
}

double ConvexPolygonSeparation(const Polygon2& a, const Polygon2& b) {
  double max_sep = -std::numeric_limits<double>::infinity();
  for (const Polygon2* poly : {&a, &b}) {
    const size_t n = poly->size();
    for (size_t i = 0; i < n; ++i) {
      const Vector2 e = (*poly)[(i + 1) % n] - (*poly)[i];
      if (e.norm() < 1e-15) continue;
      const Vector2 axis = Vector2(-e.y(), e.x()).normalized();
      max_sep = std::max(max_sep, SeparationAlongAxis(a, b, axis));
    }
  }
  return max_sep;
}

Polygon2 ClipToHalfPlane(const Polygon2& polygon, const Vector2& normal, double offset) {
  Polygon2 out;
  out.reserve(polygon.size() + 1);
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Vector2& a = polygon[i];
    const Vector2& b = polygon[(i + 1) % polygon.size()];
    const double da = normal.dot(a) - offset, db = normal.dot(b) - offset;
    if (da <= 0) out.push_back(a);
    if ((da < 0 && db > 0) || (da > 0 && db < 0)) out.push_back(a + (b - a) * (da / (da - db)));
  }
  return out;
}

// ConvexHull: geometry_cgal.cc (CGAL's convex_hull_2).

// MinAreaRectangle: geometry_cgal.cc (CGAL's min_rectangle_2).

OrientedRectangle FitRectangleToOutline(const Polygon2& outline, const OrientedRectangle& rect,
                                        double band_m, double max_inset_m) {
  if (!(band_m > 0.0)) throw std::invalid_argument("FitRectangleToOutline: band_m must be > 0");
  if (!(max_inset_m >= 0.0))
    throw std::invalid_argument("FitRectangleToOutline: max_inset_m must be >= 0");
  const double c = std::cos(rect.pose.yaw_rad), s = std::sin(rect.pose.yaw_rad);
  const Vector2 half = 0.5 * rect.size_m;
  // Sides: +u, -u, +v, -v; offsets inward from each side.
  std::array<std::vector<double>, 4> inset;
  for (const Vector2& p : outline) {
    const Vector2 q = p - rect.pose.p();
    const double u = c * q.x() + s * q.y(), v = -s * q.x() + c * q.y();
    const std::array<double, 4> d = {half.x() - u, u + half.x(), half.y() - v, v + half.y()};
    const size_t k = static_cast<size_t>(std::min_element(d.begin(), d.end()) - d.begin());
    if (d[k] <= band_m) inset[k].push_back(std::max(0.0, d[k]));
  }
  std::array<double, 4> m = {0, 0, 0, 0};
  for (size_t k = 0; k < 4; ++k) {
    if (inset[k].empty()) continue;
    auto mid = inset[k].begin() + static_cast<std::ptrdiff_t>(inset[k].size() / 2);
    std::nth_element(inset[k].begin(), mid, inset[k].end());
    m[k] = std::min(*mid, max_inset_m);
  }
  // Never shrink a side below a tenth of its length.
  for (size_t axis = 0; axis < 2; ++axis) {
    const double len = rect.size_m[static_cast<int>(axis)];
    const double cut = m[2 * axis] + m[2 * axis + 1];
    if (cut > 0.9 * len) {
      const double f = 0.9 * len / cut;
      m[2 * axis] *= f;
      m[2 * axis + 1] *= f;
    }
  }
  OrientedRectangle out = rect;
  out.size_m = Vector2(rect.size_m.x() - m[0] - m[1], rect.size_m.y() - m[2] - m[3]);
  const double du = 0.5 * (m[1] - m[0]), dv = 0.5 * (m[3] - m[2]);
  out.pose.x = rect.pose.x + c * du - s * dv;
  out.pose.y = rect.pose.y + s * du + c * dv;
  return out;
}

Circle FitCircle(const std::vector<Vector2>& points) {
  Circle circle;
  if (points.size() < 3) return circle;
  // Centre the data for conditioning; solve 2 a x + 2 b y + k = x^2 + y^2 in least squares.
  Vector2 mean = Vector2::Zero();
  for (const Vector2& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  for (const Vector2& p : points) {
    const Vector2 q = p - mean;
    const Eigen::Vector3d row(2.0 * q.x(), 2.0 * q.y(), 1.0);
    ata += row * row.transpose();
    atb += row * q.squaredNorm();
  }
  // (Nearly) collinear points: the spread across their main direction vanishes (the top-left
  // block of the normal matrix is 4 x the points' scatter matrix).
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> spread(
      Eigen::Matrix2d(ata.topLeftCorner<2, 2>()));
  if (!(spread.eigenvalues()(0) > 1e-6 * spread.eigenvalues()(1))) return circle;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(ata);
  if (ldlt.info() != Eigen::Success) return circle;
  const Eigen::Vector3d sol = ldlt.solve(atb);
  const double r2 = sol.z() + sol.x() * sol.x() + sol.y() * sol.y();
  if (!std::isfinite(r2) || r2 <= 0.0) return circle;
  circle.centre = mean + Vector2(sol.x(), sol.y());
  circle.radius_m = std::sqrt(r2);
  return circle;
}

Circle FitCoveringCircle(const std::vector<Vector2>& points, double tolerance_m) {
  if (!(tolerance_m >= 0.0))
    throw std::invalid_argument("FitCoveringCircle: tolerance_m must be >= 0");
  Circle circle = FitCircle(points);
  if (circle.radius_m <= 0.0) return circle;
  for (const Vector2& p : points) {
    circle.radius_m = std::max(circle.radius_m, (p - circle.centre).norm() - tolerance_m);
  }
  return circle;
}

}  // namespace spatialcot
