// What the navigation map shows: frontiers, the scene graph, the picture.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>

#include "spatialcot/scenegraph/navigation_map.h"

namespace spatialcot::scenegraph {

std::vector<SceneFrontier> NavigationMap::Frontiers() const { return FrontiersWithCells(nullptr); }

std::vector<int> NavigationMap::FrontierCellIds() const {
  std::vector<std::vector<int>> cells;
  const std::vector<SceneFrontier> fronts = FrontiersWithCells(&cells);
  std::vector<int> id(cells_.size(), -1);
  for (size_t f = 0; f < fronts.size(); ++f)
    for (int i : cells[f]) id[i] = fronts[f].id;
  return id;
}

std::vector<SceneFrontier> NavigationMap::FrontiersWithCells(
    std::vector<std::vector<int>>* cells_out) const {
  const int W = width_, H = height_;
  const auto unknown = [&](int c, int r) {
    return c < 0 || r < 0 || c >= W || r >= H ||
           cells_[size_t(r) * W + c] == uint8_t(MapCell::kUnknown);
  };
  std::vector<uint8_t> frontier(cells_.size(), 0);
  for (int r = 0; r < H; ++r) {
    for (int c = 0; c < W; ++c) {
      if (cells_[size_t(r) * W + c] != uint8_t(MapCell::kFree)) continue;
      frontier[size_t(r) * W + c] =
          unknown(c - 1, r) || unknown(c + 1, r) || unknown(c, r - 1) || unknown(c, r + 1);
    }
  }
  const double floor_z = -floor_.offset / std::max(1e-9, floor_.normal.z());
  std::vector<SceneFrontier> out;
  std::vector<std::vector<int>> out_cells;
  std::vector<int> stack, members;
  for (size_t seed = 0; seed < frontier.size(); ++seed) {
    if (frontier[seed] != 1) continue;
    frontier[seed] = 2;
    stack.assign(1, int(seed));
    members.clear();
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      members.push_back(i);
      const int c = i % W, r = i / W;
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          const int cc = c + dc, rr = r + dr;
          if (cc < 0 || rr < 0 || cc >= W || rr >= H) continue;
          const size_t j = size_t(rr) * W + cc;
          if (frontier[j] != 1) continue;
          frontier[j] = 2;
          stack.push_back(int(j));
        }
      }
    }
    if (int(members.size()) < options_.min_frontier_cells) continue;
    Vector2 mean = Vector2::Zero();
    std::map<uint32_t, int> votes;
    for (int i : members) {
      mean += CellCentre(MapIndex{i % W, i / W});
      if (region_label_[i] != 0) ++votes[region_label_[i]];
    }
    mean /= double(members.size());
    int nearest = members.front();
    for (int i : members) {
      const double d = (CellCentre(MapIndex{i % W, i / W}) - mean).squaredNorm();
      if (d < (CellCentre(MapIndex{nearest % W, nearest / W}) - mean).squaredNorm()) nearest = i;
    }
    SceneFrontier f;
    f.centroid_F = Vector3(mean.x(), mean.y(), floor_z);
    const Vector2 free_point = CellCentre(MapIndex{nearest % W, nearest / W});
    f.free_point_F = Vector3(free_point.x(), free_point.y(), floor_z);
    f.size_cells = int(members.size());
    f.size_m = f.size_cells * options_.resolution_m;
    uint32_t best_label = 0;
    int best_votes = 0;
    for (const auto& [label, n] : votes) {
      if (n > best_votes) best_label = label, best_votes = n;
    }
    const auto it = region_types_.find(best_label);
    if (it != region_types_.end()) f.region_label = it->second;
    out.push_back(std::move(f));
    out_cells.push_back(members);
  }
  std::vector<size_t> order(out.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](size_t i, size_t j) {
    const SceneFrontier &a = out[i], &b = out[j];
    return std::make_tuple(-a.size_cells, a.centroid_F.x(), a.centroid_F.y()) <
           std::make_tuple(-b.size_cells, b.centroid_F.x(), b.centroid_F.y());
  });
  std::vector<SceneFrontier> sorted;
  for (size_t k = 0; k < order.size(); ++k) {
    sorted.push_back(std::move(out[order[k]]));
    sorted.back().id = int(k);
    if (cells_out != nullptr) cells_out->push_back(std::move(out_cells[order[k]]));
  }
  return sorted;
}

SceneGraph NavigationMap::ToSceneGraph() const {
  SceneGraph g;
  g.frame = "world";
  // The floor with S's origin under W's origin and x along W's x: S is W's floor plane for a
  // level floor, so footprints are W's (x, y).
  SupportSurface floor = floor_;
  const Vector3 n = floor.normal;
  const Vector3 origin = -floor.offset * n;
  Vector3 x = Vector3::UnitX() - Vector3::UnitX().dot(n) * n;
  x.normalize();
  floor.X_FS = Isometry3::Identity();
  floor.X_FS.linear().col(0) = x;
  floor.X_FS.linear().col(1) = n.cross(x);
  floor.X_FS.linear().col(2) = n;
  floor.X_FS.translation() = origin;
  floor.hull_S.clear();
  g.support = floor;
  g.floor = floor;
  for (const MapObject& m : objects_) {
    SceneObject o;
    o.id = m.id;
    o.category = m.category;
    o.label = m.label;
    o.centroid_F = m.p_W;
    o.bbox_min_F = m.bbox_min_W;
    o.bbox_max_F = m.bbox_max_W;
    const Vector2 lo = m.bbox_min_W.head<2>(), hi = m.bbox_max_W.head<2>();
    SetFootprint(o, Polygon2{lo, Vector2(hi.x(), lo.y()), hi, Vector2(lo.x(), hi.y())});
    o.bottom_m = n.dot(m.bbox_min_W) + floor.offset;
    o.height_m = n.dot(m.bbox_max_W) + floor.offset;
    o.n_points = m.max_pixels;
    g.objects.push_back(std::move(o));
  }
  const double floor_z = -floor.offset / std::max(1e-9, n.z());
  std::map<uint32_t, std::vector<Vector2>> corners;
  const double h = 0.5 * options_.resolution_m;
  for (size_t i = 0; i < cells_.size(); ++i) {
    if (cells_[i] != uint8_t(MapCell::kFree) || region_label_[i] == 0) continue;
    const Vector2 c = CellCentre(MapIndex{int(i % width_), int(i / width_)});
    for (const Vector2& d : {Vector2(-h, -h), Vector2(h, -h), Vector2(h, h), Vector2(-h, h)})
      corners[region_label_[i]].push_back(c + d);
  }
  for (const MapRegion& r : regions()) {
    SceneRegion s;
    s.id = r.id;
    s.label = r.room_type;
    s.centroid_F = Vector3(r.centroid_W.x(), r.centroid_W.y(), floor_z);
    s.area_m2 = r.area_m2;
    s.outline_F = ConvexHull(corners[r.label]);
    g.regions.push_back(std::move(s));
  }
  g.frontiers = Frontiers();
  return g;
}

void NavigationMapImageOptions::Validate() const {
  if (pixels_per_cell < 1 || pixels_per_cell > 32) {
    throw std::invalid_argument("NavigationMapImageOptions: pixels_per_cell must be in [1, 32]");
  }
  if (crop_margin_cells < 0) {
    throw std::invalid_argument("NavigationMapImageOptions: crop_margin_cells must be >= 0");
  }
}

namespace {

using Rgb = std::array<uint8_t, 3>;

// A stable colour per name (FNV-1a hue), saturated, mid-bright.
Rgb HashedColour(const std::string& name) {
  uint32_t h = 2166136261u;
  for (unsigned char ch : name) h = (h ^ ch) * 16777619u;
  const double hue = (h % 360) / 60.0;
  const double x = 1.0 - std::abs(std::fmod(hue, 2.0) - 1.0);
  double r = 0, g = 0, b = 0;
  switch (int(hue)) {
    case 0:
      r = 1, g = x;
      break;
    case 1:
      r = x, g = 1;
      break;
    case 2:
      g = 1, b = x;
      break;
    case 3:
      g = x, b = 1;
      break;
    case 4:
      r = x, b = 1;
      break;
    default:
      r = 1, b = x;
      break;
  }
  return {uint8_t(40 + 180 * r), uint8_t(40 + 180 * g), uint8_t(40 + 180 * b)};
}

constexpr std::array<Rgb, 6> kFrontierPalette{
    {{230, 120, 0}, {0, 170, 80}, {200, 0, 160}, {0, 150, 220}, {190, 170, 0}, {220, 40, 40}}};

}  // namespace

ImageRgb8 DrawNavigationMap(const NavigationMap& map, const NavigationMapImageOptions& options) {
  options.Validate();
  const int k = options.pixels_per_cell;
  // The drawn window of cells: [c0, c1) x [r0, r1).
  int c0 = 0, r0 = 0, c1 = map.width(), r1 = map.height();
  if (options.crop_to_seen) {
    int lo_c = map.width(), lo_r = map.height(), hi_c = -1, hi_r = -1;
    for (int r = 0; r < map.height(); ++r)
      for (int c = 0; c < map.width(); ++c) {
        if (map.At(MapIndex{c, r}) == MapCell::kUnknown) continue;
        lo_c = std::min(lo_c, c), lo_r = std::min(lo_r, r);
        hi_c = std::max(hi_c, c), hi_r = std::max(hi_r, r);
      }
    if (hi_c >= 0) {
      const int m = options.crop_margin_cells;
      c0 = std::max(0, lo_c - m), r0 = std::max(0, lo_r - m);
      c1 = std::min(map.width(), hi_c + 1 + m), r1 = std::min(map.height(), hi_r + 1 + m);
    }
  }
  ImageRgb8 img(std::max(1, (c1 - c0) * k), std::max(1, (r1 - r0) * k), 128);
  const auto fill_cell = [&](int c, int r, const Rgb& rgb) {
    if (c < c0 || r < r0 || c >= c1 || r >= r1) return;
    const int v0 = (r1 - 1 - r) * k, u0 = (c - c0) * k;
    for (int v = v0; v < v0 + k; ++v)
      for (int u = u0; u < u0 + k; ++u) std::copy(rgb.begin(), rgb.end(), img.at(u, v));
  };
  for (int r = r0; r < r1; ++r) {
    for (int c = c0; c < c1; ++c) {
      const MapCell s = map.At(MapIndex{c, r});
      if (s == MapCell::kUnknown) continue;
      Rgb rgb = s == MapCell::kFree ? Rgb{255, 255, 255} : Rgb{0, 0, 0};
      if (s == MapCell::kFree && options.regions) {
        const std::string type = map.RegionAt(map.CellCentre(MapIndex{c, r}));
        if (!type.empty()) {
          const Rgb t = HashedColour(type);
          for (int i = 0; i < 3; ++i) rgb[i] = uint8_t((255 * 2 + t[i]) / 3);
        }
      }
      fill_cell(c, r, rgb);
    }
  }
  if (options.frontiers) {
    const std::vector<int> id = map.FrontierCellIds();
    for (size_t i = 0; i < id.size(); ++i) {
      if (id[i] < 0) continue;
      fill_cell(int(i % map.width()), int(i / map.width()),
                kFrontierPalette[size_t(id[i]) % kFrontierPalette.size()]);
    }
  }
  if (options.objects) {
    for (const MapObject& o : map.objects()) {
      const MapIndex lo = map.IndexAt(o.bbox_min_W.head<2>());
      const MapIndex hi = map.IndexAt(o.bbox_max_W.head<2>());
      const Rgb rgb = HashedColour(o.category);
      for (int r = lo.row; r <= hi.row; ++r)
        for (int c = lo.col; c <= hi.col; ++c)
          if (r == lo.row || r == hi.row || c == lo.col || c == hi.col) fill_cell(c, r, rgb);
    }
  }
  if (options.trajectory) {
    const std::vector<Vector2>& t = map.trajectory_W();
    for (size_t i = 0; i < t.size(); ++i) {
      const Vector2 a = t[i], b = t[std::min(i + 1, t.size() - 1)];
      const int steps = std::max(1, int((b - a).norm() / map.resolution_m()));
      for (int s = 0; s <= steps; ++s) {
        const MapIndex c = map.IndexAt(a + (b - a) * (double(s) / steps));
        fill_cell(c.col, c.row, Rgb{30, 60, 220});
      }
    }
  }
  return img;
}

}  // namespace spatialcot::scenegraph
