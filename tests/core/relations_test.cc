#include "spatialcot/core/relations.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "spatialcot/core/random.h"

namespace spatialcot {
namespace {

constexpr double kDeg = M_PI / 180.0;

Predicate Pair(Relation r, double margin_m = 0.0) {
  Predicate p;
  p.relation = r;
  p.subjects = {"s"};
  p.reference = "r";
  p.margin_m = margin_m;
  return p;
}

TEST(RelationsTest, DirectionalValuesAreGapsBetweenExtentsMinusTheMargin) {
  const Footprint box = Footprint::Box(0.2, 0.1);
  const Footprint disc = Footprint::Disc(0.3);
  // Box at x = -0.3 spans [-0.4, -0.2] in x; the disc at x = 0.1 spans [-0.05, 0.25].
  const Pose2 s{-0.3, 0.0, 0.0}, r{0.1, 0.0, 0.0};
  EXPECT_NEAR(PairRelationValue(Pair(Relation::kLeftOf, 0.01), box, s, disc, r), 0.14, 1e-12);
  EXPECT_NEAR(PairRelationValue(Pair(Relation::kRightOf, 0.01), box, s, disc, r),
              -0.4 - 0.25 - 0.01, 1e-12);
  // Turned 90 degrees the box spans [-0.35, -0.25].
  const Pose2 s90{-0.3, 0.0, M_PI / 2};
  EXPECT_NEAR(PairRelationValue(Pair(Relation::kLeftOf), box, s90, disc, r), 0.20, 1e-12);
  // y: the box at y = -0.3 spans [-0.35, -0.25]; the disc at 0 spans [-0.15, 0.15].
  const Pose2 sy{0.0, -0.3, 0.0}, ry{0.0, 0.0, 0.0};
  EXPECT_NEAR(PairRelationValue(Pair(Relation::kInFrontOf), box, sy, disc, ry), 0.10, 1e-12);
  EXPECT_NEAR(PairRelationValue(Pair(Relation::kBehind), box, sy, disc, ry), -0.5, 1e-12);
  EXPECT_THROW(PairRelationValue(Pair(Relation::kAligned), box, s, disc, r), std::invalid_argument);
}

TEST(RelationsTest, NearIsTheDistanceToTheNearerBound) {
  Predicate p = Pair(Relation::kNear);
  p.min_m = 0.1;
  p.max_m = 0.3;
  const Footprint f = Footprint::Disc(0.1);
  EXPECT_NEAR(PairRelationValue(p, f, {0.2, 0, 0}, f, {0, 0, 0}), 0.1, 1e-12);
  EXPECT_NEAR(PairRelationValue(p, f, {0.5, 0, 0}, f, {0, 0, 0}), -0.2, 1e-12);
  EXPECT_NEAR(PairRelationValue(p, f, {0.05, 0, 0}, f, {0, 0, 0}), -0.05, 1e-12);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NEAR(NearValue({0.05, 0}, {0, 0}, -inf, 0.3), 0.25, 1e-12);
  EXPECT_NEAR(NearValue({0.05, 0}, {0, 0}, 0.1, inf), -0.05, 1e-12);
}

TEST(RelationsTest, ParallelToABoxEdgeAndToADiscTangent) {
  Predicate p = Pair(Relation::kParallel);
  p.tolerance_rad = 10 * kDeg;
  const Footprint knife = Footprint::Box(0.02, 0.2);  // long along its own y
  const Footprint tray = Footprint::Box(0.4, 0.3);
  // Right of the tray: the nearest edge is the tray's right side, along y. The knife's long
  // axis is along y at yaw 0: parallel.
  EXPECT_NEAR(PairRelationValue(p, knife, {0.3, 0, 0}, tray, {0, 0, 0}), 10 * kDeg, 1e-12);
  // Turned by 25 degrees: violated by 15.
  EXPECT_NEAR(PairRelationValue(p, knife, {0.3, 0, 25 * kDeg}, tray, {0, 0, 0}), -15 * kDeg, 1e-12);
  // Turned by 180 degrees: a line, still parallel.
  EXPECT_NEAR(PairRelationValue(p, knife, {0.3, 0, M_PI}, tray, {0, 0, 0}), 10 * kDeg, 1e-9);
  // Behind the tray: the nearest edge is the back side, along x; the knife along y is 90 off.
  EXPECT_NEAR(PairRelationValue(p, knife, {0, 0.3, 0}, tray, {0, 0, 0}), -80 * kDeg, 1e-12);
  // A plate: the tangent at the nearest point. Right of it the tangent runs along y.
  const Footprint plate = Footprint::Disc(0.26);
  EXPECT_NEAR(PairRelationValue(p, knife, {0.2, 0, 0}, plate, {0, 0, 0}), 10 * kDeg, 1e-12);
  // Diagonally up-right (45 degrees): the tangent is at 135 degrees, the knife's axis at 90.
  EXPECT_NEAR(PairRelationValue(p, knife, {0.2, 0.2, 0}, plate, {0, 0, 0}), -35 * kDeg, 1e-12);
  // A disc subject has no axis: it holds.
  EXPECT_NEAR(PairRelationValue(p, plate, {0.2, 0.2, 1.0}, tray, {0, 0, 0}), 10 * kDeg, 1e-12);
}

TEST(RelationsTest, FacingIsTheAngleBetweenTheFrontAndTheReference) {
  Predicate p = Pair(Relation::kFacing);
  p.tolerance_rad = 10 * kDeg;
  const Footprint f = Footprint::Box(0.1, 0.05);
  EXPECT_NEAR(PairRelationValue(p, f, {0, 0, 0}, f, {1, 0, 0}), 10 * kDeg, 1e-12);
  EXPECT_NEAR(PairRelationValue(p, f, {0, 0, M_PI / 2}, f, {1, 0, 0}), -80 * kDeg, 1e-12);
  EXPECT_NEAR(PairRelationValue(p, f, {0, 0, 0}, f, {-1, 0, 0}), -170 * kDeg, 1e-12);
  EXPECT_NEAR(PairRelationValue(p, f, {0, 0, -3 * kDeg}, f, {1, 0.1, 0}),
              10 * kDeg - (std::atan2(0.1, 1.0) + 3 * kDeg), 1e-12);
}

TEST(RelationsTest, AlignedIsTheToleranceMinusTheStripHalfWidth) {
  const std::vector<Vector2> c = {{0, 0}, {0.2, 0.02}, {0.4, 0.01}};
  EXPECT_NEAR(AlignedValue(c, "x", 0.03), 0.02, 1e-12);
  EXPECT_NEAR(AlignedValue(c, "y", 0.03), 0.03 - 0.2, 1e-12);
  // A diagonal row is aligned along "any".
  const std::vector<Vector2> d = {{0, 0}, {0.1, 0.1}, {0.2, 0.2}};
  EXPECT_NEAR(AlignedValue(d, "any", 0.01), 0.01, 1e-12);
  EXPECT_LT(AlignedValue(d, "x", 0.01), 0.0);
  EXPECT_THROW(AlignedValue(d, "z", 0.01), std::invalid_argument);
  // The pairwise pieces hold exactly when the strip does.
  for (const double tol : {0.004, 0.005, 0.0051, 0.01, 0.02}) {
    bool all = true;
    for (const auto& a : c)
      for (const auto& b : c) all = all && AlignedPairValue(a, b, 1, tol) >= 0.0;
    EXPECT_EQ(all, AlignedValue(c, "x", tol) >= 0.0) << tol;
  }
}

// The analytic gradients against central differences on random poses, for every pair relation.
TEST(RelationsTest, GradientsMatchFiniteDifferences) {
  RandomGenerator rng(7);
  const Relation relations[] = {Relation::kLeftOf, Relation::kRightOf, Relation::kInFrontOf,
                                Relation::kBehind, Relation::kNear,    Relation::kParallel,
                                Relation::kFacing};
  const double h = 1e-7;
  int checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    for (const Relation r : relations) {
      Predicate p = Pair(r, 0.01);
      p.min_m = 0.05;
      p.max_m = 0.3;
      const Footprint fs = rng.Uniform(0, 1) < 0.3
                               ? Footprint::Disc(rng.Uniform(0.05, 0.3))
                               : Footprint::Box(rng.Uniform(0.02, 0.3), rng.Uniform(0.02, 0.3));
      const Footprint fr = rng.Uniform(0, 1) < 0.4
                               ? Footprint::Disc(rng.Uniform(0.05, 0.3))
                               : Footprint::Box(rng.Uniform(0.02, 0.3), rng.Uniform(0.02, 0.3));
      const Pose2 s{rng.Uniform(-0.5, 0.5), rng.Uniform(-0.4, 0.4), rng.Uniform(-M_PI, M_PI)};
      const Pose2 q{rng.Uniform(-0.5, 0.5), rng.Uniform(-0.4, 0.4), rng.Uniform(-M_PI, M_PI)};
      PairGradient g;
      const double v = PairRelationValue(p, fs, s, fr, q, &g);
      auto at = [&](double dx, double dy, double dyaw, double rx, double ry, double ryaw) {
        return PairRelationValue(p, fs, {s.x + dx, s.y + dy, s.yaw_rad + dyaw}, fr,
                                 {q.x + rx, q.y + ry, q.yaw_rad + ryaw});
      };
      const double fd[6] = {(at(h, 0, 0, 0, 0, 0) - at(-h, 0, 0, 0, 0, 0)) / (2 * h),
                            (at(0, h, 0, 0, 0, 0) - at(0, -h, 0, 0, 0, 0)) / (2 * h),
                            (at(0, 0, h, 0, 0, 0) - at(0, 0, -h, 0, 0, 0)) / (2 * h),
                            (at(0, 0, 0, h, 0, 0) - at(0, 0, 0, -h, 0, 0)) / (2 * h),
                            (at(0, 0, 0, 0, h, 0) - at(0, 0, 0, 0, -h, 0)) / (2 * h),
                            (at(0, 0, 0, 0, 0, h) - at(0, 0, 0, 0, 0, -h)) / (2 * h)};
      const double an[6] = {g.d_p_TS.x(), g.d_p_TS.y(), g.d_yaw_S,
                            g.d_p_TR.x(), g.d_p_TR.y(), g.d_yaw_R};
      // Skip the kinks (a one-sided difference disagrees with the centred one there).
      const double left = (v - at(-h, 0, 0, 0, 0, 0)) / h, right = (at(h, 0, 0, 0, 0, 0) - v) / h;
      if (std::abs(left - right) > 1e-4) continue;
      bool smooth = true;
      for (int k = 0; k < 6; ++k) {
        const double d = [&] {
          double e[6] = {0, 0, 0, 0, 0, 0};
          e[k] = h;
          return (at(e[0], e[1], e[2], e[3], e[4], e[5]) - v) / h -
                 (v - at(-e[0], -e[1], -e[2], -e[3], -e[4], -e[5])) / h;
        }();
        smooth = smooth && std::abs(d) < 1e-4;
      }
      if (!smooth) continue;
      for (int k = 0; k < 6; ++k) {
        EXPECT_NEAR(an[k], fd[k], 1e-5) << RelationName(r) << " trial " << trial << " k " << k;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 2500);
}

TEST(RelationsTest, ParallelAndFacingRoundTripThroughJson) {
  for (const Relation r : {Relation::kParallel, Relation::kFacing}) {
    Predicate p = Pair(r);
    p.tolerance_rad = 0.2;
    const Json j = ToJson(p);
    EXPECT_EQ(j["relation"], RelationName(r));
    const auto back = PredicateFromJson(j);
    ASSERT_TRUE(back.ok()) << back.status().message();
    EXPECT_EQ(back->relation, r);
    EXPECT_DOUBLE_EQ(back->tolerance_rad, 0.2);
  }
  EXPECT_EQ(ParseRelation("parallel").value(), Relation::kParallel);
  EXPECT_EQ(ParseRelation("facing").value(), Relation::kFacing);
  Json bad = ToJson(Pair(Relation::kFacing));
  bad["tolerance_rad"] = -1.0;
  EXPECT_FALSE(PredicateFromJson(bad).ok());
}

}  // namespace
}  // namespace spatialcot
