#include "spatialcot/core/geometry.h"

#include <gtest/gtest.h>

namespace spatialcot {
namespace {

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

}  // namespace
}  // namespace spatialcot
