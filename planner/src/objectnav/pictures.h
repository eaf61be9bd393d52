// Pictures of object-goal episodes for reports and `run objectnav --frames`: the house from
// above with the episode drawn on it, and the reasoning step's view with its points.
#pragma once

#include <optional>

#include "spatialcot/core/image.h"
#include "spatialcot/planner/objectnav_loop.h"

namespace spatialcot::planner::objectnav {

/// The house map (sim::DrawHouseMap) with the trajectory (blue), the subgoals (green; snapped
/// ones orange), the robot's final frontiers (magenta) and the target's instances (red).
ImageRgb8 DrawEpisodeMap(const NavWorld& world, const NavEpisodeRecord& record,
                         const std::string& target_type);

/// The view with the proposed image point (red) and, when it lies in the image, the floor point
/// it was turned into (green), titled with the step's action.
ImageRgb8 DrawStepFrame(const ImageRgb8& view, const PinholeCamera& camera,
                        const std::optional<Vector2>& proposed_norm,
                        const std::optional<Vector2>& floor_F, const std::string& title);

}  // namespace spatialcot::planner::objectnav
