#include "spatialcot/solvers/navigation.h"

#include <gtest/gtest.h>

#include "../data_files.h"

#include <cmath>
#include <filesystem>

#include "spatialcot/core/random.h"

namespace spatialcot::solvers {
namespace {



struct MapCase {
  std::string map;
  std::string scen;
};

const std::vector<MapCase> kCases = {
    {"den312d.map", "den312d.scen"},
    {"maze-32-32-4.map", "maze-32-32-4.scen"},
    {"room-32-32-4.map", "room-32-32-4-random-1.scen"},
    {"warehouse-10-20-10-2-1.map", "warehouse-10-20-10-2-1-random-1.scen"},
};

TEST(MovingAi, ParsesMapCharacters) {
  const auto g = ParseMovingAiMap("type octile\nheight 2\nwidth 4\nmap\n.GS@\nTOW.\n");
  ASSERT_TRUE(g.ok()) << g.status();
  EXPECT_TRUE(g->IsFree({0, 0}));
  EXPECT_TRUE(g->IsFree({1, 0}));
  EXPECT_TRUE(g->IsFree({2, 0}));
  EXPECT_TRUE(g->IsBlocked({3, 0}));
  EXPECT_TRUE(g->IsBlocked({0, 1}));
  EXPECT_TRUE(g->IsBlocked({1, 1}));
  EXPECT_TRUE(g->IsBlocked({2, 1}));
  EXPECT_TRUE(g->IsFree({3, 1}));
  EXPECT_FALSE(ParseMovingAiMap("type octile\nheight 3\nwidth 4\nmap\n....\n").ok());
  EXPECT_FALSE(ParseMovingAiScenario("version 1\n1 m.map 3 3 0 0 x 1 2.0\n").ok());
}

// Fuzzing (movingai_map) found 30-byte headers that made the parser allocate grids of over 1 GB
// before finding the rows missing: a size the text cannot hold is refused first.
TEST(MovingAi, AHeaderLargerThanTheTextIsRefusedBeforeAllocating) {
  const auto g = ParseMovingAiMap("type octile\nheight 99999\nwidth 99999\nmap\n....\n");
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(g.status().message().find("99999 x 99999 cells"), std::string::npos) << g.status();
}

TEST(GridDistanceField, NoCornerCuttingAndMultiSource) {
  // . @
  // . .   diagonal (0,0)->(1,1) is blocked by (1,0).
  OccupancyGrid g = OccupancyGrid::Empty(2, 2);
  g.SetBlocked({1, 0});
  GridDistanceField f(g, {{0, 0}});
  EXPECT_DOUBLE_EQ(f.Distance({1, 1}), 2.0);
  EXPECT_TRUE(std::isinf(f.Distance({1, 0})));
  OccupancyGrid e = OccupancyGrid::Empty(5, 1);
  GridDistanceField m(e, {{0, 0}, {4, 0}});
  EXPECT_DOUBLE_EQ(m.Distance({2, 0}), 2.0);
  EXPECT_DOUBLE_EQ(m.Distance({3, 0}), 1.0);
  OccupancyGrid open = OccupancyGrid::Empty(4, 4, 0.5);
  GridDistanceField d(open, {{0, 0}});
  EXPECT_NEAR(d.Distance({3, 3}), 3 * std::sqrt(2.0) * 0.5, 1e-12);
  EXPECT_EQ(d.PathToSource({3, 3}).size(), 4u);
}

TEST(GridDistanceField, UnreachableIsInfinity) {
  OccupancyGrid g = OccupancyGrid::Empty(3, 3);
  for (int r = 0; r < 3; ++r) g.SetBlocked({1, r});
  GridDistanceField f(g, {{0, 0}});
  EXPECT_FALSE(f.Reachable({2, 2}));
  EXPECT_TRUE(f.PathToSource({2, 2}).empty());
  PathOptions o;
  const PathResult r = PlanPath(g, g.CellCenter({0, 0}), g.CellCenter({2, 2}), o);
  EXPECT_EQ(r.status, PathStatus::kUnreachable);
  EXPECT_EQ(PlanPath(g, g.CellCenter({0, 0}), g.CellCenter({1, 1}), o).status,
            PathStatus::kInvalidGoal);
  EXPECT_EQ(PlanPath(g, g.CellCenter({1, 0}), g.CellCenter({2, 2}), o).status,
            PathStatus::kInvalidStart);
}

TEST(SegmentIsFree, CornersAndRadius) {
  OccupancyGrid g = OccupancyGrid::Empty(3, 3);
  g.SetBlocked({1, 0});
  g.SetBlocked({0, 1});
  // The diagonal between (0,0) and (1,1) touches both blocked squares at their shared corner.
  EXPECT_FALSE(SegmentIsFree(g, g.CellCenter({0, 0}), g.CellCenter({1, 1})));
  EXPECT_TRUE(SegmentIsFree(g, g.CellCenter({1, 1}), g.CellCenter({2, 2})));
  EXPECT_TRUE(SegmentIsFree(g, g.CellCenter({1, 1}), g.CellCenter({1, 2}), 0.45));
  EXPECT_FALSE(SegmentIsFree(g, g.CellCenter({1, 1}), g.CellCenter({1, 2}), 0.55));
}

TEST(GridPlanner, MatchesEveryOptimalLength) {
  SPATIALCOT_DATA_OR_SKIP(kMaps, "maps/movingai");
  for (const auto& c : kCases) {
    const auto grid = ReadMovingAiMap(kMaps / c.map);
    ASSERT_TRUE(grid.ok()) << grid.status();
    const auto queries = ReadMovingAiScenario(kMaps / c.scen);
    ASSERT_TRUE(queries.ok()) << queries.status();
    ASSERT_FALSE(queries->empty());
    PathOptions o;
    o.planner = PathPlanner::kGrid;
    int checked = 0;
    for (const auto& q : *queries) {
      const PathResult r = PlanPath(*grid, grid->CellCenter(q.start), grid->CellCenter(q.goal), o);
      ASSERT_EQ(r.status, PathStatus::kExactSolution) << c.map << " " << r.message;
      EXPECT_NEAR(r.length_m, q.optimal_length, 1e-6) << c.map << " query " << checked;
      ++checked;
    }
    EXPECT_EQ(checked, static_cast<int>(queries->size()));
  }
}

TEST(OmplPlanner, SolvesSampledQueriesNearOptimally) {
  SPATIALCOT_DATA_OR_SKIP(kMaps, "maps/movingai");
  RandomGenerator rng(7);
  for (const auto& c : kCases) {
    const auto grid = ReadMovingAiMap(kMaps / c.map);
    ASSERT_TRUE(grid.ok());
    auto queries = *ReadMovingAiScenario(kMaps / c.scen);
    rng.Shuffle(queries);
    queries.resize(std::min<size_t>(queries.size(), 12));
    PathOptions o;
    o.time_limit_s = 20.0;  // wall clock; the cost threshold stops it much earlier
    double sum_ratio = 0.0;
    for (const auto& q : queries) {
      const Vector2 s = grid->CellCenter(q.start), g = grid->CellCenter(q.goal);
      const PathResult r = PlanPath(*grid, s, g, o);
      ASSERT_EQ(r.status, PathStatus::kExactSolution) << c.map << ": " << r.message;
      ASSERT_GE(r.waypoints.size(), 2u);
      EXPECT_LT((r.waypoints.front() - s).norm(), 1e-9);
      EXPECT_LT((r.waypoints.back() - g).norm(), 1e-9);
      for (size_t i = 1; i < r.waypoints.size(); ++i) {
        EXPECT_TRUE(SegmentIsFree(*grid, r.waypoints[i - 1], r.waypoints[i]));
      }
      sum_ratio += r.length_m / q.optimal_length;
    }
    EXPECT_LE(sum_ratio / queries.size(), 1.05) << c.map;
  }
}

TEST(OmplPlanner, RobotRadiusAndReedsShepp) {
  OccupancyGrid g = OccupancyGrid::Empty(20, 20, 0.1);
  for (int r = 0; r < 15; ++r) g.SetBlocked({10, r});
  PathOptions o;
  o.robot_radius_m = 0.12;
  const Vector2 s(0.5, 0.5), goal(1.5, 0.5);
  const PathResult r = PlanPath(g, s, goal, o);
  ASSERT_EQ(r.status, PathStatus::kExactSolution) << r.message;
  for (size_t i = 1; i < r.waypoints.size(); ++i) {
    EXPECT_TRUE(SegmentIsFree(g, r.waypoints[i - 1], r.waypoints[i], 0.12));
  }
  EXPECT_GT(r.length_m, 2.0);  // around the wall
  PathOptions car = o;
  car.reeds_shepp = true;
  car.turning_radius_m = 0.2;
  car.time_limit_s = 10.0;
  const PathResult rc = PlanPath(g, s, goal, car);
  EXPECT_EQ(rc.status, PathStatus::kExactSolution) << rc.message;
  EXPECT_GT(rc.length_m, 2.0);
}

}  // namespace
}  // namespace spatialcot::solvers
