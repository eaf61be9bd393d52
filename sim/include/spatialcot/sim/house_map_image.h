// The top-down picture of a house map (Cairo): rooms coloured by type (darker where the robot
// cannot stand), walls, doors, windows, objects, room labels (docs/sim.md, "House world").
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "spatialcot/core/image.h"
#include "spatialcot/sim/house_map.h"

namespace spatialcot::sim {

struct HouseMapImageOptions {
  double pixels_per_m = 40.0;
  /// Room type and navigable area written at each room's centre.
  bool labels = true;
  /// The objects' footprints (false: rooms, walls, doors and windows only, for a view that
  /// shows the objects as far as a robot has seen them).
  bool objects = true;
  /// Throws std::invalid_argument naming the bad option.
  void Validate() const;
};

/// The colour of a room type on the map (a fixed palette; unknown types share one colour).
std::array<uint8_t, 3> RoomTypeColour(const std::string& room_type);

/// The map seen from above: x to the right, z up (house.h). Same map and options give the same
/// pixels.
ImageRgb8 DrawHouseMap(const HouseMap& map, const HouseMapImageOptions& options = {});

}  // namespace spatialcot::sim
