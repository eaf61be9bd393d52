// Room-type priors: learning, JSON round trip, the embedded table, learn-priors (reproducing the
// table, held-out validation on ProcTHOR tiny-val), and the heuristic navigation answer.
#include "spatialcot/vlm/heuristic_room_priors.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <set>

#include "../data_files.h"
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

TEST(RoomPriors, ValidationCountsHitsOfTheTopRankedRoomTypeAgainstChance) {
  const RoomPriors p = RoomPriors::Learn({TinyHouse(), TinyHouse()});
  House held_out = TinyHouse();
  held_out.objects.push_back({"Sofa", {1, 3}});  // a sofa in the kitchen as well
  const PriorsValidation v = ValidateRoomPriors(p, {held_out});
  // Queries: Fridge (kitchen: hit, chance 1/2), Sofa (both rooms: hit, chance 2/2); "Outside" is
  // in no room.
  EXPECT_EQ(v.queries, 2);
  EXPECT_DOUBLE_EQ(v.hit_rate, 1.0);
  EXPECT_DOUBLE_EQ(v.chance_rate, 0.75);
  House moved = TinyHouse();
  moved.objects = {{"Fridge", {6, 1}}};  // the fridge in the living room: a miss
  const PriorsValidation miss = ValidateRoomPriors(p, {moved});
  EXPECT_EQ(miss.queries, 1);
  EXPECT_DOUBLE_EQ(miss.hit_rate, 0.0);
  House one_room;
  one_room.rooms = {TinyHouse().rooms[0]};
  one_room.objects = {{"Fridge", {1, 1}}};
  EXPECT_EQ(ValidateRoomPriors(p, {one_room}).queries, 0);  // a single room type: no question
  EXPECT_EQ(v.ToJson()["queries"], 2);
}

std::string Bin() { return std::string(SPATIALCOT_BIN_DIR) + "/spatialcot"; }

// learn-priors on the train houses (read by sim) gives back the committed table, and the table
// predicts the held-out tiny-val houses: for every (house, object type) with the type in some
// room and the house having at least two room types, is the type in a room of the top-ranked
// type among the house's room types? Compared with picking one of the house's room types at
// random.
TEST(RoomPriors, LearnPriorsReproducesTheEmbeddedTableAndPredictsHeldOutHouses) {
  SPATIALCOT_DATA_OR_SKIP(train, "houses/procthor/train.jsonl.gz");
  SPATIALCOT_DATA_OR_SKIP(val, "houses/procthor/tiny-val.jsonl.gz");
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("learn_priors_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string cmd = Bin() + " learn-priors --houses " + train.string() + " --assets " +
                          (train.parent_path() / "asset-database.json").string() +
                          " --held-out " + val.string() + " --held-out-json " +
                          (dir / "h.json").string() + " --out " + (dir / "p.json").string() +
                          " --out-cc " + (dir / "p.cc").string() + " 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  auto written = RoomPriors::Load(dir / "p.json");
  ASSERT_TRUE(written.ok()) << written.status();
  const RoomPriors& embedded = RoomPriors::Embedded();
  EXPECT_EQ(written->houses(), embedded.houses());
  EXPECT_EQ(written->ToJson()["room_types"], embedded.ToJson()["room_types"]);
  EXPECT_EQ(written->ToJson()["objects"], embedded.ToJson()["objects"]);
  std::ifstream cc(dir / "p.cc");
  const std::string source((std::istreambuf_iterator<char>(cc)), std::istreambuf_iterator<char>());
  EXPECT_NE(source.find("kEmbeddedRoomPriorsJson"), std::string::npos);

  auto held_out = ReadJsonFile(dir / "h.json");
  ASSERT_TRUE(held_out.ok()) << held_out.status();
  const int queries = (*held_out)["queries"];
  const double hit_rate = (*held_out)["hit_rate"], chance_rate = (*held_out)["chance_rate"];
  std::cout << "tiny-val: " << queries << " (house, object type) queries, top-ranked room type "
            << "holds the object in " << hit_rate << " of them; chance " << chance_rate << "\n";
  // Measured on tiny-val: see docs/vlm-heuristic.md. The assertion keeps a margin below it.
  ASSERT_GT(queries, 200);
  EXPECT_GT(hit_rate, 0.75);
  EXPECT_GT(hit_rate, chance_rate + 0.3);
  std::filesystem::remove_all(dir);
}

TEST(RoomPriors, LearnPriorsCommandRefusesAMissingInputAndWritesNothing) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("learn_priors_bad_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string bad = Bin() + " learn-priors --houses " + (dir / "none.gz").string() +
                          " --out " + (dir / "q.json").string() + " 2>/dev/null";
  EXPECT_NE(std::system(bad.c_str()), 0);
  EXPECT_FALSE(std::filesystem::exists(dir / "q.json"));
  // A file without a usable house: an error exit, nothing written.
  std::ofstream(dir / "h.jsonl") << "{\"rooms\": 3}\n";
  const std::string empty = Bin() + " learn-priors --houses " + (dir / "h.jsonl").string() +
                            " --out " + (dir / "q.json").string() + " 2>/dev/null";
  EXPECT_NE(std::system(empty.c_str()), 0);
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
  view.looked_around_here = true;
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
