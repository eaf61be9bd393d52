// Rotation benchmark: problems feasible only when some object turns (GenerateRotationProblem),
// each verified twice: its ground truth passes the exact check, and the fixed-yaw refinement
// (RefineOptions::rotation = kFixed, the full auto pipeline) finds no layout; those it does solve
// are counted apart. Then each solver configuration refines the verified set; every answer goes
// through the exact check. CPU time of this thread.
//
//   rotation_bench [--count 100] [--seed 1] [--kinds
//   turned:5,turned:10,turned:20,shelf:4,diagonal:1]
//                  [--configs default,se2-ceres,se2-ipopt,se2-auto] [--verbose]
//                  [--dump problems.jsonl]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "bench_util.h"
#include "spatialcot/core/io.h"
#include "spatialcot/core/random.h"
#include "spatialcot/solvers/placement.h"

using namespace spatialcot;
using namespace spatialcot::solvers;

namespace {

using spatialcot::bench::CpuMs;
using spatialcot::bench::Mean;
using spatialcot::bench::MeanMoved;
using spatialcot::bench::Percentile;
using spatialcot::bench::Split;

uint64_t Fnv(const std::string& s) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

RotationProblemKind KindOf(const std::string& name) {
  if (name == "turned") return RotationProblemKind::kTurned;
  if (name == "shelf") return RotationProblemKind::kShelf;
  if (name == "diagonal") return RotationProblemKind::kDiagonal;
  std::cerr << "unknown kind " << name << "\n";
  std::exit(2);
}

// "default": Refine with the library's defaults (rotation auto); "auto-far": with the far-move
// trigger at kFarMoveM; "se2-<solver>": rotation allowed with that SE(2) solver; "fixed":
// rotation off.
// The far-move trigger the "far" set and the "auto-far" config use (RefineOptions'
// rotation_trigger_move_m is off by default): a move as long as a quarter turn costs.
constexpr double kFarMoveM = 0.15;

RefineOptions OptionsOf(const std::string& config) {
  RefineOptions o;
  if (config == "default") return o;
  if (config == "auto-far") {  // rotation auto, also turning when a fixed-yaw move is far
    o.rotation_trigger_move_m = kFarMoveM;
    return o;
  }
  if (config == "fixed") {
    o.rotation = RotationMode::kFixed;
    return o;
  }
  if (config.rfind("se2-", 0) == 0) {
    o.rotation = RotationMode::kAllowed;
    o.rotation_solver = ParseSolverKind(config.substr(4)).value();
    return o;
  }
  if (config.rfind("auto-", 0) == 0) {  // rotation auto with that SE(2) solver
    o.rotation_solver = ParseSolverKind(config.substr(5)).value();
    return o;
  }
  std::cerr << "unknown config " << config << "\n";
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  int count = 100;
  uint64_t seed = 1;
  std::vector<std::string> kinds = Split("turned:5,turned:10,turned:20,shelf:4,diagonal:1", ',');
  std::vector<std::string> configs = Split("default,auto-far,se2-ceres,se2-ipopt,se2-auto", ',');
  bool verbose = false;
  std::string dump;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    auto next = [&]() -> std::string { return a + 1 < argc ? argv[++a] : ""; };
    if (arg == "--count") {
      count = std::stoi(next());
    } else if (arg == "--seed") {
      seed = std::stoull(next());
    } else if (arg == "--kinds") {
      kinds = Split(next(), ',');
    } else if (arg == "--configs") {
      configs = Split(next(), ',');
    } else if (arg == "--verbose") {
      verbose = true;
    } else if (arg == "--dump") {
      dump = next();
    } else {
      std::cerr << "unknown argument " << arg << "\n";
      return 2;
    }
  }
  std::ofstream dump_out;
  if (!dump.empty()) dump_out.open(dump);
  std::printf(
      "| kind | objects | generated | ground truth fails check | fixed yaw solves (mean moved "
      "mm) | only when turned |\n|---|---|---|---|---|---|\n");
  struct Set {
    std::string kind;
    int n;
    std::vector<GeneratedPlacementProblem> problems;
    // Solved at fixed yaw only by moving some object farther than kFarMoveM, with
    // that answer's mean distance from the candidates.
    std::vector<GeneratedPlacementProblem> far;
    std::vector<double> far_fixed_moved;
  };
  std::vector<Set> sets;
  for (const std::string& spec : kinds) {
    const auto parts = Split(spec, ':');
    Set set{parts[0], parts.size() > 1 ? std::stoi(parts[1]) : 1, {}};
    int gt_fail = 0, fixed_solves = 0;
    std::vector<double> fixed_moved;
    RefineOptions fixed;
    fixed.rotation = RotationMode::kFixed;
    for (int i = 0; i < count; ++i) {
      RandomGenerator rng = RandomGenerator(seed).Fork(Fnv(spec) + i);
      GeneratedPlacementProblem g = GenerateRotationProblem(KindOf(set.kind), set.n, rng);
      if (!CheckPlacement(g.problem, g.ground_truth).empty()) {
        ++gt_fail;
        continue;
      }
      const auto r = Refine(g.problem, fixed);
      if (r.ok() && CheckPlacement(g.problem, r->poses).empty()) {
        ++fixed_solves;
        fixed_moved.push_back(MeanMoved(g.problem, r->poses));
        double max_move = 0.0;
        for (size_t k = 0; k < g.problem.objects.size(); ++k) {
          max_move = std::max(max_move,
                              (r->poses[k].p() - g.problem.objects[k].candidate_pose.p()).norm());
        }
        if (max_move > kFarMoveM) {
          set.far_fixed_moved.push_back(fixed_moved.back());
          set.far.push_back(std::move(g));
        }
        continue;
      }
      if (dump_out) {
        Json j;
        j["kind"] = set.kind;
        j["objects"] = set.n;
        j["index"] = i;
        j["problem"] = ToJson(g.problem);
        dump_out << j.dump() << "\n";
      }
      set.problems.push_back(std::move(g));
    }
    std::printf("| %s | %d | %d | %d | %d (%.1f) | %zu |\n", set.kind.c_str(), set.n, count,
                gt_fail, fixed_solves, 1e3 * Mean(fixed_moved), set.problems.size());
    sets.push_back(std::move(set));
  }
  std::printf(
      "\n| config | kind | objects | problems | solved exactly | wrong | median CPU ms | p90 CPU "
      "ms "
      "| max CPU ms | mean moved mm | mean max turn deg "
      "|\n|---|---|---|---|---|---|---|---|---|---|"
      "---|\n");
  for (const std::string& config : configs) {
    const RefineOptions options = OptionsOf(config);
    for (const Set& set : sets) {
      int solved = 0, wrong = 0;
      std::vector<double> times, moved, turn;
      for (size_t i = 0; i < set.problems.size(); ++i) {
        const GeneratedPlacementProblem& g = set.problems[i];
        const double t0 = CpuMs();
        const auto r = Refine(g.problem, options);
        times.push_back(CpuMs() - t0);
        const bool exact = r.ok() && CheckPlacement(g.problem, r->poses).empty();
        if (r.ok() && !exact) ++wrong;
        if (exact) {
          ++solved;
          moved.push_back(MeanMoved(g.problem, r->poses));
          turn.push_back(r->summary.max_turn_rad * 180.0 / M_PI);
        }
        if (verbose) {
          std::fprintf(stderr, "%s %s:%d #%zu %.2f ms: %s\n", config.c_str(), set.kind.c_str(),
                       set.n, i, times.back(),
                       r.ok() ? r->summary.BriefReport().c_str() : r.status().message().c_str());
        }
      }
      std::printf("| %s | %s | %d | %zu | %.1f %% | %d | %.2f | %.2f | %.2f | %.1f | %.1f |\n",
                  config.c_str(), set.kind.c_str(), set.n, set.problems.size(),
                  100.0 * solved / std::max<size_t>(1, set.problems.size()), wrong,
                  Percentile(times, 0.5), Percentile(times, 0.9), Percentile(times, 1.0),
                  1e3 * Mean(moved), Mean(turn));
      std::fflush(stdout);
    }
  }
  std::printf(
      "\n| config | kind | objects | solved at fixed yaw only far | answers turned | exactly "
      "feasible | mean moved mm at fixed yaw | mean moved mm | median CPU ms |\n"
      "|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& config : configs) {
    const RefineOptions options = OptionsOf(config);
    for (const Set& set : sets) {
      if (set.far.empty()) continue;
      int turned = 0, exact_n = 0;
      std::vector<double> moved, times;
      for (const GeneratedPlacementProblem& g : set.far) {
        const double t0 = CpuMs();
        const auto r = Refine(g.problem, options);
        times.push_back(CpuMs() - t0);
        if (!r.ok() || !CheckPlacement(g.problem, r->poses).empty()) continue;
        ++exact_n;
        if (r->summary.turned_objects > 0) ++turned;
        moved.push_back(MeanMoved(g.problem, r->poses));
      }
      std::printf("| %s | %s | %d | %zu | %d | %d | %.1f | %.1f | %.2f |\n", config.c_str(),
                  set.kind.c_str(), set.n, set.far.size(), turned, exact_n,
                  1e3 * Mean(set.far_fixed_moved), 1e3 * Mean(moved), Percentile(times, 0.5));
    }
  }
  return 0;
}
