// Narrow passages: seeded mazes (GenerateMaze) and the "ompl" planner seeded with the exact grid
// path, its time budget and its determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "../../solvers/src/path_internal.h"
#include "spatialcot/core/random.h"
#include "spatialcot/solvers/navigation.h"

namespace spatialcot::solvers {
namespace {

int CountFree(const OccupancyGrid& g) {
  int n = 0;
  for (uint8_t v : g.occupied) n += v == 0 ? 1 : 0;
  return n;
}

GridCell AnyFreeCell(const OccupancyGrid& g) {
  for (int r = 0; r < g.height; ++r) {
    for (int c = 0; c < g.width; ++c) {
      if (g.IsFree({c, r})) return {c, r};
    }
  }
  return {-1, -1};
}

std::vector<GridCell> FreeCells(const OccupancyGrid& g) {
  std::vector<GridCell> out;
  for (int r = 0; r < g.height; ++r) {
    for (int c = 0; c < g.width; ++c) {
      if (g.IsFree({c, r})) out.push_back({c, r});
    }
  }
  return out;
}

TEST(GenerateMaze, IsAPerfectMazeAndDeterministicForASeed) {
  for (int w : {1, 2, 3}) {
    const OccupancyGrid g = GenerateMaze(128, 128, w, 11);
    ASSERT_TRUE(g.Validate().ok());
    const int nx = 127 / (w + 1), ny = 127 / (w + 1);
    // A spanning tree of the nx * ny maze cells: nx * ny - 1 openings, each w cells.
    EXPECT_EQ(CountFree(g), nx * ny * w * w + (nx * ny - 1) * w) << "width " << w;
    const GridDistanceField f(g, {AnyFreeCell(g)});
    for (const GridCell& c : FreeCells(g)) ASSERT_TRUE(f.Reachable(c)) << "width " << w;
    for (int i = 0; i < 128; ++i) {
      EXPECT_TRUE(g.IsBlocked({i, 0}) && g.IsBlocked({0, i}) && g.IsBlocked({127, i}));
    }
    EXPECT_EQ(GenerateMaze(128, 128, w, 11).occupied, g.occupied);
    EXPECT_NE(GenerateMaze(128, 128, w, 12).occupied, g.occupied);
  }
  EXPECT_THROW(GenerateMaze(128, 128, 0, 1), std::invalid_argument);
  EXPECT_THROW(GenerateMaze(2, 128, 1, 1), std::invalid_argument);
}

// Every query on mazes of corridor width 1 and 2 is answered exactly, with a collision-free path
// that is never longer than the grid path and on average shorter (any-angle corners).
TEST(NarrowPassages, EveryMazeQueryIsSolvedAndNoLongerThanTheGridPath) {
  PathOptions o;
  o.time_limit_s = 5.0;
  o.sampling_time_fraction = 0.02;  // the sampler gets 0.1 s; the seed answers in any case
  for (int w : {1, 2}) {
    double sum_ratio = 0.0;
    int n = 0;
    for (uint64_t maze_seed : {3u, 4u}) {
      const OccupancyGrid g = GenerateMaze(128, 128, w, maze_seed);
      const std::vector<GridCell> free = FreeCells(g);
      RandomGenerator rng(100 + maze_seed);
      for (int q = 0; q < 10; ++q) {
        const GridCell a = free[rng.UniformInt(0, free.size() - 1)];
        const GridCell b = free[rng.UniformInt(0, free.size() - 1)];
        const Vector2 s = g.CellCenter(a), t = g.CellCenter(b);
        const PathResult r = PlanPath(g, s, t, o);
        ASSERT_EQ(r.status, PathStatus::kExactSolution) << "width " << w << ": " << r.message;
        EXPECT_NE(r.method, PathMethod::kNone);
        ASSERT_GE(r.waypoints.size(), 2u);
        EXPECT_LT((r.waypoints.front() - s).norm(), 1e-9);
        EXPECT_LT((r.waypoints.back() - t).norm(), 1e-9);
        for (size_t i = 1; i < r.waypoints.size(); ++i) {
          ASSERT_TRUE(SegmentIsFree(g, r.waypoints[i - 1], r.waypoints[i])) << "width " << w;
        }
        EXPECT_NEAR(r.grid_length_m, GridDistanceField(g, {b}).Distance(a), 1e-9);
        EXPECT_LE(r.length_m, r.grid_length_m + 1e-9) << "width " << w;
        if (r.grid_length_m > 0.0) {
          sum_ratio += r.length_m / r.grid_length_m;
          ++n;
        }
      }
    }
    EXPECT_LT(sum_ratio / n, 0.99) << "width " << w << ": the seeded paths were not shortened";
  }
}

TEST(NarrowPassages, RobotRadiusInAThreeCellCorridorMaze) {
  // Radius 0.4 blocks the cells next to the walls: the inflated maze has one-cell corridors.
  const OccupancyGrid g = GenerateMaze(64, 64, 3, 5);
  PathOptions o;
  o.robot_radius_m = 0.4;
  o.time_limit_s = 5.0;
  o.sampling_time_fraction = 0.02;
  const OccupancyGrid inflated = g.Inflated(o.robot_radius_m);
  const std::vector<GridCell> free = FreeCells(inflated);
  ASSERT_FALSE(free.empty());
  RandomGenerator rng(9);
  for (int q = 0; q < 8; ++q) {
    const Vector2 s = g.CellCenter(free[rng.UniformInt(0, free.size() - 1)]);
    const Vector2 t = g.CellCenter(free[rng.UniformInt(0, free.size() - 1)]);
    const PathResult r = PlanPath(g, s, t, o);
    ASSERT_EQ(r.status, PathStatus::kExactSolution) << r.message;
    for (size_t i = 1; i < r.waypoints.size(); ++i) {
      ASSERT_TRUE(SegmentIsFree(g, r.waypoints[i - 1], r.waypoints[i], o.robot_radius_m));
    }
    EXPECT_LE(r.length_m, r.grid_length_m + 1e-9);
  }
}

TEST(NarrowPassages, TheSeededPathAloneIsDeterministicForASeed) {
  const OccupancyGrid g = GenerateMaze(128, 128, 2, 6);
  const std::vector<GridCell> free = FreeCells(g);
  PathOptions o;
  o.sampling_time_fraction = 0.0;
  o.time_limit_s = 60.0;  // ample: the simplification stops when it stops gaining
  o.seed = 17;
  const Vector2 s = g.CellCenter(free.front()), t = g.CellCenter(free.back());
  const PathResult a = PlanPath(g, s, t, o);
  const PathResult b = PlanPath(g, s, t, o);
  ASSERT_TRUE(a.solved() && b.solved());
  EXPECT_EQ(a.method, PathMethod::kSeededGridPath);
  EXPECT_EQ(a.sampling_ms, 0.0);
  ASSERT_EQ(a.waypoints.size(), b.waypoints.size());
  for (size_t i = 0; i < a.waypoints.size(); ++i) {
    EXPECT_EQ(a.waypoints[i], b.waypoints[i]);
  }
  EXPECT_LT(a.length_m, a.grid_length_m);
}

TEST(PathBudget, StagesEndByTheLimitAndLeaveTheSimplificationShare) {
  PathOptions o;
  o.time_limit_s = 10.0;
  o.sampling_time_fraction = 0.5;
  o.simplify_time_fraction = 0.1;
  // With the seed simplified at 0.2 s the sampler gets half the limit.
  internal::PathBudget b = internal::SplitPathBudget(o, true, 0.2);
  EXPECT_DOUBLE_EQ(b.deadline_s, 10.0);
  EXPECT_DOUBLE_EQ(b.sampling_end_s, 5.2);
  // ... but never past the simplification share before the deadline.
  b = internal::SplitPathBudget(o, true, 6.0);
  EXPECT_DOUBLE_EQ(b.sampling_end_s, 9.0);
  // Without a seed the sampler has everything but the simplification share.
  b = internal::SplitPathBudget(o, false, 0.01);
  EXPECT_DOUBLE_EQ(b.sampling_end_s, 9.0);
  // Past the share: no sampling (its end is not after now), and nothing ends after the limit.
  b = internal::SplitPathBudget(o, true, 9.5);
  EXPECT_LE(b.sampling_end_s, 9.5);
  b = internal::SplitPathBudget(o, false, 12.0);
  EXPECT_LE(b.sampling_end_s, 10.0);
  o.sampling_time_fraction = 0.0;
  b = internal::SplitPathBudget(o, true, 0.3);
  EXPECT_LE(b.sampling_end_s, 0.3);
}

// A budget spent before OMPL starts (here by the reachability check itself) still answers a
// reachable query with the exact grid path: no sampling, no simplification.
TEST(PathBudget, AnExhaustedBudgetReturnsTheGridPath) {
  const OccupancyGrid g = GenerateMaze(128, 128, 1, 8);
  const std::vector<GridCell> free = FreeCells(g);
  PathOptions o;
  o.time_limit_s = 1e-7;
  const Vector2 s = g.CellCenter(free.front()), t = g.CellCenter(free.back());
  const PathResult r = PlanPath(g, s, t, o);
  ASSERT_EQ(r.status, PathStatus::kExactSolution) << r.message;
  EXPECT_EQ(r.method, PathMethod::kSeededGridPath);
  EXPECT_EQ(r.sampling_ms, 0.0);
  EXPECT_NEAR(r.length_m, r.grid_length_m, 1e-9);
  for (size_t i = 1; i < r.waypoints.size(); ++i) {
    ASSERT_TRUE(SegmentIsFree(g, r.waypoints[i - 1], r.waypoints[i]));
  }
  // Without the seed the same budget finds nothing, and says so.
  o.seed_with_grid_path = false;
  const PathResult u = PlanPath(g, s, t, o);
  EXPECT_EQ(u.status, PathStatus::kTimeout);
  EXPECT_EQ(u.sampling_ms, 0.0);
}

TEST(PathOptions, ValidatesTheBudgetShares) {
  PathOptions o;
  o.sampling_time_fraction = 1.5;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o.sampling_time_fraction = 0.5;
  o.simplify_time_fraction = 1.0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o.simplify_time_fraction = 0.1;
  o.corridor_sample_fraction = 1.5;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o.corridor_sample_fraction = 0.5;
  o.corridor_radius_cells = -1;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace spatialcot::solvers
