#include "spatialcot/vlm/replay.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include "spatialcot/core/io.h"
#include "spatialcot/vlm/parse.h"

namespace spatialcot::vlm {
namespace {

namespace fs = std::filesystem;

/// Answers by step from a script of raw texts ("!" + message = an unavailable error).
class ScriptedReasoner : public Reasoner {
 public:
  explicit ScriptedReasoner(std::map<int, std::string> script) : script_(std::move(script)) {}
  Result<ReasonerOutput> Propose(const ReasonerInput& input) override {
    const std::string& text = script_.at(input.step);
    if (!text.empty() && text[0] == '!') return UnavailableError(text.substr(1));
    ParseOptions options;
    options.kind = input.kind;
    return ParseAnswer(text, options);
  }
  std::string name() const override { return "scripted"; }

 private:
  std::map<int, std::string> script_;
};

class ReplayTest : public ::testing::Test {
 protected:
  ReplayTest() {
    dir_ = fs::temp_directory_path() /
           ("spatialcot_vlm_replay_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  ~ReplayTest() override { fs::remove_all(dir_); }
  ReasonerInput Input(int step, const std::string& prompt = "Tidy the table.") {
    ReasonerInput in;
    in.episode_id = "ep-7";
    in.step = step;
    in.prompt_id = "manipulation.cot";
    in.prompt = prompt;
    return in;
  }
  void Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }
  fs::path dir_;
};

TEST_F(ReplayTest, RecordThenReplayGivesTheSameOutputs) {
  const fs::path file = dir_ / "run.jsonl";
  {
    RecordingReasoner recorder(
        std::make_unique<ScriptedReasoner>(std::map<int, std::string>{
            {0, "Thought: fork left\nAction: move (0.31, 0.62) to (0.55, 0.40)"},
            {1, "!server down"},
            {2, "Action: done"}}),
        file);
    for (int step = 0; step < 3; ++step) (void)recorder.Propose(Input(step));
    EXPECT_EQ(recorder.records(), 3);
    EXPECT_EQ(recorder.name(), "scripted");
  }
  auto replay = LoadReplayReasoner(file);
  ASSERT_TRUE(replay.ok()) << replay.status();
  const auto first = (*replay)->Propose(Input(0));
  ASSERT_TRUE(first.ok()) << first.status();
  EXPECT_EQ(first->action, ActionKind::kMove);
  EXPECT_TRUE(first->move->end_norm.isApprox(Vector2(0.55, 0.40)));
  EXPECT_EQ(first->thought, "fork left");
  const auto failed = (*replay)->Propose(Input(1));
  ASSERT_FALSE(failed.ok());
  EXPECT_EQ(failed.status().code(), StatusCode::kUnavailable);
  EXPECT_NE(failed.status().message().find("server down"), std::string::npos);
  const auto done = (*replay)->Propose(Input(2));
  ASSERT_TRUE(done.ok());
  EXPECT_EQ(done->action, ActionKind::kDone);

  const auto missing = (*replay)->Propose(Input(3));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
  EXPECT_NE(missing.status().message().find("episode 'ep-7' step 3 prompt 'manipulation.cot'"),
            std::string::npos)
      << missing.status();

  const auto changed = (*replay)->Propose(Input(0, "A different prompt."));
  ASSERT_FALSE(changed.ok());
  EXPECT_EQ(changed.status().code(), StatusCode::kFailedPrecondition);
  ReplayOptions lenient;
  lenient.check_prompt = false;
  EXPECT_TRUE(MakeReplayReasoner(file, lenient)->Propose(Input(0, "A different prompt.")).ok());
  EXPECT_EQ(MakeReplayReasoner(file)->name(), "replay:run.jsonl");
}

// Navigation answers that adjust the view replay like go-to answers (the parser reads both).
TEST_F(ReplayTest, NavigationViewAdjustmentsReplay) {
  const fs::path file = dir_ / "nav.jsonl";
  auto nav = [&](int step) {
    ReasonerInput in = Input(step, "Find the bed.");
    in.kind = TaskKind::kNavigation;
    in.prompt_id = "navigation.cot";
    return in;
  };
  {
    RecordingReasoner recorder(
        std::make_unique<ScriptedReasoner>(std::map<int, std::string>{
            {0, "Thought: the hall is behind me.\nAction: I should turn left to find the bed."},
            {1, "Action: I should go to (0.30, 0.82) to find the bed."}}),
        file);
    for (int step = 0; step < 2; ++step) ASSERT_TRUE(recorder.Propose(nav(step)).ok());
  }
  auto replay = LoadReplayReasoner(file);
  ASSERT_TRUE(replay.ok()) << replay.status();
  const auto turn = (*replay)->Propose(nav(0));
  ASSERT_TRUE(turn.ok()) << turn.status();
  EXPECT_EQ(turn->action, ActionKind::kAdjustView);
  EXPECT_EQ(turn->adjustment, ViewAdjustment::kTurnLeft);
  EXPECT_EQ(turn->thought, "the hall is behind me.");
  const auto go = (*replay)->Propose(nav(1));
  ASSERT_TRUE(go.ok()) << go.status();
  EXPECT_EQ(go->action, ActionKind::kGoTo);
}

TEST_F(ReplayTest, ScoresAnswersProducedElsewhere) {
  // Answers of another model in its own format, without prompt ids (match any prompt).
  const std::string records[] = {
      R"j({"episode_id": "ep-7", "step": 0, "format": "qwen1000", )j"
      R"j("answer": "Action: move (310, 620) to (550, 400)"})j",
      "",
      R"j({"episode_id": "ep-7", "step": 1, "format": "pixels", "image_size": [640, 480], )j"
      R"j("answer": "Action: move (320, 240) to (480, 120)"})j",
      R"j({"episode_id": "ep-7", "step": 2, )j"
      R"j("answer": "Action: move (1.31, 0.62) to (0.55, 0.40)"})j"};
  std::string text;
  for (const auto& r : records) text += r + "\n";
  Write("qwen.jsonl", text);
  auto replay = MakeReplayReasoner(dir_ / "qwen.jsonl");
  const auto a = replay->Propose(Input(0));
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_TRUE(a->move->start_norm.isApprox(Vector2(0.31, 0.62)));
  const auto b = replay->Propose(Input(1));
  ASSERT_TRUE(b.ok()) << b.status();
  EXPECT_TRUE(b->move->end_norm.isApprox(Vector2(0.75, 0.25)));
  const auto c = replay->Propose(Input(2));
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), StatusCode::kOutOfRange);
  EXPECT_NE(c.status().message().find("qwen.jsonl:4"), std::string::npos) << c.status();
}

TEST_F(ReplayTest, ParseReplayFileCountsEachOutcome) {
  Write("mixed.jsonl",
        "{\"episode_id\": \"a\", \"step\": 0, \"answer\": \"Action: done\"}\n"
        "{\"episode_id\": \"a\", \"step\": 1, \"answer\": \"Action: move (0.1, 0.2)\"}\n"
        "{\"episode_id\": \"a\", \"step\": 2, \"error\": {\"code\": \"unavailable\", "
        "\"message\": \"timeout\"}}\n"
        "{\"episode_id\": \"b\", \"step\": 0, \"kind\": \"navigation\", \"answer\": "
        "\"I should go to (300, 820) to find the bed.\", \"format\": \"qwen1000\"}\n"
        "{\"episode_id\": \"b\", \"step\": 1, \"kind\": \"alignment\", \"answer\": "
        "\"(1.5, 0.2)\"}\n");
  const auto report = ParseReplayFile(dir_ / "mixed.jsonl");
  ASSERT_TRUE(report.ok()) << report.status();
  EXPECT_EQ(report->records, 5);
  EXPECT_EQ(report->parsed, 2);
  EXPECT_EQ(report->recorded_errors, 1);
  ASSERT_EQ(report->failures.size(), 2u);
  EXPECT_EQ(report->failures[0].line, 2);
  EXPECT_NE(report->failures[0].status.message().find("one point"), std::string::npos);
  EXPECT_EQ(report->failures[1].episode_id, "b");
  EXPECT_EQ(report->failures[1].status.code(), StatusCode::kOutOfRange);
  EXPECT_EQ(report->BriefReport(), "5 records: 2 parsed, 1 recorded errors, 2 unparsable");
  Write("badkind.jsonl",
        "{\"episode_id\": \"a\", \"step\": 0, \"kind\": \"x\", \"answer\": \"done\"}\n");
  EXPECT_FALSE(ParseReplayFile(dir_ / "badkind.jsonl").ok());
  // An error code that is no string is a bad record, not nlohmann's type_error.
  Write("badcode.jsonl", "{\"episode_id\": \"a\", \"step\": 0, \"error\": {\"code\": 7}}\n");
  const auto badcode = ParseReplayFile(dir_ / "badcode.jsonl");
  ASSERT_FALSE(badcode.ok());
  EXPECT_NE(badcode.status().message().find("error.code"), std::string::npos) << badcode.status();
}

TEST_F(ReplayTest, LoadErrorsAreReported) {
  const auto missing = LoadReplayReasoner(dir_ / "nope.jsonl");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
  // The factory defers the error to Propose.
  const auto deferred = MakeReplayReasoner(dir_ / "nope.jsonl")->Propose(Input(0));
  EXPECT_EQ(deferred.status().code(), StatusCode::kNotFound);

  Write("bad.jsonl", "{\"episode_id\": \"e\", \"step\": 0, \"answer\": \"done\"}\nnot json\n");
  const auto bad = LoadReplayReasoner(dir_ / "bad.jsonl");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("bad.jsonl:2"), std::string::npos) << bad.status();

  Write("dup.jsonl",
        "{\"episode_id\": \"e\", \"step\": 0, \"answer\": \"done\"}\n"
        "{\"episode_id\": \"e\", \"step\": 0, \"answer\": \"move (0.1, 0.1) to (0.2, 0.2)\"}\n");
  const auto dup = LoadReplayReasoner(dir_ / "dup.jsonl");
  ASSERT_FALSE(dup.ok());
  EXPECT_NE(dup.status().message().find("duplicate"), std::string::npos);

  Write("nostep.jsonl", "{\"episode_id\": \"e\", \"answer\": \"done\"}\n");
  EXPECT_FALSE(LoadReplayReasoner(dir_ / "nostep.jsonl").ok());
  Write("noanswer.jsonl", "{\"episode_id\": \"e\", \"step\": 1}\n");
  EXPECT_FALSE(LoadReplayReasoner(dir_ / "noanswer.jsonl").ok());
  Write("badformat.jsonl",
        "{\"episode_id\": \"e\", \"step\": 1, \"answer\": \"done\", "
        "\"format\": \"percent\"}\n");
  EXPECT_FALSE(LoadReplayReasoner(dir_ / "badformat.jsonl").ok());
}

TEST_F(ReplayTest, RecorderAppendsWhenAsked) {
  const fs::path file = dir_ / "append.jsonl";
  RecordingOptions options;
  options.truncate = false;
  for (int run = 0; run < 2; ++run) {
    RecordingReasoner recorder(
        std::make_unique<ScriptedReasoner>(std::map<int, std::string>{{run, "Action: done"}}), file,
        options);
    (void)recorder.Propose(Input(run));
  }
  auto replay = LoadReplayReasoner(file);
  ASSERT_TRUE(replay.ok()) << replay.status();
  EXPECT_TRUE((*replay)->Propose(Input(0)).ok());
  EXPECT_TRUE((*replay)->Propose(Input(1)).ok());
  EXPECT_THROW(RecordingReasoner(nullptr, file), std::invalid_argument);
  EXPECT_THROW(RecordingReasoner(std::make_unique<ScriptedReasoner>(std::map<int, std::string>{}),
                                 dir_ / "no" / "such" / "dir.jsonl"),
               std::runtime_error);
}

}  // namespace
}  // namespace spatialcot::vlm
