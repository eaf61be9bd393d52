// The object-goal loop: acting (turns, checked forward moves), the metrics (SPL, Distance Gain),
// whole episodes in tiny-val houses (the oracle succeeds, no method of ours collides, the same
// episode twice is the same record), and `eval objectnav` / `run objectnav` through the CLI.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "../cli_helpers.h"
#include "../data_files.h"
#include "eval_documents.h"
#include "objectnav/acting.h"
#include "objectnav/episode.h"
#include "spatialcot/planner/objectnav_eval.h"
#include "spatialcot/planner/objectnav_loop.h"
#include "spatialcot/planner/objectnav_metrics.h"
#include "spatialcot/sim/house.h"
#include "spatialcot/sim/house_episodes.h"
#include "spatialcot/vlm/heuristic.h"

namespace spatialcot::planner {
namespace {

using ::spatialcot::test::Bytes;
using ::spatialcot::test::ReportWithoutTimings;
using ::spatialcot::test::RunCli;
using ::spatialcot::test::SamePictures;
using ::spatialcot::test::WithoutTimings;

namespace fs = std::filesystem;
using objectnav::MotionOptions;

solvers::OccupancyGrid WallAhead() {
  // 4 m x 4 m at 5 cm, a wall along x = 2.0 m.
  solvers::OccupancyGrid g = solvers::OccupancyGrid::Empty(80, 80, 0.05);
  for (int row = 0; row < 80; ++row) g.SetBlocked({40, row});
  return g;
}

TEST(ObjectNavActingTest, TurnsTowardsAPointTheShortWay) {
  sim::HouseAgentPose pose;
  pose.p_F = {1.0, 1.0};
  pose.yaw_rad = 0.0;
  EXPECT_EQ(objectnav::TurnTowards(pose, {1.0, 2.0}, 0.27), sim::HouseAction::kTurnLeft);
  EXPECT_EQ(objectnav::TurnTowards(pose, {1.0, 0.0}, 0.27), sim::HouseAction::kTurnRight);
  EXPECT_EQ(objectnav::TurnTowards(pose, {2.0, 1.1}, 0.27), std::nullopt);
}

TEST(ObjectNavActingTest, AForwardMoveIntoAWallIsRefusedAndOneAwayFromItIsNot) {
  const solvers::OccupancyGrid g = WallAhead();
  MotionOptions m;
  sim::HouseAgentPose pose;
  pose.p_F = {1.6, 2.0};
  pose.yaw_rad = 0.0;  // facing the wall 0.4 m ahead: a step leaves 0.15 m, under the clearance
  EXPECT_FALSE(objectnav::ForwardMoveIsSafe(pose, g, m));
  pose.yaw_rad = std::numbers::pi;  // facing away
  EXPECT_TRUE(objectnav::ForwardMoveIsSafe(pose, g, m));
  pose.p_F = {1.0, 2.0};
  pose.yaw_rad = 0.0;  // 1 m from the wall: the step keeps 0.75 m
  EXPECT_TRUE(objectnav::ForwardMoveIsSafe(pose, g, m));
  // Close to the wall already (seen late): moving along it, not nearer, is allowed.
  pose.p_F = {1.82, 2.0};
  pose.yaw_rad = std::numbers::pi / 2;
  EXPECT_TRUE(objectnav::ForwardMoveIsSafe(pose, g, m));
}

TEST(ObjectNavActingTest, FollowingAPathTurnsThenMovesThenArrives) {
  const solvers::OccupancyGrid g = solvers::OccupancyGrid::Empty(80, 80, 0.05);
  MotionOptions m;
  sim::HouseAgentPose pose;
  pose.p_F = {1.0, 1.0};
  pose.yaw_rad = std::numbers::pi / 2;
  const std::vector<Vector2> path = {{1.0, 1.0}, {2.0, 1.0}};
  size_t next = 1;
  bool blocked = false;
  EXPECT_EQ(objectnav::NextActionAlong(pose, path, next, g, m, blocked),
            sim::HouseAction::kTurnRight);
  pose.yaw_rad = 0.0;
  EXPECT_EQ(objectnav::NextActionAlong(pose, path, next, g, m, blocked),
            sim::HouseAction::kMoveForward);
  pose.p_F = {1.9, 1.0};
  EXPECT_EQ(objectnav::NextActionAlong(pose, path, next, g, m, blocked), std::nullopt);
  EXPECT_FALSE(blocked);
}

// A wall 0.3 m to the left: the heading the turn step left, 30 degrees towards the wall, is
// refused; straight on is safe and nearer the waypoint, so the detour is one turn right.
TEST(ObjectNavActingTest, ARefusedMoveDetoursAlongASafeHeadingThatMakesProgress) {
  solvers::OccupancyGrid g = solvers::OccupancyGrid::Empty(80, 80, 0.05);
  for (int col = 0; col < 80; ++col) g.SetBlocked({col, 46});  // y in [2.30, 2.35]
  MotionOptions m;
  sim::HouseAgentPose pose;
  pose.p_F = {1.0, 2.0};
  pose.yaw_rad = std::numbers::pi / 6;
  ASSERT_FALSE(objectnav::ForwardMoveIsSafe(pose, g, m));
  EXPECT_EQ(objectnav::DetourTurns(pose, {3.0, 2.05}, g, m), std::optional<int>(-1));
  // Nothing within two turn steps gets nearer a waypoint behind the robot.
  EXPECT_EQ(objectnav::DetourTurns(pose, {0.0, 2.0}, g, m), std::nullopt);
  // Without detour turns there is none.
  m.detour_turns = 0;
  EXPECT_EQ(objectnav::DetourTurns(pose, {3.0, 2.05}, g, m), std::nullopt);
}

TEST(ObjectNavMetricsTest, SplIsTheShortestOverTheLongerOfTheTwoOnSuccessOnly) {
  EXPECT_DOUBLE_EQ(objectnav::SuccessWeightedPathLength(true, 5.0, 10.0), 0.5);
  EXPECT_DOUBLE_EQ(objectnav::SuccessWeightedPathLength(true, 5.0, 4.0), 1.0);
  EXPECT_DOUBLE_EQ(objectnav::SuccessWeightedPathLength(false, 5.0, 5.0), 0.0);
}

// tiny-val, loaded once; nullptr when absent.
const sim::HouseFile* TinyVal() {
  static const sim::HouseFile* file = []() -> const sim::HouseFile* {
    const Result<fs::path> houses = FindDataFile("houses/procthor/tiny-val.jsonl.gz");
    const Result<fs::path> db = FindDataFile("houses/procthor/asset-database.json");
    if (!houses.ok() || !db.ok()) return nullptr;
    const Result<sim::AssetDatabase> assets = sim::AssetDatabase::Read(*db);
    if (!assets.ok()) return nullptr;
    Result<sim::HouseFile> f = sim::ReadHouseFile(*houses, *assets);
    return f.ok() ? new sim::HouseFile(std::move(f).value()) : nullptr;
  }();
  return file;
}

#define TINY_VAL_OR_SKIP()                                                     \
  SPATIALCOT_DATA_OR_SKIP(tiny_val_path, "houses/procthor/tiny-val.jsonl.gz"); \
  SPATIALCOT_DATA_OR_SKIP(assets_path, "houses/procthor/asset-database.json"); \
  ASSERT_NE(TinyVal(), nullptr) << "tiny-val is present but does not load";    \
  const std::vector<sim::House>& houses = TinyVal()->houses

// Episodes kept short: the loop renders and perceives every action, and the tests also run
// under the sanitizers.
std::vector<sim::ObjectNavEpisode> Episodes(const std::vector<sim::House>& houses, int n,
                                            uint64_t seed, int max_steps,
                                            std::vector<int> levels = {1, 2}) {
  sim::ObjectNavEpisodeOptions o;
  o.n = n;
  o.seed = seed;
  o.levels = levels;
  std::vector<sim::ObjectNavEpisode> episodes = sim::GenerateObjectNavEpisodes(houses, o).episodes;
  for (auto& e : episodes) e.max_steps = max_steps;
  return episodes;
}

const sim::House& HouseOf(const std::vector<sim::House>& houses, const sim::ObjectNavEpisode& e) {
  for (const sim::House& h : houses) {
    if (h.index == e.house_index) return h;
  }
  throw std::logic_error("no house");
}

TEST(ObjectNavMetricsTest, DistanceGainOfTheBestCandidateIsPositiveAndOfTheWorstNegative) {
  TINY_VAL_OR_SKIP();
  const auto episodes = Episodes(houses, 1, 3, 10);
  ASSERT_FALSE(episodes.empty());
  const sim::ObjectNavEpisode& e = episodes.front();
  const NavWorld world = NavWorld::Build(HouseOf(houses, e));
  const solvers::GridDistanceField field = world.map.ObjectTypeField(e.target_type);
  sim::HouseAgentPose pose = e.start;
  pose.tilt_rad = -std::numbers::pi / 6;
  const sim::HouseObservation obs = sim::RenderHouse(world.scene, pose);
  objectnav::CandidateGridOptions grid;
  double best = std::numeric_limits<double>::infinity(), worst = -1.0;
  Vector2 best_p, worst_p;
  for (const Vector2& xy : objectnav::CandidateImagePoints(grid)) {
    const auto p = objectnav::ExactFloorPointAt(obs, xy);
    if (!p) continue;
    const auto d = objectnav::GeodesicAt(world.map, field, *p, grid.snap_m);
    if (!d) continue;
    if (*d < best) best = *d, best_p = *p;
    if (*d > worst) worst = *d, worst_p = *p;
  }
  ASSERT_LT(best, worst) << "the start view shows too little floor";
  const auto dg_best = objectnav::MeasureDistanceGain(world.map, field, obs, best_p, grid);
  const auto dg_worst = objectnav::MeasureDistanceGain(world.map, field, obs, worst_p, grid);
  ASSERT_TRUE(dg_best && dg_worst);
  EXPECT_GT(dg_best->gain_m(), 0.0);
  EXPECT_LT(dg_worst->gain_m(), 0.0);
  EXPECT_GE(dg_best->candidates, 2);
}

NavEpisodeRecord RunOne(const std::vector<sim::House>& houses, const sim::ObjectNavEpisode& e,
                        NavPolicy policy, bool layer = true) {
  const NavWorld world = NavWorld::Build(HouseOf(houses, e));
  NavLoopOptions o;
  o.policy = policy;
  o.geometric_layer = layer;
  auto reasoner = vlm::MakeHeuristicReasoner();
  return RunObjectNavEpisode(e, world, reasoner.get(), o);
}

// The oracle's goal: cells 0.3 m inside the goal region, or a narrow part's deepest cells; every
// part of the region keeps some.
TEST(ObjectNavMetricsTest, TheOraclesDeepGoalLiesInsideEveryPartOfTheGoalRegion) {
  TINY_VAL_OR_SKIP();
  const sim::HouseMap map = sim::HouseMap::Build(houses.front());
  const std::string type = houses.front().objects.front().type;
  const std::vector<solvers::GridCell> goal = map.GoalCells(type);
  ASSERT_FALSE(goal.empty());
  const solvers::GridDistanceField deep = objectnav::DeepGoalField(map, type, 0.3);
  const solvers::GridDistanceField all = map.ObjectTypeField(type);
  int sources = 0, boundary = 0;
  for (const solvers::GridCell& c : goal) {
    EXPECT_EQ(all.Distance(c), 0.0);
    if (deep.Distance(c) == 0.0) ++sources;
    // A goal cell next to a cell that is not one is never deep.
    bool edge = false;
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc) edge = edge || all.Distance({c.col + dc, c.row + dr}) > 0.0;
    if (edge) {
      ++boundary;
      EXPECT_GT(deep.Distance(c), 0.0);
    }
  }
  EXPECT_GT(sources, 0);
  EXPECT_LT(sources, static_cast<int>(goal.size()));
  EXPECT_GT(boundary, 0);
}

TEST(ObjectNavLoopTest, TheOracleReachesANearTargetWithoutCollision) {
  TINY_VAL_OR_SKIP();
  const auto episodes = Episodes(houses, 2, 11, 150);
  ASSERT_EQ(episodes.size(), 2u);
  for (const auto& e : episodes) {
    const NavEpisodeRecord r = RunOne(houses, e, NavPolicy::kOracle);
    // It reaches a goal cell and stops there; success also needs the target in view, which
    // from an approach cell behind a wall it is not.
    EXPECT_TRUE(r.stopped) << e.episode_id << ": " << r.message;
    EXPECT_EQ(r.final_distance_m, 0.0) << e.episode_id;
    EXPECT_EQ(r.collisions, 0) << e.episode_id;
    EXPECT_LE(r.path_length_m, 2.0 * r.shortest_m + 1.0) << e.episode_id;
  }
}

// tiny-val house 4, the laptop (eval objectnav --seed 9, episode 15): the oracle's moves ran into
// a door jamb 445 times, where one near view had seen it and many far views had voted its cells
// free floor. The checked moves keep clear of every cell a view saw an obstacle in.
TEST(ObjectNavLoopTest, TheOracleDoesNotRunIntoAJambTheVotesCalledFree) {
  TINY_VAL_OR_SKIP();
  const auto episodes = Episodes(houses, 16, 9, 250, {1, 2, 3, 4});
  ASSERT_EQ(episodes.size(), 16u);
  const NavEpisodeRecord r = RunOne(houses, episodes[15], NavPolicy::kOracle);
  EXPECT_EQ(r.collisions, 0) << r.message;
  // By the votes alone it does.
  const NavWorld world = NavWorld::Build(HouseOf(houses, episodes[15]));
  NavLoopOptions o;
  o.policy = NavPolicy::kOracle;
  o.moves_avoid_any_obstacle_seen = false;
  EXPECT_GT(RunObjectNavEpisode(episodes[15], world, nullptr, o).collisions, 0);
}

TEST(ObjectNavLoopTest, OursNeverCollidesAndTheSameEpisodeTwiceIsTheSameRecord) {
  TINY_VAL_OR_SKIP();
  const auto episodes = Episodes(houses, 2, 5, 60);
  ASSERT_FALSE(episodes.empty());
  for (const auto& e : episodes) {
    const NavEpisodeRecord r = RunOne(houses, e, NavPolicy::kReasoner);
    EXPECT_EQ(r.collisions, 0) << e.episode_id;
    EXPECT_LE(r.steps, e.max_steps);
    EXPECT_GT(r.reasoner_calls, 0);
    EXPECT_GT(r.path_length_m, 0.0) << e.episode_id << ": the robot never moved";
    // Distance Gain: the mean over the measured steps, and over those the method chose (the
    // approach to a recognized target left out).
    double all = 0.0, chosen = 0.0;
    int n_all = 0, n_chosen = 0;
    for (const NavStepRecord& s : r.log) {
      if (s.approach) EXPECT_EQ(s.parsed_action, "target");
      if (!s.distance_gain_m) continue;
      all += *s.distance_gain_m;
      ++n_all;
      if (s.approach) continue;
      chosen += *s.distance_gain_m;
      ++n_chosen;
    }
    EXPECT_EQ(r.dg_steps, n_all);
    EXPECT_EQ(r.dg_chosen_steps, n_chosen);
    // The analysis fields: the steps' walks add up to the path, the first step starts at the
    // shortest distance, and a stop at the target was made with it in view.
    double walked = 0.0;
    for (const NavStepRecord& s : r.log) walked += s.walked_m;
    EXPECT_NEAR(walked, r.path_length_m, 1e-9) << e.episode_id;
    ASSERT_FALSE(r.log.empty());
    EXPECT_NEAR(r.log.front().goal_distance_m, r.shortest_m, 1e-9) << e.episode_id;
    if (r.success) EXPECT_GT(r.log.back().target_pixels, 0) << e.episode_id;
    if (n_all) EXPECT_NEAR(r.distance_gain_m, all / n_all, 1e-12);
    if (n_chosen) EXPECT_NEAR(r.distance_gain_chosen_m, chosen / n_chosen, 1e-12);
  }
  const NavEpisodeRecord a = RunOne(houses, episodes.front(), NavPolicy::kReasoner);
  const NavEpisodeRecord b = RunOne(houses, episodes.front(), NavPolicy::kReasoner);
  Json ja = ToJson(a), jb = ToJson(b);
  ja.erase("time_ms");
  jb.erase("time_ms");
  EXPECT_EQ(ja, jb);
}

TEST(ObjectNavLoopTest, WithoutTheGeometricLayerTheWorldCountsWhatTheRobotRunsInto) {
  TINY_VAL_OR_SKIP();
  const auto episodes = Episodes(houses, 1, 5, 60);
  ASSERT_FALSE(episodes.empty());
  const NavEpisodeRecord r = RunOne(houses, episodes.front(), NavPolicy::kReasoner, false);
  EXPECT_GE(r.collisions, 0);
  for (const NavStepRecord& s : r.log) {
    if (s.subgoal_F) {
      EXPECT_EQ(s.planning, "straight line");
    }
    EXPECT_FALSE(s.snapped);
  }
}

TEST(ObjectNavLoopTest, ABadEpisodeOrAMissingReasonerIsACallerError) {
  TINY_VAL_OR_SKIP();
  const auto episodes = Episodes(houses, 1, 2, 10);
  ASSERT_FALSE(episodes.empty());
  const NavWorld world = NavWorld::Build(HouseOf(houses, episodes.front()));
  NavLoopOptions o;
  EXPECT_THROW(RunObjectNavEpisode(episodes.front(), world, nullptr, o), std::invalid_argument);
  sim::ObjectNavEpisode other = episodes.front();
  other.house_index += 1;
  auto reasoner = vlm::MakeHeuristicReasoner();
  EXPECT_THROW(RunObjectNavEpisode(other, world, reasoner.get(), o), std::invalid_argument);
  o.approach_distance_m = 1.5;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

class ObjectNavCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("objectnav_cli_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(ObjectNavCliTest, EvalWritesTheSummaryKeysTheReportAndIsDeterministic) {
  SPATIALCOT_DATA_OR_SKIP(houses, "houses/procthor/tiny-val.jsonl.gz");
  const std::string args =
      "eval objectnav --houses " + houses.string() +
      " --episodes 1 --levels 1 --max-steps 40 --seed 4 --baselines frontier --no-progress";
  ASSERT_EQ(RunCli(args + " --json " + (dir_ / "a.json").string() + " --report " +
                   (dir_ / "report" / "nav.md").string() + " --illustrate 1"),
            0);
  ASSERT_EQ(RunCli(args + " --json " + (dir_ / "b.json").string()), 0);
  const Json a = Json::parse(Bytes(dir_ / "a.json"));
  for (const char* key :
       {"success_rate", "spl", "distance_gain", "distance_gain_chosen", "collisions",
        "snapped_subgoals", "by_level", "episodes_per_second", "time_ms_per_step"}) {
    EXPECT_TRUE(a["summary"].contains(key)) << key;
  }
  ASSERT_EQ(a["methods"].size(), 2u);
  EXPECT_EQ(a["episodes"].size(), 2u);
  EXPECT_EQ(a["summary"]["collisions"], 0);
  const Json b = Json::parse(Bytes(dir_ / "b.json"));
  for (size_t i = 0; i < a["episodes"].size(); ++i) {
    Json ea = a["episodes"][i], eb = b["episodes"][i];
    for (Json* e : {&ea, &eb}) e->erase("time_ms");
    EXPECT_EQ(ea, eb) << i;
  }
  EXPECT_TRUE(fs::exists(dir_ / "report" / "nav.md"));
  EXPECT_TRUE(fs::exists(dir_ / "report" / "nav_success.png"));
  EXPECT_TRUE(fs::exists(dir_ / "report" / "nav_episode_0_map.png"));
}

TEST_F(ObjectNavCliTest, ABadHousesFileIsRefusedAndKeepsEarlierOutput) {
  const fs::path out = dir_ / "keep.json";
  { std::ofstream(out) << "{\"earlier\": true}"; }
  EXPECT_EQ(RunCli("eval objectnav --houses " + (dir_ / "missing.jsonl").string() +
                   " --episodes 1 --no-progress --json " + out.string()),
            2);
  EXPECT_EQ(Bytes(out), "{\"earlier\": true}");
}

TEST_F(ObjectNavCliTest, RunWritesTheStepLogAndPictures) {
  SPATIALCOT_DATA_OR_SKIP(houses, "houses/procthor/tiny-val.jsonl.gz");
  const int rc = RunCli("run objectnav --houses " + houses.string() +
                        " --seed 7 --level 1 --max-steps 30 --json " +
                        (dir_ / "run.json").string() + " --frames " + (dir_ / "frames").string());
  EXPECT_TRUE(rc == 0 || rc == 1) << rc;  // success or failure of the episode, not an error
  const Json j = Json::parse(Bytes(dir_ / "run.json"));
  EXPECT_TRUE(j.contains("log"));
  EXPECT_GT(j["log"].size(), 0u);
  EXPECT_TRUE(fs::exists(dir_ / "frames" / "map.png"));
  EXPECT_TRUE(fs::exists(dir_ / "frames" / "step_00.png"));
}

// Two shards of two episodes, each run by ours and the frontier baseline, merged in the other
// order: one process's document (every method's records in its order) and report, pictures of
// both shards' episodes included.
TEST_F(ObjectNavCliTest, ShardsMergeIntoTheDocumentAndReportOfOneProcess) {
  SPATIALCOT_DATA_OR_SKIP(houses, "houses/procthor/tiny-val.jsonl.gz");
  const std::string args = "eval objectnav --houses " + houses.string() +
                           " --episodes 2 --levels 1 --max-steps 15 --seed 4 --baselines frontier "
                           "--no-progress --illustrate 2";
  auto p = [&](const std::string& name) { return (dir_ / name).string(); };
  ASSERT_EQ(RunCli(args + " --json " + p("one.json") + " --report " + p("one/nav.md")), 0);
  for (const std::string s : {"0", "1"}) {
    ASSERT_EQ(RunCli(args + " --shard " + s + "/2 --json " + p("s" + s + ".json") + " --report " +
                     p("s" + s + "/nav.md")),
              0)
        << s;
  }
  ASSERT_EQ(RunCli("eval merge --json " + p("merged.json") + " --report " + p("merged/nav.md") +
                   " " + p("s1.json") + " " + p("s0.json")),
            0);
  const Json one = Json::parse(Bytes(p("one.json")));
  ASSERT_EQ(one["episodes"].size(), 4u);
  EXPECT_EQ(WithoutTimings(Json::parse(Bytes(p("merged.json")))), WithoutTimings(one));
  EXPECT_EQ(ReportWithoutTimings(Bytes(p("merged/nav.md"))),
            ReportWithoutTimings(Bytes(p("one/nav.md"))));
  EXPECT_TRUE(fs::exists(p("one/nav_episode_1_map.png")));
  EXPECT_TRUE(SamePictures(p("one"), p("merged")));
}

TEST_F(ObjectNavCliTest, ABadShardSpecIsRefusedBeforeAnyEpisode) {
  const fs::path out = dir_ / "out.txt";
  EXPECT_EQ(RunCli("eval objectnav --houses " + (dir_ / "missing.jsonl").string() +
                       " --shard 2/2 --no-progress --json " + (dir_ / "a.json").string(),
                   out),
            2);
  EXPECT_NE(Bytes(out).find("shard '2/2': i must be in 0..1"), std::string::npos) << Bytes(out);
  EXPECT_FALSE(fs::exists(dir_ / "a.json"));
}

}  // namespace
}  // namespace spatialcot::planner
