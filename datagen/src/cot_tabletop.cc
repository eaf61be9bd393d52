// Stage 2 on the table: a state along the solver-sequenced rearrangement of a generated task
// toward its reference layout, and the next move of that sequence as the answer ("Action: move
// (x1, y1) to (x2, y2)", or "Action: done" at the end), checked by the world's own move.
#include <cmath>
#include <cstdio>

#include "cot_internal.h"
#include "spatialcot/core/coord_text.h"
#include "spatialcot/core/words.h"
#include "spatialcot/sim/generator.h"
#include "spatialcot/sim/overlay.h"
#include "spatialcot/sim/predicates.h"
#include "spatialcot/sim/render.h"
#include "spatialcot/sim/world.h"
#include "spatialcot/solvers/sequencer.h"
#include "spatialcot/vlm/prompts.h"
#include "table_render.h"
#include "views.h"

namespace spatialcot::datagen::internal {
namespace {

constexpr uint64_t kTableStream = 0x7461626c65636f74ULL;  // "tablecot"
// Tasks drawn per sample before giving up (a task the generator or the sequencer refuses, a move
// the world would not execute as planned).
constexpr int kMaxTaskAttempts = 32;
// The world places the object where the written (rounded) end point's ray meets its support:
// within this of the planned pose (two-decimal rounding moves a point by up to 3.2 pixels).
constexpr double kPlacementToleranceM = 0.02;

// "at the front left of the table": the thirds of the table's bounds a point lies in.
std::string TablePlace(const TabletopScene& scene, const Vector2& p_T) {
  const auto [lo, hi] = PolygonBounds(scene.table.polygon_T);
  const double u = (p_T.x() - lo.x()) / std::max(1e-9, hi.x() - lo.x());
  const double w = (p_T.y() - lo.y()) / std::max(1e-9, hi.y() - lo.y());
  const std::string depth = w < 1.0 / 3 ? "front" : (w > 2.0 / 3 ? "back" : "");
  const std::string side = u < 1.0 / 3 ? "left" : (u > 2.0 / 3 ? "right" : "");
  if (depth.empty() && side.empty()) return "in the middle of the table";
  return "at the " + depth + (depth.empty() || side.empty() ? "" : " ") + side + " of the table";
}

std::string Words(const TabletopScene& scene, const std::string& id) {
  return NormalizeWords(scene.Get(id).category);
}

std::string MoveThought(const TabletopTask& task, const TabletopScene& state,
                        const solvers::PlannedMove& move) {
  const std::string o = Words(state, move.object_id);
  const sim::GoalCheck goal = sim::CheckGoal(task.goal, state);
  int failing = 0;
  for (const sim::PredicateCheck& c : goal.checks) failing += c.holds ? 0 : 1;
  std::string t = failing == 1 ? "One part of the task does not hold yet. "
                               : std::to_string(failing) + " parts of the task do not hold yet. ";
  if (move.reason.rfind("buffer", 0) == 0) {
    t += "The " + o + " is in the way of what must go where it stands, so I set it aside first, " +
         TablePlace(state, move.to.p()) + ", clear of the other objects.";
  } else if (move.to_on) {
    t += "The task wants the " + o + " on the " + Words(state, *move.to_on) +
         ", which is ready for it, so I stack it there.";
  } else {
    t += "The " + o + " is not yet where the task wants it; its place is " +
         TablePlace(state, move.to.p()) + ", and it is free, so I move it there.";
  }
  return t;
}

struct TableState {
  TabletopTask task;
  TabletopScene state;
  std::vector<solvers::PlannedMove> moves;
  int step = 0;
};

std::optional<TableState> DrawState(RandomGenerator& rng, double done_share) {
  sim::GeneratorOptions g;
  g.level = static_cast<int>(rng.UniformInt(1, 4));
  g.seed = rng.NextU64() & 0xffffffffULL;
  Result<TabletopTask> task = sim::GenerateTask(g);
  if (!task.ok() || !task->reference_layout) return std::nullopt;
  Result<std::vector<solvers::PlannedMove>> moves =
      solvers::SequenceRearrangement(task->scene, *task->reference_layout);
  if (!moves.ok() || moves->empty()) return std::nullopt;
  TableState s;
  s.step = rng.Bernoulli(done_share)
               ? static_cast<int>(moves->size())
               : static_cast<int>(rng.UniformInt(0, static_cast<int64_t>(moves->size()) - 1));
  Result<std::vector<TabletopScene>> states = solvers::ApplyMoves(task->scene, *moves);
  if (!states.ok()) return std::nullopt;
  s.state = s.step == 0 ? task->scene : (*states)[static_cast<size_t>(s.step - 1)];
  s.task = std::move(task).value();
  s.moves = std::move(moves).value();
  return s;
}

Json SourceOf(const TableState& s, const CotOptions& o) {
  return Json{{"world", "tabletop"}, {"level", s.task.level},   {"task_seed", s.task.seed},
              {"step", s.step},      {"moves", s.moves.size()}, {"scene", ToJson(s.state)},
              {"camera", "oblique"}, {"width", o.width_px},     {"height", o.height_px}};
}

// The world executes the written move as planned: it picks the planned object and places it on
// the planned support within the tolerance of the planned pose, without collision.
bool WorldAgrees(const TableState& s, const solvers::PlannedMove& move, const Vector2& start,
                 const Vector2& end, const CotOptions& o) {
  TabletopTask task = s.task;
  task.scene = s.state;
  sim::WorldOptions w;
  w.width_px = o.width_px;
  w.height_px = o.height_px;
  w.render.depth_noise = false;
  sim::TabletopWorld world(task, w);
  const sim::MoveOutcome out = world.Move(start, end);
  return out.status == sim::MoveStatus::kOk && out.object_id == move.object_id &&
         out.placed_on == move.to_on &&
         (out.placed_pose.p() - move.to.p()).norm() <= kPlacementToleranceM;
}

}  // namespace

std::optional<CotSample> MakeTabletopCot(const CotOptions& o, int64_t s, ViewResult& out) {
  RandomGenerator rng = RandomGenerator(o.seed ^ kTableStream).Fork(static_cast<uint64_t>(s));
  for (int attempt = 0; attempt < kMaxTaskAttempts; ++attempt) {
    std::optional<TableState> st = DrawState(rng, o.done_share);
    if (!st) continue;
    const PinholeCamera camera =
        sim::TabletopCamera(st->state, sim::CameraView::kOblique, o.width_px, o.height_px);
    CotSample c;
    c.rgb = RenderTable(st->state, camera).rgb;  // sim::Render's pixels, without depth noise
    std::string action;
    std::string thought;
    const char* form = o.rationale ? "manipulation.cot" : "manipulation.direct";
    // The goal may hold before the plan's end (the reference layout is one layout that meets
    // it): then the right answer is "done", whatever the plan would still move.
    const bool goal_holds = sim::CheckGoal(st->task.goal, st->state).holds;
    if (goal_holds || st->step == static_cast<int>(st->moves.size())) {
      if (!goal_holds) {
        ++out.refused[form];
        continue;
      }
      action = "Action: done";
      thought = "Every part of the task holds now: the table matches it.";
      c.truth = Json{{"done", true}};
    } else {
      const solvers::PlannedMove& move = st->moves[static_cast<size_t>(st->step)];
      const Result<solvers::ImageMovePoints> pts = solvers::MoveToImage(move, st->state, camera);
      if (!pts.ok() || !PinholeCamera::InImage(pts->start_norm) ||
          !PinholeCamera::InImage(pts->end_norm)) {
        continue;
      }
      const Vector2 start = AsWritten(pts->start_norm, 2);
      const Vector2 end = AsWritten(pts->end_norm, 2);
      if (!WorldAgrees(*st, move, start, end, o)) {
        ++out.refused[form];
        continue;
      }
      action = "Action: move " + FormatPoint(start) + " to " + FormatPoint(end);
      thought = MoveThought(st->task, st->state, move);
      c.arrow = std::make_pair(start, end);
      c.truth = Json{{"object", move.object_id},
                     {"to_T", {move.to.x, move.to.y}},
                     {"to_on", move.to_on ? Json(*move.to_on) : Json(nullptr)},
                     {"reason", move.reason}};
    }
    if (o.rationale) {
      const ImageRgb8 annotated =
          o.rationale_source == RationaleSource::kOpenAi ? DrawMove(c.rgb, c.arrow) : ImageRgb8();
      std::vector<Vector2> points;
      if (c.arrow) points = {c.arrow->first, c.arrow->second};
      const std::optional<std::string> final_thought = FinalThought(
          o, thought, annotated, st->task.instruction,
          c.arrow ? "a red arrow from the object to pick (the blue dot 'pick') to where it goes "
                    "(the red dot 'place')"
                  : "the banner 'done': the table already matches the task",
          points, out);
      if (!final_thought) continue;
      thought = *final_thought;
    }
    c.record.form = form;
    const char* prompt_id =
        o.rationale ? vlm::kPromptManipulationCot : vlm::kPromptManipulationDirect;
    c.record.prompt_key = vlm::PromptKey(vlm::GetPrompt(prompt_id));
    const Result<std::string> prompt =
        vlm::RenderPrompt(prompt_id, {{"instruction", st->task.instruction}});
    if (!prompt.ok()) std::abort();  // our slot for our catalogue
    c.record.prompt = *prompt;
    c.record.answer = o.rationale ? "Thought: " + thought + "\n" + action : action;
    c.record.view = SourceOf(*st, o);
    c.record.truth = c.truth;
    return c;
  }
  return std::nullopt;
}

ImageRgb8 DrawMove(const ImageRgb8& rgb, const std::optional<std::pair<Vector2, Vector2>>& arrow) {
  sim::Overlay overlay(rgb);
  if (arrow) {
    overlay.Arrow(arrow->first, arrow->second, {230, 40, 40});
    overlay.Point(arrow->first, {40, 120, 230}, "pick");
    overlay.Point(arrow->second, {230, 40, 40}, "place");
  } else {
    overlay.Title("done");
  }
  return overlay.Finish();
}

}  // namespace spatialcot::datagen::internal
