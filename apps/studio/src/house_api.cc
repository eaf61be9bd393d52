// The house's handlers: houses of a file, episodes drawn for one, its map from above, and an
// episode run as a job (play, or step by step with the page's own subgoals).
#include <stdexcept>

#include "api.h"
#include "reasoners.h"
#include "spatialcot/planner/objectnav_loop.h"
#include "spatialcot/sim/house.h"
#include "spatialcot/sim/house_episodes.h"
#include "spatialcot/sim/house_map_image.h"

namespace spatialcot::studio {

Result<std::shared_ptr<const std::vector<sim::House>>> HouseCache::Houses(
    const std::filesystem::path& file) {
  std::lock_guard lock(mutex_);
  if (const auto it = files_.find(file.string()); it != files_.end()) return it->second;
  static const Result<sim::AssetDatabase> assets =
      sim::AssetDatabase::Read(sim::DefaultAssetDatabasePath());
  if (!assets.ok()) return assets.status().WithContext("the ProcTHOR asset database");
  SPATIALCOT_ASSIGN_OR_RETURN(sim::HouseFile read, sim::ReadHouseFile(file, *assets));
  if (read.houses.empty()) {
    return InvalidArgumentError("no usable house in " + file.string() +
                                (read.refused.empty() ? "" : ": " + read.refused.front().message()));
  }
  auto houses = std::make_shared<const std::vector<sim::House>>(std::move(read.houses));
  files_[file.string()] = houses;
  return houses;
}

Result<std::shared_ptr<const planner::NavWorld>> HouseCache::Get(const std::filesystem::path& file,
                                                                int index) {
  SPATIALCOT_ASSIGN_OR_RETURN(const auto houses, Houses(file));
  std::lock_guard lock(mutex_);
  const auto key = std::make_pair(file.string(), index);
  if (const auto it = worlds_.find(key); it != worlds_.end()) return it->second;
  for (const sim::House& h : *houses) {
    if (h.index != index) continue;
    auto world = std::make_shared<const planner::NavWorld>(planner::NavWorld::Build(h));
    // At most kMaxWorlds built houses are kept (the oldest built goes first; a job that holds
    // one keeps it alive until it ends).
    if (order_.size() >= kMaxWorlds) {
      worlds_.erase(order_.front());
      order_.erase(order_.begin());
    }
    worlds_[key] = world;
    order_.push_back(key);
    return world;
  }
  return NotFoundError("no house " + std::to_string(index) + " in " + file.string());
}

namespace {

Json PointJson(const Vector2& p) { return Json::array({p.x(), p.y()}); }

// The file and house index of a request ({"path", "index"}).
Reply HouseOf(const ApiContext& ctx, const Json& body, std::filesystem::path* file, int* index) {
  if (!body.is_object()) return Reply::Error(400, "invalid_argument", "expected a JSON object");
  STUDIO_ASSIGN_OR_REPLY(const std::string path, StringField(body, "path", ""));
  if (Reply found = ctx.folders.Resolve(path, file); !found.ok()) return found;
  STUDIO_ASSIGN_OR_REPLY(*index, IntField(body, "index", 0));
  if (*index < 0) return Reply::Error(400, "invalid_argument", "field 'index': must be >= 0");
  return Reply::Ok(Json::object());
}

Json MapJson(const planner::NavWorld& world) {
  // The plan without the objects: the page draws them as the robot sees them.
  sim::HouseMapImageOptions o;
  o.objects = false;
  const ImageRgb8 image = sim::DrawHouseMap(world.map, o);
  const solvers::OccupancyGrid& g = world.map.grid();
  return Json{{"image", PngDataUrl(image)},
              {"width", image.width},
              {"height", image.height},
              {"pixels_per_m", o.pixels_per_m},
              {"origin", PointJson(g.origin_m)},
              {"top", g.origin_m.y() + g.height * g.resolution_m}};
}

// Streams a navigation episode's steps as "step" events.
class NavStream : public planner::EpisodeObserver {
 public:
  explicit NavStream(Job& job) : job_(job) {}
  void OnNavStep(const planner::NavStepRecord& step, const planner::NavStepState& s) override {
    Json j = planner::ToJson(step);
    j["pose"] = Json::array({s.p_F.x(), s.p_F.y(), s.yaw_rad});
    Json trajectory = Json::array();
    for (const Vector2& p : s.trajectory_F) trajectory.push_back(PointJson(p));
    j["trajectory"] = trajectory;
    Json frontiers = Json::array();
    for (const Vector2& p : s.frontiers_F) frontiers.push_back(PointJson(p));
    j["frontiers"] = frontiers;
    Json seen = Json::array();
    for (const auto& [type, p] : s.seen_objects_F) seen.push_back({{"type", type}, {"p", PointJson(p)}});
    j["seen"] = seen;
    j["actions_total"] = s.actions;
    j["image"] = PngDataUrl(step.frame);
    job_.Emit("step", j);
  }
  bool Cancelled() override { return job_.cancelled(); }

 private:
  Job& job_;
};

}  // namespace

Reply HouseList(const ApiContext& ctx, const Json& body) {
  std::filesystem::path file;
  if (!body.is_object()) return Reply::Error(400, "invalid_argument", "expected a JSON object");
  STUDIO_ASSIGN_OR_REPLY(const std::string path, StringField(body, "path", ""));
  if (Reply found = ctx.folders.Resolve(path, &file); !found.ok()) return found;
  STUDIO_ASSIGN_OR_REPLY(const auto houses, ctx.houses.Houses(file));
  Json list = Json::array();
  for (const sim::House& h : *houses) {
    list.push_back({{"index", h.index},
                    {"name", h.name},
                    {"rooms", h.rooms.size()},
                    {"objects", h.objects.size()}});
  }
  return Reply::Ok(Json{{"houses", list}});
}

Reply HouseEpisodes(const ApiContext& ctx, const Json& body) {
  std::filesystem::path file;
  int index = 0;
  if (Reply r = HouseOf(ctx, body, &file, &index); !r.ok()) return r;
  sim::ObjectNavEpisodeOptions o;
  STUDIO_ASSIGN_OR_REPLY(o.n, IntField(body, "count", 8));
  STUDIO_ASSIGN_OR_REPLY(const int seed, IntField(body, "seed", 1));
  if (o.n < 1 || o.n > 100) return Reply::Error(400, "invalid_argument", "field 'count': 1..100");
  if (seed < 0) return Reply::Error(400, "invalid_argument", "field 'seed': must be >= 0");
  o.seed = static_cast<uint64_t>(seed);
  STUDIO_ASSIGN_OR_REPLY(const auto houses, ctx.houses.Houses(file));
  std::vector<sim::House> one;
  for (const sim::House& h : *houses) {
    if (h.index == index) one.push_back(h);
  }
  if (one.empty()) return Reply::Error(404, "not_found", "no house " + std::to_string(index) + " in " + file.string());
  const sim::ObjectNavEpisodeSet set = sim::GenerateObjectNavEpisodes(one, o);
  Json episodes = Json::array();
  for (const sim::ObjectNavEpisode& e : set.episodes) {
    episodes.push_back(Json::parse(sim::ObjectNavEpisodeJsonLine(e)));
  }
  return Reply::Ok(Json{{"episodes", episodes}});
}

Reply HouseMapImage(const ApiContext& ctx, const Json& body) {
  std::filesystem::path file;
  int index = 0;
  if (Reply r = HouseOf(ctx, body, &file, &index); !r.ok()) return r;
  STUDIO_ASSIGN_OR_REPLY(const auto world, ctx.houses.Get(file, index));
  return Reply::Ok(MapJson(*world));
}

Reply HouseRun(const ApiContext& ctx, const Json& body) {
  std::filesystem::path file;
  int index = 0;
  if (Reply r = HouseOf(ctx, body, &file, &index); !r.ok()) return r;
  STUDIO_ASSIGN_OR_REPLY(const Json episode_json, ObjectField(body, "episode"));
  STUDIO_ASSIGN_OR_REPLY(const sim::ObjectNavEpisode episode,
                         sim::ParseObjectNavEpisode(episode_json.dump()));
  STUDIO_ASSIGN_OR_REPLY(const std::string mode, StringField(body, "mode", "play"));
  if (mode != "play" && mode != "step") {
    return Reply::Error(400, "invalid_argument", "field 'mode': '" + mode + "' (play or step)");
  }
  planner::NavLoopOptions loop;
  STUDIO_ASSIGN_OR_REPLY(loop.rationale, BoolField(body, "rationale", true));
  STUDIO_ASSIGN_OR_REPLY(const double noise, NumberField(body, "noise", 0.0));
  if (!(noise >= 0.0 && noise <= 1.0)) {
    return Reply::Error(400, "invalid_argument", "field 'noise': must be in [0, 1]");
  }
  loop.keep_images = true;
  loop.max_kept_frames = 1000;
  STUDIO_ASSIGN_OR_REPLY(const auto world, ctx.houses.Get(file, index));
  if (sim::HouseFileName(world->house) != episode.house_file || world->house.index != episode.house_index) {
    return Reply::Error(400, "invalid_argument",
                        "field 'episode': episode " + episode.episode_id + " is of house " +
                            episode.house_file + "#" + std::to_string(episode.house_index) +
                            ", not " + world->house.name);
  }
  std::unique_ptr<vlm::Reasoner> inner;
  const Json spec = body.value("reasoner", Json{{"kind", "heuristic"}});
  if (Reply r = MakeReasoner(spec, noise, ctx.folders, &inner); !r.ok()) return r;
  auto shared_inner = std::shared_ptr<vlm::Reasoner>(std::move(inner));
  std::shared_ptr<Job> job;
  return ctx.jobs.Start(
      "house", mode == "step",
      [world, episode, loop, shared_inner](Job& j) mutable {
        try {
          Json start{{"episode_id", episode.episode_id},
                     {"target", episode.target_type},
                     {"house", world->house.name},
                     {"level", episode.level},
                     {"max_steps", episode.max_steps},
                     {"reasoner", shared_inner->name()},
                     {"pose", Json::array({episode.start.p_F.x(), episode.start.p_F.y(),
                                           episode.start.yaw_rad})},
                     {"map", MapJson(*world)}};
          j.Emit("start", start);
          GatedReasoner gated(shared_inner, j);
          NavStream stream(j);
          loop.observer = &stream;
          planner::NavEpisodeRecord e = planner::RunObjectNavEpisode(episode, *world, &gated, loop);
          e.method = "studio";
          const Json done = planner::ToJson(e);
          j.Finish(j.cancelled() ? JobState::kCancelled : JobState::kDone,
                   j.cancelled() ? "cancelled" : "done", done);
        } catch (const std::exception& e) {
          j.Finish(JobState::kFailed, "failed",
                   Json{{"error", {{"code", "internal"}, {"message", e.what()}}}});
        }
      },
      &job);
}

}  // namespace spatialcot::studio
