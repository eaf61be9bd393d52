// `spatialcot path` (MovingAI grid queries, grid or OMPL planner) and `spatialcot refine`
// (placement problems, docs/solvers.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

#include "command.h"
#include "spatialcot/core/io.h"
#include "spatialcot/solvers/navigation.h"
#include "spatialcot/solvers/placement.h"

namespace spatialcot::apps {
namespace {

struct PathArgs {
  std::string map_path;
  std::string scen_path;
  int limit = 0;
  std::string planner = "ompl";
  double time_limit_s = 10.0;
  double robot_radius = 0.0;
  bool no_seed = false;
  double sampling_fraction = solvers::PathOptions{}.sampling_time_fraction;
  uint64_t seed = 1;
  std::string json_out;
};

Json CellJson(const solvers::GridCell& c) { return Json::array({c.col, c.row}); }

void RunPath(const PathArgs& args) {
  const solvers::OccupancyGrid grid = ValueOrFail(solvers::ReadMovingAiMap(args.map_path));
  std::vector<solvers::MovingAiQuery> queries =
      ValueOrFail(solvers::ReadMovingAiScenario(args.scen_path));
  if (args.limit > 0 && static_cast<int>(queries.size()) > args.limit) queries.resize(args.limit);
  solvers::PathOptions options;
  options.planner = ValueOrFail(solvers::ParsePathPlanner(args.planner), 2);
  options.time_limit_s = args.time_limit_s;
  options.robot_radius_m = args.robot_radius;
  options.seed = args.seed;
  options.seed_with_grid_path = !args.no_seed;
  options.sampling_time_fraction = args.sampling_fraction;
  try {
    options.Validate();
  } catch (const std::invalid_argument& e) {
    Fail(InvalidArgumentError(e.what()));
  }
  Json out_queries = Json::array();
  int solved = 0;
  double sum_ratio = 0.0, max_ratio = 0.0, sum_ms = 0.0;
  int ratio_count = 0;
  for (const auto& q : queries) {
    if (q.map_width != grid.width || q.map_height != grid.height) {
      Fail(InvalidArgumentError("scenario query for map " + q.map_name + " (" +
                                std::to_string(q.map_width) + "x" + std::to_string(q.map_height) +
                                ") does not match the map size " + std::to_string(grid.width) +
                                "x" + std::to_string(grid.height)));
    }
    const solvers::PathResult r =
        solvers::PlanPath(grid, grid.CellCenter(q.start), grid.CellCenter(q.goal), options);
    Json jq;
    jq["start"] = CellJson(q.start);
    jq["goal"] = CellJson(q.goal);
    jq["optimal"] = q.optimal_length;
    jq["status"] = solvers::PathStatusName(r.status);
    jq["time_ms"] = r.time_ms;
    jq["method"] = solvers::PathMethodName(r.method);
    if (std::isfinite(r.grid_length_m)) jq["grid_length"] = r.grid_length_m / grid.resolution_m;
    sum_ms += r.time_ms;
    if (r.solved()) {
      ++solved;
      jq["length"] = r.length_m / grid.resolution_m;
      if (q.optimal_length > 0.0) {
        const double ratio = r.length_m / grid.resolution_m / q.optimal_length;
        jq["ratio"] = ratio;
        sum_ratio += ratio;
        max_ratio = std::max(max_ratio, ratio);
        ++ratio_count;
      }
      Json w = Json::array();
      for (const auto& p : r.waypoints) w.push_back(Json::array({p.x(), p.y()}));
      jq["waypoints"] = w;
    } else {
      jq["length"] = nullptr;
      jq["message"] = r.message;
    }
    out_queries.push_back(jq);
  }
  Json out;
  out["map"] = args.map_path;
  out["scenario"] = args.scen_path;
  out["planner"] = args.planner;
  out["queries"] = out_queries;
  Json summary;
  summary["solved"] = solved;
  summary["total"] = static_cast<int>(queries.size());
  summary["mean_ratio"] = ratio_count > 0 ? sum_ratio / ratio_count : 0.0;
  summary["max_ratio"] = max_ratio;
  summary["mean_time_ms"] = queries.empty() ? 0.0 : sum_ms / queries.size();
  out["summary"] = summary;
  OkOrFail(WriteJsonFile(args.json_out, out));
  std::cout << args.planner << ": solved " << solved << "/" << queries.size() << ", mean ratio "
            << summary["mean_ratio"].get<double>() << ", max ratio " << max_ratio << ", mean time "
            << summary["mean_time_ms"].get<double>() << " ms\n";
}

struct RefineArgs {
  std::string problem_path;
  std::string solver = "auto";
  std::string rotation = "auto";
  std::string rotation_solver = "auto";
  double rotation_trigger_move_m = std::numeric_limits<double>::infinity();
  std::string json_out;
  uint64_t seed = 1;
};

bool IsJsonLines(const std::string& path) {
  return path == "-" || (path.size() > 6 && path.compare(path.size() - 6, 6, ".jsonl") == 0);
}

// One line of a batch: its result, or why it has none ({"line", "feasible": false, "status",
// "message"}). The same object as one problem's output otherwise, with "line" (1-based).
Json RefineLine(const std::string& line, int number, const solvers::RefineOptions& options) {
  Json out;
  const Result<Json> j = ParseJson(line, "line " + std::to_string(number));
  Result<solvers::PlacementProblem> problem =
      j.ok() ? solvers::PlacementProblemFromJson(*j) : Result<solvers::PlacementProblem>(j.status());
  if (problem.ok()) {
    if (const Status valid = problem->Validate(); !valid.ok()) problem = valid;
  }
  if (!problem.ok()) {
    out["feasible"] = false;
    out["status"] = std::string(StatusCodeName(problem.status().code()));
    out["message"] = problem.status().message();
  } else {
    const auto result = solvers::Refine(*problem, options);
    if (result.ok()) {
      out = solvers::ToJson(*result, *problem);
    } else {
      out["feasible"] = false;
      out["status"] = std::string(StatusCodeName(result.status().code()));
      out["message"] = result.status().message();
    }
  }
  out["line"] = number;
  return out;
}

// `refine PROBLEMS.jsonl --json OUT.jsonl`: one problem per line (empty lines skipped), one result
// per line in the same order, in one warm process (docs/solvers.md, "Batch refinement").
void RunRefineBatch(const RefineArgs& args, const solvers::RefineOptions& options) {
  std::string text;
  if (args.problem_path == "-") {
    std::ostringstream in;
    in << std::cin.rdbuf();
    text = in.str();
  } else {
    text = ValueOrFail(ReadTextFile(args.problem_path));
  }
  std::vector<std::pair<int, std::string>> lines;
  std::istringstream stream(text);
  int number = 0;
  for (std::string line; std::getline(stream, line);) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    lines.emplace_back(number, line);
  }
  // One thread: Ipopt's MUMPS (the sequential build Debian ships) is not reentrant.
  std::vector<Json> results;
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& [n, line] : lines) results.push_back(RefineLine(line, n, options));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::string out;
  int feasible = 0, infeasible = 0, invalid = 0;
  for (const Json& r : results) {
    out += r.dump() + "\n";
    if (r["feasible"].get<bool>()) {
      ++feasible;
    } else if (r["status"] == std::string(StatusCodeName(StatusCode::kInfeasible))) {
      ++infeasible;
    } else {
      ++invalid;
    }
  }
  if (args.json_out == "-") {
    std::cout << out;
  } else {
    OkOrFail(WriteFileAtomic(args.json_out, out));
  }
  (args.json_out == "-" ? std::cerr : std::cout)
      << results.size() << " problems: " << feasible << " feasible, " << infeasible
      << " infeasible, " << invalid << " not read; " << seconds << " s ("
      << (results.empty() ? 0.0 : 1000.0 * seconds / results.size()) << " ms per problem)\n";
  if (invalid > 0) {
    Fail(InvalidArgumentError(std::to_string(invalid) +
                                  " line(s) could not be read; their results say why"),
         2);
  }
}

void RunRefine(const RefineArgs& args) {
  solvers::RefineOptions options;
  options.solver = ValueOrFail(solvers::ParseSolverKind(args.solver));
  options.rotation = ValueOrFail(solvers::ParseRotationMode(args.rotation));
  options.rotation_solver = ValueOrFail(solvers::ParseSolverKind(args.rotation_solver));
  options.rotation_trigger_move_m = args.rotation_trigger_move_m;
  options.seed = args.seed;
  if (IsJsonLines(args.problem_path)) {
    RunRefineBatch(args, options);
    return;
  }
  const Json j = ValueOrFail(ReadJsonFile(args.problem_path));
  const solvers::PlacementProblem problem = ValueOrFail(solvers::PlacementProblemFromJson(j));
  const auto result = solvers::Refine(problem, options);
  Json out;
  if (result.ok()) {
    out = solvers::ToJson(*result, problem);
    OkOrFail(WriteJsonFile(args.json_out, out));
    std::cout << result->summary.BriefReport() << "\n";
    return;
  }
  if (result.status().code() == StatusCode::kInfeasible) {
    // An infeasible problem is an answer, written as such; the exit code says so too.
    out["feasible"] = false;
    out["status"] = std::string(StatusCodeName(result.status().code()));
    out["message"] = result.status().message();
    OkOrFail(WriteJsonFile(args.json_out, out));
  }
  Fail(result.status(), 2);
}

void RegisterSolverCommands(CLI::App& app) {
  auto path_args = std::make_shared<PathArgs>();
  CLI::App* path = app.add_subcommand("path", "Plan paths for MovingAI grid queries");
  path->add_option("--map", path_args->map_path, "MovingAI .map file")->required();
  path->add_option("--scen", path_args->scen_path, "MovingAI .scen file")->required();
  path->add_option("--limit", path_args->limit, "Only the first N queries (0 = all)");
  path->add_option("--planner", path_args->planner, "ompl or grid")
      ->check(CLI::IsMember({"ompl", "grid"}));
  path->add_option("--time-limit", path_args->time_limit_s,
                   "OMPL budget per query (planning and simplification), s");
  path->add_option("--robot-radius", path_args->robot_radius, "Robot radius, cells");
  path->add_option("--seed", path_args->seed, "OMPL seed");
  path->add_flag("--no-seed", path_args->no_seed,
                 "ompl: do not seed OMPL with the exact grid path (the sampling planner alone)");
  path->add_option("--sampling-fraction", path_args->sampling_fraction,
                   "ompl: share of the time limit for the sampling planner after the seeded path")
      ->check(CLI::Range(0.0, 1.0));
  path->add_option("--json", path_args->json_out, "Output JSON")->required();
  path->callback([path_args] { RunPath(*path_args); });

  auto refine_args = std::make_shared<RefineArgs>();
  CLI::App* refine = app.add_subcommand("refine", "Refine a placement problem (docs/solvers.md)");
  refine->add_option("problem", refine_args->problem_path,
                     "Placement problem JSON, or a .jsonl file (- for standard input) of one "
                     "problem per line: one result per line")
      ->required();
  refine->add_option("--solver", refine_args->solver, "auto (default), fast, ceres or ipopt")
      ->check(CLI::IsMember({"ceres", "ipopt", "auto", "fast"}));
  refine->add_option("--rotation", refine_args->rotation,
                     "auto (default: turn when no fixed-yaw answer exists, or with "
                     "--rotation-trigger-move when it moves far), fixed or allowed "
                     "(docs/solvers.md, Rotation)")
      ->check(CLI::IsMember({"auto", "fixed", "allowed"}));
  refine->add_option("--rotation-solver", refine_args->rotation_solver,
                     "Solver of the turning refinement: auto (Ceres, then Ipopt), ceres or ipopt")
      ->check(CLI::IsMember({"auto", "ceres", "ipopt"}));
  refine->add_option("--rotation-trigger-move", refine_args->rotation_trigger_move_m,
                     "auto: also try turning when the fixed-yaw answer moves an object farther "
                     "than this (m; default: never, e.g. 0.15)")
      ->check(CLI::PositiveNumber);
  refine->add_option("--seed", refine_args->seed, "Seed of the restarts");
  refine->add_option("--json", refine_args->json_out,
                     "Output JSON (JSON Lines for a batch; - for standard output)")
      ->required();
  refine->callback([refine_args] { RunRefine(*refine_args); });
}

SPATIALCOT_REGISTER_COMMANDS(30, RegisterSolverCommands);

}  // namespace
}  // namespace spatialcot::apps
