// The answer-parsing corpus (corpus/answers.jsonl, written by corpus/make_corpus.py): every
// answer with its expected result, malformed ones included.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <set>
#include <string>

#include "spatialcot/core/io.h"
#include "spatialcot/core/random.h"
#include "spatialcot/core/tabletop.h"
#include "spatialcot/vlm/parse.h"

namespace spatialcot::vlm {
namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string CodeName(StatusCode code) {
  switch (code) {
    case StatusCode::kInvalidArgument:
      return "invalid_argument";
    case StatusCode::kOutOfRange:
      return "out_of_range";
    default:
      return std::string(StatusCodeName(code));
  }
}

std::vector<Json> LoadCorpus() {
  std::ifstream in(std::string(SPATIALCOT_VLM_CORPUS_DIR) + "/answers.jsonl");
  std::vector<Json> entries;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) entries.push_back(Json::parse(line));
  }
  return entries;
}

void ExpectPoint(const Json& expected, const Vector2& actual, const std::string& what) {
  ASSERT_TRUE(expected.is_array() && expected.size() == 2) << what;
  EXPECT_NEAR(actual.x(), expected[0].get<double>(), 1e-9) << what;
  EXPECT_NEAR(actual.y(), expected[1].get<double>(), 1e-9) << what;
}

void CheckEntry(const Json& e) {
  const std::string name = e.at("name");
  SCOPED_TRACE("corpus entry " + name + ": " + e.at("text").get<std::string>());
  ParseOptions options;
  auto format = ParseCoordFormat(e.at("format").get<std::string>());
  ASSERT_TRUE(format.ok());
  options.format = *format;
  const std::string kind = e.at("kind");
  options.kind = kind == "navigation"  ? TaskKind::kNavigation
                 : kind == "alignment" ? TaskKind::kAlignment
                                       : TaskKind::kTabletop;
  if (e.contains("image_size")) {
    options.image_width_px = e["image_size"][0];
    options.image_height_px = e["image_size"][1];
  }
  const Json& x = e.at("expect");
  const auto result = ParseAnswer(e.at("text"), options);
  if (!x.at("ok").get<bool>()) {
    ASSERT_FALSE(result.ok()) << "expected an error, got " << OutputToJson(*result).dump();
    EXPECT_EQ(CodeName(result.status().code()), x.at("code").get<std::string>()) << result.status();
    EXPECT_NE(Lower(result.status().message()).find(Lower(x.at("error_contains"))),
              std::string::npos)
        << result.status();
    return;
  }
  ASSERT_TRUE(result.ok()) << result.status();
  const ReasonerOutput& out = *result;
  EXPECT_EQ(out.raw_text, e.at("text").get<std::string>());
  EXPECT_EQ(ActionKindName(out.action), x.at("action").get<std::string>());
  if (x.contains("move")) {
    ASSERT_TRUE(out.move.has_value());
    ExpectPoint(x["move"][0], out.move->start_norm, "move start");
    ExpectPoint(x["move"][1], out.move->end_norm, "move end");
  } else {
    EXPECT_FALSE(out.move.has_value());
  }
  if (x.contains("points")) {
    ASSERT_EQ(out.points.size(), x["points"].size());
    for (size_t i = 0; i < out.points.size(); ++i)
      ExpectPoint(x["points"][i], out.points[i], "point");
  }
  const size_t plan_size = x.contains("plan") ? x["plan"].size() : 0;
  ASSERT_EQ(out.layout.size(), plan_size);
  for (size_t i = 0; i < plan_size; ++i) {
    ExpectPoint(x["plan"][i][0], out.layout[i].start_norm, "plan start");
    ExpectPoint(x["plan"][i][1], out.layout[i].end_norm, "plan end");
  }
  const size_t relations_size = x.contains("relations") ? x["relations"].size() : 0;
  ASSERT_EQ(out.relations.size(), relations_size);
  for (size_t i = 0; i < relations_size; ++i) {
    EXPECT_EQ(RelationName(out.relations[i].relation), x["relations"][i]["relation"]);
    ExpectPoint(x["relations"][i]["subject"], out.relations[i].subject_norm, "subject");
    ExpectPoint(x["relations"][i]["reference"], out.relations[i].reference_norm, "reference");
  }
  if (x.contains("answer")) {
    EXPECT_EQ(out.answer, x["answer"].get<std::string>());
  }
  if (x.contains("adjustment")) {
    ASSERT_TRUE(out.adjustment.has_value());
    EXPECT_EQ(ViewAdjustmentName(*out.adjustment), x["adjustment"].get<std::string>());
  } else {
    EXPECT_FALSE(out.adjustment.has_value());
  }
  if (x.contains("thought_contains")) {
    EXPECT_NE(out.thought.find(x["thought_contains"].get<std::string>()), std::string::npos)
        << "thought: " << out.thought;
  }
  if (x.value("thought_empty", false)) {
    EXPECT_TRUE(out.thought.empty()) << out.thought;
  }
}

TEST(ParseCorpus, EveryAnswerGivesItsExpectedResult) {
  const auto entries = LoadCorpus();
  ASSERT_GE(entries.size(), 150u);
  std::set<std::string> names;
  int errors = 0;
  std::set<std::string> formats;
  for (const auto& e : entries) {
    EXPECT_TRUE(names.insert(e.at("name").get<std::string>()).second) << e.at("name");
    if (!e.at("expect").at("ok").get<bool>()) ++errors;
    formats.insert(e.at("format").get<std::string>());
    CheckEntry(e);
  }
  // The corpus covers malformed answers and every format.
  EXPECT_GE(errors, 40);
  EXPECT_EQ(formats.size(), 5u);
}

// Formatting an answer and parsing it back gives the same output (to two decimals).
TEST(ParseCorpus, FormattedAnswersOfTheCorpusRoundTrip) {
  int round_trips = 0;
  for (const auto& e : LoadCorpus()) {
    if (!e.at("expect").at("ok").get<bool>() || e.at("kind") != "tabletop") continue;
    ParseOptions options;
    options.format = *ParseCoordFormat(e.at("format").get<std::string>());
    if (e.contains("image_size")) {
      options.image_width_px = e["image_size"][0];
      options.image_height_px = e["image_size"][1];
    }
    const auto first = ParseAnswer(e.at("text"), options);
    ASSERT_TRUE(first.ok()) << e.at("name");
    const std::string text = FormatManipulationAnswer(*first, true);
    const auto second = ParseAnswer(text);
    ASSERT_TRUE(second.ok()) << text << ": " << second.status();
    EXPECT_EQ(second->action, first->action);
    if (first->move) {
      EXPECT_NEAR(second->move->start_norm.x(), first->move->start_norm.x(), 0.005 + 1e-12);
      EXPECT_NEAR(second->move->end_norm.y(), first->move->end_norm.y(), 0.005 + 1e-12);
    }
    EXPECT_EQ(second->layout.size(), first->layout.size());
    EXPECT_EQ(second->relations.size(), first->relations.size());
    ++round_trips;
  }
  EXPECT_GT(round_trips, 50);
}

// Mutated corpus answers (characters deleted, duplicated, replaced by ones that matter to the
// grammar) never crash the parser; what parses has finite coordinates in [0, 1].
TEST(ParseCorpus, MutatedAnswersNeverCrashOrLeaveTheImage) {
  const std::string alphabet = "()[],.;:0123456789- \n<>\"=xyActionThoughtPlan_e";
  RandomGenerator rng(2026);
  int parsed = 0, rejected = 0;
  auto in_image = [](const Vector2& p) {
    return std::isfinite(p.x()) && std::isfinite(p.y()) && p.x() >= 0 && p.x() <= 1 && p.y() >= 0 &&
           p.y() <= 1;
  };
  for (const auto& e : LoadCorpus()) {
    ParseOptions options;
    options.format = *ParseCoordFormat(e.at("format").get<std::string>());
    const std::string kind = e.at("kind");
    options.kind = kind == "navigation"  ? TaskKind::kNavigation
                   : kind == "alignment" ? TaskKind::kAlignment
                                         : TaskKind::kTabletop;
    if (e.contains("image_size")) {
      options.image_width_px = e["image_size"][0];
      options.image_height_px = e["image_size"][1];
    }
    const std::string original = e.at("text");
    for (int trial = 0; trial < 40; ++trial) {
      std::string text = original;
      const int edits = static_cast<int>(rng.UniformInt(1, 4));
      for (int k = 0; k < edits && !text.empty(); ++k) {
        const auto at =
            static_cast<size_t>(rng.UniformInt(0, static_cast<int64_t>(text.size()) - 1));
        const char c = alphabet[static_cast<size_t>(
            rng.UniformInt(0, static_cast<int64_t>(alphabet.size()) - 1))];
        switch (rng.UniformInt(0, 2)) {
          case 0:
            text.erase(at, 1);
            break;
          case 1:
            text.insert(text.begin() + static_cast<std::ptrdiff_t>(at), c);
            break;
          default:
            text[at] = c;
        }
      }
      const auto result = ParseAnswer(text, options);
      if (!result.ok()) {
        ++rejected;
        EXPECT_FALSE(result.status().message().empty());
        continue;
      }
      ++parsed;
      if (result->move) {
        EXPECT_TRUE(in_image(result->move->start_norm)) << text;
        EXPECT_TRUE(in_image(result->move->end_norm)) << text;
      }
      for (const auto& p : result->points) EXPECT_TRUE(in_image(p)) << text;
      for (const auto& m : result->layout)
        EXPECT_TRUE(in_image(m.start_norm) && in_image(m.end_norm));
      for (const auto& r : result->relations)
        EXPECT_TRUE(in_image(r.subject_norm) && in_image(r.reference_norm));
    }
  }
  // Both outcomes occur (the mutations are neither all harmless nor all fatal).
  EXPECT_GT(parsed, 1000);
  EXPECT_GT(rejected, 500);
}

}  // namespace
}  // namespace spatialcot::vlm
