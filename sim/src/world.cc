#include "spatialcot/sim/world.h"

#include <cmath>
#include <stdexcept>

#include "spatialcot/sim/categories.h"

namespace spatialcot::sim {
namespace {

const TabletopScene& ValidatedScene(const TabletopTask& task) {
  const Status s = task.scene.Validate();
  if (!s.ok()) throw std::invalid_argument("TabletopWorld: invalid scene: " + s.message());
  if (task.step_limit <= 0)
    throw std::invalid_argument("TabletopWorld: step_limit must be positive");
  return task.scene;
}

std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3f", v);
  return buf;
}

}  // namespace

void WorldOptions::Validate() const {
  render.Validate();
  if (width_px < 16 || height_px < 16)
    throw std::invalid_argument("WorldOptions: image must be at least 16 x 16 pixels");
}

std::string TopOfStack(const TabletopScene& scene, std::string picked, const Vector2& hit_xy_T) {
  for (size_t guard = 0; guard <= scene.objects.size(); ++guard) {
    const auto above = scene.ObjectsOn(picked);
    if (above.empty()) break;
    // Several objects on one support: follow the one whose footprint is nearest the hit point.
    std::string next = above.front();
    double best = std::numeric_limits<double>::infinity();
    for (const auto& id : above) {
      const TableObject& o = scene.Get(id);
      const double d = FootprintContainsPoint(o, hit_xy_T) ? -1.0 : (o.pose.p() - hit_xy_T).norm();
      if (d < best) {
        best = d;
        next = id;
      }
    }
    picked = next;
  }
  return picked;
}

std::string MoveStatusName(MoveStatus status) {
  switch (status) {
    case MoveStatus::kOk:
      return "ok";
    case MoveStatus::kCollision:
      return "collision";
    case MoveStatus::kOffTable:
      return "off_table";
    case MoveStatus::kInvalidStart:
      return "invalid_start";
    case MoveStatus::kStepLimit:
      return "step_limit";
    case MoveStatus::kFinished:
      return "finished";
  }
  return "unknown";
}

TabletopWorld::TabletopWorld(TabletopTask task, WorldOptions options)
    : task_(std::move(task)),
      options_((options.Validate(), options)),
      scene_(ValidatedScene(task_)),
      camera_(TabletopCamera(scene_, options_.view, options_.width_px, options_.height_px)) {}

const Observation& TabletopWorld::Observe() {
  if (!observation_) {
    RenderOptions r = options_.render;
    r.seed = options_.render.seed + static_cast<uint64_t>(steps_);
    observation_ = Render(scene_, camera_, r);
  }
  return *observation_;
}

MoveOutcome TabletopWorld::Move(const Vector2& start_norm, const Vector2& end_norm,
                                double turn_rad) {
  if (!std::isfinite(turn_rad)) {
    throw std::invalid_argument("TabletopWorld::Move: turn_rad must be finite");
  }
  MoveOutcome out;
  if (finished_) {
    out.status = step_limit_reached_ && !collided_ && !outcome_ ? MoveStatus::kStepLimit
                                                                : MoveStatus::kFinished;
    out.message = "the episode has ended (" + end_message_ + "); move ignored";
    return out;
  }
  ++steps_;
  observation_.reset();
  auto finish_if_limit = [&] {
    if (steps_ >= task_.step_limit && !finished_) {
      finished_ = true;
      step_limit_reached_ = true;
      end_message_ = "step limit " + std::to_string(task_.step_limit) + " reached";
      out.message += "; " + end_message_;
    }
  };

  // Pick: the first object on the start ray, then up its stack to the top object.
  const Ray start_ray = camera_.RayThroughNormalized(start_norm);
  const auto start_hit = CastRay(scene_, start_ray, -1, false);
  if (!start_hit || start_hit->kind != SceneHit::Kind::kObject) {
    ++invalid_actions_;
    out.status = MoveStatus::kInvalidStart;
    out.message = "no object at start (" + Fmt(start_norm.x()) + ", " + Fmt(start_norm.y()) +
                  "): invalid action";
    finish_if_limit();
    return out;
  }
  const std::string picked =
      TopOfStack(scene_, scene_.objects[static_cast<size_t>(start_hit->object_index)].id,
                 start_hit->p_W.head<2>());
  out.object_id = picked;
  int picked_index = -1;
  for (size_t i = 0; i < scene_.objects.size(); ++i)
    if (scene_.objects[i].id == picked) picked_index = static_cast<int>(i);
  TableObject& obj = scene_.objects[static_cast<size_t>(picked_index)];

  // Place: on a supporting top surface hit first by the end ray (the held object ignored),
  // else where the ray meets the table plane z = 0.
  const Ray end_ray = camera_.RayThroughNormalized(end_norm);
  const auto end_hit = CastRay(scene_, end_ray, picked_index, false);
  std::optional<std::string> support;
  Vector2 p_T;
  if (end_hit && end_hit->kind == SceneHit::Kind::kObject && end_hit->top_surface) {
    const TableObject& s = scene_.objects[static_cast<size_t>(end_hit->object_index)];
    const CategoryInfo* c = FindCategory(s.category);
    if (c != nullptr && c->can_support) {
      support = s.id;
      p_T = end_hit->p_W.head<2>();
    }
  }
  if (!support) {
    const auto on_plane = IntersectRayPlane(end_ray, Plane{Vector3::UnitZ(), 0.0});
    if (!on_plane.ok()) {
      out.status = MoveStatus::kOffTable;
      out.message = "end (" + Fmt(end_norm.x()) + ", " + Fmt(end_norm.y()) +
                    ") does not meet the table plane: off the table";
      collided_ = finished_ = true;
      end_message_ = "collision: " + out.message;
      return out;
    }
    p_T = on_plane->head<2>();
  }
  out.placed_pose = Pose2{p_T.x(), p_T.y(), std::remainder(obj.pose.yaw_rad + turn_rad, 2 * M_PI)};
  out.placed_on = support;
  const Footprint fp = obj.footprint();

  auto fail = [&](MoveStatus status, const std::string& why) {
    out.status = status;
    out.message = picked + " -> (" + Fmt(p_T.x()) + ", " + Fmt(p_T.y()) + ") on " +
                  (support ? *support : std::string("table")) + ": " + why;
    collided_ = finished_ = true;
    end_message_ = "collision: " + out.message;
    return out;
  };
  const double excursion = FootprintExcursion(fp, out.placed_pose, scene_.table.polygon_T);
  if (excursion > 0.0) {
    return fail(MoveStatus::kOffTable,
                "the footprint leaves the table by " + Fmt(excursion) + " m");
  }
  if (support && !FootprintContainsPoint(scene_.Get(*support), p_T)) {
    return fail(MoveStatus::kCollision, "the centre is off the supporter's footprint");
  }
  // Same level, and other levels where the height ranges overlap (an overhang into a taller
  // neighbour).
  if (const auto hit = PlacementConflicts(scene_, picked, out.placed_pose, support); !hit.empty()) {
    const TableObject& other = scene_.Get(hit.front());
    const double d = FootprintSignedDistance(fp, out.placed_pose, other.footprint(), other.pose);
    return fail(MoveStatus::kCollision, "overlaps " + other.id + " by " + Fmt(-d) + " m");
  }
  obj.pose = out.placed_pose;
  obj.on = support;
  out.status = MoveStatus::kOk;
  out.message = "moved " + picked + " to (" + Fmt(p_T.x()) + ", " + Fmt(p_T.y()) + ") on " +
                (support ? *support : std::string("table"));
  finish_if_limit();
  return out;
}

EpisodeOutcome TabletopWorld::Done() {
  if (outcome_) return *outcome_;
  finished_ = true;
  EpisodeOutcome e;
  e.goal = CheckGoal(task_.goal, scene_);
  e.collided = collided_;
  e.steps = steps_;
  e.invalid_actions = invalid_actions_;
  e.success = e.goal.holds && !collided_;
  if (collided_) {
    e.message = "failed: " + end_message_;
  } else if (e.goal.holds) {
    e.message = "success: the goal holds after " + std::to_string(steps_) + " steps";
  } else {
    e.message = "failed: the goal does not hold";
    if (step_limit_reached_) e.message += " (" + end_message_ + ")";
  }
  if (end_message_.empty()) end_message_ = "done";
  outcome_ = e;
  return e;
}

}  // namespace spatialcot::sim
