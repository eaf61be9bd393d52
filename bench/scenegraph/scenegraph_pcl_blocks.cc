// PCL's building blocks against the builder's own steps on the real scans (issue 18): the same
// input, the same scoring, CPU time of the calling thread, medians over --repeat runs.
//   scenegraph_pcl_blocks [--repeat N] CLOUD...
// One JSON line per cloud and block:
//  - plane: own (BuildSceneGraph's support; its plane step time) vs PCL SACSegmentation (RANSAC,
//    1 cm, 300 iterations, on the same every-2nd-pixel points) vs OrganizedMultiPlaneSegmentation
//    with IntegralImageNormalEstimation (the largest plane). Inliers: valid input points within
//    1 cm of the plane; agreement = IoU with the own inliers; normal angle to the own normal; on
//    mOSD clouds precision/recall of the inliers against the table's labels (1..9).
//  - clusters: the same support removal for all (points 1.2 cm - 1 m above the own plane, over
//    its hull grown by 3 cm), then own (the whole build's objects; normals + segmentation time)
//    vs PCL EuclideanClusterExtraction and OrganizedConnectedComponentSegmentation with a
//    EuclideanClusterComparator (clusters of >= 300 points), scored with ScoreAgainstLabels.
//  - hull: each own object's points in S: own ConvexHullBinned (1 mm rows) vs pcl::ConvexHull
//    (qhull, 2-D), area and vertices against the exact hull (core ConvexHull).
#include <pcl/ModelCoefficients.h>
#include <pcl/features/integral_image_normal.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/euclidean_cluster_comparator.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/organized_connected_component_segmentation.h>
#include <pcl/segmentation/organized_multi_plane_segmentation.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <pcl/surface/convex_hull.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "../../scenegraph/src/internal.h"
#include "spatialcot/core/io.h"
#include "spatialcot/scenegraph/scenegraph.h"

namespace {

namespace sg = spatialcot::scenegraph;
using spatialcot::Json;
using spatialcot::PointCloud;
using spatialcot::Vector2;
using spatialcot::Vector3;

double CpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * double(ts.tv_sec) + 1e-6 * double(ts.tv_nsec);
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// Runs f `repeat` times; the median CPU ms.
double TimeIt(int repeat, const std::function<void()>& f) {
  std::vector<double> t;
  for (int r = 0; r < repeat; ++r) {
    const double c0 = CpuMs();
    f();
    t.push_back(CpuMs() - c0);
  }
  return Median(t);
}

bool Finite(const spatialcot::CloudPoint& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

// Plane n . p + d = 0 scored against the own plane's inliers and (mOSD) the table labels.
Json ScorePlane(const PointCloud& cloud, Vector3 n, double d, const Vector3& n_own, double d_own) {
  if (n.dot(n_own) < 0) {
    n = -n;
    d = -d;
  }
  size_t both = 0, mine = 0, own = 0, table = 0, mine_table = 0;
  for (const auto& p : cloud.points) {
    if (!Finite(p)) continue;
    const Vector3 q(p.x, p.y, p.z);
    const bool a = std::abs(n.dot(q) + d) < 0.01, b = std::abs(n_own.dot(q) + d_own) < 0.01;
    const bool t = p.label >= 1 && p.label <= 9;
    both += a && b;
    mine += a;
    own += b;
    table += t;
    mine_table += a && t;
  }
  Json j{{"normal_angle_deg", std::acos(std::min(1.0, std::abs(n.dot(n_own)))) * 180.0 / M_PI},
         {"inliers", mine},
         {"iou_with_own", double(both) / double(std::max<size_t>(1, mine + own - both))}};
  if (table > 0) {
    j["precision_table"] = double(mine_table) / double(std::max<size_t>(1, mine));
    j["recall_table"] = double(mine_table) / double(table);
  }
  return j;
}

// A graph holding only point_object and objects' centroids, from per-point cluster ids.
spatialcot::SceneGraph GraphOf(const PointCloud& cloud, const std::vector<int>& cluster_of) {
  spatialcot::SceneGraph g;
  g.width = cloud.width;
  g.height = cloud.height;
  g.point_object = cluster_of;
  int n = 0;
  for (int c : cluster_of) n = std::max(n, c + 1);
  std::vector<Vector3> sum(size_t(n), Vector3::Zero());
  std::vector<int> cnt(size_t(n), 0);
  for (size_t i = 0; i < cluster_of.size(); ++i) {
    if (cluster_of[i] < 0) continue;
    const auto& p = cloud.points[i];
    sum[size_t(cluster_of[i])] += Vector3(p.x, p.y, p.z);
    ++cnt[size_t(cluster_of[i])];
  }
  for (int c = 0; c < n; ++c) {
    spatialcot::SceneObject o;
    o.id = c;
    o.n_points = cnt[size_t(c)];
    o.centroid_F = sum[size_t(c)] / std::max(1, cnt[size_t(c)]);
    g.objects.push_back(o);
  }
  return g;
}

Json ScoreClusters(const spatialcot::SceneGraph& g, const PointCloud& cloud) {
  Json j{{"objects", g.objects.size()}};
  auto s = sg::ScoreAgainstLabels(g, cloud);
  if (s.ok()) {
    j["precision"] = s->precision;
    j["recall"] = s->recall;
    j["median_centroid_error_m"] = s->median_centroid_error_m;
    j["mean_iou"] = s->mean_iou;
  }
  return j;
}

void RunCloud(const std::string& path, int repeat) {
  auto loaded = sg::LoadPointCloud(path);
  if (!loaded.ok()) {
    std::cerr << path << ": " << loaded.status() << "\n";
    return;
  }
  const PointCloud cloud = std::move(loaded).value();
  const std::string name = std::filesystem::path(path).filename().string();
  const bool organized = cloud.organized();
  sg::BuilderOptions options;
  options.assign_points_unorganized = true;
  // Own: the whole build, its step times.
  std::vector<sg::BuildSummary> sums;
  spatialcot::Result<spatialcot::SceneGraph> own = spatialcot::InternalError("not run");
  for (int r = 0; r < repeat; ++r) {
    sg::BuildSummary s;
    own = sg::BuildSceneGraph(cloud, options, &s);
    sums.push_back(s);
  }
  if (!own.ok()) {
    std::cout << Json{{"cloud", name}, {"error", own.status().message()}}.dump() << std::endl;
    return;
  }
  const auto step = [&](double sg::BuildStepTimes::*f) {
    std::vector<double> v;
    for (const auto& s : sums) v.push_back(s.steps.*f);
    return Median(v);
  };
  std::vector<double> total;
  for (const auto& s : sums) total.push_back(s.cpu_ms);
  const Vector3 n_own = own->support.normal;
  const double d_own = own->support.offset;

  // PCL clouds: every input point (NaN kept: organized), and every 2nd pixel of every 2nd row.
  pcl::PointCloud<pcl::PointXYZ>::Ptr full(new pcl::PointCloud<pcl::PointXYZ>);
  full->width = cloud.width;
  full->height = cloud.height;
  full->is_dense = false;
  full->resize(cloud.points.size());
  for (size_t i = 0; i < cloud.points.size(); ++i) {
    (*full)[i].x = cloud.points[i].x;
    (*full)[i].y = cloud.points[i].y;
    (*full)[i].z = cloud.points[i].z;
  }
  pcl::PointCloud<pcl::PointXYZ>::Ptr sub(new pcl::PointCloud<pcl::PointXYZ>);
  for (size_t i = 0; i < cloud.points.size(); ++i) {
    const int u = organized ? int(i % cloud.width) : 0, v = organized ? int(i / cloud.width) : 0;
    if (u % 2 == 0 && v % 2 == 0 && Finite(cloud.points[i])) sub->push_back((*full)[i]);
  }

  // --- plane ---
  Json plane{{"cloud", name}, {"block", "plane"}};
  plane["own"] = ScorePlane(cloud, n_own, d_own, n_own, d_own);
  plane["own"]["cpu_ms"] = step(&sg::BuildStepTimes::plane_ms);
  {
    pcl::ModelCoefficients coef;
    pcl::PointIndices inl;
    const double t = TimeIt(repeat, [&] {
      pcl::SACSegmentation<pcl::PointXYZ> seg;
      seg.setOptimizeCoefficients(true);
      seg.setModelType(pcl::SACMODEL_PLANE);
      seg.setMethodType(pcl::SAC_RANSAC);
      seg.setDistanceThreshold(0.01);
      seg.setMaxIterations(300);
      seg.setInputCloud(sub);
      seg.segment(inl, coef);
    });
    if (coef.values.size() == 4) {
      const Vector3 n(coef.values[0], coef.values[1], coef.values[2]);
      plane["pcl_sac"] = ScorePlane(cloud, n / n.norm(), coef.values[3] / n.norm(), n_own, d_own);
    }
    plane["pcl_sac"]["cpu_ms"] = t;
  }
  if (organized) {
    std::vector<pcl::ModelCoefficients> coefs;
    std::vector<pcl::PointIndices> inliers;
    const double t = TimeIt(repeat, [&] {
      pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
      pcl::IntegralImageNormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
      ne.setNormalEstimationMethod(ne.COVARIANCE_MATRIX);
      ne.setMaxDepthChangeFactor(0.02f);
      ne.setNormalSmoothingSize(10.0f);
      ne.setInputCloud(full);
      ne.compute(*normals);
      pcl::OrganizedMultiPlaneSegmentation<pcl::PointXYZ, pcl::Normal, pcl::Label> mps;
      mps.setMinInliers(5000);
      mps.setAngularThreshold(3.0 * M_PI / 180.0);
      mps.setDistanceThreshold(0.02);
      mps.setInputNormals(normals);
      mps.setInputCloud(full);
      coefs.clear();
      inliers.clear();
      mps.segment(coefs, inliers);
    });
    size_t best = 0;
    for (size_t k = 1; k < inliers.size(); ++k) {
      if (inliers[k].indices.size() > inliers[best].indices.size()) best = k;
    }
    if (!coefs.empty() && coefs[best].values.size() == 4) {
      const auto& c = coefs[best].values;
      const Vector3 n(c[0], c[1], c[2]);
      plane["pcl_omps"] = ScorePlane(cloud, n / n.norm(), c[3] / n.norm(), n_own, d_own);
    }
    plane["pcl_omps"]["cpu_ms"] = t;
    plane["pcl_omps"]["planes"] = coefs.size();
  }
  std::cout << plane.dump() << std::endl;

  // --- clusters, after the same support removal ---
  const auto& X_SF = own->support.X_FS.inverse();
  std::vector<uint8_t> cand(cloud.points.size(), 0);
  pcl::IndicesPtr cand_idx(new pcl::Indices);
  for (size_t i = 0; i < cloud.points.size(); ++i) {
    const auto& p = cloud.points[i];
    if (!Finite(p)) continue;
    const Vector3 s = X_SF * Vector3(p.x, p.y, p.z);
    if (s.z() > 0.012 && s.z() < 1.0 &&
        sg::internal::InsideConvexGrown(own->support.hull_S, {s.x(), s.y()}, 0.03)) {
      cand[i] = 1;
      cand_idx->push_back(static_cast<int>(i));
    }
  }
  Json clusters{{"cloud", name}, {"block", "clusters"}};
  clusters["own"] = ScoreClusters(*own, cloud);
  clusters["own"]["cpu_ms"] =
      step(&sg::BuildStepTimes::normals_ms) + step(&sg::BuildStepTimes::segment_ms);
  clusters["own"]["build_cpu_ms"] = Median(total);
  const auto keep_large = [&](const std::vector<pcl::PointIndices>& cl) {
    std::vector<int> of(cloud.points.size(), -2);
    int id = 0;
    for (const auto& c : cl) {
      if (c.indices.size() < 300) continue;
      for (int i : c.indices) of[size_t(i)] = id;
      ++id;
    }
    return of;
  };
  {
    std::vector<pcl::PointIndices> cl;
    const double t = TimeIt(repeat, [&] {
      pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
      tree->setInputCloud(full, cand_idx);
      pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
      ec.setClusterTolerance(0.01);
      ec.setMinClusterSize(300);
      ec.setMaxClusterSize(10000000);
      ec.setSearchMethod(tree);
      ec.setInputCloud(full);
      ec.setIndices(cand_idx);
      cl.clear();
      ec.extract(cl);
    });
    clusters["pcl_euclidean"] = ScoreClusters(GraphOf(cloud, keep_large(cl)), cloud);
    clusters["pcl_euclidean"]["cpu_ms"] = t;
  }
  if (organized) {
    std::vector<pcl::PointIndices> cl;
    const double t = TimeIt(repeat, [&] {
      pcl::PointCloud<pcl::Label>::Ptr labels(new pcl::PointCloud<pcl::Label>);
      labels->width = full->width;
      labels->height = full->height;
      labels->resize(full->size());
      for (size_t i = 0; i < cand.size(); ++i) (*labels)[i].label = cand[i];
      // PCL 1.13's comparator connects two points only when both labels are in this set.
      auto set = std::make_shared<std::set<std::uint32_t>>(std::set<std::uint32_t>{1});
      auto cmp = std::make_shared<pcl::EuclideanClusterComparator<pcl::PointXYZ, pcl::Label>>();
      cmp->setInputCloud(full);
      cmp->setLabels(labels);
      cmp->setExcludeLabels(set);
      cmp->setDistanceThreshold(0.01f, false);
      pcl::PointCloud<pcl::Label> out;
      cl.clear();
      pcl::OrganizedConnectedComponentSegmentation<pcl::PointXYZ, pcl::Label> occs(cmp);
      occs.setInputCloud(full);
      occs.segment(out, cl);
    });
    // Components of excluded points (support, background) are not clusters.
    std::vector<pcl::PointIndices> objects;
    for (auto& c : cl) {
      if (!c.indices.empty() && cand[size_t(c.indices[0])]) objects.push_back(c);
    }
    clusters["pcl_occs"] = ScoreClusters(GraphOf(cloud, keep_large(objects)), cloud);
    clusters["pcl_occs"]["cpu_ms"] = t;
  }
  std::cout << clusters.dump() << std::endl;

  // --- hulls of the own objects' points in S ---
  std::vector<std::vector<Vector2>> sets(own->objects.size());
  for (size_t i = 0; i < cloud.points.size(); ++i) {
    const int id = own->point_object.empty() ? -2 : own->point_object[i];
    if (id < 0) continue;
    const auto& p = cloud.points[i];
    const Vector3 s = X_SF * Vector3(p.x, p.y, p.z);
    sets[size_t(id)].emplace_back(s.x(), s.y());
  }
  double own_t = 0, pcl_t = 0, own_err = 0, pcl_err = 0;
  size_t n_exact = 0, nv_own = 0, nv_pcl = 0;
  for (const auto& xy : sets) {
    if (xy.size() < 3) continue;
    const auto exact = spatialcot::ConvexHull(xy);
    const double a_exact = std::abs(spatialcot::SignedArea(exact));
    spatialcot::Polygon2 mine;
    own_t += TimeIt(repeat, [&] { mine = sg::internal::ConvexHullBinned(xy, 0.001); });
    pcl::PointCloud<pcl::PointXYZ>::Ptr flat(new pcl::PointCloud<pcl::PointXYZ>);
    for (const auto& q : xy) flat->push_back(pcl::PointXYZ(float(q.x()), float(q.y()), 0.f));
    pcl::PointCloud<pcl::PointXYZ> hull;
    pcl_t += TimeIt(repeat, [&] {
      pcl::ConvexHull<pcl::PointXYZ> ch;
      ch.setDimension(2);
      ch.setInputCloud(flat);
      hull.clear();
      ch.reconstruct(hull);
    });
    spatialcot::Polygon2 theirs;  // qhull's 2-D output is the ordered polygon
    for (const auto& q : hull) theirs.emplace_back(q.x, q.y);
    const double area = std::abs(spatialcot::SignedArea(theirs));
    own_err =
        std::max(own_err, std::abs(std::abs(spatialcot::SignedArea(mine)) - a_exact) / a_exact);
    pcl_err = std::max(pcl_err, std::abs(area - a_exact) / a_exact);
    n_exact += exact.size();
    nv_own += mine.size();
    nv_pcl += hull.size();
  }
  Json hull{{"cloud", name}, {"block", "hull"}, {"objects", own->objects.size()}};
  hull["exact_vertices"] = n_exact;
  hull["own"] = {{"cpu_ms", own_t}, {"vertices", nv_own}, {"max_area_error", own_err}};
  hull["pcl_qhull"] = {{"cpu_ms", pcl_t}, {"vertices", nv_pcl}, {"max_area_error", pcl_err}};
  std::cout << hull.dump() << std::endl;
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 5;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) {
      repeat = std::max(1, std::stoi(argv[++i]));
    } else {
      files.push_back(a);
    }
  }
  for (const auto& f : files) RunCloud(f, repeat);
  return 0;
}
