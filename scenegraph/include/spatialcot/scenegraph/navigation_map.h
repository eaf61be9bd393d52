// The navigation map accumulated over an episode from egocentric views (egocentric.h): a 2-D grid
// in the world frame's floor plane (x, y of W, z up) with free, occupied and unknown cells, the
// frontiers (free cells next to unknown ones, clustered), the objects seen (fused across views)
// and the rooms as far as seen (docs/scenegraph.md, "Egocentric perception and the navigation
// map"). Cells follow solvers::OccupancyGrid: row-major, column along x, row along y, `origin_W`
// the corner of cell (0, 0).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "spatialcot/core/camera.h"
#include "spatialcot/core/geometry.h"
#include "spatialcot/core/image.h"
#include "spatialcot/core/scene_graph.h"
#include "spatialcot/scenegraph/egocentric.h"

namespace spatialcot::scenegraph {

/// The state of a cell (the values of NavigationMap::cells()).
enum class MapCell : uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

/// A cell index: column (x) and row (y).
struct MapIndex {
  int col = 0;
  int row = 0;
  friend bool operator==(const MapIndex&, const MapIndex&) = default;
};

/// Settings. Lengths in metres. Validate() throws std::invalid_argument naming the bad field.
struct NavigationMapOptions {
  double resolution_m = 0.05;
  /// The grid starts as a square of this side centred on the first view (its camera and points)
  /// and grows on any side, in steps of grow_step_m, to hold every later view (origin_W moves
  /// by whole cells, so a cell keeps its place in W).
  double initial_extent_m = 20.0;
  double grow_step_m = 5.0;
  /// Per view, a cell is seen occupied when at least this many obstacle samples fall in it (one
  /// noisy sample does not block a cell).
  int min_obstacle_samples = 2;
  /// Free space: the cells of the floor samples, and the cells along the floor-plane segment
  /// from the camera to each floor sample's cell (the ray to a floor point passes over free
  /// floor); the last carve_stop_short_cells cells before the sample's cell are not carved
  /// (depth noise may put a floor sample just behind a wall's foot).
  bool carve_rays = true;
  int carve_stop_short_cells = 1;
  /// The disc the robot stands on (this radius around the camera) is free.
  double robot_radius_m = 0.18;
  /// Over views, a cell is occupied when occupied_weight x (views that saw it occupied) >= (views
  /// that saw it free) and at least one saw it occupied; otherwise free when some view saw it
  /// free; otherwise unknown. A view that sees a cell occupied does not also count it free.
  double occupied_weight = 2.0;
  /// Frontier clusters with fewer cells are dropped.
  int min_frontier_cells = 6;
  /// Objects of views segmented by labels are matched by instance label; otherwise (geometric
  /// mode) an object is a map object of the same category whose centroid is closer than this
  /// (floor plane), else a new one.
  double object_merge_distance_m = 0.6;

  void Validate() const;
};

/// An object seen, fused over the views (W).
struct MapObject {
  int id = 0;
  std::string category;
  uint32_t label = 0;
  /// Pixel-weighted mean of the views' centroids; union of their bounds.
  Vector3 p_W = Vector3::Zero();
  Vector3 bbox_min_W = Vector3::Zero();
  Vector3 bbox_max_W = Vector3::Zero();
  /// Integrate() calls (0-based) when first and last seen; views seen in; most pixels in a view.
  int first_step = 0;
  int last_step = 0;
  int views = 0;
  int max_pixels = 0;
  /// Sum of its pixels over the views (the weight of p_W).
  int64_t total_pixels = 0;
};

/// A room as far as seen: the free cells whose floor carried its region label.
struct MapRegion {
  int id = 0;
  /// The floor instance label (0: floor without label).
  uint32_t label = 0;
  /// Room type ("" unknown).
  std::string room_type;
  int cells = 0;
  double area_m2 = 0.0;
  Vector2 centroid_W = Vector2::Zero();
};

/// The map. A value type (copyable); deterministic: the same views give the same map.
class NavigationMap {
 public:
  /// Throws std::invalid_argument for invalid options.
  explicit NavigationMap(const NavigationMapOptions& options = {});

  /// Adds one view seen from `camera` (the view's X_WC; only its centre is used, the view's
  /// points are already in W).
  void Integrate(const EgocentricView& view, const PinholeCamera& camera);

  // --- grid ---
  int width() const { return width_; }
  int height() const { return height_; }
  double resolution_m() const { return options_.resolution_m; }
  /// Corner of cell (0, 0), W.
  const Vector2& origin_W() const { return origin_W_; }
  /// Row-major MapCell values (width x height).
  const std::vector<uint8_t>& cells() const { return cells_; }
  /// Per cell (row-major, like cells()), the number of views that saw an obstacle in it: a cell
  /// the views agree is free may still have been seen occupied (a door jamb seen from near, floor
  /// beside it seen from afar).
  const std::vector<uint16_t>& occupied_views() const { return occupied_views_; }
  bool InBounds(const MapIndex& c) const {
    return c.col >= 0 && c.row >= 0 && c.col < width_ && c.row < height_;
  }
  /// Out-of-bounds cells are unknown.
  MapCell At(const MapIndex& c) const;
  MapCell At(const Vector2& p_W) const { return At(IndexAt(p_W)); }
  MapIndex IndexAt(const Vector2& p_W) const;
  Vector2 CellCentre(const MapIndex& c) const;
  /// True when no cell within robot_radius_m of p_W (cells whose square comes that close) is
  /// occupied, nor unknown when `unknown_blocks`.
  bool IsFreeForRobot(const Vector2& p_W, double robot_radius_m, bool unknown_blocks) const;
  int CountCells(MapCell state) const;

  // --- what has been seen ---
  /// Free cells 4-adjacent to an unknown one, in 8-connected clusters of at least
  /// min_frontier_cells; ordered by size (largest first), then position. In W (z = floor).
  std::vector<SceneFrontier> Frontiers() const;
  /// Per cell (row-major) the id of the frontier it belongs to (as in Frontiers()), -1 none.
  std::vector<int> FrontierCellIds() const;
  const std::vector<MapObject>& objects() const { return objects_; }
  /// Rooms as far as seen, ordered by label.
  std::vector<MapRegion> regions() const;
  /// The room type of the free cell at p_W ("" unknown or not free); RegionLabelAt its floor
  /// instance label (0 none).
  std::string RegionAt(const Vector2& p_W) const;
  uint32_t RegionLabelAt(const Vector2& p_W) const;
  /// The cameras' floor points, one per Integrate().
  const std::vector<Vector2>& trajectory_W() const { return trajectory_W_; }
  int steps() const { return steps_; }
  /// The floor of the last view (W).
  const SupportSurface& floor() const { return floor_; }

  /// The map as a scene graph in W: floor (also the support), objects (footprint = the xy of
  /// their bounds), regions (outline = convex hull of their cells), frontiers.
  SceneGraph ToSceneGraph() const;

  const NavigationMapOptions& options() const { return options_; }

 private:
  void GrowToHold(const Vector2& min_W, const Vector2& max_W);
  void FuseObjects(const EgocentricView& view);
  void CarveRays(const Vector2& cam_W, const std::vector<size_t>& floor_cells,
                 std::vector<uint8_t>& free);
  MapCell StateOf(size_t i) const;
  std::vector<SceneFrontier> FrontiersWithCells(std::vector<std::vector<int>>* cells) const;

  NavigationMapOptions options_;
  int width_ = 0;
  int height_ = 0;
  Vector2 origin_W_ = Vector2::Zero();
  std::vector<uint8_t> cells_;
  /// Per cell: views that saw it free / occupied; floor instance label last seen on it.
  std::vector<uint16_t> free_views_;
  std::vector<uint16_t> occupied_views_;
  std::vector<uint32_t> region_label_;
  std::map<uint32_t, std::string> region_types_;
  std::vector<MapObject> objects_;
  std::vector<Vector2> trajectory_W_;
  SupportSurface floor_;
  int steps_ = 0;
};

/// How DrawNavigationMap draws.
struct NavigationMapImageOptions {
  /// Pixels per cell side.
  int pixels_per_cell = 4;
  bool frontiers = true;
  bool objects = true;
  bool trajectory = true;
  /// Tint free cells by room type (the map's room types).
  bool regions = false;
  /// Draw only the bounds of the known cells, grown by crop_margin_cells (the whole grid when
  /// nothing is known).
  bool crop_to_seen = false;
  int crop_margin_cells = 10;
  void Validate() const;
};

/// The map seen from above, x right and y up the page: unknown grey, free white, occupied black,
/// frontiers in one colour each (a fixed palette), objects as filled squares of their bounds'
/// footprint in a colour per category (hashed), the trajectory in blue. Same map, same pixels.
ImageRgb8 DrawNavigationMap(const NavigationMap& map,
                            const NavigationMapImageOptions& options = {});

}  // namespace spatialcot::scenegraph
