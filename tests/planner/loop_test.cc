#include <gtest/gtest.h>

#include "spatialcot/planner/tabletop_loop.h"
#include "spatialcot/sim/categories.h"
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

}  // namespace
}  // namespace spatialcot::planner
