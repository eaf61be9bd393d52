// Egocentric perception and the navigation map (scenegraph/egocentric.h, navigation_map.h) on
// frames rendered in ProcTHOR tiny-val houses (sim links into this test only; the scenegraph
// library never sees sim). Ground truth: the house's HouseMap with robot radius 0 (cells on a
// room's floor that no wall or object box touches) and the house's objects.
#include "spatialcot/scenegraph/egocentric.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <optional>
#include <set>

#include "../data_files.h"
#include "spatialcot/scenegraph/navigation_map.h"
#include "spatialcot/sim/house.h"
#include "spatialcot/sim/house_map.h"
#include "spatialcot/sim/house_render.h"

namespace spatialcot::scenegraph {
namespace {

constexpr double kPi = std::numbers::pi;

const std::vector<sim::House>* TinyVal() {
  static const std::optional<std::vector<sim::House>> houses = []() {
    std::optional<std::vector<sim::House>> out;
    const Result<std::filesystem::path> path = FindDataFile("houses/procthor/tiny-val.jsonl.gz");
    if (!path.ok()) return out;
    const Result<sim::AssetDatabase> db = sim::AssetDatabase::Read(sim::DefaultAssetDatabasePath());
    if (!db.ok()) return out;
    const Result<sim::HouseFile> file = sim::ReadHouseFile(*path, *db);
    if (file.ok()) out = file->houses;
    return out;
  }();
  return houses ? &*houses : nullptr;
}

#define TINY_VAL_OR_SKIP(var)                                                            \
  SPATIALCOT_DATA_OR_SKIP(var##_path, "houses/procthor/tiny-val.jsonl.gz");              \
  const std::vector<sim::House>* var##_ptr = TinyVal();                                  \
  if (var##_ptr == nullptr) GTEST_SKIP() << "tiny-val or its asset database unreadable"; \
  const std::vector<sim::House>& var = *var##_ptr

// One house with what the tests need.
struct World {
  const sim::House* house;
  sim::HouseScene scene;
  sim::HouseMap nav;    // robot radius 0.18: where the agent may stand
  sim::HouseMap truth;  // robot radius 0: free floor
  sim::HouseSensorLabels labels;
  explicit World(const sim::House& h)
      : house(&h),
        scene(sim::HouseScene::Build(h)),
        nav(sim::HouseMap::Build(h)),
        truth(sim::HouseMap::Build(h,
                                   [] {
                                     sim::HouseMapOptions o;
                                     o.robot_radius_m = 0.0;
                                     return o;
                                   }())),
        labels(sim::HouseSensorLabelsOf(scene)) {}

  // The agent's suggested start when navigable, else the first navigable cell.
  sim::HouseAgentPose Start() const {
    if (house->has_agent_start && nav.IsNavigable(house->agent_start_F)) {
      return {house->agent_start_F, house->agent_start_yaw_rad, 0.0};
    }
    return {nav.CellCentre(nav.NavigableCells().front()), 0.0, 0.0};
  }
  EgocentricOptions Options(bool by_labels = true) const {
    EgocentricOptions o;
    o.segment_by_labels = by_labels;
    o.label_categories = labels.label_categories;
    o.label_regions = labels.label_regions;
    return o;
  }
  struct Frame {
    sim::HouseObservation obs;
    EgocentricView view;
  };
  Frame See(const sim::HouseAgentPose& pose, const EgocentricOptions& o, uint64_t seed) const {
    sim::HouseRenderOptions ro;
    ro.seed = seed;
    Frame f{sim::RenderHouse(scene, pose, ro), {}};
    Result<EgocentricView> v = PerceiveEgocentric(f.obs.cloud, f.obs.camera, o);
    EXPECT_TRUE(v.ok()) << v.status();
    if (v.ok()) f.view = std::move(*v);
    return f;
  }
  // 12 x 30 degrees in place from `pose`, integrated into `map`.
  void TurnInPlace(const sim::HouseAgentPose& pose, const EgocentricOptions& o,
                   NavigationMap& map) const {
    for (int k = 0; k < 12; ++k) {
      sim::HouseAgentPose p = pose;
      p.yaw_rad += k * kPi / 6;
      const Frame f = See(p, o, uint64_t(k));
      map.Integrate(f.view, f.obs.camera);
    }
  }
  // True when a blocked cell of the radius-0 truth lies within `margin_m` of p.
  bool BlockedNear(const Vector2& p, double margin_m) const {
    const double res = truth.options().resolution_m;
    const int reach = int(std::ceil(margin_m / res)) + 1;
    const solvers::GridCell c = truth.CellAt(p);
    for (int dr = -reach; dr <= reach; ++dr)
      for (int dc = -reach; dc <= reach; ++dc) {
        const solvers::GridCell n{c.col + dc, c.row + dr};
        if ((truth.CellCentre(n) - p).norm() > margin_m + 0.71 * res) continue;
        if (!truth.IsNavigable(n)) return true;
      }
    return false;
  }
};

// Houses of tiny-val used for map checks (every 4th: different sizes and layouts).
const std::vector<int> kHouses = {0, 4, 8, 12, 16};

TEST(Egocentric, FloorIsFoundLevelAtZero) {
  TINY_VAL_OR_SKIP(houses);
  int views = 0;
  for (int h : kHouses) {
    const World w(houses[h]);
    for (int k = 0; k < 4; ++k) {
      for (double tilt : {0.0, -kPi / 6}) {
        sim::HouseAgentPose p = w.Start();
        p.yaw_rad += k * kPi / 2;
        p.tilt_rad = tilt;
        const World::Frame f = w.See(p, w.Options(), uint64_t(k));
        if (!f.view.floor_found) continue;  // a wall filling the view: the fallback
        ++views;
        const SupportSurface& fl = f.view.floor;
        const Vector3 under = fl.X_FS.translation();
        EXPECT_NEAR(under.z(), 0.0, 0.01) << "house " << h << " heading " << k;
        EXPECT_GT(fl.normal.z(), std::cos(0.5 * kPi / 180)) << "house " << h;
      }
    }
  }
  EXPECT_GE(views, 30);  // of 40
}

TEST(Egocentric, ObjectsInViewHaveTheirCategoryAndPosition) {
  TINY_VAL_OR_SKIP(houses);
  int checked = 0;
  for (int h : kHouses) {
    const World w(houses[h]);
    for (int k = 0; k < 12; k += 3) {
      sim::HouseAgentPose p = w.Start();
      p.yaw_rad += k * kPi / 6;
      const World::Frame f = w.See(p, w.Options(), uint64_t(k));
      for (const ViewObject& o : f.view.objects) {
        ASSERT_GT(o.label, 0u);
        const sim::HouseInstance& inst = w.scene.instances()[o.label - 1];
        ASSERT_EQ(inst.surface, sim::HouseSurface::kObject);
        const sim::HouseObject& truth = houses[h].objects[inst.index];
        EXPECT_EQ(o.category, truth.type);
        const double off = SignedDistanceToPolygon(truth.Footprint(), o.centroid_W.head<2>());
        EXPECT_LE(off, 0.3) << truth.type << " in house " << h;
        EXPECT_GE(o.centroid_W.z(), truth.bottom_m() - 0.3);
        EXPECT_LE(o.centroid_W.z(), truth.top_m() + 0.3);
        EXPECT_GE(o.pixels, w.Options().min_object_pixels);
        // The image point names the object: its pixel carries the object's label.
        const int u = int(o.image_point_norm.x() * f.obs.camera.width_px());
        const int v = int(o.image_point_norm.y() * f.obs.camera.height_px());
        EXPECT_EQ(f.obs.label_image[size_t(v) * f.obs.camera.width_px() + u], o.label);
        EXPECT_EQ(f.view.ClassAt(u, v), PixelClass::kObject);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 20);
}

TEST(Egocentric, RegionsAndDoorsInView) {
  TINY_VAL_OR_SKIP(houses);
  int regions = 0, doors = 0;
  for (int h : kHouses) {
    const World w(houses[h]);
    for (int k = 0; k < 12; k += 2) {
      sim::HouseAgentPose p = w.Start();
      p.yaw_rad += k * kPi / 6;
      const World::Frame f = w.See(p, w.Options(), uint64_t(k));
      for (const ViewRegion& r : f.view.regions) {
        ASSERT_GT(r.label, 0u);
        const sim::HouseInstance& inst = w.scene.instances()[r.label - 1];
        ASSERT_EQ(inst.surface, sim::HouseSurface::kFloor);
        EXPECT_EQ(r.room_type, houses[h].rooms[inst.index].type);
        EXPECT_TRUE(
            PolygonContains(houses[h].rooms[inst.index].floor_F, r.centroid_W.head<2>(), 0.3));
        const int u = int(r.image_point_norm.x() * f.view.width);
        const int v = int(r.image_point_norm.y() * f.view.height);
        EXPECT_EQ(f.view.ClassAt(u, v), PixelClass::kFloor);
        // The floor pixel nearest a floor pixel is itself.
        const std::optional<Vector2> q =
            NearestPixelOfClass(f.view, r.image_point_norm, PixelClass::kFloor);
        ASSERT_TRUE(q.has_value());
        EXPECT_NEAR((*q - r.image_point_norm).norm(), 0.0, 1e-12);
        ++regions;
      }
      for (const ViewDoor& d : f.view.doors) {
        const sim::HouseInstance& inst = w.scene.instances()[d.label - 1];
        ASSERT_EQ(inst.surface, sim::HouseSurface::kDoorFrame);
        const sim::HouseDoor& door = houses[h].doors[inst.index];
        EXPECT_LE(DistanceToSegment(d.floor_point_W.head<2>(), door.start_F, door.end_F), 0.3);
        ++doors;
      }
    }
  }
  EXPECT_GT(regions, 20);
  EXPECT_GT(doors, 0);
}

// Map precision over a turn in place: free cells are free floor, occupied cells lie within the
// robot's radius of an obstacle, and the room around the agent is mapped.
TEST(NavigationMap, TurnInPlaceAgreesWithGroundTruth) {
  TINY_VAL_OR_SKIP(houses);
  for (int h : kHouses) {
    const World w(houses[h]);
    NavigationMap map;
    const sim::HouseAgentPose start = w.Start();
    w.TurnInPlace(start, w.Options(), map);
    int free = 0, free_ok = 0, occupied = 0, occupied_ok = 0;
    for (int r = 0; r < map.height(); ++r) {
      for (int c = 0; c < map.width(); ++c) {
        const Vector2 p = map.CellCentre({c, r});
        const MapCell s = map.At(MapIndex{c, r});
        if (s == MapCell::kFree) {
          ++free;
          free_ok += w.truth.IsNavigable(p);
        } else if (s == MapCell::kOccupied) {
          ++occupied;
          occupied_ok += w.BlockedNear(p, 0.18);
        }
      }
    }
    ASSERT_GT(free, 1000) << "house " << h;
    EXPECT_GT(double(free_ok) / free, 0.99) << "house " << h << ": " << free_ok << "/" << free;
    EXPECT_GT(double(occupied_ok) / occupied, 0.98)
        << "house " << h << ": " << occupied_ok << "/" << occupied;
    // Recall: where the agent could stand within 3 m in its own room.
    const int room = houses[h].RoomAt(start.p_F);
    int near = 0, near_free = 0;
    for (const solvers::GridCell& c : w.nav.NavigableCells()) {
      const Vector2 p = w.nav.CellCentre(c);
      if ((p - start.p_F).norm() > 3.0 || houses[h].RoomAt(p) != room) continue;
      ++near;
      near_free += map.At(p) == MapCell::kFree;
    }
    EXPECT_GT(double(near_free) / near, 0.8) << "house " << h << ": " << near_free << "/" << near;
    // The room the agent stands in is known by its type.
    EXPECT_EQ(map.RegionAt(start.p_F), houses[h].rooms[room].type) << "house " << h;
    EXPECT_TRUE(map.IsFreeForRobot(start.p_F, 0.18, true)) << "house " << h;
  }
}

TEST(NavigationMap, FrontiersLieBetweenFreeAndUnknown) {
  TINY_VAL_OR_SKIP(houses);
  const World w(houses[kHouses[1]]);
  NavigationMap map;
  w.TurnInPlace(w.Start(), w.Options(), map);
  const std::vector<SceneFrontier> fronts = map.Frontiers();
  ASSERT_FALSE(fronts.empty());
  const std::vector<int> ids = map.FrontierCellIds();
  std::vector<int> count(fronts.size(), 0);
  for (size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] < 0) continue;
    const MapIndex c{int(i % map.width()), int(i / map.width())};
    ASSERT_EQ(map.At(c), MapCell::kFree);
    const bool next_to_unknown = map.At(MapIndex{c.col - 1, c.row}) == MapCell::kUnknown ||
                                 map.At(MapIndex{c.col + 1, c.row}) == MapCell::kUnknown ||
                                 map.At(MapIndex{c.col, c.row - 1}) == MapCell::kUnknown ||
                                 map.At(MapIndex{c.col, c.row + 1}) == MapCell::kUnknown;
    EXPECT_TRUE(next_to_unknown);
    ++count[ids[i]];
  }
  for (size_t f = 0; f < fronts.size(); ++f) {
    EXPECT_EQ(fronts[f].id, int(f));
    EXPECT_EQ(count[f], fronts[f].size_cells);
    EXPECT_GE(fronts[f].size_cells, map.options().min_frontier_cells);
    EXPECT_EQ(map.At(Vector2(fronts[f].free_point_F.head<2>())), MapCell::kFree);
    if (f > 0) {
      EXPECT_GE(fronts[f - 1].size_cells, fronts[f].size_cells);
    }
  }
}

TEST(NavigationMap, FusesObjectsAcrossViews) {
  TINY_VAL_OR_SKIP(houses);
  const World w(houses[kHouses[0]]);
  NavigationMap map;
  w.TurnInPlace(w.Start(), w.Options(), map);
  ASSERT_GT(map.objects().size(), 3u);
  std::set<uint32_t> labels;
  for (const MapObject& o : map.objects()) {
    EXPECT_TRUE(labels.insert(o.label).second) << "label " << o.label << " twice";
    const sim::HouseObject& truth =
        houses[kHouses[0]].objects[w.scene.instances()[o.label - 1].index];
    EXPECT_EQ(o.category, truth.type);
    EXPECT_LE(SignedDistanceToPolygon(truth.Footprint(), o.p_W.head<2>()), 0.3) << truth.type;
    EXPECT_LE(o.first_step, o.last_step);
    EXPECT_GE(o.views, 1);
  }
  const SceneGraph g = map.ToSceneGraph();
  EXPECT_EQ(g.frame, "world");
  ASSERT_TRUE(g.floor.has_value());
  EXPECT_EQ(g.objects.size(), map.objects().size());
  EXPECT_FALSE(g.regions.empty());
  EXPECT_EQ(g.frontiers.size(), map.Frontiers().size());
  const Json j = ToJson(g);
  EXPECT_TRUE(j.contains("floor"));
  EXPECT_TRUE(j.contains("regions"));
  EXPECT_TRUE(j.contains("frontiers"));
  EXPECT_FALSE(ToJson(SceneGraph{}).contains("regions"));  // tabletop JSON unchanged
}

TEST(NavigationMap, IsDeterministic) {
  TINY_VAL_OR_SKIP(houses);
  const World w(houses[kHouses[2]]);
  NavigationMap a, b;
  w.TurnInPlace(w.Start(), w.Options(false), a);
  w.TurnInPlace(w.Start(), w.Options(false), b);
  EXPECT_EQ(a.cells(), b.cells());
  ASSERT_EQ(a.objects().size(), b.objects().size());
  for (size_t i = 0; i < a.objects().size(); ++i) {
    EXPECT_EQ(a.objects()[i].p_W, b.objects()[i].p_W);
  }
  const ImageRgb8 ia = DrawNavigationMap(a), ib = DrawNavigationMap(b);
  EXPECT_EQ(ia.data, ib.data);
  EXPECT_EQ(ia.width, a.width() * 4);
}

// Geometric mode: the large pieces of furniture in view (blocking the robot, standing on the
// floor, at least 8000 visible pixels) are found by clusters: a cluster's bounds overlap the
// object's footprint (detected), and one named by its category lies within 0.5 m of it (named;
// clusters of touching objects carry one name, so naming is the weaker figure).
TEST(Egocentric, GeometricModeFindsTheLargeObjects) {
  TINY_VAL_OR_SKIP(houses);
  int large = 0, detected = 0, named = 0;
  for (int h : kHouses) {
    const World w(houses[h]);
    for (int k = 0; k < 12; k += 2) {
      sim::HouseAgentPose p = w.Start();
      p.yaw_rad += k * kPi / 6;
      const World::Frame f = w.See(p, w.Options(false), uint64_t(k));
      for (const auto& [index, pixels] : sim::VisibleObjectPixels(w.scene, f.obs)) {
        const sim::HouseObject& o = houses[h].objects[index];
        if (pixels < 8000 || o.parent >= 0 || !sim::ObjectBlocksRobot(o, sim::HouseMapOptions{}))
          continue;
        ++large;
        bool d = false, n = false;
        const Polygon2 fp = o.Footprint();
        for (const ViewObject& v : f.view.objects) {
          const Polygon2 box{v.bbox_min_W.head<2>(), Vector2(v.bbox_max_W.x(), v.bbox_min_W.y()),
                             v.bbox_max_W.head<2>(), Vector2(v.bbox_min_W.x(), v.bbox_max_W.y())};
          d = d || ConvexPolygonSeparation(MakeCounterClockwise(fp), box) < 0.0;
          n = n ||
              (v.category == o.type && SignedDistanceToPolygon(fp, v.centroid_W.head<2>()) <= 0.5);
        }
        detected += d;
        named += n;
      }
    }
  }
  ASSERT_GT(large, 10);
  EXPECT_GE(double(detected) / large, 0.85) << detected << "/" << large;
  EXPECT_GE(double(named) / large, 0.6) << named << "/" << large;
  std::printf("geometric mode: %d large objects, %d detected, %d named\n", large, detected, named);
}

// tiny-val house 1 has an exterior door at y = 8 m with nothing beyond it (no floor, no wall):
// looking down through it, the sensor has no return where floor would be, and that is an
// obstacle for the map, not unknown space forever.
TEST(Egocentric, NoReturnWhereTheFloorWouldBeIsAnObstacle) {
  TINY_VAL_OR_SKIP(houses);
  const World w(houses[1]);
  const sim::HouseAgentPose pose{{2.933, 7.629}, 81.0 * kPi / 180, -kPi / 3};
  auto beyond = [](const std::vector<Vector2>& xy) {
    return std::count_if(xy.begin(), xy.end(), [](const Vector2& p) {
      return p.y() > 8.1 && p.y() < 9.0 && p.x() > 2.7 && p.x() < 3.2;
    });
  };
  const World::Frame f = w.See(pose, w.Options(), 0);
  EXPECT_EQ(beyond(f.view.floor_xy_W), 0);
  EXPECT_GT(beyond(f.view.obstacle_xy_W), 1000) << beyond(f.view.obstacle_xy_W);
  EgocentricOptions off = w.Options();
  off.missing_floor_margin_m = -1.0;
  const World::Frame g = w.See(pose, off, 0);
  EXPECT_EQ(beyond(g.view.obstacle_xy_W), 0) << beyond(f.view.obstacle_xy_W);
  // On the map the doorway's far side is occupied, not a frontier.
  NavigationMap map;
  map.Integrate(f.view, f.obs.camera);
  EXPECT_EQ(map.At(Vector2(2.95, 8.6)), MapCell::kOccupied);
  NavigationMap open;
  open.Integrate(g.view, g.obs.camera);
  EXPECT_EQ(open.At(Vector2(2.95, 8.6)), MapCell::kUnknown);
}

TEST(Egocentric, BadInputIsAnError) {
  const PinholeCamera cam(CameraIntrinsics::FromFieldOfView(8, 6, 1.2), Isometry3::Identity());
  EgocentricOptions o;
  PointCloud empty;
  EXPECT_EQ(PerceiveEgocentric(empty, cam, o).status().code(), StatusCode::kInvalidArgument);
  PointCloud flat;
  flat.width = 48;
  flat.height = 1;
  flat.points.resize(48);
  EXPECT_EQ(PerceiveEgocentric(flat, cam, o).status().code(), StatusCode::kInvalidArgument);
  PointCloud small;
  small.width = 4;
  small.height = 3;
  small.points.resize(12);
  EXPECT_EQ(PerceiveEgocentric(small, cam, o).status().code(), StatusCode::kInvalidArgument);
  PointCloud ok;
  ok.width = 8;
  ok.height = 6;
  ok.points.resize(48);  // all NaN: an empty view, not an error
  Isometry3 bad = Isometry3::Identity();
  bad.translation().x() = std::nan("");
  const PinholeCamera nan_cam(CameraIntrinsics::FromFieldOfView(8, 6, 1.2), bad);
  EXPECT_EQ(PerceiveEgocentric(ok, nan_cam, o).status().code(), StatusCode::kInvalidArgument);
  const Result<EgocentricView> v = PerceiveEgocentric(ok, cam, o);
  ASSERT_TRUE(v.ok());
  EXPECT_FALSE(v->floor_found);
  EXPECT_EQ(v->n_samples, 0);
  EXPECT_EQ(v->pixel_class.size(), 48u);
  EXPECT_FALSE(NearestPixelOfClass(*v, Vector2(0.5, 0.5), PixelClass::kFloor).has_value());
  EgocentricView hand;
  hand.width = 4;
  hand.height = 2;
  hand.pixel_class.assign(8, uint8_t(PixelClass::kWall));
  hand.pixel_class[7] = uint8_t(PixelClass::kFloor);  // u = 3, v = 1
  const std::optional<Vector2> q = NearestPixelOfClass(hand, Vector2(0, 0), PixelClass::kFloor);
  ASSERT_TRUE(q.has_value());
  EXPECT_DOUBLE_EQ(q->x(), 3.5 / 4);
  EXPECT_DOUBLE_EQ(q->y(), 1.5 / 2);
  o.pixel_stride = 0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  EgocentricOptions o2;
  o2.obstacle_min_height_m = 0.01;  // below the floor tolerance
  EXPECT_THROW(o2.Validate(), std::invalid_argument);
  NavigationMapOptions m;
  m.resolution_m = 0;
  EXPECT_THROW(NavigationMap{m}, std::invalid_argument);
}

// A synthetic view: floor points on a ring, an obstacle wall: the map grows to hold far views and
// keeps what it saw.
TEST(NavigationMap, GrowsAndKeepsCells) {
  NavigationMapOptions mo;
  mo.initial_extent_m = 2.0;
  mo.grow_step_m = 1.0;
  NavigationMap map(mo);
  const auto view_at = [](const Vector2& c) {
    EgocentricView v;
    for (int k = 0; k < 40; ++k) v.floor_xy_W.push_back(c + Vector2(0.5 + 0.02 * k, 0.0));
    for (int k = 0; k < 4; ++k) v.obstacle_xy_W.push_back(c + Vector2(1.52, 0.0));
    return v;
  };
  const auto cam_at = [](const Vector2& c) {
    Isometry3 X = Isometry3::Identity();
    X.translation() = Vector3(c.x(), c.y(), 0.88);
    return PinholeCamera(CameraIntrinsics{}, X);
  };
  map.Integrate(view_at({0, 0}), cam_at({0, 0}));
  EXPECT_EQ(map.At(Vector2(1.0, 0.01)), MapCell::kFree);
  EXPECT_EQ(map.At(Vector2(0.3, 0.01)), MapCell::kFree);  // carved along the ray
  EXPECT_EQ(map.At(Vector2(1.53, 0.01)), MapCell::kOccupied);
  EXPECT_EQ(map.At(Vector2(0.0, 1.0)), MapCell::kUnknown);
  map.Integrate(view_at({10, -7}), cam_at({10, -7}));
  EXPECT_EQ(map.At(Vector2(1.0, 0.01)), MapCell::kFree);
  EXPECT_EQ(map.At(Vector2(11.0, -6.99)), MapCell::kFree);
  EXPECT_EQ(map.At(Vector2(11.53, -6.99)), MapCell::kOccupied);
  EXPECT_FALSE(map.IsFreeForRobot(Vector2(11.4, -6.99), 0.18, false));
  EXPECT_TRUE(map.IsFreeForRobot(Vector2(11.0, -6.99), 0.01, true));
  EXPECT_FALSE(map.IsFreeForRobot(Vector2(11.0, -6.5), 0.1, true));  // unknown there
  EXPECT_EQ(map.steps(), 2);
  EXPECT_EQ(map.trajectory_W().size(), 2u);
}

// A cell seen occupied once and as floor by many views is voted free, and occupied_views()
// still says an obstacle was seen there (what the robot's checked moves keep clear of).
TEST(NavigationMap, RemembersACellSeenOccupiedThatTheVotesCallFree) {
  NavigationMap map;
  const auto cam_at = [](const Vector2& c) {
    Isometry3 X = Isometry3::Identity();
    X.translation() = Vector3(c.x(), c.y(), 0.88);
    return PinholeCamera(CameraIntrinsics{}, X);
  };
  const Vector2 jamb(1.02, 0.02);
  EgocentricView near;
  for (int k = 0; k < 4; ++k) near.obstacle_xy_W.push_back(jamb);
  map.Integrate(near, cam_at({0, 0}));
  ASSERT_EQ(map.At(jamb), MapCell::kOccupied);
  EgocentricView far;
  far.floor_xy_W.push_back(jamb);
  for (int k = 0; k < 3; ++k) map.Integrate(far, cam_at({0, 0}));
  EXPECT_EQ(map.At(jamb), MapCell::kFree);
  const MapIndex c = map.IndexAt(jamb);
  EXPECT_EQ(map.occupied_views()[size_t(c.row) * map.width() + c.col], 1);
}

TEST(HouseSensorLabels, NameEveryInstanceAndRoomFloors) {
  TINY_VAL_OR_SKIP(houses);
  const sim::HouseScene scene = sim::HouseScene::Build(houses[0]);
  const sim::HouseSensorLabels l = sim::HouseSensorLabelsOf(scene);
  ASSERT_EQ(l.label_categories.size(), scene.instances().size());
  int floors = 0;
  for (size_t i = 0; i < scene.instances().size(); ++i) {
    const sim::HouseInstance& inst = scene.instances()[i];
    const uint32_t label = uint32_t(i + 1);
    EXPECT_EQ(l.label_categories.at(label), scene.categories()[inst.category]);
    if (inst.surface == sim::HouseSurface::kFloor) {
      ++floors;
      EXPECT_EQ(l.label_categories.at(label), "floor");
      EXPECT_EQ(l.label_regions.at(label), houses[0].rooms[inst.index].type);
    } else if (inst.surface != sim::HouseSurface::kCeiling) {
      EXPECT_EQ(l.label_regions.count(label), 0u);
    }
  }
  EXPECT_EQ(floors, int(houses[0].rooms.size()));
}

}  // namespace
}  // namespace spatialcot::scenegraph
