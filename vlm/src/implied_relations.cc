#include "spatialcot/vlm/implied_relations.h"

#include <cmath>
#include <limits>
#include <map>

namespace spatialcot::vlm {
namespace {

int ObjectAtPixel(const SceneGraph& g, const Vector2& xy, double radius_px) {
  if (g.width <= 0 || g.height <= 0 || g.point_object.empty()) return -1;
  const double u0 = xy.x() * g.width, v0 = xy.y() * g.height;
  int best = -1;
  double best_d = radius_px * radius_px;
  const int r = static_cast<int>(std::ceil(radius_px));
  for (int v = static_cast<int>(v0) - r; v <= static_cast<int>(v0) + r; ++v) {
    for (int u = static_cast<int>(u0) - r; u <= static_cast<int>(u0) + r; ++u) {
      if (u < 0 || v < 0 || u >= g.width || v >= g.height) continue;
      const int id = g.point_object[static_cast<size_t>(v) * g.width + u];
      if (id < 0) continue;
      const double d = (u + 0.5 - u0) * (u + 0.5 - u0) + (v + 0.5 - v0) * (v + 0.5 - v0);
      if (d <= best_d) {
        best_d = d;
        best = id;
      }
    }
  }
  return best;
}

// Half extent of an oriented footprint box along a unit axis of S.
double HalfExtent(const SceneObject& o, const Vector2& axis) {
  const double c = std::cos(o.footprint_pose_S.yaw_rad), s = std::sin(o.footprint_pose_S.yaw_rad);
  const Vector2 ax(c, s), ay(-s, c);
  return 0.5 * (o.footprint_size_m.x() * std::abs(ax.dot(axis)) +
                o.footprint_size_m.y() * std::abs(ay.dot(axis)));
}

}  // namespace

std::vector<IntendedRelation> ImpliedRelations(const ReasonerOutput& output,
                                               const SceneGraph& graph, const PinholeCamera& camera,
                                               const ImpliedRelationOptions& options) {
  std::vector<ImageMove> moves = output.layout;
  if (moves.empty() && output.move) moves.push_back(*output.move);
  // Proposed footprint centres in S for the moved objects; current ones for the rest.
  const Plane support{graph.support.normal, graph.support.offset};
  const Isometry3 X_SF = graph.support.X_FS.inverse();
  std::map<int, Vector2> proposed;
  std::map<int, Vector2> start_of;
  // A start at an earlier move's end names the object put there (set aside, then moved on): an
  // object's last move is its proposed place.
  std::vector<std::pair<Vector2, int>> ends;
  for (const ImageMove& m : moves) {
    int id = -1;
    for (const auto& [end, moved] : ends)
      if ((m.start_norm - end).norm() < options.same_point_norm) id = moved;
    if (id < 0) id = ObjectAtPixel(graph, m.start_norm, options.pick_radius_px);
    if (id < 0) continue;
    const auto p_F = camera.NormalizedToPlane(m.end_norm, support);
    if (!p_F.ok()) continue;
    proposed[id] = (X_SF * *p_F).head<2>();
    start_of.emplace(id, m.start_norm);
    ends.emplace_back(m.end_norm, id);
  }
  auto position = [&](const SceneObject& o) {
    const auto it = proposed.find(o.id);
    return it != proposed.end() ? it->second : o.footprint_pose_S.p();
  };
  auto image_point = [&](const SceneObject& o) -> std::optional<Vector2> {
    const auto it = start_of.find(o.id);
    if (it != start_of.end()) return it->second;
    const auto xy = camera.ProjectToNormalized(o.centroid_F);
    if (!xy.ok() || !PinholeCamera::InImage(*xy)) return std::nullopt;
    return *xy;
  };
  std::vector<IntendedRelation> out;
  for (const auto& [id, p] : proposed) {
    const SceneObject* subject = graph.Find(id);
    if (subject == nullptr || subject->on) continue;
    const SceneObject* nearest = nullptr;
    double nearest_d = options.max_distance_m;
    for (const SceneObject& o : graph.objects) {
      if (o.id == id || o.on) continue;
      const double d = (position(o) - p).norm();
      if (d < nearest_d) {
        nearest_d = d;
        nearest = &o;
      }
    }
    if (nearest == nullptr) continue;
    const Vector2 d = p - position(*nearest);
    const bool along_x = std::abs(d.x()) >= std::abs(d.y());
    const Vector2 axis = along_x ? Vector2::UnitX() : Vector2::UnitY();
    const double gap =
        std::abs(d.dot(axis)) - HalfExtent(*subject, axis) - HalfExtent(*nearest, axis);
    if (gap < options.margin_m) continue;
    const auto ref_xy = image_point(*nearest);
    if (!ref_xy) continue;
    IntendedRelation r;
    r.relation = along_x ? (d.x() > 0 ? Relation::kRightOf : Relation::kLeftOf)
                         : (d.y() > 0 ? Relation::kBehind : Relation::kInFrontOf);
    r.subject_norm = start_of[id];
    r.reference_norm = *ref_xy;
    r.margin_m = options.margin_m;
    out.push_back(r);
  }
  return out;
}

}  // namespace spatialcot::vlm
