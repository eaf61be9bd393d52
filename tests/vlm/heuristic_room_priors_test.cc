// Room-type priors: learning, JSON round trip, the embedded table, held-out validation on
// ProcTHOR tiny-val, and the heuristic navigation answer.
#include "spatialcot/vlm/heuristic_room_priors.h"

#include <gtest/gtest.h>

#include "../data_files.h"
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <set>

#include "spatialcot/vlm/heuristic.h"
#include "spatialcot/vlm/parse.h"

namespace spatialcot::vlm {
namespace {


House TinyHouse() {
  House h;
  h.rooms.push_back({"Kitchen", {{0, 0}, {4, 0}, {4, 4}, {0, 4}}});
  h.rooms.push_back({"LivingRoom", {{4, 0}, {9, 0}, {9, 4}, {4, 4}}});
  h.objects.push_back({"Fridge", {1, 1}});
  h.objects.push_back({"Fridge", {2, 1}});  // twice in one room counts once
  h.objects.push_back({"Sofa", {6, 2}});
  h.objects.push_back({"Outside", {20, 20}});  // in no room: ignored
  return h;
}

TEST(RoomPriors, LearnCountsRoomsContainingAnObjectTypeWithLaplaceSmoothing) {
  House a = TinyHouse();
  House b = TinyHouse();
  b.objects.erase(b.objects.begin(), b.objects.begin() + 2);  // no fridge
  const RoomPriors p = RoomPriors::Learn({a, b});
  EXPECT_EQ(p.houses(), 2);
  // 2 kitchens, 1 with a fridge: (1 + 1) / (2 + 2).
  EXPECT_DOUBLE_EQ(p.Probability("Fridge", "Kitchen"), 0.5);
  EXPECT_DOUBLE_EQ(p.Probability("fridge", "kitchen"), 0.5);
  EXPECT_DOUBLE_EQ(p.Probability("Fridge", "LivingRoom"), 0.25);
  EXPECT_DOUBLE_EQ(p.Probability("sofa", "living room"), 0.75);
  EXPECT_DOUBLE_EQ(p.Probability("Unicorn", "Kitchen"), 0.25);
  EXPECT_DOUBLE_EQ(p.Probability("Fridge", "Garage"), 0.5);
  EXPECT_FALSE(p.HasObjectType("Outside"));
  const auto rank = p.RankRooms("Sofa");
  ASSERT_EQ(rank.size(), 2u);
  EXPECT_EQ(rank[0].first, "LivingRoom");
  EXPECT_THROW(RoomPriors::Learn({a}, 0.0), std::invalid_argument);

  // JSON round trip.
  auto back = RoomPriors::FromJson(p.ToJson());
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_DOUBLE_EQ(back->Probability("Fridge", "Kitchen"), 0.5);
  EXPECT_EQ(back->RankRooms("Sofa")[0].first, "LivingRoom");
  Json bad = p.ToJson();
  bad["objects"]["Fridge"]["Kitchen"] = 7;  // more rooms than exist
  EXPECT_FALSE(RoomPriors::FromJson(bad).ok());
  bad = p.ToJson();
  bad.erase("alpha");
  EXPECT_FALSE(RoomPriors::FromJson(bad).ok());
  // Found by fuzzing (fuzz/corpus/room_priors/found-format-not-a-string): a field of another type
  // threw nlohmann's type_error out of FromJson instead of being an error.
  for (const char* field : {"format", "houses"}) {
    bad = p.ToJson();
    bad[field] = field == std::string("format") ? Json(1) : Json("many");
    Result<RoomPriors> r = InvalidArgumentError("unset");
    EXPECT_NO_THROW(r = RoomPriors::FromJson(bad)) << field;
    ASSERT_FALSE(r.ok()) << field;
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  }
}

TEST(RoomPriors, LoadHousesReadsGzipAndTypesFromAssetIds) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("heuristic_priors_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "h.jsonl";
  std::ofstream(path)
      << R"({"rooms": [{"roomType": "Bathroom", "floorPolygon": [{"x": 0, "y": 0, "z": 0}, )"
      << R"({"x": 3, "y": 0, "z": 0}, {"x": 3, "y": 0, "z": 3}, {"x": 0, "y": 0, "z": 3}]}], )"
      << R"("objects": [{"assetId": "Toilet_1", "position": {"x": 1, "y": 0, "z": 1}, )"
      << R"("children": [{"assetId": "Soap_Bar_3", "position": {"x": 1, "y": 1, "z": 1}}]}]})"
      << "\n\n";
  HouseLoadSummary summary;
  auto houses = LoadHouses(path, {{"Toilet_1", "Toilet"}}, &summary);
  ASSERT_TRUE(houses.ok()) << houses.status();
  ASSERT_EQ(houses->size(), 1u);
  ASSERT_EQ((*houses)[0].objects.size(), 2u);
  EXPECT_EQ((*houses)[0].objects[0].object_type, "Toilet");
  EXPECT_EQ((*houses)[0].objects[1].object_type, "SoapBar");
  EXPECT_EQ(summary.types_from_asset_id, 1);
  EXPECT_EQ((*houses)[0].RoomOfObjects(), (std::vector<int>{0, 0}));
  std::ofstream(path) << "{\"rooms\": 3}\n";
  auto broken = LoadHouses(path, {});
  ASSERT_FALSE(broken.ok());
  EXPECT_NE(broken.status().message().find("line 1"), std::string::npos) << broken.status();
  EXPECT_EQ(LoadHouses(dir / "missing.jsonl.gz", {}).status().code(), StatusCode::kIoError);
  std::filesystem::remove_all(dir);
}

TEST(RoomPriors, EmbeddedTableIsTheCommittedJson) {
  const RoomPriors& e = RoomPriors::Embedded();
  EXPECT_EQ(e.houses(), 100);
  EXPECT_EQ(e.RoomTypes().size(), 4u);
  // The source tree: this file is tests/vlm/heuristic_room_priors_test.cc.
  const auto root = std::filesystem::path(__FILE__).parent_path().parent_path().parent_path();
  auto file = RoomPriors::Load(root / "vlm" / "data" / "room_priors.json");
  ASSERT_TRUE(file.ok()) << file.status();
  EXPECT_EQ(file->ToJson()["objects"], e.ToJson()["objects"]);
  EXPECT_EQ(file->ToJson()["room_types"], e.ToJson()["room_types"]);
  // Commonsense the data should show.
  EXPECT_EQ(e.RankRooms("fridge")[0].first, "Kitchen");
  EXPECT_EQ(e.RankRooms("toilet")[0].first, "Bathroom");
  EXPECT_EQ(e.RankRooms("bed")[0].first, "Bedroom");
  EXPECT_EQ(e.RankRooms("sofa")[0].first, "LivingRoom");
}

// Held-out validation: for every (house, object type) of tiny-val with the type in some room and
// the house having at least two room types, is the type in a room of the top-ranked type among
// the house's room types? Compared with picking one of the house's room types at random.
TEST(RoomPriors, TopRankedRoomTypeFindsHeldOutObjectsFarMoreOftenThanChance) {
  SPATIALCOT_DATA_OR_SKIP(procthor, "houses/procthor/tiny-val.jsonl.gz");
  auto assets = LoadAssetTypes(procthor.parent_path() / "asset-database.json");
  ASSERT_TRUE(assets.ok()) << assets.status();
  auto houses = LoadHouses(procthor, *assets);
  ASSERT_TRUE(houses.ok()) << houses.status();
  ASSERT_EQ(houses->size(), 20u);
  const RoomPriors& priors = RoomPriors::Embedded();
  int queries = 0;
  double hits = 0, chance = 0;
  for (const House& h : *houses) {
    std::set<std::string> types;
    for (const auto& r : h.rooms) types.insert(CanonicalTypeName(r.room_type));
    if (types.size() < 2) continue;
    const auto room_of = h.RoomOfObjects();
    std::map<std::string, std::set<std::string>> where;  // object type -> room types holding it
    for (size_t i = 0; i < h.objects.size(); ++i) {
      if (room_of[i] < 0) continue;
      where[h.objects[i].object_type].insert(
          CanonicalTypeName(h.rooms[static_cast<size_t>(room_of[i])].room_type));
    }
    for (const auto& [object, rooms] : where) {
      if (!priors.HasObjectType(object)) continue;
      std::string best;
      double best_p = -1;
      for (const auto& t : types) {
        const double p = priors.Probability(object, t);
        if (p > best_p) best_p = p, best = t;
      }
      ++queries;
      hits += rooms.count(best) ? 1.0 : 0.0;
      chance += static_cast<double>(rooms.size()) / static_cast<double>(types.size());
    }
  }
  ASSERT_GT(queries, 200);
  const double hit_rate = hits / queries, chance_rate = chance / queries;
  std::cout << "tiny-val: " << queries << " (house, object type) queries, top-ranked room type "
            << "holds the object in " << hit_rate << " of them; chance " << chance_rate << "\n";
  // Measured on tiny-val: see docs/vlm-heuristic.md. The assertion keeps a margin below it.
  EXPECT_GT(hit_rate, 0.75);
  EXPECT_GT(hit_rate, chance_rate + 0.3);
}

TEST(RoomPriors, LearnPriorsCommandWritesTheTableAndItsSource) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("learn_priors_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  SPATIALCOT_DATA_OR_SKIP(houses, "houses/procthor/tiny-val.jsonl.gz");
  const std::string cmd = std::string(SPATIALCOT_BIN_DIR) + "/spatialcot learn-priors --houses " +
                          houses.string() + " --out " + (dir / "p.json").string() + " --out-cc " +
                          (dir / "p.cc").string() + " 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  auto written = RoomPriors::Load(dir / "p.json");
  ASSERT_TRUE(written.ok()) << written.status();
  auto loaded = LoadHouses(houses, {});
  ASSERT_TRUE(loaded.ok());
  const RoomPriors learned = RoomPriors::Learn(*loaded);
  EXPECT_EQ(written->ToJson()["objects"], learned.ToJson()["objects"]);
  EXPECT_EQ(written->houses(), 20);
  std::ifstream cc(dir / "p.cc");
  const std::string source((std::istreambuf_iterator<char>(cc)), std::istreambuf_iterator<char>());
  EXPECT_NE(source.find("kEmbeddedRoomPriorsJson"), std::string::npos);
  // A missing input is an error exit, and nothing is written.
  const std::string bad = std::string(SPATIALCOT_BIN_DIR) + "/spatialcot learn-priors --houses " +
                          (dir / "none.gz").string() + " --out " + (dir / "q.json").string() +
                          " 2>/dev/null";
  EXPECT_NE(std::system(bad.c_str()), 0);
  EXPECT_FALSE(std::filesystem::exists(dir / "q.json"));
  std::filesystem::remove_all(dir);
}

// ---- navigation answers -----------------------------------------------------------------------

Result<ReasonerOutput> Navigate(const NavigationView& view, bool with_rationale = true) {
  ReasonerInput in;
  in.kind = TaskKind::kNavigation;
  in.instruction = "Find the " + view.target_object + ".";
  in.navigation = &view;
  in.with_rationale = with_rationale;
  return MakeHeuristicReasoner()->Propose(in);
}

TEST(HeuristicNavigation, GoesToTheMostLikelyRoomWhenTheTargetIsNotVisible) {
  NavigationView view;
  view.target_object = "fridge";
  view.regions = {{"Bedroom", {0.2, 0.8}, true},
                  {"Kitchen", {0.7, 0.6}, true},
                  {"Kitchen", {0.9, 0.3}, false},
                  {"Bathroom", {0.5, 0.9}, true}};
  view.visible_objects = {{"Bed", {0.2, 0.5}}};
  auto out = Navigate(view);
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_EQ(out->action, ActionKind::kGoTo);
  ASSERT_EQ(out->points.size(), 1u);
  EXPECT_NEAR(out->points[0].x(), 0.7, 1e-9);
  EXPECT_NEAR(out->points[0].y(), 0.6, 1e-9);
  EXPECT_NE(out->thought.find("usually in a kitchen"), std::string::npos) << out->thought;
  EXPECT_NE(out->raw_text.find("Action: I should go to (0.70, 0.60) to find the fridge."),
            std::string::npos)
      << out->raw_text;

  // A toilet: the bathroom.
  view.target_object = "toilet";
  auto toilet = Navigate(view);
  ASSERT_TRUE(toilet.ok());
  EXPECT_NEAR(toilet->points[0].x(), 0.5, 1e-9);
  EXPECT_NE(toilet->thought.find("bathroom"), std::string::npos);

  // Without rationale: the bare action sentence.
  auto bare = Navigate(view, false);
  ASSERT_TRUE(bare.ok());
  EXPECT_TRUE(bare->thought.empty());
  EXPECT_EQ(bare->raw_text.find("Thought"), std::string::npos);
}

TEST(HeuristicNavigation, GoesToAVisibleTarget) {
  NavigationView view;
  view.target_object = "Dishwasher";
  view.regions = {{"Kitchen", {0.7, 0.6}, true}};
  view.visible_objects = {{"Fridge", {0.1, 0.5}}, {"Dishwasher", {0.33, 0.44}}};
  auto out = Navigate(view);
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_NEAR(out->points[0].x(), 0.33, 1e-9);
  EXPECT_NE(out->thought.find("I can see the Dishwasher"), std::string::npos) << out->thought;
}

TEST(HeuristicNavigation, ErrorsWithoutAViewOrTarget) {
  ReasonerInput in;
  in.kind = TaskKind::kNavigation;
  EXPECT_EQ(MakeHeuristicReasoner()->Propose(in).status().code(), StatusCode::kFailedPrecondition);
  NavigationView view;
  view.target_object = "fridge";
  // Nothing navigable in view and nothing remembered: it looks around (heuristic_navigation_test).
  view.regions = {{"Kitchen", {0.7, 0.6}, false}};
  auto look = Navigate(view);
  ASSERT_TRUE(look.ok()) << look.status();
  EXPECT_EQ(look->adjustment, ViewAdjustment::kLookAround);
  view.target_object.clear();
  EXPECT_EQ(Navigate(view).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace spatialcot::vlm
