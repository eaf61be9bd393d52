#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "spatialcot/planner/tabletop_loop.h"
#include "spatialcot/sim/categories.h"
#include "spatialcot/sim/generator.h"
#include "spatialcot/sim/world.h"
#include "spatialcot/vlm/heuristic.h"
#include "spatialcot/vlm/noise.h"

namespace spatialcot::planner {
namespace {

// A reasoner that proposes to put one object exactly onto the spot of another one on the table:
// a collision unless the geometric layer moves the target.
class CollidingReasoner : public vlm::Reasoner {
 public:
  Result<vlm::ReasonerOutput> Propose(const vlm::ReasonerInput& in) override {
    ++calls_;
    vlm::ReasonerOutput out;
    const SceneGraph& g = *in.scene_graph;
    std::vector<const SceneObject*> on_table;
    auto has_something_on = [&](int id) {
      for (const auto& o : g.objects) {
        if (o.on && *o.on == id) return true;
      }
      return false;
    };
    // b must not hold things: aiming at it then puts a's centre on the table under b.
    const SceneObject* b = nullptr;
    for (const auto& o : g.objects) {
      const sim::CategoryInfo* info = sim::FindCategory(o.category);
      if (!o.on && info != nullptr && !info->can_support && !has_something_on(o.id)) b = &o;
    }
    for (const auto& o : g.objects) {
      if (!o.on && !has_something_on(o.id) && &o != b) on_table.push_back(&o);
    }
    if (b != nullptr) on_table.push_back(b);
    if (calls_ > 1 || on_table.size() < 2) {
      out.action = vlm::ActionKind::kDone;
      out.raw_text = "Action: done";
      return out;
    }
    const SceneObject& a = *on_table.front();
    const SceneObject& target = *on_table.back();
    auto project = [&](double x, double y, double z) {
      return *in.camera->ProjectToNormalized({x, y, z});
    };
    vlm::ImageMove m;
    m.start_norm = project(a.footprint_pose_S.x, a.footprint_pose_S.y, a.height_m);
    // The end point on the table right next to b's centre, where a would overlap b.
    m.end_norm = project(target.footprint_pose_S.x, target.footprint_pose_S.y, 0.0);
    out.action = vlm::ActionKind::kMove;
    out.move = m;
    out.raw_text = "Action: move";
    return out;
  }
  std::string name() const override { return "colliding"; }

 private:
  int calls_ = 0;
};

TabletopTask SomeTask(int level, uint64_t seed) {
  sim::GeneratorOptions g;
  g.level = level;
  g.seed = seed;
  auto task = sim::GenerateTask(g);
  EXPECT_TRUE(task.ok()) << task.status();
  return *task;
}

TEST(LoopTest, WithoutRefinementTheProposalCollides) {
  int collisions = 0;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    CollidingReasoner reasoner;
    LoopOptions options;
    options.refine = false;
    const EpisodeRecord e = RunTabletopEpisode(SomeTask(2, seed), reasoner, options);
    collisions += e.collided ? 1 : 0;
  }
  EXPECT_EQ(collisions, 5);
}

TEST(LoopTest, WithRefinementTheSameProposalIsMadeSafe) {
  int executed = 0;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    CollidingReasoner reasoner;
    LoopOptions options;
    options.refine = true;
    const EpisodeRecord e = RunTabletopEpisode(SomeTask(2, seed), reasoner, options);
    // Never a collision; the move is either made safe and executed, or refused with a reason.
    EXPECT_FALSE(e.collided) << "seed " << seed << ": " << e.message;
    ASSERT_FALSE(e.log.empty());
    if (e.log[0].executed.has_value()) {
      ++executed;
      EXPECT_GE(e.moves, 1) << e.log[0].refinement << " / " << e.log[0].result;
    } else {
      EXPECT_NE(e.log[0].refinement.find("not executed"), std::string::npos) << e.log[0].refinement;
    }
  }
  EXPECT_GE(executed, 4);
}

// A reasoner that answers its first call with First() and "done" after it.
class OneCallReasoner : public vlm::Reasoner {
 public:
  Result<vlm::ReasonerOutput> Propose(const vlm::ReasonerInput& in) override {
    if (++calls_ > 1) {
      vlm::ReasonerOutput out;
      out.action = vlm::ActionKind::kDone;
      return out;
    }
    return First(in);
  }

 protected:
  virtual Result<vlm::ReasonerOutput> First(const vlm::ReasonerInput& in) = 0;

 private:
  int calls_ = 0;
};

// Proposes one move of the object called `category`, naming it, but with the start point on
// another object (as a VLM's coordinates a few centimetres off do), and the end at the table's
// centre; then done.
class MisaimingReasoner : public OneCallReasoner {
 public:
  MisaimingReasoner(std::string named, std::string aimed_at)
      : named_(std::move(named)), aimed_at_(std::move(aimed_at)) {}
  std::string name() const override { return "test"; }

 protected:
  Result<vlm::ReasonerOutput> First(const vlm::ReasonerInput& in) override {
    vlm::ReasonerOutput out;
    const SceneGraph& g = *in.scene_graph;
    const SceneObject* wrong = nullptr;
    for (const auto& o : g.objects)
      if (o.category == aimed_at_) wrong = &o;
    if (wrong == nullptr) return NotFoundError("no " + aimed_at_ + " seen");
    vlm::ImageMove m;
    m.start_norm = *in.camera->ProjectToNormalized(
        {wrong->footprint_pose_S.x, wrong->footprint_pose_S.y, wrong->height_m});
    m.end_norm = *in.camera->ProjectToNormalized({0.0, 0.0, 0.0});
    m.label = named_;
    out.action = vlm::ActionKind::kMove;
    out.move = m;
    out.raw_text = "Action: move the " + named_;
    return out;
  }

 private:
  std::string named_, aimed_at_;
};

// The table-level objects of categories that occur once, with nothing on them.
std::vector<TableObject> LoneObjects(const TabletopScene& s) {
  std::vector<TableObject> lone;
  for (const auto& o : s.objects) {
    int same = 0;
    for (const auto& p : s.objects) same += p.category == o.category ? 1 : 0;
    if (same == 1 && !o.on && s.ObjectsOn(o.id).empty()) lone.push_back(o);
  }
  return lone;
}

// The first two of LoneObjects.
std::optional<std::pair<TableObject, TableObject>> TwoLoneObjects(const TabletopScene& s) {
  const std::vector<TableObject> lone = LoneObjects(s);
  if (lone.size() < 2) return std::nullopt;
  return std::make_pair(lone[0], lone[1]);
}

TEST(LoopTest, ANamedStartIsGroundedToTheObjectOfThatName) {
  int checked = 0;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    const TabletopTask task = SomeTask(2, seed);
    const auto pair = TwoLoneObjects(task.scene);
    if (!pair) continue;
    const auto& [named, aimed] = *pair;
    MisaimingReasoner reasoner(named.category, aimed.category);
    const EpisodeRecord e = RunTabletopEpisode(task, reasoner, LoopOptions{});
    EXPECT_FALSE(e.collided) << e.message;
    if (e.moves == 0) continue;  // refused with a reason (e.g. no free spot near the centre)
    ++checked;
    const TableObject& named_after = e.final_scene.Get(named.id);
    const TableObject& aimed_after = e.final_scene.Get(aimed.id);
    EXPECT_GT((named_after.pose.p() - named.pose.p()).norm(), 0.01)
        << "seed " << seed << ": the " << named.category << " did not move";
    EXPECT_LT((aimed_after.pose.p() - aimed.pose.p()).norm(), 1e-6)
        << "seed " << seed << ": the " << aimed.category << " under the start point moved";
  }
  EXPECT_GE(checked, 4);
}

// The image point of the top-face centre of the first seen object of `category`.
std::optional<Vector2> TopPoint(const vlm::ReasonerInput& in, const std::string& category) {
  for (const auto& o : in.scene_graph->objects) {
    if (o.category != category) continue;
    return *in.camera->ProjectToNormalized(
        {o.footprint_pose_S.x, o.footprint_pose_S.y, o.height_m});
  }
  return std::nullopt;
}

// Proposes to turn the object of `category` a quarter turn where it stands ("move the book from
// (x, y) to (x, y) rotated 90 degrees"); then done.
class TurningReasoner : public OneCallReasoner {
 public:
  explicit TurningReasoner(std::string category) : category_(std::move(category)) {}
  std::string name() const override { return "test"; }

 protected:
  Result<vlm::ReasonerOutput> First(const vlm::ReasonerInput& in) override {
    for (const auto& o : in.scene_graph->objects) {
      if (o.category != category_) continue;
      vlm::ReasonerOutput out;
      vlm::ImageMove m;
      m.start_norm = *TopPoint(in, category_);
      m.end_norm =
          *in.camera->ProjectToNormalized({o.footprint_pose_S.x, o.footprint_pose_S.y, 0.0});
      m.label = category_;
      m.rotation_deg = 90.0;
      out.action = vlm::ActionKind::kMove;
      out.move = m;
      out.raw_text = "Action: move the " + category_ + " rotated 90 degrees";
      return out;
    }
    return NotFoundError("no " + category_ + " seen");
  }

 private:
  std::string category_;
};

// A move that carries a turn is executed turned: the world's object ends a quarter turn from
// where it started (modulo a half turn: a box's footprint is symmetric), without a collision.
TEST(LoopTest, AMoveRotated90DegreesTurnsTheObjectInTheWorld) {
  int checked = 0;
  for (uint64_t seed = 1; seed <= 12 && checked < 4; ++seed) {
    const TabletopTask task = SomeTask(1 + static_cast<int>(seed % 2), seed);
    // A lone box clearly longer than wide, so that a quarter turn changes its footprint.
    std::optional<TableObject> box;
    for (const TableObject& o : LoneObjects(task.scene)) {
      if (o.footprint().shape == ShapeType::kCylinder) continue;
      const Vector2 size = o.size_m.head<2>();
      if (size.maxCoeff() > 1.3 * size.minCoeff()) box = o;
    }
    if (!box) continue;
    TurningReasoner reasoner(box->category);
    const EpisodeRecord e = RunTabletopEpisode(task, reasoner, LoopOptions{});
    EXPECT_FALSE(e.collided) << "seed " << seed << ": " << e.message;
    if (e.moves == 0) continue;  // refused with a reason (no room to turn it there)
    ++checked;
    const double turned =
        std::remainder(e.final_scene.Get(box->id).pose.yaw_rad - box->pose.yaw_rad, M_PI);
    EXPECT_NEAR(std::abs(turned), M_PI / 2, 0.1)
        << "seed " << seed << ": the " << box->category << " turned by " << turned << " rad";
  }
  EXPECT_GE(checked, 3);
}

// A stated relation between two named image points.
vlm::IntendedRelation NamedRelation(Relation relation, const Vector2& a, const std::string& a_name,
                                    const Vector2& b, const std::string& b_name) {
  vlm::IntendedRelation r;
  r.relation = relation;
  r.subject_norm = a;
  r.reference_norm = b;
  r.subject_label = a_name;
  r.reference_label = b_name;
  return r;
}

// Moves two objects to points 8 cm apart front to back and states them "aligned": the refined
// layout puts them in one left-to-right row.
class RowReasoner : public OneCallReasoner {
 public:
  RowReasoner(std::string a, std::string b, bool state_aligned)
      : a_(std::move(a)), b_(std::move(b)), aligned_(state_aligned) {}
  std::string name() const override { return "test"; }

 protected:
  Result<vlm::ReasonerOutput> First(const vlm::ReasonerInput& in) override {
    vlm::ReasonerOutput out;
    const auto pa = TopPoint(in, a_), pb = TopPoint(in, b_);
    if (!pa || !pb) return NotFoundError("objects not seen");
    auto table = [&](double x, double y) { return *in.camera->ProjectToNormalized({x, y, 0.0}); };
    out.action = vlm::ActionKind::kMove;
    out.layout = {vlm::ImageMove{*pa, table(-0.15, -0.04), a_},
                  vlm::ImageMove{*pb, table(0.15, 0.04), b_}};
    out.move = out.layout.front();
    if (aligned_) out.relations = {NamedRelation(Relation::kAligned, *pa, a_, *pb, b_)};
    out.raw_text = "Action: move";
    return out;
  }

 private:
  std::string a_, b_;
  bool aligned_;
};

TEST(LoopTest, StatedAlignedObjectsEndInOneRow) {
  int checked = 0;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    const TabletopTask task = SomeTask(2, seed);
    const auto pair = TwoLoneObjects(task.scene);
    if (!pair) continue;
    const auto& [a, b] = *pair;
    double dy[2] = {0, 0};
    bool both = true;
    for (int stated = 0; stated < 2; ++stated) {
      RowReasoner reasoner(a.category, b.category, stated == 1);
      const EpisodeRecord e = RunTabletopEpisode(task, reasoner, LoopOptions{});
      EXPECT_FALSE(e.collided) << e.message;
      if (e.moves < 2) both = false;
      dy[stated] = std::abs(e.final_scene.Get(a.id).pose.y - e.final_scene.Get(b.id).pose.y);
    }
    if (!both) continue;
    ++checked;
    // Perceived centres are a few millimetres off: the row holds to the stated 1 cm plus that.
    EXPECT_LT(dy[1], 0.02) << "seed " << seed << " (not stated: " << dy[0] << " m)";
    EXPECT_LT(dy[1], dy[0]) << "seed " << seed << ": stating the row should tighten it";
  }
  EXPECT_GE(checked, 3);
}

// Moves `a` to the table point `to_T`, stating `relations` between `a` and `b` (each: the
// relation and whether `a` is its subject).
class PairMoveReasoner : public OneCallReasoner {
 public:
  PairMoveReasoner(const TableObject& a, const TableObject& b, const Vector2& to_T,
                   std::vector<std::pair<Relation, bool>> relations)
      : a_(a), b_(b), to_T_(to_T), relations_(std::move(relations)) {}
  std::string name() const override { return "test"; }

 protected:
  Result<vlm::ReasonerOutput> First(const vlm::ReasonerInput& in) override {
    vlm::ReasonerOutput out;
    const auto pa = TopPoint(in, a_.category), pb = TopPoint(in, b_.category);
    if (!pa || !pb) return NotFoundError("objects not seen");
    out.action = vlm::ActionKind::kMove;
    out.move = vlm::ImageMove{*pa, *in.camera->ProjectToNormalized({to_T_.x(), to_T_.y(), 0.0}),
                              a_.category};
    for (const auto& [relation, a_is_subject] : relations_) {
      out.relations.push_back(a_is_subject
                                  ? NamedRelation(relation, *pa, a_.category, *pb, b_.category)
                                  : NamedRelation(relation, *pb, b_.category, *pa, a_.category));
    }
    out.raw_text = "Action: move";
    return out;
  }

 private:
  TableObject a_, b_;
  Vector2 to_T_;
  std::vector<std::pair<Relation, bool>> relations_;
};

TEST(LoopTest, AnObjectWhoseStatedRelationsHoldStaysWhereItIs) {
  int checked = 0;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    const TabletopTask task = SomeTask(2, seed);
    const auto pair = TwoLoneObjects(task.scene);
    if (!pair) continue;
    const auto& [a, b] = *pair;
    // The relation must hold by a clear margin (the stated margin and perception noise).
    const double gap = std::abs(a.pose.x - b.pose.x) - a.BoundingRadius() - b.BoundingRadius();
    if (gap < 0.03) continue;
    ++checked;
    // A noisy answer's new layout: `a` 6 cm further from `b`, with the relation they stand in.
    const bool left = a.pose.x < b.pose.x;
    PairMoveReasoner reasoner(a, b, a.pose.p() + Vector2(left ? -0.06 : 0.06, 0.0),
                              {{left ? Relation::kLeftOf : Relation::kRightOf, true}});
    const EpisodeRecord e = RunTabletopEpisode(task, reasoner, LoopOptions{});
    EXPECT_FALSE(e.collided) << e.message;
    EXPECT_LT((e.final_scene.Get(a.id).pose.p() - a.pose.p()).norm(), 1e-6)
        << "seed " << seed << ": " << e.message;
  }
  EXPECT_GE(checked, 3);
}

TEST(LoopTest, AContradictoryOrderingIsLeftOutAndTheFirstKept) {
  int checked = 0;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    const TabletopTask task = SomeTask(2, seed);
    const auto pair = TwoLoneObjects(task.scene);
    if (!pair) continue;
    const auto& [a, b] = *pair;
    // `a` to 0.25 m right of `b`, stated "a left of b" and then "b left of a" (a noisy point
    // grounded to the wrong object makes such a pair).
    PairMoveReasoner reasoner(a, b, b.pose.p() + Vector2(0.25, 0.0),
                              {{Relation::kLeftOf, true}, {Relation::kLeftOf, false}});
    const EpisodeRecord e = RunTabletopEpisode(task, reasoner, LoopOptions{});
    EXPECT_FALSE(e.collided) << e.message;
    if (e.moves == 0) continue;  // refused with a reason
    ++checked;
    ASSERT_FALSE(e.log.empty());
    EXPECT_NE(e.log.front().refinement.find("1 contradictory ordering(s) left out"),
              std::string::npos)
        << e.log.front().refinement;
    EXPECT_EQ(e.log.front().refinement.find("relations dropped"), std::string::npos)
        << e.log.front().refinement;
    EXPECT_LT(e.final_scene.Get(a.id).pose.x, e.final_scene.Get(b.id).pose.x) << "seed " << seed;
  }
  EXPECT_GE(checked, 3);
}

// Moves `a` next to `b` and states `a`, `b` and `c` in one row; `b` and `c` stand where they
// are, more than the row's tolerance apart front to back.
class RowWithFixedReasoner : public OneCallReasoner {
 public:
  RowWithFixedReasoner(const TableObject& a, const TableObject& b, const TableObject& c)
      : a_(a), b_(b), c_(c) {}
  std::string name() const override { return "test"; }

 protected:
  Result<vlm::ReasonerOutput> First(const vlm::ReasonerInput& in) override {
    vlm::ReasonerOutput out;
    const auto pa = TopPoint(in, a_.category), pb = TopPoint(in, b_.category),
               pc = TopPoint(in, c_.category);
    if (!pa || !pb || !pc) return NotFoundError("objects not seen");
    out.action = vlm::ActionKind::kMove;
    out.move = vlm::ImageMove{*pa, *in.camera->ProjectToNormalized({0.0, 0.0, 0.0}), a_.category};
    out.relations = {NamedRelation(Relation::kAligned, *pa, a_.category, *pb, b_.category),
                     NamedRelation(Relation::kAligned, *pa, a_.category, *pc, c_.category)};
    out.raw_text = "Action: move";
    return out;
  }

 private:
  TableObject a_, b_, c_;
};

TEST(LoopTest, ObjectsTheRelationsNameMayMoveWhenTheyStandWhereNoLayoutHolds) {
  int checked = 0;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    const TabletopTask task = SomeTask(3, seed);
    const std::vector<TableObject> lone = LoneObjects(task.scene);
    if (lone.size() < 3 || std::abs(lone[1].pose.y - lone[2].pose.y) < 0.05) continue;
    RowWithFixedReasoner reasoner(lone[0], lone[1], lone[2]);
    const EpisodeRecord e = RunTabletopEpisode(task, reasoner, LoopOptions{});
    EXPECT_FALSE(e.collided) << e.message;
    if (e.moves == 0) continue;  // refused with a reason
    ++checked;
    ASSERT_FALSE(e.log.empty());
    EXPECT_NE(e.log.front().refinement.find("freed to move"), std::string::npos)
        << "seed " << seed << ": " << e.log.front().refinement;
    const double dy =
        std::abs(e.final_scene.Get(lone[1].id).pose.y - e.final_scene.Get(lone[2].id).pose.y);
    EXPECT_LT(dy, 0.025) << "seed " << seed << ": " << e.message;
  }
  EXPECT_GE(checked, 2);
}

// Sets an object aside at one point, then moves it from there to another: a plan whose last
// move of the object is its target.
class AsideReasoner : public OneCallReasoner {
 public:
  explicit AsideReasoner(std::string category) : category_(std::move(category)) {}
  std::string name() const override { return "test"; }
  static constexpr double kAsideX = -0.3, kAsideY = -0.2, kFinalX = 0.3, kFinalY = 0.2;

 protected:
  Result<vlm::ReasonerOutput> First(const vlm::ReasonerInput& in) override {
    vlm::ReasonerOutput out;
    const SceneObject* o = nullptr;
    for (const auto& c : in.scene_graph->objects)
      if (c.category == category_) o = &c;
    if (o == nullptr) return NotFoundError("no " + category_ + " seen");
    auto table = [&](double x, double y) { return *in.camera->ProjectToNormalized({x, y, 0.0}); };
    const Vector2 start = *in.camera->ProjectToNormalized(
        {o->footprint_pose_S.x, o->footprint_pose_S.y, o->height_m});
    out.action = vlm::ActionKind::kMove;
    out.layout = {vlm::ImageMove{start, table(kAsideX, kAsideY), category_},
                  vlm::ImageMove{table(kAsideX, kAsideY), table(kFinalX, kFinalY), category_}};
    out.move = out.layout.front();
    out.raw_text = "Action: move";
    return out;
  }

 private:
  std::string category_;
};

TEST(LoopTest, AnObjectMovedTwiceInAPlanEndsAtItsLastTarget) {
  int checked = 0;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    const TabletopTask task = SomeTask(2, seed);
    const auto pair = TwoLoneObjects(task.scene);
    if (!pair) continue;
    AsideReasoner reasoner(pair->first.category);
    const EpisodeRecord e = RunTabletopEpisode(task, reasoner, LoopOptions{});
    EXPECT_FALSE(e.collided) << e.message;
    if (e.moves == 0) continue;  // refused with a reason
    ++checked;
    const Vector2 p = e.final_scene.Get(pair->first.id).pose.p();
    const double to_final = (p - Vector2(AsideReasoner::kFinalX, AsideReasoner::kFinalY)).norm();
    const double to_aside = (p - Vector2(AsideReasoner::kAsideX, AsideReasoner::kAsideY)).norm();
    EXPECT_LT(to_final, to_aside) << "seed " << seed << ": ended at " << p.transpose();
    EXPECT_EQ(e.moves, 1) << "seed " << seed << ": the aside move is not needed";
  }
  EXPECT_GE(checked, 3);
}

// Moves an object to the top centre of a support, stating (or not) that it goes right of it.
class BesideReasoner : public OneCallReasoner {
 public:
  BesideReasoner(std::string object, std::string support, bool state_right_of)
      : object_(std::move(object)), support_(std::move(support)), right_of_(state_right_of) {}
  std::string name() const override { return "test"; }

 protected:
  Result<vlm::ReasonerOutput> First(const vlm::ReasonerInput& in) override {
    vlm::ReasonerOutput out;
    const auto pa = TopPoint(in, object_), ps = TopPoint(in, support_);
    if (!pa || !ps) return NotFoundError("objects not seen");
    out.action = vlm::ActionKind::kMove;
    out.move = vlm::ImageMove{*pa, *ps, object_};
    if (right_of_) {
      out.relations = {NamedRelation(Relation::kRightOf, *pa, object_, *ps, support_)};
    }
    out.raw_text = "Action: move";
    return out;
  }

 private:
  std::string object_, support_;
  bool right_of_;
};

TEST(LoopTest, AnEndOnWhatTheAnswerPutsTheObjectBesideMeansTheTable) {
  int checked = 0;
  for (uint64_t seed = 1; seed <= 12 && checked < 3; ++seed) {
    const TabletopTask task = SomeTask(2, seed);
    // A lone support with nothing on it, and another lone object that fits on it.
    std::optional<TableObject> support, object;
    for (const auto& o : task.scene.objects) {
      int same = 0;
      for (const auto& p : task.scene.objects) same += p.category == o.category ? 1 : 0;
      const sim::CategoryInfo* info = sim::FindCategory(o.category);
      if (same != 1 || o.on || !task.scene.ObjectsOn(o.id).empty() || info == nullptr) continue;
      if (info->can_support && !support) {
        support = o;
      } else if (!info->can_support && !object) {
        object = o;
      }
    }
    if (!support || !object) continue;
    if (object->footprint().Area() > 0.5 * support->footprint().Area()) continue;
    std::optional<std::string> on[2];
    bool both = true;
    for (int stated = 0; stated < 2; ++stated) {
      BesideReasoner reasoner(object->category, support->category, stated == 1);
      const EpisodeRecord e = RunTabletopEpisode(task, reasoner, LoopOptions{});
      EXPECT_FALSE(e.collided) << e.message;
      if (e.moves < 1) both = false;
      on[stated] = e.final_scene.Get(object->id).on;
      if (stated == 1 && e.moves >= 1) {
        EXPECT_GT(e.final_scene.Get(object->id).pose.x, support->pose.x) << "seed " << seed;
      }
    }
    if (!both) continue;
    ++checked;
    EXPECT_EQ(on[0], std::optional<std::string>(support->id)) << "seed " << seed;
    EXPECT_FALSE(on[1].has_value()) << "seed " << seed << ": stated right of, put on it";
  }
  EXPECT_GE(checked, 2);
}

// Stacks a larger plate on a smaller one (hiding it whole), then asks to put the top plate back on
// the table 17 cm beside the stack's centre (a point the camera sees on the table), where it would
// overlap the plate it hid by 9 cm; then done.
class RestackingReasoner : public vlm::Reasoner {
 public:
  std::string name() const override { return "test"; }
  Result<vlm::ReasonerOutput> Propose(const vlm::ReasonerInput& in) override {
    ++calls_;
    vlm::ReasonerOutput out;
    out.raw_text = "Action: move";
    const SceneGraph& g = *in.scene_graph;
    auto top_of = [&](const SceneObject& o) {
      return *in.camera->ProjectToNormalized(
          {o.footprint_pose_S.x, o.footprint_pose_S.y, o.height_m});
    };
    const SceneObject* left = nullptr;
    const SceneObject* right = nullptr;
    const SceneObject* stacked = nullptr;
    for (const SceneObject& o : g.objects) {
      if (!stacked || o.height_m > stacked->height_m) stacked = &o;  // the top of the stack
      if (!left || o.footprint_pose_S.x < left->footprint_pose_S.x) left = &o;
      if (!right || o.footprint_pose_S.x > right->footprint_pose_S.x) right = &o;
    }
    if (calls_ == 1 && left && right && left != right) {
      out.action = vlm::ActionKind::kMove;
      out.move = vlm::ImageMove{top_of(*left), top_of(*right), "plate"};
      return out;
    }
    if (calls_ == 2 && stacked) {
      out.action = vlm::ActionKind::kMove;
      const Vector3 beside(stacked->footprint_pose_S.x + 0.17, stacked->footprint_pose_S.y, 0.0);
      out.move = vlm::ImageMove{top_of(*stacked), *in.camera->ProjectToNormalized(beside), "plate"};
      return out;
    }
    out.action = vlm::ActionKind::kDone;
    out.raw_text = "Action: done";
    return out;
  }

 private:
  int calls_ = 0;
};

TEST(LoopTest, APlateTakenOffTheStackIsNotPutOntoThePlateItHid) {
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    TabletopTask task;
    task.id = "restack";
    task.seed = seed;
    task.step_limit = 10;
    task.scene.table.polygon_T = {{-0.7, -0.45}, {0.7, -0.45}, {0.7, 0.45}, {-0.7, 0.45}};
    for (const auto& [id, d, x] :
         {std::tuple<const char*, double, double>{"a", 0.28, -0.35}, {"b", 0.24, 0.2}}) {
      TableObject o;
      o.id = id;
      o.category = "plate";
      o.shape = ShapeType::kCylinder;
      o.size_m = Vector3(d, d, 0.022);
      o.pose = Pose2{x, 0.05, 0.0};
      task.scene.objects.push_back(o);
    }
    RestackingReasoner reasoner;
    const EpisodeRecord e = RunTabletopEpisode(task, reasoner, LoopOptions{});
    EXPECT_FALSE(e.collided) << e.message;
    // Both moves were made: the top plate went back to the table, clear of the one it hid.
    EXPECT_EQ(e.moves, 2) << e.message;
    EXPECT_FALSE(e.final_scene.Get("a").on.has_value());
    EXPECT_FALSE(e.final_scene.Get("b").on.has_value());
  }
}

// The episodes that collided in the large runs on seeds not looked at before (docs/planner.md),
// each a class now handled by a general rule: a notebook on an 11 mm notebook whose slivers hid
// the stack (seed 2055); a napkin-covered plate planned as wide as the largest plate, the end
// landing beside it (6031); a thin support's top read 13 mm high, the end landing 2 cm farther
// (6032); an end ray grazing the rim of a bottle the move before had put down (6039). With the
// heuristic and the eval's noise wrapper, as `spatialcot run tabletop --noise SIGMA` runs them.
TEST(LoopTest, TheCollisionsOfTheLargeRunsStayFixed) {
  struct Case {
    int level;
    uint64_t task_seed;
    double sigma;
  };
  for (const Case& c :
       {Case{3, 9780503114500822813ull, 0.05}, Case{4, 311265904662241326ull, 0.1},
        Case{4, 13102858492404918998ull, 0.1}, Case{3, 10044397562259956833ull, 0.05}}) {
    SCOPED_TRACE(::testing::Message() << "level " << c.level << " task seed " << c.task_seed);
    vlm::NoiseOptions noise;
    noise.sigma = c.sigma;
    const std::unique_ptr<vlm::Reasoner> reasoner =
        vlm::MakeNoisyReasoner(vlm::MakeHeuristicReasoner(), noise);
    const EpisodeRecord e = RunTabletopEpisode(SomeTask(c.level, c.task_seed), *reasoner, {});
    EXPECT_FALSE(e.collided) << e.message;
  }
}

}  // namespace
}  // namespace spatialcot::planner
