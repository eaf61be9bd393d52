// `spatialcot eval objectnav` and `spatialcot run objectnav`: the object-goal navigation loop
// in the house world; `spatialcot eval merge`: the shards of either evaluation joined. Registered
// after cmd_planner.cc, whose `eval` and `run` it extends.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "command.h"
#include "reasoner_flags.h"
#include "spatialcot/core/io.h"
#include "spatialcot/planner/objectnav_eval.h"
#include "spatialcot/planner/objectnav_loop.h"
#include "spatialcot/planner/perception.h"
#include "spatialcot/sim/house.h"
#include "spatialcot/sim/house_episodes.h"

namespace spatialcot::apps {
namespace {

constexpr int kBadInput = 2;

struct NavFlags {
  std::string houses;
  std::string assets;
  std::string episodes_file;
  int episodes = 8;
  uint64_t seed = 0;
  std::string levels = "1,2,3,4";
  std::string baselines = "direct,no-layer,random,frontier,oracle";
  double noise = 0.0;
  std::string perception = "labels";
  std::string image = "annotated";
  std::string json_out;
  std::string report_out;
  int illustrate = 2;
  bool no_progress = false;
  double odometry_sigma_m = 0.0;
  double odometry_sigma_deg = 0.0;
  int max_steps = 0;
  std::string shard;
  ReasonerFlags reasoner;

  void AddCommon(CLI::App* cmd) {
    cmd->add_option("--houses", houses, "ProcTHOR houses (.jsonl / .jsonl.gz)")->required();
    cmd->add_option("--assets", assets, "asset-database.json (default: the repository's)");
    cmd->add_option("--perception", perception, "labels (semantic sensor) or geometric")
        ->check(CLI::IsMember(planner::PerceptionNames()));
    cmd->add_option("--image", image, "What the reasoner sees: annotated (set of marks) or plain")
        ->check(CLI::IsMember({"annotated", "plain"}));
    cmd->add_option("--max-steps", max_steps,
                    "Step limit of every episode instead of its own (500); for quick runs")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--odometry-noise", odometry_sigma_m,
                    "Gaussian odometry noise per forward move, metres");
    cmd->add_option("--odometry-noise-deg", odometry_sigma_deg,
                    "Gaussian odometry noise per turn, degrees");
    reasoner.Add(cmd);
  }

  planner::NavLoopOptions Loop() const {
    planner::NavLoopOptions loop;
    loop.perception = ValueOrFail(planner::ParsePerception(perception));
    loop.annotated_image = image == "annotated";
    loop.odometry_sigma_m = odometry_sigma_m;
    loop.odometry_sigma_rad = odometry_sigma_deg * 3.14159265358979323846 / 180.0;
    loop.seed = seed;
    return loop;
  }
};

std::vector<std::string> SplitCsv(const std::string& csv) {
  std::vector<std::string> out;
  std::stringstream ss(csv);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

planner::ObjectNavEvalOptions EvalOptionsOf(const NavFlags& f) {
  planner::ObjectNavEvalOptions o;
  o.houses = f.houses;
  o.assets = f.assets;
  o.episodes_file = f.episodes_file;
  o.episodes = f.episodes;
  o.seed = f.seed;
  o.levels.clear();
  for (double l : ParseDoubles(f.levels, "--levels")) o.levels.push_back(static_cast<int>(l));
  planner::ObjectNavMethod ours = ValueOrFail(planner::ObjectNavMethodNamed("ours"), kBadInput);
  ours.noise_sigma = f.noise;
  o.methods.push_back(ours);
  if (f.baselines != "none") {
    for (const std::string& name : SplitCsv(f.baselines)) {
      planner::ObjectNavMethod m = ValueOrFail(planner::ObjectNavMethodNamed(name), kBadInput);
      if (m.policy == planner::NavPolicy::kReasoner) m.noise_sigma = f.noise;
      o.methods.push_back(m);
    }
  }
  o.loop = f.Loop();
  o.max_steps = f.max_steps;
  o.progress = !f.no_progress;
  o.illustrated_episodes = f.report_out.empty() ? 0 : f.illustrate;
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    Fail(InvalidArgumentError(e.what()), kBadInput);
  }
  return o;
}

void PrintMethods(const planner::ObjectNavEvalResult& result) {
  for (const auto& m : result.methods) {
    std::printf(
        "%-18s SR %5.1f %%  SPL %.3f  DG %+.2f m (chosen %+.2f m)  collisions %d  snapped %d  (%d "
        "episodes, %.2f episodes/s)\n",
        m.method.Label().c_str(), 100 * m.overall.success_rate(), m.overall.spl(),
        m.overall.distance_gain_m(), m.overall.distance_gain_chosen_m(), m.overall.collisions,
        m.overall.snapped_subgoals, m.overall.episodes,
        m.seconds > 0 ? m.overall.episodes / m.seconds : 0.0);
  }
}

void RegisterEval(CLI::App& app) {
  CLI::App* eval = app.get_subcommand("eval");
  auto f = std::make_shared<NavFlags>();
  CLI::App* en = eval->add_subcommand(
      "objectnav",
      "Object-goal navigation episodes in ProcTHOR houses at the paper's levels: success rate, "
      "SPL, Distance Gain, by level, for ours and the baselines on the same episodes");
  f->AddCommon(en);
  en->add_option("--episodes", f->episodes, "Episodes in all (split over the levels)")
      ->check(CLI::PositiveNumber);
  en->add_option("--episodes-file", f->episodes_file,
                 "Episodes from `spatialcot house episodes` instead of drawing them");
  en->add_option("--seed", f->seed, "Seed of the episode generator and the loop");
  en->add_option("--levels", f->levels, "Comma-separated levels, 1-4");
  en->add_option("--baselines", f->baselines,
                 "Comma-separated: direct, no-layer, random, frontier, oracle; or none")
      ->capture_default_str();
  en->add_option("--noise", f->noise, "Gaussian noise sigma on the reasoner's go-to points")
      ->check(CLI::Range(0.0, 1.0));
  en->add_option("--json", f->json_out, "Summary and per-episode records")->required();
  en->add_option("--report", f->report_out, "Markdown report with PNG figures beside it");
  en->add_option("--illustrate", f->illustrate, "Episodes drawn in the report (map and frames)");
  en->add_flag("--no-progress", f->no_progress, "No progress bar");
  en->add_option("--shard", f->shard,
                 "Run only shard i of n (0-based: a contiguous block of the episodes, every "
                 "method); `eval merge` joins the shards' --json");
  en->callback([f, en] {
    planner::ObjectNavEvalOptions o = EvalOptionsOf(*f);
    o.shard = ShardOf(f->shard, *en);
    const Result<planner::ObjectNavEvalResult> result =
        planner::RunObjectNavEval(o, f->reasoner.Factory());
    OkOrFail(result.status(), kBadInput);
    EnsureParentFolder(f->json_out);
    Json document = planner::ToJson(*result, o);
    OkOrFail(planner::WriteShardImages(*result, o, f->json_out, document));
    OkOrFail(WriteJsonFile(f->json_out, document));
    if (!f->report_out.empty()) {
      EnsureParentFolder(f->report_out);
      OkOrFail(planner::WriteObjectNavReport(*result, o, f->report_out, InvocationLine()));
    }
    PrintMethods(*result);
  });
}

void RegisterRun(CLI::App& app) {
  CLI::App* run = app.get_subcommand("run");
  auto f = std::make_shared<NavFlags>();
  auto index = std::make_shared<int>(0);
  auto level = std::make_shared<int>(1);
  auto method = std::make_shared<std::string>("ours");
  auto frames = std::make_shared<std::string>();
  CLI::App* rn = run->add_subcommand(
      "objectnav", "One object-goal episode: its step log, and pictures with --frames");
  f->AddCommon(rn);
  rn->add_option("--episodes-file", f->episodes_file, "Episodes (`spatialcot house episodes`)");
  rn->add_option("--index", *index, "Which episode of --episodes-file (0-based)");
  rn->add_option("--seed", f->seed, "Without --episodes-file: draw one episode with this seed");
  rn->add_option("--level", *level, "Without --episodes-file: its level")->check(CLI::Range(1, 4));
  rn->add_option("--method", *method, "ours, direct, no-layer, random, frontier, oracle");
  rn->add_option("--noise", f->noise, "Noise sigma on the go-to points")
      ->check(CLI::Range(0.0, 1.0));
  rn->add_option("--json", f->json_out, "Episode record with the step log")->required();
  rn->add_option("--frames", *frames, "Folder for the map and one PNG per reasoning step");
  rn->callback([f, index, level, method, frames] {
    planner::ObjectNavEvalOptions o;
    o.houses = f->houses;
    o.assets = f->assets;
    o.episodes_file = f->episodes_file;
    o.episodes = 1;
    o.seed = f->seed;
    o.levels = {*level};
    planner::ObjectNavMethod m = ValueOrFail(planner::ObjectNavMethodNamed(*method), kBadInput);
    m.noise_sigma = m.policy == planner::NavPolicy::kReasoner ? f->noise : 0.0;
    o.methods = {m};
    o.loop = f->Loop();
    o.max_steps = f->max_steps;
    o.progress = false;
    o.illustrated_episodes = frames->empty() ? 0 : 1;
    o.only_episode = f->episodes_file.empty() ? -1 : *index;
    const Result<planner::ObjectNavEvalResult> result =
        planner::RunObjectNavEval(o, f->reasoner.Factory());
    OkOrFail(result.status(), kBadInput);
    const planner::NavEpisodeRecord& e = result->methods.front().episodes.front();
    if (!frames->empty()) {
      OkOrFail(planner::WriteObjectNavEpisodePictures(*result, o, 0, *frames));
    }
    EnsureParentFolder(f->json_out);
    OkOrFail(WriteJsonFile(f->json_out, planner::ToJson(e)));
    for (const auto& s : e.log) {
      std::printf("step %d (action %d): %s -> %s%s\n", s.step, s.action_index,
                  s.parsed_action.c_str(), s.outcome.c_str(),
                  s.planning.empty() ? "" : ("  [" + s.planning + "]").c_str());
    }
    std::printf(
        "%s: find the %s in %s, level %d: %d steps, %.2f m travelled (shortest %.2f m), "
        "SPL %.3f, %d collisions. %s\n",
        e.success ? "success" : "failure", e.target.c_str(), e.house.c_str(), e.level, e.steps,
        e.path_length_m, e.shortest_m, e.spl, e.collisions, e.message.c_str());
    if (!e.success) throw CommandFailed{1};
  });
}

struct MergeFlags {
  std::vector<std::string> shards;
  std::string json_out;
  std::string report_out;
};

// The command one process runs to write what the merge writes.
std::string MergedCommand(const std::string& shards_command, const MergeFlags& f) {
  return shards_command + " --json " + f.json_out +
         (f.report_out.empty() ? "" : " --report " + f.report_out);
}

void WarnWithoutPictures(const MergeFlags& f, int illustrated_episodes) {
  if (f.report_out.empty() || illustrated_episodes > 0) return;
  std::cerr << "warning: the shards were run without --report: the merged report draws no "
               "episode (run them with --report to keep their pictures)\n";
}

void MergeTabletop(const std::vector<planner::ShardDocument>& shards, const MergeFlags& f) {
  const planner::MergedTabletopEval m =
      ValueOrFail(planner::MergeTabletopShards(shards, !f.report_out.empty()), kBadInput);
  WarnWithoutPictures(f, m.options.illustrated_episodes);
  EnsureParentFolder(f.json_out);
  OkOrFail(WriteJsonFile(f.json_out, planner::ToJson(m.result, m.options, m.with_logs)));
  if (!f.report_out.empty()) {
    EnsureParentFolder(f.report_out);
    OkOrFail(planner::WriteReport(m.result, m.options, f.report_out, MergedCommand(m.command, f)));
  }
  std::printf("merged %zu shards of `%s`: %zu tasks x %zu mode(s)\n", shards.size(),
              m.command.c_str(), m.result.modes.front().episodes.size(), m.result.modes.size());
}

void MergeObjectNav(const std::vector<planner::ShardDocument>& shards, const MergeFlags& f) {
  const planner::MergedObjectNavEval m =
      ValueOrFail(planner::MergeObjectNavShards(shards, !f.report_out.empty()), kBadInput);
  WarnWithoutPictures(f, m.options.illustrated_episodes);
  EnsureParentFolder(f.json_out);
  OkOrFail(WriteJsonFile(f.json_out, planner::ToJson(m.result, m.options)));
  if (!f.report_out.empty()) {
    EnsureParentFolder(f.report_out);
    OkOrFail(planner::WriteObjectNavReport(m.result, m.options, f.report_out,
                                           MergedCommand(m.command, f)));
  }
  std::printf("merged %zu shards of `%s`\n", shards.size(), m.command.c_str());
  PrintMethods(m.result);
}

void RegisterMerge(CLI::App& app) {
  CLI::App* eval = app.get_subcommand("eval");
  auto f = std::make_shared<MergeFlags>();
  CLI::App* em = eval->add_subcommand(
      "merge",
      "Join the --json documents of the shards of one `eval tabletop|objectnav --shard i/n` "
      "command into the document (and report) one process writes, timings aside");
  em->add_option("SHARDS", f->shards, "The shards' --json documents, in any order")->required();
  em->add_option("--json", f->json_out, "The merged document")->required();
  em->add_option("--report", f->report_out,
                 "Markdown report with PNG figures beside it (episode pictures from the shards' "
                 "images folders, kept when they were run with --report)");
  em->callback([f] {
    std::vector<planner::ShardDocument> shards;
    for (const std::string& path : f->shards) {
      shards.push_back({path, ValueOrFail(ReadJsonFile(path), kBadInput)});
    }
    const Json& first = shards.front().json;
    const bool objectnav = first.is_object() && first.contains("shard") &&
                           first["shard"].is_object() &&
                           first["shard"].value("kind", "") == "objectnav";
    if (objectnav) {
      MergeObjectNav(shards, *f);
    } else {
      MergeTabletop(shards, *f);
    }
  });
}

void RegisterObjectNavCommands(CLI::App& app) {
  RegisterEval(app);
  RegisterRun(app);
  RegisterMerge(app);
}

}  // namespace

SPATIALCOT_REGISTER_COMMANDS(61, RegisterObjectNavCommands);

}  // namespace spatialcot::apps
