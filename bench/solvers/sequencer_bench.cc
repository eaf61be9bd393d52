// Rearrangement sequencing benchmark: seeded crowded tables (GeneratePlacementProblem's
// ground-truth layouts are the targets) scrambled by random collision-free moves; each is
// sequenced back (SequenceRearrangement) and every plan replayed with CheckMove. Reports the
// solved share, plan length, buffer moves and their travel, and CPU time per problem. The
// program uses the public API only, so one binary compares two builds of the solvers library
// (LD_LIBRARY_PATH).
//
//   sequencer_bench [--sizes 5,10,20] [--count 200] [--seed 1] [--scramble 1.0]
//                   [--list FILE] (one line per problem: size, index, sequenced, CPU ms, moves)
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "bench_util.h"
#include "spatialcot/core/random.h"
#include "spatialcot/solvers/placement.h"
#include "spatialcot/solvers/sequencer.h"

using namespace spatialcot;
using namespace spatialcot::solvers;

namespace {

using spatialcot::bench::CpuMs;
using spatialcot::bench::Percentile;

std::vector<int> SplitInts(const std::string& s) {
  std::vector<int> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(std::stoi(item));
  return out;
}

// Target: a generated ground-truth layout (40-50 % of the table covered). Current: the target
// after round(scramble * n) random moves, each to a uniformly drawn spot free with the clearance.
bool MakeScene(int size, int i, uint64_t seed, double scramble, TabletopScene* current,
               TabletopScene* target) {
  RandomGenerator rng = RandomGenerator(seed).Fork(static_cast<uint64_t>(size) * 100000 + i);
  PlacementGeneratorOptions o;
  o.num_objects = size;
  o.coverage = rng.Uniform(0.40, 0.50);
  o.fixed_fraction = 0.0;
  o.num_relations = 0;
  const GeneratedPlacementProblem g = GeneratePlacementProblem(o, rng);
  if (!g.feasible) return false;
  target->table.polygon_T = g.problem.region;
  target->objects.clear();
  for (size_t k = 0; k < g.problem.objects.size(); ++k) {
    const PlacementObject& p = g.problem.objects[k];
    TableObject t;
    t.id = p.id;
    t.category = "object";
    t.shape = p.footprint.shape;
    t.size_m = Vector3(p.footprint.size_m.x(), p.footprint.size_m.y(), 0.05);
    t.pose = g.ground_truth[k];
    target->objects.push_back(t);
  }
  *current = *target;
  const auto [lo, hi] = PolygonBounds(current->table.polygon_T);
  const int moves = static_cast<int>(scramble * size + 0.5);
  for (int m = 0; m < moves; ++m) {
    TableObject& obj = current->objects[static_cast<size_t>(rng.UniformInt(0, size - 1))];
    for (int attempt = 0; attempt < 200; ++attempt) {
      PlannedMove mv;
      mv.object_id = obj.id;
      mv.from = obj.pose;
      mv.to = Pose2{rng.Uniform(lo.x(), hi.x()), rng.Uniform(lo.y(), hi.y()), obj.pose.yaw_rad};
      if (CheckMove(*current, mv, o.clearance_m).ok()) {
        obj.pose = mv.to;
        break;
      }
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes = {5, 10, 20};
  int count = 200;
  uint64_t seed = 1;
  double scramble = 1.0;
  std::string list_path;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    auto next = [&]() -> std::string {
      if (a + 1 >= argc) {
        std::cerr << arg << " needs a value\n";
        std::exit(2);
      }
      return argv[++a];
    };
    if (arg == "--sizes") {
      sizes = SplitInts(next());
    } else if (arg == "--count") {
      count = std::stoi(next());
    } else if (arg == "--seed") {
      seed = std::stoull(next());
    } else if (arg == "--scramble") {
      scramble = std::stod(next());
    } else if (arg == "--list") {
      list_path = next();
    } else {
      std::cerr << "usage: sequencer_bench [--sizes 5,10,20] [--count 200] [--seed 1] "
                   "[--scramble 1.0] [--list FILE]\n";
      return 2;
    }
  }
  std::printf(
      "| objects | problems | sequenced | replay ok | mean moves | buffer moves | mean buffer "
      "travel mm | median CPU ms | p90 CPU ms | max CPU ms |\n|---|---|---|---|---|---|---|---|---|"
      "---|\n");
  std::ofstream list;
  if (!list_path.empty()) list.open(list_path);
  for (const int size : sizes) {
    int problems = 0, sequenced = 0, replay_ok = 0, moves_total = 0, buffers = 0;
    double buffer_travel = 0.0;
    std::vector<double> times;
    std::vector<std::string> failures;
    for (int i = 0; i < count; ++i) {
      TabletopScene current, target;
      if (!MakeScene(size, i, seed, scramble, &current, &target)) continue;
      ++problems;
      const double t0 = CpuMs();
      const auto plan = SequenceRearrangement(current, target);
      times.push_back(CpuMs() - t0);
      if (list.is_open()) {
        list << size << " " << i << " " << plan.ok() << " " << times.back() << " "
             << (plan.ok() ? plan->size() : 0) << "\n";
      }
      if (!plan.ok()) {
        if (failures.size() < 3) failures.push_back(plan.status().message());
        continue;
      }
      ++sequenced;
      moves_total += static_cast<int>(plan->size());
      TabletopScene s = current;
      bool ok = true;
      for (const PlannedMove& m : *plan) {
        if (m.reason.rfind("buffer", 0) == 0) {
          ++buffers;
          buffer_travel += (m.to.p() - m.from.p()).norm();
        }
        ok = ok && CheckMove(s, m).ok();
        if (!ok) break;
        s = *ApplyMove(s, m);
      }
      replay_ok += ok ? 1 : 0;
    }
    std::printf("| %d | %d | %d | %d | %.2f | %d | %.1f | %.3f | %.3f | %.3f |\n", size, problems,
                sequenced, replay_ok, sequenced ? double(moves_total) / sequenced : 0.0, buffers,
                buffers ? 1e3 * buffer_travel / buffers : 0.0, Percentile(times, 0.5),
                Percentile(times, 0.9),
                times.empty() ? 0.0 : *std::max_element(times.begin(), times.end()));
    for (const auto& f : failures)
      std::fprintf(stderr, "  %d objects, not sequenced: %s\n", size, f.c_str());
  }
  return 0;
}
