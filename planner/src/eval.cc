#include "spatialcot/planner/eval.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "spatialcot/core/random.h"
#include "report_util.h"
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

Json ModeSummaryJson(const ModeResult& m) {
  Json j = RatesJson(m.overall);
  Json by_level = Json::object();
  for (const auto& [level, rates] : m.by_level) by_level[std::to_string(level)] = RatesJson(rates);
  j["by_level"] = by_level;
  j["mode"] = {{"name", m.mode.name},
               {"label", m.mode.Label()},
               {"rationale", m.mode.rationale},
               {"refine", m.mode.refine},
               {"noise_sigma", m.mode.noise_sigma}};
  j["seconds"] = m.seconds;
  j["episodes_per_second"] = m.seconds > 0 ? m.overall.episodes / m.seconds : 0.0;
  return j;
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
  SPATIALCOT_ASSIGN_OR_RETURN(const std::vector<TabletopTask> tasks, EvalTasks(options));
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
    std::map<int, int> illustrated;
    const auto m0 = std::chrono::steady_clock::now();
    for (const TabletopTask& task : tasks) {
      loop.keep_images = illustrated[task.level] < options.illustrated_episodes;
      EpisodeRecord e = RunTabletopEpisode(task, *reasoner, loop);
      if (loop.keep_images) ++illustrated[task.level];
      mr.overall.Add(e);
      mr.by_level[task.level].Add(e);
      mr.episodes.push_back(std::move(e));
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
  j["config"] = {{"episodes_per_level", options.episodes_per_level},
                 {"seed", options.seed},
                 {"levels", options.levels},
                 {"perception", options.perception == Perception::kLabels ? "labels" : "geometric"},
                 {"clearance_m", options.clearance_m},
                 {"paraphrase", options.paraphrase}};
  if (options.paraphrase) j["config"]["paraphrase_seed"] = options.paraphrase_seed;
  j["seconds"] = result.seconds;
  return j;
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
