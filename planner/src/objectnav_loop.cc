// The object-goal loop: the episode's state, observing and acting, going to a recognized
// target, and the episode's end (metrics from the house's ground truth).
#include "spatialcot/planner/objectnav_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "objectnav/episode.h"
#include "objectnav/pictures.h"
#include "spatialcot/core/words.h"

namespace spatialcot::planner {
namespace {

double Ms(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

sim::HouseAgent CreateAgent(const sim::ObjectNavEpisode& episode, const NavWorld& world) {
  Result<sim::HouseAgent> agent = sim::HouseAgent::Create(world.map, episode.start);
  if (!agent.ok()) {
    throw std::invalid_argument("episode " + episode.episode_id + ": " + agent.status().message());
  }
  return std::move(agent).value();
}

}  // namespace

std::string NavPolicyName(NavPolicy policy) {
  switch (policy) {
    case NavPolicy::kReasoner:
      return "reasoner";
    case NavPolicy::kRandomPoint:
      return "random point";
    case NavPolicy::kNearestFrontier:
      return "nearest frontier";
    case NavPolicy::kOracle:
      return "geodesic oracle";
  }
  return "?";
}

NavWorld NavWorld::Build(const sim::House& house, const sim::HouseMapOptions& map_options) {
  return NavWorld{house, sim::HouseMap::Build(house, map_options), sim::HouseScene::Build(house)};
}

void NavLoopOptions::Validate() const {
  auto check = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("NavLoopOptions: ") + what);
  };
  check(max_kept_frames >= 0, "max_kept_frames must be >= 0");
  check(look_down_steps >= 0 && look_down_steps <= 2, "look_down_steps must be in [0, 2]");
  check(robot_radius_m > 0.0 && safety_margin_m >= 0.0 && planning_margin_m >= 0.0,
        "robot_radius_m must be > 0, safety_margin_m and planning_margin_m >= 0");
  check(max_actions_per_subgoal >= 1, "max_actions_per_subgoal must be >= 1");
  check(max_replans >= 0, "max_replans must be >= 0");
  check(snap_map_radius_m >= 0.0, "snap_map_radius_m must be >= 0");
  check(frontier_reach_m >= 0.0, "frontier_reach_m must be >= 0");
  check(look_around_near_m >= 0.0, "look_around_near_m must be >= 0");
  check(recognize_min_pixels >= 1, "recognize_min_pixels must be >= 1");
  check(approach_distance_m > 0.0 && approach_distance_m < 1.0,
        "approach_distance_m must be in (0, 1) (the success radius is 1 m)");
  check(approach_stop_slack_m >= 0.0 && approach_stop_slack_m < approach_distance_m,
        "approach_stop_slack_m must be in [0, approach_distance_m)");
  check(approach_retry_exclusion_m >= 0.0, "approach_retry_exclusion_m must be >= 0");
  check(unreachable_target_steps >= 0, "unreachable_target_steps must be >= 0");
  check(oracle_goal_depth_m >= 0.0 && oracle_closer_depth_m >= oracle_goal_depth_m,
        "oracle_goal_depth_m must be >= 0 and oracle_closer_depth_m >= it");
  check(path_time_limit_s > 0.0, "path_time_limit_s must be > 0");
  check(odometry_sigma_m >= 0.0 && odometry_sigma_rad >= 0.0, "odometry sigmas must be >= 0");
  check(dg_cols >= 1 && dg_rows >= 1, "dg_cols and dg_rows must be >= 1");
  render.Validate();
}

namespace objectnav {

NavEpisode::NavEpisode(const sim::ObjectNavEpisode& episode, const NavWorld& world,
                       vlm::Reasoner* reasoner, const NavLoopOptions& options)
    : episode_(episode),
      world_(world),
      reasoner_(reasoner),
      options_(options),
      agent_(CreateAgent(episode, world)),
      estimate_(episode.start),
      camera_estimate_(sim::HouseAgentCamera(episode.start, options.render.camera)),
      truth_field_(world.map.ObjectTypeField(episode.target_type)),
      oracle_field_(options.policy == NavPolicy::kOracle
                        ? DeepGoalField(world.map, episode.target_type, options.oracle_goal_depth_m)
                        : truth_field_),
      rng_(options.seed ^ std::hash<std::string>{}(episode.episode_id)) {
  options_.Validate();
  if (options_.policy == NavPolicy::kReasoner && reasoner_ == nullptr)
    throw std::invalid_argument("RunObjectNavEpisode: NavPolicy::kReasoner needs a reasoner");
  motion_.robot_radius_m = options_.robot_radius_m;
  motion_.safety_margin_m = options_.safety_margin_m;
  motion_.planning_margin_m = options_.planning_margin_m;
  dg_grid_.cols = options_.dg_cols;
  dg_grid_.rows = options_.dg_rows;
  const sim::HouseSensorLabels labels = sim::HouseSensorLabelsOf(world_.scene);
  perception_.label_categories = labels.label_categories;
  perception_.label_regions = labels.label_regions;
  perception_.segment_by_labels = options_.perception == Perception::kLabels;
  perception_.max_range_m = options_.render.max_range_m;
  // Small targets (an apple, a mug across the room) show a few dozen pixels.
  perception_.min_object_pixels = options_.recognize_min_pixels;
  record_.episode_id = episode.episode_id;
  record_.house = episode.house_file + "#" + std::to_string(episode.house_index);
  record_.target = episode.target_type;
  record_.level = episode.level;
  record_.shortest_m = truth_field_.Distance(world_.map.CellAt(episode.start.p_F));
  const std::vector<sim::HouseInstance>& instances = world_.scene.instances();
  target_label_.assign(instances.size() + 1, false);
  for (size_t i = 0; i < instances.size(); ++i) {
    target_label_[i + 1] =
        instances[i].surface == sim::HouseSurface::kObject &&
        NormalizeWords(world_.house.objects[static_cast<size_t>(instances[i].index)].type) ==
            NormalizeWords(episode.target_type);
  }
  record_.trajectory_F.push_back(episode.start.p_F);
}

int NavEpisode::TargetPixelsInView() const {
  if (!observation_) return 0;
  std::vector<int> pixels(world_.scene.instances().size() + 1, 0);
  for (const uint32_t l : observation_->label_image) {
    if (l != 0 && target_label_[l]) ++pixels[l];
  }
  return pixels.empty() ? 0 : *std::max_element(pixels.begin(), pixels.end());
}

double NavEpisode::GoalDistance() const {
  const double d = truth_field_.Distance(world_.map.CellAt(agent_.pose().p_F));
  return std::isfinite(d) ? d : std::numeric_limits<double>::quiet_NaN();
}

std::string NavEpisode::TargetWords() const { return TypeWords(episode_.target_type); }

bool NavEpisode::BudgetLeft() const {
  return !agent_.stopped() && agent_.steps() < episode_.max_steps;
}

void NavEpisode::Observe() {
  auto t0 = std::chrono::steady_clock::now();
  sim::HouseRenderOptions render = options_.render;
  render.seed =
      options_.render.seed ^ (static_cast<uint64_t>(agent_.steps()) * 0x9E3779B97F4A7C15ULL);
  observation_ = sim::RenderHouse(world_.scene, agent_.pose(), render);
  record_.time.render_ms += Ms(t0);
  step_target_pixels_ = std::max(step_target_pixels_, TargetPixelsInView());
  t0 = std::chrono::steady_clock::now();
  camera_estimate_ = sim::HouseAgentCamera(estimate_, options_.render.camera);
  Result<scenegraph::EgocentricView> view =
      scenegraph::PerceiveEgocentric(observation_->cloud, camera_estimate_, perception_);
  if (!view.ok()) {
    // A broken invariant: the renderer's cloud always matches its camera.
    throw std::logic_error("egocentric perception: " + view.status().message());
  }
  view_ = std::move(view).value();
  map_.Integrate(*view_, camera_estimate_);
  const std::string room = map_.RegionAt(estimate_.p_F);
  if (!room.empty() &&
      std::find(rooms_stood_in_.begin(), rooms_stood_in_.end(), room) == rooms_stood_in_.end()) {
    rooms_stood_in_.push_back(room);
  }
  record_.time.perception_ms += Ms(t0);
}

bool NavEpisode::Act(sim::HouseAction action) {
  if (!BudgetLeft()) return false;
  const sim::HouseAgentPose before = agent_.pose();
  const sim::HouseStepResult r = agent_.Step(action);
  const sim::HouseAgentPose& after = agent_.pose();
  // Odometry: the true motion in the robot's own frame, with noise, applied to the estimate.
  std::normal_distribution<double> n01(0.0, 1.0);
  const double dyaw = after.yaw_rad - before.yaw_rad;
  const Vector2 d_F = after.p_F - before.p_F;
  const double c = std::cos(estimate_.yaw_rad - before.yaw_rad);
  const double s = std::sin(estimate_.yaw_rad - before.yaw_rad);
  Vector2 d_est(c * d_F.x() - s * d_F.y(), s * d_F.x() + c * d_F.y());
  if (r.moved_m > 0.0 && options_.odometry_sigma_m > 0.0) {
    d_est += options_.odometry_sigma_m * Vector2(n01(rng_), n01(rng_));
  }
  estimate_.p_F += d_est;
  estimate_.yaw_rad += dyaw;
  if ((action == sim::HouseAction::kTurnLeft || action == sim::HouseAction::kTurnRight) &&
      options_.odometry_sigma_rad > 0.0) {
    estimate_.yaw_rad += options_.odometry_sigma_rad * n01(rng_);
  }
  estimate_.tilt_rad = after.tilt_rad;
  record_.path_length_m += r.moved_m;
  if (r.moved_m > 0.0) record_.trajectory_F.push_back(after.p_F);
  if (action != sim::HouseAction::kStop) Observe();
  return true;
}

bool NavEpisode::RestoreWalkingTilt() {
  // At most the tilts the agent allows (30 degrees up to 60 down, 30-degree steps).
  for (int i = 0; i < 5 && std::abs(agent_.pose().tilt_rad - camera_tilt_rad_) > 1e-9; ++i) {
    const bool up = agent_.pose().tilt_rad < camera_tilt_rad_;
    if (!Act(up ? sim::HouseAction::kLookUp : sim::HouseAction::kLookDown)) return false;
  }
  return true;
}

bool NavEpisode::SetAside(const Vector2& p_W) const {
  const int now = static_cast<int>(record_.log.size());
  for (const auto& [p, step] : unreachable_targets_) {
    if (now - step < options_.unreachable_target_steps &&
        (p - p_W).norm() < options_.approach_retry_exclusion_m) {
      return true;
    }
  }
  return false;
}

void NavEpisode::ReviewSetAside() {
  if (!options_.retry_set_aside_when_reachable) return;
  const int now = static_cast<int>(record_.log.size());
  const std::string want = NormalizeWords(episode_.target_type);
  for (auto it = unreachable_targets_.begin(); it != unreachable_targets_.end();) {
    bool reachable = false;
    if (now - it->second < options_.unreachable_target_steps) {
      for (const scenegraph::MapObject& o : map_.objects()) {
        if (NormalizeWords(o.category) != want || o.max_pixels < options_.recognize_min_pixels ||
            (o.p_W.head<2>() - it->first).norm() >= options_.approach_retry_exclusion_m) {
          continue;
        }
        if (ApproachCell(o)) {
          reachable = true;
          break;
        }
      }
    }
    it = reachable ? unreachable_targets_.erase(it) : std::next(it);
  }
}

std::optional<scenegraph::MapObject> NavEpisode::RecognizedTarget() const {
  const std::string want = NormalizeWords(episode_.target_type);
  std::optional<scenegraph::MapObject> best;
  for (const scenegraph::MapObject& o : map_.objects()) {
    if (NormalizeWords(o.category) != want || o.max_pixels < options_.recognize_min_pixels)
      continue;
    if (SetAside(o.p_W.head<2>())) continue;
    const double d = (o.p_W.head<2>() - estimate_.p_F).norm();
    if (!best || d < (best->p_W.head<2>() - estimate_.p_F).norm()) best = o;
  }
  return best;
}

bool NavEpisode::OracleStopsHere(NavStepRecord& step) {
  // Ground truth: at a goal cell, face the nearest instance, tilt until it is in view, stop;
  // where it is not in view, walk on nearer to it once and stop there.
  const solvers::GridCell at = world_.map.CellAt(agent_.pose().p_F);
  if (truth_field_.Distance(at) > 0.0) return false;
  if (oracle_closer_ && oracle_field_.Distance(at) > options_.oracle_goal_depth_m) return false;
  const std::vector<int> instances = world_.house.ObjectsOfType(episode_.target_type);
  if (instances.empty()) return false;
  Vector2 nearest = world_.house.objects[static_cast<size_t>(instances.front())].p_F;
  for (const int i : instances) {
    const Vector2& p = world_.house.objects[static_cast<size_t>(i)].p_F;
    if ((p - agent_.pose().p_F).norm() < (nearest - agent_.pose().p_F).norm()) nearest = p;
  }
  step.parsed_action = "oracle: at the target";
  for (int i = 0; i < 12; ++i) {
    const auto turn = TurnTowards(agent_.pose(), nearest, motion_.heading_tolerance_rad);
    if (!turn) break;
    if (!Act(*turn)) return true;
  }
  auto visible = [&] {
    for (const auto& [object, pixels] : sim::VisibleObjectPixels(world_.scene, *observation_)) {
      if (world_.house.objects[static_cast<size_t>(object)].type == episode_.target_type)
        return true;
    }
    return false;
  };
  for (const sim::HouseAction tilt :
       {sim::HouseAction::kLookUp, sim::HouseAction::kLookUp, sim::HouseAction::kLookDown,
        sim::HouseAction::kLookDown, sim::HouseAction::kLookDown}) {
    if (visible()) break;
    if (!Act(tilt)) return true;
  }
  if (!visible() && !oracle_closer_) {
    oracle_closer_ = true;
    oracle_field_ = DeepGoalField(world_.map, episode_.target_type, options_.oracle_closer_depth_m);
    return !RestoreWalkingTilt();  // true: the episode ended
  }
  Act(sim::HouseAction::kStop);
  step.outcome = "stopped at the target";
  return true;
}

void NavEpisode::LogStep(NavStepRecord step) {
  step.walked_m = record_.path_length_m - step_start_path_m_;
  step.target_pixels = step_target_pixels_;
  record_.log.push_back(std::move(step));
  if (options_.observer == nullptr) return;
  NavStepState state;
  state.p_F = agent_.pose().p_F;
  state.yaw_rad = agent_.pose().yaw_rad;
  state.trajectory_F = record_.trajectory_F;
  for (const SceneFrontier& f : map_.Frontiers())
    state.frontiers_F.push_back(f.free_point_F.head<2>());
  for (const scenegraph::MapObject& o : map_.objects()) {
    state.seen_objects_F.emplace_back(o.category, o.p_W.head<2>());
  }
  state.actions = agent_.steps();
  options_.observer->OnNavStep(record_.log.back(), state);
}

NavEpisodeRecord NavEpisode::Run() {
  Observe();
  for (int i = 0; i < options_.look_down_steps; ++i) Act(sim::HouseAction::kLookDown);
  camera_tilt_rad_ = agent_.pose().tilt_rad;
  int step_index = 0;
  while (BudgetLeft()) {
    if (options_.observer != nullptr && options_.observer->Cancelled()) {
      record_.message = "cancelled";
      break;
    }
    NavStepRecord step;
    step.step = step_index++;
    step.action_index = agent_.steps();
    step.goal_distance_m = GoalDistance();
    step_start_path_m_ = record_.path_length_m;
    step_target_pixels_ = TargetPixelsInView();
    if (options_.policy == NavPolicy::kOracle && OracleStopsHere(step)) {
      LogStep(std::move(step));
      break;
    }
    ReviewSetAside();
    if (const auto target = RecognizedTarget()) {
      step.parsed_action = "target";
      if (options_.keep_images &&
          record_.log.size() < static_cast<size_t>(options_.max_kept_frames)) {
        step.frame = DrawStepFrame(
            observation_->rgb, camera_estimate_, std::nullopt, std::nullopt,
            "step " + std::to_string(step.step) + ": the " + episode_.target_type + " is in view");
      }
      if (GoToTargetAndStop(*target, step)) {
        LogStep(std::move(step));
        break;
      }
      // The step goes on with a subgoal; the log keeps what became of the approach.
      step.planning = "target: " + step.planning + " (" + step.outcome + "); ";
      step.outcome.clear();
    }
    Subgoal subgoal = ChooseSubgoal(step);
    if (options_.observer != nullptr && options_.observer->Cancelled()) {
      record_.message = "cancelled";  // while the answer was awaited: the step is not taken
      break;
    }
    if (options_.keep_images &&
        record_.log.size() < static_cast<size_t>(options_.max_kept_frames)) {
      step.frame =
          DrawStepFrame(observation_->rgb, camera_estimate_, subgoal.image_norm, subgoal.floor_F,
                        "step " + std::to_string(step.step) + ": " + step.parsed_action);
    }
    ExecuteSubgoal(subgoal, step);
    if (agent_.steps() == step.action_index && BudgetLeft()) {
      // Every step must spend an action (a subgoal where the robot already stands, a target
      // place it cannot get nearer to): turn to a new view, so the loop always ends.
      Act(sim::HouseAction::kTurnLeft);
      step.outcome += step.outcome.empty() ? "no progress: turned" : "; no progress: turned";
    }
    step.actions = agent_.steps() - step.action_index;
    LogStep(std::move(step));
  }
  // The end: the world's judgement (ground truth) of where the agent stopped and what it saw.
  record_.steps = agent_.steps();
  record_.stopped = agent_.stopped();
  record_.collisions = agent_.collisions();
  const solvers::GridCell at = world_.map.CellAt(agent_.pose().p_F);
  record_.final_distance_m = truth_field_.Distance(at);
  bool target_visible = false;
  if (observation_) {
    for (const auto& [object, pixels] : sim::VisibleObjectPixels(world_.scene, *observation_)) {
      if (pixels >= 1 && NormalizeWords(world_.house.objects[object].type) ==
                             NormalizeWords(episode_.target_type)) {
        target_visible = true;
      }
    }
  }
  record_.success = record_.stopped && record_.final_distance_m == 0.0 && target_visible;
  record_.spl =
      SuccessWeightedPathLength(record_.success, record_.shortest_m, record_.path_length_m);
  double dg_sum = 0.0;
  double dg_chosen_sum = 0.0;
  for (const NavStepRecord& s : record_.log) {
    if (!s.distance_gain_m) continue;
    dg_sum += *s.distance_gain_m;
    ++record_.dg_steps;
    if (s.approach) continue;
    dg_chosen_sum += *s.distance_gain_m;
    ++record_.dg_chosen_steps;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  record_.distance_gain_m = record_.dg_steps > 0 ? dg_sum / record_.dg_steps : nan;
  record_.distance_gain_chosen_m =
      record_.dg_chosen_steps > 0 ? dg_chosen_sum / record_.dg_chosen_steps : nan;
  if (!record_.success && record_.message != "cancelled") {
    record_.message = !record_.stopped ? "the step budget ran out"
                      : record_.final_distance_m > 0.0
                          ? "stopped " + std::to_string(record_.final_distance_m) +
                                " m (geodesic) from the nearest " + episode_.target_type
                          : "stopped near the target without it in view";
  }
  for (const SceneFrontier& f : map_.Frontiers())
    record_.final_frontiers_F.push_back(f.free_point_F.head<2>());
  if (options_.keep_images) {
    scenegraph::NavigationMapImageOptions image;
    image.regions = true;
    record_.robot_map_picture = scenegraph::DrawNavigationMap(map_, image);
  }
  return std::move(record_);
}

}  // namespace objectnav

NavEpisodeRecord RunObjectNavEpisode(const sim::ObjectNavEpisode& episode, const NavWorld& world,
                                     vlm::Reasoner* reasoner, const NavLoopOptions& options) {
  if (sim::HouseFileName(world.house) != episode.house_file ||
      world.house.index != episode.house_index) {
    throw std::invalid_argument("RunObjectNavEpisode: episode " + episode.episode_id +
                                " is of house " + episode.house_file + "#" +
                                std::to_string(episode.house_index) + ", not " + world.house.name);
  }
  objectnav::NavEpisode run(episode, world, reasoner, options);
  return run.Run();
}

}  // namespace spatialcot::planner
