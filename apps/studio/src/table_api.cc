// The table's handlers: a generated or loaded task, its observation with the scene graph drawn
// over it, and an episode run as a job whose steps stream as events.
#include <algorithm>
#include <stdexcept>

#include "api.h"
#include "reasoners.h"
#include "spatialcot/core/camera.h"
#include "spatialcot/planner/perception.h"
#include "spatialcot/planner/tabletop_loop.h"
#include "spatialcot/sim/generator.h"
#include "spatialcot/sim/task_io.h"
#include "spatialcot/sim/world.h"

namespace spatialcot::studio {
namespace {

Reply ParsePerception(const Json& body, planner::Perception* out) {
  STUDIO_ASSIGN_OR_REPLY(const std::string name, StringField(body, "perception", "labels"));
  Result<planner::Perception> perception = planner::ParsePerception(name);
  if (!perception.ok()) {
    return Reply::Error(400, "invalid_argument",
                        "field 'perception': " + perception.status().message());
  }
  *out = *perception;
  return Reply::Ok(Json::object());
}

// The task of a request: its "task" object (the task JSON of docs/tasks.md), validated.
Reply TaskOf(const Json& body, TabletopTask* task) {
  STUDIO_ASSIGN_OR_REPLY(const Json j, ObjectField(body, "task"));
  STUDIO_ASSIGN_OR_REPLY(*task, TaskFromJson(j));
  if (const Status valid = task->scene.Validate(); !valid.ok()) {
    return Reply::Error(400, "invalid_argument", "field 'task': " + valid.message());
  }
  return Reply::Ok(Json::object());
}

Json PointJson(const Vector2& p) { return Json::array({p.x(), p.y()}); }

// The image box of an object's 3D bounds (the corners that project).
std::optional<std::array<double, 4>> ImageBox(const PinholeCamera& camera, const SceneObject& o) {
  std::optional<std::array<double, 4>> box;
  for (int i = 0; i < 8; ++i) {
    const Vector3 c((i & 1) ? o.bbox_max_F.x() : o.bbox_min_F.x(),
                    (i & 2) ? o.bbox_max_F.y() : o.bbox_min_F.y(),
                    (i & 4) ? o.bbox_max_F.z() : o.bbox_min_F.z());
    const Result<Vector2> p = camera.ProjectToNormalized(c);
    if (!p.ok()) continue;
    if (!box) box = std::array<double, 4>{p->x(), p->y(), p->x(), p->y()};
    (*box)[0] = std::min((*box)[0], p->x());
    (*box)[1] = std::min((*box)[1], p->y());
    (*box)[2] = std::max((*box)[2], p->x());
    (*box)[3] = std::max((*box)[3], p->y());
  }
  return box;
}

// The scene graph of an observation in image terms (docs/studio.md, /api/table/observe).
Json GraphJson(const SceneGraph& graph, const PinholeCamera& camera) {
  Json objects = Json::array();
  for (const SceneObject& o : graph.objects) {
    Json j{{"id", planner::PerceivedId(o.id)},
           {"category", o.category},
           {"height_m", o.height_m},
           {"on", o.on ? Json(planner::PerceivedId(*o.on)) : Json(nullptr)}};
    const Result<Vector2> centre = camera.ProjectToNormalized(o.centroid_F);
    j["point"] = centre.ok() ? PointJson(*centre) : Json(nullptr);
    const auto box = ImageBox(camera, o);
    j["box"] = box ? Json::array({(*box)[0], (*box)[1], (*box)[2], (*box)[3]}) : Json(nullptr);
    objects.push_back(j);
  }
  Json relations = Json::array();
  for (const SceneRelation& r : graph.relations) {
    relations.push_back({{"subject", planner::PerceivedId(r.subject)},
                         {"relation", r.relation},
                         {"reference", planner::PerceivedId(r.object)}});
  }
  Json table = Json::array();
  for (const Vector2& p : graph.support.hull_S) {
    const Vector3 p_F = graph.support.X_FS * Vector3(p.x(), p.y(), 0.0);
    const Result<Vector2> q = camera.ProjectToNormalized(p_F);
    if (q.ok()) table.push_back(PointJson(*q));
  }
  return Json{{"objects", objects}, {"relations", relations}, {"table", table}};
}

// Streams a tabletop episode's records as "step" events.
class StepStream : public planner::EpisodeObserver {
 public:
  explicit StepStream(Job& job) : job_(job) {}
  void OnTabletopStep(const planner::StepRecord& step, const TabletopScene& scene) override {
    Json j = planner::ToJson(step);
    j["index"] = index_++;
    j["collision"] = step.result.rfind("collision", 0) == 0;
    j["image"] = PngDataUrl(step.overlay);
    j["scene"] = spatialcot::ToJson(scene);
    job_.Emit("step", j);
  }
  bool Cancelled() override { return job_.cancelled(); }

 private:
  Job& job_;
  int index_ = 0;
};

}  // namespace

Reply TableTask(const ApiContext& ctx, const Json& body) {
  if (!body.is_object()) return Reply::Error(400, "invalid_argument", "expected a JSON object");
  if (body.contains("path")) {
    STUDIO_ASSIGN_OR_REPLY(const std::string path, StringField(body, "path", ""));
    std::filesystem::path file;
    if (Reply found = ctx.folders.Resolve(path, &file); !found.ok()) return found;
    STUDIO_ASSIGN_OR_REPLY(const TabletopTask task, sim::ReadTaskFile(file));
    return Reply::Ok(Json{{"task", spatialcot::ToJson(task)}});
  }
  sim::GeneratorOptions o;
  STUDIO_ASSIGN_OR_REPLY(o.level, IntField(body, "level", 1));
  STUDIO_ASSIGN_OR_REPLY(const int seed, IntField(body, "seed", 0));
  if (seed < 0) return Reply::Error(400, "invalid_argument", "field 'seed': must be >= 0");
  o.seed = static_cast<uint64_t>(seed);
  STUDIO_ASSIGN_OR_REPLY(o.family, StringField(body, "family", ""));
  if (o.level < 1 || o.level > 4) {
    return Reply::Error(400, "invalid_argument", "field 'level': must be 1..4");
  }
  const std::vector<std::string>& families = sim::TaskFamilies();
  if (!o.family.empty() &&
      std::find(families.begin(), families.end(), o.family) == families.end()) {
    std::string known;
    for (const std::string& f : families) known += (known.empty() ? "" : ", ") + f;
    return Reply::Error(404, "not_found", "unknown task family '" + o.family + "' (" + known + ")");
  }
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    return Reply::Error(400, "invalid_argument", e.what());
  }
  STUDIO_ASSIGN_OR_REPLY(const TabletopTask task, sim::GenerateTask(o));
  return Reply::Ok(Json{{"task", spatialcot::ToJson(task)}});
}

Reply TableObserve(const ApiContext&, const Json& body) {
  TabletopTask task;
  if (Reply r = TaskOf(body, &task); !r.ok()) return r;
  planner::Perception perception;
  if (Reply r = ParsePerception(body, &perception); !r.ok()) return r;
  sim::WorldOptions world_options;
  world_options.render.seed = task.seed;
  try {
    sim::TabletopWorld world(task, world_options);
    const sim::Observation& obs = world.Observe();
    planner::PerceptionMemory memory;
    STUDIO_ASSIGN_OR_REPLY(const SceneGraph graph, planner::Perceive(obs, perception, &memory));
    Json out = GraphJson(graph, obs.camera);
    out["image"] = PngDataUrl(obs.rgb);
    out["width"] = obs.rgb.width;
    out["height"] = obs.rgb.height;
    return Reply::Ok(out);
  } catch (const std::invalid_argument& e) {
    return Reply::Error(400, "invalid_argument", std::string("field 'task': ") + e.what());
  }
}

Reply TableRun(const ApiContext& ctx, const Json& body) {
  TabletopTask task;
  if (Reply r = TaskOf(body, &task); !r.ok()) return r;
  STUDIO_ASSIGN_OR_REPLY(const std::string instruction, StringField(body, "instruction", ""));
  if (!instruction.empty()) task.instruction = instruction;
  planner::LoopOptions loop;
  if (Reply r = ParsePerception(body, &loop.perception); !r.ok()) return r;
  STUDIO_ASSIGN_OR_REPLY(loop.rationale, BoolField(body, "rationale", true));
  STUDIO_ASSIGN_OR_REPLY(loop.refine, BoolField(body, "refine", true));
  STUDIO_ASSIGN_OR_REPLY(const double noise, NumberField(body, "noise", 0.0));
  if (!(noise >= 0.0 && noise <= 1.0)) {
    return Reply::Error(400, "invalid_argument", "field 'noise': must be in [0, 1]");
  }
  std::unique_ptr<vlm::Reasoner> reasoner;
  const Json spec = body.value("reasoner", Json{{"kind", "heuristic"}});
  if (Reply r = MakeReasoner(spec, noise, ctx.folders, &reasoner); !r.ok()) return r;
  loop.keep_images = true;
  try {
    sim::TabletopWorld check(task, {});  // an invalid scene is the caller's error, now
  } catch (const std::invalid_argument& e) {
    return Reply::Error(400, "invalid_argument", std::string("field 'task': ") + e.what());
  }
  auto shared_reasoner = std::shared_ptr<vlm::Reasoner>(std::move(reasoner));
  std::shared_ptr<Job> job;
  return ctx.jobs.Start(
      "table", false,
      [task, loop, shared_reasoner](Job& j) mutable {
        try {
          sim::WorldOptions world_options;
          world_options.render.seed = task.seed;
          sim::TabletopWorld first(task, world_options);
          j.Emit("start", Json{{"task_id", task.id},
                               {"instruction", task.instruction},
                               {"reasoner", shared_reasoner->name()},
                               {"image", PngDataUrl(first.Observe().rgb)},
                               {"scene", spatialcot::ToJson(task.scene)}});
          StepStream stream(j);
          loop.observer = &stream;
          const planner::EpisodeRecord e =
              planner::RunTabletopEpisode(task, *shared_reasoner, loop);
          // The record's own fields (success, moves, goal, ...) and the whole record with its log.
          Json done = planner::ToJson(e, /*with_log=*/false);
          done["episode"] = planner::ToJson(e);
          if (j.cancelled()) {
            j.Finish(JobState::kCancelled, "cancelled", done);
          } else {
            j.Finish(JobState::kDone, "done", done);
          }
        } catch (const std::exception& e) {
          j.Finish(JobState::kFailed, "failed",
                   Json{{"error", {{"code", "internal"}, {"message", e.what()}}}});
        }
      },
      &job);
}

}  // namespace spatialcot::studio
