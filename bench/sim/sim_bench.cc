// Timing of the tabletop world: render + depth + organized cloud for one frame, task generation,
// goal checking, one move. Run: build-sim/bin/sim_bench (see docs/bench-sim.md).
#include <benchmark/benchmark.h>

#include "spatialcot/sim/generator.h"
#include "spatialcot/sim/predicates.h"
#include "spatialcot/sim/render.h"
#include "spatialcot/sim/world.h"

namespace spatialcot::sim {
namespace {

TabletopTask Task(int level) {
  GeneratorOptions o;
  o.level = level;
  o.seed = 7;
  return *GenerateTask(o);
}

// Arg 0: level (object count 1-3 / 4-5 / 6-8 / 9+); arg 1: 0 oblique, 1 top-down.
void BM_RenderFrame640x480(benchmark::State& state) {
  const TabletopTask t = Task(static_cast<int>(state.range(0)));
  const CameraView view = state.range(1) == 0 ? CameraView::kOblique : CameraView::kTopDown;
  const PinholeCamera cam = TabletopCamera(t.scene, view, 640, 480);
  RenderOptions ro;  // depth noise on (the default)
  uint64_t seed = 0;
  for (auto _ : state) {
    ro.seed = seed++;
    Observation obs = Render(t.scene, cam, ro);
    benchmark::DoNotOptimize(obs.cloud.points.data());
  }
  state.counters["objects"] = static_cast<double>(t.scene.objects.size());
}
BENCHMARK(BM_RenderFrame640x480)
    ->ArgsProduct({{1, 2, 3, 4}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

void BM_GenerateTask(benchmark::State& state) {
  GeneratorOptions o;
  o.level = static_cast<int>(state.range(0));
  for (auto _ : state) {
    auto t = GenerateTask(o);
    benchmark::DoNotOptimize(t);
    ++o.seed;
  }
}
BENCHMARK(BM_GenerateTask)->DenseRange(1, 4)->Unit(benchmark::kMicrosecond);

void BM_CheckGoal(benchmark::State& state) {
  const TabletopTask t = Task(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto c = CheckGoal(t.goal, *t.reference_layout);
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_CheckGoal)->DenseRange(1, 4)->Unit(benchmark::kMicrosecond);

void BM_Move(benchmark::State& state) {
  const TabletopTask t = Task(4);
  for (auto _ : state) {
    state.PauseTiming();
    TabletopWorld w(t);
    const TableObject& o = t.scene.objects.back();
    const Vector2 start = *w.camera().ProjectToNormalized(
        Vector3(o.pose.x, o.pose.y, t.scene.BaseHeight(o.id) + o.height_m()));
    const Vector2 end = *w.camera().ProjectToNormalized(Vector3(o.pose.x, o.pose.y, 0.0));
    state.ResumeTiming();
    auto m = w.Move(start, end);
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_Move)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace spatialcot::sim

BENCHMARK_MAIN();
