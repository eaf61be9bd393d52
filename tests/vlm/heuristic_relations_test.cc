// The heuristic reasoner judges a stated relation with the one definition of core/relations.h:
// on random layouts it answers "done" for "Put the phone <relation> the laptop." exactly when the
// core value holds with its check margin (docs/tasks.md's 0.01 m plus its 0.004 m slack).
#include <gtest/gtest.h>

#include <cmath>

#include "spatialcot/core/camera.h"
#include "spatialcot/core/footprint.h"
#include "spatialcot/core/random.h"
#include "spatialcot/core/relations.h"
#include "spatialcot/vlm/heuristic.h"

namespace spatialcot::vlm {
namespace {

constexpr double kCheckMarginM = 0.01 + 0.004;  // the heuristic's margin when it checks
constexpr double kNearBaseM = 0.15;             // "next to": 0.15 m plus both bounding radii

SceneObject Box(int id, const std::string& category, const Vector2& size, const Pose2& pose) {
  SceneObject o;
  o.id = id;
  o.category = category;
  o.footprint_size_m = size;
  o.footprint_pose_S = pose;
  o.footprint_S = FootprintOutline(Footprint::Box(size.x(), size.y()), pose, 4);
  o.bottom_m = 0.0;
  o.height_m = 0.02;
  o.centroid_F = {pose.x, pose.y, 0.01};
  const auto [lo, hi] = PolygonBounds(o.footprint_S);
  o.bbox_min_F = {lo.x(), lo.y(), 0.0};
  o.bbox_max_F = {hi.x(), hi.y(), 0.02};
  o.n_points = 500;
  return o;
}

TEST(HeuristicRelations, DoneExactlyWhenTheCoreValueHolds) {
  const PinholeCamera camera =
      PinholeCamera::LookAt(CameraIntrinsics{}, Vector3(0, -1.0, 1.1), Vector3(0, 0.05, 0));
  auto reasoner = MakeHeuristicReasoner();
  RandomGenerator rng(18);
  const Vector2 phone_size(0.075, 0.15), laptop_size(0.32, 0.22);
  const Footprint phone_fp = Footprint::Box(phone_size.x(), phone_size.y());
  const Footprint laptop_fp = Footprint::Box(laptop_size.x(), laptop_size.y());
  const std::pair<Relation, const char*> relations[] = {{Relation::kLeftOf, "to the left of"},
                                                        {Relation::kRightOf, "to the right of"},
                                                        {Relation::kInFrontOf, "in front of"},
                                                        {Relation::kBehind, "behind"},
                                                        {Relation::kNear, "next to"}};
  int done = 0, not_done = 0;
  for (int trial = 0; trial < 16; ++trial) {
    // Two boxes on a 1.2 x 0.8 m table, apart, inside it, at any yaw.
    Pose2 pp, pl;
    do {
      pp = {rng.Uniform(-0.45, 0.45), rng.Uniform(-0.28, 0.28), rng.Uniform(-M_PI, M_PI)};
      pl = {rng.Uniform(-0.35, 0.35), rng.Uniform(-0.2, 0.2), rng.Uniform(-M_PI, M_PI)};
    } while (FootprintSignedDistance(phone_fp, pp, laptop_fp, pl) < 0.01);
    SceneGraph g;
    g.frame = "table";
    g.support.hull_S = {{-0.6, -0.4}, {0.6, -0.4}, {0.6, 0.4}, {-0.6, 0.4}};
    g.objects = {Box(1, "phone", phone_size, pp), Box(2, "laptop", laptop_size, pl)};
    bool inside = true;
    for (const auto& o : g.objects) {
      inside = inside &&
               FootprintExcursion(Footprint::Box(o.footprint_size_m.x(), o.footprint_size_m.y()),
                                  o.footprint_pose_S, g.support.hull_S) < 0.0;
    }
    if (!inside) continue;
    for (const auto& [relation, words] : relations) {
      Predicate p;
      p.relation = relation;
      p.margin_m = kCheckMarginM;
      p.max_m = kNearBaseM + phone_fp.BoundingRadius() + laptop_fp.BoundingRadius() - 0.004;
      const double value = PairRelationValue(p, phone_fp, pp, laptop_fp, pl);
      if (std::abs(value) < 1e-9) continue;  // on the boundary: either answer
      ReasonerInput in;
      in.kind = TaskKind::kTabletop;
      in.instruction = std::string("Put the phone ") + words + " the laptop.";
      in.scene_graph = &g;
      in.camera = &camera;
      const auto out = reasoner->Propose(in);
      ASSERT_TRUE(out.ok()) << out.status();
      const bool is_done = out->action == ActionKind::kDone;
      EXPECT_EQ(is_done, value >= 0.0)
          << in.instruction << " trial " << trial << " value " << value;
      (is_done ? done : not_done)++;
    }
  }
  EXPECT_GT(done, 5);
  EXPECT_GT(not_done, 5);
}

}  // namespace
}  // namespace spatialcot::vlm
