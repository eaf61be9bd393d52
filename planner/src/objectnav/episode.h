// The state of one object-goal episode and its steps (observe, act, go to a subgoal, go to the
// target), shared by the loop's files. Private to the planner.
#pragma once

#include <optional>
#include <random>
#include <string>
#include <vector>

#include "objectnav/acting.h"
#include "spatialcot/planner/objectnav_loop.h"
#include "spatialcot/planner/objectnav_metrics.h"
#include "spatialcot/scenegraph/egocentric.h"
#include "spatialcot/scenegraph/navigation_map.h"
#include "spatialcot/sim/house_agent.h"
#include "spatialcot/solvers/navigation.h"

namespace spatialcot::planner::objectnav {

/// A subgoal the policy chose: a floor point, or a view adjustment.
struct Subgoal {
  enum class Kind { kPoint, kTurnLeft, kTurnRight, kLookAround, kNone };
  Kind kind = Kind::kNone;
  /// kPoint: the image point proposed (when the policy answers in the image) and its floor
  /// point (back-projected, not yet snapped).
  std::optional<Vector2> image_norm;
  std::optional<Vector2> floor_F;
};

class NavEpisode {
 public:
  NavEpisode(const sim::ObjectNavEpisode& episode, const NavWorld& world, vlm::Reasoner* reasoner,
             const NavLoopOptions& options);
  NavEpisodeRecord Run();
  /// Adds a step to the log and tells the observer (NavLoopOptions::observer).
  void LogStep(NavStepRecord step);

  // --- steps (objectnav_loop.cc) ---
  /// Renders the true pose, perceives from the odometry pose and integrates into the map.
  void Observe();
  /// One action in the world (then Observe). False when the budget is spent or the agent
  /// stopped (nothing done).
  bool Act(sim::HouseAction action);
  bool BudgetLeft() const;
  /// The recognized target (a map object of the target's category), nullopt when none.
  std::optional<scenegraph::MapObject> RecognizedTarget() const;
  /// True when p_W is within approach_retry_exclusion_m of a target set aside in the last
  /// unreachable_target_steps steps.
  bool SetAside(const Vector2& p_W) const;
  /// NavLoopOptions::retry_set_aside_when_reachable: a set-aside target the map now shows an
  /// approach cell for is taken up again.
  void ReviewSetAside();
  /// Where to stop for a recognized target: a reachable cell seen free within the approach
  /// distance of its seen footprint, nearest by path (preferring one from which nothing occupied
  /// hides it, and one the stop slack nearer).
  std::optional<Vector2> ApproachCell(const scenegraph::MapObject& target);
  std::optional<Vector2> ApproachCell(const scenegraph::MapObject& target,
                                      const MotionOptions& motion);
  /// Plans to ApproachCell, goes there, faces the target, stops where its own view shows it.
  /// False when it did not stop (exploration continues).
  bool GoToTargetAndStop(const scenegraph::MapObject& target, NavStepRecord& step);

  /// NavPolicy::kOracle at a goal cell: faces the nearest instance, tilts until it shows,
  /// stops (true). False elsewhere.
  bool OracleStopsHere(NavStepRecord& step);

  // --- subgoals (subgoals.cc) ---
  Subgoal ChooseSubgoal(NavStepRecord& step);
  Subgoal AskReasoner(NavStepRecord& step);
  Subgoal RandomPoint();
  Subgoal NearestFrontier();
  Subgoal OracleSubgoal();
  /// The floor point shown at an image point of the current view: the perceived pixel's floor
  /// point when it shows floor, else the ray's meeting with the floor plane (nullopt above the
  /// horizon).
  std::optional<Vector2> BackProject(const Vector2& xy_norm) const;

  // --- executing (execute.cc) ---
  /// The geometric layer: snap, plan on the map, follow with checked moves, replan.
  /// The nearest reachable floor to a subgoal that is not free: in this view, else seen by the
  /// map within snap_map_radius_m; the planning clearance first, then the moves'.
  std::optional<Vector2> SnapToReachable(const solvers::OccupancyGrid& grid,
                                         const Vector2& goal) const;
  void ExecuteSubgoal(const Subgoal& subgoal, NavStepRecord& step);
  /// The paper's setting: turn to the raw floor point and walk straight at it.
  void WalkStraight(const Vector2& p_F, NavStepRecord& step);
  /// Plans on the map from the odometry pose to p_F; empty when no path.
  std::vector<Vector2> PlanOnMap(const Vector2& p_F, std::string& how);
  std::vector<Vector2> PlanOnMap(const Vector2& p_F, std::string& how, const MotionOptions& motion);
  /// Follows `path` with checked moves; the outcome.
  FollowOutcome Follow(const std::vector<Vector2>& path, int budget, int& actions);
  void LookAround(NavStepRecord& step);
  /// Tilts back to the walking tilt; false when the episode ended on the way.
  bool RestoreWalkingTilt();
  void Turn(sim::HouseAction turn, int times, NavStepRecord& step);

  // --- the reasoner's view (view.cc) ---
  vlm::NavigationView BuildNavigationView() const;

  // --- helpers ---
  /// The map as a grid: occupied cells blocked, unknown ones when `unknown_blocks`.
  solvers::OccupancyGrid MapGrid(bool unknown_blocks, bool ever_occupied_blocks = false) const;
  /// The grid paths are planned on (NavLoopOptions::unknown_blocks; the oracle's unknown is
  /// free).
  solvers::OccupancyGrid PlanningGrid() const;
  /// What a checked forward move keeps its clearance from (NavLoopOptions::unknown_blocks_moves,
  /// moves_avoid_any_obstacle_seen).
  solvers::OccupancyGrid MovesGrid() const;
  const sim::HouseAgentPose& estimate() const { return estimate_; }
  std::string TargetWords() const;
  /// Ground truth for the step records: the geodesic distance from the agent to the nearest
  /// target (NaN when unreachable).
  double GoalDistance() const;
  /// Ground truth for the step records: the most pixels one target instance shows in the
  /// current view.
  int TargetPixelsInView() const;
  void RecordDistanceGain(const Vector2& executed_F, NavStepRecord& step);

  const sim::ObjectNavEpisode& episode_;
  const NavWorld& world_;
  vlm::Reasoner* reasoner_;
  NavLoopOptions options_;
  MotionOptions motion_;
  CandidateGridOptions dg_grid_;
  scenegraph::EgocentricOptions perception_;
  sim::HouseAgent agent_;
  /// The pose the robot believes (odometry); equal to the agent's without odometry noise.
  sim::HouseAgentPose estimate_;
  scenegraph::NavigationMap map_;
  std::optional<sim::HouseObservation> observation_;
  std::optional<scenegraph::EgocentricView> view_;
  PinholeCamera camera_estimate_;
  solvers::GridDistanceField truth_field_;
  /// NavPolicy::kOracle's field: to the goal cells oracle_goal_depth_m inside the goal region.
  solvers::GridDistanceField oracle_field_;
  /// The oracle did not see the target from its first goal cell and walks nearer.
  bool oracle_closer_ = false;
  /// The navigation tilt (after the first look down).
  double camera_tilt_rad_ = 0.0;
  std::mt19937_64 rng_;
  std::vector<std::string> history_;
  std::vector<Vector2> visited_subgoals_F_;
  /// Recognized targets with no approach cell on the map, and the step that found it.
  std::vector<std::pair<Vector2, int>> unreachable_targets_;
  /// Approach cells the robot went for and did not stop at (not reached, or the target not in
  /// view from there).
  std::vector<Vector2> failed_approaches_F_;
  /// Where the robot looked around: its map's region label there (0 none) and position.
  std::vector<std::pair<uint32_t, Vector2>> look_arounds_;
  /// Room types the robot has stood in (by its map), in order.
  std::vector<std::string> rooms_stood_in_;
  NavEpisodeRecord record_;
  /// The episode's path length when the current step began (NavStepRecord::walked_m).
  double step_start_path_m_ = 0.0;
  /// NavStepRecord::target_pixels of the current step, and which instance labels are targets.
  int step_target_pixels_ = 0;
  std::vector<bool> target_label_;
};

/// The distance field to the goal cells of `type` at least depth_m from every cell that is not
/// one, in each connected part of the goal region that has such cells; in a narrower part, to
/// its deepest cells.
solvers::GridDistanceField DeepGoalField(const sim::HouseMap& map, const std::string& type,
                                         double depth_m);

}  // namespace spatialcot::planner::objectnav
