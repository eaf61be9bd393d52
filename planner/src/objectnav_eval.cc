// Object-goal evaluation: the same episodes for every method, rates by level, JSON.
#include "spatialcot/planner/objectnav_eval.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>

#include "objectnav/pictures.h"
#include "report_util.h"
#include "spatialcot/sim/house.h"
#include "spatialcot/sim/house_episodes.h"

namespace spatialcot::planner {
namespace {

Json RatesJson(const NavRates& r) {
  const double dg = r.distance_gain_m();
  const double dg_chosen = r.distance_gain_chosen_m();
  return Json{{"episodes", r.episodes},
              {"successes", r.successes},
              {"success_rate", r.success_rate()},
              {"spl", r.spl()},
              {"distance_gain", std::isfinite(dg) ? Json(dg) : Json(nullptr)},
              {"distance_gain_chosen", std::isfinite(dg_chosen) ? Json(dg_chosen) : Json(nullptr)},
              {"collisions", r.collisions},
              {"snapped_subgoals", r.snapped_subgoals},
              {"steps", r.steps},
              {"reasoner_errors", r.reasoner_errors}};
}

Json MethodDefinitionJson(const ObjectNavMethod& method) {
  return Json{{"name", method.name},
              {"label", method.Label()},
              {"policy", NavPolicyName(method.policy)},
              {"rationale", method.rationale},
              {"geometric_layer", method.geometric_layer},
              {"noise_sigma", method.noise_sigma}};
}

Json MethodJson(const ObjectNavMethodResult& m) {
  Json j = RatesJson(m.overall);
  Json by_level = Json::object();
  for (const auto& [level, rates] : m.by_level) by_level[std::to_string(level)] = RatesJson(rates);
  j["by_level"] = by_level;
  j["method"] = MethodDefinitionJson(m.method);
  j["seconds"] = m.seconds;
  j["episodes_per_second"] = m.seconds > 0 ? m.overall.episodes / m.seconds : 0.0;
  const double steps = std::max(1, m.overall.steps);
  j["time_ms_per_step"] = {{"render", m.time.render_ms / steps},
                           {"perception", m.time.perception_ms / steps},
                           {"reasoning", m.time.reasoning_ms / steps},
                           {"planning", m.time.planning_ms / steps}};
  return j;
}

// The houses an episode set names, built once each.
class Worlds {
 public:
  Status Load(const ObjectNavEvalOptions& options, const std::vector<sim::House>& houses,
              const std::vector<sim::ObjectNavEpisode>& episodes) {
    for (const sim::ObjectNavEpisode& e : episodes) {
      const std::string key = e.house_file + "#" + std::to_string(e.house_index);
      if (worlds_.count(key)) continue;
      const sim::House* house = nullptr;
      for (const sim::House& h : houses) {
        if (sim::HouseFileName(h) == e.house_file && h.index == e.house_index) house = &h;
      }
      if (house == nullptr) {
        return InvalidArgumentError("episode " + e.episode_id + " names house " + key + ", which " +
                                    options.houses.string() + " does not hold");
      }
      worlds_.emplace(key, std::make_unique<NavWorld>(NavWorld::Build(*house)));
    }
    return Status::Ok();
  }
  const NavWorld& Get(const sim::ObjectNavEpisode& e) const {
    return *worlds_.at(e.house_file + "#" + std::to_string(e.house_index));
  }

 private:
  std::map<std::string, std::unique_ptr<NavWorld>> worlds_;
};

void AddTimes(NavTimings& sum, const NavTimings& t) {
  sum.render_ms += t.render_ms;
  sum.perception_ms += t.perception_ms;
  sum.reasoning_ms += t.reasoning_ms;
  sum.planning_ms += t.planning_ms;
}

Result<std::vector<sim::ObjectNavEpisode>> EvalEpisodes(const ObjectNavEvalOptions& options,
                                                        const std::vector<sim::House>& houses) {
  if (!options.episodes_file.empty()) return sim::ReadObjectNavEpisodes(options.episodes_file);
  sim::ObjectNavEpisodeOptions o;
  o.n = options.episodes;
  o.seed = options.seed;
  o.levels = options.levels;
  o.camera = options.loop.render.camera;
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    return InvalidArgumentError(e.what());
  }
  sim::ObjectNavEpisodeSet set = sim::GenerateObjectNavEpisodes(houses, o);
  if (set.episodes.empty()) {
    return FailedPreconditionError(options.houses.string() +
                                   ": no object-goal episode could be drawn from these houses");
  }
  return std::move(set.episodes);
}

}  // namespace

std::string ObjectNavMethod::Label() const {
  if (noise_sigma <= 0.0) return name;
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%s sigma=%g", name.c_str(), noise_sigma);
  return buf;
}

std::vector<std::string> DefaultObjectNavMethods() {
  return {"ours", "direct", "no-layer", "random", "frontier", "oracle"};
}

Result<ObjectNavMethod> ObjectNavMethodNamed(const std::string& name) {
  ObjectNavMethod m;
  m.name = name;
  if (name == "ours") return m;
  if (name == "direct") {
    m.rationale = false;
    return m;
  }
  if (name == "no-layer") {
    m.geometric_layer = false;
    return m;
  }
  if (name == "random") {
    m.policy = NavPolicy::kRandomPoint;
    return m;
  }
  if (name == "frontier") {
    m.policy = NavPolicy::kNearestFrontier;
    return m;
  }
  if (name == "oracle") {
    m.policy = NavPolicy::kOracle;
    return m;
  }
  return InvalidArgumentError("unknown object-goal method '" + name +
                              "' (ours, direct, no-layer, random, frontier, oracle)");
}

double NavRates::distance_gain_m() const {
  return dg_episodes ? dg_sum / dg_episodes : std::numeric_limits<double>::quiet_NaN();
}

double NavRates::distance_gain_chosen_m() const {
  return dg_chosen_episodes ? dg_chosen_sum / dg_chosen_episodes
                            : std::numeric_limits<double>::quiet_NaN();
}

void NavRates::Add(const NavEpisodeRecord& e) {
  ++episodes;
  successes += e.success ? 1 : 0;
  spl_sum += e.spl;
  if (std::isfinite(e.distance_gain_m)) {
    dg_sum += e.distance_gain_m;
    ++dg_episodes;
  }
  if (std::isfinite(e.distance_gain_chosen_m)) {
    dg_chosen_sum += e.distance_gain_chosen_m;
    ++dg_chosen_episodes;
  }
  collisions += e.collisions;
  snapped_subgoals += e.snapped_subgoals;
  steps += e.steps;
  reasoner_errors += e.reasoner_errors;
}

void ObjectNavEvalOptions::Validate() const {
  if (houses.empty()) throw std::invalid_argument("ObjectNavEvalOptions: houses is empty");
  if (episodes_file.empty() && episodes < 1)
    throw std::invalid_argument("ObjectNavEvalOptions: episodes must be >= 1");
  if (methods.empty()) throw std::invalid_argument("ObjectNavEvalOptions: no method");
  if (max_steps < 0) throw std::invalid_argument("ObjectNavEvalOptions: max_steps must be >= 0");
  if (illustrated_episodes < 0)
    throw std::invalid_argument("ObjectNavEvalOptions: illustrated_episodes must be >= 0");
  if (shard) {
    if (only_episode >= 0)
      throw std::invalid_argument("ObjectNavEvalOptions: a shard and only_episode together");
    shard->Validate();
  }
  loop.Validate();
}

void ObjectNavMethodResult::Add(NavEpisodeRecord e) {
  overall.Add(e);
  by_level[e.level].Add(e);
  AddTimes(time, e.time);
  episodes.push_back(std::move(e));
}

namespace {

// The episodes a run takes: the one of only_episode, a shard's block, or all; with max_steps.
Status SelectEpisodes(const ObjectNavEvalOptions& options, ObjectNavEvalResult& result) {
  std::vector<sim::ObjectNavEpisode>& episodes = result.episodes;
  result.total_episodes = static_cast<int64_t>(episodes.size());
  if (options.only_episode >= 0) {
    if (options.only_episode >= static_cast<int>(episodes.size())) {
      return InvalidArgumentError("episode index " + std::to_string(options.only_episode) +
                                  ": the set has " + std::to_string(episodes.size()) + " episodes");
    }
    episodes = {episodes[options.only_episode]};
  } else if (options.shard) {
    const Shard& shard = options.shard->shard;
    episodes = {episodes.begin() + shard.Begin(result.total_episodes),
                episodes.begin() + shard.End(result.total_episodes)};
  }
  if (options.max_steps > 0) {
    for (sim::ObjectNavEpisode& e : episodes) e.max_steps = options.max_steps;
  }
  return Status::Ok();
}

// The position in the whole list of the first episode run.
int64_t FirstEpisode(const ObjectNavEvalOptions& options, const ObjectNavEvalResult& result) {
  return options.shard && options.only_episode < 0
             ? options.shard->shard.Begin(result.total_episodes)
             : 0;
}

// The "shard" block of a sharded run: the options a merge rebuilds the evaluation's from.
Json ShardJson(const ObjectNavEvalResult& result, const ObjectNavEvalOptions& options) {
  ShardBlock b;
  b.kind = "objectnav";
  b.shard = options.shard->shard;
  b.command = options.shard->command;
  b.total = result.total_episodes;
  b.illustrated_episodes = options.illustrated_episodes;
  b.groups = static_cast<int>(options.methods.size());
  Json methods = Json::array();
  for (const ObjectNavMethod& m : options.methods) methods.push_back(MethodDefinitionJson(m));
  b.options = {
      {"houses", options.houses.string()},
      {"seed", options.seed},
      {"perception", PerceptionName(options.loop.perception)},
      {"levels", options.levels},
      {"annotated_image", options.loop.annotated_image},
      {"dg_cols", options.loop.dg_cols},
      {"dg_rows", options.loop.dg_rows},
      {"methods", methods}};
  return ToJson(b);
}

// Runs method `mi` on the result's episodes; `done` counts the episodes run for the progress bar.
Result<ObjectNavMethodResult> RunMethod(const ObjectNavEvalOptions& options, size_t mi,
                                        const ObjectNavEvalResult& result, const Worlds& worlds,
                                        const ReasonerFactory& factory, size_t& done) {
  const ObjectNavMethod& method = options.methods[mi];
  std::unique_ptr<vlm::Reasoner> reasoner;
  if (method.policy == NavPolicy::kReasoner) {
    EvalMode mode;
    mode.name = method.name;
    mode.rationale = method.rationale;
    mode.refine = method.geometric_layer;
    mode.noise_sigma = method.noise_sigma;
    SPATIALCOT_ASSIGN_OR_RETURN(reasoner, factory(mode));
  }
  ObjectNavMethodResult mr;
  mr.method = method;
  NavLoopOptions loop = options.loop;
  loop.policy = method.policy;
  loop.rationale = method.rationale;
  loop.geometric_layer = method.geometric_layer;
  const int64_t first = FirstEpisode(options, result);
  const size_t total = result.episodes.size() * options.methods.size();
  const auto m0 = std::chrono::steady_clock::now();
  for (size_t ei = 0; ei < result.episodes.size(); ++ei) {
    const sim::ObjectNavEpisode& episode = result.episodes[ei];
    loop.keep_images = mi == 0 && first + static_cast<int64_t>(ei) < options.illustrated_episodes;
    NavEpisodeRecord e = RunObjectNavEpisode(episode, worlds.Get(episode), reasoner.get(), loop);
    e.method = method.Label();
    if (loop.keep_images) {
      e.map_picture = objectnav::DrawEpisodeMap(worlds.Get(episode), e, episode.target_type);
    }
    mr.Add(std::move(e));
    ++done;
    if (options.progress) PrintProgress(done, total, method.Label());
  }
  mr.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - m0).count();
  return mr;
}

}  // namespace

Result<ObjectNavEvalResult> RunObjectNavEval(const ObjectNavEvalOptions& options,
                                             const ReasonerFactory& factory) {
  try {
    options.Validate();
  } catch (const std::invalid_argument& e) {
    return InvalidArgumentError(e.what());
  }
  const std::filesystem::path db_path =
      options.assets.empty() ? sim::DefaultAssetDatabasePath() : options.assets;
  SPATIALCOT_ASSIGN_OR_RETURN(const sim::AssetDatabase assets, sim::AssetDatabase::Read(db_path));
  SPATIALCOT_ASSIGN_OR_RETURN(const sim::HouseFile file, sim::ReadHouseFile(options.houses, assets));
  if (file.houses.empty()) return InvalidArgumentError(options.houses.string() + ": no usable house");
  ObjectNavEvalResult result;
  SPATIALCOT_ASSIGN_OR_RETURN(result.episodes, EvalEpisodes(options, file.houses));
  SPATIALCOT_RETURN_IF_ERROR(SelectEpisodes(options, result));
  Worlds worlds;
  SPATIALCOT_RETURN_IF_ERROR(worlds.Load(options, file.houses, result.episodes));
  const auto t0 = std::chrono::steady_clock::now();
  size_t done = 0;
  for (size_t mi = 0; mi < options.methods.size(); ++mi) {
    SPATIALCOT_ASSIGN_OR_RETURN(ObjectNavMethodResult mr,
                                RunMethod(options, mi, result, worlds, factory, done));
    result.methods.push_back(std::move(mr));
  }
  if (options.progress) std::fprintf(stderr, "\n");
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

Json ToJson(const ObjectNavEvalResult& result, const ObjectNavEvalOptions& options) {
  Json j;
  j["summary"] = result.methods.empty() ? Json::object() : MethodJson(result.methods.front());
  Json methods = Json::array();
  for (const auto& m : result.methods) methods.push_back(MethodJson(m));
  j["methods"] = methods;
  Json episodes = Json::array();
  for (size_t mi = 0; mi < result.methods.size(); ++mi) {
    for (const NavEpisodeRecord& e : result.methods[mi].episodes) {
      episodes.push_back(ToJson(e, mi == 0));
    }
  }
  j["episodes"] = episodes;
  j["houses"] = options.houses.string();
  j["seed"] = options.seed;
  j["perception"] = PerceptionName(options.loop.perception);
  if (options.shard) j["shard"] = ShardJson(result, options);
  j["seconds"] = result.seconds;
  return j;
}

Status WriteShardImages(const ObjectNavEvalResult& result, const ObjectNavEvalOptions& options,
                        const std::filesystem::path& json_path, Json& document) {
  if (!options.shard || result.methods.empty()) return Status::Ok();
  const int64_t first = FirstEpisode(options, result);
  const std::vector<NavEpisodeRecord>& episodes = result.methods.front().episodes;
  for (size_t k = 0; k < episodes.size(); ++k) {
    const int64_t episode = first + static_cast<int64_t>(k);
    const std::string stem = "episode" + std::to_string(episode);
    if (episodes[k].map_picture.width > 0) {
      SPATIALCOT_RETURN_IF_ERROR(
          WriteShardImage(json_path, stem + "_map.png", episodes[k].map_picture,
                          {{"episode", episode}, {"picture", "map"}}, document));
    }
    for (size_t si = 0; si < episodes[k].log.size(); ++si) {
      const ImageRgb8& frame = episodes[k].log[si].frame;
      if (frame.width == 0) continue;
      SPATIALCOT_RETURN_IF_ERROR(WriteShardImage(
          json_path, stem + "_log" + std::to_string(si) + ".png", frame,
          {{"episode", episode}, {"picture", "frame"}, {"log_index", si}}, document));
    }
  }
  return Status::Ok();
}

namespace {

Result<ObjectNavMethod> MethodFromJson(const Json& j) {
  ObjectNavMethod m;
  m.name = j.at("name").get<std::string>();
  const std::string policy = j.at("policy").get<std::string>();
  bool known = false;
  for (const NavPolicy p : {NavPolicy::kReasoner, NavPolicy::kRandomPoint,
                            NavPolicy::kNearestFrontier, NavPolicy::kOracle}) {
    if (NavPolicyName(p) == policy) {
      m.policy = p;
      known = true;
    }
  }
  if (!known) return InvalidArgumentError("the shards' method policy '" + policy + "' is unknown");
  m.rationale = j.at("rationale").get<bool>();
  m.geometric_layer = j.at("geometric_layer").get<bool>();
  m.noise_sigma = j.at("noise_sigma").get<double>();
  return m;
}

Result<ObjectNavEvalOptions> OptionsOfShard(const ShardBlock& b) {
  ObjectNavEvalOptions o;
  try {
    const Json& j = b.options;
    o.houses = j.at("houses").get<std::string>();
    o.seed = j.at("seed").get<uint64_t>();
    o.loop.seed = o.seed;
    Result<Perception> perception = ParsePerception(j.at("perception").get<std::string>());
    if (!perception.ok()) return perception.status().WithContext("the shards' options");
    o.loop.perception = *perception;
    o.levels = j.at("levels").get<std::vector<int>>();
    o.loop.annotated_image = j.at("annotated_image").get<bool>();
    o.loop.dg_cols = j.at("dg_cols").get<int>();
    o.loop.dg_rows = j.at("dg_rows").get<int>();
    for (const Json& m : j.at("methods")) {
      SPATIALCOT_ASSIGN_OR_RETURN(ObjectNavMethod method, MethodFromJson(m));
      o.methods.push_back(std::move(method));
    }
  } catch (const Json::exception& e) {
    return InvalidArgumentError(std::string("the shards' options: ") + e.what());
  }
  if (o.methods.size() != static_cast<size_t>(b.groups))
    return InvalidArgumentError("the shards' options list another number of methods than ran");
  o.illustrated_episodes = b.illustrated_episodes;
  o.progress = false;
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    return InvalidArgumentError(std::string("the shards' options: ") + e.what());
  }
  return o;
}

// Appends the shard's records of method `mi` and its time to `method`.
Status AddShardRecords(const ShardPart& part, size_t mi, ObjectNavMethodResult& method) {
  const std::string name = part.document->path.string();
  try {
    for (const Json& j : part.Records(mi)) {
      Result<NavEpisodeRecord> e = NavEpisodeRecordFromJson(j);
      if (!e.ok()) return e.status().WithContext(name);
      if (e->method != method.method.Label()) {
        return InvalidArgumentError(name + ": record " + e->episode_id + " is of method " +
                                    e->method + ", not " + method.method.Label());
      }
      method.Add(std::move(*e));
    }
    method.seconds += part.document->json.at("methods").at(mi).at("seconds").get<double>();
  } catch (const Json::exception& e) {
    return InvalidArgumentError(name + ": " + e.what());
  }
  return Status::Ok();
}

// Puts the pictures a shard kept back into the merged records of the first method.
Status ReadObjectNavShardImages(const ShardPart& part, ObjectNavEvalResult& result) {
  return ReadShardImages(*part.document, [&](const Json& entry, ImageRgb8 image) -> Status {
    const auto episode = entry.at("episode").get<size_t>();
    const bool map = entry.at("picture") == "map";
    const size_t log = map ? 0 : entry.at("log_index").get<size_t>();
    if (result.methods.empty() || episode >= result.methods.front().episodes.size() ||
        (!map && log >= result.methods.front().episodes[episode].log.size())) {
      return InvalidArgumentError(part.document->path.string() + ": image " + entry.dump() +
                                  " names no step of the merged episodes");
    }
    NavEpisodeRecord& e = result.methods.front().episodes[episode];
    (map ? e.map_picture : e.log[log].frame) = std::move(image);
    return Status::Ok();
  });
}

}  // namespace

Result<MergedObjectNavEval> MergeObjectNavShards(const std::vector<ShardDocument>& shards,
                                                 bool read_images) {
  SPATIALCOT_ASSIGN_OR_RETURN(const std::vector<ShardPart> parts, OrderShards(shards, "objectnav"));
  MergedObjectNavEval merged;
  SPATIALCOT_ASSIGN_OR_RETURN(merged.options, OptionsOfShard(parts.front().block));
  merged.command = parts.front().block.command;
  merged.result.total_episodes = parts.front().block.total;
  for (size_t mi = 0; mi < merged.options.methods.size(); ++mi) {
    ObjectNavMethodResult method;
    method.method = merged.options.methods[mi];
    for (const ShardPart& part : parts) {
      SPATIALCOT_RETURN_IF_ERROR(AddShardRecords(part, mi, method));
    }
    merged.result.methods.push_back(std::move(method));
  }
  for (const ShardPart& part : parts) {
    const Json seconds = part.document->json.value("seconds", Json(0.0));
    merged.result.seconds += seconds.is_number() ? seconds.get<double>() : 0.0;
    if (read_images) SPATIALCOT_RETURN_IF_ERROR(ReadObjectNavShardImages(part, merged.result));
  }
  return merged;
}

}  // namespace spatialcot::planner
