// The independent re-verification of a written data set. It shares no code with the sample
// makers: each view is rebuilt from its truth record by the worlds themselves (the task
// generator and renderer, the house renderer and map), the prompt and answer are read from the
// written ShareGPT text, and each answer is judged against the world: the label image, the
// navigable map, the task predicates, the world's own move.
#include <stb_image.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "dataset_io.h"
#include "image_codec.h"
#include "spatialcot/core/coord_text.h"
#include "spatialcot/core/image.h"
#include "spatialcot/core/random.h"
#include "spatialcot/core/words.h"
#include "spatialcot/datagen/alignment.h"
#include "spatialcot/sim/generator.h"
#include "spatialcot/sim/predicates.h"
#include "spatialcot/sim/render.h"
#include "spatialcot/sim/world.h"
#include "views.h"

namespace spatialcot::datagen {
namespace {

using Verdict = std::optional<std::string>;  // nullopt: right; else what is wrong

// Everything a check needs of one rebuilt view.
struct Rebuilt {
  int width = 0;
  int height = 0;
  std::vector<uint32_t> labels;
  ImageRgb8 rgb;
  std::optional<PinholeCamera> camera;
  // Tabletop.
  std::optional<TabletopTask> task;
  // House.
  const internal::HouseCache::Entry* house = nullptr;
  std::vector<uint16_t> categories;

  uint32_t LabelAt(const Vector2& xy) const {
    const int u = std::clamp(static_cast<int>(std::floor(xy.x() * width)), 0, width - 1);
    const int v = std::clamp(static_cast<int>(std::floor(xy.y() * height)), 0, height - 1);
    return labels[static_cast<size_t>(v) * width + u];
  }
  // The name of what a label shows, in words; empty when it is no object.
  std::string ObjectWords(uint32_t label) const {
    if (label == 0) return "";
    if (task) return NormalizeWords(task->scene.objects.at(label - 1).category);
    const sim::HouseInstance& inst = house->scene->instances().at(label - 1);
    if (inst.surface != sim::HouseSurface::kObject) return "";
    return TypeWords(house->scene->categories().at(inst.category));
  }
  int PixelsOf(uint32_t label) const {
    return static_cast<int>(std::count(labels.begin(), labels.end(), label));
  }
};

Result<Rebuilt> Rebuild(const Json& view, internal::HouseCache* houses) {
  Rebuilt r;
  r.width = view.at("width").get<int>();
  r.height = view.at("height").get<int>();
  if (view.at("world") == "tabletop") {
    sim::GeneratorOptions g;
    g.level = view.at("level").get<int>();
    g.seed = view.at("task_seed").get<uint64_t>();
    SPATIALCOT_ASSIGN_OR_RETURN(TabletopTask task, sim::GenerateTask(g));
    if (view.contains("scene")) {
      // Stage 2: a state along the rearrangement, recorded whole.
      SPATIALCOT_ASSIGN_OR_RETURN(task.scene, SceneFromJson(view.at("scene")));
    } else if (view.at("layout") == "reference") {
      task.scene = task.reference_layout.value();
    }
    r.camera = sim::TabletopCamera(task.scene, sim::CameraView::kOblique, r.width, r.height);
    sim::RenderOptions render;
    render.depth_noise = false;
    sim::Observation obs = sim::Render(task.scene, *r.camera, render);
    r.labels = std::move(obs.label_image);
    r.rgb = std::move(obs.rgb);
    r.task = std::move(task);
    return r;
  }
  if (!houses) return InvalidArgumentError("a house data set without its houses");
  const std::optional<size_t> at = houses->FindLine(view.at("house_index").get<int>());
  if (!at) return NotFoundError("house " + view.at("house_index").dump() + " is not in the file");
  r.house = &houses->Get(*at);
  sim::HouseAgentPose pose;
  pose.p_F = Vector2(view.at("x").get<double>(), view.at("z").get<double>());
  pose.yaw_rad = view.at("yaw_rad").get<double>();
  pose.tilt_rad = view.at("tilt_rad").get<double>();
  sim::HouseRenderOptions render;
  render.depth_noise = false;
  render.camera.width_px = r.width;
  render.camera.height_px = r.height;
  sim::HouseObservation obs = sim::RenderHouse(*r.house->scene, pose, render);
  r.labels = std::move(obs.label_image);
  r.categories = std::move(obs.category_image);
  r.rgb = std::move(obs.rgb);
  r.camera = obs.camera;
  return r;
}

std::vector<Vector2> PointsIn(const std::string& text) {
  static const std::regex point(R"(\((\d+(?:\.\d+)?), (\d+(?:\.\d+)?)\))");
  std::vector<Vector2> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), point);
       it != std::sregex_iterator(); ++it) {
    out.emplace_back(std::stod((*it)[1]), std::stod((*it)[2]));
  }
  return out;
}

// The text between `before` and `after` in `text`; empty when absent.
std::string Between(const std::string& text, const std::string& before, const std::string& after) {
  const size_t a = text.find(before);
  if (a == std::string::npos) return "";
  const size_t b = text.find(after, a + before.size());
  if (b == std::string::npos) return "";
  return text.substr(a + before.size(), b - a - before.size());
}

Verdict CheckObjectUnderstanding(const Rebuilt& r, const std::string& prompt,
                                 const std::string& answer) {
  const std::vector<Vector2> p = PointsIn(prompt);
  if (p.size() != 1) return "the prompt has no single point";
  const std::string shown = r.ObjectWords(r.LabelAt(p[0]));
  if (shown != answer) return "the label image shows '" + shown + "' there, not '" + answer + "'";
  return std::nullopt;
}

Verdict CheckObjectGeneration(const Rebuilt& r, const std::string& prompt,
                              const std::string& answer, int min_pixels) {
  const std::string words = Between(prompt, "Identify all instances of ", " in the provided image");
  if (words.empty()) return "no object named in the prompt";
  if (answer.rfind("Detected " + words + "(s): [", 0) != 0) return "the answer's form is wrong";
  std::set<uint32_t> listed;
  for (const Vector2& p : PointsIn(answer)) {
    const uint32_t l = r.LabelAt(p);
    if (r.ObjectWords(l) != words) return "a listed point does not show a " + words;
    if (!listed.insert(l).second) return "two points on one " + words;
  }
  std::map<uint32_t, int> visible;
  for (const uint32_t l : r.labels) {
    if (l != 0) ++visible[l];
  }
  for (const auto& [l, pixels] : visible) {
    if (r.ObjectWords(l) != words) continue;
    if (!listed.count(l))
      return "a visible " + words + " (" + std::to_string(pixels) + " pixels) is not listed";
    if (pixels < min_pixels)
      return "a listed " + words + " shows only " + std::to_string(pixels) + " pixels";
  }
  return std::nullopt;
}

// Navigable: the point's pixel is floor and the floor point under it is a navigable map cell.
std::optional<bool> NavigableAt(const Rebuilt& r, const Vector2& xy) {
  const int u = std::clamp(static_cast<int>(std::floor(xy.x() * r.width)), 0, r.width - 1);
  const int v = std::clamp(static_cast<int>(std::floor(xy.y() * r.height)), 0, r.height - 1);
  const bool floor = r.categories[static_cast<size_t>(v) * r.width + u] ==
                     static_cast<uint16_t>(sim::HouseSurface::kFloor);
  if (!floor) return false;
  // The ray through the point meets the floor plane z = 0.
  const Ray ray = r.camera->RayThroughNormalized(xy);
  if (!(ray.direction.z() < 0.0)) return std::nullopt;
  const double t = -ray.origin.z() / ray.direction.z();
  const Vector3 p = ray.origin + t * ray.direction;
  if (r.house->map->IsNavigable(Vector2(p.x(), p.y()))) return true;
  return std::nullopt;  // floor the robot cannot stand on: never a fair question
}

Verdict CheckAffordance(const Rebuilt& r, const Form& form, const std::string& prompt,
                        const std::string& answer) {
  if (!r.house) return "affordance samples come from houses";
  if (form.direction == Direction::kGeneration) {
    const std::vector<Vector2> p = PointsIn(answer);
    if (p.size() != 1) return "the answer is not one point";
    if (NavigableAt(r, p[0]) != std::optional<bool>(true))
      return "the point is not navigable floor";
    return std::nullopt;
  }
  const std::vector<Vector2> p = PointsIn(prompt);
  if (p.size() != 1) return "the prompt has no single point";
  const std::optional<bool> nav = NavigableAt(r, p[0]);
  if (!nav) return "the point is floor the robot cannot stand on (ambiguous)";
  if (answer != (*nav ? "yes" : "no")) return "the map says " + std::string(*nav ? "yes" : "no");
  return std::nullopt;
}

const TableObject* ObjectAt(const Rebuilt& r, const Vector2& xy) {
  const uint32_t l = r.LabelAt(xy);
  if (l == 0) return nullptr;
  return &r.task->scene.objects.at(l - 1);
}

bool PredicateHolds(const TabletopScene& scene, Relation rel, const std::string& a,
                    const std::string& b) {
  return sim::CheckPredicate(sim::MakeBinary(rel, a, b), scene).holds;
}

Verdict CheckRelationUnderstanding(const Rebuilt& r, const std::string& prompt,
                                   const std::string& answer) {
  const std::vector<Vector2> p = PointsIn(prompt);
  if (p.size() != 2) return "the prompt has no two points";
  const TableObject* a = ObjectAt(r, p[0]);
  const TableObject* b = ObjectAt(r, p[1]);
  if (!a || !b) return "a point shows no object";
  static const std::regex form(
      R"(^The (.+) is positioned to the ((?:front|back)?(?: ?(?:left|right))?) of the (.+)\.$)");
  std::smatch m;
  if (!std::regex_match(answer, m, form)) return "the answer's form is wrong";
  if (m[1] != NormalizeWords(a->category) || m[3] != NormalizeWords(b->category)) {
    return "the answer names other objects than the points show";
  }
  const std::string dir = m[2];
  const TabletopScene& scene = r.task->scene;
  const auto axis = [&](const char* first, Relation rf, const char* second,
                        Relation rs) -> Verdict {
    const bool says_first = dir.find(first) != std::string::npos;
    const bool says_second = dir.find(second) != std::string::npos;
    const bool holds_first = PredicateHolds(scene, rf, a->id, b->id);
    const bool holds_second = PredicateHolds(scene, rs, a->id, b->id);
    if (says_first != holds_first || says_second != holds_second) {
      return "'" + dir + "' disagrees with " + RelationName(rf) + " = " +
             (holds_first ? "true" : "false") + ", " + RelationName(rs) + " = " +
             (holds_second ? "true" : "false");
    }
    return std::nullopt;
  };
  if (Verdict v = axis("left", Relation::kLeftOf, "right", Relation::kRightOf)) return v;
  return axis("front", Relation::kInFrontOf, "back", Relation::kBehind);
}

Verdict CheckRelationGeneration(const Rebuilt& r, const std::string& prompt,
                                const std::string& answer) {
  const std::string dir = Between(prompt, "located to the ", " of the ");
  const std::string ref_words = Between(prompt, " of the ", ". The output");
  const std::map<std::string, Relation> relations{{"left", Relation::kLeftOf},
                                                  {"right", Relation::kRightOf},
                                                  {"front", Relation::kInFrontOf},
                                                  {"back", Relation::kBehind}};
  if (!relations.count(dir)) return "unknown direction '" + dir + "'";
  const TabletopScene& scene = r.task->scene;
  std::vector<const TableObject*> refs;
  for (const TableObject& o : scene.objects) {
    if (NormalizeWords(o.category) == ref_words) refs.push_back(&o);
  }
  if (refs.size() != 1)
    return "'" + ref_words + "' names " + std::to_string(refs.size()) + " objects";
  const std::vector<Vector2> p = PointsIn(answer);
  if (p.size() != 1) return "the answer is not one point";
  const TableObject* o = ObjectAt(r, p[0]);
  if (!o) return "the point shows no object";
  const Relation rel = relations.at(dir);
  if (!PredicateHolds(scene, rel, o->id, refs[0]->id)) return o->id + " is not " + dir + " of it";
  for (const TableObject& x : scene.objects) {
    if (x.id != o->id && x.id != refs[0]->id && PredicateHolds(scene, rel, x.id, refs[0]->id)) {
      return x.id + " is " + dir + " of it too";
    }
  }
  return std::nullopt;
}

// The world's own move from `start` to `end` on a fresh world of the view's scene.
sim::MoveOutcome WorldMove(const Rebuilt& r, const Vector2& start, const Vector2& end) {
  sim::WorldOptions options;
  options.width_px = r.width;
  options.height_px = r.height;
  options.render.depth_noise = false;
  sim::TabletopWorld world(*r.task, options);
  return world.Move(start, end);
}

Verdict CheckCompatibility(const Rebuilt& r, const Form& form, const std::string& prompt,
                           const std::string& answer) {
  if (!r.task) return "compatibility samples come from the table";
  if (form.direction == Direction::kUnderstanding) {
    const std::string words = Between(prompt, "after moving the ", " from (");
    const std::vector<Vector2> p = PointsIn(Between(prompt, "Will a collision occur", "?"));
    if (p.size() != 2) return "the prompt has no start and end";
    const sim::MoveOutcome out = WorldMove(r, p[0], p[1]);
    if (out.object_id.empty() ||
        NormalizeWords(r.task->scene.Get(out.object_id).category) != words) {
      return "the world picks '" + out.object_id + "' at the start, not the " + words;
    }
    const bool collided =
        out.status == sim::MoveStatus::kCollision || out.status == sim::MoveStatus::kOffTable;
    if (!collided && (out.status != sim::MoveStatus::kOk || out.placed_on)) {
      return "the world does not put it on the table (" + sim::MoveStatusName(out.status) + ")";
    }
    if (answer != (collided ? "yes" : "no")) {
      return "the world's move says " + sim::MoveStatusName(out.status);
    }
    return std::nullopt;
  }
  const std::string words = Between(prompt, "collision-free location for the ", ". The output");
  const TableObject* o = nullptr;
  int named = 0;
  for (const TableObject& x : r.task->scene.objects) {
    if (NormalizeWords(x.category) == words) {
      o = &x;
      ++named;
    }
  }
  if (named != 1) return "'" + words + "' names " + std::to_string(named) + " objects";
  // Pick it where the image shows it.
  const uint32_t label = static_cast<uint32_t>(o - r.task->scene.objects.data()) + 1;
  const auto it = std::find(r.labels.begin(), r.labels.end(), label);
  if (it == r.labels.end()) return "the " + words + " is not in view";
  const size_t i = static_cast<size_t>(it - r.labels.begin());
  const Vector2 start((static_cast<double>(i % r.width) + 0.5) / r.width,
                      (static_cast<double>(i / r.width) + 0.5) / r.height);
  const std::vector<Vector2> p = PointsIn(answer);
  if (p.size() != 1) return "the answer is not one point";
  const sim::MoveOutcome out = WorldMove(r, start, p[0]);
  if (out.object_id != o->id) return "the world picks '" + out.object_id + "'";
  if (out.status != sim::MoveStatus::kOk || out.placed_on) {
    return "the world's move says " + sim::MoveStatusName(out.status) +
           (out.placed_on ? " (on " + *out.placed_on + ")" : "");
  }
  return std::nullopt;
}

// Geodesic distance at a floor point: its cell, else the nearest navigable reachable cell within
// snap_m (the Distance Gain candidates' rule, written again here).
std::optional<double> PathDistance(const sim::HouseMap& map, const solvers::GridDistanceField& f,
                                   const Vector2& p, double snap_m) {
  const solvers::GridCell c = map.CellAt(p);
  const int reach = static_cast<int>(std::ceil(snap_m / map.grid().resolution_m));
  std::optional<double> best;
  double best_gap = 0.0;
  for (int dr = -reach; dr <= reach; ++dr) {
    for (int dc = -reach; dc <= reach; ++dc) {
      const solvers::GridCell n{c.col + dc, c.row + dr};
      if (!map.IsNavigable(n) || !f.Reachable(n)) continue;
      const double gap = (dr == 0 && dc == 0) ? 0.0 : (map.CellCentre(n) - p).norm();
      if (gap > snap_m) continue;
      if (!best || gap < best_gap) {
        best = f.Distance(n);
        best_gap = gap;
      }
    }
  }
  return best;
}

// Stage 2: the answer's point is the 10 x 10 grid point on navigable floor nearest the target by
// path, at least min_progress_m nearer than the robot; the thought does not give it away.
Verdict CheckNavigationCot(const Rebuilt& r, const Json& view, const std::string& prompt,
                           const std::string& answer, const Json& options) {
  if (!r.house) return "navigation samples come from houses";
  const std::string words = Between(prompt, "Your task is to find the ", " in the environment");
  std::string type;
  for (const sim::HouseObject& o : r.house->house.objects) {
    if (TypeWords(o.type) == words) type = o.type;
  }
  if (type.empty()) return "the house has no " + words;
  const size_t action_at = answer.find("I should go to (");
  if (action_at == std::string::npos) return "no action in the answer";
  if (answer.substr(action_at).find(" to find the " + words + ".") == std::string::npos) {
    return "the action names another target";
  }
  if (options.at("rationale").get<bool>()) {
    if (answer.rfind("Thought: ", 0) != 0) return "no thought";
    const std::string thought = answer.substr(9, action_at - 9);
    if (!PointsIn(thought).empty() || thought.find("go to") != std::string::npos) {
      return "the thought gives the action away";
    }
  }
  const std::vector<Vector2> p = PointsIn(answer.substr(action_at));
  if (p.size() != 1) return "the action is not one point";
  const double snap_m = 0.3;
  const sim::HouseMap& map = *r.house->map;
  const solvers::GridDistanceField field = map.ObjectTypeField(type);
  const std::optional<double> here = PathDistance(
      map, field, Vector2(view.at("x").get<double>(), view.at("z").get<double>()), snap_m);
  if (!here) return "the robot's place has no path to the target";
  std::optional<std::pair<Vector2, double>> best;
  for (int j = 0; j < 10; ++j) {
    for (int i = 0; i < 10; ++i) {
      const Vector2 xy((i + 0.5) / 10.0, (j + 0.5) / 10.0);
      const int u = std::clamp(static_cast<int>(std::floor(xy.x() * r.width)), 0, r.width - 1);
      const int v = std::clamp(static_cast<int>(std::floor(xy.y() * r.height)), 0, r.height - 1);
      if (r.categories[static_cast<size_t>(v) * r.width + u] !=
          static_cast<uint16_t>(sim::HouseSurface::kFloor)) {
        continue;
      }
      const Ray ray = r.camera->RayThroughNormalized(xy);
      if (!(ray.direction.z() < 0.0)) continue;
      const Vector3 q = ray.origin + (-ray.origin.z() / ray.direction.z()) * ray.direction;
      const std::optional<double> d = PathDistance(map, field, Vector2(q.x(), q.y()), snap_m);
      if (d && (!best || *d < best->second)) best = std::make_pair(xy, *d);
    }
  }
  if (!best) return "no candidate subgoal in view";
  if ((best->first - p[0]).norm() > 1e-9) {
    return "the nearest candidate by path is " + FormatPoint(best->first);
  }
  if (*here - best->second < options.at("min_progress_m").get<double>()) {
    return "the subgoal brings the robot too little nearer";
  }
  return std::nullopt;
}

// Stage 2 on the table: the prompt carries the task's instruction; "done" exactly when the goal
// holds; a move is one the world executes without collision, of an object not yet at its place
// in the reference layout.
Verdict CheckManipulationCot(const Rebuilt& r, const std::string& prompt, const std::string& answer,
                             const Json& options) {
  if (!r.task) return "manipulation samples come from the table";
  const TabletopTask& task = *r.task;
  if (prompt.find(task.instruction) == std::string::npos) return "the prompt lacks the instruction";
  const size_t action_at = answer.find("Action: ");
  if (action_at == std::string::npos) return "no action";
  if (options.at("rationale").get<bool>()) {
    if (answer.rfind("Thought: ", 0) != 0) return "no thought";
    if (!PointsIn(answer.substr(0, action_at)).empty()) return "the thought gives points away";
  }
  const std::string action = answer.substr(action_at);
  const bool holds = sim::CheckGoal(task.goal, task.scene).holds;
  if (action == "Action: done") {
    return holds ? Verdict() : Verdict("done, but the goal does not hold");
  }
  if (holds) return "the goal holds already: the answer should be done";
  const std::vector<Vector2> p = PointsIn(action);
  if (action.rfind("Action: move (", 0) != 0 || p.size() != 2) return "the move's form is wrong";
  const sim::MoveOutcome out = WorldMove(r, p[0], p[1]);
  if (out.status != sim::MoveStatus::kOk) {
    return "the world's move says " + sim::MoveStatusName(out.status);
  }
  const TableObject& before = task.scene.Get(out.object_id);
  const TableObject& goal = task.reference_layout->Get(out.object_id);
  if ((before.pose.p() - goal.pose.p()).norm() <= 0.005 && before.on == goal.on) {
    return out.object_id + " is already at its place in the reference layout";
  }
  return std::nullopt;
}

Verdict CheckSample(const Rebuilt& r, const Form& form, const std::string& prompt,
                    const std::string& answer, int min_pixels) {
  switch (form.type) {
    case SampleType::kObject:
      return form.direction == Direction::kUnderstanding
                 ? CheckObjectUnderstanding(r, prompt, answer)
                 : CheckObjectGeneration(r, prompt, answer, min_pixels);
    case SampleType::kAffordance:
      return CheckAffordance(r, form, prompt, answer);
    case SampleType::kRelation:
      if (!r.task) return "relation samples come from the table";
      return form.direction == Direction::kUnderstanding
                 ? CheckRelationUnderstanding(r, prompt, answer)
                 : CheckRelationGeneration(r, prompt, answer);
    case SampleType::kCompatibility:
      return CheckCompatibility(r, form, prompt, answer);
  }
  return "unknown form";
}

Result<std::string> ReadBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return IoError("cannot read '" + path.string() + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

void CheckOptions::Validate() const {
  if (max_samples < 0) throw std::invalid_argument("CheckOptions: max_samples must be >= 0");
  if (threads < 0) throw std::invalid_argument("CheckOptions: threads must be >= 0");
  if (max_errors < 0) throw std::invalid_argument("CheckOptions: max_errors must be >= 0");
}

namespace {

// The subset of --max-samples is drawn with this seed (the same samples every time).
constexpr uint64_t kCheckSampleSeed = 0x636865636bULL;  // "check"

// What a check reads of a data set.
struct DataSet {
  std::filesystem::path dir;
  Json options;
  std::vector<Json> truth;
  std::vector<Json> chats;
  std::unique_ptr<internal::HouseCache> houses;
};

Result<DataSet> ReadDataSet(const std::filesystem::path& dir) {
  DataSet d;
  d.dir = dir;
  SPATIALCOT_ASSIGN_OR_RETURN(const Json manifest,
                              internal::ReadJsonFile(dir / internal::kManifestFile));
  d.options = manifest.at("options");
  SPATIALCOT_ASSIGN_OR_RETURN(d.truth, internal::ReadJsonLines(dir / internal::kTruthFile));
  SPATIALCOT_ASSIGN_OR_RETURN(d.chats, internal::ReadJsonLines(dir / internal::kShareGptFile));
  if (d.truth.size() != d.chats.size()) {
    return InvalidArgumentError("'" + dir.string() + "': " + std::to_string(d.truth.size()) +
                                " truth lines but " + std::to_string(d.chats.size()) +
                                " conversations");
  }
  if (d.options.at("world") == "house") {
    SPATIALCOT_ASSIGN_OR_RETURN(
        d.houses, internal::HouseCache::Load(d.options.at("houses").get<std::string>(),
                                             d.options.at("assets").get<std::string>()));
  }
  return d;
}

// The pixels of a PNG or JPEG file (stb_image's decoder, nothing of the writer's).
Result<ImageRgb8> DecodeImage(const std::string& bytes) {
  int w = 0;
  int h = 0;
  int channels = 0;
  uint8_t* pixels = stbi_load_from_memory(reinterpret_cast<const uint8_t*>(bytes.data()),
                                          static_cast<int>(bytes.size()), &w, &h, &channels, 3);
  if (pixels == nullptr) {
    return InvalidArgumentError(std::string("not a readable image: ") + stbi_failure_reason());
  }
  ImageRgb8 image(w, h);
  std::copy(pixels, pixels + image.data.size(), image.data.begin());
  stbi_image_free(pixels);
  if (channels != 3) return InvalidArgumentError(std::to_string(channels) + " channels, not 3");
  return image;
}

// The image file must be the view its truth record describes. A PNG file must decode to the
// rebuilt view's pixels (lossless, whatever encoder wrote it); a JPEG file must be the bytes the
// rebuilt view encodes to with the recorded encoder and quality (both encoders are
// deterministic).
Verdict CheckImage(const DataSet& d, const Json& first, const Result<Rebuilt>& r) {
  if (!r.ok()) return "the view cannot be rebuilt: " + r.status().message();
  const std::string name = first.at("image").get<std::string>();
  const bool png = name.size() > 4 && name.substr(name.size() - 4) == ".png";
  const Result<std::string> file = ReadBytes(d.dir / name);
  if (!file.ok()) return file.status().message();
  if (png) {
    const Result<ImageRgb8> decoded = DecodeImage(*file);
    if (!decoded.ok()) return "'" + name + "': " + decoded.status().message();
    if (decoded->width != r->rgb.width || decoded->height != r->rgb.height ||
        decoded->data != r->rgb.data) {
      return "'" + name + "' is not the rendered view";
    }
    return std::nullopt;
  }
  // The recorded encoder: datagen's rows with restart markers, or (data sets without
  // "jpeg_encoder") core's EncodeJpeg.
  const int quality = d.options.value("jpeg_quality", 90);
  Result<std::vector<uint8_t>> again = std::vector<uint8_t>();
  if (d.options.value("jpeg_encoder", "") == internal::kJpegEncoder) {
    Result<internal::EncodedImage> e =
        internal::EncodeImageParts(ImageFormat::kJpeg, quality, r->rgb);
    again = e.ok() ? Result<std::vector<uint8_t>>(std::move(e->bytes))
                   : Result<std::vector<uint8_t>>(e.status());
  } else {
    again = EncodeJpeg(r->rgb, quality);
  }
  if (!again.ok() || std::string(again->begin(), again->end()) != *file) {
    return "'" + name + "' is not the rendered view";
  }
  return std::nullopt;
}

// One sample's answer against the rebuilt view, by its stage and form.
Verdict CheckOne(const DataSet& d, const Rebuilt& r, size_t i) {
  const Json& messages = d.chats[i].at("messages");
  std::string prompt = messages.at(0).at("content").get<std::string>();
  const std::string answer = messages.at(1).at("content").get<std::string>();
  if (prompt.rfind("<image>", 0) == 0) prompt = prompt.substr(7);
  if (d.options.value("stage", "") == "cot") {
    return d.options.at("world") == "tabletop"
               ? CheckManipulationCot(r, prompt, answer, d.options)
               : CheckNavigationCot(r, d.truth[i].at("view"), prompt, answer, d.options);
  }
  const Result<Form> form = ParseForm(d.truth[i].at("form").get<std::string>());
  if (!form.ok()) return form.status().message();
  return CheckSample(r, *form, prompt, answer, d.options.value("min_object_pixels", 0));
}

// The samples of one image: the view rebuilt once.
std::vector<std::pair<size_t, Verdict>> CheckGroup(const DataSet& d,
                                                   const std::vector<size_t>& samples) {
  const Json& first = d.truth[samples.front()];
  const Result<Rebuilt> r = Rebuild(first.at("view"), d.houses.get());
  const Verdict image = CheckImage(d, first, r);
  std::vector<std::pair<size_t, Verdict>> out;
  for (const size_t i : samples) out.emplace_back(i, image ? image : CheckOne(d, *r, i));
  return out;
}

CheckReport Tally(const DataSet& d, std::vector<std::vector<std::pair<size_t, Verdict>>> results,
                  int max_errors) {
  std::vector<std::pair<size_t, Verdict>> all;
  for (auto& g : results) all.insert(all.end(), g.begin(), g.end());
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  CheckReport report;
  for (const auto& [i, v] : all) {
    const std::string form = d.truth[i].at("form").get<std::string>();
    ++report.checked;
    ++report.by_form[form].first;
    if (!v) continue;
    ++report.wrong;
    ++report.by_form[form].second;
    if (static_cast<int>(report.errors.size()) < max_errors) {
      report.errors.push_back(d.truth[i].at("id").get<std::string>() + ": " + *v);
    }
  }
  return report;
}

}  // namespace

Result<CheckReport> CheckDataset(const std::filesystem::path& dir, const CheckOptions& options,
                                 const ProgressFn& progress) {
  options.Validate();
  SPATIALCOT_ASSIGN_OR_RETURN(const DataSet d, ReadDataSet(dir));
  // The samples to check (all, or spread evenly), grouped by image so each view renders once.
  const size_t n = d.truth.size();
  const size_t want =
      options.max_samples > 0 ? std::min(n, static_cast<size_t>(options.max_samples)) : n;
  // A seeded random subset: an even stride can alias with the forms' round robin (every 50th of
  // six forms asks only three of them).
  std::vector<size_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = i;
  if (want < n) {
    RandomGenerator rng(kCheckSampleSeed);
    for (size_t k = 0; k < want; ++k) {
      std::swap(order[k], order[static_cast<size_t>(rng.UniformInt(static_cast<int64_t>(k),
                                                                   static_cast<int64_t>(n) - 1))]);
    }
  }
  std::map<std::string, std::vector<size_t>> by_image;
  for (size_t k = 0; k < want; ++k) {
    by_image[d.truth[order[k]].at("image").get<std::string>()].push_back(order[k]);
  }
  std::vector<const std::vector<size_t>*> groups;
  for (const auto& [image, samples] : by_image) groups.push_back(&samples);
  std::vector<std::vector<std::pair<size_t, Verdict>>> results(groups.size());
  std::atomic<size_t> next{0};
  std::atomic<int64_t> done{0};
  auto work = [&] {
    for (size_t g = next++; g < groups.size(); g = next++) {
      results[g] = CheckGroup(d, *groups[g]);
      const int64_t so_far = done += static_cast<int64_t>(groups[g]->size());
      if (progress) progress(so_far, static_cast<int64_t>(want));
    }
  };
  const int threads = options.threads > 0
                          ? options.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  return Tally(d, std::move(results), options.max_errors);
}

}  // namespace spatialcot::datagen
