// JSON of the object-goal records (docs/formats.md, "eval objectnav").
#include <cmath>

#include "spatialcot/planner/objectnav_loop.h"

namespace spatialcot::planner {
namespace {

Json PointJson(const Vector2& p) { return Json::array({p.x(), p.y()}); }

Json OptionalPoint(const std::optional<Vector2>& p) { return p ? PointJson(*p) : Json(nullptr); }

Json Number(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

}  // namespace

Json ToJson(const NavStepRecord& step) {
  Json path = Json::array();
  for (const Vector2& p : step.path_F) path.push_back(PointJson(p));
  return Json{{"step", step.step},
              {"action_index", step.action_index},
              {"prompt_id", step.prompt_id},
              {"raw_answer", step.raw_answer},
              {"parsed_action", step.parsed_action},
              {"proposed", OptionalPoint(step.proposed_norm)},
              {"subgoal_F", OptionalPoint(step.subgoal_F)},
              {"snapped", step.snapped},
              {"planning", step.planning},
              {"path_F", path},
              {"actions", step.actions},
              {"outcome", step.outcome},
              {"distance_gain_m",
               step.distance_gain_m ? Json(*step.distance_gain_m) : Json(nullptr)},
              {"dg_candidates", step.dg_candidates}};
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

}  // namespace spatialcot::planner
