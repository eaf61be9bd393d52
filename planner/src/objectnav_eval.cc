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
  return Json{{"episodes", r.episodes},
              {"successes", r.successes},
              {"success_rate", r.success_rate()},
              {"spl", r.spl()},
              {"distance_gain", std::isfinite(dg) ? Json(dg) : Json(nullptr)},
              {"collisions", r.collisions},
              {"snapped_subgoals", r.snapped_subgoals},
              {"steps", r.steps},
              {"reasoner_errors", r.reasoner_errors}};
}

Json MethodJson(const ObjectNavMethodResult& m) {
  Json j = RatesJson(m.overall);
  Json by_level = Json::object();
  for (const auto& [level, rates] : m.by_level) by_level[std::to_string(level)] = RatesJson(rates);
  j["by_level"] = by_level;
  j["method"] = {{"name", m.method.name},
                 {"label", m.method.Label()},
                 {"policy", NavPolicyName(m.method.policy)},
                 {"rationale", m.method.rationale},
                 {"geometric_layer", m.method.geometric_layer},
                 {"noise_sigma", m.method.noise_sigma}};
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

void NavRates::Add(const NavEpisodeRecord& e) {
  ++episodes;
  successes += e.success ? 1 : 0;
  spl_sum += e.spl;
  if (std::isfinite(e.distance_gain_m)) {
    dg_sum += e.distance_gain_m;
    ++dg_episodes;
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
  loop.Validate();
}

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
  if (options.only_episode >= 0) {
    if (options.only_episode >= static_cast<int>(result.episodes.size())) {
      return InvalidArgumentError("episode index " + std::to_string(options.only_episode) +
                                  ": the set has " + std::to_string(result.episodes.size()) +
                                  " episodes");
    }
    result.episodes = {result.episodes[options.only_episode]};
  }
  if (options.max_steps > 0) {
    for (sim::ObjectNavEpisode& e : result.episodes) e.max_steps = options.max_steps;
  }
  Worlds worlds;
  SPATIALCOT_RETURN_IF_ERROR(worlds.Load(options, file.houses, result.episodes));
  const auto t0 = std::chrono::steady_clock::now();
  const size_t total = result.episodes.size() * options.methods.size();
  size_t done = 0;
  for (size_t mi = 0; mi < options.methods.size(); ++mi) {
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
    const auto m0 = std::chrono::steady_clock::now();
    for (size_t ei = 0; ei < result.episodes.size(); ++ei) {
      const sim::ObjectNavEpisode& episode = result.episodes[ei];
      loop.keep_images = mi == 0 && static_cast<int>(ei) < options.illustrated_episodes;
      NavEpisodeRecord e = RunObjectNavEpisode(episode, worlds.Get(episode), reasoner.get(), loop);
      e.method = method.Label();
      if (loop.keep_images) {
        e.map_picture = objectnav::DrawEpisodeMap(worlds.Get(episode), e, episode.target_type);
      }
      mr.overall.Add(e);
      mr.by_level[episode.level].Add(e);
      AddTimes(mr.time, e.time);
      mr.episodes.push_back(std::move(e));
      ++done;
      if (options.progress) PrintProgress(done, total, method.Label());
    }
    mr.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - m0).count();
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
  j["perception"] = options.loop.perception == Perception::kLabels ? "labels" : "geometric";
  j["seconds"] = result.seconds;
  return j;
}

}  // namespace spatialcot::planner
