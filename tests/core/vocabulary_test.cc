#include "spatialcot/core/vocabulary.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

namespace spatialcot {
namespace {

std::vector<std::string> Cells(const std::string& row) {
  std::vector<std::string> out;
  std::stringstream ss(row);
  std::string cell;
  std::getline(ss, cell, '|');  // before the first bar
  while (std::getline(ss, cell, '|')) {
    const size_t a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
    out.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
  }
  if (!out.empty() && out.back().empty()) out.pop_back();
  return out;
}

// docs/tasks.md's category table is the core vocabulary, row by row.
TEST(VocabularyTest, TheDocsTableIsTheVocabulary) {
  std::ifstream in(std::string(SPATIALCOT_DOCS_DIR) + "/tasks.md");
  ASSERT_TRUE(in) << "cannot read docs/tasks.md";
  std::string line;
  while (std::getline(in, line) && line.rfind("## Categories", 0) != 0) {
  }
  ASSERT_FALSE(in.eof()) << "docs/tasks.md has no '## Categories' section";
  std::vector<std::vector<std::string>> rows;
  bool in_table = false;
  while (std::getline(in, line)) {
    if (line.rfind("|", 0) != 0) {
      if (in_table) break;
      continue;
    }
    in_table = true;
    rows.push_back(Cells(line));
  }
  ASSERT_GE(rows.size(), 2u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"category", "plural", "group", "shape"}));
  rows.erase(rows.begin(), rows.begin() + 2);  // header and separator
  const auto& cats = TabletopCategories();
  ASSERT_EQ(rows.size(), cats.size());
  for (size_t i = 0; i < cats.size(); ++i) {
    const std::vector<std::string> want = {
        cats[i].name, cats[i].plural, cats[i].group,
        cats[i].shape == ShapeType::kCylinder ? "cylinder" : "box"};
    EXPECT_EQ(rows[i], want) << "row " << i;
  }
}

TEST(VocabularyTest, LookupsAndGroups) {
  std::set<std::string> names;
  for (const auto& c : TabletopCategories()) {
    EXPECT_TRUE(names.insert(c.name).second) << c.name;
    EXPECT_TRUE(IsCategoryGroup(c.group)) << c.name;
    EXPECT_EQ(FindTabletopCategory(c.name), &c);
    EXPECT_EQ(FindTabletopCategory(c.plural), &c);
    EXPECT_EQ(FindTabletopCategory(CategoryIdStem(c.name)), &c);
  }
  EXPECT_EQ(FindTabletopCategory("cutting_boards")->name, "cutting board");
  EXPECT_EQ(FindTabletopCategory("spork"), nullptr);
  EXPECT_FALSE(IsCategoryGroup("cutlery"));
  // Every group has members.
  for (const auto& g : CategoryGroups()) {
    int n = 0;
    for (const auto& c : TabletopCategories()) n += c.group == g;
    EXPECT_GT(n, 0) << g;
  }
  EXPECT_EQ(CategoryIdStem("cutting board"), "cutting_board");
}

}  // namespace
}  // namespace spatialcot
