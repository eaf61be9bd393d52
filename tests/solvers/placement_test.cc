#include "spatialcot/solvers/placement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "spatialcot/core/random.h"

namespace spatialcot::solvers {
namespace {

PlacementProblem TwoBoxes() {
  PlacementProblem p;
  p.region = {{-0.5, -0.3}, {0.5, -0.3}, {0.5, 0.3}, {-0.5, 0.3}};
  PlacementObject a{"a", Footprint::Box(0.2, 0.2), {}, {0.0, 0.0, 0.0}, true};
  PlacementObject b{"b", Footprint::Disc(0.2), {}, {0.05, 0.0, 0.0}, true};
  p.objects = {a, b};
  return p;
}

TEST(CheckPlacement, FindsOverlapRegionAndRelations) {
  PlacementProblem p = TwoBoxes();
  std::vector<Pose2> poses = {{0, 0, 0}, {0.05, 0, 0}};
  auto v = CheckPlacement(p, poses);
  ASSERT_FALSE(v.empty());
  EXPECT_EQ(v.front().kind, "overlap");
  poses = {{-0.2, 0, 0}, {0.2, 0, 0}};
  EXPECT_TRUE(CheckPlacement(p, poses).empty());
  poses[1].x = 0.45;  // disc sticks out of the region
  v = CheckPlacement(p, poses);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].kind, "region");
  EXPECT_NEAR(v[0].amount_m, 0.05, 1e-9);
  Predicate left;
  left.relation = Relation::kLeftOf;
  left.subjects = {"b"};
  left.reference = "a";
  left.margin_m = 0.01;
  p.constraints = {left};
  poses = {{-0.2, 0, 0}, {0.2, 0, 0}};
  v = CheckPlacement(p, poses);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].kind, "left_of");
  EXPECT_NEAR(v[0].amount_m, 0.3 + 0.01 + 0.3, 1e-9);  // b max x + margin - a min x
}

TEST(Refine, SeparatesOverlappingCandidatesWithEverySolver) {
  const PlacementProblem p = TwoBoxes();
  for (SolverKind kind :
       {SolverKind::kCeres, SolverKind::kIpopt, SolverKind::kAuto, SolverKind::kFast}) {
    RefineOptions o;
    o.solver = kind;
    const auto r = Refine(p, o);
    ASSERT_TRUE(r.ok()) << SolverKindName(kind) << ": " << r.status();
    EXPECT_TRUE(r->summary.feasible);
    EXPECT_TRUE(CheckPlacement(p, r->poses).empty());
    // Nearest layout: the pair is pushed apart just past the clearance, symmetric-ish.
    const double gap = FootprintSignedDistance(p.objects[0].footprint, r->poses[0],
                                               p.objects[1].footprint, r->poses[1]);
    EXPECT_NEAR(gap, p.clearance_m, 2e-3) << SolverKindName(kind);
    EXPECT_FALSE(r->summary.BriefReport().empty());
  }
}

TEST(Refine, RespectsRelationsAndFixedObstacles) {
  PlacementProblem p = TwoBoxes();
  p.objects.push_back({"wall", Footprint::Box(0.1, 0.6), {0.2, 0.0, 0.0}, {0.2, 0.0, 0.0}, false});
  Predicate right;
  right.relation = Relation::kRightOf;
  right.subjects = {"b"};
  right.reference = "a";
  right.margin_m = 0.01;
  Predicate near;
  near.relation = Relation::kNear;
  near.subjects = {"b"};
  near.reference = "a";
  near.max_m = 0.3;
  p.constraints = {right, near};
  const auto r = Refine(p);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_TRUE(CheckPlacement(p, r->poses).empty());
  EXPECT_EQ(r->poses[2], p.objects[2].current_pose);
  EXPECT_LT(r->poses[0].x, r->poses[1].x);
  EXPECT_LT(r->poses[1].x, 0.2);  // stays left of the wall: right of a and near it
}

TEST(Refine, ReportsInfeasibleWithReason) {
  PlacementProblem p = TwoBoxes();
  p.objects[0].footprint = Footprint::Box(1.2, 0.1);
  auto r = Refine(p);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInfeasible);
  EXPECT_NE(r.status().message().find("does not fit"), std::string::npos) << r.status();

  p = TwoBoxes();
  Predicate l1;
  l1.relation = Relation::kLeftOf;
  l1.subjects = {"a"};
  l1.reference = "b";
  Predicate l2 = l1;
  l2.subjects = {"b"};
  l2.reference = "a";
  p.constraints = {l1, l2};
  r = Refine(p);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("contradictory"), std::string::npos) << r.status();

  // Three boxes wider than half the table and deeper than a third of it: no layout, and no
  // simple bound says so; the solver must give up honestly.
  p = TwoBoxes();
  p.objects.clear();
  for (int i = 0; i < 3; ++i) {
    p.objects.push_back(
        {"w" + std::to_string(i), Footprint::Box(0.55, 0.21), {}, {0.0, 0.1 * i, 0.0}, true});
  }
  RefineOptions o;
  o.max_restarts = 2;
  o.rotation = RotationMode::kFixed;  // turned, they fit (rotation_test.cc)
  r = Refine(p, o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInfeasible);
  EXPECT_NE(r.status().message().find("no feasible layout found"), std::string::npos) << r.status();
}

TEST(Refine, RejectsARegionThatCrossesItself) {
  // A table outline with one vertex thrown far out, out of order (a broken erosion made one):
  // a caller error, reported at once, not a search over a grid 40 m wide.
  PlacementProblem p = TwoBoxes();
  p.region = {{-0.5, -0.3}, {0.5, -0.3}, {5.4, -34.4}, {0.4, -0.35}, {0.5, 0.3}, {-0.5, 0.3}};
  auto r = Refine(p);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("crosses itself"), std::string::npos) << r.status();
  // A non-convex region that does not cross itself stays valid.
  p.region = {{-0.5, -0.3}, {0.5, -0.3}, {0.5, 0.3}, {0.0, 0.1}, {-0.5, 0.3}};
  EXPECT_TRUE(p.Validate().ok()) << p.Validate();
}

TEST(Refine, JsonRoundTrip) {
  PlacementProblem p = TwoBoxes();
  Predicate near;
  near.relation = Relation::kNear;
  near.subjects = {"b"};
  near.reference = "a";
  near.max_m = 0.3;
  p.constraints = {near};
  const auto back = PlacementProblemFromJson(ToJson(p));
  ASSERT_TRUE(back.ok()) << back.status();
  ASSERT_EQ(back->objects.size(), 2u);
  EXPECT_EQ(back->objects[1].footprint.shape, ShapeType::kCylinder);
  EXPECT_EQ(back->objects[1].candidate_pose, p.objects[1].candidate_pose);
  ASSERT_EQ(back->constraints.size(), 1u);
  EXPECT_DOUBLE_EQ(back->constraints[0].max_m, 0.3);
  Json bad = ToJson(p);
  bad["objects"][0].erase("size_m");
  EXPECT_FALSE(PlacementProblemFromJson(bad).ok());
  bad = ToJson(p);
  bad["constraints"][0]["reference"] = "nobody";
  EXPECT_FALSE(PlacementProblemFromJson(bad).ok());
  // A shape that is no string is an error, not nlohmann's type_error (found by fuzzing:
  // fuzz/corpus/placement_json/found-shape-not-a-string).
  bad = ToJson(p);
  bad["objects"][0]["shape"] = Json::object({{"x", 0.1}});
  const auto shape = PlacementProblemFromJson(bad);
  ASSERT_FALSE(shape.ok());
  EXPECT_NE(shape.status().message().find("shape"), std::string::npos) << shape.status();
}

// Generated problems (normal and hard, some infeasible by construction): every feasible answer
// passes the exact check, every infeasible problem is reported infeasible, and (almost) every
// feasible problem is solved.
TEST(Refine, GeneratedProblems) {
  for (int size : {3, 5, 10, 20, 40}) {
    int feasible = 0, solved = 0;
    const int count = size >= 20 ? 16 : 30;
    for (int i = 0; i < count; ++i) {
      RandomGenerator rng = RandomGenerator(99).Fork(size * 1000 + i);
      PlacementGeneratorOptions g;
      g.num_objects = size;
      const bool hard = i % 2 == 1;
      g.coverage = hard ? 0.45 : 0.25;
      g.candidate_offset_min_m = hard ? 0.10 : 0.0;
      g.candidate_offset_max_m = hard ? 0.15 : 0.05;
      g.num_relations = std::max(1, size / 5);
      g.infeasible_probability = 0.15;
      const auto gen = GeneratePlacementProblem(g, rng);
      if (gen.feasible) {
        ASSERT_TRUE(CheckPlacement(gen.problem, gen.ground_truth).empty())
            << "generator ground truth must be feasible";
      }
      const auto r = Refine(gen.problem);
      if (r.ok()) {
        // Infeasible by construction means at the candidates' yaws: a layout that turns an
        // object may exist ("too_large" fits diagonally, "wide" with one box turned).
        EXPECT_TRUE(gen.feasible || r->summary.turned_objects > 0)
            << "size " << size << " problem " << i << " (" << gen.infeasible_kind
            << ") reported feasible";
        EXPECT_TRUE(CheckPlacement(gen.problem, r->poses).empty());
        if (gen.feasible) ++solved;
      } else {
        EXPECT_EQ(r.status().code(), StatusCode::kInfeasible) << r.status();
      }
      feasible += gen.feasible ? 1 : 0;
    }
    EXPECT_GE(solved, feasible - 1) << "size " << size;
    EXPECT_LE(solved, feasible);
  }
}

// The broad phase of CheckPlacement (enclosing circles) must not hide a violation: random
// pairs compared with the exact signed distance directly.
TEST(CheckPlacement, BroadPhaseAgreesWithExactDistance) {
  RandomGenerator rng(7);
  for (int trial = 0; trial < 2000; ++trial) {
    PlacementProblem p;
    p.region = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    p.clearance_m = rng.Uniform(0.0, 0.05);
    for (int k = 0; k < 2; ++k) {
      PlacementObject o;
      o.id = "o" + std::to_string(k);
      o.footprint = rng.Bernoulli(0.5)
                        ? Footprint::Disc(rng.Uniform(0.05, 0.3))
                        : Footprint::Box(rng.Uniform(0.05, 0.4), rng.Uniform(0.05, 0.4));
      o.candidate_pose = o.current_pose = {rng.Uniform(-0.3, 0.3), rng.Uniform(-0.3, 0.3),
                                           rng.Uniform(-M_PI, M_PI)};
      p.objects.push_back(o);
    }
    const std::vector<Pose2> poses = {p.objects[0].candidate_pose, p.objects[1].candidate_pose};
    const double sd =
        FootprintSignedDistance(p.objects[0].footprint, poses[0], p.objects[1].footprint, poses[1]);
    bool reported = false;
    for (const auto& v : CheckPlacement(p, poses)) reported = reported || v.kind == "overlap";
    EXPECT_EQ(reported, p.clearance_m - sd > 1e-6) << "trial " << trial << " sd " << sd;
  }
}

TEST(Refine, ParsesFastSolverKind) {
  const auto kind = ParseSolverKind("fast");
  ASSERT_TRUE(kind.ok());
  EXPECT_EQ(*kind, SolverKind::kFast);
  EXPECT_EQ(SolverKindName(SolverKind::kFast), "fast");
  EXPECT_FALSE(ParseSolverKind("slsqp").ok());
}

// Six discs (2 rows x 3 columns fit with 2 cm to spare) all proposed at the table centre: the
// fast stage alone (no construction, no Ceres / Ipopt) must untangle them exactly.
TEST(FastStage, SolvesDenseJamFromOneSpot) {
  PlacementProblem p;
  p.region = {{-0.33, -0.22}, {0.33, -0.22}, {0.33, 0.22}, {-0.33, 0.22}};
  RandomGenerator rng(3);
  for (int k = 0; k < 6; ++k) {
    PlacementObject o;
    o.id = "d" + std::to_string(k);
    o.footprint = Footprint::Disc(0.2);
    o.candidate_pose = o.current_pose = {rng.Uniform(-0.02, 0.02), rng.Uniform(-0.02, 0.02), 0};
    p.objects.push_back(o);
  }
  RefineOptions o;
  o.solver = SolverKind::kFast;
  const auto r = Refine(p, o);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->summary.solver_used, "fast") << r->summary.BriefReport();
  EXPECT_TRUE(CheckPlacement(p, r->poses).empty());
}

// Boxes and discs with a fixed obstacle and relations, each candidate overlapping: the fast
// stage keeps the relations and the obstacle, and the answer stays near the candidates.
TEST(FastStage, RespectsRelationsAndObstacle) {
  PlacementProblem p = TwoBoxes();
  p.objects.push_back({"wall", Footprint::Box(0.1, 0.6), {0.2, 0.0, 0.0}, {0.2, 0.0, 0.0}, false});
  p.objects.push_back({"c", Footprint::Box(0.12, 0.08), {}, {0.02, 0.01, 0.4}, true});
  Predicate right;
  right.relation = Relation::kRightOf;
  right.subjects = {"b"};
  right.reference = "a";
  right.margin_m = 0.01;
  Predicate near;
  near.relation = Relation::kNear;
  near.subjects = {"b"};
  near.reference = "a";
  near.max_m = 0.3;
  Predicate front;
  front.relation = Relation::kInFrontOf;
  front.subjects = {"c"};
  front.reference = "b";
  front.margin_m = 0.02;
  p.constraints = {right, near, front};
  RefineOptions o;
  o.solver = SolverKind::kFast;
  const auto r = Refine(p, o);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_TRUE(CheckPlacement(p, r->poses).empty());
  EXPECT_EQ(r->poses[2], p.objects[2].current_pose);
  for (int k : {0, 1, 3}) {
    EXPECT_LT((r->poses[k].p() - p.objects[k].candidate_pose.p()).norm(), 0.35) << k;
    EXPECT_DOUBLE_EQ(r->poses[k].yaw_rad, p.objects[k].candidate_pose.yaw_rad);
  }
}

// A non-convex (L-shaped) region: its terms are only linearized locally, so whatever the fast
// stage reports must still pass the exact check.
TEST(FastStage, NonConvexRegionAnswersAreExact) {
  PlacementProblem p;
  p.region = {{0, 0}, {1.0, 0}, {1.0, 0.4}, {0.4, 0.4}, {0.4, 1.0}, {0, 1.0}};
  RandomGenerator rng(5);
  for (int k = 0; k < 5; ++k) {
    PlacementObject o;
    o.id = "o" + std::to_string(k);
    o.footprint = k % 2 ? Footprint::Disc(0.15) : Footprint::Box(0.16, 0.12);
    o.candidate_pose = o.current_pose = {rng.Uniform(0.1, 0.5), rng.Uniform(0.1, 0.5), 0.0};
    p.objects.push_back(o);
  }
  for (SolverKind kind : {SolverKind::kFast, SolverKind::kAuto}) {
    RefineOptions o;
    o.solver = kind;
    const auto r = Refine(p, o);
    if (kind == SolverKind::kAuto) {
      ASSERT_TRUE(r.ok()) << r.status();
    }
    if (r.ok()) {
      EXPECT_TRUE(CheckPlacement(p, r->poses).empty()) << SolverKindName(kind);
    }
  }
}

TEST(FastStage, InfeasibleStaysInfeasible) {
  // Three boxes wider than half the table and deeper than a third of it (no simple bound).
  PlacementProblem p = TwoBoxes();
  p.objects.clear();
  for (int i = 0; i < 3; ++i) {
    p.objects.push_back(
        {"w" + std::to_string(i), Footprint::Box(0.55, 0.21), {}, {0.0, 0.1 * i, 0.0}, true});
  }
  RefineOptions o;
  o.solver = SolverKind::kFast;
  const auto r = Refine(p, o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInfeasible);
  EXPECT_NE(r.status().message().find("fast stage"), std::string::npos) << r.status();
}

// Random dense problems (45-50 % covered, candidates 10-15 cm off, some infeasible by
// construction): every answer the fast stage reports passes the exact check, none of the
// infeasible ones is reported feasible, and it solves (nearly) all feasible ones by itself.
TEST(FastStage, RandomDenseProblems) {
  for (int size : {5, 10, 20, 40}) {
    int feasible = 0, solved = 0;
    const int count = size >= 20 ? 20 : 40;
    for (int i = 0; i < count; ++i) {
      RandomGenerator rng = RandomGenerator(2024).Fork(size * 1000 + i);
      PlacementGeneratorOptions g;
      g.num_objects = size;
      g.coverage = rng.Uniform(0.45, 0.5);
      g.candidate_offset_min_m = 0.10;
      g.candidate_offset_max_m = 0.15;
      g.num_relations = std::max(1, size / 5);
      g.infeasible_probability = 0.15;
      const auto gen = GeneratePlacementProblem(g, rng);
      RefineOptions o;
      o.solver = SolverKind::kFast;
      const auto r = Refine(gen.problem, o);
      if (r.ok()) {
        EXPECT_TRUE(gen.feasible) << "size " << size << " problem " << i << " ("
                                  << gen.infeasible_kind << ") reported feasible";
        EXPECT_TRUE(CheckPlacement(gen.problem, r->poses).empty())
            << "size " << size << " problem " << i;
        ++solved;
      } else {
        EXPECT_EQ(r.status().code(), StatusCode::kInfeasible) << r.status();
      }
      feasible += gen.feasible ? 1 : 0;
    }
    EXPECT_GE(solved, feasible * 9 / 10) << "size " << size;
  }
}

// aligned / inside / outside / near-min and matched references (not drawn by the generator)
// added to generated problems: every answer reported feasible, by the fast stage or auto, passes
// the exact check, and most are solved.
TEST(FastStage, OtherRelationsAnswersAreExact) {
  int tried = 0, solved_fast = 0, solved_auto = 0;
  for (int i = 0; i < 40; ++i) {
    RandomGenerator rng = RandomGenerator(77).Fork(i);
    PlacementGeneratorOptions g;
    g.num_objects = 8;
    g.coverage = 0.2;
    g.num_relations = 1;
    g.fixed_fraction = 0.0;
    auto gen = GeneratePlacementProblem(g, rng);
    if (!gen.feasible) continue;
    PlacementProblem& p = gen.problem;
    const auto [lo, hi] = PolygonBounds(p.region);
    Predicate row;
    row.relation = Relation::kAligned;
    row.axis = i % 3 == 0 ? "x" : (i % 3 == 1 ? "y" : "any");
    row.subjects = {p.objects[0].id, p.objects[1].id, p.objects[2].id};
    row.tolerance_m = 0.03;
    Predicate in_left;
    in_left.relation = Relation::kInside;
    in_left.subjects = {p.objects[3].id};
    in_left.region_T = {{lo.x(), lo.y()}, {0.0, lo.y()}, {0.0, hi.y()}, {lo.x(), hi.y()}};
    Predicate keep_out;
    keep_out.relation = Relation::kOutside;  // all movable objects
    keep_out.region_T = {{-0.05, -0.05}, {0.05, -0.05}, {0.05, 0.05}, {-0.05, 0.05}};
    Predicate apart;
    apart.relation = Relation::kNear;
    apart.subjects = {p.objects[4].id};
    apart.reference = p.objects[5].id;
    apart.min_m = 0.3;
    Predicate matched;
    matched.relation = Relation::kLeftOf;
    matched.subjects = {p.objects[6].id};
    matched.references = {p.objects[7].id, p.objects[5].id};
    matched.margin_m = 0.01;
    p.constraints.insert(p.constraints.end(), {row, in_left, keep_out, apart, matched});
    ++tried;
    for (SolverKind kind : {SolverKind::kFast, SolverKind::kAuto}) {
      RefineOptions o;
      o.solver = kind;
      o.max_restarts = 2;
      const auto r = Refine(p, o);
      if (!r.ok()) {
        EXPECT_EQ(r.status().code(), StatusCode::kInfeasible) << r.status();
        continue;
      }
      const auto v = CheckPlacement(p, r->poses);
      EXPECT_TRUE(v.empty()) << SolverKindName(kind) << " problem " << i << ": "
                             << v.front().ToString();
      if (v.empty()) ++(kind == SolverKind::kFast ? solved_fast : solved_auto);
    }
  }
  ASSERT_GT(tried, 20);
  // Not every combination is feasible (none is guaranteed); most are.
  EXPECT_GE(solved_auto, tried / 2);
  EXPECT_GE(solved_fast, solved_auto * 9 / 10);
  std::printf("other relations: %d problems, fast solved %d, auto solved %d\n", tried, solved_fast,
              solved_auto);
}

}  // namespace
}  // namespace spatialcot::solvers
