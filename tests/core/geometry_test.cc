#include "spatialcot/core/geometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "spatialcot/core/random.h"

namespace spatialcot {
namespace {

// A random convex polygon: a regular n-gon (3..8 vertices) with random size, rotation, centre,
// squashed along a random axis; either orientation.
Polygon2 RandomConvex(RandomGenerator& rng, double max_radius, double spread) {
  const int n = static_cast<int>(rng.UniformInt(3, 8));
  const double r = rng.Uniform(0.03, max_radius), squash = rng.Uniform(0.4, 1.0);
  const double rot = rng.Uniform(-M_PI, M_PI), squash_dir = rng.Uniform(-M_PI, M_PI);
  const Vector2 c(rng.Uniform(-spread, spread), rng.Uniform(-spread, spread));
  const Vector2 u(std::cos(squash_dir), std::sin(squash_dir));
  Polygon2 poly;
  for (int k = 0; k < n; ++k) {
    const double t = rot + 2 * M_PI * k / n;
    Vector2 q = r * Vector2(std::cos(t), std::sin(t));
    q -= (1.0 - squash) * q.dot(u) * u;
    poly.push_back(c + q);
  }
  if (rng.Bernoulli(0.5)) std::reverse(poly.begin(), poly.end());
  return poly;
}

// Points on a grid of `step` over the polygon's bounds that the polygon contains.
std::vector<Vector2> SampleInside(const Polygon2& poly, double step) {
  const auto [lo, hi] = PolygonBounds(poly);
  std::vector<Vector2> out;
  for (double x = lo.x() + 0.5 * step; x < hi.x(); x += step) {
    for (double y = lo.y() + 0.5 * step; y < hi.y(); y += step) {
      if (PolygonContains(poly, {x, y})) out.emplace_back(x, y);
    }
  }
  for (const auto& v : poly) out.push_back(v);
  return out;
}

// Exact distance between two disjoint convex polygons: the closest vertex-edge pair.
double VertexEdgeDistance(const Polygon2& a, const Polygon2& b) {
  double d = std::numeric_limits<double>::infinity();
  for (int pass = 0; pass < 2; ++pass) {
    const Polygon2& p = pass ? a : b;
    const Polygon2& q = pass ? b : a;
    for (const auto& v : p) {
      for (size_t i = 0; i < q.size(); ++i)
        d = std::min(d, DistanceToSegment(v, q[i], q[(i + 1) % q.size()]));
    }
  }
  return d;
}

// Penetration depth of two convex polygons by brute force over 7200 directions: the smallest
// overlap of their projections.
double SampledPenetration(const Polygon2& a, const Polygon2& b) {
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 7200; ++k) {
    const Vector2 u(std::cos(M_PI * k / 7200), std::sin(M_PI * k / 7200));
    best = std::min(best, -SeparationAlongAxis(a, b, u));
  }
  return best;
}

TEST(GeometryTest, PoseTransformRoundTrip) {
  const Pose2 pose{0.3, -0.2, 0.7};
  const Vector2 p_B(0.1, 0.25);
  EXPECT_LT((pose.InverseTransform(pose.Transform(p_B)) - p_B).norm(), 1e-15);
  const Pose2 quarter{0.0, 0.0, M_PI / 2};
  EXPECT_LT((quarter.Transform({1.0, 0.0}) - Vector2(0.0, 1.0)).norm(), 1e-15);
}

TEST(GeometryTest, WrapAngle) {
  EXPECT_NEAR(WrapAngle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(WrapAngle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(WrapAngle(0.5), 0.5, 1e-15);
}

TEST(GeometryTest, PolygonQueries) {
  const Polygon2 square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_DOUBLE_EQ(SignedArea(square), 1.0);
  Polygon2 cw(square.rbegin(), square.rend());
  EXPECT_DOUBLE_EQ(SignedArea(MakeCounterClockwise(cw)), 1.0);
  EXPECT_TRUE(PolygonContains(square, {0.5, 0.5}));
  EXPECT_TRUE(PolygonContains(square, {1.0, 0.5}));  // on the boundary
  EXPECT_FALSE(PolygonContains(square, {1.01, 0.5}));
  EXPECT_TRUE(PolygonContains(square, {1.01, 0.5}, 0.02));
  EXPECT_NEAR(SignedDistanceToPolygon(square, {0.5, 0.5}), -0.5, 1e-15);
  EXPECT_NEAR(SignedDistanceToPolygon(square, {2.0, 0.5}), 1.0, 1e-15);
  EXPECT_LT((PolygonCentroid(square) - Vector2(0.5, 0.5)).norm(), 1e-15);
  const auto [lo, hi] = PolygonBounds(square);
  EXPECT_EQ(lo, Vector2(0, 0));
  EXPECT_EQ(hi, Vector2(1, 1));
}

TEST(GeometryTest, RectangleCornersAreCounterClockwise) {
  const Polygon2 r = RectangleCorners({1.0, 2.0, 0.3}, {0.4, 0.2});
  ASSERT_EQ(r.size(), 4u);
  EXPECT_NEAR(SignedArea(r), 0.08, 1e-12);
  EXPECT_LT((PolygonCentroid(r) - Vector2(1.0, 2.0)).norm(), 1e-12);
}

TEST(GeometryTest, DistanceToSegmentMatchesDenseSampling) {
  RandomGenerator rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const Vector2 a(rng.Uniform(-1, 1), rng.Uniform(-1, 1)),
        b(rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    const Vector2 p(rng.Uniform(-1.5, 1.5), rng.Uniform(-1.5, 1.5));
    double sampled = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= 20000; ++k)
      sampled = std::min(sampled, (a + (b - a) * (k / 20000.0) - p).norm());
    const double d = DistanceToSegment(p, a, b);
    EXPECT_LE(d, sampled + 1e-12);
    EXPECT_GE(d, sampled - 2e-4);
  }
  EXPECT_NEAR(DistanceToSegment({3, 4}, {0, 0}, {0, 0}), 5.0, 1e-15);  // degenerate segment
}

TEST(GeometryTest, IsConvexPolygon) {
  RandomGenerator rng(12);
  for (int trial = 0; trial < 100; ++trial) {
    Polygon2 poly = RandomConvex(rng, 0.3, 0.5);
    EXPECT_TRUE(IsConvexPolygon(poly));
    if (poly.size() < 4) continue;
    // Pulling one vertex past the centre makes it reflex.
    const Vector2 c = PolygonCentroid(poly);
    poly[1] = c + 0.2 * (c - poly[1]);
    EXPECT_FALSE(IsConvexPolygon(poly));
  }
  const Polygon2 l_shape = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  EXPECT_FALSE(IsConvexPolygon(l_shape));
  EXPECT_FALSE(IsConvexPolygon(Polygon2(l_shape.rbegin(), l_shape.rend())));
  // A collinear extra vertex on an edge does not break convexity.
  EXPECT_TRUE(IsConvexPolygon({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {0, 1}}));
}

TEST(GeometryTest, SegmentsCrossProperlyMatchesParametricIntersection) {
  RandomGenerator rng(13);
  int crossing = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Vector2 a(rng.Uniform(-1, 1), rng.Uniform(-1, 1)),
        b(rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    const Vector2 c(rng.Uniform(-1, 1), rng.Uniform(-1, 1)),
        d(rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    // Solve a + s (b - a) = c + t (d - c).
    Eigen::Matrix2d m;
    m.col(0) = b - a;
    m.col(1) = c - d;
    if (std::abs(m.determinant()) < 1e-6) continue;
    const Vector2 st = m.inverse() * (c - a);
    const double margin = std::min({st.x(), 1 - st.x(), st.y(), 1 - st.y()});
    if (std::abs(margin) < 1e-6) continue;
    EXPECT_EQ(SegmentsCrossProperly(a, b, c, d), margin > 0) << trial;
    crossing += margin > 0;
  }
  EXPECT_GT(crossing, 200);
  // Touching at an end point or overlapping collinearly is not a proper crossing.
  EXPECT_FALSE(SegmentsCrossProperly({0, 0}, {1, 0}, {1, 0}, {1, 1}));
  EXPECT_FALSE(SegmentsCrossProperly({0, 0}, {1, 0}, {0.5, 0}, {0.5, 1}));
  EXPECT_FALSE(SegmentsCrossProperly({0, 0}, {2, 0}, {1, 0}, {3, 0}));
  EXPECT_TRUE(SegmentsCrossProperly({0, 0}, {1, 1}, {0, 1}, {1, 0}));
}

TEST(GeometryTest, SeparationAlongAxis) {
  const Polygon2 a = RectangleCorners({0, 0, 0}, {0.2, 0.2});
  const Polygon2 b = RectangleCorners({0.5, 0, 0}, {0.2, 0.2});
  EXPECT_NEAR(SeparationAlongAxis(a, b, Vector2::UnitX()), 0.3, 1e-15);
  EXPECT_NEAR(SeparationAlongAxis(b, a, Vector2::UnitX()), 0.3, 1e-15);
  EXPECT_NEAR(SeparationAlongAxis(a, b, Vector2::UnitY()), -0.2, 1e-15);
}

TEST(GeometryTest, ConvexPolygonSeparationAgreesWithBruteForce) {
  RandomGenerator rng(14);
  int apart = 0, overlapping = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const Polygon2 a = RandomConvex(rng, 0.25, 0.05);
    const Polygon2 b = RandomConvex(rng, 0.25, 0.4);
    const double sep = ConvexPolygonSeparation(a, b);
    EXPECT_NEAR(sep, ConvexPolygonSeparation(b, a), 1e-12);
    // Overlap by sampling: a grid point of one polygon inside the other.
    bool sampled_overlap = false;
    for (const auto& p : SampleInside(a, 0.004)) sampled_overlap |= PolygonContains(b, p);
    for (const auto& p : SampleInside(b, 0.004)) sampled_overlap |= PolygonContains(a, p);
    if (sep > 1e-9) {
      ++apart;
      EXPECT_FALSE(sampled_overlap) << trial;
      // A lower bound on the true distance (and positive only when apart).
      EXPECT_LE(sep, VertexEdgeDistance(a, b) + 1e-12) << trial;
    } else if (sep < -0.01) {
      ++overlapping;
      EXPECT_TRUE(sampled_overlap) << trial;
      EXPECT_NEAR(-sep, SampledPenetration(a, b), 1e-3) << trial;
    }
  }
  EXPECT_GT(apart, 100);
  EXPECT_GT(overlapping, 100);
  // Parallel facing edges: the gap is exact.
  EXPECT_NEAR(ConvexPolygonSeparation(
                  RectangleCorners({0, 0, 0.3}, {0.2, 0.1}),
                  RectangleCorners({0.3 * std::cos(0.3), 0.3 * std::sin(0.3), 0.3}, {0.2, 0.1})),
              0.1, 1e-12);
}

// Points of a circle with outward noise (what a hull of noisy points looks like): the fitted
// radius is within a fraction of the noise, the farthest point several times farther.
TEST(FitCircle, RecoversANoisyCircleBetterThanTheFarthestPoint) {
  RandomGenerator rng(7);
  const Vector2 centre(0.3, -0.2);
  const double r = 0.04;
  std::vector<Vector2> pts;
  double farthest = 0.0;
  for (int k = 0; k < 40; ++k) {
    const double a = 2 * M_PI * k / 40.0;
    const double rr = r + std::abs(rng.Normal(0.0, 0.0015));
    pts.push_back(centre + rr * Vector2(std::cos(a), std::sin(a)));
    farthest = std::max(farthest, rr);
  }
  const Circle c = FitCircle(pts);
  EXPECT_NEAR(c.radius_m, r + 0.0015 * std::sqrt(2 / M_PI), 0.0005);
  EXPECT_LT((c.centre - centre).norm(), 0.0005);
  EXPECT_GT(farthest - r, 2 * (c.radius_m - r));
}

TEST(FitCircle, DegenerateInputGivesRadiusZero) {
  EXPECT_EQ(FitCircle({}).radius_m, 0.0);
  EXPECT_EQ(FitCircle({{0, 0}, {1, 0}}).radius_m, 0.0);
  EXPECT_EQ(FitCircle({{0, 0}, {1, 0}, {2, 0}, {3, 0}}).radius_m, 0.0);
}

// A crescent joined with a smaller disc is not round: the covering fit still covers every point
// to within the tolerance, where the plain fit leaves some centimetres out.
TEST(FitCoveringCircle, CoversAnOutlineThatIsNotRound) {
  std::vector<Vector2> pts;
  for (int k = 0; k < 24; ++k) {
    const double a = M_PI * (0.5 + k / 23.0);  // the left half of a 0.12 m plate
    pts.push_back(0.12 * Vector2(std::cos(a), std::sin(a)));
  }
  for (int k = 0; k < 24; ++k) {
    const double a = M_PI * (-0.5 + k / 23.0);  // the right half of a 0.08 m plate on it
    pts.push_back(Vector2(0.03, 0) + 0.08 * Vector2(std::cos(a), std::sin(a)));
  }
  const Circle plain = FitCircle(pts);
  const Circle covering = FitCoveringCircle(pts, 0.004);
  double worst_plain = 0, worst_covering = 0;
  for (const Vector2& p : pts) {
    worst_plain = std::max(worst_plain, (p - plain.centre).norm() - plain.radius_m);
    worst_covering = std::max(worst_covering, (p - covering.centre).norm() - covering.radius_m);
  }
  EXPECT_GT(worst_plain, 0.005);
  EXPECT_LE(worst_covering, 0.004 + 1e-12);
  EXPECT_THROW(FitCoveringCircle(pts, -1.0), std::invalid_argument);
}

// A convex polygon clipped by a half-plane: the result is convex, inside both, and holds every
// sample point of the polygon on the kept side (its area is the polygon's share there).
TEST(ClipToHalfPlane, KeepsExactlyThePolygonsPartOnTheKeptSide) {
  RandomGenerator rng(31);
  for (int trial = 0; trial < 200; ++trial) {
    Polygon2 poly = RandomConvex(rng, 0.3, 0.2);
    if (SignedArea(poly) < 0) std::reverse(poly.begin(), poly.end());
    const double t = rng.Uniform(-M_PI, M_PI);
    const Vector2 n(std::cos(t), std::sin(t));
    const double d = rng.Uniform(-0.3, 0.3);
    const Polygon2 clipped = ClipToHalfPlane(poly, n, d);
    const std::string what = "trial " + std::to_string(trial);
    for (const Vector2& p : clipped) {
      EXPECT_LE(n.dot(p), d + 1e-12) << what;
      EXPECT_TRUE(PolygonContains(poly, p, 1e-12)) << what;
    }
    for (const Vector2& p : SampleInside(poly, 0.01)) {
      if (n.dot(p) < d - 1e-9) {
        EXPECT_TRUE(clipped.size() >= 3 && PolygonContains(clipped, p, 1e-12)) << what;
      } else if (n.dot(p) > d + 1e-9 && clipped.size() >= 3) {
        EXPECT_FALSE(PolygonContains(clipped, p)) << what;
      }
    }
    if (clipped.size() >= 3) EXPECT_TRUE(IsConvexPolygon(clipped)) << what;
  }
  // The whole polygon on the kept side comes back unchanged; none of it, nothing.
  const Polygon2 square = RectangleCorners(Pose2{0, 0, 0}, Vector2(1, 1));
  EXPECT_EQ(ClipToHalfPlane(square, Vector2(1, 0), 2.0), square);
  EXPECT_TRUE(ClipToHalfPlane(square, Vector2(1, 0), -2.0).empty());
  EXPECT_NEAR(SignedArea(ClipToHalfPlane(square, Vector2(1, 0), 0.0)), 0.5 * SignedArea(square),
              1e-15);
}

// The monotone-chain hull core had before ConvexHull became CGAL's convex_hull_2 (2026-12-22),
// kept as the reference the CGAL one is checked against.
Polygon2 MonotoneChainHull(std::vector<Vector2> pts) {
  std::sort(pts.begin(), pts.end(), [](const Vector2& a, const Vector2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  auto cross = [](const Vector2& o, const Vector2& a, const Vector2& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Vector2> h(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// CGAL's hull gives the monotone chain's vertices in the same order on generic points, on grids
// (collinear points exactly representable), circles, duplicates and sets of 0-3 points; on
// points collinear up to rounding (where the chain's double cross products may keep or drop a
// point) it contains every point and has the same area to 1e-12.
TEST(ConvexHull, EqualsTheMonotoneChainItReplaced) {
  RandomGenerator rng(11);
  auto expect_same = [](const std::vector<Vector2>& pts, const std::string& what) {
    const Polygon2 a = ConvexHull(pts), b = MonotoneChainHull(pts);
    ASSERT_EQ(a.size(), b.size()) << what;
    for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << what << " vertex " << i;
  };
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<Vector2> pts;
    const int n = static_cast<int>(rng.UniformInt(0, 200));
    const int kind = trial % 4;
    for (int i = 0; i < n; ++i) {
      if (kind == 0) {
        pts.emplace_back(rng.Uniform(-1, 1), rng.Uniform(-1, 1));
      } else if (kind == 1) {  // a 1 cm grid: many exactly collinear points
        pts.emplace_back(0.01 * static_cast<double>(rng.UniformInt(-10, 10)),
                         0.01 * static_cast<double>(rng.UniformInt(-5, 5)));
      } else if (kind == 2) {  // a circle
        const double t = rng.Uniform(0, 2 * M_PI);
        pts.emplace_back(std::cos(t), std::sin(t));
      } else {  // a noisy footprint outline, with repeats
        const double t = rng.Uniform(-1, 1);
        pts.emplace_back(0.05 * t + rng.Normal(0, 0.001),
                         (i % 2 ? 0.02 : -0.02) + rng.Normal(0, 0.001));
        if (i % 5 == 0) pts.push_back(pts.back());
      }
    }
    expect_same(pts, "trial " + std::to_string(trial));
  }
  expect_same({}, "empty");
  expect_same({{1, 2}}, "one point");
  expect_same({{1, 2}, {1, 2}, {0, 0}}, "two distinct points");
  expect_same({{0, 0}, {1, 1}, {2, 2}, {3, 3}}, "collinear");
  // Collinear up to rounding: a line at an angle through points that are not exactly on it.
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Vector2> pts;
    for (int i = 0; i < 40; ++i) {
      const double t = rng.Uniform(0, 1);
      pts.emplace_back(0.1 + 0.3 * t, 0.7 + 0.9 * t);
    }
    pts.emplace_back(0.5, 0.0);  // one point off the line
    const Polygon2 a = ConvexHull(pts), b = MonotoneChainHull(pts);
    for (const Vector2& p : pts) EXPECT_TRUE(PolygonContains(a, p, 1e-12)) << "trial " << trial;
    EXPECT_NEAR(std::abs(SignedArea(a)), std::abs(SignedArea(b)), 1e-12);
  }
}

// The edge-by-edge search MinAreaRectangle had before it became CGAL's min_rectangle_2
// (2026-12-22), kept as the reference the CGAL one is checked against: every edge direction of
// the (convex) polygon, the first of least area.
OrientedRectangle EdgeByEdgeMinAreaRectangle(const Polygon2& hull) {
  OrientedRectangle r;
  if (hull.empty()) return r;
  double best_area = std::numeric_limits<double>::infinity();
  const size_t n = hull.size();
  for (size_t i = 0; i < n; ++i) {
    Vector2 e = n >= 2 ? Vector2(hull[(i + 1) % n] - hull[i]) : Vector2(1, 0);
    if (e.norm() < 1e-12) e = Vector2(1, 0);
    e.normalize();
    const Vector2 f(-e.y(), e.x());
    double a0 = 1e300, a1 = -1e300, b0 = 1e300, b1 = -1e300;
    for (const auto& p : hull) {
      a0 = std::min(a0, p.dot(e));
      a1 = std::max(a1, p.dot(e));
      b0 = std::min(b0, p.dot(f));
      b1 = std::max(b1, p.dot(f));
    }
    const double area = (a1 - a0) * (b1 - b0);
    if (area < best_area - 1e-15) {
      best_area = area;
      const Vector2 c = e * (0.5 * (a0 + a1)) + f * (0.5 * (b0 + b1));
      double yaw = std::atan2(e.y(), e.x());
      while (yaw > M_PI / 2) yaw -= M_PI;
      while (yaw <= -M_PI / 2) yaw += M_PI;
      r.pose = Pose2{c.x(), c.y(), yaw};
      r.size_m = Vector2(a1 - a0, b1 - b0);
    }
  }
  return r;
}

// On convex polygons where the least-area rectangle is unique (noisy hulls of boxes, rectangles'
// own corners in any order and orientation, 0-2 points) CGAL's rectangle is the edge-by-edge one:
// the same centre, and the same sides along the same axes to 1e-9 m, or the same rectangle read
// from its other side. Which side is the first axis differed on about 1 in 2000 rectangles: the
// edge-by-edge search took the first edge of least area by a 1e-15 margin, so rounding decided
// between a rectangle's two equal readings; now a rectangle's first corner edge is always its
// first axis, so its own pose comes back. Where different rectangles tie (regular polygons)
// the area is the same and every vertex is inside.
TEST(MinAreaRectangle, EqualsTheEdgeByEdgeSearchItReplaced) {
  RandomGenerator rng(23);
  // The same rectangle: its pose and sides, or read from the other side (yaw a quarter turn
  // away, sides swapped).
  auto expect_same = [](const Polygon2& poly, const std::string& what) {
    const OrientedRectangle a = MinAreaRectangle(poly), b = EdgeByEdgeMinAreaRectangle(poly);
    EXPECT_NEAR(a.pose.x, b.pose.x, 1e-9) << what;
    EXPECT_NEAR(a.pose.y, b.pose.y, 1e-9) << what;
    const double turn = std::remainder(a.pose.yaw_rad - b.pose.yaw_rad, M_PI);
    const bool swapped = std::abs(std::abs(turn) - M_PI / 2) < 1e-9;
    EXPECT_TRUE(swapped || std::abs(turn) < 1e-9)
        << what << ": yaw " << a.pose.yaw_rad << " vs " << b.pose.yaw_rad;
    const Vector2 b_size = swapped ? Vector2(b.size_m.y(), b.size_m.x()) : b.size_m;
    EXPECT_NEAR(a.size_m.x(), b_size.x(), 1e-9) << what;
    EXPECT_NEAR(a.size_m.y(), b_size.y(), 1e-9) << what;
    return a;
  };
  for (int trial = 0; trial < 3000; ++trial) {
    const std::string what = "trial " + std::to_string(trial);
    if (trial % 3 == 0) {
      // A rectangle's corners, starting at any corner, either orientation.
      const Pose2 pose{rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-M_PI, M_PI)};
      Polygon2 corners =
          RectangleCorners(pose, Vector2(rng.Uniform(0.02, 0.5), rng.Uniform(0.02, 0.5)));
      std::rotate(corners.begin(), corners.begin() + rng.UniformInt(0, 3), corners.end());
      if (rng.Bernoulli(0.5)) std::reverse(corners.begin(), corners.end());
      const OrientedRectangle a = expect_same(corners, what);
      const Vector2 first = corners[1] - corners[0];
      EXPECT_NEAR(std::remainder(a.pose.yaw_rad - std::atan2(first.y(), first.x()), M_PI), 0.0,
                  1e-9)
          << what;
      EXPECT_NEAR(a.size_m.x(), first.norm(), 1e-9) << what;
    } else if (trial % 3 == 1) {
      // A noisy hull of points about a box's edges (what perception passes).
      std::vector<Vector2> pts;
      const double hx = rng.Uniform(0.02, 0.2), hy = rng.Uniform(0.02, 0.2);
      const double yaw = rng.Uniform(-M_PI, M_PI), c = std::cos(yaw), s = std::sin(yaw);
      for (int k = 0; k < 80; ++k) {
        const double t = rng.Uniform(-1, 1);
        const Vector2 q = k % 2 ? Vector2(t * hx, (k % 4 == 1 ? hy : -hy) + rng.Normal(0, 0.002))
                                : Vector2((k % 4 == 0 ? hx : -hx) + rng.Normal(0, 0.002), t * hy);
        pts.emplace_back(c * q.x() - s * q.y(), s * q.x() + c * q.y());
      }
      expect_same(ConvexHull(pts), what);
    } else {
      const Polygon2 poly = RandomConvex(rng, 0.3, 1.0);
      const OrientedRectangle a = MinAreaRectangle(poly), b = EdgeByEdgeMinAreaRectangle(poly);
      EXPECT_NEAR(a.size_m.prod(), b.size_m.prod(), 1e-12) << what;
      // Every vertex inside CGAL's rectangle.
      for (const Vector2& p : poly) {
        EXPECT_TRUE(PolygonContains(RectangleCorners(a.pose, a.size_m), p, 1e-9)) << what;
      }
    }
  }
  expect_same({}, "empty");
  expect_same({{0.3, -0.2}}, "one point");
  expect_same({{0.0, 0.0}, {0.3, 0.4}}, "two points");
}

// The hull of dense points scattered about the edges of a 0.10 x 0.04 box: the enclosing
// rectangle reaches the farthest outliers, the fitted one the median of the hull's vertices.
TEST(FitRectangleToOutline, MovesSidesTowardsTheTrueEdges) {
  RandomGenerator rng(3);
  const double hx = 0.05, hy = 0.02, sd = 0.0015;
  std::vector<Vector2> pts;
  for (int k = 0; k <= 200; ++k) {
    const double t = -1 + 0.01 * k;
    pts.emplace_back(t * hx, hy + rng.Normal(0, sd));
    pts.emplace_back(t * hx, -hy + rng.Normal(0, sd));
    pts.emplace_back(hx + rng.Normal(0, sd), t * hy);
    pts.emplace_back(-hx + rng.Normal(0, sd), t * hy);
  }
  const Polygon2 hull = ConvexHull(pts);
  const OrientedRectangle enclosing = MinAreaRectangle(hull);
  const OrientedRectangle fitted = FitRectangleToOutline(hull, enclosing);
  auto error = [&](const OrientedRectangle& r) {
    Vector2 v = r.size_m;
    if (v.x() < v.y()) std::swap(v.x(), v.y());
    return (v - Vector2(2 * hx, 2 * hy)).cwiseAbs().maxCoeff();
  };
  EXPECT_LT(error(fitted), error(enclosing) - 0.001)
      << "enclosing " << enclosing.size_m.transpose() << " fitted " << fitted.size_m.transpose();
  EXPECT_LT((fitted.pose.p() - Vector2::Zero()).norm(), 0.002);
  // Never more than max_inset_m per side.
  const OrientedRectangle capped = FitRectangleToOutline(hull, enclosing, 0.006, 0.0005);
  EXPECT_GE(capped.size_m.minCoeff(), enclosing.size_m.minCoeff() - 0.001 - 1e-12);
  EXPECT_THROW(FitRectangleToOutline(hull, enclosing, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace spatialcot
