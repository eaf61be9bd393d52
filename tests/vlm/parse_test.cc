#include "spatialcot/vlm/parse.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "spatialcot/core/tabletop.h"

namespace spatialcot::vlm {
namespace {

ReasonerOutput MoveOutput() {
  ReasonerOutput out;
  out.thought = "The fork belongs left of the plate.\nThe left side is free.";
  out.action = ActionKind::kMove;
  out.move = ImageMove{{0.31, 0.62}, {0.55, 0.40}};
  out.layout = {*out.move, ImageMove{{0.20, 0.30}, {0.25, 0.70}}};
  IntendedRelation r1;
  r1.relation = Relation::kLeftOf;
  r1.subject_norm = {0.55, 0.40};
  r1.reference_norm = {0.60, 0.45};
  IntendedRelation r2;
  r2.relation = Relation::kNear;
  r2.subject_norm = {0.70, 0.52};
  r2.reference_norm = {0.50, 0.55};
  out.relations = {r1, r2};
  return out;
}

TEST(FormatAnswer, WritesTheFixedGrammar) {
  EXPECT_EQ(FormatMoveAction(ImageMove{{0.31, 0.62}, {0.55, 0.4}}),
            "move (0.31, 0.62) to (0.55, 0.40)");
  EXPECT_EQ(FormatManipulationAnswer(MoveOutput(), true),
            "Thought: The fork belongs left of the plate.\nThe left side is free.\n"
            "Action: move (0.31, 0.62) to (0.55, 0.40)\n"
            "Plan: move (0.31, 0.62) to (0.55, 0.40); move (0.20, 0.30) to (0.25, 0.70)\n"
            "Relations: (0.55, 0.40) left_of (0.60, 0.45); (0.70, 0.52) near (0.50, 0.55)");
  ReasonerOutput simple;
  simple.action = ActionKind::kMove;
  simple.thought = "ignored without rationale";
  simple.move = ImageMove{{0.1, 0.2}, {0.3, 0.4}};
  EXPECT_EQ(FormatManipulationAnswer(simple, false), "Action: move (0.10, 0.20) to (0.30, 0.40)");
  ReasonerOutput done;
  done.action = ActionKind::kDone;
  done.thought = "All set.";
  EXPECT_EQ(FormatManipulationAnswer(done, true), "Thought: All set.\nAction: done");
  EXPECT_EQ(FormatNavigationAnswer("Kitchen is left.", {0.3, 0.82}, "dishwasher"),
            "Thought: Kitchen is left.\nAction: I should go to (0.30, 0.82) to find the "
            "dishwasher.");
}

TEST(FormatAnswer, RejectsWhatTheGrammarCannotSay) {
  ReasonerOutput goto_output;
  goto_output.action = ActionKind::kGoTo;
  EXPECT_THROW(FormatManipulationAnswer(goto_output, true), std::invalid_argument);
  ReasonerOutput no_move;
  no_move.action = ActionKind::kMove;
  EXPECT_THROW(FormatManipulationAnswer(no_move, true), std::invalid_argument);
  EXPECT_THROW(FormatMoveAction(ImageMove{{1.2, 0.5}, {0.1, 0.1}}), std::invalid_argument);
}

TEST(FormatAnswer, RoundTripsThroughParseAnswer) {
  const ReasonerOutput original = MoveOutput();
  const auto parsed = ParseAnswer(FormatManipulationAnswer(original, true));
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_EQ(parsed->thought, original.thought);
  EXPECT_EQ(parsed->action, ActionKind::kMove);
  EXPECT_TRUE(parsed->move->start_norm.isApprox(original.move->start_norm));
  ASSERT_EQ(parsed->layout.size(), 2u);
  EXPECT_TRUE(parsed->layout[1].end_norm.isApprox(original.layout[1].end_norm));
  ASSERT_EQ(parsed->relations.size(), 2u);
  EXPECT_EQ(parsed->relations[1].relation, Relation::kNear);
  EXPECT_TRUE(parsed->relations[0].reference_norm.isApprox(Vector2(0.60, 0.45)));

  ParseOptions nav;
  nav.kind = TaskKind::kNavigation;
  const auto goto_parsed =
      ParseAnswer(FormatNavigationAnswer("Beds are in bedrooms.", {0.71, 0.88}, "bed"), nav);
  ASSERT_TRUE(goto_parsed.ok()) << goto_parsed.status();
  EXPECT_EQ(goto_parsed->action, ActionKind::kGoTo);
  EXPECT_EQ(goto_parsed->thought, "Beds are in bedrooms.");
  EXPECT_TRUE(goto_parsed->points.at(0).isApprox(Vector2(0.71, 0.88)));
}

TEST(ParseAnswer, FormatNamesRoundTrip) {
  for (CoordFormat f : {CoordFormat::kNormalized, CoordFormat::kQwen1000, CoordFormat::kPixels,
                        CoordFormat::kMolmo, CoordFormat::kAuto}) {
    const auto parsed = ParseCoordFormat(CoordFormatName(f));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, f);
  }
  const auto bad = ParseCoordFormat("percent");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("qwen1000"), std::string::npos);
}

TEST(ParseAnswerOfAnyKind, RecognizesTheKindOfTheAnswer) {
  const auto move = ParseAnswerOfAnyKind("Thought: x\nAction: move (0.31, 0.62) to (0.55, 0.40)");
  ASSERT_TRUE(move.ok()) << move.status();
  EXPECT_EQ(move->kind, TaskKind::kTabletop);
  EXPECT_EQ(move->output.action, ActionKind::kMove);
  const auto done = ParseAnswerOfAnyKind("Action: done");
  ASSERT_TRUE(done.ok()) << done.status();
  EXPECT_EQ(done->kind, TaskKind::kTabletop);
  EXPECT_EQ(done->output.action, ActionKind::kDone);
  const auto go = ParseAnswerOfAnyKind(
      "Thought: kitchen\nAction: I should go to (0.30, 0.82) to find the sink.");
  ASSERT_TRUE(go.ok()) << go.status();
  EXPECT_EQ(go->kind, TaskKind::kNavigation);
  EXPECT_EQ(go->output.action, ActionKind::kGoTo);
  const auto yes = ParseAnswerOfAnyKind("Yes");
  ASSERT_TRUE(yes.ok()) << yes.status();
  EXPECT_EQ(yes->kind, TaskKind::kAlignment);
  // An answer that fits none says why for each kind.
  const auto none = ParseAnswerOfAnyKind("");
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.status().message().find("as tabletop"), std::string::npos);
  EXPECT_NE(none.status().message().find("as navigation"), std::string::npos);
  EXPECT_NE(none.status().message().find("as alignment"), std::string::npos);
  EXPECT_EQ(TaskKindName(TaskKind::kNavigation), "navigation");
}

TEST(ParseAnswer, ErrorsSayWhatWasExpected) {
  const auto one = ParseAnswer("Thought: t\nAction: move (0.31, 0.62)");
  ASSERT_FALSE(one.ok());
  EXPECT_EQ(one.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(one.status().message().find("a move needs a start and an end point"),
            std::string::npos);
  const auto range = ParseAnswer("Action: move (0.31, 1.62) to (0.55, 0.40)");
  ASSERT_FALSE(range.ok());
  EXPECT_EQ(range.status().code(), StatusCode::kOutOfRange);
  ParseOptions auto_options;
  auto_options.format = CoordFormat::kAuto;
  auto_options.image_width_px = 640;
  auto_options.image_height_px = 480;
  const auto ambiguous = ParseAnswer("Action: move (320, 240) to (480, 120)", auto_options);
  ASSERT_FALSE(ambiguous.ok());
  EXPECT_NE(ambiguous.status().message().find("set an explicit format"), std::string::npos);
}

// Object names before the points, as the paper's prompts phrase moves ("moving the [plate] from
// (x, y) to (x, y)"): parsed into labels, written back, and optional everywhere.
TEST(ParseAnswer, ObjectNamesInMovesAndRelations) {
  const std::string text =
      "Thought: The fork goes left of the plate.\n"
      "Action: move the fork from (0.31, 0.62) to (0.55, 0.40)\n"
      "Plan: move the fork from (0.31, 0.62) to (0.55, 0.40); move the cutting board from "
      "(0.20, 0.30) to (0.25, 0.70); move (0.10, 0.10) to (0.12, 0.12)\n"
      "Relations: the fork (0.55, 0.40) left_of the plate (0.60, 0.45); (0.70, 0.52) near the "
      "cutting board (0.50, 0.55); the knife (0.1, 0.2) to the right of (0.3, 0.2)";
  const auto out = ParseAnswer(text);
  ASSERT_TRUE(out.ok()) << out.status();
  ASSERT_TRUE(out->move.has_value());
  EXPECT_EQ(out->move->label, "fork");
  ASSERT_EQ(out->layout.size(), 3u);
  EXPECT_EQ(out->layout[0].label, "fork");
  EXPECT_EQ(out->layout[1].label, "cutting board");
  EXPECT_EQ(out->layout[2].label, "");
  ASSERT_EQ(out->relations.size(), 3u);
  EXPECT_EQ(out->relations[0].relation, Relation::kLeftOf);
  EXPECT_EQ(out->relations[0].subject_label, "fork");
  EXPECT_EQ(out->relations[0].reference_label, "plate");
  EXPECT_EQ(out->relations[1].relation, Relation::kNear);
  EXPECT_EQ(out->relations[1].subject_label, "");
  EXPECT_EQ(out->relations[1].reference_label, "cutting board");
  EXPECT_EQ(out->relations[2].relation, Relation::kRightOf);
  EXPECT_EQ(out->relations[2].subject_label, "knife");
  EXPECT_EQ(out->relations[2].reference_label, "");
  // Written back in the same grammar, the names survive.
  const std::string again = FormatManipulationAnswer(*out, true);
  EXPECT_NE(again.find("Action: move the fork from (0.31, 0.62) to (0.55, 0.40)"),
            std::string::npos)
      << again;
  EXPECT_NE(again.find("the fork (0.55, 0.40) left_of the plate (0.60, 0.45)"), std::string::npos)
      << again;
  const auto round = ParseAnswer(again);
  ASSERT_TRUE(round.ok()) << round.status();
  EXPECT_EQ(round->layout[1].label, "cutting board");
  EXPECT_EQ(round->relations[1].reference_label, "cutting board");
  // An unknown relation word after a name is still an error.
  EXPECT_FALSE(ParseAnswer("Action: move (0.1, 0.1) to (0.2, 0.2)\nRelations: the fork (0.1, "
                           "0.1) under the plate (0.2, 0.2)")
                   .ok());
}

TEST(ParseAnswer, JsonOfAnOutput) {
  const auto parsed = ParseAnswer(FormatManipulationAnswer(MoveOutput(), true));
  ASSERT_TRUE(parsed.ok());
  const Json j = OutputToJson(*parsed);
  EXPECT_EQ(j["action"], "move");
  EXPECT_EQ(j["points"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["move"][1][0].get<double>(), 0.55);
  EXPECT_EQ(j["plan"].size(), 2u);
  EXPECT_EQ(j["relations"][0]["relation"], "left_of");
  EXPECT_FALSE(j.contains("answer"));
}

// ---- navigation view adjustments (the project's grammar, docs/vlm.md) -------------------------

Result<ReasonerOutput> ParseNavigation(const std::string& text) {
  ParseOptions po;
  po.kind = TaskKind::kNavigation;
  return ParseAnswer(text, po);
}

TEST(ParseViewAdjustment, RecognizesTurnsAndLookAround) {
  const std::pair<const char*, ViewAdjustment> cases[] = {
      {"Thought: The hall is behind me.\nAction: I should turn left to find the bed.",
       ViewAdjustment::kTurnLeft},
      {"Action: I should turn right to find the bed.", ViewAdjustment::kTurnRight},
      {"I should look around to find the alarm clock.", ViewAdjustment::kLookAround},
      {"turn left", ViewAdjustment::kTurnLeft},
      {"Turn to the right.", ViewAdjustment::kTurnRight},
      {"Action: [I should turn a bit to the left to find the sofa.]", ViewAdjustment::kTurnLeft},
      {"**Action:** look around", ViewAdjustment::kLookAround},
      // The target's name is not read as a turn.
      {"I should turn right to find the left shoe.", ViewAdjustment::kTurnRight},
  };
  for (const auto& [text, adjustment] : cases) {
    auto out = ParseNavigation(text);
    ASSERT_TRUE(out.ok()) << text << ": " << out.status();
    EXPECT_EQ(out->action, ActionKind::kAdjustView) << text;
    ASSERT_TRUE(out->adjustment.has_value()) << text;
    EXPECT_EQ(*out->adjustment, adjustment) << text;
    EXPECT_TRUE(out->points.empty()) << text;
  }
  auto thought = ParseNavigation("Thought: The hall is behind me.\nAction: turn left");
  ASSERT_TRUE(thought.ok());
  EXPECT_EQ(thought->thought, "The hall is behind me.");
  // A go-to is still a go-to, even when its thought talks about turning.
  auto go = ParseNavigation(
      "Thought: I could turn left.\nAction: I should go to (0.30, 0.82) to "
      "find the dishwasher.");
  ASSERT_TRUE(go.ok()) << go.status();
  EXPECT_EQ(go->action, ActionKind::kGoTo);
  EXPECT_FALSE(go->adjustment.has_value());
}

TEST(ParseViewAdjustment, RefusesMalformedAdjustmentsWithAClearMessage) {
  const std::pair<const char*, const char*> cases[] = {
      {"I should turn to find the bed.", "turns without a direction"},
      {"I should turn around to find the bed.", "turns around"},
      {"Action: turn left, then turn right", "two different view adjustments"},
      {"Action: I should turn left and go to (0.30, 0.82) to find the bed.",
       "turn left and gives coordinates"},
      {"Action: turn left\nAction: turn right", "two conflicting actions"},
      {"Action: I should go to (0.30, 0.82) to find the bed.\nAction: turn left",
       "two conflicting actions"},
  };
  for (const auto& [text, message] : cases) {
    auto out = ParseNavigation(text);
    ASSERT_FALSE(out.ok()) << text;
    EXPECT_EQ(out.status().code(), StatusCode::kInvalidArgument) << text;
    EXPECT_NE(out.status().message().find(message), std::string::npos)
        << text << ": " << out.status();
  }
  // With no point and no adjustment, the error names both forms.
  auto none = ParseNavigation("I should go to the kitchen to find the dishwasher.");
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.status().message().find("turn left"), std::string::npos) << none.status();
}

TEST(ParseViewAdjustment, FormatRoundTripsAndAnyKindRecognizesIt) {
  for (ViewAdjustment a :
       {ViewAdjustment::kTurnLeft, ViewAdjustment::kTurnRight, ViewAdjustment::kLookAround}) {
    const std::string text = FormatViewAdjustmentAnswer("The door is behind me.", a, "bed");
    auto out = ParseNavigation(text);
    ASSERT_TRUE(out.ok()) << text << ": " << out.status();
    EXPECT_EQ(out->adjustment, a) << text;
    EXPECT_EQ(out->thought, "The door is behind me.");
    auto any = ParseAnswerOfAnyKind(text);
    ASSERT_TRUE(any.ok()) << text << ": " << any.status();
    EXPECT_EQ(any->kind, TaskKind::kNavigation) << text;
    EXPECT_EQ(any->output.adjustment, a);
    const Json j = OutputToJson(any->output);
    EXPECT_EQ(j["action"], "adjust_view");
    EXPECT_EQ(j["adjustment"], ViewAdjustmentName(a));
  }
  EXPECT_EQ(FormatViewAdjustmentAnswer("", ViewAdjustment::kTurnLeft, "alarm clock"),
            "Action: I should turn left to find the alarm clock.");
  EXPECT_EQ(ViewAdjustmentWords(ViewAdjustment::kLookAround), "look around");
  EXPECT_EQ(ActionKindName(ActionKind::kAdjustView), "adjust_view");
  auto bare = ParseAnswerOfAnyKind("turn right");
  ASSERT_TRUE(bare.ok()) << bare.status();
  EXPECT_EQ(bare->output.adjustment, ViewAdjustment::kTurnRight);
}

}  // namespace
}  // namespace spatialcot::vlm

namespace spatialcot::vlm {
namespace {

TEST(ParseAnswer, AMoveMayCarryARotation) {
  auto r = ParseAnswer("Action: move the box from (0.31, 0.62) to (0.55, 0.40) rotated 90 degrees");
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_TRUE(r->move);
  ASSERT_TRUE(r->move->rotation_deg);
  EXPECT_DOUBLE_EQ(*r->move->rotation_deg, 90.0);
  EXPECT_EQ(r->move->label, "box");
  r = ParseAnswer("Action: move (0.31, 0.62) to (0.55, 0.40) rotated by -45 deg");
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_DOUBLE_EQ(*r->move->rotation_deg, -45.0);
  // Without one: nullopt.
  r = ParseAnswer("Action: move the fork from (0.31, 0.62) to (0.55, 0.40)");
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_FALSE(r->move->rotation_deg);
  // Plan entries too; the formatted move reads back the same.
  r = ParseAnswer(
      "Action: move the box from (0.31, 0.62) to (0.55, 0.40) rotated 90 degrees\n"
      "Plan: move the box from (0.31, 0.62) to (0.55, 0.40) rotated 90 degrees; move the cup "
      "from (0.20, 0.30) to (0.25, 0.70)");
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->layout.size(), 2u);
  EXPECT_DOUBLE_EQ(*r->layout[0].rotation_deg, 90.0);
  EXPECT_FALSE(r->layout[1].rotation_deg);
  EXPECT_EQ(FormatMoveAction(r->layout[0]),
            "move the box from (0.31, 0.62) to (0.55, 0.40) rotated 90 degrees");
}

TEST(ParseAnswer, BadRotationsAreRefusedWithAMessage) {
  for (const char* text : {"Action: move (0.31, 0.62) to (0.55, 0.40) rotated 400 degrees",
                           "Action: move (0.31, 0.62) to (0.55, 0.40) rotated a bit",
                           "Action: move (0.31, 0.62) to (0.55, 0.40) rotated 90"}) {
    const auto r = ParseAnswer(text);
    ASSERT_FALSE(r.ok()) << text;
    EXPECT_NE(r.status().message().find("rotation"), std::string::npos) << r.status();
  }
}

}  // namespace
}  // namespace spatialcot::vlm
