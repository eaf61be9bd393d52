// Point cloud -> scene graph (see builder.h and docs/scenegraph.md).
#include "spatialcot/scenegraph/builder.h"

#include <time.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "internal.h"
#include "spatialcot/core/random.h"
#include "spatialcot/scenegraph/cloud_io.h"

namespace spatialcot::scenegraph {
namespace {

using Eigen::Vector3f;
constexpr double kDegToRad = M_PI / 180.0;
constexpr int kUnassigned = -1;

bool Finite(const CloudPoint& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

// CPU time of the calling thread, in milliseconds.
double ThreadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

// Least-squares plane through points (PCA): returns false when degenerate.
bool FitPlane(const std::vector<Vector3f>& pts, const std::vector<int>& idx, Vector3* n,
              double* d) {
  if (idx.size() < 3) return false;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int i : idx) c += pts[i].cast<double>();
  c /= static_cast<double>(idx.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i : idx) {
    const Eigen::Vector3d q = pts[i].cast<double>() - c;
    cov += q * q.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  if (es.info() != Eigen::Success) return false;
  *n = es.eigenvectors().col(0).normalized();
  *d = -n->dot(c);
  return true;
}

// The working set: organized pixels, or voxels of an unorganized cloud.
struct Work {
  bool organized = false;
  int W = 0, H = 0;
  int stride = 1;           // organized: working pixel (u, v) is input pixel (stride u, stride v)
  std::vector<Vector3f> q;  // working point positions (NaN when invalid)
  std::vector<uint8_t> valid;
  std::vector<int> weight;             // original points per working point
  std::vector<int> voxel_of;           // unorganized: original index -> working index (-1)
  std::vector<std::vector<int>> nbrs;  // unorganized neighbour lists
  std::vector<Vector3f> normal;        // zero when unknown
  std::vector<float> h;                // height above the support
  std::vector<uint8_t> crease;
};

struct UnionFind {
  std::vector<int> p;
  explicit UnionFind(size_t n) : p(n) { std::iota(p.begin(), p.end(), 0); }
  int Find(int x) {
    while (p[x] != x) x = p[x] = p[p[x]];
    return x;
  }
  void Unite(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a != b) p[std::max(a, b)] = std::min(a, b);
  }
};

class Builder {
 public:
  Builder(const PointCloud& cloud, const BuilderOptions& o)
      : cloud_(cloud),
        o_(o),
        cos_concave_(static_cast<float>(std::cos(o.concave_angle_deg * kDegToRad))),
        vp_(o.viewpoint_F) {}
  Result<SceneGraph> Run(BuildSummary* s);

 private:
  void MakeWork();
  Status FindPlane();
  void ComputeNormals(const std::vector<uint8_t>& need);
  template <typename F>
  void ForNeighbours(int k, F&& f) const {
    if (w_.organized) {
      const int u = k % w_.W, v = k / w_.W;
      if (u > 0) f(k - 1);
      if (u + 1 < w_.W) f(k + 1);
      if (v > 0) f(k - w_.W);
      if (v + 1 < w_.H) f(k + w_.W);
    } else {
      for (int j : w_.nbrs[k]) f(j);
    }
  }
  // Connection distance at p: the base distance, growing with the range from the viewpoint
  // (plus the voxel spread for unorganized clouds).
  double ConnectDistance(const Vector3f& p) const {
    const double range = (p.cast<double>() - vp_).norm();
    return o_.cluster_distance_m + o_.cluster_distance_per_m * range +
           (w_.organized ? 0.0 : 1.5 * o_.voxel_size_m);
  }
  // Working points a and b connect (the distance scaled by the stride between working pixels).
  bool Close(int a, int b) const {
    const Vector3f& pa = w_.q[a];
    const double thr = ConnectDistance(pa);
    const double thr_s = w_.organized ? thr * (0.5 + 0.5 * w_.stride) : thr;
    return (pa - w_.q[b]).squaredNorm() < thr_s * thr_s;
  }
  // An input point pa is close to working point b.
  bool CloseTo(const Vector3f& pa, int b) const {
    const Vector3f& pb = w_.q[b];
    const double thr = ConnectDistance(pb);
    return (pa - pb).squaredNorm() < thr * thr;
  }
  bool ConcaveEdge(int a, int b) const {
    if (o_.concave_angle_deg <= 0) return false;
    const Vector3f& na = w_.normal[a];
    const Vector3f& nb = w_.normal[b];
    if (na.squaredNorm() < 0.5f || nb.squaredNorm() < 0.5f) return false;
    const float c = na.dot(nb);
    if (c > cos_concave_) return false;
    return (na - nb).dot(w_.q[a] - w_.q[b]) < 0;
  }
  void MarkCreases(const std::vector<uint8_t>& cand);
  std::vector<std::vector<int>> Segment(const std::vector<uint8_t>& cand,
                                        const std::vector<uint8_t>& grow);
  std::vector<std::vector<int>> SegmentByLabels(const std::vector<uint8_t>& support);
  void SplitStacks(std::vector<std::vector<int>>* segments);
  void MergeFragments(std::vector<std::vector<int>>* segments);
  bool TrySplit(const std::vector<int>& seg, std::vector<std::vector<int>>* parts);
  std::vector<std::vector<int>> Components(const std::vector<int>& members);
  Vector2 ToS2(const Vector3f& p) const {
    const Vector3 s = X_SF_ * p.cast<double>();
    return {s.x(), s.y()};
  }

  const PointCloud& cloud_;
  const BuilderOptions& o_;
  const float cos_concave_;
  Work w_;
  Vector3 n_ = Vector3::UnitZ();
  double d_ = 0;
  int n_valid_ = 0;       // input points
  int n_work_valid_ = 0;  // working points
  int n_inliers_ = 0;
  Vector3 vp_;  // the viewpoint in F (see FindPlane)

  // The points of segment `si` (indices `pts` into the organized cloud) on its silhouette: with
  // a 4-neighbour outside the segment that is not in front of it by more than a centimetre
  // (behind it, below it, or no return; an occluder's border is not the object's outline).
  // Each moves on along its surface by half the mean of the steps from its opposite neighbours
  // to it: a pixel centre lies inside the true edge by half a pixel (along the axis nearest the
  // edge's normal) on average; where two neighbours are outside, the mean of their steps has
  // about that normal part; parts along the edge do not move a fitted side. Positions from
  // `filtered_S` (xy in S; `filtered_S[j]` of `pts[j]`, `box` locates pixels in `pts`).
  std::vector<Vector2> SilhouettePoints(const std::vector<int>& pts, int si,
                                        const std::vector<int>& seg_of_point,
                                        const std::vector<Vector3>& filtered_S,
                                        const std::vector<double>& ranges,
                                        const internal::PixelBox& box) const {
    constexpr double kOccluderGap = 0.01;
    const int W = static_cast<int>(cloud_.width), H = static_cast<int>(cloud_.height);
    const auto range_of = [&](int k) {
      const auto& n = cloud_.points[size_t(k)];
      return (Vector3(n.x, n.y, n.z) - o_.viewpoint_F).norm();
    };
    std::vector<Vector2> edge;
    for (size_t j = 0; j < pts.size(); ++j) {
      const int i = pts[j];
      const int u = i % W, v = i / W;
      const double range = ranges[j];
      int outside = 0, steps = 0;
      Vector3 step = Vector3::Zero();
      constexpr int kDu[4] = {1, -1, 0, 0}, kDv[4] = {0, 0, 1, -1};
      for (int d = 0; d < 4; ++d) {
        const int nu = u + kDu[d], nv = v + kDv[d];
        const bool in_image = nu >= 0 && nv >= 0 && nu < W && nv < H;
        if (in_image) {
          const int k = nv * W + nu;
          if (seg_of_point[size_t(k)] == si) continue;
          const auto& n = cloud_.points[size_t(k)];
          if (std::isfinite(n.x) && range_of(k) < range - kOccluderGap) continue;
        }
        ++outside;
        const int ou = u - kDu[d], ov = v - kDv[d];
        if (ou >= 0 && ov >= 0 && ou < W && ov < H && seg_of_point[size_t(ov * W + ou)] == si) {
          step += filtered_S[j] - filtered_S[size_t(box.At(ov * W + ou))];
          ++steps;
        }
      }
      if (outside == 0) continue;
      Vector3 e = filtered_S[j];
      if (steps > 0) e += (0.5 / steps) * step;
      edge.emplace_back(e.x(), e.y());
    }
    return edge;
  }
  // The height noise of the support beside a segment (its pixel box grown by kNoiseRingPx): from
  // the support points below the plane (nothing real lies under the table, so their heights are
  // the noise's lower half), sigma = median |height| / 0.6745 (a half-normal's median). NaN with
  // fewer than kMinNoiseSamples of them.
  double HeightNoiseBeside(const internal::PixelBox& box, const std::vector<int>& seg_of) const {
    constexpr int kNoiseRingPx = 10;
    constexpr size_t kMinNoiseSamples = 30;
    constexpr double kLowest_m = -0.03;  // below that a point is not the table (its edge, floor)
    const int W = static_cast<int>(cloud_.width), H = static_cast<int>(cloud_.height);
    const Vector3f nf = n_.cast<float>();
    const float df = static_cast<float>(d_);
    std::vector<float> below;
    for (int v = std::max(0, box.v0 - kNoiseRingPx); v < std::min(H, box.v0 + box.h + kNoiseRingPx);
         ++v) {
      for (int u = std::max(0, box.u0 - kNoiseRingPx);
           u < std::min(W, box.u0 + box.w + kNoiseRingPx); ++u) {
        const size_t k = size_t(v) * W + u;
        if (seg_of[k] >= 0) continue;
        const auto& p = cloud_.points[k];
        if (!Finite(p)) continue;
        const float h = nf.dot(Vector3f(p.x, p.y, p.z)) + df;
        if (h < 0.f && h > kLowest_m) below.push_back(-h);
      }
    }
    if (below.size() < kMinNoiseSamples) return std::numeric_limits<double>::quiet_NaN();
    std::nth_element(below.begin(), below.begin() + below.size() / 2, below.end());
    return below[below.size() / 2] / 0.6745;
  }
  Isometry3 X_FS_ = Isometry3::Identity();
  Isometry3 X_SF_ = Isometry3::Identity();
  Polygon2 hull_S_;
};

void Builder::MakeWork() {
  const size_t n = cloud_.points.size();
  w_.organized = cloud_.organized() && size_t(cloud_.width) * cloud_.height == n;
  const bool voxelize = !w_.organized && o_.voxel_size_m > 0 && !o_.segment_by_labels;
  if (w_.organized) {
    const int st = o_.segment_by_labels ? 1 : o_.organized_stride;
    w_.stride = st;
    w_.W = (cloud_.width + st - 1) / st;
    w_.H = (cloud_.height + st - 1) / st;
    const size_t m = size_t(w_.W) * w_.H;
    w_.q.resize(m);
    w_.valid.assign(m, 0);
    w_.weight.assign(m, st * st);  // input pixels per cell: thresholds stay in input points
    for (int v = 0; v < w_.H; ++v) {
      for (int u = 0; u < w_.W; ++u) {
        // The cell's top-left pixel, or its first valid pixel (row-major) when that one is
        // invalid, so scattered NaNs do not empty cells.
        const CloudPoint* pp = nullptr;
        const auto& tl = cloud_.points[size_t(v) * st * cloud_.width + size_t(u) * st];
        if (Finite(tl)) pp = &tl;
        for (int dv = 0; dv < st && !pp; ++dv) {
          for (int du = 0; du < st && !pp; ++du) {
            const int uu = u * st + du, vv = v * st + dv;
            if (uu >= cloud_.width || vv >= cloud_.height) continue;
            const auto& c = cloud_.points[size_t(vv) * cloud_.width + uu];
            if (Finite(c)) pp = &c;
          }
        }
        const CloudPoint& p =
            pp ? *pp : cloud_.points[size_t(v) * st * cloud_.width + size_t(u) * st];
        const size_t k = size_t(v) * w_.W + u;
        w_.q[k] = Vector3f(p.x, p.y, p.z);
        w_.valid[k] = Finite(p);
        n_work_valid_ += w_.valid[k];
      }
    }
    for (const auto& p : cloud_.points) n_valid_ += Finite(p);
  } else if (!voxelize) {
    w_.W = w_.organized ? cloud_.width : static_cast<int>(n);
    w_.H = w_.organized ? cloud_.height : 1;
    w_.q.resize(n);
    w_.valid.assign(n, 0);
    w_.weight.assign(n, 1);
    for (size_t i = 0; i < n; ++i) {
      const auto& p = cloud_.points[i];
      w_.q[i] = Vector3f(p.x, p.y, p.z);
      w_.valid[i] = Finite(p);
      n_valid_ += w_.valid[i];
    }
    n_work_valid_ = n_valid_;
  } else {
    // Voxel grid: one working point (the centroid) per occupied voxel.
    std::unordered_map<int64_t, int> index;
    w_.voxel_of.assign(n, -1);
    std::vector<Eigen::Vector3d> sum;
    const double inv = 1.0 / o_.voxel_size_m;
    for (size_t i = 0; i < n; ++i) {
      const auto& p = cloud_.points[i];
      if (!Finite(p)) continue;
      ++n_valid_;
      const int64_t ix = static_cast<int64_t>(std::floor(p.x * inv)) & 0x1fffff;
      const int64_t iy = static_cast<int64_t>(std::floor(p.y * inv)) & 0x1fffff;
      const int64_t iz = static_cast<int64_t>(std::floor(p.z * inv)) & 0x1fffff;
      const int64_t key = (ix << 42) | (iy << 21) | iz;
      auto [it, inserted] = index.emplace(key, static_cast<int>(sum.size()));
      if (inserted) {
        sum.emplace_back(Eigen::Vector3d::Zero());
        w_.weight.push_back(0);
      }
      sum[it->second] += Eigen::Vector3d(p.x, p.y, p.z);
      ++w_.weight[it->second];
      w_.voxel_of[i] = it->second;
    }
    w_.q.resize(sum.size());
    for (size_t k = 0; k < sum.size(); ++k) w_.q[k] = (sum[k] / w_.weight[k]).cast<float>();
    w_.valid.assign(sum.size(), 1);
    n_work_valid_ = static_cast<int>(sum.size());
    w_.W = static_cast<int>(sum.size());
    w_.H = 1;
  }
}

Status Builder::FindPlane() {
  std::vector<int> valid_idx;
  valid_idx.reserve(w_.q.size());
  for (size_t k = 0; k < w_.q.size(); ++k) {
    if (w_.valid[k]) valid_idx.push_back(static_cast<int>(k));
  }
  if (valid_idx.size() < 3) return NotFoundError("no support plane: fewer than 3 valid points");
  RandomGenerator rng(o_.seed);
  std::vector<int> sample;
  const int m = std::min<int>(o_.ransac_sample_points, static_cast<int>(valid_idx.size()));
  sample.reserve(m);
  for (int i = 0; i < m; ++i) {
    sample.push_back(valid_idx[rng.UniformInt(0, static_cast<int64_t>(valid_idx.size()) - 1)]);
  }
  const float thr = static_cast<float>(o_.plane_distance_threshold_m);
  const double cos_up = std::cos(o_.max_normal_angle_to_up_deg * kDegToRad);
  int best = -1;
  Vector3f best_n = Vector3f::UnitZ();
  float best_d = 0;
  for (int it = 0; it < o_.ransac_iterations; ++it) {
    const Vector3f& a = w_.q[sample[rng.UniformInt(0, m - 1)]];
    const Vector3f& b = w_.q[sample[rng.UniformInt(0, m - 1)]];
    const Vector3f& c = w_.q[sample[rng.UniformInt(0, m - 1)]];
    Vector3f nn = (b - a).cross(c - a);
    const float len = nn.norm();
    if (len < 1e-6f) continue;
    nn /= len;
    if (o_.up_hint_F && std::abs(nn.cast<double>().dot(o_.up_hint_F->normalized())) < cos_up) {
      continue;
    }
    const float dd = -nn.dot(a);
    int count = 0;
    for (int k : sample) count += std::abs(nn.dot(w_.q[k]) + dd) < thr;
    if (count > best) {
      best = count;
      best_n = nn;
      best_d = dd;
    }
  }
  if (best < 3) {
    return NotFoundError("no support plane found (" + std::to_string(valid_idx.size()) +
                         " valid points" + (o_.up_hint_F ? ", none near the up hint" : "") + ")");
  }
  // Refine on all valid points: least squares over the inliers, twice.
  n_ = best_n.cast<double>();
  d_ = best_d;
  std::vector<int> inl;
  for (int pass = 0; pass < 2; ++pass) {
    inl.clear();
    const Vector3f nf = n_.cast<float>();
    const float df = static_cast<float>(d_);
    for (int k : valid_idx) {
      if (std::abs(nf.dot(w_.q[k]) + df) < thr) inl.push_back(k);
    }
    Vector3 n2;
    double d2;
    if (!FitPlane(w_.q, inl, &n2, &d2)) break;
    if (n2.dot(n_) < 0) {
      n2 = -n2;
      d2 = -d2;
    }
    n_ = n2;
    d_ = d2;
  }
  int n_in = 0;
  int n_all = 0;
  for (int k : inl) n_in += w_.weight[k];
  for (int k : valid_idx) n_all += w_.weight[k];
  if (n_in < o_.min_support_fraction * n_all || inl.size() < 10) {
    std::ostringstream msg;
    msg << "no support plane: the best plane has " << n_in << " of " << n_all << " valid points (< "
        << o_.min_support_fraction * 100 << "%)";
    return NotFoundError(msg.str());
  }
  n_inliers_ = n_in;
  // Orientation: towards the up hint, else towards the viewpoint.
  Vector3 c = Vector3::Zero();
  for (int k : inl) c += w_.q[k].cast<double>();
  c /= static_cast<double>(inl.size());
  const Vector3 toward = o_.up_hint_F ? o_.up_hint_F->normalized() : Vector3(vp_ - c);
  if (n_.dot(toward) < 0) {
    n_ = -n_;
    d_ = -d_;
  }
  // A viewpoint on the support plane is no sensor position (e.g. the default origin for a cloud
  // already in a table frame): then F's z (or the up hint) orients the normal, and a viewer
  // 1 m above the support's centre stands in for the sensor.
  if (std::abs(n_.dot(vp_) + d_) < 0.02) {
    const Vector3 up = o_.up_hint_F ? o_.up_hint_F->normalized() : Vector3::UnitZ();
    if (n_.dot(up) < 0) {
      n_ = -n_;
      d_ = -d_;
    }
    vp_ = c + n_;
  }
  // Support frame S.
  Vector3 origin, x_axis;
  if (std::abs(n_.z()) >= std::cos(30.0 * kDegToRad) && n_.z() > 0) {
    origin = -d_ * n_;  // projection of F's origin
    x_axis = Vector3::UnitX() - n_.x() * n_;
  } else {
    origin = c - (n_.dot(c) + d_) * n_;
    x_axis = (c - vp_).cross(n_);
    if (x_axis.norm() < 1e-9) x_axis = n_.unitOrthogonal();
  }
  x_axis.normalize();
  const Vector3 y_axis = n_.cross(x_axis);
  X_FS_.setIdentity();
  X_FS_.linear().col(0) = x_axis;
  X_FS_.linear().col(1) = y_axis;
  X_FS_.linear().col(2) = n_;
  X_FS_.translation() = origin;
  X_SF_ = X_FS_.inverse();
  // Heights and the support hull (from a subsample of the inliers).
  w_.h.assign(w_.q.size(), std::numeric_limits<float>::quiet_NaN());
  const Vector3f nf = n_.cast<float>();
  const float df = static_cast<float>(d_);
  for (int k : valid_idx) w_.h[k] = nf.dot(w_.q[k]) + df;
  std::vector<Vector2> hp;
  hp.reserve(inl.size());
  for (int k : inl) hp.push_back(ToS2(w_.q[k]));
  hull_S_ = internal::ConvexHullBinned(hp, 0.002);
  return Status::Ok();
}

void Builder::ComputeNormals(const std::vector<uint8_t>& need) {
  w_.normal.assign(w_.q.size(), Vector3f::Zero());
  const Vector3f vp = vp_.cast<float>();
  if (w_.organized) {
    const int W = w_.W, H = w_.H;
    for (int v = 0; v < H; ++v) {
      for (int u = 0; u < W; ++u) {
        const int k = v * W + u;
        if (!need[k]) continue;
        for (int r = o_.normal_radius_px; r >= 1; r /= 2) {
          if (u - r < 0 || u + r >= W || v - r < 0 || v + r >= H) continue;
          const int l = k - r, rr = k + r, t = k - r * W, b = k + r * W;
          if (!w_.valid[l] || !w_.valid[rr] || !w_.valid[t] || !w_.valid[b]) continue;
          Vector3f nn = (w_.q[rr] - w_.q[l]).cross(w_.q[b] - w_.q[t]);
          const float len = nn.norm();
          if (len < 1e-12f) continue;
          nn /= len;
          if (nn.dot(vp - w_.q[k]) < 0) nn = -nn;
          w_.normal[k] = nn;
          break;
        }
      }
    }
  } else {
    for (size_t k = 0; k < w_.q.size(); ++k) {
      if (!need[k] || w_.nbrs[k].size() < 3) continue;
      Eigen::Vector3f c = w_.q[k];
      for (int j : w_.nbrs[k]) c += w_.q[j];
      c /= static_cast<float>(w_.nbrs[k].size() + 1);
      Eigen::Matrix3f cov = (w_.q[k] - c) * (w_.q[k] - c).transpose();
      for (int j : w_.nbrs[k]) cov += (w_.q[j] - c) * (w_.q[j] - c).transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> es(cov);
      Vector3f nn = es.eigenvectors().col(0).normalized();
      if (nn.dot(vp - w_.q[k]) < 0) nn = -nn;
      w_.normal[k] = nn;
    }
  }
}

void Builder::MarkCreases(const std::vector<uint8_t>& cand) {
  w_.crease.assign(w_.q.size(), 0);
  if (!w_.organized || o_.concave_angle_deg <= 0) return;
  const int W = w_.W, H = w_.H;
  const int k0 = std::max(1, o_.normal_radius_px);
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const int k = v * W + u;
      if (!cand[k]) continue;
      bool c = false;
      if (u - k0 >= 0 && u + k0 < W) {
        const int a = k - k0, b = k + k0;
        c = w_.valid[a] && w_.valid[b] && ConcaveEdge(a, b);
      }
      if (!c && v - k0 >= 0 && v + k0 < H) {
        const int a = k - k0 * W, b = k + k0 * W;
        c = w_.valid[a] && w_.valid[b] && ConcaveEdge(a, b);
      }
      w_.crease[k] = c;
    }
  }
}

std::vector<std::vector<int>> Builder::Segment(const std::vector<uint8_t>& cand,
                                               const std::vector<uint8_t>& grow) {
  const size_t n = w_.q.size();
  UnionFind uf(n);
  for (size_t k = 0; k < n; ++k) {
    if (!cand[k] || w_.crease[k]) continue;
    const int ki = static_cast<int>(k);
    ForNeighbours(ki, [&](int j) {
      if (j > ki && cand[j] && !w_.crease[j] && Close(ki, j) &&
          (w_.organized || !ConcaveEdge(ki, j))) {
        uf.Unite(ki, j);
      }
    });
  }
  // Component weights; small components are dissolved and re-grown into their neighbours.
  std::vector<int> comp_weight(n, 0);
  for (size_t k = 0; k < n; ++k) {
    if (cand[k] && !w_.crease[k]) comp_weight[uf.Find(static_cast<int>(k))] += w_.weight[k];
  }
  std::vector<int> label(n, kUnassigned);
  std::deque<int> queue;
  for (size_t k = 0; k < n; ++k) {
    if (!cand[k] || w_.crease[k]) continue;
    const int r = uf.Find(static_cast<int>(k));
    if (comp_weight[r] >= o_.min_object_points) {
      label[k] = r;
      queue.push_back(static_cast<int>(k));
    }
  }
  // Multi-source growth into creases, small fragments and low object points (breadth first).
  while (!queue.empty()) {
    const int k = queue.front();
    queue.pop_front();
    ForNeighbours(k, [&](int j) {
      if (label[j] == kUnassigned && (cand[j] || grow[j]) && Close(k, j)) {
        label[j] = label[k];
        queue.push_back(j);
      }
    });
  }
  std::unordered_map<int, int> seg_of;
  std::vector<std::vector<int>> segs;
  for (size_t k = 0; k < n; ++k) {
    if (label[k] == kUnassigned) continue;
    auto [it, ins] = seg_of.emplace(label[k], static_cast<int>(segs.size()));
    if (ins) segs.emplace_back();
    segs[it->second].push_back(static_cast<int>(k));
  }
  return segs;
}

std::vector<std::vector<int>> Builder::SegmentByLabels(const std::vector<uint8_t>& support) {
  std::unordered_map<uint32_t, std::vector<int>> by_label;
  int n_support = 0, n_support_unlabelled = 0;
  for (size_t k = 0; k < w_.q.size(); ++k) {
    if (!w_.valid[k]) continue;
    const uint32_t l = cloud_.points[k].label;
    n_support += support[k];
    if (l == 0) {
      n_support_unlabelled += support[k];
    } else {
      by_label[l].push_back(static_cast<int>(k));
    }
  }
  std::vector<uint32_t> labels;
  for (const auto& [l, v] : by_label) labels.push_back(l);
  std::sort(labels.begin(), labels.end());
  // The support's labels (see BuilderOptions::support_labels).
  std::set<uint32_t> support_labels(o_.support_labels.begin(), o_.support_labels.end());
  if (o_.support_labels.empty() && n_support_unlabelled * 2 < n_support) {
    for (uint32_t l : labels) {
      const auto& v = by_label[l];
      int on_support = 0;
      for (int k : v) on_support += support[k];
      if (on_support * 2 > static_cast<int>(v.size())) support_labels.insert(l);
    }
  }
  std::vector<std::vector<int>> segs;
  for (uint32_t l : labels) {
    const auto& v = by_label[l];
    if (support_labels.count(l) != 0) continue;
    if (static_cast<int>(v.size()) < std::min(o_.min_object_points, 20)) continue;
    segs.push_back(v);
  }
  return segs;
}

std::vector<std::vector<int>> Builder::Components(const std::vector<int>& members) {
  std::unordered_map<int, int> local;
  for (size_t i = 0; i < members.size(); ++i) local.emplace(members[i], static_cast<int>(i));
  UnionFind uf(members.size());
  for (size_t i = 0; i < members.size(); ++i) {
    ForNeighbours(members[i], [&](int j) {
      auto it = local.find(j);
      if (it != local.end() && Close(members[i], j)) uf.Unite(static_cast<int>(i), it->second);
    });
  }
  std::unordered_map<int, int> comp;
  std::vector<std::vector<int>> out;
  for (size_t i = 0; i < members.size(); ++i) {
    auto [it, ins] = comp.emplace(uf.Find(static_cast<int>(i)), static_cast<int>(out.size()));
    if (ins) out.emplace_back();
    out[it->second].push_back(members[i]);
  }
  return out;
}

// Splits a segment at a horizontal surface when some part rests on it (stacked objects). A part
// qualifies when it lies above the surface level, its lowest points are at that level, and the
// surface is not enclosed by the part's footprint (a mug's inside bottom is; a lower box's
// visible top is not).
bool Builder::TrySplit(const std::vector<int>& seg, std::vector<std::vector<int>>* parts) {
  if (o_.min_stack_surface_height_m < 0) return false;
  const float cos_h = std::cos(o_.horizontal_surface_angle_deg * kDegToRad);
  const Vector3f nf = n_.cast<float>();
  constexpr float kBin = 0.005f;
  std::map<int, int> hist;
  for (int k : seg) {
    if (w_.h[k] < o_.min_stack_surface_height_m) continue;
    if (w_.normal[k].dot(nf) > cos_h) {
      hist[static_cast<int>(std::floor(w_.h[k] / kBin))] += w_.weight[k];
    }
  }
  int seg_weight = 0;
  for (int k : seg) seg_weight += w_.weight[k];
  for (const auto& [bin, count] : hist) {
    // Points within +-1 bin of this level.
    int level_count = 0;
    for (int b = bin - 1; b <= bin + 1; ++b) {
      auto it = hist.find(b);
      if (it != hist.end()) level_count += it->second;
    }
    if (level_count < o_.min_stack_surface_points) continue;
    // Use the local peak only.
    auto prev = hist.find(bin - 1), next = hist.find(bin + 1);
    if ((prev != hist.end() && prev->second > count) ||
        (next != hist.end() && next->second >= count)) {
      continue;
    }
    const float level = (bin + 0.5f) * kBin;
    std::vector<int> upper, lower, patch;
    for (int k : seg) {
      if (w_.h[k] > level + 0.015f) {
        upper.push_back(k);
      } else {
        lower.push_back(k);
        if (std::abs(w_.h[k] - level) < 0.01f && w_.normal[k].dot(nf) > cos_h) patch.push_back(k);
      }
    }
    int lw = 0;
    for (int k : lower) lw += w_.weight[k];
    if (lw < o_.min_object_points) continue;
    bool split = false;
    std::vector<std::vector<int>> ups = Components(upper);
    std::vector<int> keep_lower = lower;
    std::vector<std::vector<int>> new_parts;
    for (auto& up : ups) {
      int uw = 0;
      for (int k : up) uw += w_.weight[k];
      if (uw < o_.min_object_points) {
        keep_lower.insert(keep_lower.end(), up.begin(), up.end());
        continue;
      }
      std::vector<float> hs;
      std::vector<Vector2> xy;
      for (int k : up) {
        hs.push_back(w_.h[k]);
        xy.push_back(ToS2(w_.q[k]));
      }
      std::nth_element(hs.begin(), hs.begin() + hs.size() / 20, hs.end());
      const float bottom = hs[hs.size() / 20];
      const Polygon2 hull = internal::ConvexHullBinned(xy, 0.002);
      int enclosed = 0;
      for (int k : patch) enclosed += hull.size() >= 3 && PolygonContains(hull, ToS2(w_.q[k]));
      // The part's lowest band must be mostly non-horizontal (the sides of an object standing on
      // the surface), not a continuation of the surface (a sloped or curved top).
      int band = 0, band_flat = 0;
      for (int k : up) {
        if (w_.h[k] < level + 0.035f && w_.normal[k].squaredNorm() > 0.5f) {
          ++band;
          band_flat += w_.normal[k].dot(nf) > std::cos(30.0 * kDegToRad);
        }
      }
      const bool rests = bottom < level + 0.035f && band > 0 && band_flat * 10 < band * 3;
      const bool open = enclosed * 2 < static_cast<int>(patch.size());
      if (rests && open) {
        new_parts.push_back(up);
        split = true;
      } else {
        keep_lower.insert(keep_lower.end(), up.begin(), up.end());
      }
    }
    if (!split) continue;
    parts->push_back(keep_lower);
    for (auto& p : new_parts) parts->push_back(std::move(p));
    (void)seg_weight;
    return true;
  }
  return false;
}

// Small segments (handles cut off at a crease, sensor veils at depth edges) join the nearest
// larger segment when it is within fragment_merge_distance_m, else stay as they are.
void Builder::MergeFragments(std::vector<std::vector<int>>* segments) {
  auto& segs = *segments;
  const size_t n = segs.size();
  std::vector<int> weight(n, 0);
  std::vector<Eigen::AlignedBox3f> box(n);
  for (size_t i = 0; i < n; ++i) {
    for (int k : segs[i]) {
      weight[i] += w_.weight[k];
      box[i].extend(w_.q[k]);
    }
  }
  const float r = static_cast<float>(o_.fragment_merge_distance_m);
  std::vector<int> target(n, -1);
  for (size_t i = 0; i < n; ++i) {
    if (weight[i] >= o_.fragment_max_points) continue;
    float best = r * r;
    for (size_t j = 0; j < n; ++j) {
      if (j == i || weight[j] < o_.fragment_max_points) continue;
      if (box[i].exteriorDistance(box[j]) > r) continue;
      for (int a : segs[i]) {
        for (int b : segs[j]) {
          const float d2 = (w_.q[a] - w_.q[b]).squaredNorm();
          if (d2 < best) {
            best = d2;
            target[i] = static_cast<int>(j);
          }
        }
      }
    }
  }
  std::vector<std::vector<int>> out;
  for (size_t i = 0; i < n; ++i) {
    if (target[i] >= 0) {
      segs[target[i]].insert(segs[target[i]].end(), segs[i].begin(), segs[i].end());
      segs[i].clear();
    }
  }
  for (auto& sg : segs) {
    if (!sg.empty()) out.push_back(std::move(sg));
  }
  segs = std::move(out);
}

void Builder::SplitStacks(std::vector<std::vector<int>>* segments) {
  std::vector<std::vector<int>> todo = std::move(*segments), done;
  int guard = 0;
  while (!todo.empty()) {
    std::vector<int> s = std::move(todo.back());
    todo.pop_back();
    std::vector<std::vector<int>> parts;
    if (++guard < 200 && TrySplit(s, &parts)) {
      // The lower part is final at this level; parts above may be stacks themselves.
      done.push_back(std::move(parts[0]));
      for (size_t i = 1; i < parts.size(); ++i) todo.push_back(std::move(parts[i]));
    } else {
      done.push_back(std::move(s));
    }
  }
  *segments = std::move(done);
}

Result<SceneGraph> Builder::Run(BuildSummary* summary) {
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = ThreadCpuMs();
  double cpu_mark = cpu0;
  BuildSummary local;
  BuildSummary& s = summary ? *summary : local;
  s = BuildSummary{};
  s.n_points = static_cast<int>(cloud_.points.size());
  // Adds the CPU time since the last mark to `step`.
  const auto lap = [&](double* step) {
    const double now = ThreadCpuMs();
    *step += now - cpu_mark;
    cpu_mark = now;
  };
  auto finish = [&](Status st) -> Status {
    s.time_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    s.cpu_ms = ThreadCpuMs() - cpu0;
    s.message = st.ok() ? "ok" : st.message();
    return st;
  };
  if (cloud_.points.empty()) return finish(InvalidArgumentError("the point cloud is empty"));
  if (cloud_.organized() && size_t(cloud_.width) * cloud_.height != cloud_.points.size()) {
    return finish(InvalidArgumentError("organized cloud: width x height != number of points"));
  }
  MakeWork();
  s.n_valid = n_valid_;
  if (n_valid_ == 0) {
    return finish(InvalidArgumentError("the point cloud has no valid (finite) point"));
  }
  const double median = MedianRange(cloud_);
  if (median > 20.0) {
    std::ostringstream m;
    m << "the cloud looks like millimetres (median range " << median
      << "): load it with units mm (--units mm) or scale it to metres";
    return finish(InvalidArgumentError(m.str()));
  }
  if (!w_.organized && !o_.segment_by_labels) {
    w_.nbrs = internal::RadiusNeighbours(w_.q, 2.0 * std::max(o_.voxel_size_m, 0.004), 24);
  }
  lap(&s.steps.work_ms);
  if (Status st = FindPlane(); !st.ok()) return finish(st);
  lap(&s.steps.plane_ms);

  const size_t n = w_.q.size();
  const float thr = static_cast<float>(o_.plane_distance_threshold_m);
  std::vector<uint8_t> support(n, 0), cand(n, 0), low(n, 0);
  const Vector3f nf = n_.cast<float>();
  for (size_t k = 0; k < n; ++k) {
    if (!w_.valid[k]) continue;
    const float hk = w_.h[k];
    support[k] = std::abs(hk) < thr;
    if (hk > o_.min_object_height_m && hk < o_.max_object_height_m) {
      cand[k] = 1;
    } else if (hk > 0.3f * thr && hk <= o_.min_object_height_m) {
      low[k] = 1;
    }
  }
  // Over the support only.
  if (hull_S_.size() >= 3) {
    for (size_t k = 0; k < n; ++k) {
      if ((cand[k] || low[k]) &&
          !internal::InsideConvexGrown(hull_S_, ToS2(w_.q[k]), o_.support_hull_margin_m)) {
        cand[k] = low[k] = 0;
      }
    }
  }
  std::vector<uint8_t> need(n);
  for (size_t k = 0; k < n; ++k) need[k] = cand[k] || low[k];
  ComputeNormals(need);
  // Low points belong to objects only on non-horizontal surfaces (object sides near the table).
  for (size_t k = 0; k < n; ++k) {
    if (low[k] && std::abs(w_.normal[k].dot(nf)) > std::cos(45.0 * kDegToRad)) low[k] = 0;
  }
  lap(&s.steps.normals_ms);

  std::vector<std::vector<int>> segs;
  if (o_.segment_by_labels) {
    segs = SegmentByLabels(support);
  } else {
    MarkCreases(cand);
    segs = Segment(cand, low);
    MergeFragments(&segs);
    SplitStacks(&segs);
  }
  lap(&s.steps.segment_ms);

  // Objects.
  SceneGraph g;
  g.frame = cloud_.frame;
  g.support.normal = n_;
  g.support.offset = d_;
  g.support.X_FS = X_FS_;
  g.support.hull_S = hull_S_;
  // Original point lists per segment.
  std::vector<int> seg_of_work(n, -1);
  for (size_t si = 0; si < segs.size(); ++si) {
    for (int k : segs[si]) seg_of_work[k] = static_cast<int>(si);
  }
  std::vector<std::vector<int>> orig(segs.size());
  const size_t n_orig = cloud_.points.size();
  std::vector<int> orig_seg(n_orig, -3);  // -3 unset
  n_inliers_ = 0;
  const int st = w_.stride;
  for (size_t i = 0; i < n_orig; ++i) {
    const auto& pt = cloud_.points[i];
    if (!Finite(pt)) continue;
    const Vector3f pf(pt.x, pt.y, pt.z);
    int si = -1;
    if (w_.organized) {
      // The segment of this pixel's working cell, or of a neighbouring cell, when close.
      const int u = static_cast<int>(i % cloud_.width), v = static_cast<int>(i / cloud_.width);
      const int cu = u / st, cv = v / st;
      for (int dv = 0; dv <= (st > 1 ? 1 : 0) && si < 0; ++dv) {
        for (int du = 0; du <= (st > 1 ? 1 : 0) && si < 0; ++du) {
          if (cu + du >= w_.W || cv + dv >= w_.H) continue;
          const int k = (cv + dv) * w_.W + cu + du;
          if (w_.valid[k] && seg_of_work[k] >= 0 && (st == 1 || CloseTo(pf, k))) {
            si = seg_of_work[k];
          }
        }
      }
    } else {
      const int k = w_.voxel_of.empty() ? static_cast<int>(i) : w_.voxel_of[i];
      if (k >= 0 && w_.valid[k]) si = seg_of_work[k];
    }
    if (si >= 0) {
      orig[si].push_back(static_cast<int>(i));
      orig_seg[i] = si;
    } else if (std::abs(nf.dot(pf) + static_cast<float>(d_)) < thr) {
      orig_seg[i] = -1;
      ++n_inliers_;
    }
  }
  g.support.n_inliers = n_inliers_;
  s.n_support_inliers = n_inliers_;
  std::vector<int> obj_id_of_seg(segs.size(), -2);
  // Footprints from points filtered along their rays within each object (organized clouds
  // seen from a real viewpoint): depth noise moves points along their rays, and a hull of
  // thousands of them grows by about three sigma per side.
  const bool filter_depth = w_.organized && o_.footprint_depth_filter_px > 0 &&
                            std::abs(n_.dot(o_.viewpoint_F) + d_) >= 0.02;
  // Per segment (organized clouds): its points' ranges, their filtered positions in S (for the
  // silhouettes) and the box locating its pixels.
  std::vector<Vector3> filtered_S;
  std::vector<double> ranges;
  internal::PixelBox box;
  // Each point moves along its ray from the viewpoint to the range, at its pixel, of the plane
  // fitted (least squares, range linear in the pixel offsets) to the ranges of its segment's
  // points within footprint_depth_filter_px pixels. Not a median range: on a face seen at a slant
  // the range varies across the window, and at the segment's border (the foot of a side face)
  // the window is one-sided, so a median would move the border points by millimetres even
  // without noise.
  internal::SegmentRangePlaneFit range_fit(cloud_.width, cloud_.height,
                                           o_.footprint_depth_filter_px);
  for (size_t si = 0; si < segs.size(); ++si) {
    const auto& pts = orig[si];
    if (static_cast<int>(pts.size()) < (o_.segment_by_labels ? 1 : o_.min_object_points)) continue;
    if (w_.organized) {
      ranges.resize(pts.size());
      for (size_t j = 0; j < pts.size(); ++j) {
        const auto& p = cloud_.points[size_t(pts[j])];
        ranges[j] = (Vector3(p.x, p.y, p.z) - o_.viewpoint_F).norm();
      }
      filtered_S.resize(pts.size());
      box.Set(cloud_.width, pts);
      if (filter_depth) range_fit.SetSegment(pts, ranges);
    }
    SceneObject obj;
    obj.id = static_cast<int>(g.objects.size());
    Vector3 c = Vector3::Zero(), rgb = Vector3::Zero();
    Vector3 lo = Vector3::Constant(1e300), hi = Vector3::Constant(-1e300);
    std::vector<Vector2> xy;
    std::vector<float> hs;
    std::unordered_map<uint32_t, int> votes;
    xy.reserve(pts.size());
    hs.reserve(pts.size());
    for (size_t j = 0; j < pts.size(); ++j) {
      const int i = pts[j];
      const auto& p = cloud_.points[i];
      const Vector3 q(p.x, p.y, p.z);
      c += q;
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
      rgb += Vector3(p.r, p.g, p.b);
      const Vector3 qs = X_SF_ * q;
      Vector3 qf = qs;
      if (filter_depth && ranges[j] > 0.0) {
        const double fitted = range_fit.FittedRange(static_cast<int>(j));
        if (std::isfinite(fitted)) {
          qf = X_SF_ * (o_.viewpoint_F + (q - o_.viewpoint_F) * (fitted / ranges[j]));
        }
      }
      xy.emplace_back(qf.x(), qf.y());
      if (w_.organized) filtered_S[j] = qf;
      hs.push_back(static_cast<float>(qs.z()));
      if (p.label != 0) ++votes[p.label];
    }
    const double cnt = static_cast<double>(pts.size());
    obj.centroid_F = c / cnt;
    obj.bbox_min_F = lo;
    obj.bbox_max_F = hi;
    obj.mean_rgb = rgb / cnt;
    obj.n_points = static_cast<int>(pts.size());
    SetFootprint(obj, internal::ConvexHullBinned(xy, 0.001),
                 w_.organized ? SilhouettePoints(pts, static_cast<int>(si), orig_seg, filtered_S,
                                                 ranges, box)
                              : std::vector<Vector2>{});
    // Robust bottom and top: the 2nd and 99th percentiles of the heights; the top less the
    // noise's share of that percentile where the table beside the object shows the noise.
    std::nth_element(hs.begin(), hs.begin() + hs.size() / 50, hs.end());
    obj.bottom_m = std::max(0.0, static_cast<double>(hs[hs.size() / 50]));
    const size_t top_i = hs.size() - 1 - hs.size() / 100;
    std::nth_element(hs.begin(), hs.begin() + top_i, hs.end());
    obj.height_m = hs[top_i];
    if (w_.organized && o_.top_noise_sigmas > 0) {
      const double sigma = HeightNoiseBeside(box, orig_seg);
      if (std::isfinite(sigma)) {
        std::nth_element(hs.begin(), hs.begin() + hs.size() / 2, hs.end());
        obj.height_m = std::max(static_cast<double>(hs[hs.size() / 2]),
                                obj.height_m - o_.top_noise_sigmas * sigma);
      }
    }
    int best_votes = 0;
    for (const auto& [l, v] : votes) {
      if (v > best_votes || (v == best_votes && l < obj.label)) {
        best_votes = v;
        obj.label = l;
      }
    }
    if (auto it = o_.label_categories.find(obj.label); it != o_.label_categories.end()) {
      obj.category = it->second;
    }
    obj_id_of_seg[si] = obj.id;
    g.objects.push_back(std::move(obj));
  }
  lap(&s.steps.objects_ms);
  // Stacking: an object whose bottom is at another's top, over its footprint.
  for (auto& a : g.objects) {
    if (a.bottom_m < std::max(0.0, o_.min_stack_surface_height_m) ||
        o_.min_stack_surface_height_m < 0) {
      continue;
    }
    double best = 1e300;
    const Vector2 ca = PolygonCentroid(
        a.footprint_S.size() >= 3 ? a.footprint_S : Polygon2{a.footprint_pose_S.p()});
    for (const auto& b : g.objects) {
      if (b.id == a.id || b.height_m > a.bottom_m + 0.03) continue;
      const double gap = std::abs(a.bottom_m - b.height_m);
      if (gap > 0.035 || b.footprint_S.size() < 3) continue;
      if (SignedDistanceToPolygon(b.footprint_S, ca) > 0.03) continue;
      if (gap < best) {
        best = gap;
        a.on = b.id;
      }
    }
  }
  // Relations.
  Vector3 view_c = X_FS_.translation();
  Vector3 right = (view_c - vp_).cross(n_);
  if (right.norm() < 1e-9) right = X_FS_.linear().col(0);
  right.normalize();
  const Vector3 fwd = n_.cross(right);  // away from the viewer
  for (const auto& a : g.objects) {
    if (a.on) {
      g.relations.push_back({a.id, "on", *a.on, 0.0});
      g.relations.push_back({*a.on, "supports", a.id, 0.0});
    } else {
      g.relations.push_back({a.id, "on", -1, 0.0});
    }
  }
  for (const auto& a : g.objects) {
    for (const auto& b : g.objects) {
      if (a.id == b.id) continue;
      const Vector3 dab = a.centroid_F - b.centroid_F;
      const double dx = dab.dot(right), dy = dab.dot(fwd);
      if (dx < -o_.direction_margin_m) g.relations.push_back({a.id, "left_of", b.id, 0.0});
      if (dx > o_.direction_margin_m) g.relations.push_back({a.id, "right_of", b.id, 0.0});
      if (dy < -o_.direction_margin_m) g.relations.push_back({a.id, "in_front_of", b.id, 0.0});
      if (dy > o_.direction_margin_m) g.relations.push_back({a.id, "behind", b.id, 0.0});
      // Near: footprint edge distance.
      double gap = 1e300;
      if (a.footprint_S.size() >= 3 && b.footprint_S.size() >= 3) {
        for (const auto& v : a.footprint_S)
          gap = std::min(gap, SignedDistanceToPolygon(b.footprint_S, v));
        for (const auto& v : b.footprint_S)
          gap = std::min(gap, SignedDistanceToPolygon(a.footprint_S, v));
      }
      if (gap < o_.near_distance_m) {
        const double dist = (a.footprint_pose_S.p() - b.footprint_pose_S.p()).norm();
        g.relations.push_back({a.id, "near", b.id, dist});
      }
    }
  }
  // Point assignment.
  if (w_.organized || o_.assign_points_unorganized) {
    g.width = w_.organized ? cloud_.width : static_cast<int>(n_orig);
    g.height = w_.organized ? cloud_.height : 1;
    g.point_object.assign(n_orig, -2);
    for (size_t i = 0; i < n_orig; ++i) {
      if (orig_seg[i] >= 0) {
        g.point_object[i] = obj_id_of_seg[orig_seg[i]];
      } else if (orig_seg[i] == -1) {
        g.point_object[i] = -1;
      }
    }
  }
  s.n_objects = static_cast<int>(g.objects.size());
  lap(&s.steps.relations_ms);
  SPATIALCOT_RETURN_IF_ERROR(finish(Status::Ok()));
  return g;
}

}  // namespace

void BuilderOptions::Validate() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("BuilderOptions: ") + what);
  };
  require(plane_distance_threshold_m > 0, "plane_distance_threshold_m must be > 0");
  require(ransac_iterations > 0, "ransac_iterations must be > 0");
  require(ransac_sample_points >= 3, "ransac_sample_points must be >= 3");
  require(min_support_fraction >= 0 && min_support_fraction <= 1,
          "min_support_fraction must be in [0, 1]");
  require(max_normal_angle_to_up_deg > 0 && max_normal_angle_to_up_deg <= 90,
          "max_normal_angle_to_up_deg must be in (0, 90]");
  require(min_object_height_m >= 0 && max_object_height_m > min_object_height_m,
          "need 0 <= min_object_height_m < max_object_height_m");
  require(support_hull_margin_m >= 0, "support_hull_margin_m must be >= 0");
  require(cluster_distance_m > 0 && cluster_distance_per_m >= 0,
          "cluster_distance_m must be > 0 and cluster_distance_per_m >= 0");
  require(concave_angle_deg < 180, "concave_angle_deg must be < 180");
  require(normal_radius_px >= 1, "normal_radius_px must be >= 1");
  require(organized_stride >= 1 && organized_stride <= 8, "organized_stride must be in [1, 8]");
  require(voxel_size_m >= 0, "voxel_size_m must be >= 0");
  require(min_object_points >= 1, "min_object_points must be >= 1");
  require(min_stack_surface_points >= 1, "min_stack_surface_points must be >= 1");
  require(horizontal_surface_angle_deg > 0 && horizontal_surface_angle_deg < 90,
          "horizontal_surface_angle_deg must be in (0, 90)");
  require(viewpoint_F.allFinite(), "viewpoint_F must be finite");
  require(std::isfinite(top_noise_sigmas) && top_noise_sigmas >= 0,
          "top_noise_sigmas must be finite and >= 0");
  require(footprint_depth_filter_px >= 0 && footprint_depth_filter_px <= 10,
          "footprint_depth_filter_px must be in [0, 10]");
  require(!up_hint_F || (up_hint_F->allFinite() && up_hint_F->norm() > 1e-9),
          "up_hint_F must be a finite non-zero vector");
  require(near_distance_m >= 0 && direction_margin_m >= 0,
          "near_distance_m and direction_margin_m must be >= 0");
}

std::string BuildSummary::BriefReport() const {
  std::ostringstream os;
  os << "scene graph: " << n_objects << " objects, support " << n_support_inliers << " inliers, "
     << n_valid << "/" << n_points << " valid points, " << time_ms << " ms";
  if (!message.empty() && message != "ok") os << " (" << message << ")";
  return os.str();
}

Result<SceneGraph> BuildSceneGraph(const PointCloud& cloud, const BuilderOptions& options,
                                   BuildSummary* summary) {
  options.Validate();
  Builder b(cloud, options);
  return b.Run(summary);
}

}  // namespace spatialcot::scenegraph
