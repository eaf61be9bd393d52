#include "spatialcot/core/free_space.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "spatialcot/core/random.h"
#include "spatialcot/core/tabletop.h"

namespace spatialcot {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Polygon2 Rectangle(double w, double h) {
  return {{-0.5 * w, -0.5 * h}, {0.5 * w, -0.5 * h}, {0.5 * w, 0.5 * h}, {-0.5 * w, 0.5 * h}};
}

// A U: 1.0 x 0.6 with a notch 0.6 wide and 0.45 deep from the top (arms 0.2 wide, bar 0.15).
Polygon2 UShape() {
  return {{-0.5, 0.0}, {0.5, 0.0},  {0.5, 0.6},   {0.3, 0.6},
          {0.3, 0.15}, {-0.3, 0.15}, {-0.3, 0.6}, {-0.5, 0.6}};
}

// How far the placed footprint stays inside the simple polygon `region`: the distance from the
// footprint to the region's boundary when it lies inside, negative when it does not (brute force
// from core's exact point and segment distances).
double RegionSlack(const Footprint& f, const Pose2& pose, const Polygon2& region) {
  if (f.shape == ShapeType::kCylinder) {
    return -SignedDistanceToPolygon(region, pose.p()) - f.radius_m();
  }
  const Polygon2 box = RectangleCorners(pose, f.size_m);
  double slack = kInf;
  for (const Vector2& c : box) {
    const double sd = SignedDistanceToPolygon(region, c);
    if (sd > 0.0) return -sd;
    slack = std::min(slack, -sd);
  }
  const size_t n = region.size();
  for (size_t j = 0; j < n; ++j) {
    const double sd = FootprintPointSignedDistance(f, pose, region[j]);
    if (sd < 0.0) return sd;  // a region vertex inside the box
    slack = std::min(slack, sd);
    for (size_t i = 0; i < 4; ++i) {
      if (SegmentsCrossProperly(box[i], box[(i + 1) % 4], region[j], region[(j + 1) % n])) {
        return -1e-6;
      }
    }
  }
  return slack;
}

// The least margin by which the placed footprint is free: min over obstacles of (exact signed
// distance - clearance) and (region slack - edge margin); >= 0 when free.
double FreeMargin(const Footprint& f, const Pose2& pose, const Polygon2& region,
                  const std::vector<PlacedFootprint>& obstacles, const FreeSpaceOptions& o) {
  double m = RegionSlack(f, pose, region) - o.edge_margin_m;
  for (const PlacedFootprint& b : obstacles) {
    m = std::min(m, FootprintSignedDistance(f, pose, b.footprint, b.pose) - o.clearance_m);
  }
  return m;
}

// The bound of the file comment: how much of the exact free space the circumscribed polygons
// may miss, for the largest radius that a polygon replaces in this scene.
double ApproximationBound(double rho, const FreeSpaceOptions& o) {
  return std::max(o.disc_error_m, rho * (1.0 / std::cos(M_PI / o.disc_segments) - 1.0)) + 1e-7;
}
double ApproximationBound(const Footprint& f, const std::vector<PlacedFootprint>& obstacles,
                          const FreeSpaceOptions& o) {
  const double ra = f.shape == ShapeType::kCylinder ? f.radius_m() : 0.0;
  double rho = ra + o.edge_margin_m;
  for (const PlacedFootprint& b : obstacles) {
    const double rb = b.footprint.shape == ShapeType::kCylinder ? b.footprint.radius_m() : 0.0;
    rho = std::max(rho, ra + rb + o.clearance_m);
  }
  return ApproximationBound(rho, o);
}

Footprint RandomFootprint(RandomGenerator& rng, double lo, double hi) {
  return rng.Bernoulli(0.5) ? Footprint::Box(rng.Uniform(lo, hi), rng.Uniform(lo, hi))
                            : Footprint::Disc(rng.Uniform(lo, hi));
}

struct Scene {
  Polygon2 region;
  std::vector<PlacedFootprint> obstacles;
  Footprint footprint;
  double yaw = 0.0;
  FreeSpaceOptions options;
};

// Seeded scenes: a rectangular, convex or U-shaped table, 0-12 obstacles at any yaw, a box or
// disc footprint at any yaw, clearance 0-2 cm, edge margin 0-1 cm.
Scene RandomScene(RandomGenerator& rng) {
  Scene s;
  const int kind = static_cast<int>(rng.UniformInt(0, 2));
  if (kind == 0) {
    s.region = Rectangle(rng.Uniform(0.8, 1.4), rng.Uniform(0.5, 0.9));
  } else if (kind == 1) {
    std::vector<Vector2> pts;
    for (int i = 0; i < 9; ++i) pts.emplace_back(rng.Uniform(-0.6, 0.6), rng.Uniform(-0.4, 0.4));
    s.region = ConvexHull(pts);
  } else {
    s.region = UShape();
  }
  const auto [lo, hi] = PolygonBounds(s.region);
  const int n = static_cast<int>(rng.UniformInt(0, 12));
  for (int i = 0; i < n; ++i) {
    s.obstacles.push_back({RandomFootprint(rng, 0.03, 0.25),
                           Pose2{rng.Uniform(lo.x(), hi.x()), rng.Uniform(lo.y(), hi.y()),
                                 rng.Uniform(-M_PI, M_PI)}});
  }
  s.footprint = RandomFootprint(rng, 0.03, 0.22);
  s.yaw = rng.Bernoulli(0.5) ? 0.0 : rng.Uniform(-M_PI, M_PI);
  s.options.clearance_m = rng.Uniform(0.0, 0.02);
  s.options.edge_margin_m = rng.Bernoulli(0.3) ? 0.0 : rng.Uniform(0.0, 0.01);
  return s;
}

TEST(FreeSpaceTest, OptionsAndInputsAreChecked) {
  const Polygon2 table = Rectangle(1.2, 0.8);
  const Footprint box = Footprint::Box(0.2, 0.1);
  FreeSpaceOptions bad;
  bad.clearance_m = -0.01;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
  bad = {};
  bad.disc_segments = 4;
  EXPECT_THROW(ComputeFreeSpace(table, {}, box, 0.0, bad), std::invalid_argument);
  bad = {};
  bad.disc_segments = 30;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
  bad = {};
  bad.disc_error_m = -1.0;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
  bad = {};
  bad.disc_tolerance_m = 0.0;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
  EXPECT_THROW(ComputeFreeSpace({{0, 0}, {1, 0}}, {}, box, 0.0), std::invalid_argument);
  EXPECT_THROW(ComputeFreeSpace({{0, 0}, {1, 0}, {2, 0}}, {}, box, 0.0), std::invalid_argument);
  // A bow tie crosses itself.
  EXPECT_THROW(ComputeFreeSpace({{0, 0}, {1, 1}, {1, 0}, {0, 1}}, {}, box, 0.0),
               std::invalid_argument);
  EXPECT_THROW(ComputeFreeSpace({{0, 0}, {1, 0}, {NAN, 1}}, {}, box, 0.0), std::invalid_argument);
  EXPECT_THROW(ComputeFreeSpace(table, {}, Footprint::Box(-0.1, 0.1), 0.0),
               std::invalid_argument);
  EXPECT_THROW(ComputeFreeSpace(table, {{box, Pose2{NAN, 0, 0}}}, box, 0.0),
               std::invalid_argument);
  const FreeSpace f = ComputeFreeSpace(table, {}, box, 0.0);
  EXPECT_THROW(f.Nearest({0, 0}, -1.0), std::invalid_argument);
  EXPECT_THROW(f.Within({{0, 0}, {1, 0}}), std::invalid_argument);
  // A repeated closing vertex and either orientation are fine.
  Polygon2 cw = {{-0.6, 0.4}, {0.6, 0.4}, {0.6, -0.4}, {-0.6, -0.4}, {-0.6, 0.4}};
  EXPECT_NEAR(ComputeFreeSpace(cw, {}, box, 0.0).Area(), 1.0 * 0.7, 1e-7);
  EXPECT_TRUE(FreeSpace().empty());
  EXPECT_FALSE(FreeSpace().Nearest({0, 0}).has_value());
}

TEST(FreeSpaceTest, ABoxOnAnEmptyTableHasTheShrunkRectangle) {
  const Polygon2 table = Rectangle(1.2, 0.8);
  const FreeSpace f = ComputeFreeSpace(table, {}, Footprint::Box(0.2, 0.1), 0.0);
  EXPECT_NEAR(f.Area(), 1.0 * 0.7, 1e-7);
  ASSERT_EQ(f.Polygons().size(), 1u);
  EXPECT_TRUE(f.Contains({0.49, 0.34}));
  EXPECT_FALSE(f.Contains({0.51, 0.0}));
  // Turned a quarter: the extents swap.
  EXPECT_NEAR(ComputeFreeSpace(table, {}, Footprint::Box(0.2, 0.1), M_PI / 2).Area(), 1.1 * 0.6,
              1e-7);
  // Turned 45 degrees: the bounding square of side (0.2 + 0.1) / sqrt(2).
  const double s = 0.3 / std::sqrt(2.0);
  EXPECT_NEAR(ComputeFreeSpace(table, {}, Footprint::Box(0.2, 0.1), M_PI / 4).Area(),
              (1.2 - s) * (0.8 - s), 1e-7);
  // The nearest position to a point off the table is on the shrunk rectangle's edge.
  const auto n = f.Nearest({2.0, 0.1});
  ASSERT_TRUE(n.has_value());
  EXPECT_NEAR(n->x(), 0.5, 1e-8);
  EXPECT_NEAR(n->y(), 0.1, 1e-12);
  const auto same = f.Nearest({0.1, 0.1});
  ASSERT_TRUE(same.has_value());
  EXPECT_EQ(*same, Vector2(0.1, 0.1));
}

TEST(FreeSpaceTest, ADiscObstacleIsGrownByTheCircumscribedPolygon) {
  const Polygon2 table = Rectangle(1.2, 0.8);
  FreeSpaceOptions o;
  o.clearance_m = 0.01;
  const std::vector<PlacedFootprint> obstacles = {{Footprint::Disc(0.2), Pose2{0, 0, 0}}};
  const FreeSpace f = ComputeFreeSpace(table, obstacles, Footprint::Disc(0.1), 0.0, o);
  // The region shrinks by the radius (and the margin), the obstacle grows to a 32-gon around
  // the disc of radius 0.1 + 0.05 + 0.01.
  const double rho = 0.16, n = o.disc_segments;
  const double inner = (1.2 - 0.1) * (0.8 - 0.1);
  EXPECT_NEAR(f.Area(), inner - n * rho * rho * std::tan(M_PI / n), 1e-6);
  // Towards an edge of the 32-gon the free space starts at rho, towards a vertex at
  // rho / cos(pi / n): the polygon's excess over the disc, the bound of the header.
  const Vector2 to_vertex(std::cos(M_PI / n), std::sin(M_PI / n));
  EXPECT_TRUE(f.Contains({rho + 1e-6, 0.0}));
  EXPECT_FALSE(f.Contains(to_vertex * (rho + 1e-6)));
  EXPECT_TRUE(f.Contains(to_vertex * (rho / std::cos(M_PI / n) + 1e-6)));
  // The nearest free position to the obstacle's centre is at its grown polygon's edge.
  const auto p = f.Nearest({0.0, 0.0});
  ASSERT_TRUE(p.has_value());
  EXPECT_GE(p->norm(), rho);
  EXPECT_LE(p->norm(), rho / std::cos(M_PI / n) + 1e-9);
  EXPECT_GE(FootprintSignedDistance(Footprint::Disc(0.1), Pose2{p->x(), p->y(), 0},
                                    obstacles[0].footprint, obstacles[0].pose),
            o.clearance_m);
}

TEST(FreeSpaceTest, ANonConvexTableSplitsWhereTheFootprintDoesNotPass) {
  // A 0.18 m square fits the U's arms (0.2 wide) but not its bar (0.15 high).
  const FreeSpace f = ComputeFreeSpace(UShape(), {}, Footprint::Box(0.18, 0.18), 0.0);
  ASSERT_EQ(f.Polygons().size(), 2u);
  EXPECT_NEAR(f.Area(), 2 * 0.02 * 0.42, 1e-7);
  EXPECT_FALSE(f.Contains({0.0, 0.1}));
  EXPECT_TRUE(f.Contains({0.4, 0.3}));
  // From the bar's middle the nearest spot is in an arm, as far in as the square's half.
  const auto p = f.Nearest({0.0, 0.1});
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(std::abs(p->x()), 0.39, 1e-8);
  EXPECT_NEAR(p->y(), 0.1, 1e-8);
  // A box 0.1 high passes along the bar: one component.
  EXPECT_EQ(ComputeFreeSpace(UShape(), {}, Footprint::Box(0.18, 0.1), 0.0).Polygons().size(), 1u);
  // Turned 45 degrees the square reaches 0.127 from its centre: it no longer fits the arms.
  EXPECT_TRUE(ComputeFreeSpace(UShape(), {}, Footprint::Box(0.18, 0.18), M_PI / 4).empty());
}

TEST(FreeSpaceTest, DerivedSpacesRestrictTheCentres) {
  const Polygon2 table = Rectangle(1.2, 0.8);
  const Footprint box = Footprint::Box(0.2, 0.1);
  const FreeSpace f = ComputeFreeSpace(table, {}, box, 0.0);
  // The right half of the table with 1 cm to spare on every side: x in [0.11, 0.49], y in
  // [-0.34, 0.34] (the polygon of the margin's disc has sides along the axes).
  const FreeSpace right = f.Within({{0, -0.4}, {0.6, -0.4}, {0.6, 0.4}, {0, 0.4}}, 0.01);
  EXPECT_NEAR(right.Area(), (0.49 - 0.11) * 0.68, 1e-7);
  // Centres left of x = -0.2.
  const FreeSpace left = f.IntersectCentres({{-1, -1}, {-0.2, -1}, {-0.2, 1}, {-1, 1}});
  EXPECT_NEAR(left.Area(), 0.3 * 0.7, 1e-7);
  const FreeSpace rest = f.SubtractCentres({{-1, -1}, {-0.2, -1}, {-0.2, 1}, {-1, 1}});
  EXPECT_NEAR(rest.Area(), 0.7 * 0.7, 1e-7);
  const PlacedFootprint other{Footprint::Box(0.2, 0.1), Pose2{0, 0, 0}};
  const FreeSpace without = f.Without(other);
  EXPECT_NEAR(without.Area(), 0.7 - 0.4 * 0.2, 1e-7);
  EXPECT_FALSE(without.Contains({0.19, 0.0}));
  EXPECT_TRUE(without.Contains({0.2 + 1e-8, 0.0}));  // touching, beyond the safety margin
  // A spot that is a move away: not within 5 cm of where the box is.
  const auto away = f.Nearest({0.1, 0.1}, 0.05);
  ASSERT_TRUE(away.has_value());
  EXPECT_GE((*away - Vector2(0.1, 0.1)).norm(), 0.05);
  EXPECT_LE((*away - Vector2(0.1, 0.1)).norm(), 0.05 + ApproximationBound(0.05, {}));
}

// Every position the free space contains is free by the exact signed distance (obstacles with
// the clearance, the region with the edge margin), every position free with the approximation
// bound to spare is contained, and the nearest position is free and no farther than the
// nearest found by a dense brute-force search.
TEST(FreeSpaceTest, RandomScenesAgreeWithTheExactSignedDistance) {
  RandomGenerator rng(20261222);
  int contained = 0, tight = 0, nearest_checked = 0, empty_spaces = 0;
  double compute_ms = 0.0;
  for (int scene = 0; scene < 60; ++scene) {
    const Scene s = RandomScene(rng);
    const auto t0 = std::chrono::steady_clock::now();
    const FreeSpace f = ComputeFreeSpace(s.region, s.obstacles, s.footprint, s.yaw, s.options);
    compute_ms +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const double bound = ApproximationBound(s.footprint, s.obstacles, s.options);
    const auto [lo, hi] = PolygonBounds(s.region);
    auto margin_at = [&](const Vector2& p) {
      return FreeMargin(s.footprint, Pose2{p.x(), p.y(), s.yaw}, s.region, s.obstacles,
                        s.options);
    };
    for (int i = 0; i < 1500; ++i) {
      const Vector2 p(rng.Uniform(lo.x(), hi.x()), rng.Uniform(lo.y(), hi.y()));
      const double m = margin_at(p);
      if (f.Contains(p)) {
        ++contained;
        EXPECT_GE(m, 0.0) << "scene " << scene << " at " << p.transpose();
      } else if (m > bound) {
        ADD_FAILURE() << "scene " << scene << ": free by " << m << " m at " << p.transpose()
                      << " but not in the free space (bound " << bound << ")";
      }
      if (m > bound) ++tight;
    }
    if (f.empty()) {
      ++empty_spaces;
      continue;
    }
    // Nearest: free, and no farther than the nearest point of a 5 mm grid that is free with the
    // bound to spare (those the free space must contain).
    std::vector<Vector2> grid_free;
    for (double x = lo.x(); x <= hi.x(); x += 0.005)
      for (double y = lo.y(); y <= hi.y(); y += 0.005)
        if (margin_at({x, y}) > bound) grid_free.emplace_back(x, y);
    for (int q = 0; q < 5; ++q) {
      const Vector2 target(rng.Uniform(lo.x() - 0.2, hi.x() + 0.2),
                           rng.Uniform(lo.y() - 0.2, hi.y() + 0.2));
      const auto n = f.Nearest(target);
      ASSERT_TRUE(n.has_value());
      EXPECT_GE(margin_at(*n), 0.0) << "scene " << scene << ": nearest " << n->transpose();
      double brute = kInf;
      for (const Vector2& g : grid_free) brute = std::min(brute, (g - target).norm());
      EXPECT_LE((*n - target).norm(), brute + 1e-9) << "scene " << scene;
      ++nearest_checked;
    }
  }
  // The sample must exercise both sides.
  EXPECT_GT(contained, 5000);
  EXPECT_GT(tight, 5000);
  EXPECT_GT(nearest_checked, 150);
  EXPECT_GT(empty_spaces, 0);
  std::cout << "60 scenes: " << contained << " sampled positions contained, " << empty_spaces
            << " empty spaces, " << nearest_checked << " nearest queries; mean "
            << compute_ms / 60 << " ms per free space\n";
}

// A crowded table leaves no spot for a bowl: the free space is empty, which is an answer, and
// the largest free disc says how much room there is (no farther from the brute-force largest
// than the tolerance and the bound).
TEST(FreeSpaceTest, AnEmptySpaceReportsTheLargestFreeDisc) {
  const Polygon2 table = Rectangle(1.0, 0.6);
  std::vector<PlacedFootprint> obstacles;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 3; ++j)
      obstacles.push_back({i % 2 ? Footprint::Disc(0.14) : Footprint::Box(0.14, 0.12),
                           Pose2{-0.4 + 0.2 * i, -0.2 + 0.2 * j, 0.3 * i}});
  FreeSpaceOptions o;
  o.clearance_m = 0.01;
  o.edge_margin_m = 0.005;
  const Footprint bowl = Footprint::Disc(0.16);
  EXPECT_TRUE(ComputeFreeSpace(table, obstacles, bowl, 0.0, o).empty());
  const auto disc = LargestFreeDisc(table, obstacles, o);
  ASSERT_TRUE(disc.has_value());
  const Footprint fits = Footprint::Disc(2 * disc->radius_m);
  const Pose2 at{disc->centre.x(), disc->centre.y(), 0.0};
  EXPECT_GE(FreeMargin(fits, at, table, obstacles, o), 0.0);
  // Brute force: the largest radius over a 1 mm grid.
  double best = 0.0;
  for (double x = -0.5; x <= 0.5; x += 0.001) {
    for (double y = -0.3; y <= 0.3; y += 0.001) {
      double r = -SignedDistanceToPolygon(table, {x, y}) - o.edge_margin_m;
      for (const auto& b : obstacles) {
        r = std::min(r, FootprintPointSignedDistance(b.footprint, b.pose, {x, y}) - o.clearance_m);
      }
      best = std::max(best, r);
    }
  }
  const double bound = ApproximationBound(best + 0.07 + o.clearance_m, o);
  EXPECT_GE(disc->radius_m, best - 0.5 * o.disc_tolerance_m - bound - 1e-6);
  EXPECT_LE(disc->radius_m, best + 1e-3);  // the grid is 1 mm
  EXPECT_LT(2 * disc->radius_m, 0.16);
  std::cout << "largest free disc " << 2 * disc->radius_m << " m (brute force " << 2 * best
            << " m)\n";
  // A table covered whole has not even a point free.
  EXPECT_FALSE(LargestFreeDisc(table, {{Footprint::Box(1.2, 0.8), Pose2{}}}, o).has_value());
}

// The free space agrees with the tabletop scene's own conflict test (PlacementConflicts).
TEST(FreeSpaceTest, PositionsFreeForTheSceneHaveNoPlacementConflicts) {
  TabletopScene scene;
  scene.table.polygon_T = Rectangle(1.2, 0.8);
  RandomGenerator rng(7);
  for (int i = 0; i < 10; ++i) {
    TableObject o;
    o.id = "o" + std::to_string(i);
    o.shape = rng.Bernoulli(0.5) ? ShapeType::kBox : ShapeType::kCylinder;
    const double a = rng.Uniform(0.05, 0.2);
    o.size_m = Vector3(a, o.shape == ShapeType::kBox ? rng.Uniform(0.05, 0.2) : a, 0.1);
    o.pose = Pose2{rng.Uniform(-0.5, 0.5), rng.Uniform(-0.3, 0.3), rng.Uniform(-M_PI, M_PI)};
    scene.objects.push_back(o);
  }
  TableObject mug;
  mug.id = "mug";
  mug.shape = ShapeType::kBox;
  mug.size_m = Vector3(0.12, 0.08, 0.1);
  mug.pose = Pose2{0.7, 0.0, 0.4};  // off the table for now
  scene.objects.push_back(mug);
  std::vector<PlacedFootprint> obstacles;
  for (const auto& o : scene.objects)
    if (o.id != "mug") obstacles.push_back({o.footprint(), o.pose});
  FreeSpaceOptions opt;
  opt.clearance_m = 0.01;
  const FreeSpace f =
      ComputeFreeSpace(scene.table.polygon_T, obstacles, mug.footprint(), mug.pose.yaw_rad, opt);
  ASSERT_FALSE(f.empty());
  int checked = 0;
  for (const PolygonWithHoles2& p : f.Polygons()) {
    for (const Vector2& v : p.outer) {
      const Pose2 pose{v.x(), v.y(), mug.pose.yaw_rad};
      EXPECT_TRUE(PlacementConflicts(scene, "mug", pose, std::nullopt, opt.clearance_m).empty());
      EXPECT_LE(FootprintExcursion(mug.footprint(), pose, scene.table.polygon_T), 0.0);
      ++checked;
    }
  }
  EXPECT_GT(checked, 10);
}

}  // namespace
}  // namespace spatialcot
