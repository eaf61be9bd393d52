#include "spatialcot/planner/perception.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <tuple>

#include "spatialcot/scenegraph/builder.h"
#include "spatialcot/sim/categories.h"
#include "spatialcot/sim/render.h"
#include "tabletop/hidden_zones.h"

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

Polygon2 ErodeConvex(const Polygon2& polygon, double d) {
  const size_t n = polygon.size();
  if (n < 3) return polygon;
  // The polygon clipped by each edge's half-plane moved inwards (Sutherland-Hodgman): never
  // outside the polygon, even where nearly collinear edges of a hull have offset lines that
  // meet far away.
  Polygon2 out = polygon;
  for (size_t i = 0; i < n && out.size() >= 3; ++i) {
    const Vector2 a = polygon[i], b = polygon[(i + 1) % n];
    // An edge under a millimetre has no reliable direction (a hull's hair-thin back turn);
    // leaving it out only erodes less there.
    if ((b - a).norm() < 1e-3) continue;
    const Vector2 dir = (b - a).normalized();
    const Vector2 inward(-dir.y(), dir.x());
    const auto inside = [&](const Vector2& x) { return inward.dot(x - a) - d; };
    Polygon2 clipped;
    for (size_t k = 0; k < out.size(); ++k) {
      const Vector2 p = out[k], q = out[(k + 1) % out.size()];
      const double sp = inside(p), sq = inside(q);
      if (sp >= 0.0) clipped.push_back(p);
      if ((sp >= 0.0) != (sq >= 0.0)) clipped.push_back(p + (sp / (sp - sq)) * (q - p));
    }
    out = std::move(clipped);
  }
  if (out.size() < 3 || !(SignedArea(out) > 0.0)) return polygon;
  return out;
}

namespace {

using tabletop::kRaisedBottom_m;
// The least bottom of an object standing on a partly hidden thin support (a notebook on an
// 11 mm notebook): twice the builder's least object height.
constexpr double kThinSupportBottom_m = 0.006;

// Whether the footprint seen is smaller than the smallest of the object's kind (by 5 mm), so
// that part of it is hidden.
bool SeenSmallerThanItsKind(const SceneObject& o) {
  const sim::CategoryInfo* info = sim::FindCategory(o.category);
  if (info == nullptr) return false;
  const Vector2 seen = o.footprint_size_m;
  const Vector2 least = info->min_size_m.head<2>();
  return seen.maxCoeff() < least.maxCoeff() - 0.005 || seen.minCoeff() < least.minCoeff() - 0.005;
}

}  // namespace

void CompleteStacking(SceneGraph& graph) {
  const size_t n = graph.objects.size();
  std::vector<std::optional<int>> support(n);
  for (size_t i = 0; i < n; ++i) {
    const SceneObject& g = graph.objects[i];
    support[i] = g.on;
    if (g.footprint_S.size() < 3) continue;
    // Objects on one support never overlap: footprints that overlap (by more than 1 cm, or one
    // over the other's centre) are a stack, and an object stands on the highest one under it.
    // This overrides the builder's choice, made from noisy bottoms.
    const SceneObject* best = nullptr;
    for (size_t j = 0; j < n; ++j) {
      const SceneObject& s = graph.objects[j];
      if (j == i || s.footprint_S.size() < 3 || s.height_m > g.height_m - 0.005) continue;
      const bool overlap = ConvexPolygonSeparation(s.footprint_S, g.footprint_S) < -0.01 ||
                           PolygonContains(s.footprint_S, g.footprint_pose_S.p(), 0.005);
      if (overlap && (best == nullptr || s.height_m > best->height_m)) best = &s;
    }
    // Partly hidden supports (the lower plates of a stack show a crescent): an object clearly
    // raised off the table whose bottom is at another's top, their footprints touching. Raised
    // less (a notebook on an 11 mm notebook, which shows only slivers), it stands on an object
    // seen smaller than any of its kind, which something must hide in part.
    for (size_t j = 0; j < n && best == nullptr && !g.on && g.bottom_m >= kThinSupportBottom_m;
         ++j) {
      const SceneObject& s = graph.objects[j];
      if (j == i || s.footprint_S.size() < 3) continue;
      if (g.bottom_m < kRaisedBottom_m && !SeenSmallerThanItsKind(s)) continue;
      if (std::abs(s.height_m - g.bottom_m) > 0.015 || s.height_m > g.height_m - 0.005) continue;
      if (ConvexPolygonSeparation(s.footprint_S, g.footprint_S) > 0.01) continue;
      if (best == nullptr || s.height_m > best->height_m) best = &s;
    }
    if (best != nullptr) support[i] = best->id;
  }
  // Apply, never closing a cycle; the "on" / "supports" relations follow.
  for (SceneObject& g : graph.objects) g.on.reset();
  for (size_t i = 0; i < n; ++i) {
    if (!support[i] || !graph.Has(*support[i]) || *support[i] == graph.objects[i].id) continue;
    bool cycle = false;
    for (std::optional<int> s = support[i]; s && !cycle; s = graph.Get(*s).on) {
      cycle = *s == graph.objects[i].id;
    }
    if (!cycle) graph.objects[i].on = support[i];
  }
  std::erase_if(graph.relations, [](const SceneRelation& r) {
    return r.relation == "on" || r.relation == "supports";
  });
  for (const SceneObject& g : graph.objects) {
    if (!g.on) continue;
    graph.relations.push_back({g.id, "on", *g.on, 0.0});
    graph.relations.push_back({*g.on, "supports", g.id, 0.0});
  }
  // What stands on a support hides part of it: the support extends at least under it (its hull
  // with theirs), from the top of each stack down.
  const std::vector<SceneObject> seen = graph.objects;
  for (size_t pass = 0; pass < graph.objects.size(); ++pass) {
    bool changed = false;
    for (size_t i = 0; i < graph.objects.size(); ++i) {
      std::vector<Vector2> points = seen[i].footprint_S;
      bool supports = false;
      for (const SceneObject& a : graph.objects) {
        if (a.on != graph.objects[i].id) continue;
        supports = true;
        points.insert(points.end(), a.footprint_S.begin(), a.footprint_S.end());
      }
      if (!supports) continue;
      Polygon2 hull = ConvexHull(std::move(points));
      if (hull.size() < 3 || hull == graph.objects[i].footprint_S) continue;
      SetFootprint(graph.objects[i], std::move(hull));
      changed = true;
    }
    if (!changed) break;
  }
}

void MergeFragments(SceneGraph& graph, double top_tolerance_m, double touch_m) {
  for (bool merged = true; merged;) {
    merged = false;
    for (size_t i = 0; i < graph.objects.size() && !merged; ++i) {
      for (size_t j = i + 1; j < graph.objects.size() && !merged; ++j) {
        const SceneObject& a = graph.objects[i];
        const SceneObject& b = graph.objects[j];
        if (a.footprint_S.size() < 3 || b.footprint_S.size() < 3) continue;
        if (std::abs(a.height_m - b.height_m) > top_tolerance_m) continue;
        // Parts cut apart at a crease touch (a pixel apart); parts of one top seen twice overlap.
        if (ConvexPolygonSeparation(a.footprint_S, b.footprint_S) > touch_m) continue;
        // The larger part keeps its id and names the object.
        const size_t keep = a.n_points >= b.n_points ? i : j, gone = keep == i ? j : i;
        SceneObject& k = graph.objects[keep];
        const SceneObject g = graph.objects[gone];
        std::vector<Vector2> points = k.footprint_S;
        points.insert(points.end(), g.footprint_S.begin(), g.footprint_S.end());
        const double wk = k.n_points, wg = g.n_points;
        if (wk + wg > 0) {
          k.centroid_F = (wk * k.centroid_F + wg * g.centroid_F) / (wk + wg);
          k.mean_rgb = (wk * k.mean_rgb + wg * g.mean_rgb) / (wk + wg);
        }
        k.bbox_min_F = k.bbox_min_F.cwiseMin(g.bbox_min_F);
        k.bbox_max_F = k.bbox_max_F.cwiseMax(g.bbox_max_F);
        k.bottom_m = std::min(k.bottom_m, g.bottom_m);
        k.height_m = std::max(k.height_m, g.height_m);
        k.n_points += g.n_points;
        if (!k.on) k.on = g.on;
        SetFootprint(k, ConvexHull(std::move(points)));
        for (int& id : graph.point_object) {
          if (id == g.id) id = k.id;
        }
        for (SceneObject& o : graph.objects) {
          if (o.on && *o.on == g.id) o.on = k.id;
        }
        if (k.on && *k.on == k.id) k.on.reset();
        std::erase_if(graph.relations, [&](const SceneRelation& r) {
          return r.subject == g.id || r.object == g.id;
        });
        graph.objects.erase(graph.objects.begin() + static_cast<std::ptrdiff_t>(gone));
        merged = true;
      }
    }
  }
}

ViewCheck CheckAgainstView(const SceneObject& remembered, const PointCloud& cloud_T,
                           const PinholeCamera& camera, double see_through_m) {
  ViewCheck check;
  const Polygon2& outline = remembered.footprint_S;
  if (outline.size() < 3 || !cloud_T.organized()) return check;
  // A thin object's top is only millimetres above what lies under it: half its own height.
  const double own_height = std::max(0.0, remembered.height_m - remembered.bottom_m);
  const double margin_z = std::max(0.002, std::min(see_through_m, 0.5 * own_height));
  // A grid of up to 9 x 9 samples over the footprint's box, kept inside its outline by a margin
  // for the footprint's own error (1 cm, or a quarter of a thin object's width: a pen is 1.2 cm
  // wide); an object too small for that keeps its centre.
  constexpr int kGrid = 9;
  const Pose2& box = remembered.footprint_pose_S;
  const Vector2 size = remembered.footprint_size_m;
  const double margin = std::min(0.01, 0.25 * size.minCoeff());
  std::vector<Vector2> samples;
  for (int i = 0; i < kGrid; ++i) {
    for (int j = 0; j < kGrid; ++j) {
      const Vector2 x = box.Transform(
          Vector2(size.x() * ((i + 0.5) / kGrid - 0.5), size.y() * ((j + 0.5) / kGrid - 0.5)));
      if (SignedDistanceToPolygon(outline, x) <= -margin) samples.push_back(x);
    }
  }
  if (samples.empty()) samples.push_back(box.p());
  const int w = cloud_T.width, h = cloud_T.height;
  for (const Vector2& x : samples) {
    const Vector3 top(x.x(), x.y(), remembered.height_m);
    const Result<Vector2> uv = camera.ProjectToPixel(top);
    if (!uv.ok()) continue;
    if (!(uv->x() >= 0.0 && uv->y() >= 0.0 && uv->x() < w && uv->y() < h)) continue;
    const int u = static_cast<int>(uv->x()), v = static_cast<int>(uv->y());
    const CloudPoint& q = cloud_T.points[static_cast<size_t>(v) * w + u];
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) continue;
    ++check.samples_in_view;
    // Along a ray from a camera above, what lies beyond the sample lies lower: the ray went
    // through the place of the object's top.
    if (q.z < remembered.height_m - margin_z) ++check.seen_through;
  }
  return check;
}

namespace {

// How far apart two views of one object's top may be: under half the smallest height of its
// category (a notebook on an equal notebook stands 10 mm higher), at most 12 mm.
double TopTolerance(const std::string& category) {
  constexpr double kMaxTopTolerance_m = 0.012;
  const sim::CategoryInfo* info = sim::FindCategory(category);
  if (info == nullptr) return kMaxTopTolerance_m;
  return std::min(kMaxTopTolerance_m, 0.5 * info->min_size_m.z());
}

// A top the robot predicted (NoteMove: the support's measured top plus the object's own measured
// height) carries the upward bias of two measured tops (each the 99th percentile of noisy
// heights, 5-10 mm high at the far end of the table), where the next view measures one.
constexpr double kPlacedTopTolerance_m = 0.025;

// Whether `seen` may be a view of the remembered object `p` (same category, top within its
// tolerance, centre within 5 cm or footprints overlapping by more than 1 cm); the cost of the
// match (centre distance plus the difference of the tops) when it may.
std::optional<double> MatchCost(const SceneObject& seen, const SceneObject& p, bool placed) {
  if (seen.category != p.category) return std::nullopt;
  const double dz = std::abs(seen.height_m - p.height_m);
  if (dz > (placed ? kPlacedTopTolerance_m : TopTolerance(p.category))) return std::nullopt;
  const double d = (seen.footprint_pose_S.p() - p.footprint_pose_S.p()).norm();
  const bool overlap = seen.footprint_S.size() >= 3 && p.footprint_S.size() >= 3 &&
                       ConvexPolygonSeparation(seen.footprint_S, p.footprint_S) < -0.01;
  if (d >= 0.05 && !overlap) return std::nullopt;
  return d + dz;
}

}  // namespace

void RecallHidden(SceneGraph& graph, const PerceptionMemory& memory, const PointCloud& cloud_T,
                  const PinholeCamera& camera) {
  const std::vector<SceneObject>& previous = memory.objects;
  int next_id = 0;
  for (const SceneObject& o : graph.objects) next_id = std::max(next_id, o.id + 1);
  const size_t n_seen = graph.objects.size();
  // One to one, nearest first: each object seen now is the view of at most one remembered.
  std::vector<std::tuple<double, size_t, size_t>> pairs;
  for (size_t j = 0; j < previous.size(); ++j) {
    for (size_t i = 0; i < n_seen; ++i) {
      const bool placed = j < memory.placed.size() && memory.placed[j];
      if (const std::optional<double> cost = MatchCost(graph.objects[i], previous[j], placed))
        pairs.emplace_back(*cost, i, j);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> seen_taken(n_seen, false), matched(previous.size(), false);
  // The id each remembered object has now (seen again, or added back), -1 when the view says it
  // is gone.
  std::vector<int> now_id(previous.size(), -1);
  for (const auto& [cost, i, j] : pairs) {
    if (seen_taken[i] || matched[j]) continue;
    seen_taken[i] = matched[j] = true;
    now_id[j] = graph.objects[i].id;
  }
  for (size_t j = 0; j < previous.size(); ++j) {
    if (matched[j]) continue;
    const SceneObject& p = previous[j];
    if (CheckAgainstView(p, cloud_T, camera).Contradicts()) continue;
    now_id[j] = next_id;
    // A cover stands on it: its bottom is at the hidden object's top.
    const Vector2 c = p.footprint_pose_S.p();
    const SceneObject* cover = nullptr;
    for (size_t i = 0; i < n_seen; ++i) {
      const SceneObject& o = graph.objects[i];
      if (o.height_m > p.height_m && o.bottom_m >= std::max(0.004, p.height_m - 0.01) &&
          o.footprint_S.size() >= 3 && PolygonContains(o.footprint_S, c, 0.01) &&
          (cover == nullptr || o.height_m < cover->height_m)) {
        cover = &o;
      }
    }
    SceneObject hidden = p;
    hidden.id = next_id++;
    hidden.on.reset();
    hidden.n_points = 0;
    const bool covered = cover != nullptr;
    const int cover_id = covered ? cover->id : -1;
    graph.objects.push_back(std::move(hidden));
    if (!covered) continue;
    SceneObject& c_obj = *std::find_if(graph.objects.begin(), graph.objects.end(),
                                       [&](const SceneObject& o) { return o.id == cover_id; });
    if (!c_obj.on) {
      c_obj.on = graph.objects.back().id;
      graph.relations.push_back({cover_id, "on", graph.objects.back().id, 0.0});
      graph.relations.push_back({graph.objects.back().id, "supports", cover_id, 0.0});
    }
  }
  // A stack stays a stack until the robot takes it apart: an object that stood on another (or
  // that the robot put there, NoteMove) stands on it while both are there, though the view may
  // not show it (a notebook on an equal notebook is raised by only its support's thickness, and
  // the support shows a sliver).
  for (size_t j = 0; j < previous.size(); ++j) {
    if (!previous[j].on || now_id[j] < 0) continue;
    int support_now = -1;
    for (size_t k = 0; k < previous.size(); ++k)
      if (previous[k].id == *previous[j].on) support_now = now_id[k];
    if (support_now < 0 || support_now == now_id[j]) continue;
    SceneObject& o = *std::find_if(graph.objects.begin(), graph.objects.end(),
                                   [&](const SceneObject& x) { return x.id == now_id[j]; });
    if (o.on) continue;
    o.on = support_now;
    graph.relations.push_back({o.id, "on", support_now, 0.0});
    graph.relations.push_back({support_now, "supports", o.id, 0.0});
  }
}

// Fewest pixels of a segment that geometric segmentation takes for an object (see Perceive).
constexpr int kGeometricMinObjectPoints = 100;

Result<SceneGraph> Perceive(const sim::Observation& obs, Perception perception,
                            PerceptionMemory* memory) {
  scenegraph::BuilderOptions builder;
  builder.segment_by_labels = perception == Perception::kLabels;
  // Thin objects (a phone, a napkin) stand only millimetres above the table: keep the support
  // band tight so that their points are not taken for the table.
  builder.plane_distance_threshold_m = 0.004;
  builder.min_object_height_m = 0.003;
  // A fork at the back of the table shows only ~300 pixels: keep every pixel and small objects.
  builder.organized_stride = 1;
  builder.min_object_points = 30;
  if (perception == Perception::kGeometric) {
    // Without labels a segment is an object only when it is large enough not to be noise: at
    // sigma = 2 mm per m^2 the table's far end scatters points 5-9 mm above its plane in
    // blobs of 30-80 pixels, and a flat top's noisy normals crease it into parts of 50-250;
    // the smallest object seen whole (a fork at the far end) shows about 300.
    builder.min_object_points = kGeometricMinObjectPoints;
  }
  for (const sim::LabelInfo& l : obs.labels) builder.label_categories[l.label] = l.category;
  builder.viewpoint_F = obs.camera.X_WC().translation();
  builder.up_hint_F = Vector3::UnitZ();
  const PointCloud cloud_T = TransformCloud(obs.cloud, obs.camera.X_WC(), -0.03);
  Result<SceneGraph> graph = scenegraph::BuildSceneGraph(cloud_T, builder);
  if (!graph.ok()) return graph;
  if (perception == Perception::kGeometric) MergeFragments(*graph);
  RecallHidden(*graph, *memory, cloud_T, obs.camera);
  const std::vector<SceneObject> seen = graph->objects;
  CompleteStacking(*graph);
  std::vector<bool> whole = RecallCoveredFootprints(*graph, seen, *memory);
  memory->views = FuseFootprints(*graph, whole, *memory);
  memory->whole = std::move(whole);
  memory->objects = graph->objects;
  memory->placed.assign(memory->objects.size(), false);
  memory->cloud_T = cloud_T;
  return graph;
}

CloudTarget TargetInCloud(const PointCloud& cloud_T, const SceneGraph& graph,
                          const PinholeCamera& camera, const Vector2& end_norm,
                          const Footprint& footprint, const Pose2& pose,
                          std::optional<int> support_id, int moved_id,
                          const Footprint& moved_footprint, const Pose2& moved_pose,
                          double above_m) {
  CloudTarget out;
  out.end_z_m = std::numeric_limits<double>::quiet_NaN();
  if (!cloud_T.organized()) return out;
  const int w = cloud_T.width, h = cloud_T.height;
  const auto valid = [&](size_t i) {
    const CloudPoint& q = cloud_T.points[i];
    return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
  };
  const bool labelled = graph.point_object.size() == cloud_T.points.size();
  // The surface it is put on: the table plane, or the median height of the support's pixels (its
  // top face; the 99th percentile the graph keeps stands 5-10 mm higher, as high as a phone
  // lying on a plate).
  double base_z = 0.0;
  if (support_id && labelled) {
    std::vector<double> zs;
    for (size_t i = 0; i < cloud_T.points.size(); ++i)
      if (graph.point_object[i] == *support_id && valid(i)) zs.push_back(cloud_T.points[i].z);
    if (!zs.empty()) {
      std::nth_element(zs.begin(), zs.begin() + zs.size() / 2, zs.end());
      base_z = zs[zs.size() / 2];
    } else if (const SceneObject* s = graph.Find(*support_id)) {
      base_z = s->height_m;
    }
  } else if (support_id) {
    if (const SceneObject* s = graph.Find(*support_id)) base_z = s->height_m;
  }
  out.base_z_m = base_z;
  // Heights averaged over 5 x 5 pixels (integral images of z and of valid points): depth noise
  // is drawn per pixel, 4-8 mm in height at the table's far end, more than a knife is thick.
  constexpr int kHalfWindow = 2;
  std::vector<Vector3> sum(static_cast<size_t>(w + 1) * (h + 1), Vector3::Zero());
  std::vector<int> count(sum.size(), 0);
  const auto at = [&](int x, int y) { return static_cast<size_t>(y) * (w + 1) + x; };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      const bool ok = valid(i);
      const CloudPoint& q = cloud_T.points[i];
      sum[at(x + 1, y + 1)] = (ok ? Vector3(q.x, q.y, q.z) : Vector3::Zero()) + sum[at(x, y + 1)] +
                              sum[at(x + 1, y)] - sum[at(x, y)];
      count[at(x + 1, y + 1)] =
          (ok ? 1 : 0) + count[at(x, y + 1)] + count[at(x + 1, y)] - count[at(x, y)];
    }
  }
  const auto mean = [&](int x, int y) -> Vector3 {
    const int x0 = std::max(0, x - kHalfWindow), x1 = std::min(w, x + kHalfWindow + 1);
    const int y0 = std::max(0, y - kHalfWindow), y1 = std::min(h, y + kHalfWindow + 1);
    const int n = count[at(x1, y1)] - count[at(x0, y1)] - count[at(x1, y0)] + count[at(x0, y0)];
    const Vector3 p = sum[at(x1, y1)] - sum[at(x0, y1)] - sum[at(x1, y0)] + sum[at(x0, y0)];
    return n > 0 ? Vector3(p / n) : Vector3::Constant(std::numeric_limits<double>::quiet_NaN());
  };
  const auto mean_z = [&](int x, int y) { return mean(x, y).z(); };
  const Vector2 uv = camera.NormalizedToPixel(end_norm);
  out.end_xy_m = Vector2::Constant(std::numeric_limits<double>::quiet_NaN());
  if (uv.x() >= 0.0 && uv.y() >= 0.0 && uv.x() < w && uv.y() < h) {
    const int u = static_cast<int>(uv.x()), v = static_cast<int>(uv.y());
    const Vector3 e = mean(u, v);
    out.end_z_m = e.z();
    out.end_xy_m = e.head<2>();
    // The world casts the ray through the end point itself: a gap of a pixel or two (between two
    // notebooks side by side) vanishes in the mean but not in the lowest point around it.
    out.end_min_z_m = std::numeric_limits<double>::infinity();
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = u + dx, y = v + dy;
        if (x < 0 || y < 0 || x >= w || y >= h) continue;
        const size_t i = static_cast<size_t>(y) * w + x;
        if (valid(i)) out.end_min_z_m = std::min<double>(out.end_min_z_m, cloud_T.points[i].z);
      }
    }
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      if (!valid(i)) continue;
      const CloudPoint& q = cloud_T.points[i];
      const Vector2 xy(q.x, q.y);
      if (!FootprintContainsPoint(footprint, pose, xy)) continue;
      if (labelled && graph.point_object[i] == moved_id) continue;
      if (FootprintPointSignedDistance(moved_footprint, moved_pose, xy) < 0.01) continue;
      ++out.points;
      if (mean_z(x, y) > base_z + above_m) ++out.above;
    }
  }
  return out;
}

void NoteMove(PerceptionMemory& memory, int object_id, const Pose2& from_T, const Pose2& to_T,
              double bottom_m, double top_m, std::optional<int> on_id) {
  for (size_t j = 0; j < memory.objects.size(); ++j) {
    SceneObject& o = memory.objects[j];
    if (o.id != object_id) continue;
    const double turn = to_T.yaw_rad - from_T.yaw_rad;
    const Eigen::Rotation2Dd R(turn);
    const auto carry = [&](const Vector2& x) -> Vector2 { return to_T.p() + R * (x - from_T.p()); };
    for (Vector2& v : o.footprint_S) v = carry(v);
    o.footprint_pose_S = Pose2{carry(o.footprint_pose_S.p()).x(), carry(o.footprint_pose_S.p()).y(),
                               o.footprint_pose_S.yaw_rad + turn};
    o.disc_centre_S = carry(o.disc_centre_S);
    o.bottom_m = bottom_m;
    o.height_m = top_m;
    o.on = on_id;
    o.n_points = 0;
    if (j < memory.whole.size()) memory.whole[j] = false;
    if (j < memory.views.size()) memory.views[j] = 1;
    memory.placed.resize(memory.objects.size(), false);
    memory.placed[j] = true;
    return;
  }
}

namespace {

// Per object of `graph`: whether something stands on it.
std::vector<bool> Covered(const SceneGraph& graph) {
  const size_t n = graph.objects.size();
  std::vector<bool> covered(n, false);
  for (const SceneObject& a : graph.objects)
    for (size_t i = 0; i < n; ++i)
      if (a.on == graph.objects[i].id) covered[i] = true;
  return covered;
}

// Whether `memory` saw its object j whole.
bool SeenWhole(const PerceptionMemory& memory, size_t j) {
  return j < memory.whole.size() && memory.whole[j];
}

}  // namespace

namespace {

// How far a vertex of a hull of noisy points may stand out of the true outline (as FitRim
// allows): a seen outline that reaches farther out than this shows more of the object.
constexpr double kOutlineNoise_m = 0.008;

// Whatever each of two views shows of one top is a lower bound of it: a view with nothing
// standing on the object may still have been cut by what stood in front of it (box_1 at seed
// 7155, sigma 0.1: remembered 2.6 cm short on its near side, then seen to its near edge under
// a box, it was planned 3 mm into a box put beside it). `o` (a remembered whole view) grows to
// what `seen`, the object as this view shows it, adds: the outline to the hull of both, each
// side of the box and the disc's rim out to the seen outline's vertices less kOutlineNoise_m.
// (The box fitted to a part, a plate's crescent, is no bound, so only outline vertices count.)
void UniteWithSeen(SceneObject& o, const SceneObject& seen) {
  if (seen.footprint_S.size() < 3) return;
  std::vector<Vector2> points = o.footprint_S;
  points.insert(points.end(), seen.footprint_S.begin(), seen.footprint_S.end());
  o.footprint_S = ConvexHull(std::move(points));
  const Pose2& box = o.footprint_pose_S;
  const Vector2 u(std::cos(box.yaw_rad), std::sin(box.yaw_rad)), v(-u.y(), u.x());
  Vector2 lo = -0.5 * o.footprint_size_m, hi = 0.5 * o.footprint_size_m;
  for (const Vector2& q : seen.footprint_S) {
    const Vector2 local((q - box.p()).dot(u), (q - box.p()).dot(v));
    lo = lo.cwiseMin(local + Vector2::Constant(kOutlineNoise_m));
    hi = hi.cwiseMax(local - Vector2::Constant(kOutlineNoise_m));
    o.disc_radius_m = std::max(o.disc_radius_m, (q - o.disc_centre_S).norm() - kOutlineNoise_m);
  }
  const Vector2 mid = 0.5 * (lo + hi);
  const Vector2 centre = box.p() + mid.x() * u + mid.y() * v;
  o.footprint_pose_S = Pose2{centre.x(), centre.y(), box.yaw_rad};
  o.footprint_size_m = hi - lo;
}

}  // namespace

std::vector<bool> RecallCoveredFootprints(SceneGraph& graph, const std::vector<SceneObject>& seen,
                                          const PerceptionMemory& previous) {
  const size_t n = graph.objects.size();
  const std::vector<bool> covered = Covered(graph);
  // A remembered whole view belongs to the object now seen that explains it best (same
  // category, centre within 5 cm and inside its footprint, top within 1 cm; nearest top, then
  // centre): a notebook seen whole on a stack is, in the next view, the cover, not the one under
  // it, although both are notebooks at that place within a centimetre in height.
  auto fits = [&](const SceneObject& o, const SceneObject& p) -> std::optional<double> {
    if (o.footprint_S.size() < 3 || p.category != o.category) return std::nullopt;
    const double dz = std::abs(p.height_m - o.height_m);
    const Vector2 c = p.footprint_pose_S.p();
    const double d = (c - o.footprint_pose_S.p()).norm();
    if (dz > 0.01 || d > 0.05 || !PolygonContains(o.footprint_S, c, 0.0)) return std::nullopt;
    return dz + d;
  };
  // Candidate pairs (covered object, remembered whole view), nearest first.
  std::vector<std::tuple<double, size_t, size_t>> pairs;
  for (size_t j = 0; j < previous.objects.size(); ++j) {
    const SceneObject& p = previous.objects[j];
    if (!SeenWhole(previous, j) || p.footprint_S.size() < 3) continue;
    std::optional<size_t> best;
    double best_cost = 0.0;
    for (size_t i = 0; i < n; ++i) {
      const std::optional<double> cost = fits(graph.objects[i], p);
      if (cost && (!best || *cost < best_cost)) best = i, best_cost = *cost;
    }
    if (best && covered[*best]) {
      pairs.emplace_back(
          (p.footprint_pose_S.p() - graph.objects[*best].footprint_pose_S.p()).norm(), *best, j);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> whole(n, false);
  for (size_t i = 0; i < n; ++i) whole[i] = !covered[i];
  std::vector<bool> used(previous.objects.size(), false);
  for (const auto& [d, i, j] : pairs) {
    if (whole[i] || used[j]) continue;
    used[j] = true;
    whole[i] = true;
    SceneObject& o = graph.objects[i];
    const SceneObject& p = previous.objects[j];
    o.footprint_S = p.footprint_S;
    o.footprint_pose_S = p.footprint_pose_S;
    o.footprint_size_m = p.footprint_size_m;
    o.disc_centre_S = p.disc_centre_S;
    o.disc_radius_m = p.disc_radius_m;
    if (i < seen.size() && seen[i].id == o.id) UniteWithSeen(o, seen[i]);
  }
  return whole;
}

std::vector<int> FuseFootprints(SceneGraph& graph, const std::vector<bool>& whole,
                                const PerceptionMemory& previous, int max_views) {
  const size_t n = graph.objects.size();
  std::vector<int> views(n, 1);
  const std::vector<bool> covered = Covered(graph);
  std::vector<bool> used(previous.objects.size(), false);
  for (size_t i = 0; i < n; ++i) {
    if (covered[i] || i >= whole.size() || !whole[i]) continue;
    SceneObject& o = graph.objects[i];
    const SceneObject* best = nullptr;
    size_t best_j = 0;
    double best_d = 0.01;
    for (size_t j = 0; j < previous.objects.size(); ++j) {
      const SceneObject& p = previous.objects[j];
      if (used[j] || !SeenWhole(previous, j)) continue;
      if (p.category != o.category || std::abs(p.height_m - o.height_m) > 0.005) continue;
      const double d = (p.footprint_pose_S.p() - o.footprint_pose_S.p()).norm();
      if (d < best_d) best_d = d, best = &p, best_j = j;
    }
    if (best == nullptr) continue;
    // The remembered sides along this view's box axes (MinAreaRectangle may swap the axes of a
    // nearly square box).
    const double turn =
        std::remainder(best->footprint_pose_S.yaw_rad - o.footprint_pose_S.yaw_rad, M_PI);
    Vector2 remembered = best->footprint_size_m;
    if (std::abs(std::abs(turn) - 0.5 * M_PI) < 0.15) {
      remembered = Vector2(remembered.y(), remembered.x());
    } else if (std::abs(turn) >= 0.15) {
      continue;
    }
    used[best_j] = true;
    const int k = std::min(best_j < previous.views.size() ? std::max(1, previous.views[best_j]) : 1,
                           max_views - 1);
    const double w = static_cast<double>(k) / (k + 1);
    o.footprint_size_m = w * remembered + (1.0 - w) * o.footprint_size_m;
    if (best->disc_radius_m > 0.0 && o.disc_radius_m > 0.0)
      o.disc_radius_m = w * best->disc_radius_m + (1.0 - w) * o.disc_radius_m;
    views[i] = k + 1;
  }
  return views;
}

Result<TabletopScene> PlanningScene(const SceneGraph& graph, const PinholeCamera& camera) {
  SPATIALCOT_ASSIGN_OR_RETURN(TabletopScene scene, PerceivedScene(graph));
  // Seen smaller than any object of its kind: the rest is hidden (a pen half behind a box
  // showed 9 of its 14.5 cm, and was put down against a napkin). Plan with its kind's largest
  // extent there, about the seen centre (the world puts the centre where a move's end lands).
  for (TableObject& o : scene.objects) {
    const sim::CategoryInfo* info = sim::FindCategory(o.category);
    if (info == nullptr) continue;
    // The seen part of a box about as elongated as its kind (a pen half behind a box) has the
    // object's yaw. A part much squarer than the least elongated of its kind (a fork's head,
    // its handle cut off) tells no yaw.
    const auto aspect = [](const Vector2& v) {
      return v.maxCoeff() / std::max(1e-3, v.minCoeff());
    };
    const double least_aspect =
        info->min_size_m.head<2>().maxCoeff() / info->max_size_m.head<2>().minCoeff();
    const bool yaw_unknown = info->shape == ShapeType::kBox && o.shape == ShapeType::kBox &&
                             aspect(o.size_m.head<2>()) < 0.5 * least_aspect;
    if (info->shape != o.shape || yaw_unknown) {
      // Seen with another outline than its kind's (a part of a plate is no disc; a segment of a
      // fork, cut off by what lies across it, may be turned any way): only a part shows, in an
      // orientation the view does not tell. Plan it as the disc that covers its kind's largest
      // at any yaw, about the seen centre, unless what is seen is larger still.
      const double d = tabletop::LargestDiameter_m(*info);
      const double seen_d =
          o.shape == ShapeType::kCylinder ? o.size_m.x() : o.size_m.head<2>().norm();
      o.shape = ShapeType::kCylinder;
      o.size_m.x() = o.size_m.y() = std::max(d, seen_d);
      o.pose.yaw_rad = 0.0;
      continue;
    }
    if (o.shape == ShapeType::kCylinder) {
      if (o.size_m.x() < info->min_size_m.x() - 0.005) {
        o.size_m.x() = o.size_m.y() = info->max_size_m.x();
      }
      continue;
    }
    // Box extents matched by order (minor, major) to the kind's.
    const bool x_major = o.size_m.x() >= o.size_m.y();
    const double lo_minor = std::min(info->min_size_m.x(), info->min_size_m.y()),
                 lo_major = std::max(info->min_size_m.x(), info->min_size_m.y()),
                 hi_minor = std::min(info->max_size_m.x(), info->max_size_m.y()),
                 hi_major = std::max(info->max_size_m.x(), info->max_size_m.y());
    double& major = x_major ? o.size_m.x() : o.size_m.y();
    double& minor = x_major ? o.size_m.y() : o.size_m.x();
    if (major < lo_major - 0.005) major = hi_major;
    if (minor < lo_minor - 0.005) minor = hi_minor;
  }
  std::vector<TableObject> zones = tabletop::CoverShadowZones(scene, camera);
  std::vector<TableObject> under = tabletop::UnderZones(graph, scene, camera);
  std::vector<TableObject> unseen = tabletop::UnseenExtentZones(graph, scene, camera);
  zones.insert(zones.end(), under.begin(), under.end());
  zones.insert(zones.end(), unseen.begin(), unseen.end());
  scene.objects.insert(scene.objects.end(), zones.begin(), zones.end());
  return scene;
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
    // Shape from the outline and its enclosing rectangle: a disc fills pi/4 ~ 0.785 of its
    // bounding square, a box all of it; the disc covering the outline must be the smaller cover.
    const OrientedRectangle cover = MinAreaRectangle(o.footprint_S);
    const Vector2 cover_size = cover.size_m.cwiseMax(0.005);
    const double box_area = cover_size.x() * cover_size.y();
    const double hull_area = std::abs(SignedArea(o.footprint_S));
    const double aspect = cover_size.maxCoeff() / cover_size.minCoeff();
    double radius = 0.5 * cover_size.maxCoeff();
    for (const Vector2& v : o.footprint_S) radius = std::max(radius, (v - cover.pose.p()).norm());
    // The fitted circle (where it lies within the covering one), not the one about the
    // rectangle's centre: one outline vertex pushed out by noise would make that one larger than
    // the rectangle.
    const bool fitted = o.disc_radius_m > 0.0 && o.disc_radius_m <= radius;
    const double disc_radius = fitted ? o.disc_radius_m : radius;
    const bool round = aspect < 1.15 && box_area > 0.0 && hull_area / box_area < 0.88 &&
                       M_PI * disc_radius * disc_radius < box_area;
    const double own_height = std::max(0.005, o.height_m - o.bottom_m);
    if (round) {
      // Sized by the circle fitted to the outline (the covering radius grows with the noise).
      t.shape = ShapeType::kCylinder;
      const double d = 2.0 * disc_radius;
      const Vector2 c = fitted ? o.disc_centre_S : cover.pose.p();
      t.size_m = Vector3(d, d, own_height);
      t.pose = Pose2{c.x(), c.y(), 0.0};
    } else {
      const Vector2 size = o.footprint_size_m.cwiseMax(0.005);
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
  // A stacked object's own height is its measured top minus its support's measured top, so
  // that heights along a stack add up to the measured tops (where end rays land), not to a sum
  // of noisy thicknesses.
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    TableObject& t = scene.objects[i];
    if (!t.on || !graph.objects[i].on) continue;
    const SceneObject* support = graph.Find(*graph.objects[i].on);
    if (support == nullptr) continue;
    t.size_m.z() = std::max(0.005, graph.objects[i].height_m - support->height_m);
  }
  if (Status s = scene.Validate(); !s.ok()) return s.WithContext("perceived scene");
  return scene;
}

}  // namespace spatialcot::planner
