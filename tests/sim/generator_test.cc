#include "spatialcot/sim/generator.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "spatialcot/sim/categories.h"
#include "spatialcot/sim/predicates.h"
#include "spatialcot/sim/task_io.h"

namespace spatialcot::sim {
namespace {

// The instruction templates of docs/tasks.md, as a matcher (word for word).
bool MatchesTemplate(const std::string& family, const std::string& text) {
  std::vector<std::string> singular, plural;
  for (const auto& c : Categories()) {
    singular.push_back(c.name);
    plural.push_back(c.plural);
  }
  auto any = [&](const std::vector<std::string>& words, const std::string& prefix,
                 const std::string& suffix) {
    for (const auto& w : words)
      if (text == prefix + w + suffix) return true;
    return false;
  };
  if (family == "dining") {
    return text == "Set up a dining table for me." ||
           text == "Set up a dining table for two people." ||
           text == "Set up a dining table for three people." ||
           text == "Set up a dining table for four people.";
  }
  if (family == "tidy_desk")
    return any(plural, "Tidy the desk: stack the ", " and move everything else to the back.");
  if (family == "sort") {
    for (const auto& a : plural)
      for (const auto& b : plural)
        if (a != b && text == "Sort the objects: put the " + a + " on the left and the " + b +
                                  " on the right.")
          return true;
    for (const std::string g1 : {"dining", "desk", "kitchen"})
      for (const std::string g2 : {"dining", "desk", "kitchen"})
        if (g1 != g2 && text == "Sort the objects by group: " + g1 + " things on the left, " + g2 +
                                    " things on the right.")
          return true;
    return false;
  }
  if (family == "line_up")
    return text == "Line up the objects in a row from smallest to largest, left to right.";
  if (family == "stack") return any(plural, "Stack the ", " with the largest at the bottom.");
  if (family == "unstack") return text == "Unstack everything and put all objects on the table.";
  if (family == "put_on") {
    for (const auto& a : singular)
      if (any(singular, "Put the " + a + " on the ", ".")) return true;
    return false;
  }
  if (family == "make_room")
    return any(singular, "Make room for a ", " in the middle of the table.");
  if (family == "single_relation") {
    for (const auto& a : singular)
      for (const std::string rel : {" to the left of the ", " to the right of the ",
                                    " in front of the ", " behind the ", " next to the "})
        if (any(singular, "Put the " + a + rel, ".")) return true;
    return false;
  }
  return false;
}

class GeneratorLevelTest : public ::testing::TestWithParam<int> {};

TEST_P(GeneratorLevelTest, FiveHundredTasksKeepTheLevelRulesAndAreSolvable) {
  const int level = GetParam();
  std::map<std::string, int> families;
  for (uint64_t seed = 0; seed < 500; ++seed) {
    GeneratorOptions o;
    o.level = level;
    o.seed = seed;
    auto task = GenerateTask(o);
    ASSERT_TRUE(task.ok()) << "seed " << seed << ": " << task.status();
    const TabletopTask& t = *task;
    ++families[t.family];
    SCOPED_TRACE("seed " + std::to_string(seed) + " " + t.family + ": " + t.instruction);
    ASSERT_TRUE(CheckLevelRules(t).ok()) << CheckLevelRules(t);
    // Level rules, checked here independently of CheckLevelRules.
    const int n = static_cast<int>(t.scene.objects.size());
    std::set<std::string> cats;
    bool stacked = false;
    for (const auto& obj : t.scene.objects) {
      cats.insert(obj.category);
      stacked = stacked || obj.on.has_value();
      ASSERT_NE(FindCategory(obj.category), nullptr);
    }
    for (const auto& obj : t.reference_layout->objects) stacked = stacked || obj.on.has_value();
    switch (level) {
      case 1:
        EXPECT_TRUE(n >= 1 && n <= 3);
        EXPECT_EQ(static_cast<int>(cats.size()), n);
        EXPECT_FALSE(stacked);
        break;
      case 2:
        EXPECT_TRUE(n >= 4 && n <= 5);
        EXPECT_EQ(static_cast<int>(cats.size()), n);
        EXPECT_TRUE(stacked);
        break;
      case 3:
        EXPECT_TRUE(n >= 6 && n <= 8);
        EXPECT_LT(static_cast<int>(cats.size()), n);
        EXPECT_TRUE(stacked);
        break;
      default:
        EXPECT_GE(n, 9);
        EXPECT_LT(static_cast<int>(cats.size()), n);
        EXPECT_TRUE(stacked);
    }
    EXPECT_TRUE(MatchesTemplate(t.family, t.instruction));
    EXPECT_EQ(t.step_limit, 2 * n + 6);
    const auto [lo, hi] = PolygonBounds(t.scene.table.polygon_T);
    EXPECT_GE(hi.x() - lo.x(), 1.2 - 1e-9);
    EXPECT_LE(hi.x() - lo.x(), 1.6 + 1e-9);
    EXPECT_GE(hi.y() - lo.y(), 0.8 - 1e-9);
    EXPECT_LE(hi.y() - lo.y(), 1.0 + 1e-9);
    // Collision-free start, solvable goal, not already solved.
    EXPECT_TRUE(CheckPhysicalScene(t.scene).ok()) << CheckPhysicalScene(t.scene);
    ASSERT_TRUE(t.reference_layout.has_value());
    EXPECT_TRUE(CheckPhysicalScene(*t.reference_layout).ok());
    const GoalCheck ref = CheckGoal(t.goal, *t.reference_layout);
    EXPECT_TRUE(ref.holds) << ref.Summary();
    EXPECT_FALSE(CheckGoal(t.goal, t.scene).holds);
    // The reference keeps the objects and their yaws (moves keep yaw).
    ASSERT_EQ(t.reference_layout->objects.size(), t.scene.objects.size());
    for (size_t i = 0; i < t.scene.objects.size(); ++i) {
      EXPECT_EQ(t.reference_layout->objects[i].id, t.scene.objects[i].id);
      EXPECT_EQ(t.reference_layout->objects[i].pose.yaw_rad, t.scene.objects[i].pose.yaw_rad);
      EXPECT_EQ(t.reference_layout->objects[i].size_m, t.scene.objects[i].size_m);
    }
    // Every alternative ends with within_table and no_overlap.
    for (const auto& alt : t.goal.any_of) {
      ASSERT_GE(alt.size(), 2u);
      EXPECT_EQ(alt[alt.size() - 2].relation, Relation::kWithinTable);
      EXPECT_EQ(alt.back().relation, Relation::kNoOverlap);
    }
    if (HasFailure()) return;
  }
  // Every family possible at the level occurs.
  for (const auto& f : FamiliesAtLevel(level)) EXPECT_GT(families[f], 0) << f;
}

INSTANTIATE_TEST_SUITE_P(Levels, GeneratorLevelTest, ::testing::Values(1, 2, 3, 4));

TEST(GeneratorTest, SameSeedSameTaskJson) {
  for (int level = 1; level <= 4; ++level) {
    GeneratorOptions o;
    o.level = level;
    o.seed = 42;
    const auto a = GenerateTask(o);
    const auto b = GenerateTask(o);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(EncodeTask(*a).dump(), EncodeTask(*b).dump());
    o.seed = 43;
    const auto c = GenerateTask(o);
    ASSERT_TRUE(c.ok());
    EXPECT_NE(EncodeTask(*a).dump(), EncodeTask(*c).dump());
  }
}

TEST(GeneratorTest, JsonRoundTripIsLossless) {
  for (const auto& family : FamiliesAtLevel(3)) {
    GeneratorOptions o;
    o.level = 3;
    o.seed = 7;
    o.family = family;
    const auto t = GenerateTask(o);
    ASSERT_TRUE(t.ok()) << family << ": " << t.status();
    const Json j = EncodeTask(*t);
    const auto back = DecodeTask(j);
    ASSERT_TRUE(back.ok()) << family << ": " << back.status();
    EXPECT_EQ(EncodeTask(*back).dump(), j.dump()) << family;
    EXPECT_EQ(CheckGoal(back->goal, *back->reference_layout).holds, true) << family;
  }
}

TEST(GeneratorTest, EveryFamilyAtEveryPossibleLevel) {
  for (int level = 1; level <= 4; ++level) {
    for (const auto& family : FamiliesAtLevel(level)) {
      for (uint64_t seed = 0; seed < 20; ++seed) {
        GeneratorOptions o;
        o.level = level;
        o.seed = seed;
        o.family = family;
        const auto t = GenerateTask(o);
        ASSERT_TRUE(t.ok()) << family << " level " << level << ": " << t.status();
        EXPECT_EQ(t->family, family);
      }
    }
  }
}

TEST(GeneratorTest, OptionsValidate) {
  GeneratorOptions o;
  o.level = 0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o.level = 5;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o.level = 1;
  o.family = "juggle";
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o.family = "stack";  // needs repeated categories
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o.family = "unstack";
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o.level = 2;
  EXPECT_NO_THROW(o.Validate());
  EXPECT_EQ(FamiliesAtLevel(1).size(), 5u);
  EXPECT_EQ(FamiliesAtLevel(4).size(), TaskFamilies().size());
}

TEST(CategoriesTest, DocumentedCategoriesWithRealSizes) {
  EXPECT_GE(Categories().size(), 25u);
  for (const auto& c : Categories()) {
    EXPECT_TRUE(c.group == "dining" || c.group == "desk" || c.group == "kitchen") << c.name;
    for (int i = 0; i < 3; ++i) {
      EXPECT_GT(c.min_size_m[i], 0.004) << c.name;
      EXPECT_LE(c.min_size_m[i], c.max_size_m[i]) << c.name;
      EXPECT_LT(c.max_size_m[i], 0.5) << c.name;
    }
    if (c.shape == ShapeType::kCylinder) {
      EXPECT_EQ(c.min_size_m.x(), c.min_size_m.y());
    }
  }
  ASSERT_NE(FindCategory("cutting board"), nullptr);
  EXPECT_EQ(FindCategory("cutting_board"), FindCategory("cutting board"));
  EXPECT_EQ(FindCategory("knife")->plural, "knives");
  EXPECT_EQ(FindCategory("mouse")->plural, "mice");
  EXPECT_EQ(FindCategory("glass")->plural, "glasses");
  EXPECT_EQ(FindCategory("unicorn"), nullptr);
  EXPECT_EQ(CategoryOfId("cutting_board_2"), FindCategory("cutting board"));
  EXPECT_EQ(CategoryOfId("box_10"), FindCategory("box"));
  EXPECT_TRUE(FindCategory("saucer")->can_support);
  EXPECT_FALSE(FindCategory("cup")->can_support);
  for (const char* s : {"book", "notebook", "plate", "bowl", "saucer", "box", "cutting board"})
    EXPECT_TRUE(FindCategory(s)->stackable) << s;
}

}  // namespace
}  // namespace spatialcot::sim

namespace spatialcot::sim {
namespace {

TEST(PhysicalSceneTest, OverhangIntoATallerNeighbourIsRejected) {
  auto make = [](const std::string& id, const std::string& cat, double x, double y) {
    const CategoryInfo& c = GetCategory(cat);
    TableObject o;
    o.id = id;
    o.category = c.name;
    o.shape = c.shape;
    o.size_m = c.max_size_m;
    o.pose = {x, y, 0.0};
    return o;
  };
  TabletopScene s;
  s.table.polygon_T = {{-0.7, -0.45}, {0.7, -0.45}, {0.7, 0.45}, {-0.7, 0.45}};
  // A book (0.2 wide) on a saucer (0.16), overhanging 0.02 m to the right.
  TableObject book = make("book_1", "book", 0.0, 0.0);
  book.on = "saucer_1";
  s.objects = {make("saucer_1", "saucer", 0.0, 0.0), book};
  EXPECT_TRUE(CheckPhysicalScene(s).ok()) << CheckPhysicalScene(s);
  // A flat napkin under the overhang: below the book's base, fine.
  s.objects.push_back(make("napkin_1", "napkin", 0.19, 0.0));
  EXPECT_TRUE(CheckPhysicalScene(s).ok()) << CheckPhysicalScene(s);
  // A bottle under the overhang reaches into the book.
  s.objects.back() = make("bottle_1", "bottle", 0.13, 0.0);
  EXPECT_FALSE(CheckPhysicalScene(s).ok());
  // Centre off the supporter, supporter that cannot support, off the table.
  s.objects.pop_back();
  s.objects[1].pose.x = 0.09;
  EXPECT_FALSE(CheckPhysicalScene(s).ok());
  s.objects[1].pose.x = 0.0;
  s.objects[0].category = "cup";
  EXPECT_FALSE(CheckPhysicalScene(s).ok());
  s.objects[0].category = "saucer";
  s.objects[0].pose.x = s.objects[1].pose.x = 0.65;
  EXPECT_FALSE(CheckPhysicalScene(s).ok());
}

}  // namespace
}  // namespace spatialcot::sim
