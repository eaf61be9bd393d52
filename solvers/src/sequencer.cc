#include "spatialcot/solvers/sequencer.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "spatialcot/core/free_space.h"
#include "spatialcot/solvers/placement.h"

namespace spatialcot::solvers {
namespace {

// How far `o`'s yaw is from `yaw_rad` as its footprint sees it: a box's modulo a half turn, a
// disc's 0.
double YawDifference(const TableObject& o, double yaw_rad) {
  if (o.shape == ShapeType::kCylinder) return 0.0;
  return std::abs(std::remainder(o.pose.yaw_rad - yaw_rad, M_PI));
}

std::string SupportName(const std::optional<std::string>& on) { return on ? *on : "table"; }

bool FootprintContains(const TableObject& o, const Vector2& p, double margin) {
  const Vector2 q = o.pose.InverseTransform(p);
  if (o.shape == ShapeType::kCylinder) return q.norm() <= 0.5 * o.size_m.x() - margin;
  return std::abs(q.x()) <= 0.5 * o.size_m.x() - margin &&
         std::abs(q.y()) <= 0.5 * o.size_m.y() - margin;
}

int Depth(const TabletopScene& s, const std::string& id) {
  int d = 0;
  const TableObject* o = s.Find(id);
  while (o != nullptr && o->on && d <= static_cast<int>(s.objects.size())) {
    o = s.Find(*o->on);
    ++d;
  }
  return d;
}

}  // namespace

void SequencerOptions::Validate() const {
  if (!(clearance_m >= 0.0) || !std::isfinite(clearance_m)) {
    throw std::invalid_argument("SequencerOptions: clearance_m must be finite and >= 0");
  }
  if (max_moves < 1) throw std::invalid_argument("SequencerOptions: max_moves must be >= 1");
  if (!(position_tolerance_m >= 0.0)) {
    throw std::invalid_argument("SequencerOptions: position_tolerance_m must be >= 0");
  }
  if (!(support_margin_m >= 0.0))
    throw std::invalid_argument("SequencerOptions: support_margin_m must be >= 0");
  if (!(yaw_tolerance_rad >= 0.0))
    throw std::invalid_argument("SequencerOptions: yaw_tolerance_rad must be >= 0");
}

Status CheckMove(const TabletopScene& state, const PlannedMove& move, double clearance_m) {
  const TableObject* obj = state.Find(move.object_id);
  if (obj == nullptr) return FailedPreconditionError("move: no object '" + move.object_id + "'");
  if (!state.ObjectsOn(move.object_id).empty()) {
    return InfeasibleError("move " + move.object_id + ": " +
                           state.ObjectsOn(move.object_id).front() +
                           " stands on it (unstack first)");
  }
  const Pose2 pose = move.to;
  const double exc = FootprintExcursion(obj->footprint(), pose, state.table.polygon_T);
  if (exc > 0.0) {
    std::ostringstream os;
    os << "move " << move.object_id << ": the footprint leaves the table by " << exc << " m";
    return InfeasibleError(os.str());
  }
  if (move.to_on) {
    if (*move.to_on == move.object_id)
      return InfeasibleError("move " + move.object_id + ": onto itself");
    const TableObject* s = state.Find(*move.to_on);
    if (s == nullptr)
      return InfeasibleError("move " + move.object_id + ": no support '" + *move.to_on + "'");
    if (!FootprintContains(*s, pose.p(), 0.0)) {
      return InfeasibleError("move " + move.object_id + ": the centre is off " + *move.to_on);
    }
  }
  // On its level, and at other levels where the height ranges overlap.
  // The clearance is kept across levels too: a stacked object overhanging a neighbour whose top
  // is within it of the stacked object's bottom (perceived heights carry their error).
  const auto blockers =
      PlacementConflicts(state, move.object_id, pose, move.to_on, clearance_m, clearance_m);
  if (!blockers.empty()) {
    return InfeasibleError("move " + move.object_id + " to " + SupportName(move.to_on) +
                           ": within the clearance of " + blockers.front());
  }
  return Status::Ok();
}

Result<TabletopScene> ApplyMove(const TabletopScene& scene, const PlannedMove& move) {
  TabletopScene out = scene;
  TableObject* obj = out.Find(move.object_id);
  if (obj == nullptr) return FailedPreconditionError("move: no object '" + move.object_id + "'");
  if (!out.ObjectsOn(move.object_id).empty()) {
    return FailedPreconditionError("move " + move.object_id + ": " +
                                   out.ObjectsOn(move.object_id).front() + " stands on it");
  }
  if (move.to_on && (!out.Has(*move.to_on) || *move.to_on == move.object_id)) {
    return FailedPreconditionError("move " + move.object_id + ": invalid support '" + *move.to_on +
                                   "'");
  }
  obj->pose = move.to;
  obj->on = move.to_on;
  return out;
}

Result<std::vector<TabletopScene>> ApplyMoves(const TabletopScene& scene,
                                              const std::vector<PlannedMove>& moves) {
  std::vector<TabletopScene> out;
  TabletopScene s = scene;
  for (const auto& m : moves) {
    SPATIALCOT_ASSIGN_OR_RETURN(s, ApplyMove(s, m));
    out.push_back(s);
  }
  return out;
}

Result<std::vector<PlannedMove>> SequenceRearrangement(const TabletopScene& current,
                                                       const TabletopScene& target,
                                                       const SequencerOptions& options) {
  options.Validate();
  SPATIALCOT_RETURN_IF_ERROR(current.Validate().WithContext("current scene"));
  SPATIALCOT_RETURN_IF_ERROR(target.Validate().WithContext("target scene"));
  if (current.objects.size() != target.objects.size()) {
    return InvalidArgumentError("target scene has " + std::to_string(target.objects.size()) +
                                " objects, the current scene " +
                                std::to_string(current.objects.size()));
  }
  for (const auto& o : current.objects) {
    if (!target.Has(o.id)) return InvalidArgumentError("target scene lacks object '" + o.id + "'");
  }
  const double c = options.clearance_m;
  // The target itself must be a valid layout (the target's poses, its yaws included: the world
  // turns an object on a move).
  TabletopScene goal = current;
  for (auto& o : goal.objects) {
    const TableObject& t = target.Get(o.id);
    o.pose = t.pose;
    o.on = t.on;
  }
  SPATIALCOT_RETURN_IF_ERROR(goal.Validate().WithContext("target scene"));
  // Objects that stay where they are need no check: their state is what the world is (a
  // perceived scene may show two of them closer than the clearance, or sticking out of the
  // perceived table outline); only pairs with a moved object are checked.
  auto moves_somewhere = [&](const TableObject& g) {
    const TableObject& s = current.Get(g.id);
    return s.on != g.on || (s.pose.p() - g.pose.p()).norm() > options.position_tolerance_m;
  };
  for (size_t i = 0; i < goal.objects.size(); ++i) {
    const TableObject& a = goal.objects[i];
    const bool a_moves = moves_somewhere(a);
    if (a_moves && !a.on &&
        FootprintExcursion(a.footprint(), a.pose, goal.table.polygon_T) > 1e-9) {
      return InfeasibleError("target layout: " + a.id + " leaves the table");
    }
    if (a_moves && a.on &&
        !FootprintContains(goal.Get(*a.on), a.pose.p(), options.support_margin_m)) {
      return InfeasibleError("target layout: the centre of " + a.id + " is off " + *a.on);
    }
    for (size_t j = i + 1; j < goal.objects.size(); ++j) {
      const TableObject& b = goal.objects[j];
      if (a.on != b.on || (!a_moves && !moves_somewhere(b))) continue;
      if (FootprintsOverlap(a.footprint(), a.pose, b.footprint(), b.pose, c - 1e-9)) {
        return InfeasibleError("target layout: " + a.id + " and " + b.id +
                               " overlap or are closer than the clearance");
      }
    }
    // Across levels: a stacked object that overhangs its support runs into neighbours at its
    // height (and they into it).
    if (a_moves) {
      for (const std::string& b : PlacementConflicts(goal, a.id, a.pose, a.on, c - 1e-9, c)) {
        if (goal.Get(b).on == a.on) continue;  // same level: checked above
        return InfeasibleError("target layout: " + a.id + " runs into " + b +
                               " (closer than the clearance at a height both reach)");
      }
    }
  }

  TabletopScene state = current;
  std::vector<PlannedMove> moves;
  auto at_target = [&](const std::string& id) {
    const TableObject& s = state.Get(id);
    const TableObject& g = goal.Get(id);
    return s.on == g.on && (s.pose.p() - g.pose.p()).norm() <= options.position_tolerance_m &&
           YawDifference(s, g.pose.yaw_rad) <= options.yaw_tolerance_rad;
  };
  auto placeable = [&](const std::string& id, const Pose2& pose,
                       const std::optional<std::string>& on) {
    PlannedMove m;
    m.object_id = id;
    m.to = pose;
    m.to_on = on;
    if (!CheckMove(state, m, c).ok()) return false;
    if (on && !FootprintContains(state.Get(*on), pose.p(), options.support_margin_m)) return false;
    return true;
  };
  auto do_move = [&](const std::string& id, const Pose2& to, const std::optional<std::string>& on,
                     std::string reason) -> Status {
    if (static_cast<int>(moves.size()) >= options.max_moves) {
      return InfeasibleError("rearrangement needs more than max_moves = " +
                             std::to_string(options.max_moves) + " moves");
    }
    PlannedMove m;
    m.object_id = id;
    m.from = state.Get(id).pose;
    m.from_on = state.Get(id).on;
    m.to = to;
    m.to_on = on;
    m.reason = std::move(reason);
    SPATIALCOT_RETURN_IF_ERROR(CheckMove(state, m, c));
    SPATIALCOT_ASSIGN_OR_RETURN(state, ApplyMove(state, m));
    moves.push_back(m);
    return Status::Ok();
  };
  std::vector<std::string> pending_ids;
  auto pending = [&] {
    std::vector<std::string> p;
    for (const auto& o : state.objects) {
      if (!at_target(o.id)) p.push_back(o.id);
    }
    std::stable_sort(p.begin(), p.end(), [&](const std::string& a, const std::string& b) {
      return Depth(goal, a) < Depth(goal, b);
    });
    return p;
  };
  // A table spot for `id` away from the other table-level objects and (when possible) from the
  // targets of the objects still to be placed: the position of its exact free space (core
  // free_space.h) nearest its current position and at least position_tolerance_m from it. (A
  // free space, not a solve: with one free object it is exact, where a failing Refine per start
  // took seconds on a full table.)
  auto buffer_spot = [&](const std::string& id,
                         const std::optional<std::string>& freeing) -> Result<Pose2> {
    const TableObject& obj = state.Get(id);
    std::vector<PlacedFootprint> obstacles;
    for (const auto& o : state.objects) {
      if (o.id != id && !o.on) obstacles.push_back({o.footprint(), o.pose});
    }
    // The target the move must free stays reserved in every pass (else the object could land
    // back in its way); the other pending targets only in the first.
    if (freeing && !goal.Get(*freeing).on) {
      obstacles.push_back({goal.Get(*freeing).footprint(), goal.Get(*freeing).pose});
    }
    const size_t required = obstacles.size();
    for (const auto& p : pending()) {
      const TableObject& g = goal.Get(p);
      if (p != id && p != freeing && !g.on) obstacles.push_back({g.footprint(), g.pose});
    }
    FreeSpaceOptions free_options;
    free_options.clearance_m = c + 1e-4;
    for (const size_t n : {obstacles.size(), required}) {  // with reservations, then without
      const std::vector<PlacedFootprint> now(obstacles.begin(), obstacles.begin() + n);
      const FreeSpace free = ComputeFreeSpace(state.table.polygon_T, now, obj.footprint(),
                                              obj.pose.yaw_rad, free_options);
      // A spot where the object already is would be no move at all.
      if (const auto p = free.Nearest(obj.pose.p(), options.position_tolerance_m)) {
        return Pose2{p->x(), p->y(), obj.pose.yaw_rad};
      }
    }
    // An empty free space is an answer: how much room there is (to the centimetre).
    const std::vector<PlacedFootprint> now(obstacles.begin(), obstacles.begin() + required);
    free_options.disc_tolerance_m = 0.005;
    const auto disc = LargestFreeDisc(state.table.polygon_T, now, free_options);
    std::ostringstream os;
    os << "no buffer spot on the table for " << id << " ("
       << (obj.category.empty() ? std::string() : obj.category + ", ")
       << std::round(obj.footprint().BoundingRadius() * 200.0) << " cm across): largest free disc "
       << (disc ? std::round(disc->radius_m * 200.0) : 0.0) << " cm";
    return InfeasibleError(os.str());
  };
  auto top_of = [&](std::string id) {
    for (size_t guard = 0; guard <= state.objects.size(); ++guard) {
      const auto above = state.ObjectsOn(id);
      if (above.empty()) break;
      id = above.front();
    }
    return id;
  };
  // Moves `id` (free) to its target when possible, else to a buffer spot on the table.
  auto clear_away = [&](const std::string& id, const std::optional<std::string>& freeing,
                        const std::string& why) -> Status {
    const TableObject& g = goal.Get(id);
    const Pose2 tp = g.pose;
    const bool support_ready = !g.on || (at_target(*g.on) && *g.on != id);
    if (!at_target(id) && support_ready && placeable(id, tp, g.on)) {
      return do_move(id, tp, g.on, "target (" + why + ")");
    }
    SPATIALCOT_ASSIGN_OR_RETURN(const Pose2 spot, buffer_spot(id, freeing));
    return do_move(id, spot, std::nullopt, "buffer (" + why + ")");
  };

  for (;;) {
    const std::vector<std::string> todo = pending();
    if (todo.empty()) break;
    bool moved = false;
    // 1. Anything that can go straight to its target, bottom-up.
    for (const auto& id : todo) {
      if (!state.ObjectsOn(id).empty()) continue;
      const TableObject& g = goal.Get(id);
      if (g.on && (!at_target(*g.on) || *g.on == id)) continue;
      const Pose2 tp = g.pose;
      if (placeable(id, tp, g.on)) {
        SPATIALCOT_RETURN_IF_ERROR(do_move(id, tp, g.on, "target"));
        moved = true;
        break;
      }
    }
    if (moved) continue;
    // 2. Unstack: a pending object with something on it.
    for (const auto& id : todo) {
      if (state.ObjectsOn(id).empty()) continue;
      SPATIALCOT_RETURN_IF_ERROR(clear_away(top_of(id), std::nullopt, "unstack, frees " + id));
      moved = true;
      break;
    }
    if (moved) continue;
    // 3. A target spot taken (or too close) by another object: move that one away.
    for (const auto& id : todo) {
      const TableObject& g = goal.Get(id);
      if (g.on && !at_target(*g.on)) continue;  // its support comes first
      const Pose2 tp = g.pose;
      for (const auto& b : PlacementConflicts(state, id, tp, g.on, c)) {
        // One at its own target stays: the target layout keeps the two apart (checked above),
        // so what blocks is something else (moving it away would only bring it back).
        if (at_target(b)) continue;
        SPATIALCOT_RETURN_IF_ERROR(clear_away(top_of(b), id, "blocks " + id));
        moved = true;
        break;
      }
      if (moved) break;
    }
    if (moved) continue;
    // 4. A target support that is occupied by something else at its own target level.
    std::ostringstream os;
    os << "rearrangement: no move makes progress; pending:";
    for (const auto& id : todo) os << " " << id;
    return InfeasibleError(os.str());
  }
  return moves;
}

Result<ImageMovePoints> MoveToImage(const PlannedMove& move, const TabletopScene& state_before,
                                    const PinholeCamera& camera) {
  const TableObject* obj = state_before.Find(move.object_id);
  if (obj == nullptr)
    return FailedPreconditionError("MoveToImage: no object '" + move.object_id + "'");
  const double z_top = state_before.BaseHeight(obj->id) + obj->height_m();
  double z_end = 0.0;
  if (move.to_on) {
    const TableObject* s = state_before.Find(*move.to_on);
    if (s == nullptr)
      return FailedPreconditionError("MoveToImage: no support '" + *move.to_on + "'");
    z_end = state_before.BaseHeight(s->id) + s->height_m();
  }
  ImageMovePoints out;
  SPATIALCOT_ASSIGN_OR_RETURN(out.start_norm,
                              camera.ProjectToNormalized(Vector3(obj->pose.x, obj->pose.y, z_top)));
  SPATIALCOT_ASSIGN_OR_RETURN(out.end_norm,
                              camera.ProjectToNormalized(Vector3(move.to.x, move.to.y, z_end)));
  return out;
}

}  // namespace spatialcot::solvers
