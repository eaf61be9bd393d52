#include "spatialcot/core/scene_graph.h"

#include <gtest/gtest.h>

#include <cmath>

#include "spatialcot/core/random.h"

namespace spatialcot {
namespace {

// A 20 x 10 organized graph: object 3 fills columns 2..11, object 4 (on top of it, seen in
// front of it) columns 6..9 of rows 2..7; the rest is support.
SceneGraph Organized() {
  SceneGraph g;
  g.width = 20;
  g.height = 10;
  g.point_object.assign(200, -1);
  for (int v = 0; v < 10; ++v) {
    for (int u = 2; u <= 11; ++u) g.point_object[v * 20 + u] = 3;
  }
  for (int v = 2; v <= 7; ++v) {
    for (int u = 6; u <= 9; ++u) g.point_object[v * 20 + u] = 4;
  }
  return g;
}

TEST(SceneGraphTest, VisiblePointOfAvoidsWhatCoversTheObject) {
  const SceneGraph g = Organized();
  // Aiming at the covered centre of object 3: the nearest pixel whose 3x3 neighbourhood is all 3.
  const auto p = VisiblePointOf(g, 3, {7.5 / 20, 4.5 / 10}, 1);
  ASSERT_TRUE(p.has_value());
  const int u = static_cast<int>(p->x() * 20), v = static_cast<int>(p->y() * 10);
  for (int dv = -1; dv <= 1; ++dv) {
    for (int du = -1; du <= 1; ++du) EXPECT_EQ(g.point_object[(v + dv) * 20 + u + du], 3);
  }
  // Nearest such pixel: column 4 (right of it is 5, whose neighbour 6 is object 4).
  EXPECT_NEAR(p->x(), 4.5 / 20, 1e-12);
  EXPECT_NEAR(p->y(), 4.5 / 10, 1e-12);
  // Object 4 is 4 x 6 pixels: interior pixels exist with margin 1, none with margin 2.
  EXPECT_TRUE(VisiblePointOf(g, 4, {0.5, 0.5}, 1).has_value());
  EXPECT_FALSE(VisiblePointOf(g, 4, {0.5, 0.5}, 2).has_value());
  EXPECT_FALSE(VisiblePointOf(g, 7, {0.5, 0.5}).has_value());
  SceneGraph unorganized;
  EXPECT_FALSE(VisiblePointOf(unorganized, 3, {0.5, 0.5}).has_value());
}

TEST(SetFootprint, SilhouettePointsGiveSidesAndRimsFreeOfTheNoiseExtremes) {
  // Points on the outline of a 0.12 x 0.05 m rectangle and of a disc of radius 0.04 m, each off
  // by 2 mm noise: the hull of them stands ~3 sigma out, the sides and rims fitted to the points
  // themselves do not.
  RandomGenerator rng(7);
  std::vector<Vector2> rect_pts, disc_pts;
  for (int i = 0; i < 400; ++i) {
    const double t = rng.Uniform(-1.0, 1.0);
    const int side = i % 4;
    const Vector2 on = side == 0   ? Vector2(0.06 * t, 0.025)
                       : side == 1 ? Vector2(0.06 * t, -0.025)
                       : side == 2 ? Vector2(0.06, 0.025 * t)
                                   : Vector2(-0.06, 0.025 * t);
    rect_pts.push_back(on + Vector2(rng.Normal(0, 0.002), rng.Normal(0, 0.002)));
    const double a = rng.Uniform(0.0, 2.0 * M_PI), r = 0.04 + rng.Normal(0, 0.002);
    disc_pts.push_back(Vector2(0.3 + r * std::cos(a), r * std::sin(a)));
  }
  SceneObject hull_only, fitted;
  SetFootprint(hull_only, ConvexHull(rect_pts));
  SetFootprint(fitted, ConvexHull(rect_pts), rect_pts);
  const Vector2 truth(0.12, 0.05);
  const auto sorted = [](Vector2 v) { return v.x() >= v.y() ? v : Vector2(v.y(), v.x()); };
  EXPECT_LT((sorted(fitted.footprint_size_m) - truth).cwiseAbs().maxCoeff(), 0.001)
      << fitted.footprint_size_m.transpose();
  EXPECT_GT((sorted(hull_only.footprint_size_m) - truth).maxCoeff(), 0.002)
      << hull_only.footprint_size_m.transpose();
  SetFootprint(hull_only, ConvexHull(disc_pts));
  SetFootprint(fitted, ConvexHull(disc_pts), disc_pts);
  EXPECT_NEAR(fitted.disc_radius_m, 0.04, 0.0007);
  EXPECT_GT(hull_only.disc_radius_m, 0.0415);
  EXPECT_LT((fitted.disc_centre_S - Vector2(0.3, 0.0)).norm(), 0.001);
  // Too few points: as from the outline alone.
  SetFootprint(fitted, ConvexHull(disc_pts), {disc_pts.begin(), disc_pts.begin() + 5});
  EXPECT_EQ(fitted.disc_radius_m, hull_only.disc_radius_m);
}

}  // namespace
}  // namespace spatialcot
