// Rearrangement sequencing: from the current scene to a target layout, a short list of moves
// such that every placement is collision-free (with clearance) against the scene as it is at that
// moment. Poses in the table frame T, metres.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "spatialcot/core/camera.h"
#include "spatialcot/core/geometry.h"
#include "spatialcot/core/status.h"
#include "spatialcot/core/tabletop.h"

namespace spatialcot::solvers {

/// Pick the object at `from` (standing on from_on, nullopt = table) and place it at `to` (on
/// to_on).
struct PlannedMove {
  std::string object_id;
  Pose2 from;
  Pose2 to;
  std::optional<std::string> from_on;
  std::optional<std::string> to_on;
  /// "target", "buffer (blocks X)", "unstack (frees X)", ...
  std::string reason;
};

struct SequencerOptions {
  /// Minimum gap between footprints on the same level at every placement, metres.
  double clearance_m = 0.01;
  /// Upper bound on the plan length (error kInfeasible when exceeded).
  int max_moves = 60;
  /// An object within this of its target position (and on the target support, and within
  /// yaw_tolerance_rad of its target yaw) is not moved.
  double position_tolerance_m = 0.005;
  /// A move to the target carries the target's yaw (the world turns the object on the way:
  /// TabletopWorld::Move's turn); a yaw within this of the target's is no turn. A box's yaw
  /// counts modulo a half turn, a disc's not at all (the footprint is the same). Buffer moves
  /// keep the yaw. 0.01 rad: far below a perceived yaw's noise, far above rounding.
  double yaw_tolerance_rad = 0.01;
  /// A stacked object must have its footprint centre over its support's footprint, shrunk by
  /// this margin (0 = anywhere over it).
  double support_margin_m = 0.0;
  void Validate() const;
};

/// The moves; the target scene must have the same object ids (poses and `on` are the target).
/// Errors: kInvalidArgument (mismatched scenes), kInfeasible (a target collides in itself, no
/// buffer spot exists, or max_moves is exceeded).
Result<std::vector<PlannedMove>> SequenceRearrangement(const TabletopScene& current,
                                                       const TabletopScene& target,
                                                       const SequencerOptions& options = {});

/// The scene after one move. kFailedPrecondition when the object has something on it or does not
/// exist.
Result<TabletopScene> ApplyMove(const TabletopScene& scene, const PlannedMove& move);
/// The states after each move (size = moves.size()).
Result<std::vector<TabletopScene>> ApplyMoves(const TabletopScene& scene,
                                              const std::vector<PlannedMove>& moves);
/// Checks one move against the state before it: the object is free (nothing on it), the target
/// support exists and is not the object itself, and the placement keeps clearance from the other
/// objects on the same level and lies inside the table / over the support. OK or kInfeasible.
Status CheckMove(const TabletopScene& state_before, const PlannedMove& move,
                 double clearance_m = 0.01);

/// A move in normalized image coordinates.
struct ImageMovePoints {
  Vector2 start_norm;
  Vector2 end_norm;
};

/// start = projection of the moved object's top-face centre (x, y, base + height) and end = the
/// target footprint centre at the top height of its support (base + height of the support, 0 for
/// the table), both in the world frame W = table frame T (z = 0 on the table top), as the world
/// casts rays. kOutOfRange when a point is behind the camera. Occlusion by other objects is not
/// checked.
Result<ImageMovePoints> MoveToImage(const PlannedMove& move, const TabletopScene& state_before,
                                    const PinholeCamera& camera);

}  // namespace spatialcot::solvers
