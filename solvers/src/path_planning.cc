// PlanPath: the checks, the reachability test on the grid distance field and the grid path; the
// OMPL stages are in path_ompl.cc.
#include <cmath>
#include <stdexcept>

#include "path_internal.h"
#include "spatialcot/solvers/navigation.h"

namespace spatialcot::solvers {
namespace {

bool PointIsFree(const OccupancyGrid& grid, const Vector2& p, double radius) {
  return SegmentIsFree(grid, p, p, radius);
}

PathResult GridPath(const OccupancyGrid& grid, const GridDistanceField& field, const Vector2& start,
                    const Vector2& goal) {
  PathResult r;
  const std::vector<GridCell> cells = field.PathToSource(grid.CellAt(start));
  r.waypoints.push_back(start);
  for (size_t i = 1; i + 1 < cells.size(); ++i) r.waypoints.push_back(grid.CellCenter(cells[i]));
  r.waypoints.push_back(goal);
  r.length_m = field.Distance(grid.CellAt(start));
  r.status = PathStatus::kExactSolution;
  r.method = PathMethod::kGrid;
  r.grid_length_m = r.length_m;
  r.message = "grid shortest path (" + std::to_string(cells.size()) + " cells)";
  return r;
}

}  // namespace

std::string PathMethodName(PathMethod method) {
  switch (method) {
    case PathMethod::kNone:
      return "none";
    case PathMethod::kGrid:
      return "grid";
    case PathMethod::kSampling:
      return "sampling";
    case PathMethod::kSeededGridPath:
      return "seeded_grid_path";
  }
  return "unknown";
}

std::string PathStatusName(PathStatus status) {
  switch (status) {
    case PathStatus::kExactSolution:
      return "exact";
    case PathStatus::kApproximate:
      return "approximate";
    case PathStatus::kUnreachable:
      return "unreachable";
    case PathStatus::kTimeout:
      return "timeout";
    case PathStatus::kInvalidStart:
      return "invalid_start";
    case PathStatus::kInvalidGoal:
      return "invalid_goal";
  }
  return "unknown";
}

std::string PathPlannerName(PathPlanner planner) {
  return planner == PathPlanner::kGrid ? "grid" : "ompl";
}

Result<PathPlanner> ParsePathPlanner(const std::string& name) {
  for (const PathPlanner p : {PathPlanner::kOmpl, PathPlanner::kGrid}) {
    if (PathPlannerName(p) == name) return p;
  }
  return InvalidArgumentError("planner '" + name + "' is unknown (ompl or grid)");
}

void PathOptions::Validate() const {
  if (planner != PathPlanner::kOmpl && planner != PathPlanner::kGrid) {
    throw std::invalid_argument("PathOptions: planner is not a PathPlanner");
  }
  if (!(robot_radius_m >= 0.0) || !std::isfinite(robot_radius_m)) {
    throw std::invalid_argument("PathOptions: robot_radius_m must be finite and >= 0");
  }
  if (reeds_shepp && !(turning_radius_m > 0.0)) {
    throw std::invalid_argument("PathOptions: turning_radius_m must be > 0");
  }
  if (!(time_limit_s > 0.0)) throw std::invalid_argument("PathOptions: time_limit_s must be > 0");
  if (!(cost_threshold_factor >= 1.0) || !std::isfinite(cost_threshold_factor)) {
    throw std::invalid_argument("PathOptions: cost_threshold_factor must be finite and >= 1");
  }
  if (!(sampling_time_fraction >= 0.0 && sampling_time_fraction <= 1.0)) {
    throw std::invalid_argument("PathOptions: sampling_time_fraction must be in [0, 1]");
  }
  if (!(simplify_time_fraction >= 0.0 && simplify_time_fraction < 1.0)) {
    throw std::invalid_argument("PathOptions: simplify_time_fraction must be in [0, 1)");
  }
  if (!(corridor_sample_fraction >= 0.0 && corridor_sample_fraction <= 1.0)) {
    throw std::invalid_argument("PathOptions: corridor_sample_fraction must be in [0, 1]");
  }
  if (corridor_radius_cells < 0) {
    throw std::invalid_argument("PathOptions: corridor_radius_cells must be >= 0");
  }
  if (!(check_resolution_m > 0.0))
    throw std::invalid_argument("PathOptions: check_resolution_m must be > 0");
  if (reeds_shepp && planner == PathPlanner::kGrid) {
    throw std::invalid_argument("PathOptions: reeds_shepp needs planner 'ompl'");
  }
}

PathResult PlanPath(const OccupancyGrid& grid, const Vector2& start, const Vector2& goal,
                    const PathOptions& options) {
  options.Validate();
  const Status gs = grid.Validate();
  if (!gs.ok()) throw std::invalid_argument("PlanPath: " + gs.message());
  const internal::Clock::time_point t0 = internal::Clock::now();
  PathResult result;
  auto finish = [&](PathResult r) {
    r.time_ms = 1e3 * internal::SecondsSince(t0);
    return r;
  };
  const double radius = options.robot_radius_m;
  if (!PointIsFree(grid, start, radius)) {
    result.status = PathStatus::kInvalidStart;
    result.message = "start is in collision (blocked cell or within the robot radius of one)";
    return finish(result);
  }
  if (!PointIsFree(grid, goal, radius)) {
    result.status = PathStatus::kInvalidGoal;
    result.message = "goal is in collision (blocked cell or within the robot radius of one)";
    return finish(result);
  }
  // Reachability on the grid inflated by the radius (a conservative test for radius > 0: a
  // disconnected inflated grid can still be connected in the continuous plane only through gaps
  // narrower than a cell, which the planner would not find reliably either).
  const OccupancyGrid inflated = grid.Inflated(radius);
  const GridCell gc = grid.CellAt(goal), sc = grid.CellAt(start);
  const GridDistanceField field(inflated, {gc});
  if (!field.Reachable(sc)) {
    result.status = PathStatus::kUnreachable;
    result.message = "goal not reachable from start on the 8-connected grid (robot radius " +
                     std::to_string(radius) + " m)";
    return finish(result);
  }
  if (options.planner == PathPlanner::kGrid) return finish(GridPath(inflated, field, start, goal));

  const double grid_length = field.Distance(sc) + (start - grid.CellCenter(sc)).norm() +
                             (goal - grid.CellCenter(gc)).norm();
  const PathResult grid_path = GridPath(inflated, field, start, goal);
  PathResult r =
      internal::PlanOmpl(grid, start, goal, grid_path.waypoints, grid_length, options, t0);
  r.grid_length_m = internal::PolylineLength(grid_path.waypoints);
  return finish(r);
}

}  // namespace spatialcot::solvers
