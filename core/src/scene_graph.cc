#include "spatialcot/core/scene_graph.h"

#include <algorithm>
#include <limits>
#include <optional>
#include <stdexcept>

namespace spatialcot {

const SceneObject* SceneGraph::Find(int id) const {
  for (const auto& o : objects)
    if (o.id == id) return &o;
  return nullptr;
}

const SceneObject& SceneGraph::Get(int id) const {
  const SceneObject* o = Find(id);
  if (o == nullptr)
    throw std::out_of_range("SceneGraph::Get: no object with id " + std::to_string(id));
  return *o;
}

namespace {
Json Vec(const Vector3& v) { return Json::array({v.x(), v.y(), v.z()}); }
}  // namespace

void SetFootprint(SceneObject& object, Polygon2 outline_S) {
  SetFootprint(object, std::move(outline_S), {});
}

namespace {

// The rim fitted to silhouette points (twice, the second time without points more than three
// median residuals off the first fit), grown where the outline stands out by more than 8 mm;
// nullopt when the points fit no circle.
std::optional<Circle> FitRim(const std::vector<Vector2>& edge_S, const Polygon2& outline_S) {
  Circle fit = FitCircle(edge_S);
  if (!(fit.radius_m > 0.0)) return std::nullopt;
  std::vector<double> residual;
  residual.reserve(edge_S.size());
  for (const Vector2& p : edge_S)
    residual.push_back(std::abs((p - fit.centre).norm() - fit.radius_m));
  std::vector<double> sorted = residual;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double cut = std::max(3.0 * sorted[sorted.size() / 2], 1e-4);
  std::vector<Vector2> kept;
  for (size_t i = 0; i < edge_S.size(); ++i) {
    if (residual[i] <= cut) kept.push_back(edge_S[i]);
  }
  const Circle refit = FitCircle(kept);
  if (refit.radius_m > 0.0) fit = refit;
  for (const Vector2& v : outline_S)
    fit.radius_m = std::max(fit.radius_m, (v - fit.centre).norm() - 0.008);
  return fit;
}

}  // namespace

void SetFootprint(SceneObject& object, Polygon2 outline_S, const std::vector<Vector2>& edge_S) {
  // Too few silhouette points to fit sides or a rim to: the outline's vertices.
  const bool use_edge = edge_S.size() >= 12;
  // Silhouette points give each side a median position free of the outline's outliers, so a
  // side may move further in from the outline's rectangle (a pen's noisy hull stands 5 mm out),
  // and all points up to that far in count.
  const OrientedRectangle rect =
      use_edge ? FitRectangleToOutline(edge_S, MinAreaRectangle(outline_S), 0.012, 0.012)
               : FitRectangleToOutline(outline_S, MinAreaRectangle(outline_S));
  const std::optional<Circle> rim = use_edge ? FitRim(edge_S, outline_S) : std::nullopt;
  const Circle disc = rim ? *rim : FitCoveringCircle(outline_S);
  object.footprint_S = std::move(outline_S);
  object.footprint_pose_S = rect.pose;
  object.footprint_size_m = rect.size_m;
  object.disc_centre_S = disc.centre;
  object.disc_radius_m = disc.radius_m;
}

Json ToJson(const SceneGraph& g) {
  Json objects = Json::array();
  for (const auto& o : g.objects) {
    Json footprint = Json::array();
    for (const auto& p : o.footprint_S) footprint.push_back({p.x(), p.y()});
    objects.push_back(
        {{"id", o.id},
         {"category", o.category.empty() ? Json(nullptr) : Json(o.category)},
         {"label", o.label},
         {"centroid", Vec(o.centroid_F)},
         {"bbox_min", Vec(o.bbox_min_F)},
         {"bbox_max", Vec(o.bbox_max_F)},
         {"footprint_pose",
          {{"x", o.footprint_pose_S.x},
           {"y", o.footprint_pose_S.y},
           {"yaw", o.footprint_pose_S.yaw_rad}}},
         {"footprint_size_m", {o.footprint_size_m.x(), o.footprint_size_m.y()}},
         {"footprint", footprint},
         {"disc",
          {{"x", o.disc_centre_S.x()}, {"y", o.disc_centre_S.y()}, {"radius_m", o.disc_radius_m}}},
         {"bottom_m", o.bottom_m},
         {"height_m", o.height_m},
         {"n_points", o.n_points},
         {"mean_rgb", Vec(o.mean_rgb)},
         {"on", o.on ? Json(*o.on) : Json("support")}});
  }
  Json relations = Json::array();
  for (const auto& r : g.relations) {
    Json j{{"subject", r.subject},
           {"relation", r.relation},
           {"object", r.object < 0 ? Json("support") : Json(r.object)}};
    if (r.relation == "near") j["distance_m"] = r.distance_m;
    relations.push_back(j);
  }
  Json out{{"frame", g.frame},
           {"support",
            {{"normal", Vec(g.support.normal)},
             {"offset", g.support.offset},
             {"n_inliers", g.support.n_inliers}}},
           {"objects", objects},
           {"relations", relations}};
  // Navigation graphs only: tabletop graphs keep their JSON unchanged.
  if (g.floor) {
    out["floor"] = {{"normal", Vec(g.floor->normal)},
                    {"offset", g.floor->offset},
                    {"n_inliers", g.floor->n_inliers}};
  }
  if (!g.regions.empty()) {
    Json regions = Json::array();
    for (const SceneRegion& r : g.regions) {
      Json outline = Json::array();
      for (const Vector2& p : r.outline_F) outline.push_back({p.x(), p.y()});
      regions.push_back({{"id", r.id},
                         {"label", r.label.empty() ? Json(nullptr) : Json(r.label)},
                         {"centroid", Vec(r.centroid_F)},
                         {"area_m2", r.area_m2},
                         {"outline", outline}});
    }
    out["regions"] = regions;
  }
  if (!g.frontiers.empty()) {
    Json frontiers = Json::array();
    for (const SceneFrontier& f : g.frontiers) {
      frontiers.push_back(
          {{"id", f.id},
           {"centroid", Vec(f.centroid_F)},
           {"free_point", Vec(f.free_point_F)},
           {"size_cells", f.size_cells},
           {"size_m", f.size_m},
           {"region", f.region_label.empty() ? Json(nullptr) : Json(f.region_label)}});
    }
    out["frontiers"] = frontiers;
  }
  return out;
}

std::optional<Vector2> VisiblePointOf(const SceneGraph& graph, int object_id,
                                      const Vector2& near_norm, int margin_px) {
  const int w = graph.width, h = graph.height, m = std::max(0, margin_px);
  if (w <= 0 || h <= 0 || graph.point_object.size() != size_t(w) * size_t(h)) return std::nullopt;
  const Vector2 target(near_norm.x() * w, near_norm.y() * h);
  std::optional<Vector2> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (int v = m; v < h - m; ++v) {
    for (int u = m; u < w - m; ++u) {
      if (graph.point_object[size_t(v) * w + u] != object_id) continue;
      const Vector2 c(u + 0.5, v + 0.5);
      const double d = (c - target).squaredNorm();
      if (d >= best_d) continue;
      bool interior = true;
      for (int dv = -m; dv <= m && interior; ++dv) {
        for (int du = -m; du <= m && interior; ++du) {
          interior = graph.point_object[size_t(v + dv) * w + (u + du)] == object_id;
        }
      }
      if (!interior) continue;
      best_d = d;
      best = Vector2(c.x() / w, c.y() / h);
    }
  }
  return best;
}

}  // namespace spatialcot
