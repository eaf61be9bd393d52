#include "spatialcot/core/tabletop.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <set>
#include <stdexcept>

namespace spatialcot {

Polygon2 TableObject::Outline(int segments) const {
  return FootprintOutline(footprint(), pose, segments);
}

double TableObject::BoundingRadius() const {
  if (shape == ShapeType::kCylinder) return 0.5 * size_m.x();
  return 0.5 * size_m.head<2>().norm();
}

const TableObject* TabletopScene::Find(const std::string& id) const {
  for (const auto& o : objects)
    if (o.id == id) return &o;
  return nullptr;
}
TableObject* TabletopScene::Find(const std::string& id) {
  for (auto& o : objects)
    if (o.id == id) return &o;
  return nullptr;
}
const TableObject& TabletopScene::Get(const std::string& id) const {
  const TableObject* o = Find(id);
  if (o == nullptr) throw std::out_of_range("TabletopScene::Get: no object with id '" + id + "'");
  return *o;
}
TableObject& TabletopScene::Get(const std::string& id) {
  TableObject* o = Find(id);
  if (o == nullptr) throw std::out_of_range("TabletopScene::Get: no object with id '" + id + "'");
  return *o;
}

double TabletopScene::BaseHeight(const std::string& id) const {
  double h = 0.0;
  const TableObject* o = &Get(id);
  for (size_t depth = 0; o->on.has_value(); ++depth) {
    if (depth > objects.size()) {
      std::cerr << "TabletopScene::BaseHeight: support cycle at '" << id << "'\n";
      std::abort();
    }
    o = &Get(*o->on);
    h += o->height_m();
  }
  return h;
}

std::vector<std::string> PlacementConflicts(const TabletopScene& scene, const std::string& id,
                                            const Pose2& pose, const std::optional<std::string>& on,
                                            double clearance_m, double vertical_clearance_m) {
  const TableObject& obj = scene.Get(id);
  const Footprint fp = obj.footprint();
  const double z0 = on ? scene.BaseHeight(*on) + scene.Get(*on).height_m() : 0.0;
  const double z1 = z0 + obj.height_m();
  std::vector<std::string> out;
  for (const TableObject& other : scene.objects) {
    if (other.id == id) continue;
    if (other.on != on) {
      // Another level: only where the height ranges overlap (standing on, or above, is fine).
      const double b = scene.BaseHeight(other.id);
      if (std::min(z1, b + other.height_m()) - std::max(z0, b) <= 1e-6 - vertical_clearance_m)
        continue;
      // The support chain under the placement lies below it.
      bool below = false;
      for (std::optional<std::string> s = on; s && !below; s = scene.Get(*s).on) {
        below = *s == other.id;
      }
      if (below) continue;
      // What stands on the moved object moves with it (CheckMove refuses such moves anyway).
      bool above_moved = false;
      for (const TableObject* o = &other; o->on && !above_moved; o = &scene.Get(*o->on)) {
        above_moved = *o->on == id;
      }
      if (above_moved) continue;
    }
    if (FootprintsOverlap(fp, pose, other.footprint(), other.pose, clearance_m)) {
      out.push_back(other.id);
    }
  }
  return out;
}

std::vector<std::string> TabletopScene::ObjectsOn(const std::string& id) const {
  std::vector<std::string> out;
  for (const auto& o : objects)
    if (o.on && *o.on == id) out.push_back(o.id);
  return out;
}

Status TabletopScene::Validate() const {
  if (table.polygon_T.size() < 3)
    return InvalidArgumentError("table: the polygon needs at least 3 vertices");
  if (std::abs(SignedArea(table.polygon_T)) < 1e-6)
    return InvalidArgumentError("table: the polygon has no area");
  std::set<std::string> ids;
  for (const auto& o : objects) {
    if (o.id.empty()) return InvalidArgumentError("an object has an empty id");
    if (!ids.insert(o.id).second)
      return InvalidArgumentError("object id '" + o.id + "' is used twice");
    for (int i = 0; i < 3; ++i) {
      if (!(o.size_m[i] > 0.0) || !std::isfinite(o.size_m[i])) {
        return InvalidArgumentError("object '" + o.id + "': size_m must be positive and finite");
      }
    }
    if (!std::isfinite(o.pose.x) || !std::isfinite(o.pose.y) || !std::isfinite(o.pose.yaw_rad)) {
      return InvalidArgumentError("object '" + o.id + "': pose is not finite");
    }
  }
  for (const auto& o : objects) {
    if (o.on && !ids.count(*o.on)) {
      return InvalidArgumentError("object '" + o.id + "' is on '" + *o.on +
                                  "', which does not exist");
    }
    const TableObject* s = &o;
    for (size_t depth = 0; s->on; ++depth) {
      if (depth >= objects.size())
        return InvalidArgumentError("object '" + o.id + "': its supports form a cycle");
      s = Find(*s->on);
    }
  }
  return Status::Ok();
}

namespace {
constexpr std::pair<Relation, const char*> kRelationNames[] = {
    {Relation::kLeftOf, "left_of"},
    {Relation::kRightOf, "right_of"},
    {Relation::kInFrontOf, "in_front_of"},
    {Relation::kBehind, "behind"},
    {Relation::kNear, "near"},
    {Relation::kOn, "on"},
    {Relation::kInside, "inside"},
    {Relation::kOutside, "outside"},
    {Relation::kAligned, "aligned"},
    {Relation::kWithinTable, "within_table"},
    {Relation::kNoOverlap, "no_overlap"},
    {Relation::kParallel, "parallel"},
    {Relation::kFacing, "facing"},
};

Json PolygonToJson(const Polygon2& polygon) {
  Json a = Json::array();
  for (const auto& p : polygon) a.push_back({p.x(), p.y()});
  return a;
}

Result<Polygon2> PolygonFromJson(const Json& j, const std::string& field) {
  if (!j.is_array()) return InvalidArgumentError(field + ": expected an array of [x, y] pairs");
  Polygon2 polygon;
  for (size_t i = 0; i < j.size(); ++i) {
    const Json& p = j[i];
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
      return InvalidArgumentError(field + "[" + std::to_string(i) + "]: expected [x, y] numbers");
    }
    polygon.emplace_back(p[0].get<double>(), p[1].get<double>());
  }
  return polygon;
}

Result<double> NumberField(const Json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key))
    return InvalidArgumentError(where + ": missing field '" + key + "'");
  if (!j[key].is_number()) return InvalidArgumentError(where + "." + key + ": expected a number");
  return j[key].get<double>();
}

Result<std::string> StringField(const Json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key))
    return InvalidArgumentError(where + ": missing field '" + key + "'");
  if (!j[key].is_string()) return InvalidArgumentError(where + "." + key + ": expected a string");
  return j[key].get<std::string>();
}

// An optional array of ids: appended to *ids when present.
Status IdsField(const Json& j, const char* key, const std::string& where,
                std::vector<std::string>* ids) {
  if (!j.contains(key)) return Status::Ok();
  if (!j[key].is_array())
    return InvalidArgumentError(where + "." + key + ": expected an array of ids");
  for (const Json& s : j[key]) {
    if (!s.is_string()) return InvalidArgumentError(where + "." + key + ": expected strings");
    ids->push_back(s.get<std::string>());
  }
  return Status::Ok();
}

Json Number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }
}  // namespace

std::string RelationName(Relation relation) {
  for (const auto& [r, name] : kRelationNames)
    if (r == relation) return name;
  return "unknown";
}

Result<Relation> ParseRelation(const std::string& name) {
  for (const auto& [r, n] : kRelationNames)
    if (name == n) return r;
  std::string known;
  for (const auto& [r, n] : kRelationNames) known += std::string(known.empty() ? "" : ", ") + n;
  return InvalidArgumentError("unknown relation '" + name + "' (known: " + known + ")");
}

Json ToJson(const TableObject& o) {
  return Json{{"id", o.id},
              {"category", o.category},
              {"shape", o.shape == ShapeType::kBox ? "box" : "cylinder"},
              {"size_m", {o.size_m.x(), o.size_m.y(), o.size_m.z()}},
              {"pose", {{"x", o.pose.x}, {"y", o.pose.y}, {"yaw", o.pose.yaw_rad}}},
              {"on", o.on ? Json(*o.on) : Json(nullptr)}};
}

Json ToJson(const TabletopScene& scene) {
  Json objects = Json::array();
  for (const auto& o : scene.objects) objects.push_back(ToJson(o));
  return Json{
      {"table",
       {{"polygon", PolygonToJson(scene.table.polygon_T)}, {"height_m", scene.table.height_m}}},
      {"objects", objects}};
}

Json ToJson(const Predicate& p) {
  Json j{{"relation", RelationName(p.relation)}, {"subjects", p.subjects}};
  if (!p.reference.empty()) j["reference"] = p.reference;
  if (!p.references.empty()) j["references"] = p.references;
  if (p.margin_m != 0.0) j["margin_m"] = p.margin_m;
  if (p.relation == Relation::kNear) {
    j["min_m"] = p.min_m;
    j["max_m"] = Number(p.max_m);
  }
  if (p.relation == Relation::kInside || p.relation == Relation::kOutside) {
    j["region"] = PolygonToJson(p.region_T);
  }
  if (p.relation == Relation::kAligned) {
    j["axis"] = p.axis;
    j["tolerance_m"] = p.tolerance_m;
  }
  if (p.relation == Relation::kParallel || p.relation == Relation::kFacing) {
    j["tolerance_rad"] = p.tolerance_rad;
  }
  return j;
}

Json ToJson(const Goal& goal) {
  Json alts = Json::array();
  for (const auto& conj : goal.any_of) {
    Json a = Json::array();
    for (const auto& p : conj) a.push_back(ToJson(p));
    alts.push_back(a);
  }
  return Json{{"any_of", alts}};
}

Json ToJson(const TabletopTask& t) {
  Json j{{"id", t.id},
         {"level", t.level},
         {"family", t.family},
         {"instruction", t.instruction},
         {"seed", t.seed},
         {"step_limit", t.step_limit},
         {"scene", ToJson(t.scene)},
         {"goal", ToJson(t.goal)}};
  j["reference_layout"] = t.reference_layout ? ToJson(*t.reference_layout) : Json(nullptr);
  return j;
}

Result<TableObject> TableObjectFromJson(const Json& j) {
  if (!j.is_object()) return InvalidArgumentError("object: expected a JSON object");
  TableObject o;
  SPATIALCOT_ASSIGN_OR_RETURN(o.id, StringField(j, "id", "object"));
  const std::string where = "object '" + o.id + "'";
  SPATIALCOT_ASSIGN_OR_RETURN(o.category, StringField(j, "category", where));
  SPATIALCOT_ASSIGN_OR_RETURN(const std::string shape, StringField(j, "shape", where));
  if (shape == "box") {
    o.shape = ShapeType::kBox;
  } else if (shape == "cylinder") {
    o.shape = ShapeType::kCylinder;
  } else {
    return InvalidArgumentError(where + ".shape: expected \"box\" or \"cylinder\", got \"" + shape +
                                "\"");
  }
  if (!j.contains("size_m") || !j["size_m"].is_array() || j["size_m"].size() != 3) {
    return InvalidArgumentError(where + ".size_m: expected [x, y, z] in metres");
  }
  for (int i = 0; i < 3; ++i) {
    if (!j["size_m"][i].is_number())
      return InvalidArgumentError(where + ".size_m: expected numbers");
    o.size_m[i] = j["size_m"][i].get<double>();
  }
  if (!j.contains("pose") || !j["pose"].is_object())
    return InvalidArgumentError(where + ": missing field 'pose'");
  SPATIALCOT_ASSIGN_OR_RETURN(o.pose.x, NumberField(j["pose"], "x", where + ".pose"));
  SPATIALCOT_ASSIGN_OR_RETURN(o.pose.y, NumberField(j["pose"], "y", where + ".pose"));
  o.pose.yaw_rad = 0.0;
  if (j["pose"].contains("yaw")) {
    SPATIALCOT_ASSIGN_OR_RETURN(o.pose.yaw_rad, NumberField(j["pose"], "yaw", where + ".pose"));
  }
  if (j.contains("on") && !j["on"].is_null()) {
    if (!j["on"].is_string())
      return InvalidArgumentError(where + ".on: expected null or an object id");
    o.on = j["on"].get<std::string>();
  }
  return o;
}

Result<TabletopScene> SceneFromJson(const Json& j) {
  if (!j.is_object()) return InvalidArgumentError("scene: expected a JSON object");
  TabletopScene scene;
  if (!j.contains("table") || !j["table"].is_object())
    return InvalidArgumentError("scene: missing field 'table'");
  const Json& t = j["table"];
  if (!t.contains("polygon")) return InvalidArgumentError("table: missing field 'polygon'");
  SPATIALCOT_ASSIGN_OR_RETURN(scene.table.polygon_T,
                              PolygonFromJson(t["polygon"], "table.polygon"));
  if (t.contains("height_m")) {
    SPATIALCOT_ASSIGN_OR_RETURN(scene.table.height_m, NumberField(t, "height_m", "table"));
  }
  if (!j.contains("objects") || !j["objects"].is_array())
    return InvalidArgumentError("scene: missing array 'objects'");
  for (const Json& oj : j["objects"]) {
    SPATIALCOT_ASSIGN_OR_RETURN(TableObject o, TableObjectFromJson(oj));
    scene.objects.push_back(std::move(o));
  }
  SPATIALCOT_RETURN_IF_ERROR(scene.Validate());
  return scene;
}

Result<Predicate> PredicateFromJson(const Json& j) {
  if (!j.is_object()) return InvalidArgumentError("predicate: expected a JSON object");
  Predicate p;
  SPATIALCOT_ASSIGN_OR_RETURN(const std::string rel, StringField(j, "relation", "predicate"));
  SPATIALCOT_ASSIGN_OR_RETURN(p.relation, ParseRelation(rel));
  const std::string where = "predicate '" + rel + "'";
  SPATIALCOT_RETURN_IF_ERROR(IdsField(j, "subjects", where, &p.subjects));
  if (j.contains("reference")) {
    SPATIALCOT_ASSIGN_OR_RETURN(p.reference, StringField(j, "reference", where));
  }
  SPATIALCOT_RETURN_IF_ERROR(IdsField(j, "references", where, &p.references));
  if (j.contains("margin_m")) {
    SPATIALCOT_ASSIGN_OR_RETURN(p.margin_m, NumberField(j, "margin_m", where));
  }
  if (j.contains("min_m")) {
    SPATIALCOT_ASSIGN_OR_RETURN(p.min_m, NumberField(j, "min_m", where));
  }
  if (j.contains("max_m") && !j["max_m"].is_null()) {
    SPATIALCOT_ASSIGN_OR_RETURN(p.max_m, NumberField(j, "max_m", where));
  }
  if (j.contains("region")) {
    SPATIALCOT_ASSIGN_OR_RETURN(p.region_T, PolygonFromJson(j["region"], where + ".region"));
  }
  if (j.contains("axis")) {
    SPATIALCOT_ASSIGN_OR_RETURN(p.axis, StringField(j, "axis", where));
  }
  if (j.contains("tolerance_m")) {
    SPATIALCOT_ASSIGN_OR_RETURN(p.tolerance_m, NumberField(j, "tolerance_m", where));
  }
  if (p.axis != "x" && p.axis != "y" && p.axis != "any") {
    return InvalidArgumentError(where + ".axis: expected \"x\", \"y\" or \"any\"");
  }
  if (j.contains("tolerance_rad")) {
    SPATIALCOT_ASSIGN_OR_RETURN(p.tolerance_rad, NumberField(j, "tolerance_rad", where));
    if (!(p.tolerance_rad >= 0.0) || p.tolerance_rad > 3.14159265358979323846) {
      return InvalidArgumentError(where + ".tolerance_rad: expected an angle in [0, pi]");
    }
  }
  return p;
}

Result<Goal> GoalFromJson(const Json& j) {
  if (!j.is_object() || !j.contains("any_of") || !j["any_of"].is_array()) {
    return InvalidArgumentError("goal: expected {\"any_of\": [[predicate, ...], ...]}");
  }
  Goal goal;
  for (const Json& conj : j["any_of"]) {
    if (!conj.is_array())
      return InvalidArgumentError("goal.any_of: each alternative is an array of predicates");
    std::vector<Predicate> preds;
    for (const Json& pj : conj) {
      SPATIALCOT_ASSIGN_OR_RETURN(Predicate p, PredicateFromJson(pj));
      preds.push_back(std::move(p));
    }
    goal.any_of.push_back(std::move(preds));
  }
  return goal;
}

Result<TabletopTask> TaskFromJson(const Json& j) {
  if (!j.is_object()) return InvalidArgumentError("task: expected a JSON object");
  TabletopTask t;
  if (j.contains("id")) {
    SPATIALCOT_ASSIGN_OR_RETURN(t.id, StringField(j, "id", "task"));
  }
  if (j.contains("level")) {
    if (!j["level"].is_number_integer())
      return InvalidArgumentError("task.level: expected an integer");
    t.level = j["level"].get<int>();
  }
  if (j.contains("family")) {
    SPATIALCOT_ASSIGN_OR_RETURN(t.family, StringField(j, "family", "task"));
  }
  SPATIALCOT_ASSIGN_OR_RETURN(t.instruction, StringField(j, "instruction", "task"));
  if (j.contains("seed")) {
    if (!j["seed"].is_number_unsigned() && !j["seed"].is_number_integer())
      return InvalidArgumentError("task.seed: expected an integer");
    t.seed = j["seed"].get<uint64_t>();
  }
  if (j.contains("step_limit")) {
    if (!j["step_limit"].is_number_integer())
      return InvalidArgumentError("task.step_limit: expected an integer");
    t.step_limit = j["step_limit"].get<int>();
  }
  if (!j.contains("scene")) return InvalidArgumentError("task: missing field 'scene'");
  SPATIALCOT_ASSIGN_OR_RETURN(t.scene, SceneFromJson(j["scene"]));
  if (!j.contains("goal")) return InvalidArgumentError("task: missing field 'goal'");
  SPATIALCOT_ASSIGN_OR_RETURN(t.goal, GoalFromJson(j["goal"]));
  if (j.contains("reference_layout") && !j["reference_layout"].is_null()) {
    SPATIALCOT_ASSIGN_OR_RETURN(TabletopScene ref, SceneFromJson(j["reference_layout"]));
    t.reference_layout = std::move(ref);
  }
  return t;
}

}  // namespace spatialcot
