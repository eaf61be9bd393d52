// Queries on a SceneGraph used by the prompts and the planner.
#pragma once

#include <string>
#include <vector>

#include "spatialcot/core/camera.h"
#include "spatialcot/core/geometry.h"
#include "spatialcot/core/scene_graph.h"

namespace spatialcot::scenegraph {

/// Organized graphs only: the object at a normalized image coordinate (x right, y down, [0,1]),
/// the pixel's own object or else the nearest object pixel within radius_px; nullptr when none
/// (or when the graph has no point_object).
const SceneObject* ObjectAtPixel(const SceneGraph& graph, const Vector2& xy_norm,
                                 double radius_px = 6);

/// Any graph: the object whose footprint prism (footprint_S from bottom_m to height_m), projected
/// by the camera (whose pose X_WC is here the camera in F), contains xy_norm; among several, the
/// one nearest the camera; else the object whose projected centroid is nearest within 0.05
/// (normalized units); nullptr when none.
const SceneObject* ObjectAt(const SceneGraph& graph, const PinholeCamera& camera_in_F,
                            const Vector2& xy_norm);

/// All objects whose category equals `category` (case-insensitive), in id order.
std::vector<const SceneObject*> ObjectsOfCategory(const SceneGraph& graph,
                                                  const std::string& category);

/// The relations "subject REL object" recorded in the graph (object -1 = the support).
std::vector<std::string> RelationsBetween(const SceneGraph& graph, int subject, int object);

/// Free radius around p_S (a point in the support frame's xy plane, metres): the distance to the
/// nearest object footprint or to the support hull's edge, whichever is smaller; 0 when p_S is
/// inside a footprint or outside the support hull.
double FreeRadiusAt(const SceneGraph& graph, const Vector2& p_S);

}  // namespace spatialcot::scenegraph
