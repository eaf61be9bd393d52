// The SpatialCoT loop of object-goal navigation in the house world: observe (egocentric RGB-D)
// -> perception -> map (free / occupied / unknown, frontiers, seen objects, rooms) -> the
// reasoner's subgoal point in the current image (or a view adjustment) -> the geometric layer
// (back-projection to the floor, snapping to reachable floor, OMPL path on the robot's own map,
// checked forward moves) -> the agent's discrete actions, until the agent stops or the step
// budget is spent. When the target is recognized in view, the planner goes to it and stops.
//
// The loop reads only the rendered observation and the agent's odometry. The house's ground
// truth (sim::HouseMap's goal cells and distance fields) is read by the metrics alone: success,
// SPL and Distance Gain (docs/planner.md, "Object-goal navigation").
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "spatialcot/core/geometry.h"
#include "spatialcot/core/image.h"
#include "spatialcot/core/io.h"
#include "spatialcot/planner/observer.h"
#include "spatialcot/planner/perception.h"
#include "spatialcot/sim/house.h"
#include "spatialcot/sim/house_episodes.h"
#include "spatialcot/sim/house_map.h"
#include "spatialcot/sim/house_render.h"
#include "spatialcot/vlm/reasoner.h"

namespace spatialcot::planner {

/// Who picks the subgoals. kReasoner asks a vlm::Reasoner (the heuristic, a served model, a
/// replay); the others are the baselines of the evaluation.
enum class NavPolicy {
  kReasoner,
  /// A random navigable floor point of the current view (seeded).
  kRandomPoint,
  /// The nearest frontier of the robot's map (by path length), without semantics.
  kNearestFrontier,
  /// The geodesic oracle: the exact shortest path to the nearest target, read from the house's
  /// ground truth (an upper bound, never a method).
  kOracle,
};
std::string NavPolicyName(NavPolicy policy);

/// One house of an evaluation, built once: the house, its ground-truth map (for the agent's
/// collision rule and the metrics) and its ray-tracing scene.
struct NavWorld {
  sim::House house;
  sim::HouseMap map;
  sim::HouseScene scene;
  static NavWorld Build(const sim::House& house, const sim::HouseMapOptions& map_options = {});
};

struct NavLoopOptions {
  NavPolicy policy = NavPolicy::kReasoner;
  /// Ask for "Thought: ... Action: ..." (on) or the action alone (off; the paper's "direct").
  bool rationale = true;
  /// The geometric layer (ours): snapping, paths on the map, checked moves. Off = the paper's
  /// setting: the agent turns to the raw point's floor position and walks to it in a straight
  /// line, and the world counts what it runs into.
  bool geometric_layer = true;
  Perception perception = Perception::kLabels;
  /// The reasoner sees the set-of-marks image (room and object names drawn) instead of the plain
  /// RGB.
  bool annotated_image = true;
  /// Camera tilt during navigation (the first action looks down by one 30 degree step): the
  /// floor from 0.47 m ahead is in view (at a level tilt it starts 1.42 m ahead, and the robot
  /// could not check its next moves against what it saw). Before stopping it tilts towards the
  /// target when its view does not show it.
  int look_down_steps = 1;
  /// A look around (12 turns) is made with the camera level, then tilted down again: at the
  /// walking tilt the image's top edge is 1.7 degrees above the horizon (63 degree vertical
  /// field of view), so objects on counters and tables, at about the camera's 0.88 m, are cut
  /// off or out of view.
  bool look_around_level = true;
  /// The reasoner is told it has looked around where it stands (NavigationView::
  /// looked_around_here) in a room of its map where it looked around, and, where its map names
  /// no room, within this of such a place.
  double look_around_near_m = 1.5;
  /// Unknown map cells are blocked for path planning (false: free, the usual optimistic
  /// exploration planner: a path may lead through space not seen yet; every move along it is
  /// checked as it is taken). With the camera 0.88 m up, the floor within 0.47 m of the robot
  /// and everything beside and behind it is unseen at first, so a blocking planner finds no
  /// way out of where it starts.
  bool unknown_blocks = false;
  /// Forward moves are checked against unknown cells as well as occupied ones (the move's
  /// swept disc must lie in floor the robot has seen or carved by its rays), with the rule
  /// that a cell already closer than the clearance may not come nearer.
  bool unknown_blocks_moves = true;
  /// Forward moves also keep clear of every cell any view saw an obstacle in, whatever the views
  /// agree on: the map fuses views by votes, and a door jamb seen occupied from near while the
  /// floor beside it was seen from afar many times was voted free, and the robot ran into it.
  bool moves_avoid_any_obstacle_seen = true;
  /// The robot's disc and the margin kept beyond it on the robot's own map (cells are 5 cm: a
  /// cell seen free can hide an obstacle's edge up to a cell away; the house world counts a
  /// collision when the robot's centre enters a cell whose centre is within its radius of an
  /// obstacle, i.e. up to half a cell diagonal earlier).
  double robot_radius_m = 0.18;
  double safety_margin_m = 0.04;
  /// Planned paths and subgoals keep this beyond the radius (a move follows the heading, up to
  /// 15 degrees off the path: 6.5 cm sideways per step).
  double planning_margin_m = 0.10;
  /// A frontier is offered to the reasoner when a cell the robot can reach with its planning
  /// clearance lies within this of the frontier's free point (which is next to unknown space,
  /// often closer than the clearance to something).
  double frontier_reach_m = 0.5;
  /// A subgoal with no reachable floor in view (the view shows only a strip between furniture
  /// and a wall) is snapped to the reachable floor the map has seen within this of it.
  double snap_map_radius_m = 1.0;
  /// Actions spent on one subgoal at most before the reasoner is asked again.
  int max_actions_per_subgoal = 40;
  /// Replans of one subgoal when a checked move is refused.
  int max_replans = 3;
  /// The target counts as recognized when one of its instances shows this many pixels.
  int recognize_min_pixels = 40;
  /// The robot stops this close to the recognized target's seen footprint: inside the 1.0 m
  /// success radius with room for what the view did not show of it.
  double approach_distance_m = 0.75;
  /// The place it walks to is chosen this much nearer than approach_distance_m when there is
  /// one (a subgoal counts as reached within 0.2 m, and the world judges the cell the robot
  /// stands in, up to half a 5 cm cell diagonal from it): where a place that far in exists,
  /// stopping at it lands within approach_distance_m.
  double approach_stop_slack_m = 0.25;
  /// The robot stops only where its own view shows the target; an approach cell it did not
  /// stop at (not reached, or the target not in view from there) rules out the cells within
  /// this of it for the next attempts.
  double approach_retry_exclusion_m = 0.5;
  /// A recognized target with no approach cell the robot can reach is set aside for this many
  /// reasoning steps: it is not gone for, and the reasoner is not shown it, so it explores on
  /// (it went for it and turned back and forth until the budget ran out).
  int unreachable_target_steps = 20;
  /// A set-aside target is taken up again as soon as the robot's map shows an approach cell
  /// for it (unreachable_target_steps is then the longest it waits): a garbage can recognized
  /// from a bathroom's door before any free floor near it was mapped was left for 20 steps
  /// while the next views showed the floor beside it.
  bool retry_set_aside_when_reachable = true;
  /// The reasoner is told a room type is explored when the robot has stood in it and its
  /// frontiers on the map add up to less than this.
  double explored_room_max_frontier_m = 1.0;
  /// A region in view is offered to the reasoner at its floor point at this quantile of the
  /// distances of its floor in view (far into it, not the floor just ahead).
  double region_point_quantile = 0.8;
  /// NavPolicy::kOracle: its subgoal is the point this far along the exact shortest path.
  double oracle_lookahead_m = 3.0;
  /// NavPolicy::kOracle walks to goal cells at least this deep inside the goal region (every
  /// cell within it a goal cell too) where the region has any: a subgoal counts as reached
  /// 0.2 m before it, and a path ending on the region's first cell left the robot one step
  /// short of it.
  double oracle_goal_depth_m = 0.3;
  /// Where the target is not in view from the first goal cell the oracle stops at (a mug on a
  /// counter seen from 1 m below its edge), it walks on to cells this deep inside the region
  /// (nearer the object) and stops there.
  double oracle_closer_depth_m = 0.6;
  /// The wall-clock budget of one OMPL path.
  double path_time_limit_s = 0.5;
  /// Odometry noise: Gaussian per forward move on position (m) and per turn on heading (rad)
  /// of the pose the map is built with; 0 = exact odometry.
  double odometry_sigma_m = 0.0;
  double odometry_sigma_rad = 0.0;
  uint64_t seed = 0;
  /// Distance Gain's candidate grid: cols x rows image points.
  int dg_cols = 10;
  int dg_rows = 10;
  /// Keep the reasoning frames (with the proposed point drawn) and the robot's map picture.
  bool keep_images = false;
  /// Reasoning frames kept at most (keep_images): 16 fill a report's strip.
  int max_kept_frames = 16;
  /// Told each step as it ends, and asked before each reasoning step whether to stop
  /// (non-owning; may be null).
  EpisodeObserver* observer = nullptr;
  sim::HouseRenderOptions render;
  /// Throws std::invalid_argument naming the bad option.
  void Validate() const;
};

/// One reasoning step: the view, the answer, what the geometric layer made of it, the actions.
struct NavStepRecord {
  int step = 0;
  /// The agent's action count when the step began.
  int action_index = 0;
  std::string prompt_id;
  std::string prompt;
  std::string raw_answer;
  /// The answer's rationale, empty when it gave none.
  std::string thought;
  /// "go to (0.42, 0.71)", "turn left", "look around", "target", "error: ...".
  std::string parsed_action;
  std::optional<Vector2> proposed_norm;
  /// The floor subgoal executed (F, metres), after snapping.
  std::optional<Vector2> subgoal_F;
  bool snapped = false;
  /// "ompl 3.42 m", "grid ...", "straight line", "unreachable: ...".
  std::string planning;
  std::vector<Vector2> path_F;
  int actions = 0;
  /// "reached", "blocked", "budget", "stopped at the target", "episode over".
  std::string outcome;
  /// Distance Gain of this step (metres) and its candidate count; nullopt when not measured.
  std::optional<double> distance_gain_m;
  int dg_candidates = 0;
  /// The subgoal is the planner's approach to a recognized target, not the method's choice.
  bool approach = false;
  /// Metres the agent walked during this step (turns walk none).
  double walked_m = 0.0;
  /// Ground truth, for the metrics and the analysis of where the path goes: the geodesic
  /// distance from the agent to the nearest target when the step began (NaN where no target
  /// is reachable).
  double goal_distance_m = 0.0;
  /// Ground truth, for the same analysis: the most pixels one target instance showed in one
  /// view during the step (0: the target was never in view).
  int target_pixels = 0;
  ImageRgb8 frame;
};

struct NavTimings {
  double render_ms = 0.0, perception_ms = 0.0, reasoning_ms = 0.0, planning_ms = 0.0;
};

struct NavEpisodeRecord {
  std::string episode_id;
  std::string house;
  std::string target;
  int level = 0;
  std::string method;
  bool success = false;
  /// The agent called stop (success also needs the place and the view).
  bool stopped = false;
  int steps = 0;
  double path_length_m = 0.0;
  double shortest_m = 0.0;
  double spl = 0.0;
  /// Geodesic distance to the nearest target at the end.
  double final_distance_m = 0.0;
  /// Mean Distance Gain over the episode's measured steps (NaN when none): every step with an
  /// executed subgoal, the approach to a recognized target included.
  double distance_gain_m = 0.0;
  int dg_steps = 0;
  /// The same over the steps whose subgoal the method chose (approach steps left out).
  double distance_gain_chosen_m = 0.0;
  int dg_chosen_steps = 0;
  /// The world's collision count (blocked forward moves).
  int collisions = 0;
  int snapped_subgoals = 0;
  int refused_moves = 0;
  /// Forward moves taken along a neighbouring heading because the one along the path was refused.
  int detour_moves = 0;
  int reasoner_calls = 0;
  int reasoner_errors = 0;
  std::string message;
  NavTimings time;
  std::vector<Vector2> trajectory_F;
  /// The free points of the robot's map's frontiers at the end.
  std::vector<Vector2> final_frontiers_F;
  std::vector<NavStepRecord> log;
  /// keep_images: the robot's own map at the end (scenegraph::DrawNavigationMap), and the house
  /// from above with the episode drawn on it (set by the evaluation, which holds the house).
  ImageRgb8 robot_map_picture;
  ImageRgb8 map_picture;
};

Json ToJson(const NavStepRecord& step);
Json ToJson(const NavEpisodeRecord& episode, bool with_log = true);
/// Reads back what ToJson(NavEpisodeRecord) wrote (a record of an `eval objectnav` document):
/// every field it writes (null numbers as NaN), the log when the record has one; no pictures,
/// frontiers or prompts (ToJson writes none). kInvalidArgument naming the missing or mistyped
/// field.
Result<NavEpisodeRecord> NavEpisodeRecordFromJson(const Json& json);

/// Runs one episode. `reasoner` is used by NavPolicy::kReasoner (may be null otherwise).
/// Reasoner errors are logged and counted, never thrown. Throws std::invalid_argument on
/// invalid options or an episode of another house.
NavEpisodeRecord RunObjectNavEpisode(const sim::ObjectNavEpisode& episode, const NavWorld& world,
                                     vlm::Reasoner* reasoner, const NavLoopOptions& options);

}  // namespace spatialcot::planner
