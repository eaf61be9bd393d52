// Geometric segmentation of an egocentric view: walls as tall vertical planar patches, objects as
// pixel-grid Euclidean clusters of what remains above the floor.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "egocentric_internal.h"

namespace spatialcot::scenegraph::egocentric_internal {

namespace {

// Box-filtered sample positions (the mean of the valid samples in a (2 radius + 1)^2 window of
// the sample grid whose range is within `jump` of the centre's), by summed-area tables of the
// samples; the filter averages the depth noise before normals are taken from differences.
std::vector<Vector3> SmoothedPoints(const Samples& s, int radius) {
  const int W = s.gw, H = s.gh;
  std::vector<Vector3> sum(size_t(W + 1) * (H + 1), Vector3::Zero());
  std::vector<int> cnt(size_t(W + 1) * (H + 1), 0);
  for (int r = 0; r < H; ++r) {
    for (int c = 0; c < W; ++c) {
      const size_t i = size_t(r) * W + c;
      const size_t a = size_t(r + 1) * (W + 1) + (c + 1);
      const Vector3 p = s.valid[i] ? s.p_W[i] : Vector3::Zero();
      sum[a] = p + sum[a - 1] + sum[a - (W + 1)] - sum[a - (W + 1) - 1];
      cnt[a] = int(s.valid[i]) + cnt[a - 1] + cnt[a - (W + 1)] - cnt[a - (W + 1) - 1];
    }
  }
  std::vector<Vector3> out(s.size(), Vector3::Constant(std::nan("")));
  for (int r = 0; r < H; ++r) {
    for (int c = 0; c < W; ++c) {
      if (!s.valid[size_t(r) * W + c]) continue;
      const int r0 = std::max(0, r - radius), r1 = std::min(H, r + radius + 1);
      const int c0 = std::max(0, c - radius), c1 = std::min(W, c + radius + 1);
      const auto at = [&](int rr, int cc) { return size_t(rr) * (W + 1) + cc; };
      const int n = cnt[at(r1, c1)] - cnt[at(r0, c1)] - cnt[at(r1, c0)] + cnt[at(r0, c0)];
      if (n == 0) continue;
      const Vector3 m = sum[at(r1, c1)] - sum[at(r0, c1)] - sum[at(r1, c0)] + sum[at(r0, c0)];
      out[size_t(r) * W + c] = m / n;
    }
  }
  return out;
}

// The spacing-aware join distance between neighbouring samples at `range_m`.
double JoinDistance(const EgocentricOptions& o, double range_m) {
  return o.cluster_distance_m + o.cluster_distance_per_m * range_m;
}

// Unit normals (NaN where unknown: missing neighbours or a depth jump) from differences of the
// smoothed points `step` samples apart.
std::vector<Vector3> Normals(const Samples& s, const std::vector<Vector3>& q, int step,
                             const EgocentricOptions& o) {
  const int W = s.gw, H = s.gh;
  std::vector<Vector3> n(s.size(), Vector3::Constant(std::nan("")));
  for (int r = step; r < H - step; ++r) {
    for (int c = step; c < W - step; ++c) {
      const size_t i = size_t(r) * W + c;
      if (!s.valid[i]) continue;
      const Vector3& l = q[i - step];
      const Vector3& rt = q[i + step];
      const Vector3& up = q[i - size_t(step) * W];
      const Vector3& dn = q[i + size_t(step) * W];
      if (!l.allFinite() || !rt.allFinite() || !up.allFinite() || !dn.allFinite()) continue;
      const double jump = 2.0 * step * JoinDistance(o, s.range_m[i]);
      const Vector3& p = q[i];
      if ((l - p).norm() > jump || (rt - p).norm() > jump || (up - p).norm() > jump ||
          (dn - p).norm() > jump) {
        continue;
      }
      const Vector3 cr = (rt - l).cross(dn - up);
      const double len = cr.norm();
      if (len > 1e-12) n[i] = cr / len;
    }
  }
  return n;
}

// Connected components over the samples `member` selects, 4-neighbours joined when `joins`.
template <typename Member, typename Joins>
std::vector<int> Components(const Samples& s, Member member, Joins joins, int* n_components) {
  std::vector<int> comp(s.size(), -1);
  std::vector<int> stack;
  int n = 0;
  for (size_t seed = 0; seed < s.size(); ++seed) {
    if (comp[seed] >= 0 || !member(seed)) continue;
    comp[seed] = n;
    stack.assign(1, int(seed));
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      const int c = i % s.gw, r = i / s.gw;
      const int nb[4] = {c > 0 ? i - 1 : -1, c + 1 < s.gw ? i + 1 : -1, r > 0 ? i - s.gw : -1,
                         r + 1 < s.gh ? i + s.gw : -1};
      for (int j : nb) {
        if (j < 0 || comp[j] >= 0 || !member(size_t(j)) || !joins(size_t(i), size_t(j))) continue;
        comp[j] = n;
        stack.push_back(j);
      }
    }
    ++n;
  }
  *n_components = n;
  return comp;
}

}  // namespace

void MarkGeometricWalls(Samples& s, const EgocentricOptions& o) {
  const std::vector<Vector3> q = SmoothedPoints(s, o.normal_smoothing_samples);
  const std::vector<Vector3> normal = Normals(s, q, o.normal_step_samples, o);
  const double cos_join = std::cos(o.wall_normal_angle_deg * std::numbers::pi / 180.0);
  const auto vertical = [&](size_t i) {
    return s.valid[i] && s.cls[i] != PixelClass::kFloor && s.cls[i] != PixelClass::kNone &&
           normal[i].allFinite() && std::abs(normal[i].z()) < o.wall_max_normal_z;
  };
  const auto joins = [&](size_t a, size_t b) {
    if (std::abs(normal[a].dot(normal[b])) < cos_join) return false;
    return std::abs(normal[a].dot(s.p_W[b] - s.p_W[a])) < JoinDistance(o, s.range_m[a]);
  };
  int n = 0;
  const std::vector<int> comp = Components(s, vertical, joins, &n);
  std::vector<int> size(n, 0);
  std::vector<double> top(n, -1e300);
  std::vector<Vector2> lo(n, Vector2::Constant(1e300)), hi(n, Vector2::Constant(-1e300));
  std::vector<uint8_t> cut(n, 0);
  // Rows within the smoothing and normal reach of the image's top edge count as the edge.
  const size_t top_rows = size_t(o.normal_smoothing_samples + o.normal_step_samples + 1);
  for (size_t i = 0; i < s.size(); ++i) {
    if (comp[i] < 0) continue;
    const int k = comp[i];
    cut[k] |= i / s.gw < top_rows;
    ++size[k];
    top[k] = std::max(top[k], double(s.h_m[i]));
    lo[k] = lo[k].cwiseMin(s.p_W[i].head<2>());
    hi[k] = hi[k].cwiseMax(s.p_W[i].head<2>());
  }
  std::vector<uint8_t> wall(n, 0);
  const int weight = s.stride * s.stride;
  for (int k = 0; k < n; ++k) {
    if (size[k] * weight < o.wall_min_pixels) continue;
    const double width_m = (hi[k] - lo[k]).norm();
    wall[k] = top[k] >= o.wall_min_top_m ||
              (width_m >= o.wall_min_width_m && top[k] >= o.wall_min_top_wide_m) ||
              (cut[k] && width_m >= o.wall_min_cut_width_m && top[k] >= o.robot_height_m);
  }
  for (size_t i = 0; i < s.size(); ++i) {
    if (comp[i] >= 0 && wall[comp[i]]) s.cls[i] = PixelClass::kWall;
  }
}

std::vector<int> GeometricClusters(const Samples& s, const EgocentricOptions& o, int* n_clusters) {
  const auto member = [&](size_t i) {
    return s.valid[i] && s.cls[i] != PixelClass::kFloor && s.cls[i] != PixelClass::kWall &&
           s.cls[i] != PixelClass::kNone && s.h_m[i] >= o.obstacle_min_height_m;
  };
  const auto joins = [&](size_t a, size_t b) {
    return (s.p_W[a] - s.p_W[b]).norm() < JoinDistance(o, std::min(s.range_m[a], s.range_m[b]));
  };
  int n = 0;
  std::vector<int> comp = Components(s, member, joins, &n);
  std::vector<double> lowest(n, 1e300);
  for (size_t i = 0; i < s.size(); ++i) {
    if (comp[i] >= 0) lowest[comp[i]] = std::min(lowest[comp[i]], double(s.h_m[i]));
  }
  // Renumber the kept clusters densely, in order of first sample.
  std::vector<int> renumber(n, -1);
  int kept = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    const int k = comp[i];
    if (k < 0) continue;
    if (lowest[k] > o.robot_height_m) {
      comp[i] = -1;
      continue;
    }
    if (renumber[k] < 0) renumber[k] = kept++;
    comp[i] = renumber[k];
  }
  *n_clusters = kept;
  return comp;
}

}  // namespace spatialcot::scenegraph::egocentric_internal
