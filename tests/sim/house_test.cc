// The house world: loading ProcTHOR houses (tiny-val from ../shared/data, hand-written JSON),
// maps and exact geodesic fields on a hand-made house, the agent, the map picture and the CLI.
#include "spatialcot/sim/house.h"

#include <gtest/gtest.h>

#include "../cli_helpers.h"
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <queue>
#include <set>
#include <sstream>

#include "spatialcot/core/image.h"
#include "spatialcot/core/io.h"
#include "spatialcot/core/random.h"
#include "spatialcot/sim/house_agent.h"
#include "spatialcot/sim/house_map.h"
#include "spatialcot/sim/house_map_image.h"

namespace spatialcot::sim {
namespace {

using ::spatialcot::test::RunCli;
using ::spatialcot::test::Bytes;

namespace fs = std::filesystem;
using solvers::GridCell;

constexpr double kSqrt2 = std::numbers::sqrt2;
const double kInf = std::numeric_limits<double>::infinity();

// The ProcTHOR folder (FindDataFile: $SPATIALCOT_DATA, data/, ../shared/data); the repository's
// data/ path when no folder has it, so that the tests skip naming it.
fs::path ProcthorDir() {
  const Result<fs::path> found = FindDataFile("houses/procthor/tiny-val.jsonl.gz");
  return found.ok() ? found->parent_path() : fs::path("data/houses/procthor");
}
fs::path TinyVal() { return ProcthorDir() / "tiny-val.jsonl.gz"; }

// The shared asset database and tiny-val, loaded once. Absent data skips the tests; data that
// is present but fails to load fails them.
struct TinyValData {
  bool present = false;
  Status status;
  HouseFile file;
};

const TinyValData& TinyValLoad() {
  static const TinyValData data = [] {
    TinyValData d;
    const fs::path assets = ProcthorDir() / "asset-database.json";
    d.present = fs::exists(TinyVal()) && fs::exists(assets);
    if (!d.present) return d;
    const Result<AssetDatabase> db = AssetDatabase::Read(assets);
    if (!db.ok()) {
      d.status = db.status();
      return d;
    }
    Result<HouseFile> f = ReadHouseFile(TinyVal(), *db);
    if (f.ok()) {
      d.file = std::move(f).value();
    } else {
      d.status = f.status();
    }
    return d;
  }();
  return data;
}

const HouseFile* TinyValHouses() { return &TinyValLoad().file; }

// The default (0.18 m robot, 5 cm) map of each tiny-val house, built once for all tests.
const HouseMap& TinyValMap(size_t i) {
  static std::vector<std::unique_ptr<HouseMap>> maps;
  if (maps.empty()) maps.resize(TinyValHouses()->houses.size());
  if (!maps[i]) maps[i] = std::make_unique<HouseMap>(HouseMap::Build(TinyValHouses()->houses[i]));
  return *maps[i];
}

#define SKIP_WITHOUT_TINY_VAL()                                                     \
  if (!TinyValLoad().present)                                                       \
    GTEST_SKIP() << "ProcTHOR tiny-val not found under " << ProcthorDir()           \
                 << " (configure with -DSPATIALCOT_SHARED_DATA_DIR=... or provide " \
                    "../shared/data/houses/procthor)";                              \
  ASSERT_TRUE(TinyValLoad().status.ok()) << TinyValLoad().status;                   \
  ASSERT_FALSE(TinyValHouses()->houses.empty())

TEST(HouseLoad, EveryTinyValHouseLoads) {
  SKIP_WITHOUT_TINY_VAL();
  const HouseFile& file = *TinyValHouses();
  ASSERT_EQ(file.summary.lines, 20);
  ASSERT_EQ(file.houses.size(), 20u);
  EXPECT_TRUE(file.refused.empty()) << file.refused.front();
  EXPECT_EQ(file.summary.missing_assets, 0);  // the README: none in tiny-val
  for (const House& h : file.houses) {
    SCOPED_TRACE(h.name);
    EXPECT_FALSE(h.rooms.empty());
    EXPECT_FALSE(h.walls.empty());
    EXPECT_FALSE(h.objects.empty());
    for (const HouseRoom& r : h.rooms) EXPECT_GT(r.AreaM2(), 1.0) << r.id;
    for (const HouseWall& w : h.walls) {
      EXPECT_GT(w.height_m, 2.0) << w.id;
      for (const WallOpening& o : w.openings) {
        EXPECT_GE(o.start_m, 0.0);
        EXPECT_LE(o.end_m, w.LengthM() + 1e-9);
        EXPECT_LT(o.start_m, o.end_m);
      }
    }
    for (size_t i = 0; i < h.objects.size(); ++i) {
      const HouseObject& o = h.objects[i];
      EXPECT_LT(o.parent, static_cast<int>(i));
      EXPECT_FALSE(o.size_estimated);
      EXPECT_GT(o.size_m.minCoeff(), 0.0) << o.asset_id;
    }
    // Every door opens its wall(s): each appears as an opening of at least one wall.
    std::set<int> opened;
    for (const HouseWall& w : h.walls) {
      for (const WallOpening& o : w.openings) {
        if (o.kind == OpeningKind::kDoor) opened.insert(o.door);
      }
    }
    EXPECT_EQ(opened.size(), h.doors.size());
    EXPECT_TRUE(h.has_agent_start);
  }
}

TEST(HouseLoad, FramesFollowProcthor) {
  SKIP_WITHOUT_TINY_VAL();
  const House& h = TinyValHouses()->houses[0];
  // Line 0's first object: Fridge_23 at (0.3996, 1.0191, 17.8456), rotation.y = 90 degrees.
  const HouseObject& fridge = h.objects[0];
  EXPECT_EQ(fridge.type, "Fridge");
  EXPECT_EQ(fridge.asset_id, "Fridge_23");
  EXPECT_NEAR(fridge.p_F.x(), 0.39958, 1e-4);
  EXPECT_NEAR(fridge.p_F.y(), 17.84564, 1e-4);
  EXPECT_NEAR(fridge.yaw_rad, -std::numbers::pi / 2, 1e-12);
  // Standing on the floor: ProcTHOR positions are box centres.
  EXPECT_NEAR(fridge.bottom_m(), 0.0, 1e-3);
  // Its children (eggs, a potato, a tomato) follow it with its index as parent.
  EXPECT_EQ(h.objects[1].parent, 0);
  EXPECT_EQ(h.objects[1].type, "Egg");
  // metadata.agent rotation.y = 0 faces +z: heading pi/2.
  EXPECT_NEAR(h.agent_start_yaw_rad, std::numbers::pi / 2, 1e-12);
  EXPECT_EQ(h.RoomAt(fridge.p_F), 0);  // room|2, the kitchen, is the first room
  EXPECT_EQ(h.rooms[0].type, "Kitchen");
}

const char* kSmallAssets = R"({
  "Sofa": [
    {"assetId": "Sofa_1", "objectType": "Sofa", "primaryProperty": "Moveable",
     "boundingBox": {"x": 2.0, "y": 0.8, "z": 1.0}},
    {"assetId": "Sofa_2", "objectType": "Sofa", "primaryProperty": "Moveable",
     "boundingBox": {"x": 1.8, "y": 0.9, "z": 0.9}},
    {"assetId": "Sofa_3", "objectType": "Sofa", "primaryProperty": "Moveable",
     "boundingBox": {"x": 2.2, "y": 1.0, "z": 1.1}}],
  "Mug": [
    {"assetId": "Mug_1", "objectType": "Mug", "primaryProperty": "CanPickup",
     "boundingBox": {"x": 0.1, "y": 0.1, "z": 0.1}},
    {"assetId": "Mug_2", "objectType": "Mug", "primaryProperty": "CanPickup",
     "boundingBox": {"x": 0.12, "y": 0.14, "z": 0.08}}]
})";

// A one-room house (4 x 3 m) with the given objects JSON.
std::string OneRoomHouse(const std::string& objects) {
  return R"({"rooms": [{"id": "room|1", "roomType": "Bedroom", "floorPolygon": [
      {"x": 0, "y": 0, "z": 0}, {"x": 4, "y": 0, "z": 0}, {"x": 4, "y": 0, "z": 3},
      {"x": 0, "y": 0, "z": 3}]}],
    "walls": [{"id": "wall|1|0|0|4|0", "roomId": "room|1", "polygon": [
      {"x": 0, "y": 0, "z": 0}, {"x": 4, "y": 0, "z": 0}, {"x": 0, "y": 2.5, "z": 0},
      {"x": 4, "y": 2.5, "z": 0}]}],
    "doors": [], "windows": [], "objects": )" +
         objects + "}";
}

TEST(HouseLoad, MissingAssetsAreTypedFromTheIdAndSizedFromTheirType) {
  const Result<AssetDatabase> db = AssetDatabase::Parse(kSmallAssets);
  ASSERT_TRUE(db.ok()) << db.status();
  const std::string objects = R"([
    {"id": "1|0", "assetId": "Sofa_99", "position": {"x": 2, "y": 0.45, "z": 1},
     "rotation": {"x": 0, "y": 0, "z": 0},
     "children": [
       {"id": "1|0|0", "assetId": "Mug_1", "position": {"x": 2, "y": 0.95, "z": 1},
        "rotation": {"x": 0, "y": 180, "z": 0}},
       {"id": "1|0|1", "assetId": "Dish_Sponge_7", "position": {"x": 2.3, "y": 0.92, "z": 1},
        "rotation": {"x": 0, "y": 0, "z": 0}}]},
    {"id": "ObjaChest|1|1", "assetId": "dcb7ad91d814485f", "objectType": "ObjaChest",
     "position": {"x": 1, "y": 0.3, "z": 2}, "rotation": {"x": 0, "y": 90, "z": 0}}])";
  HouseLoadSummary summary;
  const Result<House> h = ParseHouse(OneRoomHouse(objects), *db, "hand#0", 0, &summary);
  ASSERT_TRUE(h.ok()) << h.status();
  ASSERT_EQ(h->objects.size(), 4u);
  EXPECT_EQ(h->missing_assets, 3);
  const HouseObject& sofa = h->objects[0];
  EXPECT_EQ(sofa.type, "Sofa");
  EXPECT_TRUE(sofa.size_estimated);
  EXPECT_TRUE(sofa.size_m.isApprox(Vector3(2.0, 0.9, 1.0)));  // the median of Sofa_1..3
  EXPECT_EQ(h->objects[1].type, "Mug");
  EXPECT_EQ(h->objects[1].parent, 0);
  EXPECT_FALSE(h->objects[1].size_estimated);
  // A type the database lacks: a child is sized as the pickupable assets' median (Mug_1, 2),
  // a top-level object as the other assets' (Sofa_1..3).
  EXPECT_EQ(h->objects[2].type, "DishSponge");  // the id's prefix
  EXPECT_EQ(h->objects[2].parent, 0);
  EXPECT_TRUE(h->objects[2].size_m.isApprox(Vector3(0.1, 0.1, 0.08)));
  EXPECT_EQ(h->objects[3].type, "Chest");  // the house's objectType, "Obja" dropped
  EXPECT_EQ(h->objects[3].parent, -1);
  EXPECT_TRUE(h->objects[3].size_m.isApprox(Vector3(2.0, 0.9, 1.0)));
  EXPECT_TRUE(db->MedianSizeOfClass(true).isApprox(Vector3(0.1, 0.1, 0.08)));
  EXPECT_EQ(summary.missing_assets, 3);
  EXPECT_EQ(summary.sized_by_type, 1);
  EXPECT_EQ(summary.sized_by_class, 2);
  EXPECT_EQ(summary.missing_by_type.at("Chest"), 1);
  EXPECT_EQ(summary.objects, 4);
  EXPECT_EQ(TypeOfMissingAsset("Alarm_Clock_12", ""), "AlarmClock");
  EXPECT_EQ(TypeOfMissingAsset("0123abcd", ""), "");
}

TEST(HouseLoad, AnUnusableHouseIsRefusedWithItsName) {
  const Result<AssetDatabase> db = AssetDatabase::Parse(kSmallAssets);
  ASSERT_TRUE(db.ok());
  const std::vector<std::string> bad = {
      "{not json",
      R"({"rooms": [], "walls": []})",
      R"({"rooms": [{"id": "room|1", "roomType": "Kitchen", "floorPolygon": [
          {"x": 0, "y": 0, "z": 0}, {"x": 1, "y": 0, "z": 0}]}], "walls": []})",
      OneRoomHouse(R"([{"id": "1|0", "assetId": "Mug_1", "rotation": {"y": 0}}])"),
      OneRoomHouse(
          R"([{"id": "1|0", "assetId": "Mug_1", "position": {"x": "a", "y": 0, "z": 0}}])"),
  };
  for (size_t i = 0; i < bad.size(); ++i) {
    HouseLoadSummary summary;
    const Result<House> h = ParseHouse(bad[i], *db, "bad#" + std::to_string(i), 0, &summary);
    ASSERT_FALSE(h.ok()) << i;
    EXPECT_EQ(h.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(h.status().message().find("bad#" + std::to_string(i)), std::string::npos)
        << h.status();
    EXPECT_EQ(summary.objects, 0);
  }
  // In a file, the bad line is refused by its index and the good one still loads.
  const fs::path path =
      fs::temp_directory_path() / ("houses_" + std::to_string(getpid()) + ".jsonl");
  {
    auto one_line = [](std::string json) {
      std::replace(json.begin(), json.end(), '\n', ' ');
      return json;
    };
    std::ofstream out(path);
    out << one_line(OneRoomHouse("[]")) << "\n\n" << one_line(bad[2]) << "\n";
  }
  const Result<HouseFile> file = ReadHouseFile(path, *db);
  ASSERT_TRUE(file.ok()) << file.status();
  EXPECT_EQ(file->houses.size(), 1u);
  ASSERT_EQ(file->refused.size(), 1u);
  EXPECT_NE(file->refused[0].message().find(path.filename().string() + "#1"), std::string::npos)
      << file->refused[0];
  EXPECT_EQ(ReadHouseAt(path, 2, *db).status().code(), StatusCode::kOutOfRange);
  EXPECT_EQ(ReadHouseAt(path, 1, *db).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(ReadHouseFile(path.string() + ".absent", *db).status().code(), StatusCode::kIoError);
  fs::remove(path);
}

// A hand-made house on a 1 m grid (origin 0, no border): rooms A [0, 4.5] x [0, 5] and
// B [4.5, 9] x [0, 5], outer walls on the floor's edge, a middle wall at x = 4.5 with a door at
// z in [1.9, 3.1]. Free cells: columns 1..7, rows 1..3, column 4 only at row 2 (the door).
House TwoRoomHouse() {
  House h;
  h.name = "two-rooms";
  h.rooms.push_back({"room|a", "Kitchen", {{0, 0}, {4.5, 0}, {4.5, 5}, {0, 5}}});
  h.rooms.push_back({"room|b", "LivingRoom", {{4.5, 0}, {9, 0}, {9, 5}, {4.5, 5}}});
  auto wall = [&h](const char* id, int room, Vector2 a, Vector2 b) {
    HouseWall w;
    w.id = id;
    w.room = room;
    w.start_F = a;
    w.end_F = b;
    w.height_m = 2.5;
    h.walls.push_back(w);
  };
  wall("south", -1, {0, 0}, {9, 0});
  wall("east", -1, {9, 0}, {9, 5});
  wall("north", -1, {9, 5}, {0, 5});
  wall("west", -1, {0, 5}, {0, 0});
  wall("middle|a", 0, {4.5, 0}, {4.5, 5});
  wall("middle|b", 1, {4.5, 5}, {4.5, 0});
  HouseDoor door;
  door.id = "door|a|b";
  door.room0 = 0;
  door.room1 = 1;
  door.start_F = {4.5, 1.9};
  door.end_F = {4.5, 3.1};
  door.top_m = 2.1;
  h.doors.push_back(door);
  h.walls[4].openings.push_back({OpeningKind::kDoor, 0, 1.9, 3.1, 0.0, 2.1});
  h.walls[5].openings.push_back({OpeningKind::kDoor, 0, 1.9, 3.1, 0.0, 2.1});
  // A window in the south wall of B: it must not let the robot out.
  h.walls[0].openings.push_back({OpeningKind::kWindow, -1, 6.0, 7.0, 0.9, 1.6});
  HouseObject sofa;  // blocks cell (2, 3) only
  sofa.id = "sofa";
  sofa.type = "Sofa";
  sofa.p_F = {2.5, 3.5};
  sofa.size_m = {0.6, 0.8, 0.6};
  sofa.centre_height_m = 0.4;
  h.objects.push_back(sofa);
  HouseObject tv;  // wall-mounted above the robot: blocks nothing
  tv.id = "tv";
  tv.type = "Television";
  tv.p_F = {7.0, 3.8};
  tv.size_m = {0.4, 0.5, 0.2};
  tv.centre_height_m = 1.5;
  h.objects.push_back(tv);
  return h;
}

HouseMapOptions GridOptions() {
  HouseMapOptions o;
  o.resolution_m = 1.0;
  o.robot_radius_m = 0.0;
  o.border_cells = 0;
  return o;
}

TEST(HouseMap, HandMadeHouseCellsRoomsAndArea) {
  const HouseMap map = HouseMap::Build(TwoRoomHouse(), GridOptions());
  ASSERT_EQ(map.width(), 9);
  ASSERT_EQ(map.height(), 5);
  std::string rows;
  for (int row = map.height() - 1; row >= 0; --row) {
    for (int col = 0; col < map.width(); ++col)
      rows += map.IsNavigable(GridCell{col, row}) ? '.' : '#';
    rows += '\n';
  }
  EXPECT_EQ(rows,
            "#########\n"
            "#.#.#...#\n"
            "#.......#\n"
            "#...#...#\n"
            "#########\n");
  EXPECT_DOUBLE_EQ(map.NavigableAreaM2(), 18.0);
  EXPECT_EQ(map.NavigableCells().size(), 18u);
  EXPECT_EQ(map.RoomAt(GridCell{1, 1}), 0);
  EXPECT_EQ(map.RoomAt(GridCell{4, 2}), 0);  // centre on the shared edge: the first room
  EXPECT_EQ(map.RoomAt(GridCell{6, 1}), 1);
  EXPECT_EQ(map.RoomAt(GridCell{9, 1}), -1);
  const std::vector<double> by_room = map.NavigableAreaByRoomM2();
  EXPECT_DOUBLE_EQ(by_room[0], 9.0);
  EXPECT_DOUBLE_EQ(by_room[1], 9.0);
  EXPECT_EQ(map.blocking_objects(), std::vector<int>{0});
  // With the robot's radius of 0.18 m the door (1.2 m) still passes; a closed door with
  // closed_doors_block does not.
  HouseMapOptions wide = GridOptions();
  wide.robot_radius_m = 0.18;
  EXPECT_TRUE(HouseMap::Build(TwoRoomHouse(), wide).IsNavigable(GridCell{4, 2}));
  House closed = TwoRoomHouse();
  closed.doors[0].openness = 0.0;
  HouseMapOptions closing = GridOptions();
  closing.closed_doors_block = true;
  EXPECT_FALSE(HouseMap::Build(closed, closing).IsNavigable(GridCell{4, 2}));
  EXPECT_TRUE(HouseMap::Build(closed, GridOptions()).IsNavigable(GridCell{4, 2}));
}

TEST(HouseMap, GeodesicFieldsAreExactOnAHandMadeHouse) {
  const HouseMap map = HouseMap::Build(TwoRoomHouse(), GridOptions());
  const solvers::GridDistanceField field = map.DistanceFrom({{1, 1}});
  // Hand-computed: octile inside A, around the sofa at (2, 3), through the door cell (4, 2)
  // (entered straight from (3, 2): the diagonals from (3, 1) and (3, 3) would cut a wall end).
  EXPECT_DOUBLE_EQ(field.Distance({1, 1}), 0.0);
  EXPECT_DOUBLE_EQ(field.Distance({3, 2}), 1 + kSqrt2);
  EXPECT_DOUBLE_EQ(field.Distance({3, 3}), 2 + kSqrt2);  // not 2 sqrt 2: (2, 3) is the sofa
  EXPECT_DOUBLE_EQ(field.Distance({4, 2}), 2 + kSqrt2);
  EXPECT_DOUBLE_EQ(field.Distance({5, 2}), 3 + kSqrt2);
  EXPECT_DOUBLE_EQ(field.Distance({5, 1}), 4 + kSqrt2);
  EXPECT_DOUBLE_EQ(field.Distance({7, 3}), 4 + 2 * kSqrt2);
  EXPECT_DOUBLE_EQ(field.Distance({2, 3}), kInf);
  EXPECT_DOUBLE_EQ(field.Distance({4, 1}), kInf);
  // Object goals: navigable cells within 1 m of the footprint. The TV's footprint
  // [6.8, 7.2] x [3.7, 3.9] is within 1 m of the centres of (6, 3) and (7, 3) only.
  const std::vector<GridCell> tv = map.GoalCells("Television");
  EXPECT_EQ(tv, (std::vector<GridCell>{{6, 3}, {7, 3}}));
  EXPECT_DOUBLE_EQ(map.GeodesicToType({1.5, 1.5}, "Television"), 3 + 2 * kSqrt2);
  // The sofa [2.2, 2.8] x [3.2, 3.8]: (1, 2) is 0.99 m from its corner, (2, 1) 1.7 m away.
  const std::vector<GridCell> sofa = map.GoalCells("Sofa");
  EXPECT_EQ(sofa, (std::vector<GridCell>{{1, 2}, {2, 2}, {3, 2}, {1, 3}, {3, 3}}));
  EXPECT_DOUBLE_EQ(map.GeodesicToType({1.5, 1.5}, "Sofa"), 1.0);
  EXPECT_DOUBLE_EQ(map.GeodesicToType({7.5, 1.5}, "Sofa"), 3 + kSqrt2);
  EXPECT_DOUBLE_EQ(map.GeodesicToType({1.5, 1.5}, "Toilet"), kInf);
  EXPECT_DOUBLE_EQ(map.GeodesicToType({4.5, 1.5}, "Sofa"), kInf);  // not navigable
}

TEST(HouseAgent, MovesTurnsLooksAndStopsAtObstacles) {
  const HouseMap map = HouseMap::Build(TwoRoomHouse(), GridOptions());
  EXPECT_EQ(HouseAgent::Create(map, {{4.5, 1.5}, 0, 0}).status().code(),
            StatusCode::kFailedPrecondition);
  // (1, 1) is free, but its corner (1, 1) touches the blocked wall cells.
  EXPECT_EQ(HouseAgent::Create(map, {{1.0, 1.0}, 0, 0}).status().code(),
            StatusCode::kFailedPrecondition);
  Result<HouseAgent> agent = HouseAgent::Create(map, {{1.5, 2.5}, 0.0, 0.0});
  ASSERT_TRUE(agent.ok()) << agent.status();
  // East along z = 2.5 through the door: 25 free moves of 0.25 m to x = 7.75.
  for (int i = 1; i <= 25; ++i) {
    const HouseStepResult r = agent->Step(HouseAction::kMoveForward);
    ASSERT_FALSE(r.collided) << i;
    EXPECT_NEAR(agent->pose().p_F.x(), 1.5 + 0.25 * i, 1e-9);
  }
  // The next move would reach x = 8, the east wall's blocked column: it stops just before.
  HouseStepResult r = agent->Step(HouseAction::kMoveForward);
  EXPECT_TRUE(r.collided);
  EXPECT_EQ(agent->collisions(), 1);
  EXPECT_GT(agent->pose().p_F.x(), 8.0 - 2e-4);
  EXPECT_LT(agent->pose().p_F.x(), 8.0);
  EXPECT_NEAR(r.moved_m, 0.25, 2e-4);
  EXPECT_DOUBLE_EQ(agent->pose().p_F.y(), 2.5);
  // Three left turns face +z; look limits hold.
  for (int i = 0; i < 3; ++i) agent->Step(HouseAction::kTurnLeft);
  EXPECT_NEAR(agent->pose().yaw_rad, std::numbers::pi / 2, 1e-12);
  for (int i = 0; i < 3; ++i) agent->Step(HouseAction::kLookUp);
  EXPECT_NEAR(agent->pose().tilt_rad, std::numbers::pi / 6, 1e-12);
  for (int i = 0; i < 5; ++i) agent->Step(HouseAction::kLookDown);
  EXPECT_NEAR(agent->pose().tilt_rad, -std::numbers::pi / 3, 1e-12);
  for (int i = 0; i < 6; ++i) agent->Step(HouseAction::kMoveForward);  // z 2.5 -> 4 (blocked)
  EXPECT_EQ(agent->collisions(), 2);
  EXPECT_LT(agent->pose().p_F.y(), 4.0);
  EXPECT_GT(agent->pose().p_F.y(), 4.0 - 2e-4);
  agent->Step(HouseAction::kStop);
  EXPECT_TRUE(agent->stopped());
  EXPECT_THROW(agent->Step(HouseAction::kTurnLeft), std::logic_error);
  EXPECT_EQ(agent->steps(), 25 + 1 + 3 + 3 + 5 + 6 + 1);
  EXPECT_EQ(ParseHouseAction("look_down").value(), HouseAction::kLookDown);
  EXPECT_FALSE(ParseHouseAction("jump").ok());
}

// True when the segment ab crosses a wall of the house where it has no door opening the
// robot fits under: computed from the house's walls alone, not from the grid.
bool CrossesAWall(const House& h, const Vector2& a, const Vector2& b, double robot_height_m) {
  for (const HouseWall& w : h.walls) {
    if (w.empty) continue;
    const Vector2 d = w.end_F - w.start_F, e = b - a;
    const double denom = d.x() * e.y() - d.y() * e.x();
    if (std::abs(denom) < 1e-15) {
      // Parallel: a crossing when collinear and overlapping the wall outside a door opening.
      const Vector2 u = d / w.LengthM();
      if (std::abs(u.x() * (a - w.start_F).y() - u.y() * (a - w.start_F).x()) > 1e-9) continue;
      const double s0 = u.dot(a - w.start_F), s1 = u.dot(b - w.start_F);
      const double lo = std::max(std::min(s0, s1), 0.0),
                   hi = std::min(std::max(s0, s1), w.LengthM());
      if (lo > hi) continue;
      bool covered = false;
      for (const WallOpening& o : w.openings) {
        covered |= o.kind == OpeningKind::kDoor && o.bottom_m <= 0.02 &&
                   o.top_m >= robot_height_m && o.start_m < lo && hi < o.end_m;
      }
      if (!covered) return true;
      continue;
    }
    const Vector2 f = a - w.start_F;
    const double s = (f.x() * e.y() - f.y() * e.x()) / denom;  // along the wall, 0..1
    const double t = (f.x() * d.y() - f.y() * d.x()) / denom;  // along the move, 0..1
    if (s < 0 || s > 1 || t < 0 || t > 1) continue;
    const double along = s * w.LengthM();
    bool in_door = false;
    for (const WallOpening& o : w.openings) {
      in_door |= o.kind == OpeningKind::kDoor && o.bottom_m <= 0.02 && o.top_m >= robot_height_m &&
                 along > o.start_m && along < o.end_m;
    }
    if (!in_door) return true;
  }
  return false;
}

TEST(HouseAgent, WallsAreSolidToTheAgentInEveryTinyValHouse) {
  SKIP_WITHOUT_TINY_VAL();
  constexpr int kMovesPerHouse = 10000;
  constexpr int kMovesPerStart = 250;
  // Habitat's robot, and a thin one whose blocked band around a wall (about 0.09 m) is
  // narrower than a step: only the check of the whole segment keeps it on its side.
  for (const double radius_m : {0.18, 0.02})
    for (const House& h : TinyValHouses()->houses) {
      SCOPED_TRACE(h.name + " radius " + std::to_string(radius_m));
      const bool habitat = radius_m == HouseMapOptions{}.robot_radius_m;
      std::optional<HouseMap> thin;
      if (!habitat) {
        HouseMapOptions options;
        options.robot_radius_m = radius_m;
        thin = HouseMap::Build(h, options);
      }
      const HouseMap& map = habitat ? TinyValMap(static_cast<size_t>(h.index)) : *thin;
      const std::vector<GridCell> cells = map.NavigableCells();
      ASSERT_FALSE(cells.empty());
      RandomGenerator rng(1000 + static_cast<uint64_t>(h.index));
      int collisions = 0, crossings = 0;
      double travelled = 0.0;
      for (int start = 0; start < kMovesPerHouse / kMovesPerStart; ++start) {
        const GridCell c =
            cells[static_cast<size_t>(rng.UniformInt(0, static_cast<int64_t>(cells.size()) - 1))];
        Result<HouseAgent> agent =
            HouseAgent::Create(map, {map.CellCentre(c), rng.Uniform(-3.14, 3.14), 0.0});
        ASSERT_TRUE(agent.ok()) << agent.status();
        for (int m = 0; m < kMovesPerStart; ++m) {
          const int turns = static_cast<int>(rng.UniformInt(0, 3));
          const HouseAction turn =
              rng.Bernoulli(0.5) ? HouseAction::kTurnLeft : HouseAction::kTurnRight;
          for (int k = 0; k < turns; ++k) agent->Step(turn);
          const HouseStepResult r = agent->Step(HouseAction::kMoveForward);
          if (CrossesAWall(h, r.from_F, r.to_F, map.options().robot_height_m)) ++crossings;
          ASSERT_TRUE(map.IsNavigable(agent->pose().p_F));
          travelled += r.moved_m;
        }
        collisions += agent->collisions();
      }
      EXPECT_EQ(crossings, 0);
      EXPECT_GT(collisions, 0);  // the walk does reach walls and furniture
      EXPECT_GT(travelled, 0.25 * kMovesPerHouse * 0.3);
    }
}

// Navigable cells within 0.5 m of a door's midpoint, on its room0 and room1 sides.
std::pair<std::vector<GridCell>, std::vector<GridCell>> DoorSides(const HouseMap& map,
                                                                  const HouseDoor& d) {
  std::pair<std::vector<GridCell>, std::vector<GridCell>> sides;
  const Vector2 mid = 0.5 * (d.start_F + d.end_F);
  for (const GridCell& c : map.NavigableCells()) {
    if ((map.CellCentre(c) - mid).norm() > 0.5) continue;
    const int room = map.house().RoomAt(map.CellCentre(c));
    if (room == d.room0) sides.first.push_back(c);
    if (room == d.room1) sides.second.push_back(c);
  }
  return sides;
}

TEST(HouseMap, DoorOpeningsConnectRoomsInTinyVal) {
  SKIP_WITHOUT_TINY_VAL();
  int doors = 0, passable = 0;
  for (const House& h : TinyValHouses()->houses) {
    if (h.rooms.size() < 2) continue;
    SCOPED_TRACE(h.name);
    const HouseMap& map = TinyValMap(static_cast<size_t>(h.index));
    // Each door between two rooms: its two sides joined through it (within 1.5 m).
    for (const HouseDoor& d : h.doors) {
      if (d.room0 < 0 || d.room1 < 0 || d.room0 == d.room1) continue;
      ++doors;
      const auto [side0, side1] = DoorSides(map, d);
      if (side0.empty() || side1.empty()) continue;
      const solvers::GridDistanceField field = map.DistanceFrom(side0);
      bool through = false;
      for (const GridCell& c : side1) through |= field.Distance(c) <= 1.5;
      passable += through;
    }
    // The rooms reachable from the agent's start: more than one (through doors or open-plan
    // "empty" walls).
    const solvers::GridDistanceField from_start = map.DistanceFrom({map.CellAt(h.agent_start_F)});
    std::set<int> reached;
    for (const GridCell& c : map.NavigableCells()) {
      if (from_start.Reachable(c)) reached.insert(map.RoomAt(c));
    }
    EXPECT_GE(reached.size(), 2u);
  }
  std::cout << "tiny-val: " << passable << " of " << doors
            << " doors between two rooms are passable for the 0.18 m robot\n";
  EXPECT_GE(passable, 0.9 * doors);
}

TEST(HouseMap, TinyValNavigableAreaIsPartOfTheFloor) {
  SKIP_WITHOUT_TINY_VAL();
  for (const House& h : TinyValHouses()->houses) {
    SCOPED_TRACE(h.name);
    const HouseMap& map = TinyValMap(static_cast<size_t>(h.index));
    double floor = 0.0;
    for (const HouseRoom& r : h.rooms) floor += r.AreaM2();
    EXPECT_GT(map.NavigableAreaM2(), 0.2 * floor);
    EXPECT_LT(map.NavigableAreaM2(), floor);
  }
}

TEST(HouseMapImage, SameMapGivesTheSameBytes) {
  SKIP_WITHOUT_TINY_VAL();
  const House& h = TinyValHouses()->houses[0];
  const Result<std::vector<uint8_t>> a = EncodePng(DrawHouseMap(TinyValMap(0)));
  const Result<std::vector<uint8_t>> b = EncodePng(DrawHouseMap(HouseMap::Build(h)));
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(*a, *b);
  EXPECT_GT(a->size(), 1000u);
  // The picture shows the door colour and the kitchen's colour.
  const ImageRgb8 image = DrawHouseMap(TinyValMap(0));
  int door = 0, kitchen = 0;
  const auto kitchen_rgb = RoomTypeColour("Kitchen");
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      const uint8_t* p = image.at(u, v);
      door += p[0] == 226 && p[1] == 116 && p[2] == 24;
      kitchen += p[0] == kitchen_rgb[0] && p[1] == kitchen_rgb[1] && p[2] == kitchen_rgb[2];
    }
  }
  EXPECT_GT(door, 100);
  EXPECT_GT(kitchen, 1000);
}

// The `spatialcot house` commands, run as a user would.
const std::string kBin = SPATIALCOT_BIN_DIR "/spatialcot";

TEST(HouseCli, InfoAndMap) {
  SKIP_WITHOUT_TINY_VAL();
  if (!fs::exists(kBin)) GTEST_SKIP() << "spatialcot binary not built: " << kBin;
  const fs::path dir = fs::temp_directory_path() / ("house_cli_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string houses = TinyVal().string();
  const std::string assets = " --assets " + (ProcthorDir() / "asset-database.json").string();
  ASSERT_EQ(RunCli("house info " + houses + assets + " --index 3", dir / "info.txt"), 0);
  const std::string info = Bytes(dir / "info.txt");
  EXPECT_NE(info.find("tiny-val.jsonl.gz#3"), std::string::npos) << info;
  EXPECT_NE(info.find("navigable"), std::string::npos) << info;
  EXPECT_NE(info.find("objects by type:"), std::string::npos) << info;
  ASSERT_EQ(RunCli("house map " + houses + assets + " --index 3 --png " + (dir / "a.png").string(),
                   dir / "log.txt"),
            0);
  ASSERT_EQ(RunCli("house map " + houses + assets + " --index 3 --png " + (dir / "b.png").string(),
                   dir / "log.txt"),
            0);
  EXPECT_EQ(Bytes(dir / "a.png"), Bytes(dir / "b.png"));
  // A bad index fails with a message and leaves the earlier picture as it was.
  const std::string before = Bytes(dir / "a.png");
  EXPECT_NE(RunCli("house map " + houses + assets + " --index 20 --png " + (dir / "a.png").string(),
                   dir / "err.txt"),
            0);
  EXPECT_NE(Bytes(dir / "err.txt").find("out of range"), std::string::npos);
  EXPECT_EQ(Bytes(dir / "a.png"), before);
  EXPECT_NE(RunCli("house info " + dir.string() + "/absent.jsonl" + assets, dir / "err.txt"), 0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace spatialcot::sim
