#include "hidden_zones.h"

#include <cmath>
#include <cstdint>
#include <string>

#include "spatialcot/core/footprint.h"
#include "spatialcot/core/geometry.h"
#include "spatialcot/planner/perception.h"
#include "spatialcot/sim/render.h"

namespace spatialcot::planner::tabletop {

namespace {

// The hull of `footprint` at `pose` at height z_from_m and of its shadow from the eye on the
// plane at height z_to_m (below it): each outline point carried along its ray from the eye.
Polygon2 ShadowHull(const Footprint& footprint, const Pose2& pose, const Vector3& eye,
                    double z_from_m, double z_to_m) {
  const double t = (eye.z() - z_to_m) / (eye.z() - z_from_m);
  std::vector<Vector2> points = FootprintOutline(footprint, pose, 16);
  const size_t n = points.size();
  for (size_t k = 0; k < n; ++k) {
    const Vector3 v(points[k].x(), points[k].y(), z_from_m);
    points.push_back((eye + t * (v - eye)).head<2>());
  }
  return ConvexHull(std::move(points));
}

// A table-level zone: the least box about `outline`, as high as `height_m`.
TableObject Zone(std::string id, const Polygon2& outline, double height_m) {
  const OrientedRectangle box = MinAreaRectangle(outline);
  TableObject zone;
  zone.id = std::move(id);
  zone.category = kHiddenZoneCategory;
  zone.shape = ShapeType::kBox;
  zone.size_m = Vector3(box.size_m.x(), box.size_m.y(), height_m);
  zone.pose = box.pose;
  return zone;
}

}  // namespace

double LargestDiameter_m(const sim::CategoryInfo& info) {
  const Vector2 largest = info.max_size_m.head<2>();
  return info.shape == ShapeType::kCylinder ? largest.maxCoeff() : largest.norm();
}

std::vector<TableObject> CoverShadowZones(const TabletopScene& scene, const PinholeCamera& camera) {
  const Vector3 eye = camera.X_WC().translation();
  std::vector<TableObject> zones;
  for (const TableObject& c : scene.objects) {
    if (!c.on) continue;
    const TableObject& support = scene.Get(*c.on);
    if (support.on) continue;  // a support on the table only
    const double z_s = scene.BaseHeight(support.id) + support.height_m(),
                 top = scene.BaseHeight(c.id) + c.height_m();
    if (!(eye.z() > top) || top <= z_s) continue;
    zones.push_back(Zone("hidden_" + c.id, ShadowHull(c.footprint(), c.pose, eye, top, z_s),
                         std::max(z_s, 0.002)));
  }
  return zones;
}

std::vector<TableObject> UnderZones(const SceneGraph& graph, const TabletopScene& scene,
                                    const PinholeCamera& camera) {
  // An object clearly raised off the table with nothing seen under it stands on something the
  // view does not show (a plate under a larger plate, hidden whole from the first view; a stack
  // whose top was taken off showed only the next plate).
  const Vector3 eye = camera.X_WC().translation();
  std::vector<TableObject> zones;
  for (const SceneObject& g : graph.objects) {
    if (g.on || g.bottom_m < kRaisedBottom_m || !(eye.z() > g.bottom_m)) continue;
    const TableObject* c = scene.Find(PerceivedId(g.id));
    if (c == nullptr || c->on) continue;
    zones.push_back(Zone("under_" + c->id,
                         ShadowHull(c->footprint(), c->pose, eye, g.bottom_m, 0.0), g.bottom_m));
  }
  return zones;
}

namespace {

// Spacing of the table points tried about a partly seen object (a phone is 7 cm wide).
constexpr double kUnseenSpacing_m = 0.01;
// A table point is hidden when the ray toward it meets another object this much nearer.
constexpr double kOccluderGap_m = 0.01;
// A zone is made only when a hidden point it would hold lies this far beyond the object's
// planning footprint (a hull vertex of noisy points stands up to 8 mm out of the true outline).
constexpr double kUnseenBeyond_m = 0.008;

// Whether the top of something at `p_T` would be hidden from `camera`: outside the image, or
// behind another object of `scene` (not `ignore`, an index).
bool HiddenFromView(const TabletopScene& scene, const PinholeCamera& camera, const Vector3& p_T,
                    int ignore) {
  const Result<Vector2> xy = camera.ProjectToNormalized(p_T);
  if (!xy.ok() || xy->x() < 0.0 || xy->y() < 0.0 || xy->x() > 1.0 || xy->y() > 1.0) return true;
  const Vector3 eye = camera.X_WC().translation();
  const double range = (p_T - eye).norm();
  const Ray ray{eye, (p_T - eye) / range};
  const std::optional<sim::SceneHit> hit = sim::CastRay(scene, ray, ignore, /*floor=*/false);
  return hit && hit->kind == sim::SceneHit::Kind::kObject && hit->t < range - kOccluderGap_m;
}

}  // namespace

std::vector<TableObject> UnseenExtentZones(const SceneGraph& graph, const TabletopScene& scene,
                                           const PinholeCamera& camera) {
  std::vector<TableObject> zones;
  for (const SceneObject& g : graph.objects) {
    // Remembered objects (no pixel) keep their remembered footprint.
    if (g.on || g.n_points == 0 || g.footprint_S.size() < 3) continue;
    const sim::CategoryInfo* info = sim::FindCategory(g.category);
    const TableObject* o = scene.Find(PerceivedId(g.id));
    if (info == nullptr || o == nullptr || o->on) continue;
    const double reach = LargestDiameter_m(*info);
    int ignore = -1;
    for (size_t i = 0; i < scene.objects.size(); ++i)
      if (scene.objects[i].id == o->id) ignore = static_cast<int>(i);
    const double top = scene.BaseHeight(o->id) + o->height_m();
    // The whole object holds every point seen of it, so each of its points lies within `reach`
    // of each of those: within the box from hi - reach to lo + reach.
    const auto [lo, hi] = PolygonBounds(g.footprint_S);
    const Vector2 from = hi - Vector2::Constant(reach), to = lo + Vector2::Constant(reach);
    if (!(from.x() <= to.x() && from.y() <= to.y())) continue;
    const int nx = 1 + static_cast<int>(std::floor((to.x() - from.x()) / kUnseenSpacing_m));
    const int ny = 1 + static_cast<int>(std::floor((to.y() - from.y()) / kUnseenSpacing_m));
    const auto point = [&](int i, int j) -> Vector2 {
      return from + kUnseenSpacing_m * Vector2(i, j);
    };
    // Per grid point: 2 seen (inside the outline), 1 may be the object (within reach of every
    // seen vertex, on the table, hidden from the view), 0 not.
    std::vector<uint8_t> cell(static_cast<size_t>(nx * ny), 0);
    std::vector<int> queue;
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < ny; ++j) {
        const Vector2 q = point(i, j);
        const int k = i * ny + j;
        const double d = SignedDistanceToPolygon(g.footprint_S, q);
        if (d <= 0.0) {
          cell[size_t(k)] = 2;
          queue.push_back(k);
          continue;
        }
        bool within = true;
        for (const Vector2& v : g.footprint_S) within = within && (q - v).norm() <= reach;
        if (!within || !PolygonContains(scene.table.polygon_T, q) ||
            !HiddenFromView(scene, camera, Vector3(q.x(), q.y(), top), ignore)) {
          continue;
        }
        cell[size_t(k)] = 1;
        // Next to the outline: reached from the seen part even when no grid point falls inside.
        if (d <= 1.5 * kUnseenSpacing_m) queue.push_back(k);
      }
    }
    // The object is one convex piece: a hidden point belongs to it only through hidden points
    // from what is seen of it (a mug seen whole, the table seen all around it, extends nowhere).
    std::vector<uint8_t> reached(cell.size(), 0);
    for (const int k : queue) reached[size_t(k)] = 1;
    std::vector<Vector2> beyond;  // reached points beyond the planning footprint
    for (size_t head = 0; head < queue.size(); ++head) {
      const int k = queue[head], i = k / ny, j = k % ny;
      if (cell[size_t(k)] == 1) {
        const Vector2 q = point(i, j);
        if (FootprintPointSignedDistance(o->footprint(), o->pose, q) > kUnseenBeyond_m)
          beyond.push_back(q);
      }
      constexpr int kDi[4] = {1, -1, 0, 0}, kDj[4] = {0, 0, 1, -1};
      for (int d = 0; d < 4; ++d) {
        const int ni = i + kDi[d], nj = j + kDj[d];
        if (ni < 0 || nj < 0 || ni >= nx || nj >= ny) continue;
        const int nk = ni * ny + nj;
        if (reached[size_t(nk)] || cell[size_t(nk)] == 0) continue;
        reached[size_t(nk)] = 1;
        queue.push_back(nk);
      }
    }
    if (beyond.empty()) continue;
    // The planning footprint holds what is seen; the zone, the hidden rest: the box about the
    // points beyond it, each standing for its grid cell (a disc's box would also hold the
    // disc's corners, 5 cm beyond a plate's rim).
    Polygon2 hull = ConvexHull(beyond);
    if (hull.size() < 3) {
      const auto [b_lo, b_hi] = PolygonBounds(beyond);
      hull = RectangleCorners(Pose2{0.5 * (b_lo.x() + b_hi.x()), 0.5 * (b_lo.y() + b_hi.y()), 0.0},
                              (b_hi - b_lo).cwiseMax(Vector2::Constant(1e-4)));
    }
    TableObject zone = Zone("unseen_" + o->id, hull, top);
    zone.size_m.x() += kUnseenSpacing_m;
    zone.size_m.y() += kUnseenSpacing_m;
    zones.push_back(std::move(zone));
  }
  return zones;
}

}  // namespace spatialcot::planner::tabletop
