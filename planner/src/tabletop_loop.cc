#include "spatialcot/planner/tabletop_loop.h"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>

#include "reasoner_call.h"
#include "spatialcot/core/coord_text.h"
#include "spatialcot/planner/perception.h"
#include "spatialcot/sim/overlay.h"
#include "spatialcot/sim/world.h"
#include "spatialcot/vlm/prompts.h"
#include "tabletop/revalidation.h"
#include "tabletop/target_layout.h"

namespace spatialcot::planner {

using tabletop::CheckedMove;
using tabletop::Refined;
using tabletop::RefinedMove;

void LoopOptions::Validate() const {
  if (!(clearance_m >= 0.0) || clearance_m > 0.2) {
    throw std::invalid_argument("LoopOptions: clearance_m must be in [0, 0.2] m");
  }
  if (!(aligned_tolerance_m > 0.0) || aligned_tolerance_m > 0.2) {
    throw std::invalid_argument("LoopOptions: aligned_tolerance_m must be in (0, 0.2] m");
  }
  if (!(replan_area_change >= 0.0))
    throw std::invalid_argument("LoopOptions: replan_area_change must be >= 0");
  if (extra_reasoner_calls < 0)
    throw std::invalid_argument("LoopOptions: extra_reasoner_calls must be >= 0");
}

namespace {

std::string MoveText(const vlm::ImageMove& m) {
  std::string text = "move " + FormatPoint(ClampToImage(m.start_norm)) + " to " +
                     FormatPoint(ClampToImage(m.end_norm));
  if (m.rotation_deg)
    text += " rotated " + std::to_string(std::lround(*m.rotation_deg)) + " degrees";
  return text;
}

// The plan for one answer: the whole plan refined, else its first move alone (a plan of several
// moves may ask for a layout no refinement makes valid while its first move is fine).
Result<Refined> PlanAnswer(const SceneGraph& graph, const PinholeCamera& camera,
                           const vlm::ReasonerOutput& out, const LoopOptions& options) {
  Result<Refined> refined = tabletop::RefineProposal(graph, camera, out, options);
  if (refined.ok() || out.layout.size() <= 1) return refined;
  vlm::ReasonerOutput first = out;
  first.layout.clear();
  Result<Refined> alone = tabletop::RefineProposal(graph, camera, first, options);
  if (!alone.ok()) {
    return Status(refined.status().code(), refined.status().message() + "; the first move alone: " +
                                               alone.status().message());
  }
  alone->note = "whole plan not valid (" + refined.status().message() +
                "); the first move alone: " + alone->note;
  return alone;
}

// The observation with the proposed (red) and executed (green) moves drawn on it.
ImageRgb8 StepOverlay(const ImageRgb8& rgb, const std::optional<vlm::ImageMove>& proposed,
                      const std::optional<vlm::ImageMove>& refined, const std::string& title) {
  sim::Overlay overlay(rgb);
  if (proposed) {
    overlay.Point(proposed->start_norm, {230, 60, 60}, "proposed");
    overlay.Point(proposed->end_norm, {230, 60, 60});
    overlay.Arrow(proposed->start_norm, proposed->end_norm, {230, 60, 60});
  }
  if (refined) {
    overlay.Point(refined->start_norm, {40, 200, 80}, "refined");
    overlay.Point(refined->end_norm, {40, 200, 80});
    overlay.Arrow(refined->start_norm, refined->end_norm, {40, 200, 80});
  }
  overlay.Title(title);
  return overlay.Finish();
}

// What one episode carries from step to step.
struct Episode {
  sim::TabletopWorld& world;
  const LoopOptions& options;
  PerceptionMemory memory;  // what the last observation saw
  EpisodeRecord& record;

  // Adds a record to the log and tells the observer. With keep_images, a record without a move
  // (done, an error, a refused answer) gets the observation it answered, with what it proposed.
  void Log(StepRecord step) {
    if (options.keep_images && step.overlay.width == 0) {
      step.overlay =
          StepOverlay(world.Observe().rgb, step.proposed, std::nullopt,
                      "answer " + std::to_string(step.step + 1) + ": " + step.parsed_action);
    }
    record.log.push_back(std::move(step));
    if (options.observer != nullptr)
      options.observer->OnTabletopStep(record.log.back(), world.scene());
  }
};

std::vector<PlannedMoveRecord> PlanRecords(const std::vector<RefinedMove>& planned) {
  std::vector<PlannedMoveRecord> plan;
  for (const RefinedMove& m : planned) {
    plan.push_back({m.object_id, m.category, m.from, m.to, m.outline_to});
  }
  return plan;
}

// Executes the moves of one answer: the refined plan (each move revalidated, from the second on
// a fresh observation, and stopped when it no longer holds) or, without refinement, the answer's
// move as given. The step record of the answer gets the first move; later moves get their own.
void ExecutePlan(Episode& e, const SceneGraph& graph, const sim::Observation& obs,
                 const vlm::ImageMove& proposed, const std::vector<RefinedMove>& planned,
                 StepRecord step) {
  const LoopOptions& options = e.options;
  const size_t n = options.refine ? planned.size() : 1;
  for (size_t k = 0; k < n && !e.world.finished(); ++k) {
    vlm::ImageMove execute = proposed;
    std::optional<CheckedMove> checked;
    if (options.refine && k == 0) {
      Result<CheckedMove> first =
          tabletop::RevalidateMove(graph, obs.camera, planned[0], options.clearance_m,
                                   options.VerifyTargets() ? &e.memory.cloud_T : nullptr);
      if (!first.ok()) {
        step.refinement += "; not executed: " + first.status().message();
        step.result = "skipped";
        break;
      }
      checked = std::move(*first);
    }
    if (k > 0) {
      // Close the loop at every move: perceive again and re-check the next planned move; when
      // it no longer holds, ask the reasoner again instead of executing it.
      const sim::Observation& fresh = e.world.Observe();
      const Result<SceneGraph> fresh_graph = Perceive(fresh, options.perception, &e.memory);
      if (!fresh_graph.ok()) break;
      if (const std::optional<std::string> change = tabletop::UncoveredSupportChange(
              graph, *fresh_graph, planned[k - 1], options.replan_area_change)) {
        step.refinement += "; plan stopped before move " + std::to_string(k + 1) + ": " + *change +
                           "; asking again";
        break;
      }
      Result<CheckedMove> again = tabletop::RevalidateMove(
          *fresh_graph, fresh.camera, planned[k], 0.5 * options.clearance_m,
          options.VerifyTargets() ? &e.memory.cloud_T : nullptr);
      if (!again.ok()) {
        step.refinement +=
            "; plan stopped before move " + std::to_string(k + 1) + ": " + again.status().message();
        break;
      }
      checked = std::move(*again);
      StepRecord next;
      next.step = step.step;
      next.prompt_id = step.prompt_id;
      next.parsed_action = "(continuing the refined plan)";
      next.refinement = "planned move " + std::to_string(k + 1) + " of " + std::to_string(n);
      e.Log(std::move(step));
      step = std::move(next);
    }
    if (checked) execute = checked->move;
    step.executed = execute;
    if (options.keep_images) {
      step.overlay =
          StepOverlay(e.world.Observe().rgb, k == 0 ? std::optional(proposed) : std::nullopt,
                      options.refine ? std::optional(execute) : std::nullopt,
                      "step " + std::to_string(e.world.steps() + 1) + ": " + MoveText(execute));
    }
    // The turn: the refined move's (its yaw at `to` against `from`), else the answer's own.
    const double turn_rad =
        options.refine ? std::remainder(planned[k].to.yaw_rad - planned[k].from.yaw_rad, 2 * M_PI)
                       : execute.rotation_deg.value_or(0.0) * M_PI / 180.0;
    const sim::MoveOutcome outcome = e.world.Move(execute.start_norm, execute.end_norm, turn_rad);
    step.result = sim::MoveStatusName(outcome.status) +
                  (outcome.message.empty() ? "" : ": " + outcome.message);
    if (outcome.status != sim::MoveStatus::kOk) break;
    ++e.record.moves;
    // The robot knows what it moved and where to: the next view matches the object there.
    if (checked) {
      NoteMove(e.memory, checked->graph_id, checked->from_T, checked->to_T, checked->bottom_m,
               checked->top_m, checked->on_graph_id);
    }
  }
  e.Log(std::move(step));
}

// One reasoner call and what follows from it. Returns false when the episode ends (the
// reasoner said done, or perception failed).
bool RunStep(Episode& e, const TabletopTask& task, vlm::Reasoner& reasoner, int call,
             std::vector<std::string>& history) {
  const LoopOptions& options = e.options;
  StepRecord step;
  step.step = call;
  step.prompt_id =
      options.rationale ? vlm::kPromptManipulationCotPlan : vlm::kPromptManipulationDirect;
  const sim::Observation& obs = e.world.Observe();
  const Result<SceneGraph> graph = Perceive(obs, options.perception, &e.memory);
  if (!graph.ok()) {
    e.record.message = "perception failed: " + graph.status().message();
    step.result = e.record.message;
    e.Log(std::move(step));
    return false;
  }

  vlm::ReasonerInput input;
  input.kind = vlm::TaskKind::kTabletop;
  input.instruction = task.instruction;
  input.prompt_id = step.prompt_id;
  input.image = &obs.rgb;
  input.scene_graph = &*graph;
  input.camera = &obs.camera;
  input.with_rationale = options.rationale;
  input.episode_id = task.id;
  input.step = call;
  const ReasonerTurn turn =
      AskReasoner(reasoner, std::move(input), {{"instruction", task.instruction}}, history);
  step.prompt = turn.prompt;
  const Result<vlm::ReasonerOutput>& out = turn.output;
  if (!out.ok()) {
    ++e.record.reasoner_errors;
    step.parsed_action = "error: " + out.status().message();
    step.result = "no action";
    e.Log(std::move(step));
    return true;
  }
  step.raw_answer = out->raw_text;
  step.thought = out->thought;
  if (out->action == vlm::ActionKind::kDone) {
    step.parsed_action = "done";
    step.result = "done";
    e.record.said_done = true;
    e.Log(std::move(step));
    return false;
  }
  if (out->action != vlm::ActionKind::kMove || !out->move) {
    ++e.record.reasoner_errors;
    step.parsed_action = "error: the answer is neither a move nor done";
    e.Log(std::move(step));
    return true;
  }
  step.proposed = *out->move;
  step.parsed_action = MoveText(*out->move);

  std::vector<RefinedMove> planned;
  if (options.refine) {
    Result<Refined> refined = PlanAnswer(*graph, obs.camera, *out, options);
    if (!refined.ok()) {
      step.refinement = "not executed: " + refined.status().message();
      step.result = "skipped";
      e.Log(std::move(step));
      return true;
    }
    planned = std::move(refined->moves);
    step.refinement = refined->note;
    step.plan = PlanRecords(planned);
  } else {
    step.refinement = "off";
  }
  ExecutePlan(e, *graph, obs, *out->move, planned, std::move(step));
  return true;
}

}  // namespace

Json ToJson(const StepRecord& s) {
  Json j{{"step", s.step},
         {"prompt_id", s.prompt_id},
         {"prompt", s.prompt},
         {"raw_answer", s.raw_answer},
         {"thought", s.thought},
         {"parsed_action", s.parsed_action},
         {"refinement", s.refinement},
         {"result", s.result}};
  auto move_json = [](const vlm::ImageMove& m) {
    return Json{{"start", {m.start_norm.x(), m.start_norm.y()}},
                {"end", {m.end_norm.x(), m.end_norm.y()}}};
  };
  j["proposed"] = s.proposed ? move_json(*s.proposed) : Json(nullptr);
  j["executed"] = s.executed ? move_json(*s.executed) : Json(nullptr);
  Json plan = Json::array();
  for (const PlannedMoveRecord& m : s.plan) {
    Json outline = Json::array();
    for (const Vector2& p : m.outline_to_T) outline.push_back({p.x(), p.y()});
    plan.push_back({{"object", m.object_id},
                    {"category", m.category},
                    {"from", {m.from_T.x, m.from_T.y, m.from_T.yaw_rad}},
                    {"to", {m.to_T.x, m.to_T.y, m.to_T.yaw_rad}},
                    {"outline_to", outline}});
  }
  j["plan"] = plan;
  return j;
}

Json ToJson(const EpisodeRecord& e, bool with_log) {
  Json j{{"task_id", e.task_id},
         {"level", e.level},
         {"family", e.family},
         {"instruction", e.instruction},
         {"success", e.success},
         {"said_done", e.said_done},
         {"success_with_done", e.success_with_done()},
         {"collided", e.collided},
         {"steps", e.steps},
         {"moves", e.moves},
         {"invalid_actions", e.invalid_actions},
         {"reasoner_errors", e.reasoner_errors},
         {"message", e.message},
         {"goal", e.goal_summary}};
  j["final_scene"] = spatialcot::ToJson(e.final_scene);
  if (with_log) {
    Json log = Json::array();
    for (const auto& s : e.log) log.push_back(ToJson(s));
    j["log"] = log;
  }
  return j;
}

namespace {

std::optional<vlm::ImageMove> MoveFromJson(const Json& j) {
  if (j.is_null()) return std::nullopt;
  vlm::ImageMove m;
  m.start_norm = {j.at("start").at(0).get<double>(), j.at("start").at(1).get<double>()};
  m.end_norm = {j.at("end").at(0).get<double>(), j.at("end").at(1).get<double>()};
  return m;
}

StepRecord StepFromJson(const Json& j) {
  StepRecord s;
  s.step = j.at("step").get<int>();
  s.prompt_id = j.at("prompt_id").get<std::string>();
  s.prompt = j.at("prompt").get<std::string>();
  s.raw_answer = j.at("raw_answer").get<std::string>();
  s.thought = j.value("thought", std::string());
  s.parsed_action = j.at("parsed_action").get<std::string>();
  s.refinement = j.at("refinement").get<std::string>();
  s.result = j.at("result").get<std::string>();
  s.proposed = MoveFromJson(j.at("proposed"));
  s.executed = MoveFromJson(j.at("executed"));
  for (const Json& m : j.value("plan", Json::array())) {
    PlannedMoveRecord r;
    r.object_id = m.at("object").get<std::string>();
    r.category = m.at("category").get<std::string>();
    const auto pose = [](const Json& a) {
      return Pose2{a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>()};
    };
    r.from_T = pose(m.at("from"));
    r.to_T = pose(m.at("to"));
    for (const Json& p : m.at("outline_to"))
      r.outline_to_T.push_back({p.at(0).get<double>(), p.at(1).get<double>()});
    s.plan.push_back(std::move(r));
  }
  return s;
}

}  // namespace

Result<EpisodeRecord> EpisodeRecordFromJson(const Json& j) {
  EpisodeRecord e;
  try {
    e.task_id = j.at("task_id").get<std::string>();
    e.level = j.at("level").get<int>();
    e.family = j.at("family").get<std::string>();
    e.instruction = j.at("instruction").get<std::string>();
    e.success = j.at("success").get<bool>();
    e.said_done = j.at("said_done").get<bool>();
    e.collided = j.at("collided").get<bool>();
    e.steps = j.at("steps").get<int>();
    e.moves = j.at("moves").get<int>();
    e.invalid_actions = j.at("invalid_actions").get<int>();
    e.reasoner_errors = j.at("reasoner_errors").get<int>();
    e.message = j.at("message").get<std::string>();
    e.goal_summary = j.at("goal").get<std::string>();
    if (j.contains("log")) {
      for (const Json& s : j.at("log")) e.log.push_back(StepFromJson(s));
    }
    Result<TabletopScene> scene = SceneFromJson(j.at("final_scene"));
    if (!scene.ok()) return scene.status().WithContext("episode record " + e.task_id);
    e.final_scene = std::move(*scene);
  } catch (const Json::exception& error) {
    return InvalidArgumentError("episode record " + e.task_id + ": " + error.what());
  }
  return e;
}

EpisodeRecord RunTabletopEpisode(const TabletopTask& task, vlm::Reasoner& reasoner,
                                 const LoopOptions& options) {
  options.Validate();
  EpisodeRecord record;
  record.task_id = task.id;
  record.level = task.level;
  record.family = task.family;
  record.instruction = task.instruction;

  sim::WorldOptions world_options;
  world_options.render.seed = task.seed;
  sim::TabletopWorld world(task, world_options);
  Episode episode{world, options, PerceptionMemory{}, record};
  std::vector<std::string> history;
  const int max_calls = task.step_limit + options.extra_reasoner_calls;
  for (int call = 0; call < max_calls && !world.finished(); ++call) {
    if (options.observer != nullptr && options.observer->Cancelled()) {
      record.message = "cancelled";
      break;
    }
    if (!RunStep(episode, task, reasoner, call, history)) break;
  }

  const sim::EpisodeOutcome end = world.Done();
  record.success = end.success;
  record.collided = end.collided;
  record.steps = end.steps;
  record.invalid_actions = end.invalid_actions;
  if (record.message.empty()) record.message = end.message;
  record.goal_summary = end.goal.Summary();
  record.final_scene = world.scene();
  return record;
}

}  // namespace spatialcot::planner
