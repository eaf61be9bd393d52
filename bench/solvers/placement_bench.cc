// Placement refinement benchmark: seeded generated problems per object count, solved by Ceres,
// Ipopt and auto; every answer goes through the exact check. Also dumps the problems (JSON
// lines) for the SciPy SLSQP comparison (slsqp_compare.py) and checks SLSQP's answers exactly.
//
//   placement_bench [--sizes 3,5,10,20,40] [--count 1000] [--seed 1]
//                   [--solvers ceres,ipopt,auto,fast,auto-nofast] [--set normal|hard] [--verbose]
//                   [--subset slsqp_results.jsonl] (only the problems SLSQP solved)
//                   [--repeat N] (solve each problem N times: profiling)
//                   [--dump problems.jsonl] [--check-slsqp slsqp_results.jsonl]
//                   [--rotation auto|fixed|allowed] (RefineOptions::rotation; default auto)
//                   [--rotation-solver auto|ceres|ipopt] (RefineOptions::rotation_solver)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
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

// Problem i of a size: even i "normal" (15-35 % covered, candidates 0-5 cm off), odd i "hard"
// (40-50 % covered, candidates 10-15 cm off); 10 % infeasible by construction.
GeneratedPlacementProblem MakeProblem(int size, int i, uint64_t seed) {
  RandomGenerator rng = RandomGenerator(seed).Fork(static_cast<uint64_t>(size) * 100000 + i);
  PlacementGeneratorOptions o;
  o.num_objects = size;
  const bool hard = i % 2 == 1;
  o.coverage = hard ? rng.Uniform(0.40, 0.50) : rng.Uniform(0.15, 0.35);
  o.candidate_offset_min_m = hard ? 0.10 : 0.0;
  o.candidate_offset_max_m = hard ? 0.15 : 0.05;
  o.num_relations = std::max(1, size / 5);
  o.infeasible_probability = 0.1;
  return GeneratePlacementProblem(o, rng);
}

struct Stats {
  int feasible_problems = 0, solved_exact = 0, infeasible_problems = 0, infeasible_reported = 0;
  int wrong = 0;   // reported feasible but failing the exact check (must stay 0)
  int turned = 0;  // answers that turn some object
  // Infeasible-by-construction problems (at their yaws) solved exactly by turning.
  int infeasible_turned = 0;
  std::vector<double> times_feasible;
  // Mean distance of the movable objects from their candidates, per exactly solved problem.
  std::vector<double> moved_m;
};

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes = {3, 5, 10, 20, 40};
  int count = 1000;
  uint64_t seed = 1;
  std::vector<std::string> solvers = {"ceres", "ipopt", "auto"};
  std::string dump, check_slsqp;
  bool verbose = false;
  int repeat = 1;          // solves per problem (profiling; the time reported is per solve)
  std::string subset;      // solve only the (size, index) pairs listed in this JSON-lines file
  std::string set_filter;  // "normal" / "hard" / "" (both)
  std::string rotation = "auto";
  std::string rotation_solver = "auto";
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    auto next = [&]() -> std::string { return a + 1 < argc ? argv[++a] : ""; };
    if (arg == "--sizes") {
      sizes.clear();
      for (const auto& s : Split(next())) sizes.push_back(std::stoi(s));
    } else if (arg == "--count") {
      count = std::stoi(next());
    } else if (arg == "--seed") {
      seed = std::stoull(next());
    } else if (arg == "--solvers") {
      solvers = Split(next());
    } else if (arg == "--dump") {
      dump = next();
    } else if (arg == "--subset") {
      subset = next();
    } else if (arg == "--repeat") {
      repeat = std::max(1, std::stoi(next()));
    } else if (arg == "--verbose") {
      verbose = true;
    } else if (arg == "--set") {
      set_filter = next();
    } else if (arg == "--rotation") {
      rotation = next();
    } else if (arg == "--rotation-solver") {
      rotation_solver = next();
    } else if (arg == "--check-slsqp") {
      check_slsqp = next();
    } else {
      std::cerr << "unknown argument " << arg << "\n";
      return 2;
    }
  }
  if (!dump.empty()) {
    std::ofstream out(dump);
    for (int size : sizes) {
      for (int i = 0; i < count; ++i) {
        const auto g = MakeProblem(size, i, seed);
        Json j;
        j["size"] = size;
        j["index"] = i;
        j["hard"] = i % 2 == 1;
        j["feasible_by_construction"] = g.feasible;
        j["problem"] = ToJson(g.problem);
        out << j.dump() << "\n";
      }
    }
    std::cout << "wrote " << dump << "\n";
    if (solvers.empty() || solvers[0] == "none") return 0;
  }
  if (!check_slsqp.empty()) {
    // Each line: {"size", "index", "poses": [[x, y], ...], "time_ms", "success"}.
    std::ifstream in(check_slsqp);
    std::string line;
    std::map<std::pair<int, bool>, Stats> st;
    while (std::getline(in, line)) {
      const Json j = Json::parse(line);
      const int size = j["size"], i = j["index"];
      const auto g = MakeProblem(size, i, seed);
      Stats& s = st[{size, i % 2 == 1}];
      if (!g.feasible) continue;
      ++s.feasible_problems;
      std::vector<Pose2> poses;
      for (size_t k = 0; k < g.problem.objects.size(); ++k) {
        const auto& o = g.problem.objects[k];
        const Pose2 base = o.movable ? o.candidate_pose : o.current_pose;
        poses.push_back(
            {j["poses"][k][0].get<double>(), j["poses"][k][1].get<double>(), base.yaw_rad});
      }
      if (CheckPlacement(g.problem, poses).empty()) {
        ++s.solved_exact;
        s.moved_m.push_back(MeanMoved(g.problem, poses));
      }
      s.times_feasible.push_back(j["time_ms"].get<double>());
    }
    std::printf(
        "| solver | objects | set | feasible problems | exactly feasible | median ms | p90 ms | "
        "mean moved mm |\n|---|---|---|---|---|---|---|---|\n");
    for (const auto& [key, s] : st) {
      std::printf("| slsqp | %d | %s | %d | %.1f %% | %.2f | %.2f | %.1f |\n", key.first,
                  key.second ? "hard" : "normal", s.feasible_problems,
                  100.0 * s.solved_exact / std::max(1, s.feasible_problems),
                  Percentile(s.times_feasible, 0.5), Percentile(s.times_feasible, 0.9),
                  1e3 * Mean(s.moved_m));
    }
    return 0;
  }
  std::set<std::pair<int, int>> only;
  if (!subset.empty()) {
    std::ifstream in(subset);
    std::string line;
    while (std::getline(in, line)) {
      const Json j = Json::parse(line);
      only.insert({j["size"].get<int>(), j["index"].get<int>()});
    }
  }
  std::printf(
      "| solver | objects | set | feasible problems | exactly feasible | infeasible problems | "
      "reported infeasible | wrong | median CPU ms | p90 CPU ms | max CPU ms | mean moved mm | "
      "turned answers | infeasible at their yaws, solved turned |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& solver : solvers) {
    RefineOptions options;
    // "auto-nofast": the previous auto pipeline (Ceres, construction, Ipopt) for comparison.
    const bool nofast = solver == "auto-nofast";
    options.solver = ParseSolverKind(nofast ? "auto" : solver).value();
    options.fast_stage = !nofast;
    options.rotation = ParseRotationMode(rotation).value();
    options.rotation_solver = ParseSolverKind(rotation_solver).value();
    for (int size : sizes) {
      Stats by_set[2];
      for (int i = 0; i < count; ++i) {
        if ((set_filter == "normal" && i % 2 == 1) || (set_filter == "hard" && i % 2 == 0)) {
          continue;
        }
        if (!only.empty() && !only.count({size, i})) continue;
        const auto g = MakeProblem(size, i, seed);
        Stats& s = by_set[i % 2];
        const double t0 = CpuMs();
        auto r = Refine(g.problem, options);
        for (int rep = 1; rep < repeat; ++rep) r = Refine(g.problem, options);
        const double ms = (CpuMs() - t0) / repeat;
        const bool claims = r.ok();
        const bool exact = claims && CheckPlacement(g.problem, r->poses).empty();
        if (claims && !exact) ++s.wrong;
        if (claims && r->summary.turned_objects > 0) ++s.turned;
        if (!g.feasible && exact) ++s.infeasible_turned;
        if (verbose) {
          std::fprintf(stderr, "%s %d #%d %s %.3f ms: %s\n", solver.c_str(), size, i,
                       g.feasible ? "feasible" : "infeasible", ms,
                       claims ? r->summary.BriefReport().c_str() : r.status().message().c_str());
        }
        if (g.feasible) {
          ++s.feasible_problems;
          if (exact) {
            ++s.solved_exact;
            s.moved_m.push_back(MeanMoved(g.problem, r->poses));
          }
          s.times_feasible.push_back(ms);
        } else {
          ++s.infeasible_problems;
          if (!claims && r.status().code() == StatusCode::kInfeasible) ++s.infeasible_reported;
        }
      }
      for (int set = 0; set < 2; ++set) {
        const Stats& s = by_set[set];
        std::printf(
            "| %s | %d | %s | %d | %.1f %% | %d | %d | %d | %.3f | %.3f | %.2f | %.1f | %d | %d "
            "|\n",
            solver.c_str(), size, set ? "hard" : "normal", s.feasible_problems,
            100.0 * s.solved_exact / std::max(1, s.feasible_problems), s.infeasible_problems,
            s.infeasible_reported, s.wrong, Percentile(s.times_feasible, 0.5),
            Percentile(s.times_feasible, 0.9), Percentile(s.times_feasible, 1.0),
            1e3 * Mean(s.moved_m), s.turned, s.infeasible_turned);
        std::fflush(stdout);
      }
    }
  }
  return 0;
}
