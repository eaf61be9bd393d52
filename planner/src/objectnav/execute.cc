// Executing a subgoal: the geometric layer (snap to reachable floor in view, OMPL path on the
// robot's map, checked moves, replanning) or, with the layer off, the paper's straight walk.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "objectnav/episode.h"
#include "spatialcot/core/words.h"

namespace spatialcot::planner::objectnav {
namespace {

std::string Metres(double m) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f m", m);
  return buf;
}

}  // namespace

solvers::OccupancyGrid NavEpisode::MapGrid(bool unknown_blocks) const {
  solvers::OccupancyGrid grid = solvers::OccupancyGrid::Empty(
      map_.width(), map_.height(), map_.resolution_m(), map_.origin_W());
  const std::vector<uint8_t>& cells = map_.cells();
  for (size_t i = 0; i < cells.size(); ++i) {
    const auto state = static_cast<scenegraph::MapCell>(cells[i]);
    grid.occupied[i] = state == scenegraph::MapCell::kOccupied ||
                       (unknown_blocks && state == scenegraph::MapCell::kUnknown);
  }
  return grid;
}

solvers::OccupancyGrid NavEpisode::PlanningGrid() const {
  return MapGrid(options_.unknown_blocks && options_.policy != NavPolicy::kOracle);
}

std::vector<Vector2> NavEpisode::PlanOnMap(const Vector2& p_F, std::string& how) {
  std::vector<Vector2> path = PlanOnMap(p_F, how, motion_);
  if (!path.empty()) return path;
  // Where the robot has walked with the checked moves' clearance but cannot plan with the
  // wider planning one (between furniture), plan with the moves' clearance.
  MotionOptions tight = motion_;
  tight.planning_margin_m = tight.safety_margin_m;
  std::string tight_how;
  path = PlanOnMap(p_F, tight_how, tight);
  if (!path.empty()) how = tight_how + " (tight)";
  return path;
}

std::vector<Vector2> NavEpisode::PlanOnMap(const Vector2& p_F, std::string& how,
                                           const MotionOptions& motion) {
  const auto t0 = std::chrono::steady_clock::now();
  const solvers::OccupancyGrid grid = PlanningGrid();
  solvers::PathOptions path;
  path.planner = "ompl";
  path.robot_radius_m = motion.planning_clearance_m();
  path.time_limit_s = options_.path_time_limit_s;
  // The grid path shortened by OMPL's simplifier alone: deterministic (BIT*'s share depends on
  // the wall clock) and within 1 % of it on indoor maps (docs/bench-solvers.md).
  path.sampling_time_fraction = 0.0;
  path.seed = options_.seed + static_cast<uint64_t>(agent_.steps());
  Vector2 start = estimate_.p_F;
  std::vector<Vector2> prefix;
  // PlanPath checks reachability on the grid inflated by the clearance (cells whose squares
  // come that close to a blocked one), stricter than its point test: plan from the escape
  // point when the robot stands too close to something.
  const std::optional<Vector2> escape =
      EscapePoint(grid, grid.Inflated(path.robot_radius_m), start, motion);
  if (!escape) {
    how = "unreachable: the robot is hemmed in on its map";
    record_.time.planning_ms +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return {};
  }
  if (*escape != start) {
    prefix.push_back(start);
    start = *escape;
  }
  const solvers::PathResult r = solvers::PlanPath(grid, start, p_F, path);
  record_.time.planning_ms +=
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!r.solved()) {
    how = "unreachable: " + solvers::PathStatusName(r.status) + " (" + r.message + ")";
    return {};
  }
  std::vector<Vector2> waypoints = prefix;
  waypoints.insert(waypoints.end(), r.waypoints.begin(), r.waypoints.end());
  how = "ompl " + Metres(PolylineLength(waypoints));
  return waypoints;
}

FollowOutcome NavEpisode::Follow(const std::vector<Vector2>& path, int budget, int& actions) {
  size_t next = 1;
  bool peeked = false;
  while (actions < budget) {
    if (!BudgetLeft()) return FollowOutcome::kEpisodeOver;
    const solvers::OccupancyGrid grid = PlanningGrid();
    const solvers::OccupancyGrid moves = MapGrid(options_.unknown_blocks_moves);
    // What the robot sees while it moves may block the rest of the path: replan then.
    for (size_t k = std::max<size_t>(next, 1); k < path.size(); ++k) {
      const Vector2 a = k == next ? estimate_.p_F : path[k - 1];
      if (k != next && !solvers::SegmentIsFree(grid, a, path[k], motion_.robot_radius_m)) {
        return FollowOutcome::kBlocked;
      }
    }
    bool blocked = false;
    const std::optional<sim::HouseAction> action =
        NextActionAlong(estimate_, path, next, moves, motion_, blocked);
    if (blocked) {
      // Refused for floor not seen yet (just ahead and beside the robot, under the camera's
      // view): look down at it once, then up again, and check again.
      if (!peeked && ForwardMoveIsSafe(estimate_, MapGrid(false), motion_)) {
        peeked = true;
        if (!Act(sim::HouseAction::kLookDown) || !Act(sim::HouseAction::kLookUp)) {
          return FollowOutcome::kEpisodeOver;
        }
        actions += 2;
        continue;
      }
      ++record_.refused_moves;
      return FollowOutcome::kBlocked;
    }
    if (!action) return FollowOutcome::kReached;
    if (!Act(*action)) return FollowOutcome::kEpisodeOver;
    if (*action == sim::HouseAction::kMoveForward) peeked = false;
    ++actions;
  }
  return FollowOutcome::kBudget;
}

void NavEpisode::Turn(sim::HouseAction turn, int times, NavStepRecord& step) {
  for (int i = 0; i < times; ++i) {
    if (!Act(turn)) {
      step.outcome = "episode over";
      return;
    }
  }
  step.outcome = "turned";
}

void NavEpisode::ExecuteSubgoal(const Subgoal& subgoal, NavStepRecord& step) {
  switch (subgoal.kind) {
    case Subgoal::Kind::kTurnLeft: return Turn(sim::HouseAction::kTurnLeft, 3, step);
    case Subgoal::Kind::kTurnRight: return Turn(sim::HouseAction::kTurnRight, 3, step);
    case Subgoal::Kind::kLookAround: return Turn(sim::HouseAction::kTurnLeft, 12, step);
    case Subgoal::Kind::kNone: return Turn(sim::HouseAction::kTurnLeft, 3, step);
    case Subgoal::Kind::kPoint: break;
  }
  if (!subgoal.floor_F) return Turn(sim::HouseAction::kTurnLeft, 3, step);
  if (!options_.geometric_layer) return WalkStraight(*subgoal.floor_F, step);
  // Snap: the subgoal must be reachable floor seen in this view.
  const solvers::OccupancyGrid grid = PlanningGrid();
  Vector2 goal = *subgoal.floor_F;
  const bool free_here = solvers::SegmentIsFree(grid, goal, goal, motion_.planning_clearance_m());
  std::vector<Vector2> path;
  std::string how;
  if (free_here) path = PlanOnMap(goal, how);
  if (path.empty()) {
    std::optional<Vector2> snapped =
        NearestReachable(grid, estimate_.p_F, goal, view_->floor_xy_W, motion_);
    if (!snapped) {
      MotionOptions tight = motion_;
      tight.planning_margin_m = tight.safety_margin_m;
      snapped = NearestReachable(grid, estimate_.p_F, goal, view_->floor_xy_W, tight);
    }
    if (!snapped) {
      step.planning = free_here ? how : "unreachable: no reachable floor in view";
      return Turn(sim::HouseAction::kTurnLeft, 3, step);
    }
    goal = *snapped;
    step.snapped = true;
    ++record_.snapped_subgoals;
    path = PlanOnMap(goal, how);
  }
  step.subgoal_F = goal;
  RecordDistanceGain(goal, step);
  visited_subgoals_F_.push_back(goal);
  step.planning = how;
  step.path_F = path;
  if (path.empty()) return Turn(sim::HouseAction::kTurnLeft, 3, step);
  int actions = 0;
  for (int replan = 0;; ++replan) {
    const FollowOutcome outcome = Follow(path, options_.max_actions_per_subgoal, actions);
    if (outcome == FollowOutcome::kReached) {
      step.outcome = "reached";
      return;
    }
    if (outcome == FollowOutcome::kEpisodeOver) {
      step.outcome = "episode over";
      return;
    }
    if (outcome == FollowOutcome::kBudget) {
      step.outcome = "budget";
      return;
    }
    // Blocked: the map changed under the path; the target may now be in view.
    if (replan >= options_.max_replans || RecognizedTarget()) {
      step.outcome = "blocked";
      return;
    }
    path = PlanOnMap(goal, how);
    if (path.empty()) {
      step.outcome = "blocked";
      return;
    }
  }
}

void NavEpisode::WalkStraight(const Vector2& p_F, NavStepRecord& step) {
  step.subgoal_F = p_F;
  step.planning = "straight line";
  RecordDistanceGain(p_F, step);
  int actions = 0;
  while (actions < options_.max_actions_per_subgoal && BudgetLeft()) {
    if ((p_F - estimate_.p_F).norm() <= motion_.subgoal_reach_m) {
      step.outcome = "reached";
      return;
    }
    const auto turn = TurnTowards(estimate_, p_F, motion_.heading_tolerance_rad);
    const int collisions_before = agent_.collisions();
    if (!Act(turn.value_or(sim::HouseAction::kMoveForward))) break;
    ++actions;
    if (agent_.collisions() > collisions_before) {
      step.outcome = "collided";
      return;
    }
  }
  step.outcome = BudgetLeft() ? "budget" : "episode over";
}

void NavEpisode::RecordDistanceGain(const Vector2& executed_F, NavStepRecord& step) {
  if (!observation_) return;
  const std::optional<DistanceGainStep> dg =
      MeasureDistanceGain(world_.map, truth_field_, *observation_, executed_F, dg_grid_);
  if (!dg) return;
  step.distance_gain_m = dg->gain_m();
  step.dg_candidates = dg->candidates;
}

bool NavEpisode::GoToTargetAndStop(const scenegraph::MapObject& target, NavStepRecord& step) {
  const solvers::OccupancyGrid grid = PlanningGrid();
  const solvers::OccupancyGrid clear = ClearanceGrid(grid, estimate_.p_F, motion_);
  const solvers::GridDistanceField from_robot(clear, {clear.CellAt(estimate_.p_F)});
  // The reachable free cell within the approach distance of the target's seen footprint that is
  // nearest the robot by path.
  const Vector2 lo = target.bbox_min_W.head<2>(), hi = target.bbox_max_W.head<2>();
  const double reach = options_.approach_distance_m;
  const solvers::GridCell c0 = clear.CellAt(lo - Vector2::Constant(reach));
  const solvers::GridCell c1 = clear.CellAt(hi + Vector2::Constant(reach));
  std::optional<Vector2> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (int row = c0.row; row <= c1.row; ++row) {
    for (int col = c0.col; col <= c1.col; ++col) {
      const solvers::GridCell c{col, row};
      if (!clear.InBounds(c) || !from_robot.Reachable(c)) continue;
      const Vector2 p = clear.CellCenter(c);
      const Vector2 nearest = p.cwiseMax(lo).cwiseMin(hi);
      if ((p - nearest).norm() > reach) continue;
      if (from_robot.Distance(c) < best_d) {
        best_d = from_robot.Distance(c);
        best = p;
      }
    }
  }
  if (!best) {
    step.planning = "unreachable: no free place within " + Metres(reach) + " of the " +
                    TargetWords() + " on the map";
    return false;
  }
  step.subgoal_F = *best;
  std::string how;
  std::vector<Vector2> path = (*best - estimate_.p_F).norm() <= motion_.subgoal_reach_m
                                  ? std::vector<Vector2>{estimate_.p_F, *best}
                                  : PlanOnMap(*best, how);
  step.planning = how.empty() ? "already there" : how;
  step.path_F = path;
  if (path.empty()) return false;
  int actions = 0;
  for (int replan = 0; replan <= options_.max_replans; ++replan) {
    const FollowOutcome outcome = Follow(path, options_.max_actions_per_subgoal, actions);
    if (outcome == FollowOutcome::kEpisodeOver) return true;
    if (outcome == FollowOutcome::kReached) break;
    if (outcome == FollowOutcome::kBudget) return false;
    path = PlanOnMap(*best, how);
    if (path.empty()) return false;
  }
  if ((*best - estimate_.p_F).norm() > motion_.subgoal_reach_m + 0.05) return false;
  // Face the target, level the camera, stop.
  const Vector2 centre = target.p_W.head<2>();
  for (int i = 0; i < 12; ++i) {
    const auto turn = TurnTowards(estimate_, centre, motion_.heading_tolerance_rad);
    if (!turn) break;
    if (!Act(*turn)) return true;
  }
  // The world judges the last view: the target must be in it. Tilt towards it when the
  // robot's own view does not show it (a tall object above a lowered camera, a low one below
  // a level one).
  const std::string want = NormalizeWords(episode_.target_type);
  auto in_view = [&] {
    for (const scenegraph::ViewObject& o : view_->objects) {
      if (NormalizeWords(o.category) == want) return true;
    }
    return false;
  };
  const double target_height = 0.5 * (target.bbox_min_W.z() + target.bbox_max_W.z());
  const sim::HouseAction tilt = target_height > options_.render.camera.height_m
                                    ? sim::HouseAction::kLookUp
                                    : sim::HouseAction::kLookDown;
  for (int i = 0; i < 3 && !in_view(); ++i) {
    const double before = agent_.pose().tilt_rad;
    if (!Act(tilt)) return true;
    if (agent_.pose().tilt_rad == before) break;
  }
  Act(sim::HouseAction::kStop);
  step.outcome = "stopped at the target";
  return true;
}

}  // namespace spatialcot::planner::objectnav
