// What the reasoner is told of the current view (vlm::NavigationView): regions, frontiers and
// doors in view, visible objects, and what the robot's map remembers out of view. All from the
// robot's perception and map, never the house's ground truth.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "objectnav/episode.h"
#include "spatialcot/core/words.h"

namespace spatialcot::planner::objectnav {
namespace {

}  // namespace

std::optional<Vector2> NavEpisode::BackProject(const Vector2& xy_norm) const {
  if (!view_ || !PinholeCamera::InImage(xy_norm)) return std::nullopt;
  const Vector2 uv = camera_estimate_.NormalizedToPixel(xy_norm);
  const int u = std::clamp(static_cast<int>(std::floor(uv.x())), 0, view_->width - 1);
  const int v = std::clamp(static_cast<int>(std::floor(uv.y())), 0, view_->height - 1);
  const SupportSurface& floor = view_->floor;
  const Plane plane{floor.normal, floor.offset};
  if (view_->ClassAt(u, v) == scenegraph::PixelClass::kFloor) {
    const CloudPoint& q = observation_->cloud.points[size_t(v) * view_->width + u];
    if (std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z)) {
      const Vector3 p_W = camera_estimate_.X_WC() * Vector3(q.x, q.y, q.z);
      return p_W.head<2>();
    }
  }
  const Result<Vector3> p_W = camera_estimate_.NormalizedToPlane(xy_norm, plane);
  if (!p_W.ok()) return std::nullopt;
  return p_W->head<2>();
}

vlm::NavigationView NavEpisode::BuildNavigationView() const {
  vlm::NavigationView nav;
  nav.target_object = TargetWords();
  const Vector2 robot = estimate_.p_F;
  auto distance = [&](const Vector2& p) { return (p - robot).norm(); };
  auto bearing = [&](const Vector2& p) {
    const Vector2 d = p - robot;
    return WrapAngle(std::atan2(d.y(), d.x()) - estimate_.yaw_rad);
  };
  // Where an image point of a floor place is, when the view shows that floor there.
  auto in_view = [&](const Vector2& p_W) -> std::optional<Vector2> {
    const Result<Vector2> xy = camera_estimate_.ProjectToNormalized(Vector3(p_W.x(), p_W.y(), 0.0));
    if (!xy.ok() || !PinholeCamera::InImage(*xy)) return std::nullopt;
    const Vector2 uv = camera_estimate_.NormalizedToPixel(*xy);
    const int u = std::clamp(static_cast<int>(uv.x()), 0, view_->width - 1);
    const int v = std::clamp(static_cast<int>(uv.y()), 0, view_->height - 1);
    if (view_->ClassAt(u, v) != scenegraph::PixelClass::kFloor) return std::nullopt;
    return *xy;
  };
  auto visited_near = [&](const Vector2& p) {
    for (const Vector2& q : visited_subgoals_F_) {
      if ((q - p).norm() < 1.0) return true;
    }
    return false;
  };
  for (const scenegraph::ViewRegion& r : view_->regions) {
    vlm::NavigationView::Region region;
    region.room_type = r.room_type;
    region.point_norm = r.image_point_norm;
    region.navigable = true;
    Vector2 p = r.centroid_W.head<2>();
    // The region's place to go to is a far part of its floor in view (a person pointing at a
    // room points into it, not at the floor just ahead): its floor sample at the
    // region_point_quantile of their distances.
    std::vector<std::pair<double, Vector2>> samples;
    for (size_t i = 0; i < view_->floor_xy_W.size(); ++i) {
      if (view_->floor_region[i] == r.label) {
        samples.emplace_back(distance(view_->floor_xy_W[i]), view_->floor_xy_W[i]);
      }
    }
    if (!samples.empty()) {
      const size_t k = std::min(samples.size() - 1,
                                static_cast<size_t>(options_.region_point_quantile * samples.size()));
      std::nth_element(samples.begin(), samples.begin() + static_cast<long>(k), samples.end(),
                       [](const auto& a, const auto& b) { return a.first < b.first; });
      if (const auto xy = in_view(samples[k].second)) {
        region.point_norm = *xy;
        p = samples[k].second;
      }
    }
    region.distance_m = distance(p);
    region.explored = visited_near(p);
    nav.regions.push_back(region);
  }
  const std::string target = NormalizeWords(episode_.target_type);
  auto set_aside = [&](const std::string& category, const Vector3& p_W) {
    return NormalizeWords(category) == target && SetAside(p_W.head<2>());
  };
  for (const scenegraph::ViewObject& o : view_->objects) {
    if (o.category.empty() || o.pixels < options_.recognize_min_pixels) continue;
    if (set_aside(o.category, o.centroid_W)) continue;
    nav.visible_objects.emplace_back(o.category, o.image_point_norm);
  }
  std::set<uint32_t> labels_in_view;
  for (const scenegraph::ViewObject& o : view_->objects) labels_in_view.insert(o.label);
  for (const scenegraph::MapObject& o : map_.objects()) {
    if (o.category.empty() || (o.label != 0 && labels_in_view.count(o.label))) continue;
    if (set_aside(o.category, o.p_W)) continue;
    nav.remembered_objects.push_back({o.category, distance(o.p_W.head<2>()), bearing(o.p_W.head<2>())});
  }
  // A frontier is in view where its floor point projects into the image, also when something
  // in front hides that floor (a bed, a wall it lies behind): turning would not show it better,
  // and going to its image point reaches it (BackProject meets the floor plane there when the
  // pixel is not floor). Only frontiers out of the image are remembered ones to turn to.
  auto in_image = [&](const Vector2& p_W) -> std::optional<Vector2> {
    const Result<Vector2> xy = camera_estimate_.ProjectToNormalized(Vector3(p_W.x(), p_W.y(), 0.0));
    if (!xy.ok() || !PinholeCamera::InImage(*xy)) return std::nullopt;
    return *xy;
  };
  // Frontiers are offered where the robot can get to them (a reachable cell with its planning
  // clearance within frontier_reach_m of the frontier's free point), at their path distance:
  // one behind a bed or across a gap narrower than the robot is no place to go.
  const solvers::OccupancyGrid clear = ClearanceGrid(PlanningGrid(), robot, motion_);
  const solvers::GridDistanceField from_robot(clear, {clear.CellAt(robot)});
  auto path_distance = [&](const Vector2& p) -> std::optional<double> {
    const double r = options_.frontier_reach_m;
    const solvers::GridCell lo = clear.CellAt(p - Vector2::Constant(r));
    const solvers::GridCell hi = clear.CellAt(p + Vector2::Constant(r));
    std::optional<double> best;
    for (int row = lo.row; row <= hi.row; ++row) {
      for (int col = lo.col; col <= hi.col; ++col) {
        const solvers::GridCell c{col, row};
        if (!clear.InBounds(c) || !from_robot.Reachable(c)) continue;
        const double gap = (clear.CellCenter(c) - p).norm();
        if (gap > r) continue;
        const double d = from_robot.Distance(c) + gap;
        if (!best || d < *best) best = d;
      }
    }
    return best;
  };
  const std::vector<SceneFrontier> frontiers = map_.Frontiers();
  for (const SceneFrontier& f : frontiers) {
    const Vector2 p = f.free_point_F.head<2>();
    const std::optional<double> d = path_distance(p);
    if (!d) continue;
    if (const auto xy = in_image(p)) {
      nav.frontiers.push_back({*xy, f.region_label, f.size_m, *d, bearing(p)});
    } else {
      nav.remembered_frontiers.push_back({bearing(p), *d, f.region_label, f.size_m});
    }
  }
  nav.current_room_type = map_.RegionAt(robot);
  const uint32_t here = map_.RegionLabelAt(robot);
  for (const auto& [label, p] : look_arounds_) {
    if ((here != 0 && label == here) || (p - robot).norm() <= options_.look_around_near_m) {
      nav.looked_around_here = true;
    }
  }
  for (const scenegraph::ViewDoor& d : view_->doors) {
    const Vector2 p = d.floor_point_W.head<2>();
    vlm::NavigationView::Door door;
    const Result<Vector2> xy = camera_estimate_.ProjectToNormalized(d.floor_point_W);
    door.point_norm = xy.ok() && PinholeCamera::InImage(*xy) ? *xy : d.image_point_norm;
    door.room_type_here = nav.current_room_type;
    const Vector2 dir = (p - robot).normalized();
    door.room_type_beyond = map_.RegionAt(p + 0.6 * dir);
    door.distance_m = distance(p);
    door.bearing_rad = bearing(p);
    nav.doors.push_back(door);
  }
  // A room type is explored when the robot has stood in a room of it and the map shows no
  // frontier of that room longer than min_open_frontier_m left to explore.
  for (const std::string& room : rooms_stood_in_) {
    double open_m = 0.0;
    for (const SceneFrontier& f : frontiers) {
      if (f.region_label == room) open_m += f.size_m;
    }
    if (open_m < options_.explored_room_max_frontier_m) nav.rooms_visited.push_back(room);
  }
  return nav;
}

}  // namespace spatialcot::planner::objectnav
