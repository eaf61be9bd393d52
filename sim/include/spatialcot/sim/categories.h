// Object categories of the tabletop world (docs/tasks.md): the core vocabulary's names, plurals,
// groups and shapes (core/vocabulary.h), with the world's own real-world size ranges, render
// colours and whether other objects may stand on them.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "spatialcot/core/footprint.h"
#include "spatialcot/core/geometry.h"
#include "spatialcot/core/vocabulary.h"

namespace spatialcot::sim {

/// A category of the world. name, plural, group, shape and stackable are the core vocabulary's
/// (TabletopCategories); the rest is the world's.
struct CategoryInfo {
  /// Singular name as used in instructions ("cutting board"); ids use underscores.
  std::string name;
  std::string plural;
  /// One of core CategoryGroups(): "dining", "desk" or "kitchen".
  std::string group;
  ShapeType shape = ShapeType::kBox;
  /// Size ranges in metres: box extents along its x, y, z; cylinder (diameter, diameter, height).
  Vector3 min_size_m = Vector3::Constant(0.05);
  Vector3 max_size_m = Vector3::Constant(0.1);
  /// Render colour.
  std::array<uint8_t, 3> rgb{128, 128, 128};
  /// Other objects may be placed on its top surface.
  bool can_support = false;
  /// Usable in `stack` / `tidy_desk` tasks (book, notebook, plate, bowl, saucer, box, cutting
  /// board).
  bool stackable = false;
};

/// All categories of the core vocabulary, in its order (docs/tasks.md).
const std::vector<CategoryInfo>& Categories();
/// nullptr when unknown. Accepts the name with spaces or underscores ("cutting_board").
const CategoryInfo* FindCategory(std::string_view name);
/// Throws std::out_of_range when unknown.
const CategoryInfo& GetCategory(std::string_view name);

/// "cutting board" -> "cutting_board" (core's).
using ::spatialcot::CategoryIdStem;
/// The category of an object id "cutting_board_2" -> "cutting board" (nullptr when none).
const CategoryInfo* CategoryOfId(std::string_view id);

}  // namespace spatialcot::sim
