// Egocentric perception and the navigation map on ProcTHOR tiny-val houses: per house, a turn in
// place (12 x 30 degrees, level camera, noisy depth) at the agent's start, each frame rendered,
// perceived (PerceiveEgocentric) and integrated (NavigationMap); prints the CPU time per frame
// of perception and integration (this thread's CPU clock, not wall time) and the map against
// the house's ground truth:
//   free precision  map-free cells whose centre is free floor (HouseMap, robot radius 0);
//   occ precision   map-occupied cells within the robot radius (0.18 m) of a blocked cell;
//   recall 3 m / 5 m  cells where the robot may stand (HouseMap, radius 0.18) in the agent's
//                  room within 3 / 5 m, mapped free;
//   objects         fused map objects whose centroid is within 0.3 m of their instance's
//                  footprint and whose category is its type (labels mode).
// With --walk N, instead of the turn in place the agent makes N seeded random actions (forward
// 60 %, turn left or right 20 % each; a blocked move stops, as the world does) and every view is
// integrated; recall is then not printed (the room is not the reference).
// Usage: build/bin/egonav_bench [--houses N] [--geometric] [--stride S] [--walk N] [--png DIR]
// (docs/scenegraph.md, "Egocentric perception and the navigation map").
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "spatialcot/core/io.h"
#include "spatialcot/core/random.h"
#include "spatialcot/scenegraph/egocentric.h"
#include "spatialcot/scenegraph/navigation_map.h"
#include "spatialcot/sim/house.h"
#include "spatialcot/sim/house_agent.h"
#include "spatialcot/sim/house_map.h"
#include "spatialcot/sim/house_render.h"

namespace spatialcot {
namespace {

double ThreadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

bool BlockedNear(const sim::HouseMap& truth, const Vector2& p, double margin_m) {
  const double res = truth.options().resolution_m;
  const int reach = int(std::ceil(margin_m / res)) + 1;
  const solvers::GridCell c = truth.CellAt(p);
  for (int dr = -reach; dr <= reach; ++dr)
    for (int dc = -reach; dc <= reach; ++dc) {
      const solvers::GridCell n{c.col + dc, c.row + dr};
      if ((truth.CellCentre(n) - p).norm() > margin_m + 0.71 * res) continue;
      if (!truth.IsNavigable(n)) return true;
    }
  return false;
}

// A recall figure, "-" for walks (the agent's start room is not their reference).
std::string Recall(long ok, long n, int walk) {
  if (walk > 0 || n == 0) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", double(ok) / n);
  return buf;
}

struct Totals {
  int frames = 0;
  double perceive_ms = 0, integrate_ms = 0, max_perceive_ms = 0;
  long free = 0, free_ok = 0, occ = 0, occ_ok = 0, near3 = 0, near3_ok = 0, near5 = 0, near5_ok = 0,
       objects = 0, objects_ok = 0;
};

int Run(int argc, char** argv) {
  int n_houses = 20, stride = 2, walk = 0;
  bool geometric = false;
  std::string png_dir;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--houses" && i + 1 < argc) {
      n_houses = std::atoi(argv[++i]);
    } else if (a == "--stride" && i + 1 < argc) {
      stride = std::atoi(argv[++i]);
    } else if (a == "--walk" && i + 1 < argc) {
      walk = std::atoi(argv[++i]);
    } else if (a == "--geometric") {
      geometric = true;
    } else if (a == "--png" && i + 1 < argc) {
      png_dir = argv[++i];
    } else {
      std::fprintf(stderr,
                   "usage: egonav_bench [--houses N] [--geometric] [--stride S] [--walk N] "
                   "[--png DIR]\n");
      return 2;
    }
  }
  const Result<std::filesystem::path> path = FindDataFile("houses/procthor/tiny-val.jsonl.gz");
  if (!path.ok()) {
    std::fprintf(stderr, "error: %s\n", path.status().message().c_str());
    return 1;
  }
  const Result<sim::AssetDatabase> db = sim::AssetDatabase::Read(sim::DefaultAssetDatabasePath());
  if (!db.ok()) {
    std::fprintf(stderr, "error: %s\n", db.status().message().c_str());
    return 1;
  }
  const Result<sim::HouseFile> file = sim::ReadHouseFile(*path, *db);
  if (!file.ok()) {
    std::fprintf(stderr, "error: %s\n", file.status().message().c_str());
    return 1;
  }
  std::printf("mode %s, stride %d\n", geometric ? "geometric" : "labels", stride);
  std::printf("%5s %6s %9s %9s %8s %8s %8s %8s %9s\n", "house", "frames", "perc_ms", "integ_ms",
              "free_p", "occ_p", "rec3m", "rec5m", "objects");
  Totals all;
  for (int h = 0; h < n_houses && h < int(file->houses.size()); ++h) {
    const sim::House& house = file->houses[h];
    const sim::HouseScene scene = sim::HouseScene::Build(house);
    const sim::HouseMap nav = sim::HouseMap::Build(house);
    sim::HouseMapOptions o0;
    o0.robot_radius_m = 0.0;
    const sim::HouseMap truth = sim::HouseMap::Build(house, o0);
    const sim::HouseSensorLabels labels = sim::HouseSensorLabelsOf(scene);
    sim::HouseAgentPose start{nav.CellCentre(nav.NavigableCells().front()), 0.0, 0.0};
    if (house.has_agent_start && nav.IsNavigable(house.agent_start_F)) {
      start = {house.agent_start_F, house.agent_start_yaw_rad, 0.0};
    }
    scenegraph::EgocentricOptions eo;
    eo.segment_by_labels = !geometric;
    eo.pixel_stride = stride;
    eo.label_categories = labels.label_categories;
    eo.label_regions = labels.label_regions;
    scenegraph::NavigationMap map;
    Totals t;
    const Result<sim::HouseAgent> agent0 = sim::HouseAgent::Create(nav, start);
    if (!agent0.ok()) {
      std::fprintf(stderr, "error: %s\n", agent0.status().message().c_str());
      return 1;
    }
    sim::HouseAgent agent = *agent0;
    RandomGenerator rng(uint64_t(1000 + h));
    const int n_views = walk > 0 ? walk + 1 : 12;
    for (int k = 0; k < n_views; ++k) {
      sim::HouseAgentPose p = start;
      if (walk > 0) {
        if (k > 0) {
          const double u = rng.Uniform();
          agent.Step(u < 0.6   ? sim::HouseAction::kMoveForward
                     : u < 0.8 ? sim::HouseAction::kTurnLeft
                               : sim::HouseAction::kTurnRight);
        }
        p = agent.pose();
      } else {
        p.yaw_rad += k * std::numbers::pi / 6;
      }
      sim::HouseRenderOptions ro;
      ro.seed = uint64_t(k);
      const sim::HouseObservation obs = sim::RenderHouse(scene, p, ro);
      const double t0 = ThreadCpuMs();
      const Result<scenegraph::EgocentricView> view =
          scenegraph::PerceiveEgocentric(obs.cloud, obs.camera, eo);
      const double t1 = ThreadCpuMs();
      if (!view.ok()) {
        std::fprintf(stderr, "error: %s\n", view.status().message().c_str());
        return 1;
      }
      map.Integrate(*view, obs.camera);
      const double t2 = ThreadCpuMs();
      ++t.frames;
      t.perceive_ms += t1 - t0;
      t.integrate_ms += t2 - t1;
      t.max_perceive_ms = std::max(t.max_perceive_ms, t1 - t0);
    }
    for (int r = 0; r < map.height(); ++r) {
      for (int c = 0; c < map.width(); ++c) {
        const Vector2 q = map.CellCentre({c, r});
        const scenegraph::MapCell s = map.At(scenegraph::MapIndex{c, r});
        if (s == scenegraph::MapCell::kFree) ++t.free, t.free_ok += truth.IsNavigable(q);
        if (s == scenegraph::MapCell::kOccupied) ++t.occ, t.occ_ok += BlockedNear(truth, q, 0.18);
      }
    }
    const int room = house.RoomAt(start.p_F);
    for (const solvers::GridCell& c : nav.NavigableCells()) {
      const Vector2 q = nav.CellCentre(c);
      if (house.RoomAt(q) != room) continue;
      const double d = (q - start.p_F).norm();
      const bool ok = map.At(q) == scenegraph::MapCell::kFree;
      if (d <= 3.0) ++t.near3, t.near3_ok += ok;
      if (d <= 5.0) ++t.near5, t.near5_ok += ok;
    }
    for (const scenegraph::MapObject& o : map.objects()) {
      ++t.objects;
      if (o.label == 0 || scene.instances()[o.label - 1].surface != sim::HouseSurface::kObject)
        continue;
      const sim::HouseObject& truth_o = house.objects[scene.instances()[o.label - 1].index];
      t.objects_ok += o.category == truth_o.type &&
                      SignedDistanceToPolygon(truth_o.Footprint(), o.p_W.head<2>()) <= 0.3;
    }
    if (!png_dir.empty()) {
      std::filesystem::create_directories(png_dir);
      scenegraph::NavigationMapImageOptions io;
      io.regions = true;
      io.crop_to_seen = true;
      const Status s =
          WritePng(std::filesystem::path(png_dir) / ("map-" + std::to_string(h) + ".png"),
                   scenegraph::DrawNavigationMap(map, io));
      if (!s.ok()) std::fprintf(stderr, "warning: %s\n", s.message().c_str());
    }
    std::printf("%5d %6d %9.2f %9.2f %8.4f %8.4f %8s %8s %4ld/%-4ld\n", h, t.frames,
                t.perceive_ms / t.frames, t.integrate_ms / t.frames, double(t.free_ok) / t.free,
                double(t.occ_ok) / std::max(1L, t.occ), Recall(t.near3_ok, t.near3, walk).c_str(),
                Recall(t.near5_ok, t.near5, walk).c_str(), t.objects_ok, t.objects);
    all.frames += t.frames;
    all.perceive_ms += t.perceive_ms;
    all.integrate_ms += t.integrate_ms;
    all.max_perceive_ms = std::max(all.max_perceive_ms, t.max_perceive_ms);
    all.free += t.free, all.free_ok += t.free_ok, all.occ += t.occ, all.occ_ok += t.occ_ok;
    all.near3 += t.near3, all.near3_ok += t.near3_ok, all.near5 += t.near5;
    all.near5_ok += t.near5_ok, all.objects += t.objects, all.objects_ok += t.objects_ok;
  }
  std::printf("%5s %6d %9.2f %9.2f %8.4f %8.4f %8s %8s %4ld/%-4ld  (max perceive %.1f ms)\n", "all",
              all.frames, all.perceive_ms / all.frames, all.integrate_ms / all.frames,
              double(all.free_ok) / all.free, double(all.occ_ok) / std::max(1L, all.occ),
              Recall(all.near3_ok, all.near3, walk).c_str(),
              Recall(all.near5_ok, all.near5, walk).c_str(), all.objects_ok, all.objects,
              all.max_perceive_ms);
  return 0;
}

}  // namespace
}  // namespace spatialcot

int main(int argc, char** argv) { return spatialcot::Run(argc, argv); }
