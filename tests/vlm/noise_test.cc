#include "spatialcot/vlm/noise.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>

#include "spatialcot/vlm/parse.h"

namespace spatialcot::vlm {
namespace {

/// Always the same answer.
class FixedReasoner : public Reasoner {
 public:
  explicit FixedReasoner(ReasonerOutput out) : out_(std::move(out)) {}
  Result<ReasonerOutput> Propose(const ReasonerInput&) override { return out_; }
  std::string name() const override { return "fixed"; }

 private:
  ReasonerOutput out_;
};

ReasonerOutput CentredMove() {
  ReasonerOutput out;
  out.thought = "Move the cup.";
  out.action = ActionKind::kMove;
  out.move = ImageMove{{0.5, 0.5}, {0.45, 0.55}};
  out.raw_text = FormatManipulationAnswer(out, true);
  return out;
}

ReasonerInput Step(int step, const std::string& episode = "ep") {
  ReasonerInput in;
  in.episode_id = episode;
  in.step = step;
  return in;
}

TEST(Noise, MeanAbsoluteOffsetIsSigmaTimesSqrtHalfPi) {
  NoiseOptions options;
  options.sigma = 0.04;
  options.seed = 11;
  auto noisy = MakeNoisyReasoner(std::make_unique<FixedReasoner>(CentredMove()), options);
  const int n = 20000;
  double sum_abs_x = 0, sum_abs_y = 0, sum_x = 0, sum_sq = 0, sum_norm = 0;
  for (int step = 0; step < n; ++step) {
    const auto out = noisy->Propose(Step(step));
    ASSERT_TRUE(out.ok());
    const Vector2 d = out->move->start_norm - Vector2(0.5, 0.5);
    sum_abs_x += std::abs(d.x());
    sum_abs_y += std::abs(d.y());
    sum_x += d.x();
    sum_sq += d.x() * d.x();
    sum_norm += d.norm();
  }
  // Per axis the offset is N(0, sigma): E|dx| = sigma * sqrt(2 / pi) (0.0319). The 2-D offset
  // length is Rayleigh: E|d| = sigma * sqrt(pi / 2) (0.0501). Standard errors are about
  // 0.6 sigma / sqrt(n) = 1.7e-4 and 0.52 sigma / sqrt(n) = 1.5e-4: the tolerances are 5-6 of them.
  EXPECT_NEAR(sum_abs_x / n, options.sigma * std::sqrt(2.0 / M_PI), 0.001);
  EXPECT_NEAR(sum_abs_y / n, options.sigma * std::sqrt(2.0 / M_PI), 0.001);
  EXPECT_NEAR(sum_norm / n, options.sigma * std::sqrt(M_PI / 2.0), 0.001);
  EXPECT_NEAR(sum_x / n, 0.0, 0.0015);
  EXPECT_NEAR(std::sqrt(sum_sq / n), options.sigma, 0.001);
}

TEST(Noise, SeededPerEpisodeAndStep) {
  NoiseOptions options;
  options.sigma = 0.05;
  options.hallucinate_prob = 0.3;
  options.omit_prob = 0.2;
  options.swap_prob = 0.3;
  options.seed = 5;
  auto a = MakeNoisyReasoner(std::make_unique<FixedReasoner>(CentredMove()), options);
  auto b = MakeNoisyReasoner(std::make_unique<FixedReasoner>(CentredMove()), options);
  // Same (seed, episode, step): the same output whatever the call order.
  const auto b3 = b->Propose(Step(3));
  (void)a->Propose(Step(1));
  (void)a->Propose(Step(2));
  const auto a3 = a->Propose(Step(3));
  ASSERT_TRUE(a3.ok() && b3.ok());
  EXPECT_EQ(a3->raw_text, b3->raw_text);
  EXPECT_EQ(OutputToJson(*a3), OutputToJson(*b3));
  // Another episode, step or seed: different noise.
  EXPECT_NE(a->Propose(Step(3, "other"))->raw_text, a3->raw_text);
  EXPECT_NE(a->Propose(Step(4))->raw_text, a3->raw_text);
  options.seed = 6;
  auto c = MakeNoisyReasoner(std::make_unique<FixedReasoner>(CentredMove()), options);
  EXPECT_NE(c->Propose(Step(3))->raw_text, a3->raw_text);
  EXPECT_EQ(a->name(), "noisy(fixed)");
}

TEST(Noise, RawTextMatchesThePerturbedOutput) {
  NoiseOptions options;
  options.sigma = 0.1;
  options.seed = 1;
  ReasonerOutput inner = CentredMove();
  inner.layout = {*inner.move, ImageMove{{0.2, 0.2}, {0.8, 0.8}}};
  IntendedRelation r;
  r.relation = Relation::kLeftOf;
  r.subject_norm = {0.5, 0.5};
  r.reference_norm = {0.6, 0.5};
  inner.relations = {r};
  inner.raw_text = FormatManipulationAnswer(inner, true);
  auto noisy = MakeNoisyReasoner(std::make_unique<FixedReasoner>(inner), options);
  for (int step = 0; step < 50; ++step) {
    const auto out = noisy->Propose(Step(step));
    ASSERT_TRUE(out.ok());
    const auto reparsed = ParseAnswer(out->raw_text);
    ASSERT_TRUE(reparsed.ok()) << out->raw_text << ": " << reparsed.status();
    EXPECT_EQ(reparsed->thought, "Move the cup.");
    ASSERT_TRUE(reparsed->move.has_value());
    EXPECT_LE((reparsed->move->start_norm - out->move->start_norm).lpNorm<Eigen::Infinity>(),
              0.005 + 1e-12);
    ASSERT_EQ(reparsed->layout.size(), 2u);
    EXPECT_TRUE(out->layout.front().start_norm == out->move->start_norm);
    ASSERT_EQ(reparsed->relations.size(), 1u);
    EXPECT_LE((reparsed->relations[0].reference_norm - out->relations[0].reference_norm)
                  .lpNorm<Eigen::Infinity>(),
              0.005 + 1e-12);
    for (double v : {out->move->start_norm.x(), out->move->start_norm.y(), out->move->end_norm.x(),
                     out->move->end_norm.y()}) {
      EXPECT_GE(v, 0.0);
      EXPECT_LE(v, 1.0);
    }
  }
}

TEST(Noise, SwapOmitHallucinate) {
  NoiseOptions swap;
  swap.swap_prob = 1.0;
  auto swapped =
      MakeNoisyReasoner(std::make_unique<FixedReasoner>(CentredMove()), swap)->Propose(Step(0));
  ASSERT_TRUE(swapped.ok());
  EXPECT_TRUE(swapped->move->start_norm.isApprox(Vector2(0.45, 0.55)));
  EXPECT_TRUE(swapped->move->end_norm.isApprox(Vector2(0.5, 0.5)));
  EXPECT_NE(swapped->raw_text.find("Action: move (0.45, 0.55) to (0.50, 0.50)"), std::string::npos);

  NoiseOptions omit;
  omit.omit_prob = 1.0;
  auto omitted =
      MakeNoisyReasoner(std::make_unique<FixedReasoner>(CentredMove()), omit)->Propose(Step(0));
  ASSERT_TRUE(omitted.ok());
  EXPECT_EQ(omitted->action, ActionKind::kDone);
  EXPECT_NE(omitted->raw_text.find("Action: done"), std::string::npos);

  ReasonerOutput done;
  done.action = ActionKind::kDone;
  NoiseOptions hallucinate;
  hallucinate.hallucinate_prob = 1.0;
  auto ghost =
      MakeNoisyReasoner(std::make_unique<FixedReasoner>(done), hallucinate)->Propose(Step(0));
  ASSERT_TRUE(ghost.ok());
  EXPECT_EQ(ghost->action, ActionKind::kMove);

  ReasonerOutput points;
  points.action = ActionKind::kPoints;
  points.answer = "couch";
  points.points = {{0.1, 0.2}, {0.3, 0.4}};
  auto more =
      MakeNoisyReasoner(std::make_unique<FixedReasoner>(points), hallucinate)->Propose(Step(0));
  ASSERT_TRUE(more.ok());
  EXPECT_EQ(more->points.size(), 3u);
  ParseOptions alignment;
  alignment.kind = TaskKind::kAlignment;
  const auto reparsed = ParseAnswer(more->raw_text, alignment);
  ASSERT_TRUE(reparsed.ok()) << more->raw_text;
  EXPECT_EQ(reparsed->points.size(), 3u);
  EXPECT_EQ(reparsed->answer, "couch");

  ReasonerOutput go;
  go.action = ActionKind::kGoTo;
  go.thought = "Kitchen ahead.";
  go.points = {{0.3, 0.82}};
  go.raw_text = "Thought: Kitchen ahead.\nAction: I should go to (0.30, 0.82) to find the fridge.";
  NoiseOptions jitter;
  jitter.sigma = 0.05;
  auto moved = MakeNoisyReasoner(std::make_unique<FixedReasoner>(go), jitter)->Propose(Step(0));
  ASSERT_TRUE(moved.ok());
  EXPECT_NE(moved->raw_text.find("to find the fridge."), std::string::npos) << moved->raw_text;
  ParseOptions nav;
  nav.kind = TaskKind::kNavigation;
  EXPECT_TRUE(ParseAnswer(moved->raw_text, nav).ok());
}

TEST(Noise, ValidateAndErrorsPassThrough) {
  NoiseOptions bad;
  bad.sigma = -1;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
  bad.sigma = 0;
  bad.omit_prob = 1.5;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
  EXPECT_THROW(MakeNoisyReasoner(nullptr, NoiseOptions{}), std::invalid_argument);

  class Failing : public Reasoner {
   public:
    Result<ReasonerOutput> Propose(const ReasonerInput&) override {
      return UnavailableError("down");
    }
    std::string name() const override { return "failing"; }
  };
  NoiseOptions options;
  options.sigma = 0.1;
  const auto out = MakeNoisyReasoner(std::make_unique<Failing>(), options)->Propose(Step(0));
  ASSERT_FALSE(out.ok());
  EXPECT_EQ(out.status().code(), StatusCode::kUnavailable);
}

TEST(Noise, LeavesViewAdjustmentsAlone) {
  ReasonerOutput turn;
  turn.action = ActionKind::kAdjustView;
  turn.adjustment = ViewAdjustment::kTurnLeft;
  turn.thought = "The hall is on my left.";
  turn.raw_text = FormatViewAdjustmentAnswer(turn.thought, *turn.adjustment, "bed");
  NoiseOptions o;
  o.sigma = 0.2;
  o.hallucinate_prob = 1.0;
  o.omit_prob = 1.0;
  o.swap_prob = 1.0;
  auto noisy = MakeNoisyReasoner(std::make_unique<FixedReasoner>(turn), o);
  for (int step = 0; step < 20; ++step) {
    auto out = noisy->Propose(Step(step));
    ASSERT_TRUE(out.ok()) << out.status();
    EXPECT_EQ(out->action, ActionKind::kAdjustView);
    EXPECT_EQ(out->adjustment, ViewAdjustment::kTurnLeft);
    EXPECT_TRUE(out->points.empty());
    EXPECT_EQ(out->raw_text, turn.raw_text);
  }
}

}  // namespace
}  // namespace spatialcot::vlm
