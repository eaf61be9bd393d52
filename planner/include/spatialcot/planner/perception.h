// From an observation to what the planner reasons over: the cloud in the table frame, the scene
// graph, and a perceived TabletopScene (footprints estimated from points) for the solvers.
#pragma once

#include <limits>
#include <map>
#include <string>

#include "spatialcot/core/camera.h"
#include "spatialcot/core/image.h"
#include "spatialcot/core/scene_graph.h"
#include "spatialcot/core/status.h"
#include "spatialcot/core/tabletop.h"

namespace spatialcot::planner {

/// Expresses every valid point of `cloud_C` (camera frame) in the frame T of X_TC. Points lower
/// than min_z_T (e.g. the floor below a table whose top is z = 0 in T) become invalid (NaN), so
/// the support found is the table, not the floor.
PointCloud TransformCloud(const PointCloud& cloud_C, const Isometry3& X_TC,
                          double min_z_T = -std::numeric_limits<double>::infinity());

/// Completes the graph's stacking where the builder's height rule misses thin objects (a napkin
/// on a plate): an object raised off the support (bottom >= 4 mm) whose footprint centre lies
/// over another object whose top is within 15 mm of its bottom stands on the highest such object;
/// the `on` and `supports` relations are added. Objects with a support keep it.
void CompleteStacking(SceneGraph& graph);

/// The scene graph object id as a perceived-scene object id: 7 -> "o7".
std::string PerceivedId(int scene_object_id);

/// A TabletopScene estimated from a scene graph whose support frame is the table frame: the
/// table outline from the support hull, each object's footprint from its points (a disc when the
/// footprint is round — hull area close to pi/4 of its box —, else its oriented box), its own
/// height (top minus bottom) and its support. kFailedPrecondition when the graph has no support
/// outline.
Result<TabletopScene> PerceivedScene(const SceneGraph& graph);

}  // namespace spatialcot::planner
