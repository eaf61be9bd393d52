#include "objectnav/acting.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace spatialcot::planner::objectnav {
namespace {

Vector2 Heading(const sim::HouseAgentPose& pose) {
  return Vector2(std::cos(pose.yaw_rad), std::sin(pose.yaw_rad));
}

// Distance from a point to a closed axis-aligned square cell.
double DistanceToCell(const solvers::OccupancyGrid& map, const solvers::GridCell& c,
                      const Vector2& p) {
  const double res = map.resolution_m;
  const Vector2 lo = map.origin_m + Vector2(c.col * res, c.row * res);
  const Vector2 hi = lo + Vector2(res, res);
  const double dx = std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()});
  const double dy = std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()});
  return std::hypot(dx, dy);
}

}  // namespace

void MotionOptions::Validate() const {
  if (!(heading_tolerance_rad > 0.0) || heading_tolerance_rad > std::numbers::pi)
    throw std::invalid_argument("MotionOptions: heading_tolerance_rad must be in (0, pi]");
  if (!(waypoint_reach_m > 0.0)) throw std::invalid_argument("MotionOptions: waypoint_reach_m must be > 0");
  if (!(subgoal_reach_m > 0.0)) throw std::invalid_argument("MotionOptions: subgoal_reach_m must be > 0");
  if (!(robot_radius_m >= 0.0) || !(safety_margin_m >= 0.0))
    throw std::invalid_argument("MotionOptions: robot_radius_m and safety_margin_m must be >= 0");
  if (!(forward_step_m > 0.0)) throw std::invalid_argument("MotionOptions: forward_step_m must be > 0");
  if (!(turn_step_rad > 0.0) || turn_step_rad > std::numbers::pi)
    throw std::invalid_argument("MotionOptions: turn_step_rad must be in (0, pi]");
  if (detour_turns < 0 || !(detour_min_progress_m > 0.0))
    throw std::invalid_argument(
        "MotionOptions: detour_turns must be >= 0 and detour_min_progress_m > 0");
}

double PolylineLength(const std::vector<Vector2>& points) {
  double length = 0.0;
  for (size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}

std::optional<sim::HouseAction> TurnTowards(const sim::HouseAgentPose& pose, const Vector2& p_F,
                                            double tolerance_rad) {
  const Vector2 d = p_F - pose.p_F;
  if (d.norm() < 1e-9) return std::nullopt;
  const double error = WrapAngle(std::atan2(d.y(), d.x()) - pose.yaw_rad);
  if (std::abs(error) <= tolerance_rad) return std::nullopt;
  return error > 0.0 ? sim::HouseAction::kTurnLeft : sim::HouseAction::kTurnRight;
}

bool SegmentKeepsClearance(const solvers::OccupancyGrid& map, const Vector2& a, const Vector2& b,
                           const MotionOptions& options) {
  const double clearance = options.clearance_m();
  const double res = map.resolution_m;
  const solvers::GridCell ca = map.CellAt(a.cwiseMin(b) - Vector2::Constant(clearance + res));
  const solvers::GridCell cb = map.CellAt(a.cwiseMax(b) + Vector2::Constant(clearance + res));
  const int samples = std::max(2, static_cast<int>(std::ceil((b - a).norm() / 0.01)) + 1);
  // A robot already within the clearance of something (a wall seen late, the map's squares
  // reaching past an obstacle's edge) may move as long as it comes no nearer to anything than
  // it is to the nearest blocked cell now: along a wall, or away from it.
  double nearest_now = std::numeric_limits<double>::infinity();
  for (int row = ca.row; row <= cb.row; ++row) {
    for (int col = ca.col; col <= cb.col; ++col) {
      if (map.IsBlocked({col, row})) nearest_now = std::min(nearest_now, DistanceToCell(map, {col, row}, a));
    }
  }
  const double required = std::min(clearance, nearest_now - 1e-9);
  for (int row = ca.row; row <= cb.row; ++row) {
    for (int col = ca.col; col <= cb.col; ++col) {
      const solvers::GridCell c{col, row};
      if (!map.IsBlocked(c)) continue;
      for (int s = 1; s < samples; ++s) {
        const Vector2 p = a + (b - a) * (static_cast<double>(s) / (samples - 1));
        if (DistanceToCell(map, c, p) < required) return false;
      }
    }
  }
  return true;
}

bool ForwardMoveIsSafe(const sim::HouseAgentPose& pose, const solvers::OccupancyGrid& map,
                       const MotionOptions& options) {
  return SegmentKeepsClearance(map, pose.p_F, pose.p_F + options.forward_step_m * Heading(pose),
                               options);
}

std::optional<int> DetourTurns(const sim::HouseAgentPose& pose, const Vector2& target_F,
                               const solvers::OccupancyGrid& map, const MotionOptions& options) {
  const double now = (target_F - pose.p_F).norm();
  std::optional<int> best;
  double best_left = now - options.detour_min_progress_m;
  for (int turns = 1; turns <= options.detour_turns; ++turns) {
    for (const int k : {turns, -turns}) {
      sim::HouseAgentPose turned = pose;
      turned.yaw_rad += k * options.turn_step_rad;
      const Vector2 end = turned.p_F + options.forward_step_m * Heading(turned);
      const double left = (target_F - end).norm();
      if (left < best_left - 1e-9 && ForwardMoveIsSafe(turned, map, options)) {
        best_left = left;
        best = k;
      }
    }
  }
  return best;
}

std::optional<sim::HouseAction> NextActionAlong(const sim::HouseAgentPose& pose,
                                                const std::vector<Vector2>& waypoints,
                                                size_t& next_waypoint,
                                                const solvers::OccupancyGrid& map,
                                                const MotionOptions& options, bool& blocked) {
  blocked = false;
  while (next_waypoint < waypoints.size() &&
         (waypoints[next_waypoint] - pose.p_F).norm() <=
             (next_waypoint + 1 == waypoints.size() ? options.subgoal_reach_m
                                                    : options.waypoint_reach_m)) {
    ++next_waypoint;
  }
  if (next_waypoint >= waypoints.size()) return std::nullopt;
  const Vector2& target = waypoints[next_waypoint];
  if (auto turn = TurnTowards(pose, target, options.heading_tolerance_rad)) return turn;
  if (!ForwardMoveIsSafe(pose, map, options)) {
    blocked = true;
    return std::nullopt;
  }
  return sim::HouseAction::kMoveForward;
}

std::optional<Vector2> EscapePoint(const solvers::OccupancyGrid& map,
                                   const solvers::OccupancyGrid& inflated, const Vector2& start_F,
                                   const MotionOptions& options) {
  auto clear_at = [&](const Vector2& q) {
    return solvers::SegmentIsFree(map, q, q, options.planning_clearance_m()) &&
           inflated.IsFree(inflated.CellAt(q));
  };
  if (clear_at(start_F)) return start_F;
  const double res = map.resolution_m;
  const int r = static_cast<int>(std::ceil(options.escape_radius_m / res));
  std::optional<Vector2> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (int dr = -r; dr <= r; ++dr) {
    for (int dc = -r; dc <= r; ++dc) {
      const Vector2 q = start_F + res * Vector2(dc, dr);
      const double d = (q - start_F).norm();
      if (d < best_d && d <= options.escape_radius_m && clear_at(q) &&
          SegmentKeepsClearance(map, start_F, q, options)) {
        best_d = d;
        best = q;
      }
    }
  }
  return best;
}

solvers::OccupancyGrid ClearanceGrid(const solvers::OccupancyGrid& map, const Vector2& robot_F,
                                     const MotionOptions& options) {
  solvers::OccupancyGrid grid = map.Inflated(options.planning_clearance_m());
  const double r = options.robot_radius_m;
  const solvers::GridCell lo = grid.CellAt(robot_F - Vector2::Constant(r));
  const solvers::GridCell hi = grid.CellAt(robot_F + Vector2::Constant(r));
  for (int row = lo.row; row <= hi.row; ++row) {
    for (int col = lo.col; col <= hi.col; ++col) {
      const solvers::GridCell c{col, row};
      if (grid.InBounds(c) && (grid.CellCenter(c) - robot_F).norm() <= r) grid.SetBlocked(c, false);
    }
  }
  // A robot that stands closer to something than the planning clearance gets out along the
  // straight way to its escape point.
  if (const auto escape = EscapePoint(map, map.Inflated(options.planning_clearance_m()), robot_F,
                                      options)) {
    const double length = (*escape - robot_F).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(length / (0.5 * grid.resolution_m))));
    for (int i = 0; i <= n; ++i) {
      const solvers::GridCell c = grid.CellAt(robot_F + (*escape - robot_F) * (double(i) / n));
      if (grid.InBounds(c)) grid.SetBlocked(c, false);
    }
  }
  return grid;
}

std::optional<Vector2> NearestReachable(const solvers::OccupancyGrid& map, const Vector2& start_F,
                                        const Vector2& p_F, const std::vector<Vector2>& candidates_F,
                                        const MotionOptions& options) {
  const solvers::OccupancyGrid grid = ClearanceGrid(map, start_F, options);
  const solvers::GridCell start = grid.CellAt(start_F);
  if (!grid.InBounds(start)) return std::nullopt;
  const solvers::GridDistanceField field(grid, {start});
  std::optional<Vector2> best;
  double best_gap = std::numeric_limits<double>::infinity();
  for (const Vector2& q : candidates_F) {
    const solvers::GridCell c = grid.CellAt(q);
    if (!grid.InBounds(c) || !field.Reachable(c)) continue;
    const double gap = (q - p_F).norm();
    if (gap < best_gap) {
      best_gap = gap;
      best = grid.CellCenter(c);
    }
  }
  return best;
}

}  // namespace spatialcot::planner::objectnav
