#include "spatialcot/solvers/sequencer.h"

#include <gtest/gtest.h>

namespace spatialcot::solvers {
namespace {

TableObject Obj(const std::string& id, ShapeType shape, Vector3 size, Pose2 pose,
                std::optional<std::string> on = std::nullopt) {
  TableObject o;
  o.id = id;
  o.category = "box";
  o.shape = shape;
  o.size_m = size;
  o.pose = pose;
  o.on = on;
  return o;
}

TabletopScene Table() {
  TabletopScene s;
  s.table.polygon_T = {{-0.6, -0.4}, {0.6, -0.4}, {0.6, 0.4}, {-0.6, 0.4}};
  return s;
}

// Replays the moves, checking each against the state before it.
void ExpectValidPlan(const TabletopScene& current, const TabletopScene& target,
                     const std::vector<PlannedMove>& moves) {
  TabletopScene s = current;
  for (const auto& m : moves) {
    ASSERT_TRUE(CheckMove(s, m).ok()) << m.object_id << ": " << CheckMove(s, m);
    s = *ApplyMove(s, m);
  }
  for (const auto& o : target.objects) {
    EXPECT_EQ(s.Get(o.id).on, o.on) << o.id;
    EXPECT_LT((s.Get(o.id).pose.p() - o.pose.p()).norm(), 1e-9) << o.id;
  }
}

TEST(Sequencer, SwapNeedsABufferMove) {
  TabletopScene cur = Table();
  cur.objects = {Obj("a", ShapeType::kBox, {0.2, 0.2, 0.1}, {-0.2, 0, 0}),
                 Obj("b", ShapeType::kCylinder, {0.2, 0.2, 0.1}, {0.2, 0, 0}),
                 Obj("c", ShapeType::kBox, {0.1, 0.1, 0.1}, {0.4, 0.3, 0})};
  TabletopScene tgt = cur;
  tgt.Get("a").pose = {0.2, 0, 0};
  tgt.Get("b").pose = {-0.2, 0, 0};
  const auto moves = SequenceRearrangement(cur, tgt);
  ASSERT_TRUE(moves.ok()) << moves.status();
  EXPECT_EQ(moves->size(), 3u);  // one buffer move, c stays
  for (const auto& m : *moves) EXPECT_NE(m.object_id, "c");
  ExpectValidPlan(cur, tgt, *moves);
}

TEST(Sequencer, UnstacksBeforeMovingASupportAndStacksBottomUp) {
  TabletopScene cur = Table();
  cur.objects = {Obj("big", ShapeType::kBox, {0.3, 0.3, 0.05}, {-0.3, 0, 0}),
                 Obj("small", ShapeType::kBox, {0.15, 0.15, 0.05}, {-0.3, 0, 0}, "big"),
                 Obj("mid", ShapeType::kBox, {0.2, 0.2, 0.05}, {0.3, 0, 0})};
  // Target: small on the table at the front, big at the right, mid on big.
  TabletopScene tgt = cur;
  tgt.Get("small").pose = {0.0, -0.3, 0};
  tgt.Get("small").on = std::nullopt;
  tgt.Get("big").pose = {0.35, 0.1, 0};
  tgt.Get("mid").pose = {0.35, 0.1, 0};
  tgt.Get("mid").on = "big";
  const auto moves = SequenceRearrangement(cur, tgt);
  ASSERT_TRUE(moves.ok()) << moves.status();
  ExpectValidPlan(cur, tgt, *moves);
  EXPECT_LE(moves->size(), 4u);
  EXPECT_EQ(moves->front().object_id, "small");
  EXPECT_EQ(moves->back().object_id, "mid");
}

// A swap on a table with no room left for a buffer spot: reported infeasible (the buffer search is
// an exact, bounded grid search), never a colliding plan.
TEST(Sequencer, SwapOnAFullTableIsInfeasible) {
  TabletopScene cur = Table();
  // Two 0.55 m boxes fill the 1.2 m x 0.8 m table (2 cm clearance between them, 1 cm at the edges).
  cur.objects = {Obj("a", ShapeType::kBox, {0.58, 0.78, 0.1}, {-0.3, 0, 0}),
                 Obj("b", ShapeType::kBox, {0.58, 0.78, 0.1}, {0.3, 0, 0})};
  TabletopScene tgt = cur;
  tgt.Get("a").pose = {0.3, 0, 0};
  tgt.Get("b").pose = {-0.3, 0, 0};
  SequencerOptions options;
  options.clearance_m = 0.01;
  const auto moves = SequenceRearrangement(cur, tgt, options);
  ASSERT_FALSE(moves.ok());
  EXPECT_EQ(moves.status().code(), StatusCode::kInfeasible) << moves.status();
  EXPECT_NE(moves.status().message().find("no buffer spot"), std::string::npos) << moves.status();
  // An empty free space is an answer: how much room is left (2 cm between the boxes, 1 cm at
  // the edges, less the clearance on both sides).
  EXPECT_NE(moves.status().message().find("largest free disc 0 cm"), std::string::npos)
      << moves.status();
  // With a wider gap the message gives its size.
  // With an 18 cm gap between the boxes the message gives its size (less the clearance).
  for (int k = 0; k < 2; ++k) {
    cur.objects[k].size_m.x() = 0.5;
    cur.objects[k].pose.x = k == 0 ? -0.34 : 0.34;
  }
  tgt = cur;
  tgt.Get("a").pose = {0.34, 0, 0};
  tgt.Get("b").pose = {-0.34, 0, 0};
  const auto wider = SequenceRearrangement(cur, tgt, options);
  ASSERT_FALSE(wider.ok());
  EXPECT_NE(wider.status().message().find("largest free disc 16 cm"), std::string::npos)
      << wider.status();
}

// The buffer spot is the free spot nearest to the object, clear of the others by the clearance.
TEST(Sequencer, BufferSpotIsTheNearestFreeSpot) {
  TabletopScene cur = Table();
  cur.objects = {Obj("a", ShapeType::kBox, {0.2, 0.2, 0.1}, {-0.2, 0, 0}),
                 Obj("b", ShapeType::kBox, {0.2, 0.2, 0.1}, {0.2, 0, 0}),
                 Obj("w", ShapeType::kBox, {0.2, 0.2, 0.1}, {0.0, 0.3, 0})};
  TabletopScene tgt = cur;
  tgt.Get("a").pose = {0.2, 0, 0};
  tgt.Get("b").pose = {-0.2, 0, 0};
  const auto moves = SequenceRearrangement(cur, tgt);
  ASSERT_TRUE(moves.ok()) << moves.status();
  ASSERT_EQ(moves->size(), 3u);
  ExpectValidPlan(cur, tgt, *moves);
  // The buffer move goes no farther than needed: b steps right, just clear of a's target at
  // (0.2, 0) by the clearance (+ 0.1 mm), 0.2101 m (a 1 cm grid search gave up to 0.24 m).
  const PlannedMove& buffer = moves->front();
  EXPECT_NE(buffer.reason.find("buffer"), std::string::npos) << buffer.reason;
  EXPECT_EQ(buffer.object_id, "b");
  EXPECT_NEAR((buffer.to.p() - buffer.from.p()).norm(), 0.2101, 1e-6);
}

TEST(Sequencer, AnOverhangIntoATallNeighbourIsAnInfeasibleTarget) {
  // A wide thin board goes onto a small box next to a tall bottle: it overhangs the box into the
  // bottle at the board's height. (Moving the bottle away and back would never end.)
  TabletopScene cur = Table();
  cur.objects = {Obj("box", ShapeType::kBox, {0.1, 0.1, 0.05}, {0.0, 0.0, 0}),
                 Obj("bottle", ShapeType::kCylinder, {0.07, 0.07, 0.25}, {0.18, 0.0, 0}),
                 Obj("board", ShapeType::kBox, {0.3, 0.1, 0.02}, {-0.3, 0.25, 0})};
  TabletopScene tgt = cur;
  tgt.Get("board").pose = {0.0, 0.0, 0};
  tgt.Get("board").on = "box";
  const auto moves = SequenceRearrangement(cur, tgt);
  ASSERT_FALSE(moves.ok());
  EXPECT_EQ(moves.status().code(), StatusCode::kInfeasible);
  EXPECT_NE(moves.status().message().find("board runs into bottle"), std::string::npos)
      << moves.status();
  // Shifted on the box away from the bottle, it fits.
  tgt.Get("board").pose = {-0.04, 0.0, 0};
  const auto shifted = SequenceRearrangement(cur, tgt);
  ASSERT_TRUE(shifted.ok()) << shifted.status();
  ExpectValidPlan(cur, tgt, *shifted);
}

TEST(Sequencer, RejectsCollidingTarget) {
  TabletopScene cur = Table();
  cur.objects = {Obj("a", ShapeType::kBox, {0.2, 0.2, 0.1}, {-0.3, 0, 0}),
                 Obj("b", ShapeType::kBox, {0.2, 0.2, 0.1}, {0.3, 0, 0})};
  TabletopScene tgt = cur;
  tgt.Get("a").pose = {0.0, 0, 0};
  tgt.Get("b").pose = {0.1, 0, 0};
  const auto moves = SequenceRearrangement(cur, tgt);
  ASSERT_FALSE(moves.ok());
  EXPECT_EQ(moves.status().code(), StatusCode::kInfeasible);
  EXPECT_TRUE(SequenceRearrangement(cur, cur)->empty());
}

TEST(Sequencer, MoveToImageProjectsTopFaceAndSupportSurface) {
  TabletopScene cur = Table();
  cur.objects = {Obj("base", ShapeType::kBox, {0.3, 0.3, 0.1}, {0.2, 0, 0}),
                 Obj("cup", ShapeType::kCylinder, {0.08, 0.08, 0.12}, {-0.3, 0.1, 0})};
  const PinholeCamera cam = PinholeCamera::LookAt(CameraIntrinsics{}, {0, -1.0, 1.0}, {0, 0, 0});
  PlannedMove m;
  m.object_id = "cup";
  m.from = cur.Get("cup").pose;
  m.to = {0.2, 0.0, 0.0};
  m.to_on = "base";
  const auto pts = MoveToImage(m, cur, cam);
  ASSERT_TRUE(pts.ok()) << pts.status();
  EXPECT_TRUE((pts->start_norm - *cam.ProjectToNormalized({-0.3, 0.1, 0.12})).norm() < 1e-12);
  EXPECT_TRUE((pts->end_norm - *cam.ProjectToNormalized({0.2, 0.0, 0.1})).norm() < 1e-12);
  // The ray through the end point meets the support's top plane at the target centre.
  const auto back =
      cam.NormalizedToPlane(pts->end_norm, Plane::FromPointNormal({0, 0, 0.1}, {0, 0, 1}));
  ASSERT_TRUE(back.ok());
  EXPECT_NEAR(back->x(), 0.2, 1e-9);
  EXPECT_NEAR(back->y(), 0.0, 1e-9);
}

}  // namespace
}  // namespace spatialcot::solvers
