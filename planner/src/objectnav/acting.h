// Acting for object-goal navigation: from a subgoal on the floor to the agent's discrete
// actions. Paths are planned on the robot's own map (never the house's ground truth) and
// followed by turning towards the next waypoint and moving forward; every forward move is
// checked against the map before it is taken. Private to the planner.
#pragma once

#include <algorithm>
#include <optional>
#include <vector>

#include "spatialcot/core/geometry.h"
#include "spatialcot/sim/house_agent.h"
#include "spatialcot/solvers/navigation.h"

namespace spatialcot::planner::objectnav {

struct MotionOptions {
  /// The agent turns until the next waypoint lies within this of its heading. Half the 30 degree
  /// turn step (plus a hair), so a turn can always bring the error inside it.
  double heading_tolerance_rad = 15.5 * 3.14159265358979323846 / 180.0;
  /// A waypoint is passed when the agent is this close to it (half a forward step: closer
  /// cannot be guaranteed with 0.25 m steps).
  double waypoint_reach_m = 0.13;
  /// A subgoal is reached when the agent is this close to it.
  double subgoal_reach_m = 0.2;
  /// The robot's radius and the margin the map keeps beyond it: the map's cells are 5 cm and a
  /// cell seen free may hide the edge of an obstacle up to a cell away.
  double robot_radius_m = 0.18;
  double safety_margin_m = 0.04;
  /// Paths keep this beyond the radius: more than a checked move needs, because a move goes
  /// along the heading, which a 30 degree turn step leaves up to 15 degrees off the path (6.5
  /// cm sideways over a 0.25 m step).
  double planning_margin_m = 0.10;
  double forward_step_m = 0.25;
  double turn_step_rad = 30.0 * 3.14159265358979323846 / 180.0;
  /// Where the forward move along the heading is refused (a door jamb, unseen floor beside the
  /// robot that the move would come nearer to), a heading up to this many turn steps either side
  /// whose checked move brings the robot at least detour_min_progress_m nearer the waypoint is
  /// taken for one move instead: the heading the turn step leaves is up to 15 degrees off the
  /// path, and the path keeps its clearance only along its own line.
  int detour_turns = 2;
  double detour_min_progress_m = 0.05;
  /// A robot nearer to something than the planning clearance plans from the nearest point
  /// within this that keeps it, reached by a checked straight move.
  double escape_radius_m = 0.5;
  void Validate() const;
  /// What a checked move keeps from blocked cells.
  double clearance_m() const { return robot_radius_m + safety_margin_m; }
  /// These options with paths keeping only the moves' clearance (between furniture, where the
  /// wider planning clearance finds no way).
  MotionOptions Tight() const {
    MotionOptions tight = *this;
    tight.planning_margin_m = tight.safety_margin_m;
    return tight;
  }
  /// What planned paths and subgoals keep.
  double planning_clearance_m() const { return robot_radius_m + std::max(planning_margin_m, safety_margin_m); }
};

/// Why following stopped.
enum class FollowOutcome { kReached, kBlocked, kBudget, kEpisodeOver };

/// The next action that follows `waypoints` (F, metres, the first is where the path started)
/// from `pose`, advancing `next_waypoint` past the waypoints already reached. nullopt when the
/// last waypoint is reached. A forward move whose segment is not free on `map` for the robot's
/// clearance is never returned: kTurnLeft/kTurnRight keep turning towards the waypoint, and
/// when the heading is right but the move is unsafe `blocked` is set and nullopt returned.
std::optional<sim::HouseAction> NextActionAlong(const sim::HouseAgentPose& pose,
                                                const std::vector<Vector2>& waypoints,
                                                size_t& next_waypoint,
                                                const solvers::OccupancyGrid& map,
                                                const MotionOptions& options, bool& blocked);

/// True when moving along a -> b keeps the robot's clearance (radius + margin) from every blocked
/// cell of `map` (cells as closed squares, the segment sampled every centimetre). A robot that
/// is already nearer than the clearance to something at `a` may move as long as it comes no
/// nearer to any blocked cell than it is to the nearest one at `a`.
bool SegmentKeepsClearance(const solvers::OccupancyGrid& map, const Vector2& a, const Vector2& b,
                           const MotionOptions& options);

/// Where the forward move along `pose`'s heading is refused: the number of turn steps (positive
/// left, |k| <= detour_turns, k != 0) to the heading whose checked forward move on `map` ends
/// nearest `target_F`, when that is at least detour_min_progress_m nearer than the robot is
/// now; fewer turns break ties. nullopt when no heading does.
std::optional<int> DetourTurns(const sim::HouseAgentPose& pose, const Vector2& target_F,
                               const solvers::OccupancyGrid& map, const MotionOptions& options);

/// SegmentKeepsClearance for one forward step from `pose`.
bool ForwardMoveIsSafe(const sim::HouseAgentPose& pose, const solvers::OccupancyGrid& map,
                       const MotionOptions& options);

/// The turn (left or right) that brings the heading towards `p_F` fastest; nullopt when the
/// heading is already within the tolerance.
std::optional<sim::HouseAction> TurnTowards(const sim::HouseAgentPose& pose, const Vector2& p_F,
                                            double tolerance_rad);

/// Length of a polyline, metres.
double PolylineLength(const std::vector<Vector2>& points);

/// The free cell of `map` nearest `p_F` among `candidates_F` (points seen as floor in the
/// current view) that the robot can reach from `start_F` (grid distance field on `map`
/// inflated by the clearance); nullopt when none is reachable.
std::optional<Vector2> NearestReachable(const solvers::OccupancyGrid& map, const Vector2& start_F,
                                        const Vector2& p_F, const std::vector<Vector2>& candidates_F,
                                        const MotionOptions& options);

/// Where the robot plans from: `start_F` when it keeps the planning clearance on `map` (and its
/// cell is free on `inflated`, the map inflated by that clearance), else the nearest point
/// within escape_radius_m that does and that a straight SegmentKeepsClearance move reaches;
/// nullopt when there is none (hemmed in).
std::optional<Vector2> EscapePoint(const solvers::OccupancyGrid& map,
                                   const solvers::OccupancyGrid& inflated, const Vector2& start_F,
                                   const MotionOptions& options);

/// `map` with the robot's planning clearance applied (cells whose centre the robot's centre may not
/// occupy), with the cells under the robot's own disc freed (the robot stands there, whatever
/// the map says) and the straight way to its EscapePoint.
solvers::OccupancyGrid ClearanceGrid(const solvers::OccupancyGrid& map, const Vector2& robot_F,
                                     const MotionOptions& options);

}  // namespace spatialcot::planner::objectnav
