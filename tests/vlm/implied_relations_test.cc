#include "spatialcot/vlm/implied_relations.h"

#include <gtest/gtest.h>

namespace spatialcot::vlm {
namespace {

// A flat two-object scene in the table frame with an organized point_object map made by casting
// each pixel's ray onto the table.
struct Fixture {
  PinholeCamera camera = PinholeCamera::LookAt(CameraIntrinsics::FromFieldOfView(160, 120, 1.0),
                                               {0, -1.0, 1.1}, {0, 0.05, 0});
  SceneGraph graph;

  Fixture() {
    graph.frame = "table";
    graph.width = 160;
    graph.height = 120;
    graph.point_object.assign(160 * 120, -1);
    Add(0, {-0.3, 0.0});
    Add(1, {0.25, 0.0});
    const Plane table{Vector3::UnitZ(), 0.0};
    for (int v = 0; v < 120; ++v) {
      for (int u = 0; u < 160; ++u) {
        const auto p = camera.NormalizedToPlane({(u + 0.5) / 160, (v + 0.5) / 120}, table);
        if (!p.ok()) continue;
        for (const auto& o : graph.objects) {
          if ((p->head<2>() - o.footprint_pose_S.p()).cwiseAbs().maxCoeff() <= 0.05) {
            graph.point_object[static_cast<size_t>(v) * 160 + u] = o.id;
          }
        }
      }
    }
  }
  void Add(int id, const Vector2& p) {
    SceneObject o;
    o.id = id;
    o.footprint_pose_S = Pose2{p.x(), p.y(), 0.0};
    o.footprint_size_m = Vector2(0.1, 0.1);
    o.centroid_F = Vector3(p.x(), p.y(), 0.0);
    graph.objects.push_back(o);
  }
  Vector2 Image(double x, double y) const { return *camera.ProjectToNormalized({x, y, 0.0}); }
};

TEST(ImpliedRelationsTest, MoveNextToAnObjectImpliesTheDirection) {
  Fixture f;
  ReasonerOutput out;
  out.action = ActionKind::kMove;
  out.move = ImageMove{f.Image(-0.3, 0.0), f.Image(0.05, 0.02)};
  const auto rels = ImpliedRelations(out, f.graph, f.camera);
  ASSERT_EQ(rels.size(), 1u);
  EXPECT_EQ(rels[0].relation, Relation::kLeftOf);
  EXPECT_LT((rels[0].reference_norm - f.Image(0.25, 0.0)).norm(), 0.02);

  out.move = ImageMove{f.Image(-0.3, 0.0), f.Image(0.25, 0.25)};
  const auto behind = ImpliedRelations(out, f.graph, f.camera);
  ASSERT_EQ(behind.size(), 1u);
  EXPECT_EQ(behind[0].relation, Relation::kBehind);
}

TEST(ImpliedRelationsTest, NothingWhenTheProposalKeepsNoGapOrIsFar) {
  Fixture f;
  ReasonerOutput out;
  out.action = ActionKind::kMove;
  out.move = ImageMove{f.Image(-0.3, 0.0), f.Image(0.2, 0.0)};  // overlapping: no relation implied
  EXPECT_TRUE(ImpliedRelations(out, f.graph, f.camera).empty());
  out.move = ImageMove{f.Image(-0.3, 0.0), f.Image(-0.45, 0.3)};  // 0.75 m away: nothing near
  EXPECT_TRUE(ImpliedRelations(out, f.graph, f.camera).empty());
  out.move = ImageMove{f.Image(0.0, 0.3), f.Image(0.0, 0.1)};  // start on no object
  EXPECT_TRUE(ImpliedRelations(out, f.graph, f.camera).empty());
}

TEST(ImpliedRelationsTest, AnObjectSetAsideAndMovedOnIsJudgedAtItsLastPlace) {
  Fixture f;
  ReasonerOutput out;
  out.action = ActionKind::kMove;
  // Aside behind the other object first, then from there to its left.
  out.layout = {ImageMove{f.Image(-0.3, 0.0), f.Image(0.25, 0.25)},
                ImageMove{f.Image(0.25, 0.25), f.Image(0.05, 0.02)}};
  out.move = out.layout.front();
  const auto rels = ImpliedRelations(out, f.graph, f.camera);
  ASSERT_EQ(rels.size(), 1u);
  EXPECT_EQ(rels[0].relation, Relation::kLeftOf);
  // Named by where it is now (the first start).
  EXPECT_LT((rels[0].subject_norm - f.Image(-0.3, 0.0)).norm(), 1e-9);
}

}  // namespace
}  // namespace spatialcot::vlm
