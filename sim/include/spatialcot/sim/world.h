// The tabletop rearrangement world: observe, move(start, end) in normalized image coordinates of
// the last observation, done. Semantics in docs/sim.md ("Move semantics").
#pragma once

#include <optional>
#include <string>

#include "spatialcot/core/tabletop.h"
#include "spatialcot/sim/predicates.h"
#include "spatialcot/sim/render.h"

namespace spatialcot::sim {

struct WorldOptions {
  RenderOptions render;
  CameraView view = CameraView::kOblique;
  int width_px = 640;
  int height_px = 480;
  void Validate() const;
};

enum class MoveStatus {
  kOk,
  kCollision,  // overlaps an object at the same level (or centre off its supporter): episode fails
  kOffTable,   // the footprint leaves the table: a collision, episode fails
  kInvalidStart,  // no object at start: an invalid action, the episode goes on
  kStepLimit,     // the step limit had been reached: nothing done
  kFinished,      // the episode had ended (done or collision): nothing done
};

std::string MoveStatusName(MoveStatus status);

/// What a pick of `picked` takes, as the world does it: up its stack to the top object,
/// following at each level the object whose footprint holds `hit_xy_T` (the pick ray's hit, table
/// frame), else the nearest one.
std::string TopOfStack(const TabletopScene& scene, std::string picked, const Vector2& hit_xy_T);

struct MoveOutcome {
  MoveStatus status = MoveStatus::kOk;
  /// The picked object (empty for kInvalidStart / kStepLimit / kFinished).
  std::string object_id;
  /// The pose the object was (or would have been) placed at, in T.
  Pose2 placed_pose;
  /// The support it was placed on (nullopt: the table).
  std::optional<std::string> placed_on;
  std::string message;
};

struct EpisodeOutcome {
  bool success = false;
  bool collided = false;
  int steps = 0;
  int invalid_actions = 0;
  GoalCheck goal;
  std::string message;
};

class TabletopWorld {
 public:
  /// Throws std::invalid_argument when the task's scene is invalid or options are bad.
  TabletopWorld(TabletopTask task, WorldOptions options = {});

  /// The observation of the current scene (rendered once per state; noise seed = render.seed +
  /// steps). Move() interprets its points in this observation's camera.
  const Observation& Observe();
  /// Picks the top object at `start` and places it at `end` (docs/sim.md), turned by turn_rad
  /// (counter-clockwise seen from above; 0 keeps its yaw). Throws std::invalid_argument for a
  /// non-finite turn.
  MoveOutcome Move(const Vector2& start_norm, const Vector2& end_norm, double turn_rad = 0.0);
  /// Ends the episode: success = goal holds and no collision. Idempotent.
  EpisodeOutcome Done();

  const TabletopScene& scene() const { return scene_; }
  const TabletopTask& task() const { return task_; }
  const PinholeCamera& camera() const { return camera_; }
  int steps() const { return steps_; }
  int invalid_actions() const { return invalid_actions_; }
  bool collided() const { return collided_; }
  bool finished() const { return finished_; }

 private:
  TabletopTask task_;
  WorldOptions options_;
  TabletopScene scene_;
  PinholeCamera camera_;
  std::optional<Observation> observation_;
  int steps_ = 0;
  int invalid_actions_ = 0;
  bool collided_ = false;
  bool finished_ = false;
  bool step_limit_reached_ = false;
  std::optional<EpisodeOutcome> outcome_;
  std::string end_message_;
};

}  // namespace spatialcot::sim
