// The solvers' handlers: an example placement problem from the benchmark generator, and one
// problem refined by the chosen solver with the exact check's violations before and after.
#include <stdexcept>

#include "api.h"
#include "spatialcot/core/random.h"
#include "spatialcot/solvers/placement.h"

namespace spatialcot::studio {
namespace {

Json ViolationsJson(const std::vector<solvers::Violation>& violations) {
  Json list = Json::array();
  for (const solvers::Violation& v : violations) {
    list.push_back({{"kind", v.kind}, {"a", v.a}, {"b", v.b}, {"amount_m", v.amount_m},
                    {"text", v.ToString()}});
  }
  return list;
}

}  // namespace

Reply SolversExample(const ApiContext&, const Json& body) {
  if (!body.is_object()) return Reply::Error(400, "invalid_argument", "expected a JSON object");
  solvers::PlacementGeneratorOptions o;
  STUDIO_ASSIGN_OR_REPLY(const int seed, IntField(body, "seed", 1));
  STUDIO_ASSIGN_OR_REPLY(o.num_objects, IntField(body, "objects", 8));
  STUDIO_ASSIGN_OR_REPLY(o.num_relations, IntField(body, "relations", 2));
  STUDIO_ASSIGN_OR_REPLY(o.coverage, NumberField(body, "coverage", o.coverage));
  if (seed < 0) return Reply::Error(400, "invalid_argument", "field 'seed': must be >= 0");
  if (o.num_objects < 1 || o.num_objects > 60) {
    return Reply::Error(400, "invalid_argument", "field 'objects': 1..60");
  }
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    return Reply::Error(400, "invalid_argument", e.what());
  }
  RandomGenerator rng(static_cast<uint64_t>(seed));
  const solvers::GeneratedPlacementProblem g = solvers::GeneratePlacementProblem(o, rng);
  return Reply::Ok(Json{{"problem", solvers::ToJson(g.problem)}, {"feasible_by_construction", g.feasible}});
}

Reply SolversRefine(const ApiContext&, const Json& body) {
  STUDIO_ASSIGN_OR_REPLY(const Json problem_json, ObjectField(body, "problem"));
  STUDIO_ASSIGN_OR_REPLY(const solvers::PlacementProblem problem,
                         solvers::PlacementProblemFromJson(problem_json));
  if (const Status valid = problem.Validate(); !valid.ok()) return Reply::From(valid);
  solvers::RefineOptions options;
  STUDIO_ASSIGN_OR_REPLY(const std::string solver, StringField(body, "solver", "auto"));
  STUDIO_ASSIGN_OR_REPLY(options.solver, solvers::ParseSolverKind(solver));
  STUDIO_ASSIGN_OR_REPLY(const int seed, IntField(body, "seed", 1));
  if (seed < 0) return Reply::Error(400, "invalid_argument", "field 'seed': must be >= 0");
  options.seed = static_cast<uint64_t>(seed);
  std::vector<Pose2> before;
  for (const solvers::PlacementObject& o : problem.objects) {
    before.push_back(o.movable ? o.candidate_pose : o.current_pose);
  }
  Json out{{"solver", solver},
           {"before", {{"poses", Json::array()}, {"violations", ViolationsJson(solvers::CheckPlacement(problem, before))}}}};
  for (const Pose2& p : before) out["before"]["poses"].push_back({p.x, p.y, p.yaw_rad});
  const Result<solvers::PlacementSolution> result = solvers::Refine(problem, options);
  if (!result.ok()) {
    if (result.status().code() != StatusCode::kInfeasible) return Reply::From(result.status());
    out["feasible"] = false;
    out["message"] = result.status().message();
    return Reply::Ok(out);
  }
  out["feasible"] = true;
  out["solution"] = solvers::ToJson(*result, problem);
  out["summary"] = solvers::ToJson(result->summary);
  out["after"] = {{"poses", Json::array()},
                  {"violations", ViolationsJson(solvers::CheckPlacement(problem, result->poses))}};
  for (const Pose2& p : result->poses) out["after"]["poses"].push_back({p.x, p.y, p.yaw_rad});
  return Reply::Ok(out);
}

}  // namespace spatialcot::studio
