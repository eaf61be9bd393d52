// Timing of BuildSceneGraph on the real 640x480 organized clouds of ../shared/data (one core),
// and of loading them: our PCD reader (LoadPointCloud) against PCL's (pcl::io::loadPCDFile into
// a PCLPointCloud2, what LoadPointCloud used before; PCL is linked here for that reference only).
//   build-*/bench/scenegraph/scenegraph_bench
#include <benchmark/benchmark.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <iostream>
#include <map>
#include <string>

#include "spatialcot/core/io.h"
#include "spatialcot/scenegraph/scenegraph.h"

namespace {

using spatialcot::PointCloud;
namespace sg = spatialcot::scenegraph;

const PointCloud& Cloud(const std::string& rel) {
  static std::map<std::string, PointCloud> cache;
  auto it = cache.find(rel);
  if (it == cache.end()) {
    auto r = sg::LoadPointCloud(spatialcot::SharedDataDir() / "pointclouds" / rel);
    if (!r.ok()) {
      std::cerr << r.status() << "\n";
      std::exit(1);
    }
    it = cache.emplace(rel, std::move(r).value()).first;
  }
  return it->second;
}

void BM_BuildSceneGraph(benchmark::State& state, const std::string& rel, bool by_labels) {
  const PointCloud& cloud = Cloud(rel);
  sg::BuilderOptions options;
  options.segment_by_labels = by_labels;
  int n_objects = 0;
  for (auto _ : state) {
    auto g = sg::BuildSceneGraph(cloud, options);
    if (!g.ok()) {
      state.SkipWithError(g.status().message().c_str());
      return;
    }
    n_objects = static_cast<int>(g->objects.size());
    benchmark::DoNotOptimize(g);
  }
  state.counters["objects"] = n_objects;
}

BENCHMARK_CAPTURE(BM_BuildSceneGraph, mosd_test0, std::string("mosd/test0.pcd"), false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BuildSceneGraph, mosd_test16, std::string("mosd/test16.pcd"), false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BuildSceneGraph, mosd_test31, std::string("mosd/test31.pcd"), false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BuildSceneGraph, mosd_test55, std::string("mosd/test55.pcd"), false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BuildSceneGraph, pcl_mug,
                  std::string("pcl/table_scene_mug_stereo_textured.pcd"), false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BuildSceneGraph, pcl_milk_clutter,
                  std::string("pcl/milk_cartoon_all_small_clorox.pcd"), false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BuildSceneGraph, mosd_test55_by_labels, std::string("mosd/test55.pcd"), true)
    ->Unit(benchmark::kMillisecond);

}  // namespace

void BM_LoadPointCloud(benchmark::State& state, const std::string& rel) {
  const auto path = spatialcot::SharedDataDir() / "pointclouds" / rel;
  for (auto _ : state) {
    auto r = sg::LoadPointCloud(path);
    if (!r.ok()) {
      state.SkipWithError(r.status().message().c_str());
      return;
    }
    benchmark::DoNotOptimize(r);
  }
}

void BM_LoadWithPcl(benchmark::State& state, const std::string& rel) {
  const auto path = (spatialcot::SharedDataDir() / "pointclouds" / rel).string();
  for (auto _ : state) {
    pcl::PCLPointCloud2 blob;
    if (pcl::io::loadPCDFile(path, blob) != 0) {
      state.SkipWithError("PCL cannot read it");
      return;
    }
    benchmark::DoNotOptimize(blob);
  }
}

BENCHMARK_CAPTURE(BM_LoadPointCloud, mosd_test0, std::string("mosd/test0.pcd"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LoadWithPcl, mosd_test0, std::string("mosd/test0.pcd"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LoadPointCloud, pcl_mug_compressed,
                  std::string("pcl/table_scene_mug_stereo_textured.pcd"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LoadWithPcl, pcl_mug_compressed,
                  std::string("pcl/table_scene_mug_stereo_textured.pcd"))
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
