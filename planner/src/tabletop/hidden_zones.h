#pragma once

#include <vector>

#include "spatialcot/core/camera.h"
#include "spatialcot/core/scene_graph.h"
#include "spatialcot/core/tabletop.h"
#include "spatialcot/sim/categories.h"

namespace spatialcot::planner::tabletop {

/// An object whose lowest points (the graph's 2nd percentile) stand this high stands on
/// something: on the table they lie within 0-9 mm.
inline constexpr double kRaisedBottom_m = 0.015;

/// The diameter of the least disc that holds any object of the category at any yaw: a
/// cylinder's largest diameter, a box's largest diagonal.
double LargestDiameter_m(const sim::CategoryInfo& info);

/// The parts of PlanningScene's zones (table-level objects of kHiddenZoneCategory that nothing
/// may be placed into), each from the perceived scene `scene` of `graph` seen by `camera` (X_WC
/// in the table frame).

/// Behind each object standing on a support on the table, the support's top as far back as the
/// object's shadow on it reaches ("hidden_<cover id>", as high as the support's top).
std::vector<TableObject> CoverShadowZones(const TabletopScene& scene, const PinholeCamera& camera);

/// Under each table-level object whose bottom is raised by kRaisedBottom_m or more with nothing
/// seen under it, and as far back as its shadow from its bottom reaches on the table
/// ("under_<id>", as high as its bottom).
std::vector<TableObject> UnderZones(const SceneGraph& graph, const TabletopScene& scene,
                                    const PinholeCamera& camera);

/// Where an object seen on the table may extend unseen ("unseen_<id>", as high as its top): the
/// view shows a part of each object, the rest may lie wherever the view shows nothing, within
/// its kind's largest extent of every point seen. The table points (at the object's top) that
/// another object hides from the camera, or that lie outside the image, and that lie within the
/// LargestDiameter_m of the kind (sim::FindCategory) of every vertex of the seen outline, and
/// that connect to the seen outline through such points (the object is one convex piece). The
/// zone is the box about those of them that lie beyond the object's planning footprint, made
/// only when there are any.
std::vector<TableObject> UnseenExtentZones(const SceneGraph& graph, const TabletopScene& scene,
                                           const PinholeCamera& camera);

}  // namespace spatialcot::planner::tabletop
