// Object-goal episodes: every tiny-val episode checked again from the house (instances, an
// independent geodesic, the level rule, the start, the target out of view), determinism, JSON,
// and a hand-made corridor where the level of a start is known by hand.
#include "spatialcot/sim/house_episodes.h"

#include <gtest/gtest.h>

#include "../cli_helpers.h"
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <queue>
#include <sstream>

#include "../data_files.h"
#include "spatialcot/core/io.h"

namespace spatialcot::sim {
namespace {

using ::spatialcot::test::RunCli;

namespace fs = std::filesystem;
using solvers::GridCell;

const double kInf = std::numeric_limits<double>::infinity();

// tiny-val and the asset database, loaded once; nullptr when absent.
const HouseFile* TinyVal() {
  static const HouseFile* file = []() -> const HouseFile* {
    const Result<fs::path> houses = FindDataFile("houses/procthor/tiny-val.jsonl.gz");
    const Result<fs::path> db = FindDataFile("houses/procthor/asset-database.json");
    if (!houses.ok() || !db.ok()) return nullptr;
    const Result<AssetDatabase> assets = AssetDatabase::Read(*db);
    if (!assets.ok()) return nullptr;
    Result<HouseFile> f = ReadHouseFile(*houses, *assets);
    return f.ok() ? new HouseFile(std::move(f).value()) : nullptr;
  }();
  return file;
}

#define TINY_VAL_OR_SKIP()                                                     \
  SPATIALCOT_DATA_OR_SKIP(tiny_val_path, "houses/procthor/tiny-val.jsonl.gz"); \
  SPATIALCOT_DATA_OR_SKIP(assets_path, "houses/procthor/asset-database.json"); \
  ASSERT_NE(TinyVal(), nullptr) << "tiny-val is present but does not load";    \
  const std::vector<House>& houses = TinyVal()->houses

// Exact 8-connected distances without corner cutting (Dijkstra), written here independently of
// solvers::GridDistanceField.
double ReferenceGeodesic(const solvers::OccupancyGrid& g, const std::vector<GridCell>& sources,
                         const GridCell& target) {
  const int W = g.width, H = g.height;
  std::vector<double> dist(static_cast<size_t>(W) * H, kInf);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (const GridCell& s : sources) {
    if (g.IsFree(s)) {
      dist[static_cast<size_t>(s.row) * W + s.col] = 0.0;
      queue.push({0.0, s.row * W + s.col});
    }
  }
  while (!queue.empty()) {
    const auto [d, i] = queue.top();
    queue.pop();
    if (d > dist[static_cast<size_t>(i)]) continue;
    const int col = i % W, row = i / W;
    if (col == target.col && row == target.row) return d * g.resolution_m;
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        if (dr == 0 && dc == 0) continue;
        const GridCell n{col + dc, row + dr};
        if (g.IsBlocked(n)) continue;
        if (dr != 0 && dc != 0 && (g.IsBlocked({col + dc, row}) || g.IsBlocked({col, row + dr})))
          continue;
        const double nd = d + ((dr != 0 && dc != 0) ? std::numbers::sqrt2 : 1.0);
        const size_t ni = static_cast<size_t>(n.row) * W + n.col;
        if (nd < dist[ni]) {
          dist[ni] = nd;
          queue.push({nd, n.row * W + n.col});
        }
      }
    }
  }
  return kInf;
}

// The goal cells of a type, by the rule of docs/sim.md: navigable, centre within 1.0 m of an
// instance's footprint.
std::vector<GridCell> ReferenceGoalCells(const HouseMap& map, const std::string& type) {
  std::vector<Polygon2> footprints;
  for (const HouseObject& o : map.house().objects) {
    if (o.type == type) footprints.push_back(o.Footprint());
  }
  std::vector<GridCell> cells;
  for (const GridCell& c : map.NavigableCells()) {
    for (const Polygon2& f : footprints) {
      if (SignedDistanceToPolygon(f, map.CellCentre(c)) <= 1.0) {
        cells.push_back(c);
        break;
      }
    }
  }
  return cells;
}

// The paper's Table 3, written out.
int ReferenceLevel(int instances, double distance_m) {
  if (instances > 2) return distance_m <= 4.5 ? 1 : 3;
  return distance_m <= 4.5 ? 2 : 4;
}

// Pixels of objects of `type` in the level view from `pose`, counted from the label image.
int TargetPixels(const HouseScene& scene, const HouseAgentPose& pose, const std::string& type) {
  HouseRenderOptions ro;
  ro.depth_noise = false;
  const HouseObservation obs = RenderHouse(scene, pose, ro);
  int pixels = 0;
  for (const uint32_t label : obs.label_image) {
    if (label == 0) continue;
    const HouseInstance& inst = scene.instances()[label - 1];
    pixels += inst.surface == HouseSurface::kObject &&
              scene.house().objects[static_cast<size_t>(inst.index)].type == type;
  }
  return pixels;
}

// Checks one episode against its house from scratch.
void CheckEpisode(const House& house, const ObjectNavEpisode& e) {
  SCOPED_TRACE(ObjectNavEpisodeJsonLine(e));
  EXPECT_EQ(e.house_index, house.index);
  EXPECT_EQ(e.max_steps, 500);
  EXPECT_EQ(e.start.tilt_rad, 0.0);
  int instances = 0;
  for (const HouseObject& o : house.objects) instances += o.type == e.target_type;
  EXPECT_EQ(instances, e.target_instances);
  const HouseMap map = HouseMap::Build(house);
  ASSERT_TRUE(map.IsNavigable(e.start.p_F));
  EXPECT_TRUE(HouseAgent::Create(map, e.start).ok());
  const double d = ReferenceGeodesic(map.grid(), ReferenceGoalCells(map, e.target_type),
                                     map.CellAt(e.start.p_F));
  ASSERT_TRUE(std::isfinite(d)) << "target unreachable";
  EXPECT_NEAR(d, e.start_distance_m, 6e-4);
  EXPECT_GE(d, 1.0);  // min_start_distance_m
  EXPECT_EQ(ReferenceLevel(instances, d), e.level);
  EXPECT_EQ(TargetPixels(HouseScene::Build(house), e.start, e.target_type), 0);
}

std::string Lines(const std::vector<ObjectNavEpisode>& episodes) {
  std::string s;
  for (const ObjectNavEpisode& e : episodes) s += ObjectNavEpisodeJsonLine(e) + "\n";
  return s;
}

TEST(ObjectNavLevel, TableThree) {
  EXPECT_EQ(ObjectNavLevel(3, 4.5), 1);
  EXPECT_EQ(ObjectNavLevel(2, 4.5), 2);
  EXPECT_EQ(ObjectNavLevel(3, 4.51), 3);
  EXPECT_EQ(ObjectNavLevel(1, 9.0), 4);
  EXPECT_EQ(ObjectNavLevel(1, 0.0), 2);
}

TEST(ObjectNavEpisodes, OptionsValidate) {
  ObjectNavEpisodeOptions o;
  EXPECT_NO_THROW(o.Validate());
  o.levels = {1, 5};
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o.levels = {2, 2};
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o.levels = {};
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = {};
  o.visible_min_pixels = 0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = {};
  o.max_attempts_per_episode = 0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  EXPECT_THROW(GenerateObjectNavEpisodes({}, {}), std::invalid_argument);
}

TEST(ObjectNavEpisodes, TinyValEpisodesObeyTheirRules) {
  TINY_VAL_OR_SKIP();
  ObjectNavEpisodeOptions o;
  o.n = 40;
  o.seed = 11;
  const ObjectNavEpisodeSet set = GenerateObjectNavEpisodes(houses, o);
  std::array<int, 4> by_level{};
  for (const ObjectNavEpisode& e : set.episodes) {
    ASSERT_EQ(e.house_file, "tiny-val.jsonl.gz");
    ASSERT_LT(e.house_index, static_cast<int>(houses.size()));
    ++by_level[static_cast<size_t>(e.level - 1)];
    CheckEpisode(houses[static_cast<size_t>(e.house_index)], e);
  }
  EXPECT_EQ(by_level, set.summary.made);
  EXPECT_EQ(set.summary.requested, (std::array<int, 4>{10, 10, 10, 10}));
  // tiny-val fills every level at this size (docs/sim.md gives the counts for N = 200).
  EXPECT_TRUE(set.summary.complete());
}

TEST(ObjectNavEpisodes, SameSeedSameBytesOtherSeedDiffers) {
  TINY_VAL_OR_SKIP();
  const std::vector<House> some(houses.begin(), houses.begin() + 5);
  ObjectNavEpisodeOptions o;
  o.n = 8;
  o.seed = 3;
  const fs::path dir = fs::temp_directory_path() / ("objnav_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  ASSERT_TRUE(
      WriteObjectNavEpisodes(dir / "a.jsonl", GenerateObjectNavEpisodes(some, o).episodes).ok());
  ASSERT_TRUE(
      WriteObjectNavEpisodes(dir / "b.jsonl", GenerateObjectNavEpisodes(some, o).episodes).ok());
  o.seed = 4;
  const std::string other = Lines(GenerateObjectNavEpisodes(some, o).episodes);
  const Result<std::string> a = ReadTextFile(dir / "a.jsonl");
  const Result<std::string> b = ReadTextFile(dir / "b.jsonl");
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_FALSE(a->empty());
  EXPECT_EQ(*a, *b);
  EXPECT_NE(*a, other);
  const Result<std::vector<ObjectNavEpisode>> read = ReadObjectNavEpisodes(dir / "a.jsonl");
  ASSERT_TRUE(read.ok()) << read.status();
  EXPECT_EQ(Lines(*read), *a);
  fs::remove_all(dir);
}

TEST(ObjectNavEpisodes, JsonRoundTripAndErrors) {
  ObjectNavEpisode e;
  e.episode_id = "objnav-s9-00007";
  e.house_file = "train.jsonl.gz";
  e.house_index = 42;
  e.start.p_F = Vector2(3.425, -1.075);
  e.start.yaw_rad = -2.7183;
  e.target_type = "SprayBottle";
  e.level = 4;
  e.max_steps = 321;
  e.target_instances = 1;
  e.start_distance_m = 7.123;
  const std::string line = ObjectNavEpisodeJsonLine(e);
  EXPECT_EQ(line.find('\n'), std::string::npos);
  const Result<ObjectNavEpisode> back = ParseObjectNavEpisode(line);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->episode_id, e.episode_id);
  EXPECT_EQ(back->house_file, e.house_file);
  EXPECT_EQ(back->house_index, 42);
  EXPECT_EQ(back->start.p_F, e.start.p_F);
  EXPECT_EQ(back->start.yaw_rad, e.start.yaw_rad);
  EXPECT_EQ(back->target_type, "SprayBottle");
  EXPECT_EQ(back->level, 4);
  EXPECT_EQ(back->max_steps, 321);
  EXPECT_EQ(back->target_instances, 1);
  EXPECT_EQ(back->start_distance_m, 7.123);
  EXPECT_EQ(ObjectNavEpisodeJsonLine(*back), line);

  Json j = Json::parse(line);
  j.erase("target_type");
  const Result<ObjectNavEpisode> missing = ParseObjectNavEpisode(j.dump());
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("target_type"), std::string::npos);
  j = Json::parse(line);
  j["level"] = 5;
  EXPECT_FALSE(ParseObjectNavEpisode(j.dump()).ok());
  EXPECT_FALSE(ParseObjectNavEpisode("{not json").ok());

  const fs::path p = fs::temp_directory_path() / ("objnav_bad_" + std::to_string(::getpid()));
  std::ofstream(p) << line << "\n\n" << j.dump() << "\n";
  const Result<std::vector<ObjectNavEpisode>> bad = ReadObjectNavEpisodes(p);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("line 3"), std::string::npos) << bad.status();
  fs::remove(p);
}

// A corridor [0, 12] x [0, 1] m with three vases at its far end (x 11.5 - 12.0) and one garbage
// can at its near end (x 0.15 - 0.45), all on the floor.
House Corridor() {
  House h;
  h.name = "corridor.jsonl#0";
  h.rooms.push_back({"room|0", "LivingRoom", {{0, 0}, {12, 0}, {12, 1}, {0, 1}}});
  const Polygon2& p = h.rooms[0].floor_F;
  for (size_t i = 0; i < p.size(); ++i) {
    HouseWall w;
    w.id = "wall|" + std::to_string(i);
    w.room = 0;
    w.start_F = p[i];
    w.end_F = p[(i + 1) % p.size()];
    w.height_m = 2.5;
    h.walls.push_back(w);
  }
  auto add = [&](const std::string& type, double x, const Vector3& size_m) {
    HouseObject o;
    o.id = type + "|" + std::to_string(h.objects.size());
    o.type = type;
    o.p_F = {x, 0.5};
    o.size_m = size_m;
    o.centre_height_m = 0.5 * size_m.y();
    h.objects.push_back(o);
  };
  for (const double x : {11.6, 11.75, 11.9}) add("Vase", x, {0.2, 0.3, 0.2});
  add("GarbageCan", 0.3, {0.3, 0.4, 0.3});
  return h;
}

TEST(ObjectNavEpisodes, TargetHiddenFromFollowsTheLabelImage) {
  const HouseScene scene = HouseScene::Build(Corridor());
  HouseAgentPose pose;
  pose.p_F = {5.0, 0.5};
  pose.yaw_rad = 0.0;  // down the corridor, at the vases 6.5 m away
  EXPECT_GT(TargetPixels(scene, pose, "Vase"), 0);
  EXPECT_FALSE(TargetHiddenFrom(scene, pose, "Vase", 1));
  // The threshold is a pixel count: more than the vases show hides them.
  EXPECT_TRUE(TargetHiddenFrom(scene, pose, "Vase", TargetPixels(scene, pose, "Vase") + 1));
  EXPECT_TRUE(TargetHiddenFrom(scene, pose, "GarbageCan", 1));  // behind the agent
  pose.yaw_rad = std::numbers::pi;
  EXPECT_TRUE(TargetHiddenFrom(scene, pose, "Vase", 1));
  EXPECT_FALSE(TargetHiddenFrom(scene, pose, "GarbageCan", 1));
}

TEST(ObjectNavEpisodes, ALevelClosesAfterMaxAttemptsFailedInARow) {
  // In the corridor about a quarter of the headings see the vases; with one attempt allowed the
  // first of them closes the level.
  ObjectNavEpisodeOptions o;
  o.n = 200;
  o.seed = 8;
  o.levels = {1};
  o.target_types = {"Vase"};
  o.max_attempts_per_episode = 1;
  const ObjectNavEpisodeSet set = GenerateObjectNavEpisodes({Corridor()}, o);
  EXPECT_FALSE(set.summary.complete());
  EXPECT_LT(set.summary.made[0], 200);
  EXPECT_EQ(set.summary.rejected_visible + set.summary.rejected_start, 1);
  EXPECT_EQ(set.summary.attempts, set.summary.made[0] + 1);
  EXPECT_EQ(static_cast<int>(set.episodes.size()), set.summary.made[0]);
}

TEST(ObjectNavEpisodes, HandMadeCorridorLevelsAreKnownByHand) {
  const House corridor = Corridor();
  ObjectNavEpisodeOptions o;
  o.n = 30;
  o.seed = 5;
  o.levels = {1, 3};
  o.target_types = {"Vase"};
  const ObjectNavEpisodeSet vases = GenerateObjectNavEpisodes({corridor}, o);
  EXPECT_EQ(vases.summary.made, (std::array<int, 4>{15, 0, 15, 0}));
  for (const ObjectNavEpisode& e : vases.episodes) {
    SCOPED_TRACE(ObjectNavEpisodeJsonLine(e));
    EXPECT_EQ(e.house_file, "corridor.jsonl");
    EXPECT_EQ(e.target_instances, 3);
    // The nearest goal cell is about 1 m before the vases (x 10.5 - 10.6 across the corridor's
    // width), so a start is near (<= 4.5 m) about where x >= 6.0.
    if (e.level == 1) {
      EXPECT_GT(e.start.p_F.x(), 5.75);
      EXPECT_LT(e.start.p_F.x(), 9.7);  // at least min_start_distance_m = 1 m from the goal
    }
    if (e.level == 3) {
      EXPECT_LT(e.start.p_F.x(), 6.25);
    }
    // Nothing stands between a start and the vases: facing them within the 79 degree field of
    // view would show them.
    EXPECT_GT(std::abs(e.start.yaw_rad), 30.0 * std::numbers::pi / 180.0);
    CheckEpisode(corridor, e);
  }
  // Three vases never give the "few instances" levels; one garbage can gives only those.
  o.levels = {2, 4};
  const ObjectNavEpisodeSet none = GenerateObjectNavEpisodes({corridor}, o);
  EXPECT_TRUE(none.episodes.empty());
  EXPECT_EQ(none.summary.requested, (std::array<int, 4>{0, 15, 0, 15}));
  EXPECT_EQ(none.summary.candidate_pairs, (std::array<int, 4>{1, 0, 1, 0}));
  EXPECT_FALSE(none.summary.complete());
  o.target_types = {"GarbageCan"};
  const ObjectNavEpisodeSet cans = GenerateObjectNavEpisodes({corridor}, o);
  EXPECT_EQ(cans.summary.made, (std::array<int, 4>{0, 15, 0, 15}));
  for (const ObjectNavEpisode& e : cans.episodes) {
    if (e.level == 2) {
      EXPECT_LT(e.start.p_F.x(), 6.2);
      EXPECT_GT(e.start.p_F.x(), 2.4);  // goal cells end at x 1.45; 1 m more
    }
    if (e.level == 4) {
      EXPECT_GT(e.start.p_F.x(), 5.7);
    }
    CheckEpisode(corridor, e);
  }
}

TEST(ObjectNavEpisodes, CommandLineWritesEpisodesAndKeepsEarlierOutputOnError) {
  SPATIALCOT_DATA_OR_SKIP(tiny_val_path, "houses/procthor/tiny-val.jsonl.gz");
  SPATIALCOT_DATA_OR_SKIP(assets_path, "houses/procthor/asset-database.json");
  if (!fs::exists(std::string(SPATIALCOT_BIN_DIR) + "/spatialcot"))
    GTEST_SKIP() << "spatialcot binary not built";
  const fs::path out = fs::temp_directory_path() / ("objnav_cli_" + std::to_string(::getpid()));
  const std::string base = "house episodes --houses " + tiny_val_path.string() + " --assets " +
                           assets_path.string() + " --out " + out.string();
  ASSERT_EQ(RunCli(base + " --n 6 --seed 2 --levels 2,4"), 0);
  const Result<std::vector<ObjectNavEpisode>> episodes = ReadObjectNavEpisodes(out);
  ASSERT_TRUE(episodes.ok()) << episodes.status();
  ASSERT_EQ(episodes->size(), 6u);
  for (const ObjectNavEpisode& e : *episodes) EXPECT_TRUE(e.level == 2 || e.level == 4);
  const Result<std::string> before = ReadTextFile(out);
  ASSERT_TRUE(before.ok());
  EXPECT_NE(RunCli(base + " --n 6 --seed 2 --levels 1,5"), 0);
  EXPECT_NE(
      RunCli("house episodes --houses /nonexistent.jsonl.gz --n 6 --seed 2 --out " + out.string()),
      0);
  EXPECT_EQ(*ReadTextFile(out), *before);
  fs::remove(out);
}

}  // namespace
}  // namespace spatialcot::sim
