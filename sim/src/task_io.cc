#include "spatialcot/sim/task_io.h"

namespace spatialcot::sim {
namespace {

// Core's relation name table may lack "outside" (RelationName(kOutside) == "unknown"); these
// helpers carry kOutside through JSON either way.
bool CoreKnowsOutside() { return ParseRelation("outside").ok(); }

}  // namespace

Json EncodeTask(const TabletopTask& task) {
  Json j = ToJson(task);
  if (CoreKnowsOutside()) return j;
  auto& alts = j["goal"]["any_of"];
  for (size_t a = 0; a < task.goal.any_of.size(); ++a)
    for (size_t i = 0; i < task.goal.any_of[a].size(); ++i)
      if (task.goal.any_of[a][i].relation == Relation::kOutside) alts[a][i]["relation"] = "outside";
  return j;
}

Result<TabletopTask> DecodeTask(const Json& json) {
  if (CoreKnowsOutside()) return TaskFromJson(json);
  Json j = json;
  std::vector<std::pair<size_t, size_t>> outside;
  if (j.is_object() && j.contains("goal") && j["goal"].is_object() &&
      j["goal"].contains("any_of") && j["goal"]["any_of"].is_array()) {
    auto& alts = j["goal"]["any_of"];
    for (size_t a = 0; a < alts.size(); ++a) {
      if (!alts[a].is_array()) continue;
      for (size_t i = 0; i < alts[a].size(); ++i) {
        Json& p = alts[a][i];
        if (p.is_object() && p.contains("relation") && p["relation"] == "outside") {
          p["relation"] = "inside";
          outside.emplace_back(a, i);
        }
      }
    }
  }
  SPATIALCOT_ASSIGN_OR_RETURN(TabletopTask task, TaskFromJson(j));
  for (const auto& [a, i] : outside) task.goal.any_of[a][i].relation = Relation::kOutside;
  return task;
}

Status WriteTaskFile(const std::filesystem::path& path, const TabletopTask& task) {
  return WriteJsonFile(path, EncodeTask(task));
}

Result<TabletopTask> ReadTaskFile(const std::filesystem::path& path) {
  SPATIALCOT_ASSIGN_OR_RETURN(Json j, ReadJsonFile(path));
  auto task = DecodeTask(j);
  if (!task.ok()) return task.status().WithContext(path.string());
  return task;
}

}  // namespace spatialcot::sim
