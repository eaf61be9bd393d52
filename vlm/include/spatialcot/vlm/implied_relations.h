// Relations implied by a proposal's positions, for answers that state none: each moved object's
// direction (left_of / right_of / in_front_of / behind) to its nearest neighbour in the proposed
// layout, when the proposal already keeps that gap. The solvers then keep the arrangement the model
// meant while they fix collisions.
#pragma once

#include <vector>

#include "spatialcot/core/camera.h"
#include "spatialcot/core/scene_graph.h"
#include "spatialcot/vlm/reasoner.h"

namespace spatialcot::vlm {

struct ImpliedRelationOptions {
  /// Neighbours farther than this (centre distance, metres) imply nothing.
  double max_distance_m = 0.4;
  /// The gap a relation asks for, metres; only gaps the proposal already keeps are implied.
  double margin_m = 0.01;
  /// Pixel radius used to find the object under a start point.
  double pick_radius_px = 8.0;
  /// A start closer than this (normalized image units) to an earlier move's end names the
  /// object that move put there.
  double same_point_norm = 0.03;
};

/// The relations implied by `output`'s moves (its layout, else its move) over an organized scene
/// graph seen by `camera` (the camera in the graph's frame). Objects are named by image points as
/// in IntendedRelation. Empty when the graph is not organized or nothing is implied.
std::vector<IntendedRelation> ImpliedRelations(const ReasonerOutput& output,
                                               const SceneGraph& graph, const PinholeCamera& camera,
                                               const ImpliedRelationOptions& options = {});

}  // namespace spatialcot::vlm
