#include "spatialcot/scenegraph/egocentric.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include "egocentric_internal.h"
#include "spatialcot/core/random.h"

namespace spatialcot::scenegraph {

using egocentric_internal::LabelKind;
using egocentric_internal::Samples;

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// --- labels -------------------------------------------------------------------------------

LabelKind KindOfCategory(const std::string& category) {
  if (category == "floor") return LabelKind::kFloor;
  if (category == "wall") return LabelKind::kWall;
  if (category == "ceiling") return LabelKind::kCeiling;
  if (category == "door frame") return LabelKind::kDoor;
  if (category.empty() || category == "none") return LabelKind::kUnknown;
  return LabelKind::kObject;
}

// A flat table label -> kind (labels are small dense integers in simulated clouds); labels past
// its end are unknown.
struct LabelTable {
  std::vector<LabelKind> kind;
  std::vector<const std::string*> category;
  explicit LabelTable(const EgocentricOptions& o) {
    uint32_t max_label = 0;
    for (const auto& [label, name] : o.label_categories) max_label = std::max(max_label, label);
    const size_t n =
        o.label_categories.empty() ? 0 : size_t(std::min<uint32_t>(max_label, 1u << 24)) + 1;
    kind.assign(n, LabelKind::kUnknown);
    category.assign(n, nullptr);
    for (const auto& [label, name] : o.label_categories) {
      if (label >= n) continue;
      kind[label] = KindOfCategory(name);
      category[label] = &name;
    }
  }
  LabelKind KindOf(uint32_t label) const {
    return label < kind.size() ? kind[label] : LabelKind::kUnknown;
  }
  std::string CategoryOf(uint32_t label) const {
    return label < category.size() && category[label] != nullptr ? *category[label] : "";
  }
};

// --- input and sampling -------------------------------------------------------------------

Status CheckInput(const PointCloud& cloud, const PinholeCamera& camera) {
  if (cloud.points.empty())
    return InvalidArgumentError("egocentric perception: the cloud is empty");
  if (!cloud.organized()) {
    return InvalidArgumentError(
        "egocentric perception needs an organized cloud (width x height, one point per pixel); "
        "this one has height 1");
  }
  if (size_t(cloud.width) * size_t(cloud.height) != cloud.points.size()) {
    return InvalidArgumentError("egocentric perception: the cloud's width x height (" +
                                std::to_string(cloud.width) + " x " + std::to_string(cloud.height) +
                                ") is not its number of points (" +
                                std::to_string(cloud.points.size()) + ")");
  }
  if (cloud.width != camera.width_px() || cloud.height != camera.height_px()) {
    return InvalidArgumentError("egocentric perception: the cloud is " +
                                std::to_string(cloud.width) + " x " + std::to_string(cloud.height) +
                                " but the camera's image is " + std::to_string(camera.width_px()) +
                                " x " + std::to_string(camera.height_px()));
  }
  if (!camera.X_WC().matrix().allFinite()) {
    return InvalidArgumentError("egocentric perception: the camera pose X_WC is not finite");
  }
  return Status::Ok();
}

Samples SampleCloud(const PointCloud& cloud, const Isometry3& X_WC, const EgocentricOptions& o) {
  Samples s;
  s.stride = o.pixel_stride;
  s.gw = (cloud.width + s.stride - 1) / s.stride;
  s.gh = (cloud.height + s.stride - 1) / s.stride;
  const size_t n = size_t(s.gw) * s.gh;
  s.valid.assign(n, 0);
  s.p_W.assign(n, Vector3::Zero());
  s.range_m.assign(n, 0.0f);
  s.label.assign(n, 0);
  s.h_m.assign(n, 0.0f);
  s.cls.assign(n, PixelClass::kNone);
  const Eigen::Matrix3d R = X_WC.linear();
  const Vector3 t = X_WC.translation();
  const double max_range2 = o.max_range_m * o.max_range_m;
  for (int r = 0; r < s.gh; ++r) {
    for (int c = 0; c < s.gw; ++c) {
      const CloudPoint& q = cloud.points[size_t(r * s.stride) * cloud.width + c * s.stride];
      if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) continue;
      const Vector3 p_C(q.x, q.y, q.z);
      const double range2 = p_C.squaredNorm();
      if (range2 > max_range2 || range2 < 1e-8) continue;
      const size_t i = size_t(r) * s.gw + c;
      s.valid[i] = 1;
      s.p_W[i] = R * p_C + t;
      s.range_m[i] = float(std::sqrt(range2));
      s.label[i] = q.label;
    }
  }
  return s;
}

// --- floor plane --------------------------------------------------------------------------

struct PlaneFit {
  Vector3 normal = Vector3::UnitZ();
  double offset = 0.0;
  int inliers = 0;
};

// Least-squares plane (PCA) through the points within `band` of `plane`, normal kept up; when
// the points' spread across their narrowest horizontal direction is below `min_spread_m` their
// tilt is not observable (a sliver of floor far ahead), and the plane is level through their
// mean.
PlaneFit RefinePlane(const std::vector<Vector3>& pts, const PlaneFit& plane, double band,
                     double min_spread_m) {
  Vector3 mean = Vector3::Zero();
  int n = 0;
  for (const Vector3& p : pts) {
    if (std::abs(plane.normal.dot(p) + plane.offset) > band) continue;
    mean += p;
    ++n;
  }
  if (n < 3) return plane;
  mean /= n;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vector3& p : pts) {
    if (std::abs(plane.normal.dot(p) + plane.offset) > band) continue;
    const Vector3 d = p - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Vector3 normal = eig.eigenvectors().col(0).normalized();
  if (normal.z() < 0) normal = -normal;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig_xy(cov.topLeftCorner<2, 2>() / n);
  if (std::sqrt(std::max(0.0, eig_xy.eigenvalues()(0))) < min_spread_m) normal = Vector3::UnitZ();
  PlaneFit out{normal, -normal.dot(mean), 0};
  for (const Vector3& p : pts) out.inliers += std::abs(out.normal.dot(p) + out.offset) <= band;
  return out;
}

// Seeded RANSAC over the candidates (samples well below the camera) with near-vertical normals;
// among the planes with at least lowest_plane_min_fraction of the best count, the lowest under
// the camera; refined twice by least squares on all candidates.
std::optional<PlaneFit> FindFloorPlane(const Samples& s, const Vector3& p_WC,
                                       const EgocentricOptions& o) {
  // Candidates: in the slab, on a locally near-horizontal surface (the cross product of the
  // differences to the samples candidate_normal_step apart; depth noise moves floor samples
  // along their rays, nearly parallel to the floor, so floor normals stay vertical at range).
  std::vector<Vector3> cand;
  const int k = o.floor_normal_step_samples;
  const double min_local_nz = std::cos(o.floor_max_local_tilt_deg * kDegToRad);
  for (int r = k; r < s.gh - k; ++r) {
    for (int c = k; c < s.gw - k; ++c) {
      const size_t i = size_t(r) * s.gw + c;
      if (!s.valid[i] ||
          std::abs(p_WC.z() - s.p_W[i].z() - o.camera_height_m) > o.camera_height_tolerance_m) {
        continue;
      }
      const size_t l = i - k, rt = i + k, up = i - size_t(k) * s.gw, dn = i + size_t(k) * s.gw;
      if (!s.valid[l] || !s.valid[rt] || !s.valid[up] || !s.valid[dn]) continue;
      const Vector3 n = (s.p_W[rt] - s.p_W[l]).cross(s.p_W[dn] - s.p_W[up]);
      const double len = n.norm();
      if (len > 1e-12 && std::abs(n.z()) >= min_local_nz * len) cand.push_back(s.p_W[i]);
    }
  }
  if (int(cand.size()) < std::max(3, o.min_floor_samples)) return std::nullopt;
  RandomGenerator rng(o.seed);
  std::vector<Vector3> sub = cand;
  if (int(sub.size()) > o.ransac_sample_points) {
    rng.Shuffle(sub);
    sub.resize(o.ransac_sample_points);
  }
  const double min_nz = std::cos(o.max_floor_tilt_deg * kDegToRad);
  std::vector<PlaneFit> planes;
  const int64_t m = int64_t(sub.size()) - 1;
  for (int it = 0; it < o.ransac_iterations; ++it) {
    const Vector3& a = sub[rng.UniformInt(0, m)];
    const Vector3& b = sub[rng.UniformInt(0, m)];
    const Vector3& c = sub[rng.UniformInt(0, m)];
    Vector3 n = (b - a).cross(c - a);
    if (n.norm() < 1e-9) continue;
    n.normalize();
    if (n.z() < 0) n = -n;
    if (n.z() < min_nz) continue;
    PlaneFit p{n, -n.dot(a), 0};
    for (const Vector3& q : sub) p.inliers += std::abs(n.dot(q) + p.offset) <= o.ransac_distance_m;
    planes.push_back(p);
  }
  if (planes.empty()) return std::nullopt;
  int best = 0;
  for (const PlaneFit& p : planes) best = std::max(best, p.inliers);
  const auto height_under_camera = [&](const PlaneFit& p) {
    return -(p.normal.x() * p_WC.x() + p.normal.y() * p_WC.y() + p.offset) / p.normal.z();
  };
  const auto plausible = [&](const PlaneFit& p) {
    return std::abs(p_WC.z() - height_under_camera(p) - o.camera_height_m) <=
           o.camera_height_tolerance_m;
  };
  const PlaneFit* chosen = nullptr;
  for (const PlaneFit& p : planes) {
    if (p.inliers < o.lowest_plane_min_fraction * best || !plausible(p)) continue;
    if (chosen == nullptr || height_under_camera(p) < height_under_camera(*chosen)) chosen = &p;
  }
  if (chosen == nullptr) return std::nullopt;
  PlaneFit fit = RefinePlane(cand, *chosen, o.ransac_distance_m, o.floor_min_spread_for_tilt_m);
  fit = RefinePlane(cand, fit, o.ransac_distance_m, o.floor_min_spread_for_tilt_m);
  if (fit.normal.z() < min_nz || fit.inliers < o.min_floor_samples || !plausible(fit)) {
    return std::nullopt;
  }
  return fit;
}

// The SupportSurface of a floor plane: S's origin under the camera, x along W's x projected.
SupportSurface FloorSurface(const PlaneFit& fit, const Vector3& p_WC,
                            const std::vector<Vector3>& floor_points) {
  SupportSurface f;
  f.normal = fit.normal;
  f.offset = fit.offset;
  f.n_inliers = fit.inliers;
  const Vector3 origin = p_WC - (fit.normal.dot(p_WC) + fit.offset) * fit.normal;
  Vector3 x = Vector3::UnitX() - Vector3::UnitX().dot(fit.normal) * fit.normal;
  x.normalize();
  const Vector3 y = fit.normal.cross(x);
  f.X_FS = Isometry3::Identity();
  f.X_FS.linear().col(0) = x;
  f.X_FS.linear().col(1) = y;
  f.X_FS.linear().col(2) = fit.normal;
  f.X_FS.translation() = origin;
  std::vector<Vector2> pts_S;
  pts_S.reserve(floor_points.size());
  for (const Vector3& p : floor_points) pts_S.emplace_back(x.dot(p - origin), y.dot(p - origin));
  f.hull_S = ConvexHull(std::move(pts_S));
  return f;
}

// --- classification -----------------------------------------------------------------------

// Per sample: height above the floor and a first class (objects are refined later).
void Classify(Samples& s, const SupportSurface& floor, const LabelTable& labels,
              const EgocentricOptions& o) {
  for (size_t i = 0; i < s.size(); ++i) {
    if (!s.valid[i]) continue;
    const double h = floor.normal.dot(s.p_W[i]) + floor.offset;
    s.h_m[i] = float(h);
    const bool on_floor = std::abs(h) <= o.floor_tolerance_m;
    const bool in_band = h >= o.obstacle_min_height_m && h <= o.robot_height_m;
    PixelClass c = PixelClass::kOther;
    if (h < -o.floor_tolerance_m) {
      c = PixelClass::kNone;
    } else if (o.segment_by_labels) {
      switch (labels.KindOf(s.label[i])) {
        case LabelKind::kFloor:
          c = on_floor ? PixelClass::kFloor : PixelClass::kOther;
          break;
        case LabelKind::kWall:
          c = PixelClass::kWall;
          break;
        case LabelKind::kDoor:
          c = PixelClass::kDoor;
          break;
        case LabelKind::kCeiling:
          c = PixelClass::kOther;
          break;
        case LabelKind::kObject:
          c = PixelClass::kObject;
          break;
        case LabelKind::kUnknown:
          c = on_floor ? PixelClass::kFloor : in_band ? PixelClass::kObstacle : PixelClass::kOther;
          break;
      }
    } else {
      c = on_floor ? PixelClass::kFloor : in_band ? PixelClass::kObstacle : PixelClass::kOther;
    }
    s.cls[i] = c;
  }
}

// --- objects, regions, doors --------------------------------------------------------------

// Samples of one group (an object, a region's floor, a door frame).
struct Group {
  uint32_t label = 0;
  std::vector<int> members;
};

// The member nearest the members' mean grid position whose 8 neighbours are members too (else
// the nearest member), as normalized image coordinates of its pixel's centre.
Vector2 RepresentativePoint(const Samples& s, const std::vector<int>& group_of, int group,
                            const std::vector<int>& members, int image_w, int image_h) {
  double mc = 0, mr = 0;
  for (int i : members) {
    mc += i % s.gw;
    mr += i / s.gw;
  }
  mc /= members.size();
  mr /= members.size();
  int best = -1, best_interior = -1;
  double best_d = 1e300, best_interior_d = 1e300;
  for (int i : members) {
    const int c = i % s.gw, r = i / s.gw;
    const double d = (c - mc) * (c - mc) + (r - mr) * (r - mr);
    if (d < best_d) best_d = d, best = i;
    if (d >= best_interior_d || c == 0 || r == 0 || c == s.gw - 1 || r == s.gh - 1) continue;
    bool interior = true;
    for (int dr = -1; dr <= 1 && interior; ++dr)
      for (int dc = -1; dc <= 1 && interior; ++dc)
        interior = group_of[size_t(r + dr) * s.gw + (c + dc)] == group;
    if (interior) best_interior_d = d, best_interior = i;
  }
  const int i = best_interior >= 0 ? best_interior : best;
  const double u = (i % s.gw) * s.stride + 0.5, v = (i / s.gw) * s.stride + 0.5;
  return Vector2(u / image_w, v / image_h);
}

struct Extent {
  Vector3 mean = Vector3::Zero();
  Vector3 min = Vector3::Constant(std::numeric_limits<double>::infinity());
  Vector3 max = Vector3::Constant(-std::numeric_limits<double>::infinity());
};

Extent ExtentOf(const Samples& s, const std::vector<int>& members) {
  Extent e;
  for (int i : members) {
    e.mean += s.p_W[i];
    e.min = e.min.cwiseMin(s.p_W[i]);
    e.max = e.max.cwiseMax(s.p_W[i]);
  }
  e.mean /= double(members.size());
  return e;
}

// Groups samples by a key (-1 = in no group) in increasing key order.
std::vector<Group> GroupBy(const Samples& s, const std::vector<int64_t>& key) {
  std::map<int64_t, Group> groups;
  for (size_t i = 0; i < s.size(); ++i) {
    if (key[i] < 0) continue;
    Group& g = groups[key[i]];
    g.members.push_back(int(i));
  }
  std::vector<Group> out;
  for (auto& [k, g] : groups) out.push_back(std::move(g));
  return out;
}

// The majority label of a group's samples (0 when none is labelled).
uint32_t MajorityLabel(const Samples& s, const std::vector<int>& members) {
  std::map<uint32_t, int> votes;
  for (int i : members) ++votes[s.label[i]];
  uint32_t best = 0;
  int best_n = 0;
  for (const auto& [label, n] : votes) {
    if (label != 0 && n > best_n) best = label, best_n = n;
  }
  return best;
}

// Objects from groups of samples; groups too small, or (geometric mode) named by a structural
// category, are not objects: their samples become obstacles (in the band) or other.
void MakeObjects(Samples& s, std::vector<Group> groups, const LabelTable& labels,
                 const EgocentricOptions& o, int image_w, int image_h, EgocentricView& view) {
  const int weight = s.stride * s.stride;
  std::vector<int> group_of(s.size(), -1);
  for (size_t g = 0; g < groups.size(); ++g)
    for (int i : groups[g].members) group_of[i] = int(g);
  for (size_t g = 0; g < groups.size(); ++g) {
    Group& group = groups[g];
    const int pixels = int(group.members.size()) * weight;
    const uint32_t label = o.segment_by_labels ? group.label : MajorityLabel(s, group.members);
    const LabelKind kind = labels.KindOf(label);
    const bool structural = kind != LabelKind::kObject && kind != LabelKind::kUnknown;
    if (pixels < o.min_object_pixels || structural) {
      for (int i : group.members) {
        const bool in_band = s.h_m[i] >= o.obstacle_min_height_m && s.h_m[i] <= o.robot_height_m;
        s.cls[i] = in_band ? PixelClass::kObstacle : PixelClass::kOther;
      }
      continue;
    }
    for (int i : group.members) s.cls[i] = PixelClass::kObject;
    ViewObject obj;
    obj.label = label;
    obj.category = labels.CategoryOf(label);
    const Extent e = ExtentOf(s, group.members);
    obj.centroid_W = e.mean;
    obj.bbox_min_W = e.min;
    obj.bbox_max_W = e.max;
    obj.pixels = pixels;
    obj.image_point_norm =
        RepresentativePoint(s, group_of, int(g), group.members, image_w, image_h);
    view.objects.push_back(std::move(obj));
  }
}

void LabelObjects(Samples& s, const LabelTable& labels, const EgocentricOptions& o, int image_w,
                  int image_h, EgocentricView& view) {
  std::vector<int64_t> key(s.size(), -1);
  for (size_t i = 0; i < s.size(); ++i) {
    if (s.valid[i] && s.cls[i] == PixelClass::kObject) key[i] = s.label[i];
  }
  std::vector<Group> groups = GroupBy(s, key);
  for (Group& g : groups) g.label = s.label[g.members.front()];
  MakeObjects(s, std::move(groups), labels, o, image_w, image_h, view);
}

void GeometricObjects(Samples& s, const LabelTable& labels, const EgocentricOptions& o, int image_w,
                      int image_h, EgocentricView& view) {
  egocentric_internal::MarkGeometricWalls(s, o);
  int n = 0;
  const std::vector<int> cluster = egocentric_internal::GeometricClusters(s, o, &n);
  std::vector<int64_t> key(cluster.begin(), cluster.end());
  MakeObjects(s, GroupBy(s, key), labels, o, image_w, image_h, view);
}

void RegionsAndDoors(const Samples& s, const LabelTable& labels, const EgocentricOptions& o,
                     int image_w, int image_h, EgocentricView& view) {
  const int weight = s.stride * s.stride;
  std::vector<int64_t> floor_key(s.size(), -1), door_key(s.size(), -1);
  for (size_t i = 0; i < s.size(); ++i) {
    if (!s.valid[i]) continue;
    const bool floor_label = labels.KindOf(s.label[i]) == LabelKind::kFloor;
    if (s.cls[i] == PixelClass::kFloor) floor_key[i] = floor_label ? s.label[i] : 0;
    if (labels.KindOf(s.label[i]) == LabelKind::kDoor) door_key[i] = s.label[i];
  }
  std::vector<Group> floors = GroupBy(s, floor_key);
  std::vector<int> group_of(s.size(), -1);
  for (size_t g = 0; g < floors.size(); ++g) {
    for (int i : floors[g].members) group_of[i] = int(g);
  }
  for (size_t g = 0; g < floors.size(); ++g) {
    const Group& f = floors[g];
    if (int(f.members.size()) * weight < o.min_region_pixels) continue;
    ViewRegion r;
    r.label = uint32_t(floor_key[f.members.front()]);
    const auto it = o.label_regions.find(r.label);
    if (it != o.label_regions.end()) r.room_type = it->second;
    r.floor_pixels = int(f.members.size()) * weight;
    r.centroid_W = ExtentOf(s, f.members).mean;
    r.image_point_norm = RepresentativePoint(s, group_of, int(g), f.members, image_w, image_h);
    view.regions.push_back(std::move(r));
  }
  std::vector<Group> doors = GroupBy(s, door_key);
  std::fill(group_of.begin(), group_of.end(), -1);
  for (size_t g = 0; g < doors.size(); ++g) {
    for (int i : doors[g].members) group_of[i] = int(g);
  }
  for (size_t g = 0; g < doors.size(); ++g) {
    const Group& d = doors[g];
    if (int(d.members.size()) * weight < o.min_door_pixels) continue;
    ViewDoor door;
    door.label = uint32_t(door_key[d.members.front()]);
    door.centroid_W = ExtentOf(s, d.members).mean;
    door.floor_point_W =
        door.centroid_W -
        (view.floor.normal.dot(door.centroid_W) + view.floor.offset) * view.floor.normal;
    door.pixels = int(d.members.size()) * weight;
    door.image_point_norm = RepresentativePoint(s, group_of, int(g), d.members, image_w, image_h);
    view.doors.push_back(std::move(door));
  }
}

// Floor and obstacle points for the map, and the per-pixel classes.
void FillOutputs(const Samples& s, const LabelTable& labels, const EgocentricOptions& o,
                 int image_w, int image_h, EgocentricView& view) {
  for (size_t i = 0; i < s.size(); ++i) {
    if (!s.valid[i]) continue;
    ++view.n_samples;
    const Vector2 xy = s.p_W[i].head<2>();
    if (s.cls[i] == PixelClass::kFloor) {
      view.floor_xy_W.push_back(xy);
      view.floor_region.push_back(labels.KindOf(s.label[i]) == LabelKind::kFloor ? s.label[i] : 0);
    } else if (s.h_m[i] >= o.obstacle_min_height_m && s.h_m[i] <= o.robot_height_m &&
               s.cls[i] != PixelClass::kNone) {
      // Labels mode: a floor or ceiling point is never an obstacle, whatever its noise.
      const LabelKind kind = labels.KindOf(s.label[i]);
      if (o.segment_by_labels && (kind == LabelKind::kFloor || kind == LabelKind::kCeiling)) {
        continue;
      }
      view.obstacle_xy_W.push_back(xy);
    }
  }
  view.width = image_w;
  view.height = image_h;
  view.pixel_class.assign(size_t(image_w) * image_h, uint8_t(PixelClass::kNone));
  for (int v = 0; v < image_h; ++v) {
    const size_t row = size_t(v / s.stride) * s.gw;
    for (int u = 0; u < image_w; ++u) {
      view.pixel_class[size_t(v) * image_w + u] = uint8_t(s.cls[row + u / s.stride]);
    }
  }
}

// Rays without a return that meet the floor plane within range (missing_floor_margin_m): no
// floor is there.
void AddMissingFloor(const PointCloud& cloud, const PinholeCamera& camera,
                     const SupportSurface& floor, const EgocentricOptions& o,
                     EgocentricView& view) {
  if (o.missing_floor_margin_m < 0.0) return;
  const double within = o.max_range_m - o.missing_floor_margin_m;
  if (within <= 0.0) return;
  const Plane plane{floor.normal, floor.offset};
  const Vector3 cam = camera.X_WC().translation();
  for (int v = 0; v < int(cloud.height); v += o.pixel_stride) {
    for (int u = 0; u < int(cloud.width); u += o.pixel_stride) {
      const CloudPoint& q = cloud.points[size_t(v) * cloud.width + u];
      if (std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z)) continue;
      const Vector2 xy = camera.PixelToNormalized(Vector2(u + 0.5, v + 0.5));
      const Result<Vector3> p = camera.NormalizedToPlane(xy, plane);
      if (!p.ok() || (*p - cam).norm() > within) continue;
      view.obstacle_xy_W.push_back(p->head<2>());
    }
  }
}

}  // namespace

void EgocentricOptions::Validate() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("EgocentricOptions: ") + what);
  };
  require(pixel_stride >= 1 && pixel_stride <= 16, "pixel_stride must be in [1, 16]");
  require(max_range_m > 0 && std::isfinite(max_range_m), "max_range_m must be finite and > 0");
  require(std::isfinite(missing_floor_margin_m), "missing_floor_margin_m must be finite");
  require(camera_height_m > 0 && std::isfinite(camera_height_m),
          "camera_height_m must be finite and > 0");
  require(camera_height_tolerance_m >= 0 && camera_height_tolerance_m < camera_height_m,
          "camera_height_tolerance_m must be in [0, camera_height_m)");
  require(max_floor_tilt_deg > 0 && max_floor_tilt_deg < 90,
          "max_floor_tilt_deg must be in (0, 90)");
  require(floor_max_local_tilt_deg > 0 && floor_max_local_tilt_deg < 90,
          "floor_max_local_tilt_deg must be in (0, 90)");
  require(floor_normal_step_samples >= 1, "floor_normal_step_samples must be >= 1");
  require(floor_min_spread_for_tilt_m >= 0, "floor_min_spread_for_tilt_m must be >= 0");
  require(ransac_distance_m > 0, "ransac_distance_m must be > 0");
  require(ransac_iterations > 0, "ransac_iterations must be > 0");
  require(ransac_sample_points >= 3, "ransac_sample_points must be >= 3");
  require(lowest_plane_min_fraction > 0 && lowest_plane_min_fraction <= 1,
          "lowest_plane_min_fraction must be in (0, 1]");
  require(min_floor_samples >= 3, "min_floor_samples must be >= 3");
  require(floor_tolerance_m > 0, "floor_tolerance_m must be > 0");
  require(obstacle_min_height_m >= floor_tolerance_m,
          "obstacle_min_height_m must be >= floor_tolerance_m");
  require(robot_height_m > obstacle_min_height_m, "robot_height_m must be > obstacle_min_height_m");
  require(min_object_pixels >= 1 && min_region_pixels >= 1 && min_door_pixels >= 1,
          "min_object_pixels, min_region_pixels and min_door_pixels must be >= 1");
  require(cluster_distance_m > 0 && cluster_distance_per_m >= 0,
          "cluster_distance_m must be > 0 and cluster_distance_per_m >= 0");
  require(wall_max_normal_z > 0 && wall_max_normal_z < 1, "wall_max_normal_z must be in (0, 1)");
  require(wall_normal_angle_deg > 0 && wall_normal_angle_deg < 90,
          "wall_normal_angle_deg must be in (0, 90)");
  require(wall_min_top_m > robot_height_m, "wall_min_top_m must be > robot_height_m");
  require(wall_min_pixels >= 1, "wall_min_pixels must be >= 1");
  require(wall_min_width_m > 0 && wall_min_cut_width_m > 0 && wall_min_top_wide_m > robot_height_m,
          "wall_min_width_m and wall_min_cut_width_m must be > 0, wall_min_top_wide_m > "
          "robot_height_m");
  require(normal_smoothing_samples >= 0 && normal_step_samples >= 1,
          "normal_smoothing_samples must be >= 0 and normal_step_samples >= 1");
}

std::optional<Vector2> NearestPixelOfClass(const EgocentricView& view, const Vector2& xy_norm,
                                           PixelClass c) {
  const int W = view.width, H = view.height;
  if (W <= 0 || H <= 0 || view.pixel_class.size() != size_t(W) * H) return std::nullopt;
  const double tu = xy_norm.x() * W, tv = xy_norm.y() * H;
  std::optional<Vector2> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (int v = 0; v < H; ++v) {
    const double dv = v + 0.5 - tv;
    if (dv * dv >= best_d) continue;
    for (int u = 0; u < W; ++u) {
      if (view.pixel_class[size_t(v) * W + u] != uint8_t(c)) continue;
      const double du = u + 0.5 - tu, d = du * du + dv * dv;
      if (d < best_d) best_d = d, best = Vector2((u + 0.5) / W, (v + 0.5) / H);
    }
  }
  return best;
}

const char* PixelClassName(PixelClass c) {
  switch (c) {
    case PixelClass::kNone:
      return "none";
    case PixelClass::kFloor:
      return "floor";
    case PixelClass::kObstacle:
      return "obstacle";
    case PixelClass::kObject:
      return "object";
    case PixelClass::kWall:
      return "wall";
    case PixelClass::kDoor:
      return "door";
    case PixelClass::kOther:
      return "other";
  }
  return "none";
}

Result<EgocentricView> PerceiveEgocentric(const PointCloud& cloud_C, const PinholeCamera& camera,
                                          const EgocentricOptions& options) {
  options.Validate();
  SPATIALCOT_RETURN_IF_ERROR(CheckInput(cloud_C, camera));
  const EgocentricOptions& o = options;
  EgocentricView view;
  view.segmented_by_labels = o.segment_by_labels;
  view.p_WC = camera.X_WC().translation();
  Samples s = SampleCloud(cloud_C, camera.X_WC(), o);
  const std::optional<PlaneFit> fit = FindFloorPlane(s, view.p_WC, o);
  view.floor_found = fit.has_value();
  const PlaneFit plane =
      fit ? *fit : PlaneFit{Vector3::UnitZ(), -(view.p_WC.z() - o.camera_height_m), 0};
  std::vector<Vector3> floor_points;
  for (size_t i = 0; i < s.size(); i += 7) {
    if (s.valid[i] && std::abs(plane.normal.dot(s.p_W[i]) + plane.offset) <= o.ransac_distance_m)
      floor_points.push_back(s.p_W[i]);
  }
  view.floor = FloorSurface(plane, view.p_WC, floor_points);
  const LabelTable labels(o);
  Classify(s, view.floor, labels, o);
  if (o.segment_by_labels) {
    LabelObjects(s, labels, o, cloud_C.width, cloud_C.height, view);
  } else {
    GeometricObjects(s, labels, o, cloud_C.width, cloud_C.height, view);
  }
  RegionsAndDoors(s, labels, o, cloud_C.width, cloud_C.height, view);
  FillOutputs(s, labels, o, cloud_C.width, cloud_C.height, view);
  AddMissingFloor(cloud_C, camera, view.floor, o, view);
  return view;
}

}  // namespace spatialcot::scenegraph
