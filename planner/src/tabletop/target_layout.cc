#include "target_layout.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "grounding.h"
#include "spatialcot/core/coord_text.h"
#include "spatialcot/planner/perception.h"
#include "spatialcot/sim/world.h"
#include "spatialcot/solvers/placement.h"
#include "spatialcot/solvers/sequencer.h"
#include "spatialcot/vlm/implied_relations.h"
#include "stacking.h"

namespace spatialcot::planner::tabletop {
namespace {

// Image points closer than this (normalized units, ~20 px on a 640 px image) name one place: a
// plan's later start on an object it set aside is drawn at its top, the earlier end on the table.
constexpr double kSamePointNorm = 0.03;

// Whether `relation` orders two objects along x (left_of, right_of) or y (in_front_of, behind).
bool IsOrdering(Relation relation) {
  return relation == Relation::kLeftOf || relation == Relation::kRightOf ||
         relation == Relation::kInFrontOf || relation == Relation::kBehind;
}

// The ids a predicate names: its subjects and its reference.
std::vector<std::string> NamedIds(const Predicate& p) {
  std::vector<std::string> ids = p.subjects;
  if (!p.reference.empty()) ids.push_back(p.reference);
  return ids;
}

// Whether `to` can be reached from `from` along the edges of `graph`.
bool Reaches(const std::map<std::string, std::vector<std::string>>& graph, const std::string& from,
             const std::string& to) {
  std::vector<std::string> stack = {from};
  std::set<std::string> seen = {from};
  while (!stack.empty()) {
    const std::string v = stack.back();
    stack.pop_back();
    if (v == to) return true;
    const auto it = graph.find(v);
    if (it == graph.end()) continue;
    for (const std::string& w : it->second) {
      if (seen.insert(w).second) stack.push_back(w);
    }
  }
  return false;
}

// What the answer's relations say of supports: object -> the support an "on" relation names;
// pairs a stated left_of / right_of / in_front_of / behind puts beside each other (so not on).
struct StatedSupports {
  std::map<std::string, std::string> on;
  std::set<std::pair<std::string, std::string>> beside;
};

StatedSupports ReadStatedSupports(const SceneGraph& graph, const PinholeCamera& camera,
                                  const vlm::ReasonerOutput& out) {
  StatedSupports stated;
  for (const vlm::IntendedRelation& rel : out.relations) {
    const bool beside = IsOrdering(rel.relation);
    if (rel.relation != Relation::kOn && !beside) continue;
    const SceneObject* s = GroundObject(graph, camera, rel.subject_norm, rel.subject_label);
    const SceneObject* r = GroundObject(graph, camera, rel.reference_norm, rel.reference_label);
    if (s == nullptr || r == nullptr || s == r) continue;
    if (beside) {
      stated.beside.emplace(PerceivedId(s->id), PerceivedId(r->id));
      stated.beside.emplace(PerceivedId(r->id), PerceivedId(s->id));
    } else if (CanHoldThings(r->category)) {
      stated.on.emplace(PerceivedId(s->id), PerceivedId(r->id));
    }
  }
  return stated;
}

// A reasoner's move resolved to perceived objects.
struct ResolvedMove {
  std::string object_id;
  Vector2 target_xy;
  std::optional<std::string> onto;
  /// The turn the answer asks for (its "rotated N degrees"), radians; 0 keeps the yaw.
  double turn_rad = 0.0;
};

// The plan's moves resolved, the objects they move, and the scene they leave.
struct ResolvedPlan {
  std::vector<ResolvedMove> moves;
  std::set<std::string> moved;
  TabletopScene state;
};

// The object the plan's move `i` picks: an earlier move's object when the start is at that
// move's end (set aside, then moved on), else the seen object at the start; unless an earlier
// move took that away or the start is on nothing seen: then what its ray meets now. As the
// world does, picking an object with something on it picks the top of that stack, unless the
// move names the object under it (an earlier move ended on it; the sequencer clears it first).
std::optional<std::string> PickedObject(const SceneGraph& graph, const PinholeCamera& camera,
                                        const std::vector<vlm::ImageMove>& plan, size_t i,
                                        const std::vector<std::optional<std::string>>& object_of,
                                        const ResolvedPlan& r) {
  std::optional<std::string> id;
  for (size_t k = 0; k < i; ++k) {
    if (object_of[k] && (plan[i].start_norm - plan[k].end_norm).norm() < kSamePointNorm &&
        (plan[i].label.empty() || SameName(r.state.Get(*object_of[k]).category, plan[i].label))) {
      id = object_of[k];
    }
  }
  const SceneObject* picked =
      id ? nullptr : GroundObject(graph, camera, plan[i].start_norm, plan[i].label);
  if (picked != nullptr) id = PerceivedId(picked->id);
  if (i > 0 && picked != nullptr && r.moved.count(*id)) id.reset();
  if (i > 0 && !id) {
    const RayHit hit = FirstHit(r.state, camera, plan[i].start_norm, "");
    if (hit.object != nullptr) id = hit.object->id;
  }
  if (!id || r.state.ObjectsOn(*id).empty()) return id;
  const std::string top = sim::TopOfStack(
      r.state, *id, FirstHit(r.state, camera, plan[i].start_norm, "").point.head<2>());
  const bool named_under = !plan[i].label.empty() && r.moved.count(top) &&
                           !SameName(r.state.Get(top).category, plan[i].label) &&
                           SameName(r.state.Get(*id).category, plan[i].label);
  return named_under ? id : std::optional<std::string>(top);
}

// Step 1: each proposed move resolved to an object and a target. A plan is a sequence: each move
// is read on the scene the earlier ones leave (an object moved away uncovers what was under or
// behind it; its old place is free for later ends, its new place may receive them).
Result<ResolvedPlan> ResolvePlan(const SceneGraph& graph, const PinholeCamera& camera,
                                 const TabletopScene& perceived,
                                 const std::vector<vlm::ImageMove>& plan,
                                 const StatedSupports& stated) {
  ResolvedPlan r;
  r.state = perceived;
  std::vector<std::optional<std::string>> object_of_move(plan.size());
  for (size_t i = 0; i < plan.size(); ++i) {
    const std::optional<std::string> id = PickedObject(graph, camera, plan, i, object_of_move, r);
    if (!id) {
      if (i == 0) {
        return InvalidArgumentError("the move's start " +
                                    FormatPoint(ClampToImage(plan[i].start_norm)) +
                                    " is on no object");
      }
      continue;
    }
    auto [xy, onto] = ResolveEnd(r.state, camera, plan[i].end_norm, *id);
    // An end on the top of what the answer puts the object beside means the table there (a
    // coordinate a few pixels off lands a knife meant right of a plate on the plate).
    if (onto && stated.beside.count({*id, *onto})) {
      onto.reset();
      xy = FirstHit(r.state, camera, plan[i].end_norm, *id).table_xy;
    }
    if (!std::isfinite(xy.x())) continue;
    if (OnChain(r.state, onto, *id)) onto.reset();  // never onto what stands on the moved object
    // An object moved twice (set aside, then put in place): its last move is its target.
    std::erase_if(r.moves, [&](const ResolvedMove& m) { return m.object_id == *id; });
    r.moved.insert(*id);
    object_of_move[i] = id;
    r.moves.push_back({*id, xy, onto, plan[i].rotation_deg.value_or(0.0) * M_PI / 180.0});
    TableObject& o = r.state.Get(*id);
    o.on = onto;
    o.pose.x = onto ? r.state.Get(*onto).pose.x : xy.x();
    o.pose.y = onto ? r.state.Get(*onto).pose.y : xy.y();
  }
  // A support the answer names by an "on" relation wins over where the end point happens to
  // land (a coordinate a few pixels off misses a small support; the relation names it).
  for (ResolvedMove& m : r.moves) {
    const auto it = stated.on.find(m.object_id);
    if (it == stated.on.end() || OnChain(r.state, it->second, m.object_id)) continue;
    m.onto = it->second;
    m.target_xy = r.state.Get(it->second).pose.p();
  }
  if (r.moves.empty())
    return InvalidArgumentError("no proposed move could be resolved to an object");
  return r;
}

// Step 2: the target scene: moved objects at their proposed spots (stacked ones placed on their
// support after the table level is refined), the rest where they are. A proposal that puts two
// objects onto the same support means a stack: the later one goes on top of the earlier one.
TabletopScene TargetScene(const TabletopScene& perceived, const std::vector<ResolvedMove>& moves) {
  TabletopScene target = perceived;
  for (const ResolvedMove& r : moves) {
    TableObject& o = target.Get(r.object_id);
    o.pose.x = r.target_xy.x();
    o.pose.y = r.target_xy.y();
    // The proposed yaw: the refinement starts from it (and may turn further, RefineOptions).
    o.pose.yaw_rad = std::remainder(o.pose.yaw_rad + r.turn_rad, 2 * M_PI);
    o.on.reset();
    std::optional<std::string> onto = r.onto;
    for (size_t guard = 0; onto && guard <= target.objects.size(); ++guard) {
      std::optional<std::string> above;
      for (const TableObject& t : target.objects) {
        if (t.id != r.object_id && t.on && *t.on == *onto) above = t.id;
      }
      if (!above) break;
      onto = above;
    }
    o.on = onto;
  }
  // Something placed onto an object that itself gets moved onto the moved one would form a
  // cycle: drop such stacking.
  if (!target.Validate().ok()) {
    for (const ResolvedMove& r : moves) target.Get(r.object_id).on.reset();
  }
  return target;
}

// Step 3: the table level as a placement problem: moved objects free, the others fixed
// obstacles; what stays stacked where it is (its support chain too) is an obstacle at the table
// level as well (where it overhangs its support, nothing as high may come closer than the
// clearance). `table_objects`: how many of the problem's objects stand on the table.
solvers::PlacementProblem TableLevelProblem(const TabletopScene& perceived,
                                            const TabletopScene& target,
                                            const std::set<std::string>& moved,
                                            const LoopOptions& options, size_t* table_objects) {
  solvers::PlacementProblem problem;
  // Targets keep 5 mm from the table edge, 1 mm more than the sequencer's buffer spots (4 mm),
  // so that refined targets, exact only to the solver's tolerance, pass its check; the next
  // view sees the outline and the footprints a few millimetres differently.
  problem.region = ErodeConvex(perceived.table.polygon_T, 0.005);
  problem.clearance_m = options.clearance_m;
  for (const TableObject& o : target.objects) {
    if (o.on) continue;
    solvers::PlacementObject p;
    p.id = o.id;
    p.footprint = o.footprint();
    p.current_pose = perceived.Get(o.id).pose;
    p.candidate_pose = o.pose;
    p.movable = moved.count(o.id) > 0;
    problem.objects.push_back(p);
  }
  *table_objects = problem.objects.size();
  for (const TableObject& o : target.objects) {
    bool stays = o.on.has_value();
    for (std::optional<std::string> s = o.id; s && stays; s = target.Get(*s).on) {
      stays = !moved.count(*s);
    }
    if (!stays) continue;
    solvers::PlacementObject p;
    p.id = o.id;
    p.footprint = o.footprint();
    p.current_pose = p.candidate_pose = perceived.Get(o.id).pose;
    p.movable = false;
    problem.objects.push_back(p);
  }
  return problem;
}

// The reference a relation means when several objects answer to its name (four plates) and the
// subject moves: the point alone may be off by half the gap between them, so the one meant is
// also near where the subject is proposed to go (least sum of the two distances on the table).
const SceneObject* ReferenceNearTarget(const SceneGraph& graph, const PinholeCamera& camera,
                                       const vlm::IntendedRelation& rel, const SceneObject* s,
                                       const SceneObject* r, const Vector2& subject_goes) {
  const Ray ray = camera.RayThroughNormalized(rel.reference_norm);
  double best = std::numeric_limits<double>::infinity();
  for (const SceneObject& c : graph.objects) {
    if (&c == s || !SameName(c.category, rel.reference_label)) continue;
    const auto at =
        IntersectRayPlane(ray, Plane::FromPointNormal({0, 0, c.height_m}, Vector3::UnitZ()));
    if (!at.ok()) continue;
    const Vector2 centre = c.footprint_pose_S.p();
    const double d = (at->head<2>() - centre).norm() + (subject_goes - centre).norm();
    if (d < best) best = d, r = &c;
  }
  return r;
}

// Step 3b: the relations the answer states (else those its proposed positions imply) as the
// problem's constraints. An ordering that closes a cycle with those kept so far (a noisy point
// grounded to the wrong one of two neighbours) contradicts them and is left out; "aligned"
// pairs join into rows (connected components), one predicate per row. Returns the number of
// orderings left out.
int AddRelationConstraints(const SceneGraph& graph, const PinholeCamera& camera,
                           const vlm::ReasonerOutput& out, const TabletopScene& target,
                           const std::set<std::string>& moved, const LoopOptions& options,
                           solvers::PlacementProblem& problem) {
  const std::vector<vlm::IntendedRelation> relations =
      out.relations.empty() ? vlm::ImpliedRelations(out, graph, camera) : out.relations;
  // Orderings kept so far: an edge a -> b for "a left of b" (x) or "a in front of b" (y).
  std::map<std::string, std::vector<std::string>> order_x, order_y;
  int contradictory = 0;
  std::map<std::string, std::string> row_of;
  std::function<std::string(const std::string&)> row = [&](const std::string& id) {
    auto it = row_of.find(id);
    if (it == row_of.end() || it->second == id) return id;
    return it->second = row(it->second);
  };
  for (const vlm::IntendedRelation& rel : relations) {
    if (rel.relation == Relation::kOn || rel.relation == Relation::kNoOverlap ||
        rel.relation == Relation::kWithinTable || rel.relation == Relation::kInside ||
        rel.relation == Relation::kOutside) {
      continue;  // "on" chose the supports above; regions have no image form
    }
    const SceneObject* s = GroundObject(graph, camera, rel.subject_norm, rel.subject_label);
    const SceneObject* r = GroundObject(graph, camera, rel.reference_norm, rel.reference_label);
    if (s == nullptr || r == nullptr || s == r) continue;
    const std::string sid = PerceivedId(s->id);
    if (moved.count(sid) && !rel.reference_label.empty() && rel.relation != Relation::kAligned) {
      r = ReferenceNearTarget(graph, camera, rel, s, r, target.Get(sid).pose.p());
    }
    const std::string rid = PerceivedId(r->id);
    const int si = problem.FindIndex(sid), ri = problem.FindIndex(rid);
    if (si < 0 || ri < 0) continue;
    if (rel.relation == Relation::kAligned) {
      row_of.emplace(sid, sid);
      row_of.emplace(rid, rid);
      row_of[row(sid)] = row(rid);
      continue;
    }
    if (!problem.objects[si].movable && !problem.objects[ri].movable) continue;
    if (IsOrdering(rel.relation)) {
      const bool along_x = rel.relation == Relation::kLeftOf || rel.relation == Relation::kRightOf;
      const bool forward =
          rel.relation == Relation::kLeftOf || rel.relation == Relation::kInFrontOf;
      auto& graph_of = along_x ? order_x : order_y;
      const std::string& from = forward ? sid : rid;
      const std::string& to = forward ? rid : sid;
      if (Reaches(graph_of, to, from)) {
        ++contradictory;
        continue;
      }
      graph_of[from].push_back(to);
    }
    Predicate p;
    p.relation = rel.relation;
    p.subjects = {sid};
    p.reference = rid;
    p.margin_m = rel.margin_m;
    if (rel.relation == Relation::kNear) p.max_m = rel.max_m > 0.0 ? rel.max_m : 0.3;
    problem.constraints.push_back(p);
  }
  std::map<std::string, std::vector<std::string>> rows;
  for (const auto& [id, parent] : row_of) rows[row(id)].push_back(id);
  for (const auto& [root, members] : rows) {
    if (std::none_of(members.begin(), members.end(), [&](const std::string& id) {
          return problem.objects[problem.FindIndex(id)].movable;
        })) {
      continue;
    }
    Predicate p;
    p.relation = Relation::kAligned;
    p.subjects = members;
    p.axis = "x";  // a stated row runs left to right (the grammar's "aligned")
    p.tolerance_m = options.aligned_tolerance_m;
    problem.constraints.push_back(p);
  }
  return contradictory;
}

// Step 3c, minimal change: an object all of whose stated relations (as subject or reference)
// already hold where everything stands now has its place there as its candidate. A noisy answer
// proposes a whole new layout each step; without this each step moved a fork that was already
// left of its plate, or the plate, and partly undid the last. Returns how many were kept.
int KeepWhatAlreadyHolds(solvers::PlacementProblem& problem) {
  std::vector<Pose2> now;
  for (const solvers::PlacementObject& o : problem.objects) now.push_back(o.current_pose);
  std::set<std::string> involved, broken;
  for (const Predicate& c : problem.constraints) {
    solvers::PlacementProblem one = problem;
    one.constraints = {c};
    bool holds = true;
    for (const solvers::Violation& v : solvers::CheckPlacement(one, now)) {
      if (v.kind != "overlap" && v.kind != "region") holds = false;
    }
    for (const std::string& id : NamedIds(c)) {
      involved.insert(id);
      if (!holds) broken.insert(id);
    }
  }
  int kept = 0;
  for (solvers::PlacementObject& o : problem.objects) {
    if (o.movable && involved.count(o.id) && !broken.count(o.id)) {
      o.candidate_pose = o.current_pose;
      ++kept;
    }
  }
  return kept;
}

// Step 3d: the layout solved, giving up as little as it must: objects that the stated relations
// name but the answer leaves where they are may stand where no layout satisfies them (three of a
// row left 10 cm apart front to back): those on the table with nothing on them may move too,
// from where they are, before the relations are dropped. `note` says what was given up.
Result<solvers::PlacementSolution> SolveLayout(solvers::PlacementProblem& problem,
                                               size_t table_objects, const TabletopScene& target,
                                               bool answer_turns, std::string* note) {
  // Objects turn only when the answer turns one ("rotated N degrees"), and then only where no
  // fixed-yaw layout exists. With turning for every answer, 5 of 480 episodes turned an object
  // (6 seeds x 40, sigma 0 / 0.05): one more succeeded, one was lost to a turned layout the move
  // check then refused (a knife's footprint 8.8 mm off the eroded table) where the fixed-yaw
  // fallback below solves it (docs/solvers.md, Rotation).
  solvers::RefineOptions refine;
  refine.rotation = answer_turns ? solvers::RotationMode::kAuto : solvers::RotationMode::kFixed;
  refine.rotation_trigger_move_m = std::numeric_limits<double>::infinity();
  auto solution = solvers::Refine(problem, refine);
  if (!solution.ok() && !problem.constraints.empty()) {
    solvers::PlacementProblem wider = problem;
    std::set<std::string> named;
    for (const Predicate& c : wider.constraints) {
      for (const std::string& id : NamedIds(c)) named.insert(id);
    }
    int freed = 0;
    for (size_t i = 0; i < table_objects; ++i) {
      solvers::PlacementObject& o = wider.objects[i];
      if (o.movable || !named.count(o.id) || !target.ObjectsOn(o.id).empty()) continue;
      o.movable = true;
      o.candidate_pose = o.current_pose;
      ++freed;
    }
    if (freed > 0) {
      auto widened = solvers::Refine(wider, refine);
      if (widened.ok()) {
        problem = std::move(wider);
        solution = std::move(widened);
        *note = std::to_string(freed) + " object(s) the relations name freed to move; ";
      }
    }
  }
  if (!solution.ok() && !problem.constraints.empty()) {
    *note = "relations dropped (" + solution.status().message() + "); ";
    problem.constraints.clear();
    solution = solvers::Refine(problem, refine);
  }
  if (!solution.ok()) return solution.status().WithContext("refinement");
  return solution;
}

// Step 3e: the solved poses into the target, stacked objects following their refined supports
// (bottom-up along chains). Returns the largest shift of a moved object from its candidate.
double ApplyLayout(const solvers::PlacementProblem& problem,
                   const solvers::PlacementSolution& solution, const std::set<std::string>& moved,
                   const LoopOptions& options, TabletopScene& target) {
  double shift = 0.0;
  for (size_t i = 0; i < problem.objects.size(); ++i) {
    if (!problem.objects[i].movable) continue;
    TableObject& o = target.Get(problem.objects[i].id);
    shift = std::max(shift, (solution.poses[i].p() - o.pose.p()).norm());
    o.pose = solution.poses[i];
  }
  for (size_t pass = 0; pass < target.objects.size(); ++pass) {
    for (TableObject& o : target.objects) {
      if (o.on && moved.count(o.id)) {
        const Vector2 spot =
            ClearStackedSpot(target, o, target.Get(*o.on), options.clearance_m + 1e-4);
        o.pose.x = spot.x();
        o.pose.y = spot.y();
      }
    }
  }
  return shift;
}

// Step 4: sequence; validate every move against the state before it and turn it into image
// coordinates of the current camera.
Result<Refined> SequenceAndValidate(const TabletopScene& perceived, const TabletopScene& target,
                                    const PinholeCamera& camera, const LoopOptions& options) {
  // The sequencer's buffer spots keep 4 mm from the table edge (see TableLevelProblem).
  TabletopScene inner = perceived;
  inner.table.polygon_T = ErodeConvex(perceived.table.polygon_T, 0.004);
  solvers::SequencerOptions seq;
  seq.clearance_m = options.clearance_m;
  seq.position_tolerance_m = 0.01;
  SPATIALCOT_ASSIGN_OR_RETURN(const auto moves, solvers::SequenceRearrangement(inner, target, seq));
  if (moves.empty())
    return FailedPreconditionError("the proposed layout is already reached; nothing to move");
  Refined refined;
  TabletopScene state = perceived;
  for (const solvers::PlannedMove& m : moves) {
    SPATIALCOT_RETURN_IF_ERROR(solvers::CheckMove(state, m, options.clearance_m)
                                   .WithContext("validation of " + m.object_id));
    SPATIALCOT_ASSIGN_OR_RETURN(vlm::ImageMove image_move, ToImage(m, state, camera));
    // A refined yaw other than the current one is executed as the move's turn.
    const double turn_rad = std::remainder(m.to.yaw_rad - m.from.yaw_rad, 2 * M_PI);
    if (std::abs(turn_rad) > 1e-9) image_move.rotation_deg = turn_rad * 180.0 / M_PI;
    RefinedMove rm;
    rm.move = image_move;
    rm.object_id = m.object_id;
    rm.category = state.Get(m.object_id).category;
    rm.from = m.from;
    rm.to = m.to;
    if (m.to_on) {
      rm.support_pose = state.Get(*m.to_on).pose;
      rm.support_category = state.Get(*m.to_on).category;
    }
    rm.reason = m.reason;
    TableObject placed = state.Get(m.object_id);
    placed.pose = m.to;
    rm.outline_to = placed.Outline(16);
    refined.moves.push_back(rm);
    SPATIALCOT_ASSIGN_OR_RETURN(state, solvers::ApplyMove(state, m));
  }
  std::ostringstream ns;
  ns << moves.size() << " move(s) sequenced:";
  for (const auto& m : moves) {
    ns << " " << m.object_id << "->(" << std::round(m.to.x * 1000) / 1000 << ", "
       << std::round(m.to.y * 1000) / 1000 << (m.to_on ? " on " + *m.to_on : "") << ")";
  }
  refined.note = ns.str();
  return refined;
}

}  // namespace

Result<Refined> RefineProposal(const SceneGraph& graph, const PinholeCamera& camera,
                               const vlm::ReasonerOutput& out, const LoopOptions& options) {
  SPATIALCOT_ASSIGN_OR_RETURN(const TabletopScene perceived, PlanningScene(graph, camera));
  std::vector<vlm::ImageMove> plan = out.layout;
  if (plan.empty() && out.move) plan.push_back(*out.move);
  if (plan.empty()) return InvalidArgumentError("the answer has no move to refine");

  const StatedSupports stated = ReadStatedSupports(graph, camera, out);
  SPATIALCOT_ASSIGN_OR_RETURN(const ResolvedPlan resolved,
                              ResolvePlan(graph, camera, perceived, plan, stated));
  TabletopScene target = TargetScene(perceived, resolved.moves);
  const bool answer_turns =
      std::any_of(resolved.moves.begin(), resolved.moves.end(),
                  [](const ResolvedMove& m) { return std::abs(m.turn_rad) > 1e-9; });

  size_t table_objects = 0;
  solvers::PlacementProblem problem =
      TableLevelProblem(perceived, target, resolved.moved, options, &table_objects);
  const int contradictory =
      AddRelationConstraints(graph, camera, out, target, resolved.moved, options, problem);
  // Implied relations are the coordinates again: only stated ones keep objects in place.
  const int kept = out.relations.empty() ? 0 : KeepWhatAlreadyHolds(problem);
  std::string note;
  SPATIALCOT_ASSIGN_OR_RETURN(const solvers::PlacementSolution solution,
                              SolveLayout(problem, table_objects, target, answer_turns, &note));
  const double shift = ApplyLayout(problem, solution, resolved.moved, options, target);

  SPATIALCOT_ASSIGN_OR_RETURN(Refined refined,
                              SequenceAndValidate(perceived, target, camera, options));
  std::ostringstream ns;
  if (contradictory > 0) ns << contradictory << " contradictory ordering(s) left out; ";
  ns << note << "refined " << table_objects << " table objects (" << problem.constraints.size()
     << " relations, " << kept << " kept in place, largest shift " << std::round(shift * 1000.0)
     << " mm, " << solution.summary.solver_used << "); " << refined.note;
  refined.note = ns.str();
  return refined;
}

}  // namespace spatialcot::planner::tabletop
