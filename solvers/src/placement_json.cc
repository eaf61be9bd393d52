#include <cmath>

#include "spatialcot/solvers/placement.h"

namespace spatialcot::solvers {
namespace {

Json PoseJson(const Pose2& p) { return {{"x", p.x}, {"y", p.y}, {"yaw_rad", p.yaw_rad}}; }

Result<Pose2> PoseFromJson(const Json& j, const std::string& where) {
  if (!j.is_object()) return InvalidArgumentError(where + ": expected {\"x\", \"y\", \"yaw_rad\"}");
  Pose2 p;
  for (const char* key : {"x", "y"}) {
    if (!j.contains(key) || !j[key].is_number()) {
      return InvalidArgumentError(where + "." + key + ": expected a number");
    }
  }
  p.x = j["x"].get<double>();
  p.y = j["y"].get<double>();
  if (j.contains("yaw_rad")) {
    if (!j["yaw_rad"].is_number())
      return InvalidArgumentError(where + ".yaw_rad: expected a number");
    p.yaw_rad = j["yaw_rad"].get<double>();
  }
  return p;
}

Result<Vector2> PointFromJson(const Json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number()) {
    return InvalidArgumentError(where + ": expected [x, y]");
  }
  return Vector2(j[0].get<double>(), j[1].get<double>());
}

}  // namespace

Json ToJson(const PlacementProblem& problem) {
  Json j;
  Json region = Json::array();
  for (const auto& v : problem.region) region.push_back({v.x(), v.y()});
  j["region"] = region;
  j["clearance_m"] = problem.clearance_m;
  Json objs = Json::array();
  for (const auto& o : problem.objects) {
    Json jo;
    jo["id"] = o.id;
    jo["shape"] = o.footprint.shape == ShapeType::kCylinder ? "cylinder" : "box";
    jo["size_m"] = {o.footprint.size_m.x(), o.footprint.size_m.y()};
    jo["current_pose"] = PoseJson(o.current_pose);
    jo["candidate_pose"] = PoseJson(o.candidate_pose);
    jo["movable"] = o.movable;
    if (!o.may_turn) jo["may_turn"] = false;
    objs.push_back(jo);
  }
  j["objects"] = objs;
  Json cons = Json::array();
  for (const auto& c : problem.constraints) cons.push_back(ToJson(c));
  j["constraints"] = cons;
  return j;
}

Result<PlacementProblem> PlacementProblemFromJson(const Json& j) {
  if (!j.is_object()) return InvalidArgumentError("placement problem: expected a JSON object");
  PlacementProblem p;
  if (!j.contains("region") || !j["region"].is_array()) {
    return InvalidArgumentError("placement problem: 'region' must be a list of [x, y]");
  }
  for (size_t i = 0; i < j["region"].size(); ++i) {
    SPATIALCOT_ASSIGN_OR_RETURN(const Vector2 v,
                                PointFromJson(j["region"][i], "region[" + std::to_string(i) + "]"));
    p.region.push_back(v);
  }
  if (j.contains("clearance_m")) {
    if (!j["clearance_m"].is_number())
      return InvalidArgumentError("clearance_m: expected a number");
    p.clearance_m = j["clearance_m"].get<double>();
  }
  if (!j.contains("objects") || !j["objects"].is_array()) {
    return InvalidArgumentError("placement problem: 'objects' must be a list");
  }
  for (size_t i = 0; i < j["objects"].size(); ++i) {
    const Json& jo = j["objects"][i];
    const std::string where = "objects[" + std::to_string(i) + "]";
    if (!jo.is_object()) return InvalidArgumentError(where + ": expected an object");
    PlacementObject o;
    if (!jo.contains("id") || !jo["id"].is_string())
      return InvalidArgumentError(where + ".id: expected a string");
    o.id = jo["id"].get<std::string>();
    // Json::value throws when the member has another type (found by fuzzing): test it first.
    if (jo.contains("shape") && !jo["shape"].is_string())
      return InvalidArgumentError(where + ".shape: expected 'box' or 'cylinder'");
    const std::string shape = jo.value("shape", std::string("box"));
    if (shape != "box" && shape != "cylinder") {
      return InvalidArgumentError(where + ".shape: expected 'box' or 'cylinder'");
    }
    if (!jo.contains("size_m")) return InvalidArgumentError(where + ".size_m: missing");
    SPATIALCOT_ASSIGN_OR_RETURN(const Vector2 size, PointFromJson(jo["size_m"], where + ".size_m"));
    o.footprint =
        shape == "cylinder" ? Footprint::Disc(size.x()) : Footprint::Box(size.x(), size.y());
    if (!jo.contains("current_pose")) return InvalidArgumentError(where + ".current_pose: missing");
    SPATIALCOT_ASSIGN_OR_RETURN(o.current_pose,
                                PoseFromJson(jo["current_pose"], where + ".current_pose"));
    o.candidate_pose = o.current_pose;
    if (jo.contains("candidate_pose")) {
      SPATIALCOT_ASSIGN_OR_RETURN(o.candidate_pose,
                                  PoseFromJson(jo["candidate_pose"], where + ".candidate_pose"));
    }
    if (jo.contains("movable")) {
      if (!jo["movable"].is_boolean())
        return InvalidArgumentError(where + ".movable: expected a boolean");
      o.movable = jo["movable"].get<bool>();
    }
    if (jo.contains("may_turn")) {
      if (!jo["may_turn"].is_boolean())
        return InvalidArgumentError(where + ".may_turn: expected a boolean");
      o.may_turn = jo["may_turn"].get<bool>();
    }
    p.objects.push_back(o);
  }
  if (j.contains("constraints")) {
    if (!j["constraints"].is_array()) return InvalidArgumentError("constraints: expected a list");
    for (size_t i = 0; i < j["constraints"].size(); ++i) {
      auto c = PredicateFromJson(j["constraints"][i]);
      if (!c.ok()) return c.status().WithContext("constraints[" + std::to_string(i) + "]");
      p.constraints.push_back(*c);
    }
  }
  SPATIALCOT_RETURN_IF_ERROR(p.Validate());
  return p;
}

Json ToJson(const RefineSummary& s) {
  return {{"feasible", s.feasible},         {"max_violation_m", s.max_violation_m},
          {"iterations", s.iterations},     {"restarts", s.restarts},
          {"time_ms", s.time_ms},           {"solver_used", s.solver_used},
          {"termination", s.termination},   {"message", s.message},
          {"max_turn_rad", s.max_turn_rad}, {"turned_objects", s.turned_objects}};
}

Json ToJson(const PlacementSolution& solution, const PlacementProblem& problem) {
  Json j;
  j["feasible"] = solution.summary.feasible;
  j["summary"] = ToJson(solution.summary);
  Json poses = Json::array();
  for (size_t k = 0; k < solution.poses.size() && k < problem.objects.size(); ++k) {
    Json jp = PoseJson(solution.poses[k]);
    jp["id"] = problem.objects[k].id;
    const Pose2& ref = problem.objects[k].movable ? problem.objects[k].candidate_pose
                                                  : problem.objects[k].current_pose;
    jp["moved_from_candidate_m"] = (solution.poses[k].p() - ref.p()).norm();
    jp["turned_from_candidate_rad"] =
        std::remainder(solution.poses[k].yaw_rad - ref.yaw_rad, 2 * M_PI);
    poses.push_back(jp);
  }
  j["poses"] = poses;
  return j;
}

}  // namespace spatialcot::solvers
