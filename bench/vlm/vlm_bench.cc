// Answers parsed per second: typical answers of each format, and the whole test corpus (valid
// and malformed answers). Figures in docs/bench-vlm.md.
#include <benchmark/benchmark.h>

#include <fstream>
#include <string>
#include <vector>

#include "spatialcot/core/io.h"
#include "spatialcot/vlm/parse.h"
#include "spatialcot/vlm/prompts.h"

namespace spatialcot::vlm {
namespace {

void ParseOne(benchmark::State& state, const std::string& text, const ParseOptions& options) {
  for (auto _ : state) {
    auto result = ParseAnswer(text, options);
    if (!result.ok()) state.SkipWithError(result.status().message().c_str());
    benchmark::DoNotOptimize(result);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(text.size()));
}

void BM_ManipulationCot(benchmark::State& state) {
  ParseOne(state,
           "Thought: The fork is to the right of the plate, but a place setting puts the fork on "
           "the left. The area left of the plate is free.\nAction: move (0.31, 0.62) to (0.55, "
           "0.40)",
           {});
}
BENCHMARK(BM_ManipulationCot);

void BM_ManipulationPlanRelations(benchmark::State& state) {
  ParseOne(state,
           "Thought: Fork left, knife right, glass upper right.\n"
           "Action: move (0.31, 0.62) to (0.55, 0.40)\n"
           "Plan: move (0.31, 0.62) to (0.55, 0.40); move (0.20, 0.30) to (0.25, 0.70); move "
           "(0.80, 0.20) to (0.70, 0.35)\n"
           "Relations: (0.55, 0.40) left_of (0.60, 0.45); (0.70, 0.52) near (0.50, 0.55); (0.80, "
           "0.20) right_of (0.60, 0.45)",
           {});
}
BENCHMARK(BM_ManipulationPlanRelations);

void BM_NavigationCot(benchmark::State& state) {
  ParseOptions options;
  options.kind = TaskKind::kNavigation;
  ParseOne(state,
           "Thought: The dishwasher is most likely located in the kitchen area. Given the layout, "
           "the kitchen could be adjacent to the dining area.\nAction: I should go to (0.30, "
           "0.82) to find the dishwasher.",
           options);
}
BENCHMARK(BM_NavigationCot);

void BM_Qwen1000Auto(benchmark::State& state) {
  ParseOptions options;
  options.format = CoordFormat::kAuto;
  ParseOne(state,
           "Thought: The bowl goes next to the plate.\nAction: move (310, 620) to (550, 400)",
           options);
}
BENCHMARK(BM_Qwen1000Auto);

void BM_MolmoAlignment(benchmark::State& state) {
  ParseOptions options;
  options.format = CoordFormat::kMolmo;
  options.kind = TaskKind::kAlignment;
  ParseOne(state,
           "<points x1=\"10.5\" y1=\"20.0\" x2=\"30.0\" y2=\"40.0\" alt=\"fork\">fork</points>",
           options);
}
BENCHMARK(BM_MolmoAlignment);

void BM_JsonStructured(benchmark::State& state) {
  ParseOne(
      state,
      R"j({"thought": "The fork goes left of the plate.", "action": "move (0.31, 0.62) to (0.55, 0.40)"})j",
      {});
}
BENCHMARK(BM_JsonStructured);

/// Every corpus answer in turn (valid and malformed); items = answers.
void BM_Corpus(benchmark::State& state) {
  struct Entry {
    std::string text;
    ParseOptions options;
  };
  std::vector<Entry> entries;
  std::ifstream in(std::string(SPATIALCOT_VLM_CORPUS_DIR) + "/answers.jsonl");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const Json j = Json::parse(line);
    Entry e;
    e.text = j.at("text");
    e.options.format = ParseCoordFormat(j.at("format").get<std::string>()).value();
    const std::string kind = j.at("kind");
    e.options.kind = kind == "navigation"  ? TaskKind::kNavigation
                     : kind == "alignment" ? TaskKind::kAlignment
                                           : TaskKind::kTabletop;
    if (j.contains("image_size")) {
      e.options.image_width_px = j["image_size"][0];
      e.options.image_height_px = j["image_size"][1];
    }
    entries.push_back(std::move(e));
  }
  if (entries.empty()) {
    state.SkipWithError("corpus not found");
    return;
  }
  size_t i = 0;
  for (auto _ : state) {
    const Entry& e = entries[i++ % entries.size()];
    auto result = ParseAnswer(e.text, e.options);
    benchmark::DoNotOptimize(result);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["answers"] = static_cast<double>(entries.size());
}
BENCHMARK(BM_Corpus);

void BM_RenderPrompt(benchmark::State& state) {
  for (auto _ : state) {
    auto text = RenderPrompt(kPromptManipulationCotPlan,
                             {{"instruction", "Set up a dining table for me."}});
    benchmark::DoNotOptimize(text);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RenderPrompt);

}  // namespace
}  // namespace spatialcot::vlm

BENCHMARK_MAIN();
