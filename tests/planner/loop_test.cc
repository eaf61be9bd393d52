#include <gtest/gtest.h>

#include "spatialcot/planner/tabletop_loop.h"
#include "spatialcot/sim/generator.h"
#include "spatialcot/sim/world.h"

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
    for (const auto& o : g.objects) {
      if (!o.on && !has_something_on(o.id)) on_table.push_back(&o);
    }
    if (calls_ > 1 || on_table.size() < 2) {
      out.action = vlm::ActionKind::kDone;
      out.raw_text = "Action: done";
      return out;
    }
    const SceneObject& a = *on_table[0];
    const SceneObject& b = *on_table[1];
    auto project = [&](double x, double y, double z) {
      return *in.camera->ProjectToNormalized({x, y, z});
    };
    vlm::ImageMove m;
    m.start_norm = project(a.footprint_pose_S.x, a.footprint_pose_S.y, a.height_m);
    // The end point on the table right next to b's centre, where a would overlap b.
    m.end_norm = project(b.footprint_pose_S.x + 0.01, b.footprint_pose_S.y, 0.0);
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
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    CollidingReasoner reasoner;
    LoopOptions options;
    options.refine = true;
    const EpisodeRecord e = RunTabletopEpisode(SomeTask(2, seed), reasoner, options);
    EXPECT_FALSE(e.collided) << "seed " << seed << ": " << e.message;
    ASSERT_FALSE(e.log.empty());
    EXPECT_TRUE(e.log[0].executed.has_value()) << e.log[0].refinement;
    EXPECT_EQ(e.moves, 1) << e.log[0].refinement << " / " << e.log[0].result;
  }
}

}  // namespace
}  // namespace spatialcot::planner
