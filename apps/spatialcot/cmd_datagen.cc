// `spatialcot datagen alignment | merge | check`: training data (docs/datagen.md).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "command.h"
#include "spatialcot/core/shard.h"
#include "spatialcot/datagen/alignment.h"
#include "spatialcot/datagen/cot.h"
#include "spatialcot/sim/house.h"

namespace spatialcot::apps {
namespace {

constexpr int kBadInput = 2;
// A data set that fails its check exits with this code.
constexpr int kWrongSamples = 3;

// The options both generators share.
struct DataArgs {
  std::string world;
  int64_t n = 1000;
  uint64_t seed = 0;
  std::string out;
  std::string image_format = "png";
  int jpeg_quality = 90;
  int width = 640;
  int height = 480;
  int samples_per_view = 0;
  std::string houses;
  std::string assets;
  int threads = 0;
  std::string shard;
};

struct AlignmentArgs : DataArgs {
  AlignmentArgs() {
    world = "tabletop";
    samples_per_view = 8;
  }
  std::vector<std::string> types;
  std::vector<std::string> directions;
  int min_object_pixels = 200;
  std::string check;
};

// Redrawn when the bar or the percentage moves (not for every view: a million samples).
void PrintProgress(int64_t done, int64_t total, const char* unit) {
  static int64_t last_permille = -1;
  const int64_t permille = 1000 * done / std::max<int64_t>(total, 1);
  if (permille == last_permille && done < total) return;
  last_permille = permille;
  const int width = 30;
  const int filled = static_cast<int>(width * done / std::max<int64_t>(total, 1));
  std::fprintf(stderr, "\r[%s%s] %lld/%lld %s", std::string(filled, '#').c_str(),
               std::string(width - filled, ' ').c_str(), static_cast<long long>(done),
               static_cast<long long>(total), unit);
  if (done >= total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

void PrintSummary(const datagen::DatasetSummary& s, const std::string& out) {
  std::cout << "wrote " << s.samples << " samples, " << s.images << " images to " << out;
  if (s.seconds > 0.0) {
    std::cout << " in " << s.seconds << " s (" << s.samples / s.seconds << " samples/s, "
              << s.bytes / 1e6 << " MB)";
  }
  std::cout << "\n";
  for (const auto& [form, n] : s.by_form) {
    std::cout << "  " << form << ": " << n;
    const auto yes = s.yes_by_form.find(form);
    if (yes != s.yes_by_form.end()) std::cout << " (" << yes->second << " yes)";
    std::cout << "\n";
  }
  for (const auto& [form, n] : s.refused_by_form) {
    std::cerr << "warning: " << n << " " << form
              << " candidates were refused by the write-time check (the world's test disagreed "
                 "with the answer; they were not written)\n";
  }
}

void RunCheck(const std::string& dir, int64_t max_samples, int threads) {
  datagen::CheckOptions options;
  options.max_samples = max_samples;
  options.threads = threads;
  const datagen::CheckReport r = ValueOrFail(
      datagen::CheckDataset(dir, options,
                            [](int64_t d, int64_t t) { PrintProgress(d, t, "samples checked"); }),
      kBadInput);
  std::cout << "checked " << r.checked << " samples of " << dir << ": " << r.wrong << " wrong\n";
  for (const auto& [form, counts] : r.by_form) {
    std::cout << "  " << form << ": " << counts.first << " checked, " << counts.second
              << " wrong\n";
  }
  for (const std::string& e : r.errors) std::cerr << "wrong: " << e << "\n";
  if (r.wrong > 0) throw CommandFailed{kWrongSamples};
}

// The shared options into either generator's options (their fields have the same names).
template <class Options>
void ApplyDataArgs(const DataArgs& a, Options& o) {
  o.world = ValueOrFail(datagen::ParseDataWorld(a.world), kBadInput);
  o.n = a.n;
  o.seed = a.seed;
  o.image_format = ValueOrFail(datagen::ParseImageFormat(a.image_format), kBadInput);
  o.jpeg_quality = a.jpeg_quality;
  o.width_px = a.width;
  o.height_px = a.height;
  o.samples_per_view = a.samples_per_view;
  o.houses = a.houses;
  o.assets = a.assets.empty() && o.world == datagen::DataWorld::kHouse
                 ? sim::DefaultAssetDatabasePath()
                 : std::filesystem::path(a.assets);
  o.threads = a.threads;
  if (!a.shard.empty()) o.shard = ValueOrFail(ParseShard(a.shard), kBadInput);
}

// Options::Validate's exception as the command's bad-input failure.
template <class Options>
void ValidateOrFail(const Options& o) {
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    Fail(InvalidArgumentError(e.what()), kBadInput);
  }
}

// The shared options on a generator's command line; `world_help` and `view_help` say what the
// world and a view's samples are for that generator.
void AddDataOptions(CLI::App* cmd, DataArgs& a, const std::string& world_help,
                    const std::string& view_help) {
  cmd->add_option("--world", a.world, world_help)->capture_default_str();
  cmd->add_option("--n", a.n, "samples of the whole data set (all shards)")->capture_default_str();
  cmd->add_option("--seed", a.seed, "seed: the same seed gives the same bytes")
      ->capture_default_str();
  cmd->add_option("--image-format", a.image_format, "png | jpeg")->capture_default_str();
  cmd->add_option("--jpeg-quality", a.jpeg_quality, "1..100")->capture_default_str();
  cmd->add_option("--width", a.width, "image width (pixels)")->capture_default_str();
  cmd->add_option("--height", a.height, "image height (pixels)")->capture_default_str();
  cmd->add_option("--samples-per-view", a.samples_per_view, view_help)->capture_default_str();
  cmd->add_option("--houses", a.houses,
                  "house world: ProcTHOR houses (.jsonl[.gz]); use training houses");
  cmd->add_option("--assets", a.assets,
                  "house world: the asset database (default: the repository's)");
  cmd->add_option("--threads", a.threads, "worker threads (0: all cores)")->capture_default_str();
  cmd->add_option("--shard", a.shard,
                  "i/n: write shard i (from 0) of n; join them with `datagen merge`");
}

datagen::AlignmentOptions ToOptions(const AlignmentArgs& a) {
  datagen::AlignmentOptions o;
  ApplyDataArgs(a, o);
  for (const std::string& t : a.types) {
    o.types.push_back(ValueOrFail(datagen::ParseSampleType(t), kBadInput));
  }
  for (const std::string& d : a.directions) {
    o.directions.push_back(ValueOrFail(datagen::ParseDirection(d), kBadInput));
  }
  o.min_object_pixels = a.min_object_pixels;
  ValidateOrFail(o);
  return o;
}

void RegisterAlignment(CLI::App& datagen) {
  auto a = std::make_shared<AlignmentArgs>();
  CLI::App* cmd = datagen.add_subcommand(
      "alignment",
      "stage-1 data: object, affordance, relation and compatibility samples, both "
      "directions, answers from the world's ground truth (docs/datagen.md)");
  AddDataOptions(cmd, *a, "tabletop | house", "consecutive samples that share one rendered view");
  cmd->add_option("--out", a->out, "output folder (must not exist or be empty)");
  cmd->add_option("--types", a->types,
                  "object, affordance, relation, compatibility (default: all "
                  "the world has)")
      ->delimiter(',');
  cmd->add_option("--directions", a->directions, "understanding, generation (default: both)")
      ->delimiter(',');
  cmd->add_option("--min-object-pixels", a->min_object_pixels,
                  "visible pixels an object needs to be asked about (scale it with the image "
                  "area: 200 at 640 x 480)")
      ->capture_default_str();
  cmd->add_option("--check", a->check,
                  "instead of generating: re-verify the data set in this folder");
  cmd->callback([a] {
    if (!a->check.empty()) {
      RunCheck(a->check, 0, a->threads);
      return;
    }
    if (a->out.empty()) Fail(InvalidArgumentError("--out is required"), kBadInput);
    const datagen::AlignmentOptions o = ToOptions(*a);
    const datagen::DatasetSummary s =
        ValueOrFail(datagen::GenerateAlignment(
                        o, a->out, [](int64_t d, int64_t t) { PrintProgress(d, t, "samples"); }),
                    kBadInput);
    PrintSummary(s, a->out);
  });
}

struct CotArgs : DataArgs {
  CotArgs() {
    world = "house";
    samples_per_view = 4;
  }
  std::string rationale = "on";
  std::string rationale_source = "heuristic";
  std::string rationale_model;
  std::string rationale_base_url = "http://127.0.0.1:8000/v1";
  std::string rationale_api_key_env = "OPENAI_API_KEY";
  double rationale_timeout_s = 60.0;
  double min_progress_m = 0.5;
  bool no_annotated = false;
};

datagen::CotOptions ToCotOptions(const CotArgs& a) {
  datagen::CotOptions o;
  ApplyDataArgs(a, o);
  if (a.rationale != "on" && a.rationale != "off") {
    Fail(InvalidArgumentError("--rationale must be on or off, not '" + a.rationale + "'"),
         kBadInput);
  }
  o.rationale = a.rationale == "on";
  o.rationale_source = ValueOrFail(datagen::ParseRationaleSource(a.rationale_source), kBadInput);
  o.rationale_model = a.rationale_model;
  o.rationale_base_url = a.rationale_base_url;
  o.rationale_api_key_env = a.rationale_api_key_env;
  o.rationale_timeout_s = a.rationale_timeout_s;
  o.min_progress_m = a.min_progress_m;
  o.annotated_images = !a.no_annotated;
  ValidateOrFail(o);
  return o;
}

void RegisterCot(CLI::App& datagen) {
  auto a = std::make_shared<CotArgs>();
  CLI::App* cmd = datagen.add_subcommand(
      "cot",
      "stage-2 data: object-goal navigation views, the rule-optimal subgoal (ground truth), "
      "drawn on the image, with or without a rationale (docs/datagen.md, Stage 2)");
  AddDataOptions(cmd, *a, "house (navigation) | tabletop (rearrangement)",
                 "consecutive samples that share one view, each for another target");
  cmd->add_option("--out", a->out, "output folder (must not exist or be empty)")->required();
  cmd->add_option("--rationale", a->rationale, "on (Thought: ... Action: ...) | off")
      ->capture_default_str();
  cmd->add_option("--rationale-source", a->rationale_source,
                  "heuristic (rule-based, from the view and the plan) | openai (a VLM shown the "
                  "annotated image, the paper's anti-leakage sentence)")
      ->capture_default_str();
  cmd->add_option("--rationale-model", a->rationale_model, "openai source: the served model");
  cmd->add_option("--rationale-base-url", a->rationale_base_url, "openai source: up to /v1")
      ->capture_default_str();
  cmd->add_option("--rationale-api-key-env", a->rationale_api_key_env,
                  "openai source: the API key's environment variable (sent when set)")
      ->capture_default_str();
  cmd->add_option("--rationale-timeout", a->rationale_timeout_s,
                  "openai source: seconds per request")
      ->capture_default_str();
  cmd->add_option("--min-progress", a->min_progress_m,
                  "metres by path the optimal subgoal must gain over where the robot stands")
      ->capture_default_str();
  cmd->add_flag("--no-annotated", a->no_annotated,
                "do not write images/annotated/ (the subgoal drawn on the view)");
  cmd->callback([a] {
    const datagen::CotOptions o = ToCotOptions(*a);
    const datagen::DatasetSummary s =
        ValueOrFail(datagen::GenerateCot(
                        o, a->out, [](int64_t d, int64_t t) { PrintProgress(d, t, "samples"); }),
                    kBadInput);
    PrintSummary(s, a->out);
    for (const auto& [reason, n] : s.leakage_by_reason) {
      std::cout << "  leakage filter rejected " << n << " rationales: " << reason << "\n";
    }
  });
}

void RegisterMerge(CLI::App& datagen) {
  auto out = std::make_shared<std::string>();
  auto shards = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = datagen.add_subcommand(
      "merge",
      "join shard folders (written with --shard i/n) into the data set one process writes");
  cmd->add_option("--out", *out, "output folder (must not exist or be empty)")->required();
  cmd->add_option("shards", *shards, "the shard folders, any order")->required();
  cmd->callback([out, shards] {
    const std::vector<std::filesystem::path> dirs(shards->begin(), shards->end());
    PrintSummary(ValueOrFail(datagen::MergeShards(dirs, *out), kBadInput), *out);
  });
}

void RegisterCheck(CLI::App& datagen) {
  auto dir = std::make_shared<std::string>();
  auto max_samples = std::make_shared<int64_t>(0);
  auto threads = std::make_shared<int>(0);
  CLI::App* cmd = datagen.add_subcommand(
      "check",
      "re-verify a data set against the worlds with code independent of the generator; "
      "exits 3 when a sample is wrong");
  cmd->add_option("dir", *dir, "the data set's folder")->required();
  cmd->add_option("--max-samples", *max_samples,
                  "check at most this many, a seeded random subset (0: all)")
      ->capture_default_str();
  cmd->add_option("--threads", *threads, "worker threads (0: all cores)")->capture_default_str();
  cmd->callback([dir, max_samples, threads] { RunCheck(*dir, *max_samples, *threads); });
}

void RegisterDatagenCommands(CLI::App& app) {
  CLI::App* datagen =
      app.add_subcommand("datagen", "training data for the paper's two stages (docs/datagen.md)");
  datagen->require_subcommand(1);
  RegisterAlignment(*datagen);
  RegisterCot(*datagen);
  RegisterMerge(*datagen);
  RegisterCheck(*datagen);
}

}  // namespace

SPATIALCOT_REGISTER_COMMANDS(80, RegisterDatagenCommands);

}  // namespace spatialcot::apps
