// The house view a data set shows, rendered with less work: sim::RenderHouse's RGB, instance and
// category images pixel for pixel (the independent check renders with sim::RenderHouse and
// compares), from the same Embree ray packets, without the depth image and the cloud the
// generator never reads. Private to datagen.
#pragma once

#include "spatialcot/sim/house_agent.h"
#include "spatialcot/sim/house_render.h"

namespace spatialcot::datagen::internal {

/// sim::RenderHouse(scene, pose, options) with depth_noise off: camera, rgb, label_image and
/// category_image as it makes them; depth, cloud and labels left empty. tests/datagen:
/// DatagenFastPathsTest.TheHouseFrameIsSimsFrame.
sim::HouseObservation RenderHouseFrame(const sim::HouseScene& scene,
                                       const sim::HouseAgentPose& pose,
                                       const sim::HouseRenderOptions& options);

}  // namespace spatialcot::datagen::internal
