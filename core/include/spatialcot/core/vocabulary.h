// The tabletop category vocabulary, once: each category's name, plural, group, footprint shape and
// whether `stack` / `tidy_desk` tasks may name it. The world (sim categories: sizes, colours), the
// reasoners (vlm: their own size priors and synonyms) and docs/tasks.md's table all read it.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "spatialcot/core/footprint.h"

namespace spatialcot {

/// One category as instructions name it.
struct TabletopCategory {
  /// Singular, words separated by spaces ("cutting board"); object ids use underscores.
  std::string name;
  std::string plural;
  /// One of CategoryGroups() ("dining things").
  std::string group;
  ShapeType shape = ShapeType::kBox;
  /// Several stack on one another and `stack` / `tidy_desk` tasks may name it (flat tops: plate,
  /// bowl, saucer, book, notebook, cutting board, box).
  bool stackable = false;
};

/// All categories, in the order of docs/tasks.md.
const std::vector<TabletopCategory>& TabletopCategories();
/// The category named `name`: singular or plural, spaces or underscores ("cutting_boards");
/// nullptr when unknown.
const TabletopCategory* FindTabletopCategory(std::string_view name);

/// The groups instructions name ("dining", "desk", "kitchen"), in the order of docs/tasks.md.
const std::vector<std::string>& CategoryGroups();
bool IsCategoryGroup(std::string_view word);

/// "cutting board" -> "cutting_board" (the stem of object ids).
std::string CategoryIdStem(std::string_view name);

}  // namespace spatialcot
