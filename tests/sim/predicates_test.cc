#include "spatialcot/sim/predicates.h"

#include <gtest/gtest.h>

#include <cmath>

namespace spatialcot::sim {
namespace {

TableObject Box(const std::string& id, double x, double y, double sx, double sy, double yaw = 0.0,
                double sz = 0.05) {
  TableObject o;
  o.id = id;
  o.category = "book";
  o.shape = ShapeType::kBox;
  o.size_m = Vector3(sx, sy, sz);
  o.pose = {x, y, yaw};
  return o;
}

TableObject Disc(const std::string& id, double x, double y, double d, double h = 0.05) {
  TableObject o;
  o.id = id;
  o.category = "plate";
  o.shape = ShapeType::kCylinder;
  o.size_m = Vector3(d, d, h);
  o.pose = {x, y, 0.0};
  return o;
}

TabletopScene Scene(std::vector<TableObject> objects) {
  TabletopScene s;
  s.table.polygon_T = {{-0.7, -0.45}, {0.7, -0.45}, {0.7, 0.45}, {-0.7, 0.45}};
  s.objects = std::move(objects);
  return s;
}

Polygon2 Rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

constexpr double kTiny = 1e-6;

TEST(PredicateTest, LeftRightFrontBehindAtTheMargin) {
  // Reference disc radius 0.1 at the origin; subject box 0.1 x 0.2 (half x 0.05).
  struct Case {
    Relation relation;
    Vector2 dir;  // where the subject must be
    bool along_x;
  };
  for (const Case& c :
       {Case{Relation::kLeftOf, {-1, 0}, true}, Case{Relation::kRightOf, {1, 0}, true},
        Case{Relation::kInFrontOf, {0, -1}, false}, Case{Relation::kBehind, {0, 1}, false}}) {
    SCOPED_TRACE(RelationName(c.relation));
    const double half = c.along_x ? 0.05 : 0.1;
    for (const double delta : {+kTiny, -kTiny}) {
      // Centre distance so that the gap is margin + delta.
      const double d = 0.1 + half + kRelationMarginM + delta;
      const TabletopScene s =
          Scene({Box("s", d * c.dir.x(), d * c.dir.y(), 0.1, 0.2), Disc("r", 0, 0, 0.2)});
      const auto check = CheckPredicate(MakeBinary(c.relation, "s", "r"), s);
      EXPECT_EQ(check.holds, delta > 0) << check.detail;
      if (delta > 0) {
        EXPECT_EQ(check.violation_m, 0.0);
      } else {
        EXPECT_NEAR(check.violation_m, kTiny, 1e-9);
      }
    }
    // The opposite side fails clearly.
    const TabletopScene s =
        Scene({Box("s", -0.4 * c.dir.x(), -0.4 * c.dir.y(), 0.1, 0.2), Disc("r", 0, 0, 0.2)});
    EXPECT_FALSE(CheckPredicate(MakeBinary(c.relation, "s", "r"), s).holds);
  }
}

TEST(PredicateTest, BinaryRelationsUseRotatedExtents) {
  // A 0.02 x 0.2 box rotated by 90 degrees spans 0.1 m in x on each side.
  const TabletopScene s =
      Scene({Box("fork", -0.2, 0, 0.02, 0.2, M_PI / 2), Box("plate", 0, 0, 0.1, 0.1)});
  // Gap: (0 - 0.05) - (-0.2 + 0.1) = 0.05.
  auto c = CheckPredicate(MakeBinary(Relation::kLeftOf, "fork", "plate", 0.05 - kTiny), s);
  EXPECT_TRUE(c.holds) << c.detail;
  c = CheckPredicate(MakeBinary(Relation::kLeftOf, "fork", "plate", 0.05 + kTiny), s);
  EXPECT_FALSE(c.holds) << c.detail;
  // At yaw 0 the same box is narrow: the gap is 0.14.
  const TabletopScene s0 =
      Scene({Box("fork", -0.2, 0, 0.02, 0.2, 0.0), Box("plate", 0, 0, 0.1, 0.1)});
  EXPECT_TRUE(
      CheckPredicate(MakeBinary(Relation::kLeftOf, "fork", "plate", 0.14 - kTiny), s0).holds);
  EXPECT_FALSE(
      CheckPredicate(MakeBinary(Relation::kLeftOf, "fork", "plate", 0.14 + kTiny), s0).holds);
}

TEST(PredicateTest, NearBounds) {
  const TabletopScene s = Scene({Disc("a", 0.3, 0.4, 0.1), Disc("b", 0, 0, 0.1)});  // distance 0.5
  EXPECT_TRUE(CheckPredicate(MakeNear("a", "b", 0.5 + kTiny), s).holds);
  EXPECT_FALSE(CheckPredicate(MakeNear("a", "b", 0.5 - kTiny), s).holds);
  EXPECT_TRUE(CheckPredicate(MakeNear("a", "b", 1.0, 0.5 - kTiny), s).holds);
  const auto far = CheckPredicate(MakeNear("a", "b", 1.0, 0.5 + kTiny), s);
  EXPECT_FALSE(far.holds);
  EXPECT_NEAR(far.violation_m, kTiny, 1e-9);
}

TEST(PredicateTest, OnObjectAndOnTable) {
  TableObject cup = Disc("cup", 0.1, 0.1, 0.08);
  cup.on = "saucer";
  const TabletopScene s =
      Scene({Disc("saucer", 0.1, 0.1, 0.15), cup, Disc("plate", -0.3, 0, 0.26)});
  EXPECT_TRUE(CheckPredicate(MakeOn("cup", "saucer"), s).holds);
  EXPECT_FALSE(CheckPredicate(MakeOn("cup", "plate"), s).holds);
  EXPECT_FALSE(CheckPredicate(MakeOn("cup", "table"), s).holds);
  EXPECT_TRUE(CheckPredicate(MakeOn("saucer", "table"), s).holds);
  EXPECT_FALSE(CheckPredicate(MakeOn("saucer", "cup"), s).holds);
  Predicate all = MakeOn("saucer", "table");
  all.subjects = {"saucer", "plate"};
  EXPECT_TRUE(CheckPredicate(all, s).holds);
  all.subjects = {"saucer", "cup"};
  EXPECT_FALSE(CheckPredicate(all, s).holds);
  // MakeOnTable builds the same predicate for several subjects.
  const Predicate on_table = MakeOnTable({"saucer", "plate"});
  EXPECT_EQ(on_table.relation, Relation::kOn);
  EXPECT_EQ(on_table.reference, "table");
  EXPECT_EQ(on_table.subjects, (std::vector<std::string>{"saucer", "plate"}));
  EXPECT_TRUE(CheckPredicate(on_table, s).holds);
  EXPECT_FALSE(CheckPredicate(MakeOnTable({"saucer", "cup"}), s).holds);
}

TEST(PredicateTest, InsideAndOutsideRegions) {
  const Polygon2 left = Rect(-0.7, -0.45, 0.0, 0.45);
  // Disc of radius 0.05 touching the zone border from inside, and a hair beyond.
  EXPECT_TRUE(CheckPredicate(MakeInside({"a"}, left), Scene({Disc("a", -0.05, 0, 0.1)})).holds);
  EXPECT_FALSE(
      CheckPredicate(MakeInside({"a"}, left), Scene({Disc("a", -0.05 + kTiny, 0, 0.1)})).holds);
  // Rotated box: 45 degrees, 0.1 x 0.1, half diagonal 0.0707.
  const double hd = 0.05 * std::sqrt(2.0);
  EXPECT_TRUE(
      CheckPredicate(MakeInside({"b"}, left), Scene({Box("b", -hd - kTiny, 0, 0.1, 0.1, M_PI / 4)}))
          .holds);
  EXPECT_FALSE(
      CheckPredicate(MakeInside({"b"}, left), Scene({Box("b", -hd + kTiny, 0, 0.1, 0.1, M_PI / 4)}))
          .holds);

  const Polygon2 middle = Rect(-0.2, -0.15, 0.2, 0.15);
  auto outside = [&](const TableObject& o) {
    return CheckPredicate(MakeOutside({}, middle), Scene({o})).holds;
  };
  EXPECT_TRUE(outside(Disc("a", 0.25 + kTiny, 0, 0.1)));
  EXPECT_FALSE(outside(Disc("a", 0.25 - kTiny, 0, 0.1)));
  // Disc near a corner: the distance to the corner counts, not to the edge lines.
  const double off = 0.05 / std::sqrt(2.0);
  EXPECT_TRUE(outside(Disc("a", 0.2 + off + kTiny, 0.15 + off + kTiny, 0.1)));
  EXPECT_FALSE(outside(Disc("a", 0.2 + off - kTiny, 0.15 + off - kTiny, 0.1)));
  EXPECT_FALSE(outside(Disc("a", 0.0, 0.0, 0.1)));  // fully inside
  EXPECT_TRUE(outside(Box("b", 0.2 + hd + kTiny, 0.0, 0.1, 0.1, M_PI / 4)));
  EXPECT_FALSE(outside(Box("b", 0.2 + hd - kTiny, 0.0, 0.1, 0.1, M_PI / 4)));
  // A big box that contains the whole region is not outside.
  EXPECT_FALSE(outside(Box("b", 0.0, 0.0, 0.6, 0.6)));
  // Empty subjects = all objects.
  const TabletopScene two = Scene({Disc("a", 0.5, 0, 0.1), Disc("c", 0.0, 0.0, 0.1)});
  EXPECT_FALSE(CheckPredicate(MakeOutside({}, middle), two).holds);
  EXPECT_TRUE(CheckPredicate(MakeOutside({"a"}, middle), two).holds);
}

TEST(PredicateTest, AlignedRows) {
  const TabletopScene s =
      Scene({Disc("a", -0.4, 0.0, 0.05), Disc("b", 0.0, 0.06, 0.05), Disc("c", 0.4, 0.03, 0.05)});
  // Half-width of the y spread: 0.03.
  EXPECT_TRUE(CheckPredicate(MakeAligned({"a", "b", "c"}, "x", 0.03 + kTiny), s).holds);
  EXPECT_FALSE(CheckPredicate(MakeAligned({"a", "b", "c"}, "x", 0.03 - kTiny), s).holds);
  EXPECT_FALSE(CheckPredicate(MakeAligned({"a", "b", "c"}, "y", 0.03), s).holds);
  // A diagonal line is aligned along "any" only.
  const TabletopScene d =
      Scene({Disc("a", -0.3, -0.3, 0.05), Disc("b", 0.0, 0.0, 0.05), Disc("c", 0.3, 0.3, 0.05)});
  EXPECT_TRUE(CheckPredicate(MakeAligned({"a", "b", "c"}, "any", 1e-9), d).holds);
  EXPECT_FALSE(CheckPredicate(MakeAligned({"a", "b", "c"}, "x", 0.03), d).holds);
}

// parallel / facing (core/relations.h): angles, with a violation in radians and a one-to-one
// matching like the other pair relations.
TEST(PredicateTest, ParallelAndFacing) {
  const double deg = M_PI / 180.0;
  // A knife (long along its y) right of a plate; a second one turned 30 degrees.
  const TabletopScene s = Scene({Disc("plate", 0.0, 0.0, 0.26), Box("knife", 0.2, 0.0, 0.02, 0.2),
                                 Box("turned", -0.2, 0.0, 0.02, 0.2, 30 * deg)});
  Predicate par = MakeBinary(Relation::kParallel, "knife", "plate");
  par.tolerance_rad = 10 * deg;
  EXPECT_TRUE(CheckPredicate(par, s).holds);
  par.subjects = {"turned"};
  const PredicateCheck c = CheckPredicate(par, s);
  EXPECT_FALSE(c.holds);
  EXPECT_NEAR(c.violation_m, 20 * deg, 1e-9);
  EXPECT_NE(c.detail.find("angle"), std::string::npos) << c.detail;
  par.tolerance_rad = 31 * deg;
  EXPECT_TRUE(CheckPredicate(par, s).holds);
  // Facing: the knife's +x points at the plate only when turned to 180 degrees.
  Predicate face = MakeBinary(Relation::kFacing, "knife", "plate");
  EXPECT_FALSE(CheckPredicate(face, s).holds);
  TabletopScene t = s;
  t.Get("knife").pose.yaw_rad = M_PI - 5 * deg;
  EXPECT_TRUE(CheckPredicate(face, t).holds);
  // Matched: each of the two knives parallel to a distinct plate.
  const TabletopScene m =
      Scene({Disc("p1", -0.3, 0.0, 0.26), Disc("p2", 0.3, 0.0, 0.26),
             Box("k1", -0.1, 0.0, 0.02, 0.2), Box("k2", 0.3, 0.2, 0.02, 0.2, M_PI / 2)});
  Predicate mp = MakeMatched(Relation::kParallel, {"k1", "k2"}, {"p1", "p2"});
  EXPECT_TRUE(CheckPredicate(mp, m).holds) << CheckPredicate(mp, m).detail;
  // Both knives beside p1 only: one of them has no plate of its own.
  TabletopScene m1 = m;
  m1.Get("k2").pose = {-0.3, 0.2, M_PI / 2};
  EXPECT_FALSE(CheckPredicate(MakeMatched(Relation::kParallel, {"k1", "k2"}, {"p1"}), m1).holds);
}

TEST(PredicateTest, WithinTableAndNoOverlap) {
  // Table half-width 0.7: a 0.1 box at x = 0.65 touches the edge.
  EXPECT_TRUE(
      CheckPredicate(MakeWithinTable(), Scene({Box("a", 0.65 - kTiny, 0, 0.1, 0.1)})).holds);
  EXPECT_FALSE(
      CheckPredicate(MakeWithinTable(), Scene({Box("a", 0.65 + kTiny, 0, 0.1, 0.1)})).holds);
  EXPECT_FALSE(CheckPredicate(MakeWithinTable(), Scene({Box("a", 0.64, 0, 0.1, 0.1, 0.5)})).holds);
  // Discs touching do not overlap; a hair closer they do.
  EXPECT_TRUE(
      CheckPredicate(MakeNoOverlap(), Scene({Disc("a", 0, 0, 0.1), Disc("b", 0.1, 0, 0.1)})).holds);
  const auto c = CheckPredicate(MakeNoOverlap(),
                                Scene({Disc("a", 0, 0, 0.1), Disc("b", 0.1 - kTiny, 0, 0.1)}));
  EXPECT_FALSE(c.holds);
  EXPECT_NEAR(c.violation_m, kTiny, 1e-9);
  // Different levels may overlap in footprint.
  TableObject cup = Disc("cup", 0, 0, 0.08);
  cup.on = "plate";
  TabletopScene stacked = Scene({Disc("plate", 0, 0, 0.26), cup});
  EXPECT_TRUE(CheckPredicate(MakeNoOverlap(), stacked).holds);
  stacked.objects[1].on.reset();
  EXPECT_FALSE(CheckPredicate(MakeNoOverlap(), stacked).holds);
}

TEST(PredicateTest, OneToOneMatchingAgainstReferences) {
  // Two plates, two forks both left of plate p2 only: no one-to-one matching.
  const TabletopScene bad =
      Scene({Disc("p1", -0.3, 0, 0.2), Disc("p2", 0.3, 0, 0.2), Box("f1", 0.1, 0.1, 0.02, 0.18),
             Box("f2", 0.1, -0.15, 0.02, 0.18)});
  const Predicate left = MakeMatched(Relation::kLeftOf, {"f1", "f2"}, {"p1", "p2"});
  EXPECT_FALSE(CheckPredicate(left, bad).holds);
  // One fork left of each plate: a matching exists (f1 -> p1 needs x < -0.41).
  const TabletopScene good =
      Scene({Disc("p1", -0.3, 0, 0.2), Disc("p2", 0.3, 0, 0.2), Box("f1", -0.5, 0.1, 0.02, 0.18),
             Box("f2", 0.1, -0.1, 0.02, 0.18)});
  const auto c = CheckPredicate(left, good);
  EXPECT_TRUE(c.holds) << c.detail;
  // The matching must be one-to-one even when greedy choice would fail: f_a fits both plates,
  // f_b only p2.
  const TabletopScene tricky =
      Scene({Disc("p1", 0.0, 0, 0.2), Disc("p2", 0.5, 0, 0.2), Box("fa", -0.3, 0.1, 0.02, 0.18),
             Box("fb", 0.2, -0.2, 0.02, 0.18)});
  EXPECT_TRUE(
      CheckPredicate(MakeMatched(Relation::kLeftOf, {"fa", "fb"}, {"p1", "p2"}), tricky).holds);
  // More subjects than references never match.
  EXPECT_FALSE(CheckPredicate(MakeMatched(Relation::kLeftOf, {"fa", "fb"}, {"p2"}), tricky).holds);
  // Near with matching.
  Predicate near = MakeMatched(Relation::kNear, {"f1", "f2"}, {"p1", "p2"});
  near.max_m = 0.25;
  EXPECT_TRUE(CheckPredicate(near, good).holds);
  near.max_m = 0.2;
  EXPECT_FALSE(CheckPredicate(near, good).holds);
}

TEST(PredicateTest, UnknownIdsFailWithAMessage) {
  const TabletopScene s = Scene({Disc("a", 0, 0, 0.1)});
  const auto c = CheckPredicate(MakeBinary(Relation::kLeftOf, "a", "ghost"), s);
  EXPECT_FALSE(c.holds);
  EXPECT_NE(c.detail.find("ghost"), std::string::npos);
  EXPECT_FALSE(CheckPredicate(MakeInside({"ghost"}, Rect(0, 0, 1, 1)), s).holds);
}

TEST(PredicateTest, GoalAlternatives) {
  const TabletopScene s = Scene({Disc("a", -0.3, 0, 0.1), Disc("b", 0.3, 0, 0.1)});
  Goal g;
  g.any_of = {{MakeBinary(Relation::kRightOf, "a", "b"), MakeWithinTable()},
              {MakeBinary(Relation::kLeftOf, "a", "b"), MakeWithinTable()}};
  const GoalCheck c = CheckGoal(g, s);
  EXPECT_TRUE(c.holds);
  EXPECT_EQ(c.alternative, 1);
  EXPECT_NE(c.Summary().find("[ok]"), std::string::npos);
  g.any_of.pop_back();
  const GoalCheck f = CheckGoal(g, s);
  EXPECT_FALSE(f.holds);
  EXPECT_EQ(f.alternative, 0);
  EXPECT_NE(f.Summary().find("[FAIL]"), std::string::npos);
  EXPECT_FALSE(CheckGoal(Goal{}, s).holds);
}

}  // namespace
}  // namespace spatialcot::sim
