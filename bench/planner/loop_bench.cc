// Episodes per second of the whole SpatialCoT loop (render + cloud, scene graph, heuristic
// reasoner, refinement, sequencing, execution), one task per level, refinement on and off.
#include <benchmark/benchmark.h>

#include "spatialcot/planner/eval.h"
#include "spatialcot/planner/tabletop_loop.h"
#include "spatialcot/sim/generator.h"
#include "spatialcot/vlm/heuristic.h"

namespace {

void BM_Episode(benchmark::State& state) {
  const int level = static_cast<int>(state.range(0));
  const bool refine = state.range(1) != 0;
  std::vector<spatialcot::TabletopTask> tasks;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    spatialcot::sim::GeneratorOptions g;
    g.level = level;
    g.seed = seed;
    tasks.push_back(*spatialcot::sim::GenerateTask(g));
  }
  auto reasoner = spatialcot::vlm::MakeHeuristicReasoner();
  spatialcot::planner::LoopOptions options;
  options.refine = refine;
  size_t i = 0;
  int moves = 0;
  for (auto _ : state) {
    const auto e =
        spatialcot::planner::RunTabletopEpisode(tasks[i++ % tasks.size()], *reasoner, options);
    moves += e.moves;
    benchmark::DoNotOptimize(e.success);
  }
  state.counters["episodes/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["moves/episode"] =
      static_cast<double>(moves) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_Episode)
    ->ArgsProduct({{1, 2, 3, 4}, {0, 1}})
    ->ArgNames({"level", "refine"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(8);

}  // namespace

BENCHMARK_MAIN();
