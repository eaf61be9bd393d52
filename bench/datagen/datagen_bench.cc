// Timing of the training-data generator's pieces (datagen/src): the tabletop view rendered by
// sim::Render and by datagen's RenderTable (the same pixels), a view and its annotated copy
// encoded, a house's distance field by solvers and by datagen's buckets (the same doubles).
// Run: build/bin/datagen_bench (docs/datagen.md, "Speed and size").
#include <benchmark/benchmark.h>

#include "geodesic.h"
#include "image_codec.h"
#include "spatialcot/core/io.h"
#include "spatialcot/sim/generator.h"
#include "spatialcot/sim/house.h"
#include "spatialcot/sim/house_episodes.h"
#include "spatialcot/sim/house_map.h"
#include "spatialcot/sim/overlay.h"
#include "spatialcot/sim/render.h"
#include "table_render.h"

namespace spatialcot::datagen::internal {
namespace {

TabletopTask Task(int level) {
  sim::GeneratorOptions o;
  o.level = level;
  o.seed = 7;
  return *sim::GenerateTask(o);
}

// Arg: level (object count 1-3 / 4-5 / 6-8 / 9+).
void BM_SimRender(benchmark::State& state) {
  const TabletopTask t = Task(static_cast<int>(state.range(0)));
  const PinholeCamera cam = sim::TabletopCamera(t.scene, sim::CameraView::kOblique, 640, 480);
  sim::RenderOptions ro;
  ro.depth_noise = false;
  for (auto _ : state) {
    sim::Observation obs = sim::Render(t.scene, cam, ro);
    benchmark::DoNotOptimize(obs.rgb.data.data());
  }
}
BENCHMARK(BM_SimRender)->DenseRange(1, 4)->Unit(benchmark::kMillisecond);

void BM_RenderTable(benchmark::State& state) {
  const TabletopTask t = Task(static_cast<int>(state.range(0)));
  const PinholeCamera cam = sim::TabletopCamera(t.scene, sim::CameraView::kOblique, 640, 480);
  for (auto _ : state) {
    TableFrame f = RenderTable(t.scene, cam);
    benchmark::DoNotOptimize(f.rgb.data.data());
  }
}
BENCHMARK(BM_RenderTable)->DenseRange(1, 4)->Unit(benchmark::kMillisecond);

// Arg: 0 PNG, 1 JPEG (quality 90). The plain view, then the same with an arrow drawn.
void BM_EncodeView(benchmark::State& state) {
  const TabletopTask t = Task(3);
  const PinholeCamera cam = sim::TabletopCamera(t.scene, sim::CameraView::kOblique, 640, 480);
  const ImageRgb8 rgb = RenderTable(t.scene, cam).rgb;
  const ImageFormat f = state.range(0) == 0 ? ImageFormat::kPng : ImageFormat::kJpeg;
  for (auto _ : state) {
    Result<EncodedImage> e = EncodeImageParts(f, 90, rgb);
    benchmark::DoNotOptimize(e->bytes.data());
  }
}
BENCHMARK(BM_EncodeView)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_EncodeAnnotated(benchmark::State& state) {
  const TabletopTask t = Task(3);
  const PinholeCamera cam = sim::TabletopCamera(t.scene, sim::CameraView::kOblique, 640, 480);
  const ImageRgb8 rgb = RenderTable(t.scene, cam).rgb;
  const ImageFormat f = state.range(0) == 0 ? ImageFormat::kPng : ImageFormat::kJpeg;
  const EncodedImage plain = *EncodeImageParts(f, 90, rgb);
  sim::Overlay overlay(rgb);
  overlay.Arrow(Vector2(0.3, 0.4), Vector2(0.6, 0.5), {230, 40, 40});
  overlay.Point(Vector2(0.3, 0.4), {40, 120, 230}, "pick");
  overlay.Point(Vector2(0.6, 0.5), {230, 40, 40}, "place");
  const ImageRgb8 drawn = overlay.Finish();
  for (auto _ : state) {
    Result<EncodedImage> e = EncodeEditedImage(plain, rgb, drawn);
    benchmark::DoNotOptimize(e->bytes.data());
  }
}
BENCHMARK(BM_EncodeAnnotated)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The tiny-val houses' target fields, all of them per iteration. Arg: 0 solvers, 1 datagen.
void BM_TargetFields(benchmark::State& state) {
  const Result<std::filesystem::path> houses = FindDataFile("houses/procthor/tiny-val.jsonl.gz");
  const Result<std::filesystem::path> assets = FindDataFile("houses/procthor/asset-database.json");
  if (!houses.ok() || !assets.ok()) {
    state.SkipWithError("tiny-val not found");
    return;
  }
  const sim::AssetDatabase db = *sim::AssetDatabase::Read(*assets);
  const sim::HouseFile file = *sim::ReadHouseFile(*houses, db);
  struct Job {
    std::unique_ptr<sim::HouseMap> map;
    std::unique_ptr<DistanceField::Moves> moves;
    std::vector<std::vector<solvers::GridCell>> goals;
  };
  std::vector<Job> jobs;
  int fields = 0;
  for (size_t i = 0; i < std::min<size_t>(4, file.houses.size()); ++i) {
    Job j;
    j.map = std::make_unique<sim::HouseMap>(sim::HouseMap::Build(file.houses[i]));
    j.moves = std::make_unique<DistanceField::Moves>(j.map->grid());
    for (const std::string& t : sim::DefaultObjectNavTargetTypes()) {
      std::vector<solvers::GridCell> g = j.map->GoalCells(t);
      if (!g.empty()) j.goals.push_back(std::move(g)), ++fields;
    }
    jobs.push_back(std::move(j));
  }
  for (auto _ : state) {
    for (const Job& j : jobs) {
      for (const auto& g : j.goals) {
        if (state.range(0) == 0) {
          const solvers::GridDistanceField f = j.map->DistanceFrom(g);
          benchmark::DoNotOptimize(f.Distance({0, 0}));
        } else {
          const DistanceField f(*j.moves, g);
          benchmark::DoNotOptimize(f.Distance({0, 0}));
        }
      }
    }
  }
  state.counters["fields"] = fields;
}
BENCHMARK(BM_TargetFields)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace spatialcot::datagen::internal

BENCHMARK_MAIN();
