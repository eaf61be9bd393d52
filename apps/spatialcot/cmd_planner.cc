// `spatialcot eval tabletop` and `spatialcot run tabletop`: the closed SpatialCoT loop.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "command.h"
#include "reasoner_flags.h"
#include "spatialcot/core/io.h"
#include "spatialcot/planner/eval.h"
#include "spatialcot/planner/perception.h"
#include "spatialcot/planner/tabletop_loop.h"
#include "spatialcot/sim/generator.h"
#include "spatialcot/vlm/heuristic.h"
#include "spatialcot/vlm/noise.h"
#include "spatialcot/vlm/openai.h"
#include "spatialcot/vlm/parse.h"
#include "spatialcot/vlm/replay.h"

namespace spatialcot::apps {
namespace {

struct EvalFlags {
  int episodes = 10;
  uint64_t seed = 0;
  std::string levels = "1,2,3,4";
  double noise = 0.0;
  std::string refine = "on";
  std::string rationale = "on";
  bool ablation = false;
  std::string noise_levels = "0,0.02,0.05,0.1";
  std::string json_out;
  std::string report_out;
  int illustrate = 1;
  std::string perception = "labels";
  double clearance_m = 0.02;
  bool no_progress = false;
  std::optional<uint64_t> paraphrase_seed;
  bool logs = true;
  std::string shard;
  ReasonerFlags reasoner;
};

void RegisterPlannerCommands(CLI::App& app) {
  // eval tabletop
  CLI::App* eval = app.add_subcommand("eval", "Closed-loop evaluation");
  eval->require_subcommand(1);
  auto ef = std::make_shared<EvalFlags>();
  CLI::App* et = eval->add_subcommand("tabletop",
                                      "Tabletop rearrangement episodes at the paper's levels: "
                                      "collision rate, success rate, by level");
  et->add_option("--episodes", ef->episodes, "Episodes per level")->check(CLI::PositiveNumber);
  et->add_option("--seed", ef->seed, "Seed of the task generator (same seed, same tasks)");
  et->add_option("--levels", ef->levels, "Comma-separated levels, 1-4");
  et->add_option("--noise", ef->noise,
                 "Gaussian noise sigma on the reasoner's coordinates (normalized)")
      ->check(CLI::Range(0.0, 1.0));
  et->add_option("--refine", ef->refine, "The geometric layer: on (ours) or off")
      ->check(CLI::IsMember({"on", "off"}));
  et->add_option("--rationale", ef->rationale, "Thought + Action (on) or the action alone (off)")
      ->check(CLI::IsMember({"on", "off"}));
  et->add_flag(
      "--ablation", ef->ablation,
      "Run the paper's rows: direct, rationale, refine, each at every --noise-levels sigma");
  et->add_option("--noise-levels", ef->noise_levels, "Sigmas for --ablation");
  et->add_option("--json", ef->json_out, "Summary and per-episode records")->required();
  et->add_option("--report", ef->report_out, "Markdown report with PNG figures beside it");
  et->add_option("--illustrate", ef->illustrate,
                 "Episodes per level drawn step by step in the report");
  et->add_option("--perception", ef->perception, "labels (sensor instance labels) or geometric")
      ->check(CLI::IsMember(planner::PerceptionNames()));
  et->add_option("--clearance", ef->clearance_m, "Clearance kept by the refiner, metres");
  et->add_flag("--no-progress", ef->no_progress, "No progress bar");
  et->add_option("--paraphrase", ef->paraphrase_seed,
                 "Rewrite every instruction as a paraphrase chosen by this seed "
                 "(vlm::ParaphraseInstruction); goals unchanged");
  et->add_option("--shard", ef->shard,
                 "Run only shard i of n (0-based: a contiguous block of the tasks, every mode); "
                 "`eval merge` joins the shards' --json");
  ef->reasoner.Add(et);
  et->callback([ef, et] {
    planner::EvalOptions o;
    o.episodes_per_level = ef->episodes;
    o.seed = ef->seed;
    o.levels.clear();
    for (double l : ParseDoubles(ef->levels, "--levels")) o.levels.push_back(static_cast<int>(l));
    if (ef->ablation) {
      o.modes = planner::AblationModes(ParseDoubles(ef->noise_levels, "--noise-levels"));
    } else {
      const bool refine = OnOff(ef->refine), rationale = OnOff(ef->rationale);
      const std::string name = refine ? "refine" : (rationale ? "rationale" : "direct");
      o.modes = {planner::EvalMode{name, rationale, refine, ef->noise}};
    }
    o.perception = ValueOrFail(planner::ParsePerception(ef->perception));
    o.clearance_m = ef->clearance_m;
    o.progress = !ef->no_progress;
    o.paraphrase = ef->paraphrase_seed.has_value();
    o.paraphrase_seed = ef->paraphrase_seed.value_or(0);
    o.illustrated_episodes = ef->report_out.empty() ? 0 : ef->illustrate;
    o.shard = ShardOf(ef->shard, *et);
    try {
      o.Validate();
    } catch (const std::invalid_argument& e) {
      Fail(InvalidArgumentError(e.what()), 2);
    }
    const Result<planner::EvalResult> result = planner::RunTabletopEval(o, ef->reasoner.Factory());
    OkOrFail(result.status());
    EnsureParentFolder(ef->json_out);
    Json document = planner::ToJson(*result, o, ef->logs);
    OkOrFail(planner::WriteShardImages(*result, o, ef->json_out, document));
    OkOrFail(WriteJsonFile(ef->json_out, document));
    if (!ef->report_out.empty()) {
      EnsureParentFolder(ef->report_out);
      OkOrFail(planner::WriteReport(*result, o, ef->report_out, InvocationLine()));
    }
    for (const auto& m : result->modes) {
      std::printf(
          "%-24s CR %5.1f %%  SR %5.1f %%  SR said done %5.1f %%  invalid %4.1f %%  (%d episodes, "
          "%.2f episodes/s)\n",
          m.mode.Label().c_str(), 100 * m.overall.collision_rate(), 100 * m.overall.success_rate(),
          100 * m.overall.success_rate_with_done(), 100 * m.overall.invalid_action_rate(),
          m.overall.episodes, m.seconds > 0 ? m.overall.episodes / m.seconds : 0.0);
    }
  });

  // run tabletop TASK.json
  CLI::App* run = app.add_subcommand("run", "Run one episode and write its step log");
  run->require_subcommand(1);
  auto rf = std::make_shared<EvalFlags>();
  auto task_path = std::make_shared<std::string>();
  auto frames = std::make_shared<std::string>();
  CLI::App* rt = run->add_subcommand(
      "tabletop", "One tabletop episode on a task file (from `tabletop generate`)");
  rt->add_option("TASK", *task_path, "Task JSON")->required();
  rt->add_option("--refine", rf->refine, "on|off")->check(CLI::IsMember({"on", "off"}));
  rt->add_option("--rationale", rf->rationale, "on|off")->check(CLI::IsMember({"on", "off"}));
  rt->add_option("--noise", rf->noise, "Noise sigma")->check(CLI::Range(0.0, 1.0));
  rt->add_option("--perception", rf->perception, "labels|geometric")
      ->check(CLI::IsMember(planner::PerceptionNames()));
  rt->add_option("--json", rf->json_out, "Episode record with the step log")->required();
  rt->add_option("--frames", *frames, "Folder for one PNG per step (observation with overlays)");
  rf->reasoner.Add(rt);
  rt->callback([rf, task_path, frames] {
    const Json j = ValueOrFail(ReadJsonFile(*task_path), 2);
    const TabletopTask task = ValueOrFail(TaskFromJson(j), 2);
    const planner::EvalMode mode{"run", OnOff(rf->rationale), OnOff(rf->refine), rf->noise};
    std::unique_ptr<vlm::Reasoner> reasoner = ValueOrFail(rf->reasoner.Factory()(mode));
    planner::LoopOptions lo;
    lo.refine = mode.refine;
    lo.rationale = mode.rationale;
    lo.perception = ValueOrFail(planner::ParsePerception(rf->perception));
    lo.keep_images = !frames->empty();
    const planner::EpisodeRecord e = planner::RunTabletopEpisode(task, *reasoner, lo);
    if (!frames->empty()) {
      std::error_code ec;
      std::filesystem::create_directories(*frames, ec);
      if (ec) Fail(IoError("cannot create " + *frames + ": " + ec.message()));
      for (const auto& s : e.log) {
        if (s.overlay.width == 0) continue;
        char name[64];
        std::snprintf(name, sizeof(name), "step_%02d.png", s.step);
        OkOrFail(WritePng(std::filesystem::path(*frames) / name, s.overlay));
      }
    }
    EnsureParentFolder(rf->json_out);
    OkOrFail(WriteJsonFile(rf->json_out, planner::ToJson(e)));
    for (const auto& s : e.log) {
      std::printf("step %d: %s -> %s%s\n", s.step, s.parsed_action.c_str(), s.result.c_str(),
                  s.refinement.empty() || s.refinement == "off"
                      ? ""
                      : ("  [" + s.refinement + "]").c_str());
    }
    std::printf("%s: %s (%d moves, %d steps%s)\n", e.success ? "success" : "failure",
                e.message.c_str(), e.moves, e.steps,
                e.said_done ? ", the reasoner said done" : ", the reasoner did not say done");
    if (!e.success) throw CommandFailed{1};
  });
}

}  // namespace

SPATIALCOT_REGISTER_COMMANDS(60, RegisterPlannerCommands);

}  // namespace spatialcot::apps
