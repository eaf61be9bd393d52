#include "spatialcot/planner/charts.h"

#include <gtest/gtest.h>

namespace spatialcot::planner {
namespace {

TEST(ChartsTest, BarsHaveTheirHeights) {
  BarChart c;
  c.groups = {"a", "b"};
  c.series = {"s"};
  c.values = {{1.0, 0.0}};
  c.width_px = 400;
  c.height_px = 300;
  const ImageRgb8 image = RenderBarChart(c);
  ASSERT_EQ(image.width, 400);
  // A full bar is coloured just above the x axis in group a, and group b has no bar there.
  auto non_white = [&](int u, int v) {
    const uint8_t* p = image.at(u, v);
    return p[0] < 200 || p[1] < 200 || p[2] < 200;
  };
  const double left = 70, pw = 400 - 70 - 190;
  const int y = 300 - 60 - 5;
  EXPECT_TRUE(non_white(static_cast<int>(left + 0.3 * pw / 2), y));
  EXPECT_FALSE(non_white(static_cast<int>(left + pw / 2 + 0.3 * pw / 2), y));
}

TEST(ChartsTest, MismatchedValuesThrow) {
  BarChart c;
  c.groups = {"a"};
  c.series = {"s", "t"};
  c.values = {{1.0}};
  EXPECT_THROW(RenderBarChart(c), std::invalid_argument);
}

}  // namespace
}  // namespace spatialcot::planner
