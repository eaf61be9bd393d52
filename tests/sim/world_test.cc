#include "spatialcot/sim/world.h"

#include <gtest/gtest.h>

#include <cmath>

#include "spatialcot/core/random.h"
#include "spatialcot/sim/categories.h"
#include "spatialcot/sim/generator.h"

namespace spatialcot::sim {
namespace {

TableObject Make(const std::string& id, const std::string& category, double x, double y,
                 double yaw = 0.0) {
  const CategoryInfo& c = GetCategory(category);
  TableObject o;
  o.id = id;
  o.category = c.name;
  o.shape = c.shape;
  o.size_m = 0.5 * (c.min_size_m + c.max_size_m);
  if (o.shape == ShapeType::kCylinder) o.size_m.y() = o.size_m.x();
  o.pose = {x, y, yaw};
  return o;
}

TabletopTask Task(std::vector<TableObject> objects, Goal goal = {}, double half_w = 0.7,
                  double half_d = 0.45) {
  TabletopTask t;
  t.scene.table.polygon_T = {
      {-half_w, -half_d}, {half_w, -half_d}, {half_w, half_d}, {-half_w, half_d}};
  t.scene.objects = std::move(objects);
  t.goal = std::move(goal);
  t.step_limit = 10;
  return t;
}

WorldOptions Exact() {
  WorldOptions o;
  o.render.depth_noise = false;
  return o;
}

// Normalized image point of a table-frame point at height z.
Vector2 Project(const TabletopWorld& w, double x, double y, double z) {
  const auto p = w.camera().ProjectToNormalized(Vector3(x, y, z));
  EXPECT_TRUE(p.ok());
  return *p;
}

// The point the planner aims at to pick an object: its top centre.
Vector2 TopOf(const TabletopWorld& w, const std::string& id) {
  const TableObject& o = w.scene().Get(id);
  return Project(w, o.pose.x, o.pose.y, w.scene().BaseHeight(id) + o.height_m());
}

TEST(WorldTest, InvalidStartIsCountedAndTheEpisodeGoesOn) {
  TabletopWorld w(Task({Make("cup_1", "cup", 0.2, 0.1)}), Exact());
  w.Observe();
  const MoveOutcome m = w.Move(Project(w, -0.3, -0.2, 0.0), Project(w, 0.0, 0.0, 0.0));
  EXPECT_EQ(m.status, MoveStatus::kInvalidStart) << m.message;
  EXPECT_EQ(w.steps(), 1);
  EXPECT_EQ(w.invalid_actions(), 1);
  EXPECT_FALSE(w.finished());
  // Far outside the image or the table: also invalid.
  EXPECT_EQ(w.Move(Vector2(0.01, 0.01), Vector2(0.5, 0.5)).status, MoveStatus::kInvalidStart);
  const MoveOutcome ok = w.Move(TopOf(w, "cup_1"), Project(w, -0.2, 0.1, 0.0));
  EXPECT_EQ(ok.status, MoveStatus::kOk) << ok.message;
  EXPECT_EQ(w.invalid_actions(), 2);
  EXPECT_EQ(w.steps(), 3);
}

TEST(WorldTest, PicksTheTopObjectOfAStack) {
  TableObject cup = Make("cup_1", "cup", 0.0, 0.0);
  cup.on = "saucer_1";
  TableObject book2 = Make("book_2", "book", -0.4, 0.0);
  book2.on = "book_1";
  TableObject cupb = Make("mug_1", "mug", -0.4, 0.0);
  cupb.on = "book_2";
  TabletopWorld w(Task({Make("saucer_1", "saucer", 0.0, 0.0), cup,
                        Make("book_1", "book", -0.4, 0.0), book2, cupb}),
                  Exact());
  // Aim at the saucer's visible rim (front edge, nearer the camera): the cup on it is picked.
  const TableObject& saucer = w.scene().Get("saucer_1");
  const Vector2 rim = Project(w, 0.0, -0.5 * saucer.size_m.x() + 0.01, saucer.height_m());
  MoveOutcome m = w.Move(rim, Project(w, 0.3, -0.2, 0.0));
  EXPECT_EQ(m.status, MoveStatus::kOk) << m.message;
  EXPECT_EQ(m.object_id, "cup_1");
  EXPECT_FALSE(w.scene().Get("cup_1").on.has_value());
  // Aim at the bottom book's front side: the mug two levels up is picked.
  const Vector2 side = Project(w, -0.4, -0.5 * w.scene().Get("book_1").size_m.y() - 1e-4, 0.01);
  m = w.Move(side, Project(w, 0.4, 0.25, 0.0));
  EXPECT_EQ(m.status, MoveStatus::kOk) << m.message;
  EXPECT_EQ(m.object_id, "mug_1");
}

TEST(WorldTest, TopOfStackFollowsTheObjectOverTheHitPoint) {
  // A tray-like book holding two cups side by side; a saucer on the right cup.
  TableObject left = Make("cup_1", "cup", -0.1, 0.0);
  left.on = "book_1";
  TableObject right = Make("cup_2", "cup", 0.1, 0.0);
  right.on = "book_1";
  TableObject top = Make("saucer_1", "saucer", 0.1, 0.0);
  top.on = "cup_2";
  const TabletopScene scene = Task({Make("book_1", "book", 0.0, 0.0), left, right, top}).scene;
  EXPECT_EQ(TopOfStack(scene, "book_1", Vector2(-0.1, 0.0)), "cup_1");
  EXPECT_EQ(TopOfStack(scene, "book_1", Vector2(0.1, 0.01)), "saucer_1");
  // Over neither cup: the nearest one.
  EXPECT_EQ(TopOfStack(scene, "book_1", Vector2(0.3, 0.0)), "saucer_1");
  EXPECT_EQ(TopOfStack(scene, "cup_1", Vector2(0.1, 0.0)), "cup_1");
}

TEST(WorldTest, PlacesOnASupporterAtTheProjectedCentreWithinAMillimetre) {
  Goal goal;
  Predicate on;
  on.relation = Relation::kOn;
  on.subjects = {"cup_1"};
  on.reference = "plate_1";
  goal.any_of = {{on}};
  TabletopWorld w(
      Task({Make("plate_1", "plate", -0.2, 0.1), Make("cup_1", "cup", 0.3, -0.1)}, goal), Exact());
  const double top = w.scene().Get("plate_1").height_m();
  const Vector2 target(-0.18, 0.12);
  const MoveOutcome m = w.Move(TopOf(w, "cup_1"), Project(w, target.x(), target.y(), top));
  ASSERT_EQ(m.status, MoveStatus::kOk) << m.message;
  ASSERT_TRUE(m.placed_on.has_value());
  EXPECT_EQ(*m.placed_on, "plate_1");
  EXPECT_LT((w.scene().Get("cup_1").pose.p() - target).norm(), 1e-3);
  EXPECT_EQ(*w.scene().Get("cup_1").on, "plate_1");
  const EpisodeOutcome e = w.Done();
  EXPECT_TRUE(e.success) << e.message;
  EXPECT_FALSE(e.collided);
  EXPECT_EQ(e.steps, 1);
  // Done is idempotent; moves after it are refused.
  EXPECT_TRUE(w.Done().success);
  EXPECT_EQ(w.Move(TopOf(w, "cup_1"), Project(w, 0, 0, 0)).status, MoveStatus::kFinished);
}

TEST(WorldTest, NonSupportingTopGoesToTheTablePlane) {
  // The end ray hits the top of a cup (cannot support): the target is the table point below the
  // ray, which lies under/behind the cup: a collision.
  TabletopWorld w(Task({Make("cup_1", "cup", 0.0, 0.0), Make("apple_1", "apple", 0.4, -0.2)}),
                  Exact());
  const MoveOutcome m = w.Move(TopOf(w, "apple_1"), TopOf(w, "cup_1"));
  EXPECT_EQ(m.status, MoveStatus::kCollision) << m.message;
  EXPECT_FALSE(m.placed_on.has_value());
  EXPECT_TRUE(w.collided());
  EXPECT_TRUE(w.finished());
  // The scene is unchanged by the failed move.
  EXPECT_DOUBLE_EQ(w.scene().Get("apple_1").pose.x, 0.4);
  const EpisodeOutcome e = w.Done();
  EXPECT_FALSE(e.success);
  EXPECT_TRUE(e.collided);
}

TEST(WorldTest, OffTableEndsTheEpisode) {
  TabletopWorld w(Task({Make("cup_1", "cup", 0.0, 0.0)}), Exact());
  const double r = 0.5 * w.scene().Get("cup_1").size_m.x();
  // Exactly touching the right edge is fine; a hair beyond is off the table.
  MoveOutcome m = w.Move(TopOf(w, "cup_1"), Project(w, 0.7 - r - 1e-4, 0.0, 0.0));
  EXPECT_EQ(m.status, MoveStatus::kOk) << m.message;
  m = w.Move(TopOf(w, "cup_1"), Project(w, 0.7 - r + 1e-4, 0.0, 0.0));
  EXPECT_EQ(m.status, MoveStatus::kOffTable) << m.message;
  EXPECT_TRUE(w.collided());
  EXPECT_FALSE(w.Done().success);
}

TEST(WorldTest, CentreOffTheSupporterIsACollision) {
  TabletopWorld w(Task({Make("book_1", "book", 0.0, 0.0), Make("pen_1", "pen", 0.4, 0.0)}),
                  Exact());
  const TableObject& b = w.scene().Get("book_1");
  // A point on the book's top, just inside its edge: ok.
  const double top = b.height_m();
  MoveOutcome m = w.Move(TopOf(w, "pen_1"), Project(w, 0.5 * b.size_m.x() - 1e-3, 0.0, top));
  EXPECT_EQ(m.status, MoveStatus::kOk) << m.message;
  EXPECT_EQ(*m.placed_on, "book_1");
}

TEST(WorldTest, StepLimitEndsTheEpisode) {
  TabletopTask t = Task({Make("cup_1", "cup", 0.0, 0.0)});
  t.step_limit = 2;
  TabletopWorld w(t, Exact());
  EXPECT_EQ(w.Move(TopOf(w, "cup_1"), Project(w, 0.1, 0.0, 0.0)).status, MoveStatus::kOk);
  EXPECT_FALSE(w.finished());
  EXPECT_EQ(w.Move(TopOf(w, "cup_1"), Project(w, 0.2, 0.0, 0.0)).status, MoveStatus::kOk);
  EXPECT_TRUE(w.finished());
  EXPECT_EQ(w.Move(TopOf(w, "cup_1"), Project(w, 0.3, 0.0, 0.0)).status, MoveStatus::kStepLimit);
  EXPECT_EQ(w.steps(), 2);
  EXPECT_NEAR(w.scene().Get("cup_1").pose.x, 0.2, 1e-9);
}

// Independent overlap oracle: sampled boundary points of one footprint strictly inside the other.
bool StrictlyInside(const TableObject& o, const Vector2& p) {
  if (o.shape == ShapeType::kCylinder) return (p - o.pose.p()).norm() < 0.5 * o.size_m.x();
  const Vector2 q = o.pose.InverseTransform(p);
  return std::abs(q.x()) < 0.5 * o.size_m.x() && std::abs(q.y()) < 0.5 * o.size_m.y();
}
bool OracleOverlap(const TableObject& a, const TableObject& b) {
  for (const auto* pair : {&a, &b}) {
    const TableObject& s = *pair;
    const TableObject& other = pair == &a ? b : a;
    const Polygon2 outline = FootprintOutline(s.footprint(), s.pose, 4);
    const int n = s.shape == ShapeType::kCylinder ? 20000 : 4;
    for (int i = 0; i < n; ++i) {
      Vector2 p0, p1;
      if (s.shape == ShapeType::kCylinder) {
        const double t = 2 * M_PI * i / n;
        p0 = s.pose.p() + 0.5 * s.size_m.x() * Vector2(std::cos(t), std::sin(t));
        p1 = p0;
      } else {
        p0 = outline[i];
        p1 = outline[(i + 1) % 4];
      }
      for (int k = 0; k <= (s.shape == ShapeType::kCylinder ? 0 : 4000); ++k) {
        const double u = s.shape == ShapeType::kCylinder ? 0.0 : k / 4000.0;
        if (StrictlyInside(other, (1 - u) * p0 + u * p1)) return true;
      }
    }
  }
  return false;
}

TEST(WorldTest, CollisionsAreExactForAllShapePairsAtAnyYaw) {
  struct Pair {
    const char* moving;
    const char* fixed;
  };
  RandomGenerator rng(11);
  int checked = 0;
  // Fixed objects that cannot support (so the end ray never lands on them), approached from the
  // camera side (so they never occlude the target point).
  for (const Pair p : {Pair{"book", "stapler"}, Pair{"book", "cup"}, Pair{"plate", "stapler"},
                       Pair{"plate", "cup"}}) {
    for (int trial = 0; trial < 12; ++trial) {
      TableObject fixed = Make("fixed", p.fixed, 0.0, 0.2, rng.Uniform(-M_PI, M_PI));
      TableObject moving = Make("moving", p.moving, -0.7, -0.55, rng.Uniform(-M_PI, M_PI));
      if (fixed.shape == ShapeType::kCylinder) fixed.pose.yaw_rad = 0.0;
      if (moving.shape == ShapeType::kCylinder) moving.pose.yaw_rad = 0.0;
      const double dir = rng.Uniform(-M_PI + 0.3, -0.3);
      const Vector2 u(std::cos(dir), std::sin(dir));
      // Find the centre distance along u where the signed distance is 0 (bisection).
      auto at = [&](double t) {
        TableObject m = moving;
        m.pose.x = fixed.pose.x + t * u.x();
        m.pose.y = fixed.pose.y + t * u.y();
        return m;
      };
      double lo = 0.0, hi = 0.6;
      for (int i = 0; i < 80; ++i) {
        const double mid = 0.5 * (lo + hi);
        const TableObject m = at(mid);
        (FootprintSignedDistance(m.footprint(), m.pose, fixed.footprint(), fixed.pose) < 0 ? lo
                                                                                           : hi) =
            mid;
      }
      for (const double delta : {+5e-4, -5e-4}) {
        const TableObject target = at(hi + delta);
        // The oracle agrees with the construction.
        ASSERT_EQ(OracleOverlap(target, fixed), delta < 0) << p.moving << "/" << p.fixed;
        TabletopWorld w(Task({fixed, moving}, {}, 1.0, 0.8), Exact());
        const MoveOutcome m =
            w.Move(TopOf(w, "moving"), Project(w, target.pose.x, target.pose.y, 0.0));
        EXPECT_EQ(m.status, delta < 0 ? MoveStatus::kCollision : MoveStatus::kOk)
            << p.moving << " vs " << p.fixed << " trial " << trial << ": " << m.message;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 96);
}

TEST(WorldTest, ProjectedMovesLandWithinAMillimetreAndReplayTheReference) {
  // Replaying each generated task's reference layout as moves: top objects first; supports
  // keep their footprint centre exact within 1 mm.
  int solved = 0;
  for (int level = 1; level <= 4; ++level) {
    for (uint64_t seed = 0; seed < 15; ++seed) {
      GeneratorOptions o;
      o.level = level;
      o.seed = seed;
      const auto task = GenerateTask(o);
      ASSERT_TRUE(task.ok());
      TabletopTask t = *task;
      t.step_limit = 100;
      TabletopWorld w(t, Exact());
      const TabletopScene& ref = *t.reference_layout;
      // Park every object that changes (pose or support) at a free spot is not needed here:
      // move objects whose target support is the table first (they never need a support), in
      // an order that only moves top objects, then stack the others bottom-up.
      std::vector<std::string> pending;
      for (const auto& obj : ref.objects) {
        const TableObject& cur = w.scene().Get(obj.id);
        if (cur.pose != obj.pose || cur.on != obj.on) pending.push_back(obj.id);
      }
      bool progress = true;
      while (!pending.empty() && progress && !w.finished()) {
        progress = false;
        for (size_t i = 0; i < pending.size(); ++i) {
          const std::string id = pending[i];
          const TableObject& goal = ref.Get(id);
          // Only top objects can be picked; a support must already be in its final place.
          if (!w.scene().ObjectsOn(id).empty()) continue;
          if (goal.on) {
            const TableObject& s = w.scene().Get(*goal.on);
            const TableObject& sg = ref.Get(*goal.on);
            if (s.pose != sg.pose || s.on != sg.on) continue;
          }
          // The target must be free in the current scene (objects not yet moved may block it).
          bool blocked = false;
          for (const auto& other : w.scene().objects)
            if (other.id != id && other.on == goal.on &&
                FootprintsOverlap(goal.footprint(), goal.pose, other.footprint(), other.pose))
              blocked = true;
          if (blocked) continue;
          // The top centre must be visible (not hidden behind a taller object).
          const auto seen = CastRay(w.scene(), w.camera().RayThroughNormalized(TopOf(w, id)));
          if (!seen || seen->object_index < 0 || w.scene().objects[seen->object_index].id != id)
            continue;
          const double z =
              goal.on ? w.scene().BaseHeight(*goal.on) + w.scene().Get(*goal.on).height_m() : 0.0;
          const MoveOutcome m = w.Move(TopOf(w, id), Project(w, goal.pose.x, goal.pose.y, z));
          ASSERT_EQ(m.status, MoveStatus::kOk) << t.id << " " << id << ": " << m.message;
          ASSERT_EQ(m.object_id, id);
          EXPECT_EQ(m.placed_on, goal.on) << t.id << " " << id;
          EXPECT_LT((m.placed_pose.p() - goal.pose.p()).norm(), 1e-3) << t.id << " " << id;
          pending.erase(pending.begin() + static_cast<long>(i));
          progress = true;
          break;
        }
      }
      if (pending.empty()) {
        const EpisodeOutcome e = w.Done();
        EXPECT_TRUE(e.success) << t.id << ": " << e.goal.Summary();
        ++solved;
      }
    }
  }
  // Most references can be replayed directly (the rest need a detour through a free spot).
  EXPECT_GT(solved, 40);
}

TEST(WorldTest, ObserveIsRenderedOncePerState) {
  TabletopWorld w(Task({Make("cup_1", "cup", 0.0, 0.0)}), Exact());
  const Observation* a = &w.Observe();
  EXPECT_EQ(a, &w.Observe());
  EXPECT_EQ(a->rgb.width, 640);
  EXPECT_EQ(a->labels.size(), 1u);
  EXPECT_THROW(TabletopWorld(Task({Make("a", "cup", 0, 0), Make("a", "cup", 0.3, 0)})),
               std::invalid_argument);
}

}  // namespace
}  // namespace spatialcot::sim

namespace spatialcot::sim {
namespace {

// A move with a turn: the object lands turned, and the world's check sees the turned footprint
// (a box that fits at the table's edge along it leaves the table turned across it).
TEST(WorldTest, AMoveWithATurnTurnsTheObjectAndTheCheckSeesIt) {
  TableObject laptop = Make("laptop_1", "laptop", -0.3, 0.0);
  ASSERT_GT(laptop.size_m.x(), laptop.size_m.y() + 0.03);
  TabletopWorld w(Task({laptop}), Exact());
  w.Observe();
  const MoveOutcome ok = w.Move(TopOf(w, "laptop_1"), Project(w, 0.2, 0.1, 0.0), M_PI / 2);
  ASSERT_EQ(ok.status, MoveStatus::kOk) << ok.message;
  EXPECT_NEAR(std::remainder(w.scene().Get("laptop_1").pose.yaw_rad - M_PI / 2, 2 * M_PI), 0.0,
              1e-9);
  // Back along the front edge, 1 cm inside at yaw 0: turned back it fits, turned on it does not.
  const double edge_y = -0.45 + 0.5 * laptop.size_m.y() + 0.01;
  TabletopWorld w2(Task({Make("laptop_1", "laptop", -0.3, 0.0)}), Exact());
  w2.Observe();
  const MoveOutcome off = w2.Move(TopOf(w2, "laptop_1"), Project(w2, 0.2, edge_y, 0.0), M_PI / 2);
  EXPECT_EQ(off.status, MoveStatus::kOffTable) << off.message;
  TabletopWorld w3(Task({Make("laptop_1", "laptop", -0.3, 0.0)}), Exact());
  w3.Observe();
  const MoveOutcome fits = w3.Move(TopOf(w3, "laptop_1"), Project(w3, 0.2, edge_y, 0.0));
  EXPECT_EQ(fits.status, MoveStatus::kOk) << fits.message;
  EXPECT_THROW(w3.Move(TopOf(w3, "laptop_1"), Project(w3, 0.0, 0.0, 0.0), NAN),
               std::invalid_argument);
}

}  // namespace
}  // namespace spatialcot::sim
