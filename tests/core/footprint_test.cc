#include "spatialcot/core/footprint.h"

#include <gtest/gtest.h>

#include "spatialcot/core/random.h"

namespace spatialcot {
namespace {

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

}  // namespace
}  // namespace spatialcot
