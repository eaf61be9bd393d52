#include "spatialcot/planner/eval.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "report_util.h"
#include "spatialcot/core/random.h"
#include "spatialcot/planner/charts.h"
#include "spatialcot/sim/generator.h"
#include "spatialcot/vlm/instruction.h"

namespace spatialcot::planner {
namespace {

std::string Percent(double rate) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f", 100.0 * rate);
  return buf;
}

std::string Sigma(double s) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", s);
  return buf;
}

Json RatesJson(const Rates& r) {
  return Json{{"episodes", r.episodes},
              {"collision_rate", r.collision_rate()},
              {"success_rate", r.success_rate()},
              {"invalid_action_rate", r.invalid_action_rate()},
              {"successes", r.successes},
              {"collisions", r.collisions},
              {"success_rate_with_done", r.success_rate_with_done()},
              {"successes_with_done", r.successes_with_done}};
}

Json ModeJson(const EvalMode& mode) {
  return Json{{"name", mode.name},
              {"label", mode.Label()},
              {"rationale", mode.rationale},
              {"refine", mode.refine},
              {"noise_sigma", mode.noise_sigma}};
}

Json ModeSummaryJson(const ModeResult& m) {
  Json j = RatesJson(m.overall);
  Json by_level = Json::object();
  for (const auto& [level, rates] : m.by_level) by_level[std::to_string(level)] = RatesJson(rates);
  j["by_level"] = by_level;
  j["mode"] = ModeJson(m.mode);
  j["seconds"] = m.seconds;
  j["episodes_per_second"] = m.seconds > 0 ? m.overall.episodes / m.seconds : 0.0;
  return j;
}

Json ConfigJson(const EvalOptions& options) {
  Json config = {{"episodes_per_level", options.episodes_per_level},
                 {"seed", options.seed},
                 {"levels", options.levels},
                 {"perception", PerceptionName(options.perception)},
                 {"clearance_m", options.clearance_m},
                 {"paraphrase", options.paraphrase}};
  if (options.paraphrase) config["paraphrase_seed"] = options.paraphrase_seed;
  return config;
}

// The "shard" block of a sharded run: the options a merge rebuilds the evaluation's from.
Json ShardJson(const EvalOptions& options) {
  ShardBlock b;
  b.kind = "tabletop";
  b.shard = options.shard->shard;
  b.command = options.shard->command;
  b.total = static_cast<int64_t>(options.levels.size()) * options.episodes_per_level;
  b.illustrated_episodes = options.illustrated_episodes;
  b.groups = static_cast<int>(options.modes.size());
  Json modes = Json::array();
  for (const EvalMode& m : options.modes) modes.push_back(ModeJson(m));
  b.options = {{"config", ConfigJson(options)}, {"modes", modes}};
  return ToJson(b);
}

// Which tasks keep their step images: the first `illustrated` of each level of the whole list
// (a shard keeps those one process keeps).
std::vector<bool> IllustratedTasks(const std::vector<TabletopTask>& tasks, int illustrated) {
  std::map<int, int> seen;
  std::vector<bool> keep;
  for (const TabletopTask& t : tasks) keep.push_back(seen[t.level]++ < illustrated);
  return keep;
}

}  // namespace

std::string EvalMode::Label() const {
  std::string label = name;
  if (noise_sigma > 0.0) label += " sigma=" + Sigma(noise_sigma);
  return label;
}

std::vector<EvalMode> AblationModes(const std::vector<double>& noise_sigmas) {
  std::vector<EvalMode> modes;
  for (const double sigma : noise_sigmas) {
    modes.push_back({"direct", false, false, sigma});
    modes.push_back({"rationale", true, false, sigma});
    modes.push_back({"refine", true, true, sigma});
  }
  return modes;
}

void Rates::Add(const EpisodeRecord& e) {
  ++episodes;
  successes += e.success ? 1 : 0;
  successes_with_done += e.success_with_done() ? 1 : 0;
  collisions += e.collided ? 1 : 0;
  actions += e.moves + e.invalid_actions + (e.collided ? 1 : 0);
  invalid_actions += e.invalid_actions;
}

void ModeResult::Add(EpisodeRecord e) {
  overall.Add(e);
  by_level[e.level].Add(e);
  episodes.push_back(std::move(e));
}

void EvalOptions::Validate() const {
  if (episodes_per_level < 1)
    throw std::invalid_argument("EvalOptions: episodes_per_level must be >= 1");
  if (levels.empty()) throw std::invalid_argument("EvalOptions: at least one level");
  for (int l : levels) {
    if (l < 1 || l > 4)
      throw std::invalid_argument("EvalOptions: levels are 1..4, got " + std::to_string(l));
  }
  if (modes.empty()) throw std::invalid_argument("EvalOptions: at least one mode");
  for (const auto& m : modes) {
    if (!(m.noise_sigma >= 0.0) || m.noise_sigma > 1.0) {
      throw std::invalid_argument("EvalOptions: noise sigma must be in [0, 1]");
    }
  }
  if (shard) shard->Validate();
}

void EvalShard::Validate() const {
  if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count) {
    throw std::invalid_argument("EvalShard: shard " + shard.ToString() +
                                " is not one of 0..n-1 of n >= 1");
  }
}

Result<std::vector<TabletopTask>> EvalTasks(const EvalOptions& options) {
  options.Validate();
  std::vector<TabletopTask> tasks;
  const RandomGenerator base(options.seed);
  for (const int level : options.levels) {
    for (int i = 0; i < options.episodes_per_level; ++i) {
      sim::GeneratorOptions g;
      g.level = level;
      g.seed =
          base.Fork(static_cast<uint64_t>(level) * 1000003ULL + static_cast<uint64_t>(i)).NextU64();
      auto task = sim::GenerateTask(g);
      if (!task.ok())
        return task.status().WithContext("level " + std::to_string(level) + " episode " +
                                         std::to_string(i));
      if (options.paraphrase) {
        Result<std::string> said =
            vlm::ParaphraseInstruction(task->instruction, options.paraphrase_seed ^ task->seed);
        if (!said.ok()) return said.status().WithContext("paraphrasing " + task->id);
        task->instruction = std::move(*said);
      }
      tasks.push_back(std::move(*task));
    }
  }
  return tasks;
}

Result<EvalResult> RunTabletopEval(const EvalOptions& options, const ReasonerFactory& factory) {
  SPATIALCOT_ASSIGN_OR_RETURN(std::vector<TabletopTask> tasks, EvalTasks(options));
  std::vector<bool> illustrated = IllustratedTasks(tasks, options.illustrated_episodes);
  if (options.shard) {
    const Shard& shard = options.shard->shard;
    const auto total = static_cast<int64_t>(tasks.size());
    tasks = {tasks.begin() + shard.Begin(total), tasks.begin() + shard.End(total)};
    illustrated = {illustrated.begin() + shard.Begin(total),
                   illustrated.begin() + shard.End(total)};
  }
  EvalResult result;
  const auto t0 = std::chrono::steady_clock::now();
  const size_t total = tasks.size() * options.modes.size();
  size_t done = 0;
  for (const EvalMode& mode : options.modes) {
    SPATIALCOT_ASSIGN_OR_RETURN(std::unique_ptr<vlm::Reasoner> reasoner, factory(mode));
    ModeResult mr;
    mr.mode = mode;
    LoopOptions loop;
    loop.refine = mode.refine;
    loop.rationale = mode.rationale;
    loop.perception = options.perception;
    loop.clearance_m = options.clearance_m;
    const auto m0 = std::chrono::steady_clock::now();
    for (size_t i = 0; i < tasks.size(); ++i) {
      loop.keep_images = illustrated[i];
      mr.Add(RunTabletopEpisode(tasks[i], *reasoner, loop));
      ++done;
      if (options.progress) PrintProgress(done, total, mode.Label());
    }
    mr.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - m0).count();
    result.modes.push_back(std::move(mr));
  }
  if (options.progress) std::fprintf(stderr, "\n");
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

Json ToJson(const EvalResult& result, const EvalOptions& options, bool with_logs) {
  Json j;
  if (!result.modes.empty()) j["summary"] = ModeSummaryJson(result.modes.front());
  Json modes = Json::array();
  for (const auto& m : result.modes) modes.push_back(ModeSummaryJson(m));
  j["modes"] = modes;
  Json episodes = Json::array();
  for (const auto& m : result.modes) {
    for (const auto& e : m.episodes) {
      Json ej = ToJson(e, with_logs);
      ej["mode"] = m.mode.Label();
      episodes.push_back(ej);
    }
  }
  j["episodes"] = episodes;
  j["config"] = ConfigJson(options);
  if (options.shard) j["shard"] = ShardJson(options);
  j["seconds"] = result.seconds;
  return j;
}

Status WriteShardImages(const EvalResult& result, const EvalOptions& options,
                        const std::filesystem::path& json_path, Json& document) {
  if (!options.shard) return Status::Ok();
  const int64_t first = options.shard->shard.Begin(static_cast<int64_t>(options.levels.size()) *
                                                   options.episodes_per_level);
  for (size_t mi = 0; mi < result.modes.size(); ++mi) {
    const std::vector<EpisodeRecord>& episodes = result.modes[mi].episodes;
    for (size_t k = 0; k < episodes.size(); ++k) {
      const int64_t episode = first + static_cast<int64_t>(k);
      for (size_t si = 0; si < episodes[k].log.size(); ++si) {
        const ImageRgb8& overlay = episodes[k].log[si].overlay;
        if (overlay.width == 0) continue;
        const std::string name = "mode" + std::to_string(mi) + "_episode" +
                                 std::to_string(episode) + "_log" + std::to_string(si) + ".png";
        SPATIALCOT_RETURN_IF_ERROR(
            WriteShardImage(json_path, name, overlay,
                            {{"mode", mi}, {"episode", episode}, {"log_index", si}}, document));
      }
    }
  }
  return Status::Ok();
}

namespace {

Result<EvalOptions> OptionsOfShard(const ShardBlock& b) {
  EvalOptions o;
  try {
    const Json& c = b.options.at("config");
    o.episodes_per_level = c.at("episodes_per_level").get<int>();
    o.seed = c.at("seed").get<uint64_t>();
    o.levels = c.at("levels").get<std::vector<int>>();
    Result<Perception> perception = ParsePerception(c.at("perception").get<std::string>());
    if (!perception.ok()) return perception.status().WithContext("the shards' options");
    o.perception = *perception;
    o.clearance_m = c.at("clearance_m").get<double>();
    o.paraphrase = c.at("paraphrase").get<bool>();
    if (o.paraphrase) o.paraphrase_seed = c.at("paraphrase_seed").get<uint64_t>();
    o.modes.clear();
    for (const Json& m : b.options.at("modes")) {
      o.modes.push_back({m.at("name").get<std::string>(), m.at("rationale").get<bool>(),
                         m.at("refine").get<bool>(), m.at("noise_sigma").get<double>()});
    }
  } catch (const Json::exception& e) {
    return InvalidArgumentError(std::string("the shards' options: ") + e.what());
  }
  if (o.modes.size() != static_cast<size_t>(b.groups))
    return InvalidArgumentError("the shards' options list another number of modes than they ran");
  o.illustrated_episodes = b.illustrated_episodes;
  o.progress = false;
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    return InvalidArgumentError(std::string("the shards' options: ") + e.what());
  }
  return o;
}

// Appends the shard's records of mode `mi` and its time to `mode`.
Status AddShardRecords(const ShardPart& part, size_t mi, ModeResult& mode) {
  const std::string name = part.document->path.string();
  try {
    for (const Json& j : part.Records(mi)) {
      Result<EpisodeRecord> e = EpisodeRecordFromJson(j);
      if (!e.ok()) return e.status().WithContext(name);
      if (j.at("mode") != mode.mode.Label()) {
        return InvalidArgumentError(name + ": record " + e->task_id + " is of mode " +
                                    j.at("mode").dump() + ", not " + mode.mode.Label());
      }
      mode.Add(std::move(*e));
    }
    mode.seconds += part.document->json.at("modes").at(mi).at("seconds").get<double>();
  } catch (const Json::exception& e) {
    return InvalidArgumentError(name + ": " + e.what());
  }
  return Status::Ok();
}

// Puts the step images a shard kept back into the merged records.
Status ReadTabletopShardImages(const ShardPart& part, EvalResult& result) {
  return ReadShardImages(*part.document, [&](const Json& entry, ImageRgb8 image) -> Status {
    const auto mi = entry.at("mode").get<size_t>();
    const auto episode = entry.at("episode").get<size_t>();
    const auto log = entry.at("log_index").get<size_t>();
    if (mi >= result.modes.size() || episode >= result.modes[mi].episodes.size() ||
        log >= result.modes[mi].episodes[episode].log.size()) {
      return InvalidArgumentError(part.document->path.string() + ": image " + entry.dump() +
                                  " names no step of the merged episodes");
    }
    result.modes[mi].episodes[episode].log[log].overlay = std::move(image);
    return Status::Ok();
  });
}

}  // namespace

Result<MergedTabletopEval> MergeTabletopShards(const std::vector<ShardDocument>& shards,
                                               bool read_images) {
  SPATIALCOT_ASSIGN_OR_RETURN(const std::vector<ShardPart> parts, OrderShards(shards, "tabletop"));
  MergedTabletopEval merged;
  SPATIALCOT_ASSIGN_OR_RETURN(merged.options, OptionsOfShard(parts.front().block));
  merged.command = parts.front().block.command;
  for (size_t mi = 0; mi < merged.options.modes.size(); ++mi) {
    ModeResult mode;
    mode.mode = merged.options.modes[mi];
    for (const ShardPart& part : parts) SPATIALCOT_RETURN_IF_ERROR(AddShardRecords(part, mi, mode));
    merged.result.modes.push_back(std::move(mode));
  }
  for (const ShardPart& part : parts) {
    const Json seconds = part.document->json.value("seconds", Json(0.0));
    merged.result.seconds += seconds.is_number() ? seconds.get<double>() : 0.0;
    if (read_images) SPATIALCOT_RETURN_IF_ERROR(ReadTabletopShardImages(part, merged.result));
    const Json& records = part.document->json.at("episodes");
    if (!records.empty()) merged.with_logs = records.front().contains("log");
  }
  return merged;
}

Status WriteReport(const EvalResult& result, const EvalOptions& options,
                   const std::filesystem::path& report_md, const std::string& command) {
  const std::filesystem::path dir = report_md.has_parent_path() ? report_md.parent_path() : ".";
  const std::string stem = report_md.stem().string();
  std::ostringstream md;
  md << "# SpatialCoT tabletop evaluation\n\n";
  md << "Command: `" << command << "`\n\n";
  md << options.episodes_per_level << " episodes per level, levels";
  for (int l : options.levels) md << " " << l;
  md << ", seed " << options.seed << ", perception "
     << (options.perception == Perception::kLabels
             ? "labels (instance segmentation from the sensor's labels)"
             : "geometric (segmentation from geometry; the sensor's labels only name each "
               "segment's category; targets checked against the raw cloud)")
     << ", clearance " << options.clearance_m << " m"
     << (options.paraphrase
             ? ", instructions paraphrased (seed " + std::to_string(options.paraphrase_seed) + ")"
             : std::string())
     << ". The same tasks run in every mode.\n\n";
  md << "Collision rate (CR) and success rate (SR) in %, as in the paper's Table 1 (manipulation) "
        "and Table 2 (levels).\n\n";
  md << "| mode | noise sigma | CR | SR | SR (said done) |";
  for (int l : options.levels) md << " CR L" << l << " | SR L" << l << " |";
  md << " invalid actions | episodes/s |\n|---|---|---|---|---|";
  for (size_t i = 0; i < options.levels.size(); ++i) md << "---|---|";
  md << "---|---|\n";
  for (const auto& m : result.modes) {
    md << "| " << m.mode.name << " | " << Sigma(m.mode.noise_sigma) << " | "
       << Percent(m.overall.collision_rate()) << " | " << Percent(m.overall.success_rate()) << " | "
       << Percent(m.overall.success_rate_with_done()) << " |";
    for (int l : options.levels) {
      const auto it = m.by_level.find(l);
      const Rates r = it == m.by_level.end() ? Rates{} : it->second;
      md << " " << Percent(r.collision_rate()) << " | " << Percent(r.success_rate()) << " |";
    }
    char eps[32];
    std::snprintf(eps, sizeof(eps), "%.2f", m.seconds > 0 ? m.overall.episodes / m.seconds : 0.0);
    md << " " << Percent(m.overall.invalid_action_rate()) << " | " << eps << " |\n";
  }
  md << "\nModes: *direct* = the reasoner's action without rationale, executed as given; "
        "*rationale* = "
        "\"Thought: ... Action: ...\", executed as given; *refine* = with rationale, the proposal "
        "refined by the "
        "geometric layer (placement refinement under non-collision, table bounds and the proposed "
        "relations, "
        "sequencing, validation) before it is executed. The paper's best (SpatialCoT): CR 15.68 %, "
        "SR 82.57 %, "
        "level 4 SR 45 %.\n\n";
  md << "SR counts an episode whose goal predicates (read by the world only) hold at its end, "
        "whatever ended it; SR (said done) also needs the reasoner to have answered done, as the "
        "paper reads success.\n\n";

  // Figures.
  std::set<double> sigmas;
  std::set<std::string> names;
  for (const auto& m : result.modes) {
    sigmas.insert(m.mode.noise_sigma);
    names.insert(m.mode.name);
  }
  std::vector<std::string> figures;
  for (const std::string metric : {"success", "collision"}) {
    for (const std::string& name : names) {
      BarChart chart;
      chart.title = (metric == "success" ? "Success rate" : "Collision rate") +
                    std::string(" by level and noise: ") + name;
      chart.y_label = metric == "success" ? "success rate" : "collision rate";
      for (int l : options.levels) chart.groups.push_back("level " + std::to_string(l));
      chart.groups.push_back("all");
      for (const double s : sigmas) {
        const ModeResult* mr = nullptr;
        for (const auto& m : result.modes) {
          if (m.mode.name == name && m.mode.noise_sigma == s) mr = &m;
        }
        if (mr == nullptr) continue;
        chart.series.push_back("sigma " + Sigma(s));
        std::vector<double> row;
        for (int l : options.levels) {
          const auto it = mr->by_level.find(l);
          const Rates r = it == mr->by_level.end() ? Rates{} : it->second;
          row.push_back(metric == "success" ? r.success_rate() : r.collision_rate());
        }
        row.push_back(metric == "success" ? mr->overall.success_rate()
                                          : mr->overall.collision_rate());
        chart.values.push_back(row);
      }
      const std::string file = stem + "_" + metric + "_" + name + ".png";
      SPATIALCOT_RETURN_IF_ERROR(WritePng(dir / file, RenderBarChart(chart)));
      figures.push_back(file);
    }
  }
  md << "## Figures\n\n";
  for (const auto& f : figures) md << "![" << f << "](" << f << ")\n\n";

  // Episodes drawn step by step (the first mode that kept images, preferring refine).
  md << "## Episodes step by step\n\nRed: the reasoner's proposed move; green: the move after "
        "refinement "
        "(what was executed).\n\n";
  int drawn = 0;
  for (const auto& m : result.modes) {
    for (const auto& e : m.episodes) {
      std::vector<ImageRgb8> frames;
      for (const auto& s : e.log) {
        if (s.overlay.width > 0) frames.push_back(s.overlay);
      }
      if (frames.empty()) continue;
      if (frames.size() > 8) frames.resize(8);
      const std::string file = stem + "_episode_" + std::to_string(drawn) + ".png";
      SPATIALCOT_RETURN_IF_ERROR(WritePng(dir / file, TileImages(frames, 4)));
      md << "**" << m.mode.Label() << ", level " << e.level << " (" << e.family << "): \""
         << e.instruction << "\"** — "
         << (e.success ? "success" : (e.collided ? "collision" : "failure")) << ", " << e.moves
         << " moves. " << e.message << "\n\n![" << file << "](" << file << ")\n\n";
      ++drawn;
    }
  }
  if (drawn == 0) md << "(no episode images were kept)\n";
  return WriteFileAtomic(report_md, md.str());
}

}  // namespace spatialcot::planner
