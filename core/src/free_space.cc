// Exact free space with CGAL (the only translation unit of core that includes CGAL): polygon
// sets over the exact-construction kernel, Minkowski sums by reduced convolution for the region's
// erosion, convex hulls for the grown obstacles.
#include "spatialcot/core/free_space.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/minkowski_sum_2.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>

namespace spatialcot {
namespace {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using FT = Kernel::FT;
using Point = Kernel::Point_2;
using Polygon = CGAL::Polygon_2<Kernel>;
using PolygonWH = CGAL::Polygon_with_holes_2<Kernel>;
using PolygonSet = CGAL::Polygon_set_2<Kernel>;
// Hulls of double points need exact predicates only: their vertices are input points.
using HullKernel = CGAL::Exact_predicates_inexact_constructions_kernel;

constexpr double kInf = std::numeric_limits<double>::infinity();

// A convex shape as core points (a box's corners, a disc's centre) grown by a disc of `radius`.
struct RoundedCore {
  std::vector<Vector2> core;
  double radius = 0.0;
};

RoundedCore CoreOf(const Footprint& f, const Pose2& pose) {
  if (f.shape == ShapeType::kCylinder) return {{pose.p()}, f.radius_m()};
  return {RectangleCorners(pose, f.size_m), 0.0};
}

void CheckFootprint(const Footprint& f, const Pose2& pose, const std::string& what) {
  if (!f.size_m.allFinite() || f.size_m.x() < 0.0 || f.size_m.y() < 0.0) {
    throw std::invalid_argument("free space: " + what + " needs a finite size >= 0");
  }
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.yaw_rad)) {
    throw std::invalid_argument("free space: " + what + " has a non-finite pose");
  }
}

// The sides of the regular polygon that replaces a disc of radius rho: the fewest (a multiple
// of 4, at least 8, at most disc_segments) whose excess rho (1 / cos(pi / n) - 1) is at most
// disc_error_m.
int DiscSides(double rho, const FreeSpaceOptions& options) {
  int n = 8;
  while (n < options.disc_segments &&
         rho * (1.0 / std::cos(M_PI / n) - 1.0) > options.disc_error_m) {
    n += 4;
  }
  return std::min(n, options.disc_segments);
}

// The vertices of the regular polygon that replaces the disc of radius rho about the origin
// (circumscribed or inscribed, with a relative margin far above the rounding of cos / sin).
std::vector<Vector2> DiscPolygonVertices(double rho, const FreeSpaceOptions& options) {
  const int n = DiscSides(rho, options);
  const double half = M_PI / n;
  const double r = options.disc_polygon == DiscPolygon::kCircumscribed
                       ? rho / std::cos(half) * (1.0 + 1e-12)
                       : rho * (1.0 - 1e-12);
  std::vector<Vector2> out;
  out.reserve(n);
  // Edges face +x, +y, -x, -y (vertices at odd multiples of pi / n, n a multiple of 4).
  for (int i = 0; i < n; ++i) {
    const double t = (2 * i + 1) * half;
    out.emplace_back(r * std::cos(t), r * std::sin(t));
  }
  return out;
}

// The convex hull of the points (CGAL's convex_hull_2, exact predicates), as an exact CCW
// polygon.
Polygon HullPolygon(const std::vector<Vector2>& points) {
  std::vector<HullKernel::Point_2> in;
  in.reserve(points.size());
  for (const Vector2& p : points) in.emplace_back(p.x(), p.y());
  std::vector<HullKernel::Point_2> hull;
  CGAL::convex_hull_2(in.begin(), in.end(), std::back_inserter(hull));
  Polygon out;
  for (const auto& p : hull) out.push_back(Point(p.x(), p.y()));
  return out;
}

// shape ⊕ disc(radius + extra) as an exact convex polygon (all sums of core points and the
// disc polygon's vertices; the core alone when the radius is 0 and it has an area).
Polygon GrownConvex(const std::vector<Vector2>& core, double radius,
                    const FreeSpaceOptions& options) {
  if (radius <= 0.0 && core.size() >= 3) return HullPolygon(core);
  const std::vector<Vector2> disc = DiscPolygonVertices(std::max(radius, 0.0), options);
  std::vector<Vector2> sums;
  sums.reserve(core.size() * disc.size());
  for (const Vector2& c : core)
    for (const Vector2& d : disc) sums.push_back(c + d);
  return HullPolygon(sums);
}

// The positions p where the footprint (core_a about its centre, radius_a) at p comes closer
// than `gap` to the obstacle: core_b ⊕ (-core_a) ⊕ disc(radius_a + radius_b + gap).
Polygon GrownObstacle(const RoundedCore& a, const RoundedCore& b, double gap,
                      const FreeSpaceOptions& options) {
  std::vector<Vector2> core;
  core.reserve(a.core.size() * b.core.size());
  for (const Vector2& pb : b.core)
    for (const Vector2& pa : a.core) core.push_back(pb - pa);
  return GrownConvex(core, a.radius + b.radius + gap, options);
}

// A simple polygon from the caller: finite, >= 3 distinct vertices, not crossing itself, CCW.
Polygon ExactSimplePolygon(const Polygon2& polygon, const std::string& what) {
  Polygon out;
  for (const Vector2& v : polygon) {
    if (!v.allFinite())
      throw std::invalid_argument("free space: " + what + " has a non-finite vertex");
    const Point p(v.x(), v.y());
    if (out.size() > 0 && *(out.vertices_end() - 1) == p) continue;
    out.push_back(p);
  }
  while (out.size() > 1 && *out.vertices_begin() == *(out.vertices_end() - 1)) {
    out.erase(out.vertices_end() - 1);
  }
  if (out.size() < 3) {
    throw std::invalid_argument("free space: " + what + " needs >= 3 distinct vertices");
  }
  if (!out.is_simple()) throw std::invalid_argument("free space: " + what + " crosses itself");
  const CGAL::Orientation o = out.orientation();
  if (o == CGAL::COLLINEAR) throw std::invalid_argument("free space: " + what + " has no area");
  if (o == CGAL::CLOCKWISE) out.reverse_orientation();
  return out;
}

Vector2 ToVector(const Point& p) { return {CGAL::to_double(p.x()), CGAL::to_double(p.y())}; }

Polygon2 ToPolygon2(const Polygon& p) {
  Polygon2 out;
  out.reserve(p.size());
  for (auto v = p.vertices_begin(); v != p.vertices_end(); ++v) out.push_back(ToVector(*v));
  return out;
}

// A convex region eroded by the convex polygon k: each edge's half-plane moved in by k's
// extent along the edge's outward normal (Sutherland-Hodgman clipping). Computed in double with
// the lines moved in by 1e-11 m more than the rounding can take, so the polygon is inside the
// exact erosion and has no constructed (lazy) vertices: later Boolean operations compare input
// points only, which the interval filter decides without exact arithmetic.
PolygonSet ErodeConvex(const Polygon2& region, const std::vector<Vector2>& k) {
  Polygon2 poly = region;
  const size_t n = region.size();
  for (size_t e = 0; e < n && poly.size() >= 3; ++e) {
    const Vector2& a = region[e];
    const Vector2& b = region[(e + 1) % n];
    const Vector2 d = b - a;
    if (d.norm() < 1e-15) continue;
    const Vector2 normal = Vector2(d.y(), -d.x()) / d.norm();  // outward for CCW
    double reach = -kInf;
    for (const Vector2& v : k) reach = std::max(reach, normal.dot(v));
    poly = ClipToHalfPlane(poly, normal, normal.dot(a) - reach - 1e-11);
  }
  Polygon clipped;
  for (size_t i = 0; i < poly.size(); ++i) {
    if ((poly[i] - poly[(i + 1) % poly.size()]).norm() < 1e-12) continue;  // repeated
    clipped.push_back(Point(poly[i].x(), poly[i].y()));
  }
  PolygonSet out;
  if (clipped.size() >= 3 && clipped.is_simple() &&
      clipped.orientation() == CGAL::COUNTERCLOCKWISE) {
    out.insert(clipped);
  }
  return out;
}

// The positions p where core ⊕ disc(radius) placed at p lies inside `region`. Convex regions:
// ErodeConvex. Others: the holes of (bounding box minus region) ⊕ (-K).
PolygonSet Erode(const Polygon& region, const RoundedCore& shape, double margin,
                 const FreeSpaceOptions& options) {
  if (region.is_convex()) {
    const Polygon k = GrownConvex(shape.core, shape.radius + margin, options);
    std::vector<Vector2> kd;
    kd.reserve(k.size());
    for (auto v = k.vertices_begin(); v != k.vertices_end(); ++v) kd.push_back(ToVector(*v));
    return ErodeConvex(ToPolygon2(region), kd);
  }
  std::vector<Vector2> neg;
  neg.reserve(shape.core.size());
  for (const Vector2& c : shape.core) neg.push_back(-c);
  // -K: negation is a half turn, so the hull stays counter-clockwise.
  const Polygon minus_k = GrownConvex(neg, shape.radius + margin, options);
  const CGAL::Bbox_2 rb = region.bbox();
  const CGAL::Bbox_2 kb = minus_k.bbox();
  const double pad = std::max({kb.xmax() - kb.xmin(), kb.ymax() - kb.ymin(), 0.01}) + 0.1;
  Polygon box;
  box.push_back(Point(rb.xmin() - pad, rb.ymin() - pad));
  box.push_back(Point(rb.xmax() + pad, rb.ymin() - pad));
  box.push_back(Point(rb.xmax() + pad, rb.ymax() + pad));
  box.push_back(Point(rb.xmin() - pad, rb.ymax() + pad));
  Polygon hole = region;
  hole.reverse_orientation();
  PolygonWH outside(box);
  outside.add_hole(hole);
  const PolygonWH grown = CGAL::minkowski_sum_2(outside, minus_k);
  PolygonSet out;
  for (auto h = grown.holes_begin(); h != grown.holes_end(); ++h) {
    Polygon inside = *h;
    if (inside.is_clockwise_oriented()) inside.reverse_orientation();
    out.join(inside);
  }
  return out;
}

// The point of segment ab nearest q, exactly.
Point NearestOnSegment(const Point& a, const Point& b, const Point& q) {
  const Kernel::Vector_2 ab = b - a;
  const FT t = (q - a) * ab;
  if (t <= 0) return a;
  const FT l = ab.squared_length();
  if (t >= l) return b;
  return a + ab * (t / l);
}

}  // namespace

struct FreeSpace::Impl {
  PolygonSet set;
  Footprint footprint;
  double yaw_rad = 0.0;
  FreeSpaceOptions options;
  // Cached from `set`: the polygons exactly and in double, with their bounds.
  std::vector<PolygonWH> exact;
  std::vector<PolygonWithHoles2> polygons;
  std::vector<std::pair<Vector2, Vector2>> bounds;

  void Cache() {
    exact.clear();
    set.polygons_with_holes(std::back_inserter(exact));
    polygons.clear();
    bounds.clear();
    for (const PolygonWH& p : exact) {
      PolygonWithHoles2 d;
      d.outer = ToPolygon2(p.outer_boundary());
      for (auto h = p.holes_begin(); h != p.holes_end(); ++h) d.holes.push_back(ToPolygon2(*h));
      bounds.push_back(PolygonBounds(d.outer));
      polygons.push_back(std::move(d));
    }
  }
  std::shared_ptr<const Impl> With(PolygonSet s) const {
    auto out = std::make_shared<Impl>();
    out->set = std::move(s);
    out->footprint = footprint;
    out->yaw_rad = yaw_rad;
    out->options = options;
    out->Cache();
    return out;
  }
};

void FreeSpaceOptions::Validate() const {
  if (!(clearance_m >= 0.0) || !std::isfinite(clearance_m)) {
    throw std::invalid_argument("FreeSpaceOptions::clearance_m must be finite and >= 0");
  }
  if (!(edge_margin_m >= 0.0) || !std::isfinite(edge_margin_m)) {
    throw std::invalid_argument("FreeSpaceOptions::edge_margin_m must be finite and >= 0");
  }
  if (disc_segments < 8 || disc_segments > 1024 || disc_segments % 4 != 0) {
    throw std::invalid_argument(
        "FreeSpaceOptions::disc_segments must be a multiple of 4 in [8, 1024]");
  }
  if (!(disc_error_m >= 0.0) || !std::isfinite(disc_error_m)) {
    throw std::invalid_argument("FreeSpaceOptions::disc_error_m must be finite and >= 0");
  }
  if (!(disc_tolerance_m > 0.0) || !std::isfinite(disc_tolerance_m)) {
    throw std::invalid_argument("FreeSpaceOptions::disc_tolerance_m must be finite and > 0");
  }
}

FreeSpace::FreeSpace() : impl_(std::make_shared<Impl>()) {}
FreeSpace::FreeSpace(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

bool FreeSpace::empty() const { return impl_->exact.empty(); }

double FreeSpace::Area() const {
  FT area = 0;
  for (const PolygonWH& p : impl_->exact) {
    area += p.outer_boundary().area();
    for (auto h = p.holes_begin(); h != p.holes_end(); ++h) area += h->area();  // CW: negative
  }
  return CGAL::to_double(area);
}

bool FreeSpace::Contains(const Vector2& p) const {
  const Point q(p.x(), p.y());
  for (size_t k = 0; k < impl_->exact.size(); ++k) {
    const auto& [lo, hi] = impl_->bounds[k];
    if (p.x() < lo.x() || p.y() < lo.y() || p.x() > hi.x() || p.y() > hi.y()) continue;
    const PolygonWH& pwh = impl_->exact[k];
    if (pwh.outer_boundary().bounded_side(q) == CGAL::ON_UNBOUNDED_SIDE) continue;
    bool in_hole = false;
    for (auto h = pwh.holes_begin(); h != pwh.holes_end() && !in_hole; ++h) {
      in_hole = h->bounded_side(q) == CGAL::ON_BOUNDED_SIDE;
    }
    if (!in_hole) return true;
  }
  return false;
}

std::optional<Vector2> FreeSpace::Nearest(const Vector2& p) const {
  if (empty()) return std::nullopt;
  if (Contains(p)) return p;
  // The boundary edges within a rounding step of the nearest in double, then exactly.
  struct Edge {
    const Point* a;
    const Point* b;
    double d;
  };
  std::vector<Edge> edges;
  double best = kInf;
  auto scan = [&](const Polygon& poly, const Polygon2& poly_d) {
    const size_t n = poly_d.size();
    for (size_t i = 0; i < n; ++i) {
      const double d = DistanceToSegment(p, poly_d[i], poly_d[(i + 1) % n]);
      if (d > best + 1e-9) continue;
      best = std::min(best, d);
      edges.push_back({&poly[i], &poly[(i + 1) % n], d});
    }
  };
  for (size_t k = 0; k < impl_->exact.size(); ++k) {
    const PolygonWH& pwh = impl_->exact[k];
    scan(pwh.outer_boundary(), impl_->polygons[k].outer);
    size_t j = 0;
    for (auto h = pwh.holes_begin(); h != pwh.holes_end(); ++h, ++j) {
      scan(*h, impl_->polygons[k].holes[j]);
    }
  }
  const Point q(p.x(), p.y());
  std::optional<Point> nearest;
  FT nearest_d2 = 0;
  for (const Edge& e : edges) {
    if (e.d > best + 1e-9) continue;
    const Point c = NearestOnSegment(*e.a, *e.b, q);
    const FT d2 = CGAL::squared_distance(c, q);
    if (!nearest || d2 < nearest_d2) {
      nearest = c;
      nearest_d2 = d2;
    }
  }
  return ToVector(*nearest);
}

std::optional<Vector2> FreeSpace::Nearest(const Vector2& p, double min_distance_m) const {
  if (!(min_distance_m >= 0.0) || !std::isfinite(min_distance_m)) {
    throw std::invalid_argument("FreeSpace::Nearest: min_distance_m must be finite and >= 0");
  }
  if (!p.allFinite()) throw std::invalid_argument("FreeSpace::Nearest: the point is not finite");
  if (min_distance_m == 0.0) return Nearest(p);
  const std::optional<Vector2> first = Nearest(p);
  if (!first || (*first - p).norm() >= min_distance_m) return first;
  Polygon2 disc;
  for (const Vector2& v : DiscPolygonVertices(min_distance_m, impl_->options)) {
    disc.push_back(p + v);
  }
  return SubtractCentres(disc).Nearest(p);
}

FreeSpace FreeSpace::Within(const Polygon2& zone, double margin_m) const {
  if (!(margin_m >= 0.0) || !std::isfinite(margin_m)) {
    throw std::invalid_argument("FreeSpace::Within: margin_m must be finite and >= 0");
  }
  const Polygon z = ExactSimplePolygon(zone, "zone");
  if (empty()) return *this;
  PolygonSet s = impl_->set;
  s.intersection(Erode(z, CoreOf(impl_->footprint, Pose2{0, 0, impl_->yaw_rad}),
                       margin_m + kSafetyMargin_m, impl_->options));
  return FreeSpace(impl_->With(std::move(s)));
}

FreeSpace FreeSpace::IntersectCentres(const Polygon2& polygon) const {
  const Polygon z = ExactSimplePolygon(polygon, "polygon");
  if (empty()) return *this;
  PolygonSet s = impl_->set;
  s.intersection(z);
  return FreeSpace(impl_->With(std::move(s)));
}

FreeSpace FreeSpace::SubtractCentres(const Polygon2& polygon) const {
  return SubtractCentres(std::vector<Polygon2>{polygon});
}

FreeSpace FreeSpace::SubtractCentres(const std::vector<Polygon2>& polygons) const {
  std::vector<Polygon> exact;
  exact.reserve(polygons.size());
  for (const Polygon2& p : polygons) exact.push_back(ExactSimplePolygon(p, "polygon"));
  if (empty() || exact.empty()) return *this;
  PolygonSet removed;
  removed.join(exact.begin(), exact.end());
  PolygonSet s = impl_->set;
  s.difference(removed);
  return FreeSpace(impl_->With(std::move(s)));
}

FreeSpace FreeSpace::Without(const PlacedFootprint& obstacle) const {
  return Without(std::vector<PlacedFootprint>{obstacle}, impl_->options.clearance_m);
}

FreeSpace FreeSpace::Without(const std::vector<PlacedFootprint>& obstacles,
                             double clearance_m) const {
  if (!(clearance_m >= 0.0) || !std::isfinite(clearance_m)) {
    throw std::invalid_argument("FreeSpace::Without: clearance_m must be finite and >= 0");
  }
  for (const PlacedFootprint& o : obstacles) CheckFootprint(o.footprint, o.pose, "an obstacle");
  if (empty() || obstacles.empty()) return *this;
  const RoundedCore a = CoreOf(impl_->footprint, Pose2{0, 0, impl_->yaw_rad});
  std::vector<Polygon> grown;
  grown.reserve(obstacles.size());
  for (const PlacedFootprint& o : obstacles) {
    grown.push_back(GrownObstacle(a, CoreOf(o.footprint, o.pose), clearance_m + kSafetyMargin_m,
                                  impl_->options));
  }
  PolygonSet blocked;
  blocked.join(grown.begin(), grown.end());
  PolygonSet s = impl_->set;
  s.difference(blocked);
  return FreeSpace(impl_->With(std::move(s)));
}

std::vector<PolygonWithHoles2> FreeSpace::Polygons() const { return impl_->polygons; }

FreeSpace ComputeFreeSpace(const Polygon2& region, const std::vector<PlacedFootprint>& obstacles,
                           const Footprint& footprint, double yaw_rad,
                           const FreeSpaceOptions& options) {
  options.Validate();
  CheckFootprint(footprint, Pose2{0, 0, yaw_rad}, "the footprint");
  for (const PlacedFootprint& o : obstacles) CheckFootprint(o.footprint, o.pose, "an obstacle");
  const Polygon r = ExactSimplePolygon(region, "region");
  const RoundedCore a = CoreOf(footprint, Pose2{0, 0, yaw_rad});

  auto impl = std::make_shared<FreeSpace::Impl>();
  impl->footprint = footprint;
  impl->yaw_rad = yaw_rad;
  impl->options = options;
  impl->set = Erode(r, a, options.edge_margin_m + kSafetyMargin_m, options);
  if (!impl->set.is_empty() && !obstacles.empty()) {
    // Only obstacles whose grown polygon reaches the eroded region's bounds matter.
    CGAL::Bbox_2 fb;
    std::vector<PolygonWH> parts;
    impl->set.polygons_with_holes(std::back_inserter(parts));
    for (const PolygonWH& p : parts) fb += p.outer_boundary().bbox();
    std::vector<Polygon> grown;
    grown.reserve(obstacles.size());
    const double gap = options.clearance_m + kSafetyMargin_m;
    for (const PlacedFootprint& o : obstacles) {
      Polygon g = GrownObstacle(a, CoreOf(o.footprint, o.pose), gap, options);
      if (CGAL::do_overlap(g.bbox(), fb)) grown.push_back(std::move(g));
    }
    if (!grown.empty()) {
      PolygonSet blocked;
      blocked.join(grown.begin(), grown.end());
      impl->set.difference(blocked);
    }
  }
  impl->Cache();
  return FreeSpace(std::move(impl));
}

std::optional<Circle> LargestFreeDisc(const Polygon2& region,
                                      const std::vector<PlacedFootprint>& obstacles,
                                      const FreeSpaceOptions& options) {
  options.Validate();
  auto space = [&](double diameter) {
    return ComputeFreeSpace(region, obstacles, Footprint::Disc(diameter), 0.0, options);
  };
  FreeSpace best = space(0.0);
  if (best.empty()) return std::nullopt;
  // Every point of a disc that fits is a free position of a point: the disc's area is at most
  // the point's free area, which bounds the diameter from above (as do the region's bounds).
  const auto [lo_p, hi_p] = PolygonBounds(region);
  const double by_area = 2.0 * std::sqrt(best.Area() / M_PI);
  double lo = 0.0, hi = std::min((hi_p - lo_p).minCoeff(), by_area) + options.disc_tolerance_m;
  while (hi - lo > options.disc_tolerance_m) {
    const double mid = 0.5 * (lo + hi);
    FreeSpace s = space(mid);
    if (s.empty()) {
      hi = mid;
    } else {
      lo = mid;
      best = std::move(s);
    }
  }
  const std::optional<Vector2> centre = best.Nearest(PolygonCentroid(region));
  return Circle{*centre, 0.5 * lo};
}

}  // namespace spatialcot
