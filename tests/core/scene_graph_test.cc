#include "spatialcot/core/scene_graph.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace spatialcot
