#include "spatialcot/planner/perception.h"

#include <cmath>

namespace spatialcot::planner {

PointCloud TransformCloud(const PointCloud& cloud_C, const Isometry3& X_TC, double min_z_T) {
  PointCloud out = cloud_C;
  out.frame = "table";
  const Eigen::Matrix3f R = X_TC.linear().cast<float>();
  const Eigen::Vector3f t = X_TC.translation().cast<float>();
  for (CloudPoint& p : out.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    const Eigen::Vector3f q = R * Eigen::Vector3f(p.x, p.y, p.z) + t;
    if (q.z() < min_z_T) {
      p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
      continue;
    }
    p.x = q.x();
    p.y = q.y();
    p.z = q.z();
  }
  return out;
}

// Moves every edge of a convex CCW polygon inwards by d and intersects neighbouring edges; keeps
// the polygon when it would vanish.
Polygon2 ErodeConvex(const Polygon2& polygon, double d) {
  const size_t n = polygon.size();
  if (n < 3) return polygon;
  std::vector<std::pair<Vector2, Vector2>> lines;  // point, direction
  for (size_t i = 0; i < n; ++i) {
    const Vector2 a = polygon[i], b = polygon[(i + 1) % n];
    const Vector2 dir = (b - a).normalized();
    if (!dir.allFinite()) continue;
    const Vector2 inward(-dir.y(), dir.x());
    lines.emplace_back(a + d * inward, dir);
  }
  Polygon2 out;
  for (size_t i = 0; i < lines.size(); ++i) {
    const auto& [p, u] = lines[(i + lines.size() - 1) % lines.size()];
    const auto& [q, v] = lines[i];
    const double cross = u.x() * v.y() - u.y() * v.x();
    if (std::abs(cross) < 1e-9) continue;  // collinear edges
    const double t = ((q - p).x() * v.y() - (q - p).y() * v.x()) / cross;
    out.push_back(p + t * u);
  }
  if (out.size() < 3 || SignedArea(out) <= 0.0 || SignedArea(out) > SignedArea(polygon))
    return polygon;
  return out;
}

void CompleteStacking(SceneGraph& graph) {
  std::vector<std::optional<int>> support(graph.objects.size());
  for (size_t i = 0; i < graph.objects.size(); ++i) {
    const SceneObject& g = graph.objects[i];
    if (g.on || g.bottom_m < 0.004) continue;
    const SceneObject* best = nullptr;
    for (size_t j = 0; j < graph.objects.size(); ++j) {
      const SceneObject& s = graph.objects[j];
      if (j == i || s.on == g.id) continue;
      if (std::abs(s.height_m - g.bottom_m) > 0.015) continue;
      if (!PolygonContains(s.footprint_S, g.footprint_pose_S.p(), 0.005)) continue;
      if (best == nullptr || s.height_m > best->height_m) best = &s;
    }
    if (best != nullptr) support[i] = best->id;
  }
  for (size_t i = 0; i < graph.objects.size(); ++i) {
    if (!support[i]) continue;
    SceneObject& g = graph.objects[i];
    // Two thin objects over each other's centres: keep the graph acyclic.
    if (const SceneObject* s = graph.Find(*support[i]); s == nullptr || s->on == g.id) continue;
    g.on = support[i];
    graph.relations.push_back({g.id, "on", *support[i], 0.0});
    graph.relations.push_back({*support[i], "supports", g.id, 0.0});
  }
}

std::string PerceivedId(int id) { return "o" + std::to_string(id); }

Result<TabletopScene> PerceivedScene(const SceneGraph& graph) {
  TabletopScene scene;
  if (graph.support.hull_S.size() < 3) {
    return FailedPreconditionError("the scene graph has no support outline (table top)");
  }
  // The outline of the table's visible points reaches a few millimetres past the real edge
  // (depth noise): erode it so that "inside the table" holds for the real table too.
  scene.table.polygon_T = ErodeConvex(MakeCounterClockwise(graph.support.hull_S), 0.015);
  scene.table.height_m = 0.0;  // unknown from the cloud; unused by the planner
  for (const SceneObject& o : graph.objects) {
    TableObject t;
    t.id = PerceivedId(o.id);
    t.category = o.category.empty() ? "object" : o.category;
    const Vector2 size = o.footprint_size_m.cwiseMax(0.005);
    const double box_area = size.x() * size.y();
    const double hull_area = std::abs(SignedArea(o.footprint_S));
    const double aspect = std::max(size.x(), size.y()) / std::min(size.x(), size.y());
    // A disc fills pi/4 ~ 0.785 of its bounding square, a box all of it.
    const bool round = aspect < 1.15 && box_area > 0.0 && hull_area / box_area < 0.88;
    const double own_height = std::max(0.005, o.height_m - o.bottom_m);
    if (round) {
      t.shape = ShapeType::kCylinder;
      const double d = std::max(size.x(), size.y());
      t.size_m = Vector3(d, d, own_height);
      t.pose = Pose2{o.footprint_pose_S.x, o.footprint_pose_S.y, 0.0};
    } else {
      t.shape = ShapeType::kBox;
      t.size_m = Vector3(size.x(), size.y(), own_height);
      t.pose = o.footprint_pose_S;
    }
    if (o.on) t.on = PerceivedId(*o.on);
    scene.objects.push_back(std::move(t));
  }
  // Drop supports that the graph lost (keeps the scene valid).
  for (auto& t : scene.objects) {
    if (t.on && !scene.Has(*t.on)) t.on.reset();
  }
  if (Status s = scene.Validate(); !s.ok()) return s.WithContext("perceived scene");
  return scene;
}

}  // namespace spatialcot::planner
