// Internal to path planning (path_planning.cc, path_ompl.cc and their tests): the time budget of
// the OMPL stages and the OMPL planner.
#pragma once

#include <chrono>
#include <vector>

#include "spatialcot/solvers/navigation.h"

namespace spatialcot::solvers::internal {

using Clock = std::chrono::steady_clock;

/// Seconds since `t0`.
inline double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Ends of the OMPL stages in seconds from the start of PlanPath; all at most time_limit_s.
struct PathBudget {
  /// Everything (simplification included) stops here: time_limit_s.
  double deadline_s = 0.0;
  /// The sampling planner may run until then (not at all when <= the time it would start).
  double sampling_end_s = 0.0;
};

/// The budget when the sampling planner would start at `now_s`: with a seed path it gets
/// sampling_time_fraction of the limit, and it always leaves simplify_time_fraction of the limit
/// before the deadline for simplifying its path.
PathBudget SplitPathBudget(const PathOptions& options, bool has_seed, double now_s);

/// Planner "ompl". `grid_path`: the exact grid path's waypoints from start to goal (collision-free
/// for the robot radius); used as the seed when options.seed_with_grid_path and not reeds_shepp.
/// `t0`: when PlanPath started (the budget counts from there).
PathResult PlanOmpl(const OccupancyGrid& grid, const Vector2& start, const Vector2& goal,
                    const std::vector<Vector2>& grid_path, double grid_length_m,
                    const PathOptions& options, Clock::time_point t0);

/// Sum of the segment lengths.
double PolylineLength(const std::vector<Vector2>& waypoints);

}  // namespace spatialcot::solvers::internal
