// JSON of the object-goal records (docs/formats.md, "eval objectnav").
#include <cmath>
#include <limits>
#include <optional>

#include "spatialcot/planner/objectnav_loop.h"

namespace spatialcot::planner {
namespace {

Json PointJson(const Vector2& p) { return Json::array({p.x(), p.y()}); }

Json OptionalPoint(const std::optional<Vector2>& p) { return p ? PointJson(*p) : Json(nullptr); }

Json Number(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

// What Number and OptionalPoint wrote, read back (null: NaN, nullopt).
double NumberFrom(const Json& j) {
  return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
}

Vector2 PointFrom(const Json& j) { return {NumberFrom(j.at(0)), NumberFrom(j.at(1))}; }

std::optional<Vector2> OptionalPointFrom(const Json& j) {
  if (j.is_null()) return std::nullopt;
  return PointFrom(j);
}

NavStepRecord StepFromJson(const Json& j) {
  NavStepRecord s;
  s.step = j.at("step").get<int>();
  s.action_index = j.at("action_index").get<int>();
  s.prompt_id = j.at("prompt_id").get<std::string>();
  s.raw_answer = j.at("raw_answer").get<std::string>();
  s.thought = j.value("thought", std::string());
  s.parsed_action = j.at("parsed_action").get<std::string>();
  s.proposed_norm = OptionalPointFrom(j.at("proposed"));
  s.subgoal_F = OptionalPointFrom(j.at("subgoal_F"));
  s.snapped = j.at("snapped").get<bool>();
  s.planning = j.at("planning").get<std::string>();
  for (const Json& p : j.at("path_F")) s.path_F.push_back(PointFrom(p));
  s.actions = j.at("actions").get<int>();
  s.outcome = j.at("outcome").get<std::string>();
  if (!j.at("distance_gain_m").is_null()) s.distance_gain_m = j.at("distance_gain_m").get<double>();
  s.dg_candidates = j.at("dg_candidates").get<int>();
  s.approach = j.at("approach").get<bool>();
  // Records written before these two fields existed read as 0 / NaN.
  s.walked_m = j.value("walked_m", 0.0);
  s.target_pixels = j.value("target_pixels", 0);
  s.goal_distance_m = j.contains("goal_distance_m") ? NumberFrom(j.at("goal_distance_m"))
                                                    : std::numeric_limits<double>::quiet_NaN();
  return s;
}

void ReadScalars(const Json& j, NavEpisodeRecord& e) {
  e.house = j.at("house").get<std::string>();
  e.target = j.at("target").get<std::string>();
  e.level = j.at("level").get<int>();
  e.method = j.at("method").get<std::string>();
  e.success = j.at("success").get<bool>();
  e.stopped = j.at("stopped").get<bool>();
  e.steps = j.at("steps").get<int>();
  e.path_length_m = NumberFrom(j.at("path_length_m"));
  e.shortest_m = NumberFrom(j.at("shortest_m"));
  e.spl = NumberFrom(j.at("spl"));
  e.final_distance_m = NumberFrom(j.at("final_distance_m"));
  e.distance_gain_m = NumberFrom(j.at("distance_gain_m"));
  e.dg_steps = j.at("dg_steps").get<int>();
  e.distance_gain_chosen_m = NumberFrom(j.at("distance_gain_chosen_m"));
  e.dg_chosen_steps = j.at("dg_chosen_steps").get<int>();
  e.collisions = j.at("collisions").get<int>();
  e.snapped_subgoals = j.at("snapped_subgoals").get<int>();
  e.refused_moves = j.at("refused_moves").get<int>();
  e.detour_moves = j.at("detour_moves").get<int>();
  e.reasoner_calls = j.at("reasoner_calls").get<int>();
  e.reasoner_errors = j.at("reasoner_errors").get<int>();
  e.message = j.at("message").get<std::string>();
  const Json& t = j.at("time_ms");
  e.time = {NumberFrom(t.at("render")), NumberFrom(t.at("perception")),
            NumberFrom(t.at("reasoning")), NumberFrom(t.at("planning"))};
}

}  // namespace

Json ToJson(const NavStepRecord& step) {
  Json path = Json::array();
  for (const Vector2& p : step.path_F) path.push_back(PointJson(p));
  return Json{
      {"step", step.step},
      {"action_index", step.action_index},
      {"prompt_id", step.prompt_id},
      {"raw_answer", step.raw_answer},
      {"thought", step.thought},
      {"parsed_action", step.parsed_action},
      {"proposed", OptionalPoint(step.proposed_norm)},
      {"subgoal_F", OptionalPoint(step.subgoal_F)},
      {"snapped", step.snapped},
      {"planning", step.planning},
      {"path_F", path},
      {"actions", step.actions},
      {"outcome", step.outcome},
      {"distance_gain_m", step.distance_gain_m ? Json(*step.distance_gain_m) : Json(nullptr)},
      {"dg_candidates", step.dg_candidates},
      {"approach", step.approach},
      {"walked_m", step.walked_m},
      {"goal_distance_m", Number(step.goal_distance_m)},
      {"target_pixels", step.target_pixels}};
}

Json ToJson(const NavEpisodeRecord& e, bool with_log) {
  Json j{{"episode_id", e.episode_id},
         {"house", e.house},
         {"target", e.target},
         {"level", e.level},
         {"method", e.method},
         {"success", e.success},
         {"stopped", e.stopped},
         {"steps", e.steps},
         {"path_length_m", e.path_length_m},
         {"shortest_m", Number(e.shortest_m)},
         {"spl", e.spl},
         {"final_distance_m", Number(e.final_distance_m)},
         {"distance_gain_m", Number(e.distance_gain_m)},
         {"dg_steps", e.dg_steps},
         {"distance_gain_chosen_m", Number(e.distance_gain_chosen_m)},
         {"dg_chosen_steps", e.dg_chosen_steps},
         {"collisions", e.collisions},
         {"snapped_subgoals", e.snapped_subgoals},
         {"refused_moves", e.refused_moves},
         {"detour_moves", e.detour_moves},
         {"reasoner_calls", e.reasoner_calls},
         {"reasoner_errors", e.reasoner_errors},
         {"message", e.message},
         {"time_ms",
          {{"render", e.time.render_ms},
           {"perception", e.time.perception_ms},
           {"reasoning", e.time.reasoning_ms},
           {"planning", e.time.planning_ms}}}};
  Json trajectory = Json::array();
  for (const Vector2& p : e.trajectory_F) trajectory.push_back(PointJson(p));
  j["trajectory_F"] = trajectory;
  if (with_log) {
    Json log = Json::array();
    for (const NavStepRecord& s : e.log) log.push_back(ToJson(s));
    j["log"] = log;
  }
  return j;
}

Result<NavEpisodeRecord> NavEpisodeRecordFromJson(const Json& j) {
  NavEpisodeRecord e;
  try {
    e.episode_id = j.at("episode_id").get<std::string>();
    ReadScalars(j, e);
    for (const Json& p : j.at("trajectory_F")) e.trajectory_F.push_back(PointFrom(p));
    if (j.contains("log")) {
      for (const Json& s : j.at("log")) e.log.push_back(StepFromJson(s));
    }
  } catch (const Json::exception& error) {
    return InvalidArgumentError("object-goal episode record " + e.episode_id + ": " + error.what());
  }
  return e;
}

}  // namespace spatialcot::planner
