#include "spatialcot/core/vocabulary.h"

#include <algorithm>

namespace spatialcot {
namespace {

std::vector<TabletopCategory> MakeCategories() {
  constexpr ShapeType B = ShapeType::kBox;
  constexpr ShapeType C = ShapeType::kCylinder;
  constexpr bool kStack = true;
  return {
      {"plate", "plates", "dining", C, kStack},
      {"bowl", "bowls", "dining", C, kStack},
      {"cup", "cups", "dining", C, false},
      {"saucer", "saucers", "dining", C, kStack},
      {"glass", "glasses", "dining", C, false},
      {"fork", "forks", "dining", B, false},
      {"knife", "knives", "dining", B, false},
      {"spoon", "spoons", "dining", B, false},
      {"napkin", "napkins", "dining", B, false},
      {"book", "books", "desk", B, kStack},
      {"notebook", "notebooks", "desk", B, kStack},
      {"laptop", "laptops", "desk", B, false},
      {"pen", "pens", "desk", B, false},
      {"mouse", "mice", "desk", B, false},
      {"phone", "phones", "desk", B, false},
      {"stapler", "staplers", "desk", B, false},
      {"mug", "mugs", "desk", C, false},
      {"apple", "apples", "kitchen", C, false},
      {"orange", "oranges", "kitchen", C, false},
      {"banana", "bananas", "kitchen", B, false},
      {"bottle", "bottles", "kitchen", C, false},
      {"can", "cans", "kitchen", C, false},
      {"jar", "jars", "kitchen", C, false},
      {"cutting board", "cutting boards", "kitchen", B, kStack},
      {"box", "boxes", "kitchen", B, kStack},
  };
}

}  // namespace

const std::vector<TabletopCategory>& TabletopCategories() {
  static const std::vector<TabletopCategory> categories = MakeCategories();
  return categories;
}

const TabletopCategory* FindTabletopCategory(std::string_view name) {
  std::string spaced(name);
  std::replace(spaced.begin(), spaced.end(), '_', ' ');
  for (const auto& c : TabletopCategories()) {
    if (c.name == spaced || c.plural == spaced) return &c;
  }
  return nullptr;
}

const std::vector<std::string>& CategoryGroups() {
  static const std::vector<std::string> groups = {"dining", "desk", "kitchen"};
  return groups;
}

bool IsCategoryGroup(std::string_view word) {
  const auto& g = CategoryGroups();
  return std::find(g.begin(), g.end(), word) != g.end();
}

std::string CategoryIdStem(std::string_view name) {
  std::string s(name);
  std::replace(s.begin(), s.end(), ' ', '_');
  return s;
}

}  // namespace spatialcot
