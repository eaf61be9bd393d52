// From the reasoner's answer to a valid plan on the table: each proposed move grounded to an
// object and a target, the target layout refined under non-collision, the table's bounds and
// the relations the answer states, then sequenced and validated move by move. Private to the
// planner.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "spatialcot/core/camera.h"
#include "spatialcot/core/scene_graph.h"
#include "spatialcot/core/status.h"
#include "spatialcot/planner/tabletop_loop.h"
#include "spatialcot/vlm/reasoner.h"

namespace spatialcot::planner::tabletop {

/// One move of the refined, sequenced plan.
struct RefinedMove {
  vlm::ImageMove move;
  std::string object_id;
  std::string category;
  /// Where the object is expected to be before the move, and where it goes (T, metres).
  Pose2 from;
  Pose2 to;
  /// The support it goes onto (expected pose of that support), if any.
  std::optional<Pose2> support_pose;
  std::optional<std::string> support_category;
  std::string reason;
  /// The object's footprint at `to` (T).
  Polygon2 outline_to;
};

/// A refined plan and what the refinement did, for the step log.
struct Refined {
  std::vector<RefinedMove> moves;
  std::string note;
};

/// The geometric layer: the reasoner's plan (its layout, else its move) on the planning scene of
/// `graph` -> a feasible target layout -> sequenced moves, each validated against the state
/// before it and in image coordinates of `camera`. Errors say why no valid plan exists.
Result<Refined> RefineProposal(const SceneGraph& graph, const PinholeCamera& camera,
                               const vlm::ReasonerOutput& out, const LoopOptions& options);

}  // namespace spatialcot::planner::tabletop
