#include "spatialcot/core/footprint.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "spatialcot/core/random.h"

namespace spatialcot {
namespace {

Footprint RandomFootprint(RandomGenerator& rng) {
  return rng.Bernoulli(0.5) ? Footprint::Box(rng.Uniform(0.02, 0.3), rng.Uniform(0.02, 0.3))
                            : Footprint::Disc(rng.Uniform(0.02, 0.3));
}

// Points of the footprint: a grid of `n` x `n` over its extent (inside only) plus `n_boundary`
// points on its boundary, in the parent frame.
std::vector<Vector2> SampleFootprint(const Footprint& f, const Pose2& pose, int n, int n_boundary) {
  std::vector<Vector2> out;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const Vector2 q(((i + 0.5) / n - 0.5) * f.size_m.x(), ((j + 0.5) / n - 0.5) * f.size_m.y());
      if (f.shape == ShapeType::kCylinder && q.norm() > f.radius_m()) continue;
      out.push_back(pose.Transform(q));
    }
  }
  const Polygon2 outline = FootprintOutline(f, pose, n_boundary);
  for (size_t k = 0; k < outline.size(); ++k) {
    const Vector2& a = outline[k];
    const Vector2& b = outline[(k + 1) % outline.size()];
    const int steps = f.shape == ShapeType::kBox ? n_boundary / 4 : 1;
    for (int t = 0; t < steps; ++t) out.push_back(a + (b - a) * (double(t) / steps));
  }
  return out;
}

TEST(FootprintTest, DiscDisc) {
  const Footprint d = Footprint::Disc(0.2);
  EXPECT_NEAR(FootprintSignedDistance(d, {0, 0, 0}, d, {0.3, 0, 0}), 0.1, 1e-15);
  EXPECT_NEAR(FootprintSignedDistance(d, {0, 0, 0}, d, {0.15, 0, 0}), -0.05, 1e-15);
  EXPECT_FALSE(FootprintsOverlap(d, {0, 0, 0}, d, {0.2, 0, 0}));  // touching
  EXPECT_TRUE(FootprintsOverlap(d, {0, 0, 0}, d, {0.2, 0, 0}, 0.001));
}

TEST(FootprintTest, BoxBoxAxisAlignedAndRotated) {
  const Footprint b = Footprint::Box(0.2, 0.1);
  EXPECT_NEAR(FootprintSignedDistance(b, {0, 0, 0}, b, {0.3, 0, 0}), 0.1, 1e-12);
  EXPECT_NEAR(FootprintSignedDistance(b, {0, 0, 0}, b, {0.15, 0, 0}), -0.05, 1e-12);
  // A square rotated 45 degrees: its corner reaches sqrt(2) * 0.05 from its centre.
  const Footprint sq = Footprint::Box(0.1, 0.1);
  const double reach = 0.05 * std::sqrt(2.0);
  EXPECT_NEAR(FootprintSignedDistance(sq, {0, 0, 0}, sq, {0.05 + reach + 0.01, 0, M_PI / 4}), 0.01,
              1e-12);
  EXPECT_LT(FootprintSignedDistance(sq, {0, 0, 0}, sq, {0.05 + reach - 0.01, 0, M_PI / 4}), 0.0);
  // Diagonal corners of two axis-aligned squares: distance is the corner-to-corner distance.
  EXPECT_NEAR(FootprintSignedDistance(sq, {0, 0, 0}, sq, {0.2, 0.2, 0}), std::sqrt(2.0) * 0.1,
              1e-12);
}

TEST(FootprintTest, BoxDisc) {
  const Footprint b = Footprint::Box(0.2, 0.1);
  const Footprint d = Footprint::Disc(0.1);
  EXPECT_NEAR(FootprintSignedDistance(b, {0, 0, 0}, d, {0.2, 0, 0}), 0.05, 1e-12);
  EXPECT_NEAR(FootprintSignedDistance(d, {0.2, 0, 0}, b, {0, 0, 0}), 0.05, 1e-12);
  // Near a corner the distance is to the corner.
  EXPECT_NEAR(FootprintSignedDistance(b, {0, 0, 0}, d, {0.2, 0.15, 0}), std::hypot(0.1, 0.1) - 0.05,
              1e-12);
  // Rotated box: 90 degrees swaps the extents.
  EXPECT_NEAR(FootprintSignedDistance(b, {0, 0, M_PI / 2}, d, {0.2, 0, 0}), 0.1, 1e-12);
}

TEST(FootprintTest, AgreesWithSampledPolygonsAtAnyYaw) {
  // Overlap decided by the exact test agrees with dense point sampling of both shapes.
  RandomGenerator rng(3);
  int disagreements = 0, checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Footprint a = rng.Bernoulli(0.5)
                            ? Footprint::Box(rng.Uniform(0.05, 0.3), rng.Uniform(0.05, 0.3))
                            : Footprint::Disc(rng.Uniform(0.05, 0.3));
    const Footprint b = rng.Bernoulli(0.5)
                            ? Footprint::Box(rng.Uniform(0.05, 0.3), rng.Uniform(0.05, 0.3))
                            : Footprint::Disc(rng.Uniform(0.05, 0.3));
    const Pose2 pa{0, 0, rng.Uniform(-M_PI, M_PI)};
    const Pose2 pb{rng.Uniform(-0.35, 0.35), rng.Uniform(-0.35, 0.35), rng.Uniform(-M_PI, M_PI)};
    const double d = FootprintSignedDistance(a, pa, b, pb);
    if (std::abs(d) < 0.005) continue;  // too close to call by sampling
    ++checked;
    // Sample b's interior and test containment in a.
    bool sampled_overlap = false;
    const Polygon2 outline = FootprintOutline(a, pa, 256);
    for (int i = 0; i < 60 && !sampled_overlap; ++i) {
      for (int j = 0; j < 60 && !sampled_overlap; ++j) {
        const Vector2 local((i + 0.5) / 60 - 0.5, (j + 0.5) / 60 - 0.5);
        Vector2 q(local.x() * b.size_m.x(), local.y() * b.size_m.y());
        if (b.shape == ShapeType::kCylinder && q.norm() > b.radius_m()) continue;
        const Vector2 p = pb.Transform(q);
        sampled_overlap = PolygonContains(outline, p);
      }
    }
    if (sampled_overlap != (d < 0.0)) ++disagreements;
  }
  EXPECT_GT(checked, 300);
  EXPECT_EQ(disagreements, 0);
}

TEST(FootprintTest, Excursion) {
  const Polygon2 table = {{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}};
  EXPECT_NEAR(FootprintExcursion(Footprint::Disc(0.2), {0, 0, 0}, table), -0.4, 1e-12);
  EXPECT_NEAR(FootprintExcursion(Footprint::Disc(0.2), {0.45, 0, 0}, table), 0.05, 1e-12);
  EXPECT_NEAR(FootprintExcursion(Footprint::Box(0.2, 0.2), {0.45, 0, 0}, table), 0.05, 1e-12);
}

TEST(FootprintTest, ContainsPointAndPointSignedDistanceMatchSampledBoundary) {
  RandomGenerator rng(21);
  int inside = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Footprint f = RandomFootprint(rng);
    const Pose2 pose{rng.Uniform(-0.2, 0.2), rng.Uniform(-0.2, 0.2), rng.Uniform(-M_PI, M_PI)};
    // The boundary, densely: 4000 points.
    const std::vector<Vector2> boundary = SampleFootprint(f, pose, 0, 4000);
    const Polygon2 outline = FootprintOutline(f, pose, 2048);
    for (int k = 0; k < 20; ++k) {
      const Vector2 p(rng.Uniform(-0.4, 0.4), rng.Uniform(-0.4, 0.4));
      double d = std::numeric_limits<double>::infinity();
      for (const auto& b : boundary) d = std::min(d, (b - p).norm());
      const double sd = FootprintPointSignedDistance(f, pose, p);
      EXPECT_NEAR(std::abs(sd), d, 2e-4) << trial;
      if (std::abs(sd) < 1e-3) continue;  // too close to the boundary to call by the outline
      const bool in = PolygonContains(outline, p);
      EXPECT_EQ(FootprintContainsPoint(f, pose, p), in) << trial;
      EXPECT_EQ(sd < 0, in) << trial;
      inside += in;
    }
    // Boundary included: a box corner, a disc's rim point (pulled in by 1e-12).
    const Vector2 rim = f.shape == ShapeType::kBox
                            ? pose.Transform(0.5 * f.size_m * (1 - 1e-12))
                            : pose.Transform(Vector2(f.radius_m() * (1 - 1e-12), 0));
    EXPECT_TRUE(FootprintContainsPoint(f, pose, rim));
    EXPECT_NEAR(FootprintPointSignedDistance(f, pose, rim), 0.0, 1e-12);
  }
  EXPECT_GT(inside, 150);
  // Signed distances of an axis-aligned box.
  const Footprint b = Footprint::Box(0.2, 0.1);
  EXPECT_NEAR(FootprintPointSignedDistance(b, {0, 0, 0}, {0, 0}), -0.05, 1e-15);
  EXPECT_NEAR(FootprintPointSignedDistance(b, {0, 0, 0}, {0.2, 0}), 0.1, 1e-15);
  EXPECT_NEAR(FootprintPointSignedDistance(b, {0, 0, 0}, {0.13, 0.09}), 0.05, 1e-15);
}

TEST(FootprintTest, HalfExtentsBoundTheSampledFootprintTightly) {
  RandomGenerator rng(22);
  for (int trial = 0; trial < 300; ++trial) {
    const Footprint f = RandomFootprint(rng);
    const Pose2 pose{rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-4, 4)};
    Vector2 reach = Vector2::Zero();
    for (const auto& p : SampleFootprint(f, pose, 0, 4000)) {
      reach = reach.cwiseMax((p - pose.p()).cwiseAbs());
    }
    const Vector2 h = FootprintHalfExtents(f, pose);
    // Exact for boxes (corners are sampled); a 4000-gon reaches within r (1 - cos(pi / 4000)).
    EXPECT_NEAR(h.x(), reach.x(), 1e-6) << trial;
    EXPECT_NEAR(h.y(), reach.y(), 1e-6) << trial;
    EXPECT_GE(h.x(), reach.x() - 1e-12);
    EXPECT_GE(h.y(), reach.y() - 1e-12);
  }
  const Vector2 h = FootprintHalfExtents(Footprint::Box(0.2, 0.1), {0, 0, M_PI / 2});
  EXPECT_NEAR(h.x(), 0.05, 1e-15);
  EXPECT_NEAR(h.y(), 0.1, 1e-15);
}

TEST(FootprintTest, RegionSeparationAgreesWithSampling) {
  // Convex regions (rotated rectangles, pentagons in either orientation) and non-convex ones
  // (L shapes): the sign agrees with point sampling of both shapes; on convex regions the
  // penetration depth matches a brute-force search over directions.
  RandomGenerator rng(23);
  int apart = 0, overlapping = 0, nonconvex_overlapping = 0;
  for (int trial = 0; trial < 900; ++trial) {
    const Footprint f = RandomFootprint(rng);
    const Pose2 pose{rng.Uniform(-0.35, 0.35), rng.Uniform(-0.35, 0.35), rng.Uniform(-M_PI, M_PI)};
    Polygon2 region;
    const int kind = trial % 3;
    const Vector2 c(rng.Uniform(-0.15, 0.15), rng.Uniform(-0.15, 0.15));
    if (kind == 0) {
      region = RectangleCorners({c.x(), c.y(), rng.Uniform(-1, 1)},
                                {rng.Uniform(0.05, 0.4), rng.Uniform(0.05, 0.4)});
    } else if (kind == 1) {
      const double r = rng.Uniform(0.05, 0.25), rot = rng.Uniform(-1, 1);
      for (int k = 0; k < 5; ++k) {
        region.push_back(
            c + r * Vector2(std::cos(rot + 2 * M_PI * k / 5), std::sin(rot + 2 * M_PI * k / 5)));
      }
      if (rng.Bernoulli(0.5)) std::reverse(region.begin(), region.end());
    } else {
      const double s = rng.Uniform(0.05, 0.2);
      region = {c,
                c + Vector2(2 * s, 0),
                c + Vector2(2 * s, s),
                c + Vector2(s, s),
                c + Vector2(s, 2 * s),
                c + Vector2(0, 2 * s)};
    }
    const double sep = FootprintRegionSeparation(f, pose, region);
    // Brute force: the smallest signed distance to the region over samples of the footprint,
    // and region samples inside the footprint.
    double deepest = std::numeric_limits<double>::infinity();
    for (const auto& p : SampleFootprint(f, pose, 80, 400)) {
      deepest = std::min(deepest, SignedDistanceToPolygon(region, p));
    }
    bool region_point_inside = false;
    for (const auto& v : region) region_point_inside |= FootprintContainsPoint(f, pose, v);
    const bool sampled_overlap = deepest < 0 || region_point_inside;
    if (std::abs(deepest) < 0.005 && !region_point_inside) continue;  // too close to call
    EXPECT_EQ(sep < 0, sampled_overlap) << trial << " kind " << kind << " sep " << sep;
    if (!sampled_overlap) {
      ++apart;
      EXPECT_LE(sep, deepest + 1e-9) << trial;  // never more than the true gap
      if (f.shape == ShapeType::kCylinder) {
        EXPECT_NEAR(sep, deepest, 1e-3) << trial;  // exact
      }
      continue;
    }
    ++overlapping;
    if (kind == 2) {
      ++nonconvex_overlapping;
      if (f.shape == ShapeType::kBox) {
        // The deepest corner inside the region, or -1e-6 when no corner is inside.
        double corner = 0.0;
        for (const auto& v : FootprintOutline(f, pose)) {
          corner = std::min(corner, SignedDistanceToPolygon(region, v));
        }
        EXPECT_NEAR(sep, std::min(corner, -1e-6), 1e-12) << trial;
      }
      continue;
    }
    if (f.shape == ShapeType::kBox && sep < -0.01) {
      EXPECT_NEAR(
          -sep,
          [&] {
            // Penetration depth: the smallest projection overlap over 7200 directions.
            const Polygon2 box = FootprintOutline(f, pose);
            double best = std::numeric_limits<double>::infinity();
            for (int k = 0; k < 7200; ++k) {
              const Vector2 u(std::cos(M_PI * k / 7200), std::sin(M_PI * k / 7200));
              best = std::min(best, -SeparationAlongAxis(box, region, u));
            }
            return best;
          }(),
          1e-3)
          << trial;
    }
  }
  EXPECT_GT(apart, 150);
  EXPECT_GT(overlapping, 150);
  EXPECT_GT(nonconvex_overlapping, 50);
  // A box inside a non-convex region without touching its corners is still overlapping, and a
  // region corner poking into a box counts too.
  const Polygon2 l_shape = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  EXPECT_LT(FootprintRegionSeparation(Footprint::Box(0.2, 0.2), {0.5, 0.5, 0}, l_shape), 0.0);
  EXPECT_LT(FootprintRegionSeparation(Footprint::Box(0.2, 0.2), {1.05, 1.05, 0}, l_shape), 0.0);
  EXPECT_EQ(FootprintRegionSeparation(Footprint::Box(0.2, 0.2), {1.5, 1.5, 0}, l_shape), 0.0);
}

}  // namespace
}  // namespace spatialcot
