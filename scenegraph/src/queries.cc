// Scene-graph queries.
#include "spatialcot/scenegraph/queries.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

#include "internal.h"

namespace spatialcot::scenegraph {

const SceneObject* ObjectAtPixel(const SceneGraph& graph, const Vector2& xy_norm,
                                 double radius_px) {
  if (graph.point_object.empty() || graph.width <= 0 || graph.height <= 0 ||
      graph.point_object.size() != size_t(graph.width) * graph.height) {
    return nullptr;
  }
  const double u = xy_norm.x() * graph.width, v = xy_norm.y() * graph.height;
  const int u0 = static_cast<int>(std::floor(u)), v0 = static_cast<int>(std::floor(v));
  const int r = static_cast<int>(std::ceil(std::max(0.0, radius_px)));
  double best = std::numeric_limits<double>::infinity();
  int best_id = -1;
  for (int dv = -r; dv <= r; ++dv) {
    for (int du = -r; du <= r; ++du) {
      const int uu = u0 + du, vv = v0 + dv;
      if (uu < 0 || vv < 0 || uu >= graph.width || vv >= graph.height) continue;
      const int id = graph.point_object[size_t(vv) * graph.width + uu];
      if (id < 0) continue;
      const double d = std::hypot(uu + 0.5 - u, vv + 0.5 - v);
      if (d <= std::max(radius_px, 0.71) && d < best) {
        best = d;
        best_id = id;
      }
    }
  }
  return best_id >= 0 ? graph.Find(best_id) : nullptr;
}

const SceneObject* ObjectAt(const SceneGraph& graph, const PinholeCamera& camera_in_F,
                            const Vector2& xy_norm) {
  const SceneObject* best_inside = nullptr;
  double best_depth = std::numeric_limits<double>::infinity();
  const SceneObject* nearest = nullptr;
  double nearest_d = 0.05;
  for (const auto& o : graph.objects) {
    // The object's footprint prism (bottom to top) projected into the image.
    std::vector<Vector2> img;
    for (const auto& v : o.footprint_S) {
      for (double z : {o.bottom_m, o.height_m}) {
        const Vector3 p_F = graph.support.X_FS * Vector3(v.x(), v.y(), z);
        auto pr = camera_in_F.ProjectToNormalized(p_F);
        if (pr.ok()) img.push_back(*pr);
      }
    }
    if (img.size() >= 3) {
      const Polygon2 hull = internal::ConvexHull(img);
      if (hull.size() >= 3 && PolygonContains(hull, xy_norm)) {
        const double depth = camera_in_F.Depth(o.centroid_F);
        if (depth < best_depth) {
          best_depth = depth;
          best_inside = &o;
        }
      }
    }
    auto pc = camera_in_F.ProjectToNormalized(o.centroid_F);
    if (pc.ok()) {
      const double d = (*pc - xy_norm).norm();
      if (d < nearest_d) {
        nearest_d = d;
        nearest = &o;
      }
    }
  }
  return best_inside ? best_inside : nearest;
}

std::vector<const SceneObject*> ObjectsOfCategory(const SceneGraph& graph,
                                                  const std::string& category) {
  auto lower = [](std::string s) {
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  };
  const std::string want = lower(category);
  std::vector<const SceneObject*> out;
  for (const auto& o : graph.objects) {
    if (!o.category.empty() && lower(o.category) == want) out.push_back(&o);
  }
  std::sort(out.begin(), out.end(), [](auto* a, auto* b) { return a->id < b->id; });
  return out;
}

std::vector<std::string> RelationsBetween(const SceneGraph& graph, int subject, int object) {
  std::vector<std::string> out;
  for (const auto& r : graph.relations) {
    if (r.subject == subject && r.object == object) out.push_back(r.relation);
  }
  return out;
}

double FreeRadiusAt(const SceneGraph& graph, const Vector2& p_S) {
  double r = std::numeric_limits<double>::infinity();
  if (graph.support.hull_S.size() >= 3) {
    const double d = SignedDistanceToPolygon(graph.support.hull_S, p_S);
    if (d >= 0) return 0.0;
    r = -d;
  }
  for (const auto& o : graph.objects) {
    if (o.footprint_S.size() >= 3) {
      const double d = SignedDistanceToPolygon(o.footprint_S, p_S);
      if (d <= 0) return 0.0;
      r = std::min(r, d);
    } else {
      for (const auto& v : o.footprint_S) r = std::min(r, (v - p_S).norm());
    }
  }
  return r;
}

}  // namespace spatialcot::scenegraph
