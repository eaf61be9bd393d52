#include "spatialcot/scenegraph/navigation_map.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>

namespace spatialcot::scenegraph {

void NavigationMapOptions::Validate() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("NavigationMapOptions: ") + what);
  };
  require(resolution_m > 0 && std::isfinite(resolution_m), "resolution_m must be finite and > 0");
  require(initial_extent_m >= resolution_m && std::isfinite(initial_extent_m),
          "initial_extent_m must be finite and >= resolution_m");
  require(grow_step_m >= resolution_m && std::isfinite(grow_step_m),
          "grow_step_m must be finite and >= resolution_m");
  require(min_obstacle_samples >= 1, "min_obstacle_samples must be >= 1");
  require(carve_stop_short_cells >= 0, "carve_stop_short_cells must be >= 0");
  require(robot_radius_m >= 0, "robot_radius_m must be >= 0");
  require(occupied_weight > 0, "occupied_weight must be > 0");
  require(min_frontier_cells >= 1, "min_frontier_cells must be >= 1");
  require(object_merge_distance_m >= 0, "object_merge_distance_m must be >= 0");
}

NavigationMap::NavigationMap(const NavigationMapOptions& options) : options_(options) {
  options_.Validate();
}

MapIndex NavigationMap::IndexAt(const Vector2& p_W) const {
  const Vector2 q = (p_W - origin_W_) / options_.resolution_m;
  return {int(std::floor(q.x())), int(std::floor(q.y()))};
}

Vector2 NavigationMap::CellCentre(const MapIndex& c) const {
  return origin_W_ + options_.resolution_m * Vector2(c.col + 0.5, c.row + 0.5);
}

MapCell NavigationMap::At(const MapIndex& c) const {
  if (!InBounds(c)) return MapCell::kUnknown;
  return static_cast<MapCell>(cells_[size_t(c.row) * width_ + c.col]);
}

MapCell NavigationMap::StateOf(size_t i) const {
  const int occ = occupied_views_[i], fr = free_views_[i];
  if (occ > 0 && options_.occupied_weight * occ >= fr) return MapCell::kOccupied;
  return fr > 0 ? MapCell::kFree : MapCell::kUnknown;
}

int NavigationMap::CountCells(MapCell state) const {
  return int(std::count(cells_.begin(), cells_.end(), uint8_t(state)));
}

void NavigationMap::GrowToHold(const Vector2& min_W, const Vector2& max_W) {
  const double res = options_.resolution_m;
  if (width_ == 0) {
    const Vector2 centre = 0.5 * (min_W + max_W);
    const int n = int(std::ceil(options_.initial_extent_m / res));
    origin_W_ = (centre / res).array().floor().matrix() * res - Vector2::Constant(0.5 * n * res);
    width_ = height_ = n;
    const size_t cells = size_t(n) * n;
    cells_.assign(cells, uint8_t(MapCell::kUnknown));
    free_views_.assign(cells, 0);
    occupied_views_.assign(cells, 0);
    region_label_.assign(cells, 0);
  }
  // Cells to add on each side, in whole grow steps.
  const int step = int(std::ceil(options_.grow_step_m / res));
  const auto cells_needed = [&](double gap_m) {
    return gap_m <= 0 ? 0 : step * int(std::ceil(gap_m / res / step));
  };
  const Vector2 far_W = origin_W_ + res * Vector2(width_, height_);
  const int left = cells_needed(origin_W_.x() - min_W.x());
  const int bottom = cells_needed(origin_W_.y() - min_W.y());
  const int right = cells_needed(max_W.x() - far_W.x());
  const int top = cells_needed(max_W.y() - far_W.y());
  if (left == 0 && bottom == 0 && right == 0 && top == 0) return;
  const int w = width_ + left + right, h = height_ + bottom + top;
  const auto regrid = [&](auto& v, auto fill) {
    std::decay_t<decltype(v)> out(size_t(w) * h, fill);
    for (int r = 0; r < height_; ++r) {
      std::copy(v.begin() + size_t(r) * width_, v.begin() + size_t(r + 1) * width_,
                out.begin() + size_t(r + bottom) * w + left);
    }
    v = std::move(out);
  };
  regrid(cells_, uint8_t(MapCell::kUnknown));
  regrid(free_views_, uint16_t(0));
  regrid(occupied_views_, uint16_t(0));
  regrid(region_label_, uint32_t(0));
  origin_W_ -= res * Vector2(left, bottom);
  width_ = w;
  height_ = h;
}

void NavigationMap::Integrate(const EgocentricView& view, const PinholeCamera& camera) {
  const Vector2 cam = camera.X_WC().translation().head<2>();
  Vector2 lo = cam - Vector2::Constant(options_.robot_radius_m + options_.resolution_m);
  Vector2 hi = cam + Vector2::Constant(options_.robot_radius_m + options_.resolution_m);
  for (const Vector2& p : view.floor_xy_W) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  for (const Vector2& p : view.obstacle_xy_W) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  // A cell of margin: a point on the grid's far edge would index one past it.
  GrowToHold(lo - Vector2::Constant(options_.resolution_m),
             hi + Vector2::Constant(options_.resolution_m));

  const size_t n = size_t(width_) * height_;
  const auto index = [&](const Vector2& p) {
    const MapIndex c = IndexAt(p);
    return size_t(c.row) * width_ + c.col;
  };
  // This view's evidence: obstacle samples per cell; 1 = floor sample seen, 2 = carved.
  std::vector<uint16_t> obstacles(n, 0);
  std::vector<uint8_t> free(n, 0);
  for (const Vector2& p : view.obstacle_xy_W) {
    uint16_t& o = obstacles[index(p)];
    if (o < 65535) ++o;
  }
  const auto seen_occupied = [&](size_t i) {
    return obstacles[i] >= options_.min_obstacle_samples;
  };
  std::vector<size_t> floor_cells;
  for (size_t k = 0; k < view.floor_xy_W.size(); ++k) {
    const size_t i = index(view.floor_xy_W[k]);
    if (free[i] == 0) floor_cells.push_back(i);
    free[i] = 1;
    if (k < view.floor_region.size() && view.floor_region[k] != 0 && !seen_occupied(i)) {
      region_label_[i] = view.floor_region[k];
    }
  }
  if (options_.carve_rays) {
    // Nearest first: a carved cell takes the region of the first ray over it, the one to the
    // nearest floor in that direction (the room the camera stands in, not one seen through a
    // door).
    const MapIndex cc = IndexAt(cam);
    const auto d2 = [&](size_t i) {
      const int64_t dc = int64_t(i % width_) - cc.col, dr = int64_t(i / width_) - cc.row;
      return dc * dc + dr * dr;
    };
    std::sort(floor_cells.begin(), floor_cells.end(), [&](size_t a, size_t b) {
      return std::make_pair(d2(a), a) < std::make_pair(d2(b), b);
    });
    CarveRays(cam, floor_cells, free);
  }
  // The robot's own disc: every cell whose square comes within robot_radius_m of the camera
  // (IsFreeForRobot's test), since the robot stands there.
  const MapIndex cc = IndexAt(cam);
  const int reach = int(std::ceil(options_.robot_radius_m / options_.resolution_m)) + 1;
  const double res = options_.resolution_m;
  for (int dr = -reach; dr <= reach; ++dr) {
    for (int dc = -reach; dc <= reach; ++dc) {
      const MapIndex c{cc.col + dc, cc.row + dr};
      const Vector2 corner = origin_W_ + res * Vector2(c.col, c.row);
      const Vector2 d = (corner - cam).cwiseMax(cam - corner - Vector2::Constant(res));
      if (!InBounds(c) || d.cwiseMax(0.0).norm() > options_.robot_radius_m) continue;
      free[size_t(c.row) * width_ + c.col] = 1;
    }
  }
  for (size_t i = 0; i < n; ++i) {
    if (seen_occupied(i)) {
      if (occupied_views_[i] < 65535) ++occupied_views_[i];
    } else if (free[i] != 0) {
      if (free_views_[i] < 65535) ++free_views_[i];
    } else {
      continue;
    }
    cells_[i] = uint8_t(StateOf(i));
  }
  for (const ViewRegion& r : view.regions) {
    if (r.label != 0 && !r.room_type.empty()) region_types_[r.label] = r.room_type;
  }
  FuseObjects(view);
  trajectory_W_.push_back(cam);
  floor_ = view.floor;
  ++steps_;
}

// Marks free (2) the cells along the segment from the camera's cell to each floor cell, but the
// last carve_stop_short_cells before it; cells with obstacles seen in this view are passed over
// (the ray went above a low obstacle), not freed. A carved cell without a region takes the
// region of the floor cell its ray ends on (the floor under the camera's blind spot).
void NavigationMap::CarveRays(const Vector2& cam, const std::vector<size_t>& floor_cells,
                              std::vector<uint8_t>& free) {
  const MapIndex a = IndexAt(cam);
  for (const size_t target : floor_cells) {
    const uint32_t region = region_label_[target];
    const int tc = int(target % width_), tr = int(target / width_);
    const int dc = tc - a.col, dr = tr - a.row;
    const int steps = std::max(std::abs(dc), std::abs(dr));
    for (int k = 0; k < steps - options_.carve_stop_short_cells; ++k) {
      const int c = a.col + int(std::lround(double(dc) * k / steps));
      const int r = a.row + int(std::lround(double(dr) * k / steps));
      const size_t i = size_t(r) * width_ + c;
      if (free[i] == 0) free[i] = 2;
      if (region_label_[i] == 0) region_label_[i] = region;
    }
  }
}

void NavigationMap::FuseObjects(const EgocentricView& view) {
  for (const ViewObject& v : view.objects) {
    MapObject* match = nullptr;
    double best = options_.object_merge_distance_m;
    for (MapObject& m : objects_) {
      if (view.segmented_by_labels) {
        if (m.label == v.label && m.category == v.category) match = &m;
      } else if (m.category == v.category) {
        const double d = (m.p_W.head<2>() - v.centroid_W.head<2>()).norm();
        if (d < best) best = d, match = &m;
      }
      if (view.segmented_by_labels && match != nullptr) break;
    }
    if (match == nullptr) {
      MapObject m;
      m.id = objects_.empty() ? 0 : objects_.back().id + 1;
      m.category = v.category;
      m.label = v.label;
      m.p_W = v.centroid_W;
      m.bbox_min_W = v.bbox_min_W;
      m.bbox_max_W = v.bbox_max_W;
      m.first_step = m.last_step = steps_;
      m.views = 1;
      m.max_pixels = v.pixels;
      m.total_pixels = v.pixels;
      objects_.push_back(std::move(m));
      continue;
    }
    const double w0 = double(match->total_pixels), w1 = double(v.pixels);
    match->p_W = (w0 * match->p_W + w1 * v.centroid_W) / (w0 + w1);
    match->bbox_min_W = match->bbox_min_W.cwiseMin(v.bbox_min_W);
    match->bbox_max_W = match->bbox_max_W.cwiseMax(v.bbox_max_W);
    match->last_step = steps_;
    if (match->views < 1 << 30) ++match->views;
    match->max_pixels = std::max(match->max_pixels, v.pixels);
    match->total_pixels += v.pixels;
  }
}

bool NavigationMap::IsFreeForRobot(const Vector2& p_W, double robot_radius_m,
                                   bool unknown_blocks) const {
  const double res = options_.resolution_m;
  const MapIndex lo = IndexAt(p_W - Vector2::Constant(robot_radius_m));
  const MapIndex hi = IndexAt(p_W + Vector2::Constant(robot_radius_m));
  for (int r = lo.row; r <= hi.row; ++r) {
    for (int c = lo.col; c <= hi.col; ++c) {
      // Distance from p_W to the cell's square.
      const Vector2 corner = origin_W_ + res * Vector2(c, r);
      const Vector2 d = (corner - p_W).cwiseMax(p_W - corner - Vector2::Constant(res));
      if (d.cwiseMax(0.0).norm() > robot_radius_m) continue;
      const MapCell s = At(MapIndex{c, r});
      if (s == MapCell::kOccupied || (unknown_blocks && s == MapCell::kUnknown)) return false;
    }
  }
  return true;
}

std::string NavigationMap::RegionAt(const Vector2& p_W) const {
  const uint32_t label = RegionLabelAt(p_W);
  const auto it = region_types_.find(label);
  return label == 0 || it == region_types_.end() ? "" : it->second;
}

uint32_t NavigationMap::RegionLabelAt(const Vector2& p_W) const {
  const MapIndex c = IndexAt(p_W);
  if (!InBounds(c) || At(c) != MapCell::kFree) return 0;
  return region_label_[size_t(c.row) * width_ + c.col];
}

std::vector<MapRegion> NavigationMap::regions() const {
  std::map<uint32_t, MapRegion> by_label;
  for (size_t i = 0; i < cells_.size(); ++i) {
    if (cells_[i] != uint8_t(MapCell::kFree) || region_label_[i] == 0) continue;
    MapRegion& r = by_label[region_label_[i]];
    ++r.cells;
    r.centroid_W += CellCentre(MapIndex{int(i % width_), int(i / width_)});
  }
  std::vector<MapRegion> out;
  for (auto& [label, r] : by_label) {
    r.id = int(out.size());
    r.label = label;
    const auto it = region_types_.find(label);
    if (it != region_types_.end()) r.room_type = it->second;
    r.centroid_W /= r.cells;
    r.area_m2 = r.cells * options_.resolution_m * options_.resolution_m;
    out.push_back(r);
  }
  return out;
}

}  // namespace spatialcot::scenegraph
