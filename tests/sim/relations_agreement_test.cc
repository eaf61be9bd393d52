// One meaning per relation: the world's check (sim CheckPredicate), the solvers' exact check
// (CheckPlacement) and their residual terms (the model the refiners minimise) all give the value
// core/relations.h defines, on random layouts. A copy of a definition that drifts fails here.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "../../solvers/src/placement_internal.h"
#include "spatialcot/core/random.h"
#include "spatialcot/core/relations.h"
#include "spatialcot/sim/predicates.h"
#include "spatialcot/solvers/placement.h"

namespace spatialcot::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TableObject RandomObject(const std::string& id, RandomGenerator& rng) {
  TableObject o;
  o.id = id;
  o.category = "box";
  const bool disc = rng.Uniform() < 0.35;
  o.shape = disc ? ShapeType::kCylinder : ShapeType::kBox;
  const double sx = rng.Uniform(0.02, 0.3);
  o.size_m = disc ? Vector3(sx, sx, 0.05) : Vector3(sx, rng.Uniform(0.02, 0.3), 0.05);
  // Some at right angles (the extents' kinks), most at any yaw.
  const double yaw =
      rng.Uniform() < 0.2 ? M_PI / 2 * std::floor(rng.Uniform(0, 4)) : rng.Uniform(-M_PI, M_PI);
  o.pose = {rng.Uniform(-0.6, 0.6), rng.Uniform(-0.4, 0.4), yaw};
  return o;
}

solvers::PlacementProblem ProblemOf(const TabletopScene& scene, const Predicate& p) {
  solvers::PlacementProblem pb;
  pb.region = scene.table.polygon_T;
  for (const TableObject& o : scene.objects) {
    solvers::PlacementObject po;
    po.id = o.id;
    po.footprint = o.footprint();
    po.current_pose = o.pose;
    po.candidate_pose = o.pose;
    po.movable = true;
    pb.objects.push_back(po);
  }
  pb.constraints = {p};
  return pb;
}

// The exact check's amount for the predicate's kind (all amounts, none filtered).
double SolverAmount(const solvers::PlacementProblem& pb, const std::vector<Pose2>& poses) {
  double amount = -kInf;
  const std::string kind = RelationName(pb.constraints[0].relation);
  for (const auto& v : solvers::CheckPlacement(pb, poses, -kInf)) {
    if (v.kind == kind) amount = std::max(amount, v.amount_m);
  }
  return amount;
}

// The largest residual of the model's terms for the predicate (g <= 0 holds).
double ResidualOf(const solvers::PlacementProblem& pb, const std::vector<Pose2>& poses) {
  const auto model = solvers::internal::BuildModel(pb);
  EXPECT_TRUE(model.ok()) << model.status().message();
  std::vector<Vector2> p;
  for (const Pose2& x : poses) p.push_back(x.p());
  const std::string kind = RelationName(pb.constraints[0].relation);
  double g = -kInf;
  for (const auto& t : model->static_terms) {
    if (t.kind == kind) g = std::max(g, model->EvalTerm(t, p, nullptr));
  }
  return g;
}

TEST(RelationsAgreementTest, WorldSolversAndCoreGiveOneValue) {
  RandomGenerator rng(20261222);
  const Relation pair_relations[] = {Relation::kLeftOf, Relation::kRightOf, Relation::kInFrontOf,
                                     Relation::kBehind, Relation::kNear,    Relation::kParallel,
                                     Relation::kFacing};
  int holds = 0, fails = 0;
  for (int trial = 0; trial < 300; ++trial) {
    TabletopScene scene;
    scene.table.polygon_T = {{-0.8, -0.5}, {0.8, -0.5}, {0.8, 0.5}, {-0.8, 0.5}};
    const int n = 2 + static_cast<int>(rng.Uniform(0, 3));
    for (int i = 0; i < n; ++i) scene.objects.push_back(RandomObject("o" + std::to_string(i), rng));
    std::vector<Pose2> poses;
    for (const auto& o : scene.objects) poses.push_back(o.pose);
    const TableObject& s = scene.objects[0];
    const TableObject& r = scene.objects[1];
    for (const Relation rel : pair_relations) {
      Predicate p = MakeBinary(rel, s.id, r.id, rng.Uniform(0.0, 0.03));
      if (rel == Relation::kNear) {
        p.min_m = rng.Uniform() < 0.5 ? 0.0 : rng.Uniform(0.0, 0.3);
        p.max_m = rng.Uniform() < 0.2 ? kInf : p.min_m + rng.Uniform(0.05, 0.6);
      }
      p.tolerance_rad = rng.Uniform(0.0, 1.0);
      const double value = PairRelationValue(p, s.footprint(), s.pose, r.footprint(), r.pose);
      const PredicateCheck world = CheckPredicate(p, scene);
      const std::string what = RelationName(rel) + " trial " + std::to_string(trial);
      EXPECT_EQ(world.holds, value >= 0.0) << what;
      EXPECT_NEAR(world.violation_m, std::max(0.0, -value), 1e-12) << what;
      const auto pb = ProblemOf(scene, p);
      EXPECT_NEAR(SolverAmount(pb, poses), -value, 1e-12) << what;
      if (IsDirectionalRelation(rel)) {
        // The fixed-yaw residual: the same value.
        EXPECT_NEAR(ResidualOf(pb, poses), -value, 1e-12) << what;
      } else if (rel == Relation::kNear && (p.min_m > 0.0 || std::isfinite(p.max_m))) {
        // near's two sides as two terms (a side that cannot bind, min_m = 0, has none): the same
        // violation.
        EXPECT_NEAR(std::max(0.0, ResidualOf(pb, poses)), std::max(0.0, -value), 1e-12) << what;
      }
      (value >= 0.0 ? holds : fails)++;
    }
    // aligned over all objects, each axis.
    for (const std::string axis : {"x", "y", "any"}) {
      std::vector<std::string> ids;
      std::vector<Vector2> centres;
      for (const auto& o : scene.objects) {
        ids.push_back(o.id);
        centres.push_back(o.pose.p());
      }
      const Predicate p = MakeAligned(ids, axis, rng.Uniform(0.0, 0.4));
      const double value = AlignedValue(centres, axis, p.tolerance_m);
      const PredicateCheck world = CheckPredicate(p, scene);
      EXPECT_EQ(world.holds, value >= 0.0) << axis;
      EXPECT_NEAR(world.violation_m, std::max(0.0, -value), 1e-12) << axis;
      const auto pb = ProblemOf(scene, p);
      EXPECT_NEAR(SolverAmount(pb, poses), -value, 1e-12) << axis;
      if (axis != "any") {
        // The linear pieces hold exactly when the strip does.
        EXPECT_EQ(ResidualOf(pb, poses) <= 0.0, value >= 0.0) << axis << " trial " << trial;
      }
    }
  }
  // Both outcomes occur often enough for the agreement to mean something.
  EXPECT_GT(holds, 300);
  EXPECT_GT(fails, 300);
}

}  // namespace
}  // namespace spatialcot::sim
