// Placements in SE(2): objects that fit only when turned are placed by Ipopt and Ceres, the
// fixed-yaw refinement reports them infeasible; kAuto keeps fixed-yaw answers that move little.
#include <gtest/gtest.h>

#include <cmath>

#include "spatialcot/core/random.h"
#include "spatialcot/solvers/placement.h"

namespace spatialcot::solvers {
namespace {

// A 0.6 x 0.2 m shelf and a 0.4 x 0.1 m box proposed across it (yaw 90 degrees): it only fits
// along the shelf.
PlacementProblem Shelf() {
  PlacementProblem p;
  p.region = {{-0.3, -0.1}, {0.3, -0.1}, {0.3, 0.1}, {-0.3, 0.1}};
  PlacementObject box{"box", Footprint::Box(0.4, 0.1), {}, {0.02, 0.0, M_PI / 2}, true};
  PlacementObject cup{"cup", Footprint::Disc(0.08), {}, {0.22, 0.0, 0.0}, true};
  p.objects = {box, cup};
  return p;
}

double Turn(const Pose2& a, const Pose2& b) {
  return std::abs(std::remainder(a.yaw_rad - b.yaw_rad, 2 * M_PI));
}

TEST(Rotation, ABoxThatFitsOnlyTurnedIsPlacedByIpoptAndCeres) {
  const PlacementProblem p = Shelf();
  RefineOptions fixed;
  fixed.rotation = RotationMode::kFixed;
  const auto r_fixed = Refine(p, fixed);
  ASSERT_FALSE(r_fixed.ok());
  EXPECT_EQ(r_fixed.status().code(), StatusCode::kInfeasible);
  EXPECT_NE(r_fixed.status().message().find("at its yaw"), std::string::npos) << r_fixed.status();

  for (SolverKind solver : {SolverKind::kIpopt, SolverKind::kCeres, SolverKind::kAuto}) {
    RefineOptions o;
    o.rotation = RotationMode::kAllowed;
    o.rotation_solver = solver;
    const auto r = Refine(p, o);
    ASSERT_TRUE(r.ok()) << SolverKindName(solver) << ": " << r.status();
    EXPECT_TRUE(CheckPlacement(p, r->poses).empty()) << SolverKindName(solver);
    // Along the shelf: a quarter turn (give or take the slack the shelf leaves).
    EXPECT_GT(Turn(r->poses[0], p.objects[0].candidate_pose), 1.2) << SolverKindName(solver);
    EXPECT_EQ(r->summary.turned_objects, 1);
    EXPECT_NE(r->summary.solver_used.find("se2"), std::string::npos) << r->summary.solver_used;
  }
  // The default (kAuto) turns it too, after the fixed-yaw refinement found nothing.
  const auto r = Refine(p);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_TRUE(CheckPlacement(p, r->poses).empty());
}

TEST(Rotation, AnObjectThatMayNotTurnStaysInfeasible) {
  PlacementProblem p = Shelf();
  p.objects[0].may_turn = false;
  RefineOptions o;
  o.rotation = RotationMode::kAllowed;
  const auto r = Refine(p, o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInfeasible) << r.status();
}

TEST(Rotation, AutoKeepsAFixedYawAnswerThatMovesLittle) {
  PlacementProblem p;
  p.region = {{-0.5, -0.3}, {0.5, -0.3}, {0.5, 0.3}, {-0.5, 0.3}};
  p.objects = {{"a", Footprint::Box(0.3, 0.1), {}, {0.0, 0.0, 0.3}, true},
               {"b", Footprint::Box(0.2, 0.2), {}, {0.2, 0.0, 0.0}, true}};
  const auto r = Refine(p);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_TRUE(CheckPlacement(p, r->poses).empty());
  EXPECT_EQ(r->summary.turned_objects, 0);
  EXPECT_DOUBLE_EQ(r->poses[0].yaw_rad, 0.3);
}

TEST(Rotation, TheThreeWideBoxesFitWithOneTurned) {
  // Fixed yaw: no layout (placement_test.cc, ReportsInfeasibleWithReason); turned, one fits.
  PlacementProblem p;
  p.region = {{-0.5, -0.3}, {0.5, -0.3}, {0.5, 0.3}, {-0.5, 0.3}};
  for (int i = 0; i < 3; ++i) {
    p.objects.push_back(
        {"w" + std::to_string(i), Footprint::Box(0.55, 0.21), {}, {0.0, 0.1 * i, 0.0}, true});
  }
  const auto r = Refine(p);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_TRUE(CheckPlacement(p, r->poses).empty());
  EXPECT_GE(r->summary.turned_objects, 1);
}

TEST(Rotation, ParallelTurnsTheKnifeAlongTheTraysEdge) {
  PlacementProblem p;
  p.region = {{-0.5, -0.3}, {0.5, -0.3}, {0.5, 0.3}, {-0.5, 0.3}};
  PlacementObject tray{"tray", Footprint::Box(0.3, 0.2), {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, false};
  PlacementObject knife{"knife", Footprint::Box(0.2, 0.02), {}, {0.0, -0.16, 0.6}, true};
  p.objects = {tray, knife};
  Predicate par;
  par.relation = Relation::kParallel;
  par.subjects = {"knife"};
  par.reference = "tray";
  p.constraints = {par};
  RefineOptions fixed;
  fixed.rotation = RotationMode::kFixed;
  EXPECT_FALSE(Refine(p, fixed).ok());
  const auto r = Refine(p);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_TRUE(CheckPlacement(p, r->poses).empty());
  // Within the tolerance of the tray's long edge (yaw 0, modulo a half turn).
  EXPECT_LE(std::abs(std::remainder(r->poses[1].yaw_rad, M_PI)), par.tolerance_rad + 1e-6);
}

// The generated sets (GenerateRotationProblem): ground truths pass the exact check, the
// fixed-yaw refinement finds nothing on the shelf and diagonal kinds, the default solves them.
TEST(Rotation, GeneratedShelfAndDiagonalProblems) {
  for (RotationProblemKind kind : {RotationProblemKind::kShelf, RotationProblemKind::kDiagonal}) {
    int only_turned = 0, solved = 0;
    for (int i = 0; i < 12; ++i) {
      RandomGenerator rng = RandomGenerator(5).Fork(static_cast<uint64_t>(kind) * 100 + i);
      const auto g = GenerateRotationProblem(kind, 4, rng);
      ASSERT_TRUE(CheckPlacement(g.problem, g.ground_truth).empty())
          << RotationProblemKindName(kind) << " " << i;
      RefineOptions fixed;
      fixed.rotation = RotationMode::kFixed;
      if (Refine(g.problem, fixed).ok()) continue;
      ++only_turned;
      const auto r = Refine(g.problem);
      if (!r.ok()) continue;
      EXPECT_TRUE(CheckPlacement(g.problem, r->poses).empty());
      ++solved;
    }
    EXPECT_GE(only_turned, 10) << RotationProblemKindName(kind);
    EXPECT_EQ(solved, only_turned) << RotationProblemKindName(kind);
  }
}

TEST(Rotation, JsonCarriesMayTurnAndTheTurn) {
  PlacementProblem p = Shelf();
  p.objects[1].may_turn = false;
  const auto back = PlacementProblemFromJson(ToJson(p));
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_TRUE(back->objects[0].may_turn);
  EXPECT_FALSE(back->objects[1].may_turn);
  Json bad = ToJson(p);
  bad["objects"][0]["may_turn"] = "yes";
  EXPECT_FALSE(PlacementProblemFromJson(bad).ok());
  const auto r = Refine(p);
  ASSERT_TRUE(r.ok()) << r.status();
  const Json j = ToJson(*r, p);
  EXPECT_GT(std::abs(j["poses"][0]["turned_from_candidate_rad"].get<double>()), 1.2);
  EXPECT_EQ(j["summary"]["turned_objects"].get<int>(), 1);
}

TEST(Rotation, OptionsAreValidated) {
  RefineOptions o;
  o.rotation_solver = SolverKind::kFast;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = {};
  o.turn_cost_m_per_rad = -1;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  EXPECT_FALSE(ParseRotationMode("sometimes").ok());
  EXPECT_EQ(*ParseRotationMode("allowed"), RotationMode::kAllowed);
}

}  // namespace
}  // namespace spatialcot::solvers
