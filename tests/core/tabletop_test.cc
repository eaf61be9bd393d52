#include "spatialcot/core/tabletop.h"

#include <gtest/gtest.h>

namespace spatialcot {
namespace {

TabletopScene SmallScene() {
  TabletopScene s;
  s.table.polygon_T = {{-0.6, -0.4}, {0.6, -0.4}, {0.6, 0.4}, {-0.6, 0.4}};
  TableObject plate{"plate_0",          "plate",         ShapeType::kCylinder,
                    {0.26, 0.26, 0.02}, {0.0, 0.0, 0.0}, std::nullopt};
  TableObject cup{"cup_0",          "cup",    ShapeType::kCylinder, {0.08, 0.08, 0.1},
                  {0.01, 0.0, 0.0}, "plate_0"};
  TableObject book{"book_0",          "book",          ShapeType::kBox,
                   {0.2, 0.15, 0.03}, {0.3, 0.1, 0.4}, std::nullopt};
  s.objects = {plate, cup, book};
  return s;
}

TEST(TabletopTest, LookupsAndHeights) {
  const TabletopScene s = SmallScene();
  EXPECT_TRUE(s.Has("cup_0"));
  EXPECT_EQ(s.Find("nope"), nullptr);
  EXPECT_THROW(s.Get("nope"), std::out_of_range);
  EXPECT_DOUBLE_EQ(s.BaseHeight("cup_0"), 0.02);
  EXPECT_DOUBLE_EQ(s.BaseHeight("plate_0"), 0.0);
  EXPECT_EQ(s.ObjectsOn("plate_0"), std::vector<std::string>{"cup_0"});
  EXPECT_TRUE(s.Validate().ok());
}

// A book stacked on a book with an overhang runs into a taller neighbour on the table, not into a
// lower one under the overhang; on the same level any overlap counts.
TEST(TabletopTest, PlacementConflictsSeeOverhangsIntoTallerNeighbours) {
  TabletopScene s;
  s.table.polygon_T = {{-0.6, -0.4}, {0.6, -0.4}, {0.6, 0.4}, {-0.6, 0.4}};
  TableObject base{"book_1",          "book",          ShapeType::kBox,
                   {0.2, 0.25, 0.04}, {0.0, 0.0, 0.0}, std::nullopt};
  TableObject top{"book_2",           "book",          ShapeType::kBox,
                  {0.25, 0.25, 0.04}, {0.4, 0.3, 0.0}, std::nullopt};
  TableObject stapler{"stapler_1",        "stapler",        ShapeType::kBox,
                      {0.05, 0.15, 0.06}, {0.14, 0.0, 0.0}, std::nullopt};
  TableObject phone{"phone_1",          "phone",           ShapeType::kBox,
                    {0.07, 0.15, 0.01}, {-0.14, 0.0, 0.0}, std::nullopt};
  s.objects = {base, top, stapler, phone};
  ASSERT_TRUE(s.Validate().ok());
  // On book_1 (from 4 to 8 cm): reaching over the phone (1 cm tall) is fine, shifted onto the
  // stapler (6 cm tall) it runs into it.
  EXPECT_TRUE(PlacementConflicts(s, "book_2", {-0.02, 0.0, 0.0}, "book_1").empty());
  EXPECT_EQ(PlacementConflicts(s, "book_2", {0.03, 0.0, 0.0}, "book_1"),
            std::vector<std::string>{"stapler_1"});
  // On the table it overlaps book_1 and the stapler.
  EXPECT_EQ(PlacementConflicts(s, "book_2", {0.05, 0.0, 0.0}, std::nullopt),
            (std::vector<std::string>{"book_1", "stapler_1"}));
  // The clearance applies at every level.
  EXPECT_EQ(PlacementConflicts(s, "book_2", {-0.02, 0.0, 0.0}, "book_1", 0.0),
            std::vector<std::string>{});
  EXPECT_EQ(PlacementConflicts(s, "book_2", {0.0, 0.0, 0.0}, "book_1", 0.02),
            std::vector<std::string>{"stapler_1"});
  // A neighbour 1 mm lower than the stacked book's bottom: no overlap in height, unless the
  // heights are known only to within a vertical clearance (perceived heights); the support under
  // the book never counts.
  TabletopScene t = s;
  t.objects[3].size_m.z() = 0.039;  // the phone, now nearly as tall as book_1
  EXPECT_TRUE(PlacementConflicts(t, "book_2", {-0.02, 0.0, 0.0}, "book_1").empty());
  EXPECT_EQ(PlacementConflicts(t, "book_2", {-0.02, 0.0, 0.0}, "book_1", 0.0, 0.01),
            std::vector<std::string>{"phone_1"});
}

TEST(TabletopTest, ValidateFindsBrokenScenes) {
  TabletopScene s = SmallScene();
  s.objects[0].on = "cup_0";  // cycle
  EXPECT_NE(s.Validate().message().find("cycle"), std::string::npos);
  s = SmallScene();
  s.objects[2].id = "cup_0";
  EXPECT_NE(s.Validate().message().find("used twice"), std::string::npos);
  s = SmallScene();
  s.objects[1].on = "saucer_9";
  EXPECT_NE(s.Validate().message().find("does not exist"), std::string::npos);
}

TEST(TabletopTest, TaskJsonRoundTripIsLossless) {
  TabletopTask t;
  t.id = "t1";
  t.level = 2;
  t.family = "single_relation";
  t.instruction = "Put the book to the right of the plate.";
  t.seed = 123456789012345ULL;
  t.scene = SmallScene();
  Predicate p;
  p.relation = Relation::kRightOf;
  p.subjects = {"book_0"};
  p.reference = "plate_0";
  p.margin_m = 0.02;
  Predicate near;
  near.relation = Relation::kNear;
  near.subjects = {"cup_0"};
  near.reference = "plate_0";
  near.max_m = 0.3;
  Predicate inside;
  inside.relation = Relation::kInside;
  inside.subjects = {"book_0"};
  inside.region_T = {{0, 0}, {0.5, 0}, {0.5, 0.4}};
  t.goal.any_of = {{p, near}, {inside}};
  t.reference_layout = SmallScene();
  const Json j = ToJson(t);
  const auto back = TaskFromJson(Json::parse(j.dump()));
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(ToJson(*back).dump(), j.dump());
}

TEST(TabletopTest, BadJsonNamesTheField) {
  Json j = ToJson(SmallScene());
  j["objects"][1]["shape"] = "sphere";
  auto r = SceneFromJson(j);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("object 'cup_0'.shape"), std::string::npos);
  j = ToJson(SmallScene());
  j["objects"][0].erase("pose");
  r = SceneFromJson(j);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("missing field 'pose'"), std::string::npos);
  EXPECT_FALSE(ParseRelation("above").ok());
}

TEST(TabletopTest, PredicateIdListsAreCheckedByName) {
  const Json ok =
      Json::parse(R"({"relation": "left_of", "subjects": ["a", "b"], "references": ["c"]})");
  auto p = PredicateFromJson(ok);
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_EQ(p->subjects, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(p->references, (std::vector<std::string>{"c"}));
  EXPECT_TRUE(PredicateFromJson(Json::parse(R"({"relation": "no_overlap"})"))->subjects.empty());
  for (const char* key : {"subjects", "references"}) {
    Json bad = ok;
    bad[key] = "a";
    auto r = PredicateFromJson(bad);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().message(),
              std::string("predicate 'left_of'.") + key + ": expected an array of ids");
    bad[key] = Json::parse(R"(["a", 3])");
    r = PredicateFromJson(bad);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().message(),
              std::string("predicate 'left_of'.") + key + ": expected strings");
  }
}

}  // namespace
}  // namespace spatialcot

namespace spatialcot {
namespace {
TEST(TabletopTest, EveryRelationNameRoundTrips) {
  for (int r = 0; r <= static_cast<int>(Relation::kFacing); ++r) {
    const auto rel = static_cast<Relation>(r);
    const std::string name = RelationName(rel);
    EXPECT_NE(name, "unknown");
    const auto back = ParseRelation(name);
    ASSERT_TRUE(back.ok()) << name;
    EXPECT_EQ(*back, rel);
  }
}
}  // namespace
}  // namespace spatialcot
