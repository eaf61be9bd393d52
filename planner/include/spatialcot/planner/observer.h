// Watching an episode while it runs: the loops tell an observer each record they add to the log
// and ask it, before every reasoning step, whether to stop. The studio streams episodes with it;
// the evaluations pass none. Like Ceres' iteration callbacks, the observer is non-owning and
// called on the loop's own thread.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "spatialcot/core/geometry.h"
#include "spatialcot/core/tabletop.h"

namespace spatialcot::planner {

struct StepRecord;
struct NavStepRecord;

/// The navigation state after a step, for display (the observer is an app's; it may show ground
/// truth). Positions in the house's floor frame F, metres.
struct NavStepState {
  /// The agent's true pose: position and heading (radians, counter-clockwise from +x).
  Vector2 p_F = Vector2::Zero();
  double yaw_rad = 0.0;
  /// Where the agent has been, one point per view.
  std::vector<Vector2> trajectory_F;
  /// The free points of the robot's map's frontiers.
  std::vector<Vector2> frontiers_F;
  /// The objects on the robot's map: category and position.
  std::vector<std::pair<std::string, Vector2>> seen_objects_F;
  /// Actions taken so far.
  int actions = 0;
};

class EpisodeObserver {
 public:
  virtual ~EpisodeObserver() = default;
  /// A tabletop record was added to the episode's log; `world_scene` is the world's scene after
  /// it (ground truth).
  virtual void OnTabletopStep(const StepRecord& step, const TabletopScene& world_scene) {
    (void)step;
    (void)world_scene;
  }
  /// A navigation step ended.
  virtual void OnNavStep(const NavStepRecord& step, const NavStepState& state) {
    (void)step;
    (void)state;
  }
  /// Asked before every reasoning step: true ends the episode there (its message says
  /// "cancelled").
  virtual bool Cancelled() { return false; }
};

}  // namespace spatialcot::planner
