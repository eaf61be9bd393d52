// Executing a subgoal: the geometric layer (snap to reachable floor in view, OMPL path on the
// robot's map, checked moves, replanning) or, with the layer off, the paper's straight walk.
#include <algorithm>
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

solvers::OccupancyGrid NavEpisode::MapGrid(bool unknown_blocks, bool ever_occupied_blocks) const {
  solvers::OccupancyGrid grid = solvers::OccupancyGrid::Empty(map_.width(), map_.height(),
                                                              map_.resolution_m(), map_.origin_W());
  const std::vector<uint8_t>& cells = map_.cells();
  const std::vector<uint16_t>& seen_occupied = map_.occupied_views();
  for (size_t i = 0; i < cells.size(); ++i) {
    const auto state = static_cast<scenegraph::MapCell>(cells[i]);
    grid.occupied[i] = state == scenegraph::MapCell::kOccupied ||
                       (unknown_blocks && state == scenegraph::MapCell::kUnknown) ||
                       (ever_occupied_blocks && seen_occupied[i] > 0);
  }
  return grid;
}

solvers::OccupancyGrid NavEpisode::MovesGrid() const {
  return MapGrid(options_.unknown_blocks_moves, options_.moves_avoid_any_obstacle_seen);
}

solvers::OccupancyGrid NavEpisode::PlanningGrid() const {
  return MapGrid(options_.unknown_blocks && options_.policy != NavPolicy::kOracle);
}

std::vector<Vector2> NavEpisode::PlanOnMap(const Vector2& p_F, std::string& how) {
  std::vector<Vector2> path = PlanOnMap(p_F, how, motion_);
  if (!path.empty()) return path;
  // Where the robot has walked with the checked moves' clearance but cannot plan with the
  // wider planning one (between furniture), plan with the moves' clearance.
  std::string tight_how;
  path = PlanOnMap(p_F, tight_how, motion_.Tight());
  if (!path.empty()) how = tight_how + " (tight)";
  return path;
}

std::vector<Vector2> NavEpisode::PlanOnMap(const Vector2& p_F, std::string& how,
                                           const MotionOptions& motion) {
  const auto t0 = std::chrono::steady_clock::now();
  const solvers::OccupancyGrid grid = PlanningGrid();
  solvers::PathOptions path;
  path.planner = solvers::PathPlanner::kOmpl;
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
    const solvers::OccupancyGrid moves = MovesGrid();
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
      // Refused, perhaps for floor not seen yet (just ahead and beside the robot, under the
      // camera's view; the floor of a doorway while its frame is near too): look down at it
      // once, then up again, and check again.
      if (!peeked) {
        peeked = true;
        if (!Act(sim::HouseAction::kLookDown) || !Act(sim::HouseAction::kLookUp)) {
          return FollowOutcome::kEpisodeOver;
        }
        actions += 2;
        continue;
      }
      // Another heading near the path whose move is safe and makes progress: one move along it.
      if (const std::optional<int> k = DetourTurns(estimate_, path[next], moves, motion_)) {
        const sim::HouseAction turn =
            *k > 0 ? sim::HouseAction::kTurnLeft : sim::HouseAction::kTurnRight;
        bool over = false;
        for (int i = 0; i < std::abs(*k) && !over; ++i) over = !Act(turn);
        actions += std::abs(*k);
        if (over) return FollowOutcome::kEpisodeOver;
        // The turn showed more of the map: check the move again on it.
        if (ForwardMoveIsSafe(estimate_, MovesGrid(), motion_)) {
          if (!Act(sim::HouseAction::kMoveForward)) return FollowOutcome::kEpisodeOver;
          ++actions;
          peeked = false;
          ++record_.detour_moves;
          continue;
        }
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

void NavEpisode::LookAround(NavStepRecord& step) {
  // Level during the turn: at the walking tilt the image's top is 1.7 degrees above the
  // horizon, so what stands at the camera's height or above (on counters and tables, a
  // television) is out of it.
  const int up = options_.look_around_level ? options_.look_down_steps : 0;
  for (int i = 0; i < up; ++i) {
    if (!Act(sim::HouseAction::kLookUp)) {
      step.outcome = "episode over";
      return;
    }
  }
  Turn(sim::HouseAction::kTurnLeft, 12, step);
  look_arounds_.emplace_back(map_.RegionLabelAt(estimate_.p_F), estimate_.p_F);
  for (int i = 0; i < up && step.outcome != "episode over"; ++i) {
    if (!Act(sim::HouseAction::kLookDown)) step.outcome = "episode over";
  }
}

std::optional<Vector2> NavEpisode::SnapToReachable(const solvers::OccupancyGrid& grid,
                                                   const Vector2& goal) const {
  const MotionOptions tight_options = motion_.Tight();
  const MotionOptions* const wide = &motion_;
  const MotionOptions* const tight = &tight_options;
  // The floor of this view, with the planning clearance, then the moves' clearance.
  for (const MotionOptions* m : {wide, tight}) {
    if (auto p = NearestReachable(grid, estimate_.p_F, goal, view_->floor_xy_W, *m)) return p;
  }
  // No floor in view is reachable (a strip between a bed and a wall): the floor the map has
  // seen near the point.
  std::vector<Vector2> seen_floor;
  const double r = options_.snap_map_radius_m;
  const solvers::GridCell lo = grid.CellAt(goal - Vector2::Constant(r));
  const solvers::GridCell hi = grid.CellAt(goal + Vector2::Constant(r));
  for (int row = lo.row; row <= hi.row; ++row) {
    for (int col = lo.col; col <= hi.col; ++col) {
      const solvers::GridCell c{col, row};
      const Vector2 p = grid.CellCenter(c);
      if (!grid.InBounds(c) || (p - goal).norm() > r) continue;
      if (map_.At(p) == scenegraph::MapCell::kFree) seen_floor.push_back(p);
    }
  }
  for (const MotionOptions* m : {wide, tight}) {
    if (auto p = NearestReachable(grid, estimate_.p_F, goal, seen_floor, *m)) return p;
  }
  return std::nullopt;
}

void NavEpisode::ExecuteSubgoal(const Subgoal& subgoal, NavStepRecord& step) {
  switch (subgoal.kind) {
    case Subgoal::Kind::kTurnLeft:
      return Turn(sim::HouseAction::kTurnLeft, 3, step);
    case Subgoal::Kind::kTurnRight:
      return Turn(sim::HouseAction::kTurnRight, 3, step);
    case Subgoal::Kind::kLookAround:
      return LookAround(step);
    case Subgoal::Kind::kNone:
      return Turn(sim::HouseAction::kTurnLeft, 3, step);
    case Subgoal::Kind::kPoint:
      break;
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
    const std::optional<Vector2> snapped = SnapToReachable(grid, goal);
    if (!snapped) {
      step.planning += free_here ? how : "unreachable: no reachable floor in view or near it";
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
  step.planning += how;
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
  step.planning += "straight line";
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

std::optional<Vector2> NavEpisode::ApproachCell(const scenegraph::MapObject& target) {
  if (std::optional<Vector2> cell = ApproachCell(target, motion_)) return cell;
  // Between furniture where only the moves' clearance fits (as PlanOnMap falls back to).
  return ApproachCell(target, motion_.Tight());
}

std::optional<Vector2> NavEpisode::ApproachCell(const scenegraph::MapObject& target,
                                                const MotionOptions& motion) {
  const solvers::OccupancyGrid grid = PlanningGrid();
  const solvers::OccupancyGrid clear = ClearanceGrid(grid, estimate_.p_F, motion);
  const solvers::GridDistanceField from_robot(clear, {clear.CellAt(estimate_.p_F)});
  // The reachable cell seen free within the approach distance of the target's seen footprint
  // that is nearest the robot by path; one the stop slack nearer first, so that stopping short of
  // it stays within the approach distance.
  const Vector2 lo = target.bbox_min_W.head<2>(), hi = target.bbox_max_W.head<2>();
  const double reach = options_.approach_distance_m;
  const solvers::GridCell c0 = clear.CellAt(lo - Vector2::Constant(reach));
  const solvers::GridCell c1 = clear.CellAt(hi + Vector2::Constant(reach));
  // The target must be in view from where the robot stops: nothing the map holds as occupied
  // between the cell and the nearest point of the footprint (the footprint's own cells aside).
  const solvers::OccupancyGrid occupied = MapGrid(false);
  auto sees_target = [&](const Vector2& p, const Vector2& on_target) {
    const double step_m = 0.5 * occupied.resolution_m;
    const int n = std::max(1, static_cast<int>(std::ceil((on_target - p).norm() / step_m)));
    for (int i = 1; i < n; ++i) {
      const Vector2 q = p + (on_target - p) * (static_cast<double>(i) / n);
      if ((q.array() >= lo.array() - occupied.resolution_m).all() &&
          (q.array() <= hi.array() + occupied.resolution_m).all()) {
        break;  // inside the target's own footprint
      }
      if (occupied.IsBlocked(occupied.CellAt(q))) return false;
    }
    return true;
  };
  auto nearest_within = [&](double within_m, bool line_of_sight, bool seen_free) {
    std::optional<Vector2> best;
    double best_d = std::numeric_limits<double>::infinity();
    for (int row = c0.row; row <= c1.row; ++row) {
      for (int col = c0.col; col <= c1.col; ++col) {
        const solvers::GridCell c{col, row};
        if (!clear.InBounds(c) || !from_robot.Reachable(c)) continue;
        const Vector2 p = clear.CellCenter(c);
        const Vector2 nearest = p.cwiseMax(lo).cwiseMin(hi);
        if ((p - nearest).norm() > within_m) continue;
        // Floor the robot has seen: a cell it only planned through (unknown is free for
        // planning) may lie outside the house, beyond a window the target was seen through.
        if (seen_free && map_.At(p) != scenegraph::MapCell::kFree) continue;
        if (std::any_of(failed_approaches_F_.begin(), failed_approaches_F_.end(),
                        [&](const Vector2& q) {
                          return (q - p).norm() < options_.approach_retry_exclusion_m;
                        })) {
          continue;
        }
        if (line_of_sight && !sees_target(p, nearest)) continue;
        if (from_robot.Distance(c) < best_d) {
          best_d = from_robot.Distance(c);
          best = p;
        }
      }
    }
    return best;
  };
  // Preferred: seen free, seeing the target, and the stop slack nearer; then fewer of these;
  // last a cell not seen yet (in front of a counter seen from afar), where the moves' checks
  // see the floor on the way.
  std::optional<Vector2> best = nearest_within(reach - options_.approach_stop_slack_m, true, true);
  if (!best) best = nearest_within(reach, true, true);
  if (!best) best = nearest_within(reach - options_.approach_stop_slack_m, false, true);
  if (!best) best = nearest_within(reach, false, true);
  if (!best) best = nearest_within(reach, false, false);
  return best;
}

bool NavEpisode::GoToTargetAndStop(const scenegraph::MapObject& target, NavStepRecord& step) {
  const std::optional<Vector2> best = ApproachCell(target);
  const double reach = options_.approach_distance_m;
  if (!best) {
    // Set aside for a while: the reasoner explores on (another instance, or this one from
    // another side once the map shows more).
    unreachable_targets_.emplace_back(target.p_W.head<2>(), static_cast<int>(record_.log.size()));
    step.planning = "unreachable: no free place within " + Metres(reach) + " of the " +
                    TargetWords() + " on the map";
    step.outcome = "approach: set aside";
    return false;
  }
  step.subgoal_F = *best;
  // The approach cell is this step's executed subgoal: its Distance Gain counts like any other
  // step's (the paper's model points at the target it sees; here the planner picks the cell),
  // and the record also keeps the mean without these steps (distance_gain_chosen_m).
  RecordDistanceGain(*best, step);
  step.approach = true;
  // Wherever this attempt ends short of stopping, the cell is not tried again.
  failed_approaches_F_.push_back(*best);
  std::string how;
  std::vector<Vector2> path = (*best - estimate_.p_F).norm() <= motion_.subgoal_reach_m
                                  ? std::vector<Vector2>{estimate_.p_F, *best}
                                  : PlanOnMap(*best, how);
  step.planning = how.empty() ? "already there" : how;
  step.path_F = path;
  if (path.empty()) {
    step.outcome = "approach: no path";
    return false;
  }
  int actions = 0;
  for (int replan = 0; replan <= options_.max_replans; ++replan) {
    const FollowOutcome outcome = Follow(path, options_.max_actions_per_subgoal, actions);
    if (outcome == FollowOutcome::kEpisodeOver) return true;
    if (outcome == FollowOutcome::kReached) break;
    if (outcome == FollowOutcome::kBudget) {
      step.outcome = "approach: budget";
      return false;
    }
    path = PlanOnMap(*best, how);
    if (path.empty()) {
      step.outcome = "approach: blocked";
      return false;
    }
  }
  if ((*best - estimate_.p_F).norm() > motion_.subgoal_reach_m + 0.05) {
    step.outcome = "approach: blocked";
    return false;
  }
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
  if (!in_view()) {
    // Not from here (a television on the far side of the wall it was seen through): back to
    // the walking tilt; the next attempt takes another cell.
    step.planning += "; the " + TargetWords() + " is not in view from there";
    step.outcome = "approach: not in view";
    return !RestoreWalkingTilt();  // true: the episode ended
  }
  failed_approaches_F_.pop_back();
  Act(sim::HouseAction::kStop);
  step.outcome = "stopped at the target";
  return true;
}

}  // namespace spatialcot::planner::objectnav
