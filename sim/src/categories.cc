#include "spatialcot/sim/categories.h"

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace spatialcot::sim {
namespace {

// What the world adds to a category of the core vocabulary (core/vocabulary.h).
struct WorldData {
  const char* name;
  Vector3 min_size;
  Vector3 max_size;
  std::array<uint8_t, 3> rgb;
  bool support;
};

std::vector<CategoryInfo> MakeCategories() {
  using V = Vector3;
  // Real-world sizes (metres): box x (width), y (length), z (height); cylinder diameter, height.
  const WorldData data[] = {
      {"plate", V(0.24, 0.24, 0.020), V(0.28, 0.28, 0.028), {236, 236, 228}, true},
      {"bowl", V(0.14, 0.14, 0.060), V(0.18, 0.18, 0.080), {214, 120, 64}, true},
      {"cup", V(0.075, 0.075, 0.080), V(0.090, 0.090, 0.100), {58, 108, 204}, false},
      {"saucer", V(0.13, 0.13, 0.015), V(0.16, 0.16, 0.020), {222, 204, 168}, true},
      {"glass", V(0.060, 0.060, 0.120), V(0.080, 0.080, 0.150), {160, 214, 236}, false},
      {"fork", V(0.022, 0.17, 0.010), V(0.030, 0.20, 0.015), {150, 154, 168}, false},
      {"knife", V(0.018, 0.20, 0.008), V(0.024, 0.23, 0.012), {96, 100, 112}, false},
      {"spoon", V(0.030, 0.15, 0.010), V(0.040, 0.18, 0.015), {196, 198, 210}, false},
      {"napkin", V(0.14, 0.14, 0.005), V(0.18, 0.18, 0.010), {226, 86, 96}, true},
      {"book", V(0.15, 0.22, 0.025), V(0.20, 0.27, 0.050), {140, 36, 44}, true},
      {"notebook", V(0.15, 0.21, 0.010), V(0.18, 0.25, 0.020), {240, 200, 52}, true},
      {"laptop", V(0.30, 0.21, 0.018), V(0.34, 0.24, 0.025), {72, 74, 84}, true},
      {"pen", V(0.010, 0.13, 0.010), V(0.015, 0.15, 0.015), {30, 60, 170}, false},
      {"mouse", V(0.060, 0.10, 0.030), V(0.070, 0.12, 0.040), {44, 44, 50}, false},
      {"phone", V(0.070, 0.14, 0.008), V(0.078, 0.16, 0.010), {24, 24, 30}, false},
      {"stapler", V(0.040, 0.14, 0.050), V(0.050, 0.17, 0.060), {196, 40, 36}, false},
      {"mug", V(0.080, 0.080, 0.090), V(0.090, 0.090, 0.110), {244, 150, 36}, false},
      {"apple", V(0.070, 0.070, 0.070), V(0.085, 0.085, 0.085), {204, 28, 40}, false},
      {"orange", V(0.070, 0.070, 0.070), V(0.085, 0.085, 0.085), {252, 140, 16}, false},
      {"banana", V(0.040, 0.17, 0.035), V(0.050, 0.20, 0.040), {246, 222, 60}, false},
      {"bottle", V(0.060, 0.060, 0.20), V(0.080, 0.080, 0.28), {36, 150, 76}, false},
      {"can", V(0.066, 0.066, 0.115), V(0.067, 0.067, 0.123), {150, 40, 130}, false},
      {"jar", V(0.080, 0.080, 0.10), V(0.100, 0.100, 0.14), {150, 100, 56}, false},
      {"cutting board", V(0.30, 0.20, 0.015), V(0.40, 0.28, 0.020), {196, 150, 96}, true},
      {"box", V(0.15, 0.12, 0.08), V(0.25, 0.20, 0.15), {170, 124, 72}, true},
  };
  std::vector<CategoryInfo> out;
  for (const TabletopCategory& t : TabletopCategories()) {
    const WorldData* d = nullptr;
    for (const WorldData& w : data)
      if (t.name == w.name) d = &w;
    if (d == nullptr) {
      // A category of the vocabulary the world cannot make: a broken invariant, found at once.
      std::fprintf(stderr, "sim categories: no sizes for the category '%s'\n", t.name.c_str());
      std::abort();
    }
    CategoryInfo c;
    c.name = t.name;
    c.plural = t.plural;
    c.group = t.group;
    c.shape = t.shape;
    c.min_size_m = d->min_size;
    c.max_size_m = d->max_size;
    c.rgb = d->rgb;
    c.can_support = d->support;
    c.stackable = t.stackable;
    out.push_back(c);
  }
  return out;
}

}  // namespace

const std::vector<CategoryInfo>& Categories() {
  static const std::vector<CategoryInfo> categories = MakeCategories();
  return categories;
}

const CategoryInfo* FindCategory(std::string_view name) {
  std::string spaced(name);
  for (char& c : spaced)
    if (c == '_') c = ' ';
  for (const auto& c : Categories())
    if (c.name == spaced) return &c;
  return nullptr;
}

const CategoryInfo& GetCategory(std::string_view name) {
  const CategoryInfo* c = FindCategory(name);
  if (c == nullptr) throw std::out_of_range("unknown category '" + std::string(name) + "'");
  return *c;
}

const CategoryInfo* CategoryOfId(std::string_view id) {
  // Strip a trailing "_<digits>".
  size_t end = id.size();
  while (end > 0 && std::isdigit(static_cast<unsigned char>(id[end - 1]))) --end;
  if (end < id.size() && end > 0 && id[end - 1] == '_') {
    if (const CategoryInfo* c = FindCategory(id.substr(0, end - 1))) return c;
  }
  return FindCategory(id);
}

}  // namespace spatialcot::sim
