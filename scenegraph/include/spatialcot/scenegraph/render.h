// Drawing a scene graph over a view of its cloud (for `spatialcot scenegraph --png`).
#pragma once

#include "spatialcot/core/image.h"
#include "spatialcot/core/scene_graph.h"
#include "spatialcot/core/status.h"

namespace spatialcot::scenegraph {

/// Organized clouds: the cloud's colours with each object's pixels tinted, its id at the object's
/// mean pixel and "on" relations as arrows. Unorganized clouds: a top view in the support frame S
/// (x right, y up in the image) with the support hull, object footprints, ids and "on" arrows.
/// A legend lists the on/supports relations. Error when the graph does not belong to the cloud.
Result<ImageRgb8> RenderSceneGraph(const SceneGraph& graph, const PointCloud& cloud);

}  // namespace spatialcot::scenegraph
