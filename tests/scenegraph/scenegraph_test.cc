// Tests of the scenegraph module: synthetic clouds (seeded) and the real clouds of ../shared/data.
#include "spatialcot/scenegraph/scenegraph.h"

#include <gtest/gtest.h>

#include "../data_files.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>

#include "spatialcot/core/camera.h"
#include "spatialcot/core/io.h"
#include "spatialcot/core/random.h"

namespace spatialcot::scenegraph {
namespace {

namespace fs = std::filesystem;

// ---------- A synthetic tabletop rendered by ray casting (table frame T: z up, top at z = 0) ----

struct Box {
  Vector3 lo, hi;
  uint32_t label;
  uint8_t r, g, b;
};

struct Synthetic {
  PointCloud cloud_C;  // organized, camera frame
  PinholeCamera camera;
  std::vector<Box> boxes;
};

std::optional<double> HitBox(const Ray& ray, const Box& box) {
  double t0 = 0, t1 = 1e9;
  for (int a = 0; a < 3; ++a) {
    const double d = ray.direction[a];
    if (std::abs(d) < 1e-12) {
      if (ray.origin[a] < box.lo[a] || ray.origin[a] > box.hi[a]) return std::nullopt;
      continue;
    }
    double ta = (box.lo[a] - ray.origin[a]) / d, tb = (box.hi[a] - ray.origin[a]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::nullopt;
  }
  return t0;
}

// The boxes on a 1.2 x 0.8 m table top (label `table_label`) seen from the front and above by
// ray casting; depth noise `noise_m` (sigma along the rays).
Synthetic Render(std::vector<Box> boxes, uint64_t seed, int width, int height, uint32_t table_label,
                 double noise_m = 0.002) {
  CameraIntrinsics K;
  K.width_px = width;
  K.height_px = height;
  K.fx_px = K.fy_px = 525.0 * width / 640.0;
  K.cx_px = width / 2.0;
  K.cy_px = height / 2.0;
  Synthetic s{
      PointCloud{}, PinholeCamera::LookAt(K, Vector3(0, -0.9, 0.7), Vector3(0, 0.05, 0)), {}};
  s.boxes = std::move(boxes);
  RandomGenerator rng(seed);
  PointCloud& c = s.cloud_C;
  c.width = width;
  c.height = height;
  c.points.resize(size_t(width) * height);
  const Isometry3 X_CW = s.camera.X_WC().inverse();
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const Ray ray = s.camera.RayThroughPixel(Vector2(u + 0.5, v + 0.5));
      double best = std::numeric_limits<double>::infinity();
      const Box* hit = nullptr;
      for (const auto& b : s.boxes) {
        auto t = HitBox(ray, b);
        if (t && *t < best) {
          best = *t;
          hit = &b;
        }
      }
      bool table = false;
      if (ray.direction.z() < -1e-9) {
        const double t = -ray.origin.z() / ray.direction.z();
        const Vector3 p = ray.origin + t * ray.direction;
        if (t < best && std::abs(p.x()) < 0.6 && std::abs(p.y()) < 0.4) {
          best = t;
          hit = nullptr;
          table = true;
        }
      }
      if (!hit && !table) continue;  // NaN: nothing behind the table
      const Vector3 p_W =
          ray.origin + (best + (noise_m > 0 ? rng.Normal(0, noise_m) : 0.0)) * ray.direction;
      const Vector3 p_C = X_CW * p_W;
      CloudPoint& q = c.points[size_t(v) * width + u];
      q.x = static_cast<float>(p_C.x());
      q.y = static_cast<float>(p_C.y());
      q.z = static_cast<float>(p_C.z());
      if (hit) {
        q.r = hit->r, q.g = hit->g, q.b = hit->b, q.label = hit->label;
      } else {
        q.r = q.g = q.b = 180;
        q.label = table_label;
      }
    }
  }
  return s;
}

// Two boxes side by side and a third stacked on the right one, on a table labelled 1; 640 x 480.
Synthetic MakeScene(uint64_t seed, int width = 640, int height = 480) {
  return Render({{Vector3(-0.25, -0.05, 0), Vector3(-0.13, 0.07, 0.10), 20, 200, 40, 40},
                 {Vector3(0.08, -0.08, 0), Vector3(0.26, 0.10, 0.08), 30, 40, 200, 40},
                 {Vector3(0.12, -0.04, 0.08), Vector3(0.22, 0.06, 0.15), 40, 40, 40, 200}},
                seed, width, height, 1);
}

// MakeScene's boxes plus a napkin 3 mm thick (label 50, 0.15 x 0.12 m at (0.02, -0.20)) and a
// plate-like slab 5 mm thick (label 60, 0.10 x 0.10 m at (-0.30, -0.22)) lying flat on the table:
// their points lie inside the default plane band (1 cm).
constexpr uint32_t kNapkin = 50, kSlab = 60;
Synthetic MakeThinScene(uint64_t seed, uint32_t table_label) {
  return Render({{Vector3(-0.25, -0.05, 0), Vector3(-0.13, 0.07, 0.10), 20, 200, 40, 40},
                 {Vector3(0.08, -0.08, 0), Vector3(0.26, 0.10, 0.08), 30, 40, 200, 40},
                 {Vector3(0.12, -0.04, 0.08), Vector3(0.22, 0.06, 0.15), 40, 40, 40, 200},
                 {Vector3(-0.055, -0.26, 0), Vector3(0.095, -0.14, 0.003), kNapkin, 220, 80, 90},
                 {Vector3(-0.35, -0.27, 0), Vector3(-0.25, -0.17, 0.005), kSlab, 230, 230, 220}},
                seed, 640, 480, table_label);
}

PointCloud Transformed(const PointCloud& in, const Isometry3& X_NO) {
  PointCloud out = in;
  for (auto& p : out.points) {
    if (!std::isfinite(p.x)) continue;
    const Vector3 q = X_NO * Vector3(p.x, p.y, p.z);
    p.x = static_cast<float>(q.x());
    p.y = static_cast<float>(q.y());
    p.z = static_cast<float>(q.z());
  }
  return out;
}

const SceneObject* ObjectNear(const SceneGraph& g, const Vector3& p_F, double tol) {
  const SceneObject* best = nullptr;
  double bd = tol;
  for (const auto& o : g.objects) {
    const double d = (o.centroid_F - p_F).norm();
    if (d < bd) {
      bd = d;
      best = &o;
    }
  }
  return best;
}

bool HasRelation(const SceneGraph& g, int a, const std::string& rel, int b) {
  for (const auto& r : g.relations) {
    if (r.subject == a && r.relation == rel && r.object == b) return true;
  }
  return false;
}

// ---------- Synthetic scenes ----------

TEST(BuildSceneGraph, SyntheticCameraFrameSceneHasObjectsStackAndRelations) {
  const Synthetic s = MakeScene(7);
  if (const char* dump = std::getenv("SCENEGRAPH_TEST_DUMP")) (void)WritePcd(dump, s.cloud_C);
  BuilderOptions options;
  BuildSummary summary;
  auto g = BuildSceneGraph(s.cloud_C, options, &summary);
  ASSERT_TRUE(g.ok()) << g.status();
  EXPECT_EQ(summary.n_objects, 3) << summary.BriefReport();
  ASSERT_EQ(g->objects.size(), 3u);
  // The support normal points towards the camera (at the origin of C) and is the table's up.
  const Vector3 up_C = s.camera.X_WC().inverse().linear() * Vector3::UnitZ();
  EXPECT_GT(g->support.normal.dot(up_C), 0.999);
  std::vector<const SceneObject*> found;
  for (const auto& b : s.boxes) {
    // The object near the centroid of the box's visible (labelled) points.
    Vector3 c = Vector3::Zero();
    int n = 0;
    for (const auto& p : s.cloud_C.points) {
      if (p.label == b.label) {
        c += Vector3(p.x, p.y, p.z);
        ++n;
      }
    }
    ASSERT_GT(n, 500);
    const SceneObject* o = ObjectNear(*g, c / n, 0.01);
    ASSERT_NE(o, nullptr) << "box with label " << b.label;
    found.push_back(o);
    EXPECT_NEAR(o->height_m, b.hi.z(), 0.01);
    EXPECT_NEAR(o->bottom_m, b.lo.z(), 0.02);
    EXPECT_EQ(o->label, b.label);
  }
  // Stacked box 2 on box 1; 0 and 1 on the support.
  ASSERT_TRUE(found[2]->on.has_value());
  EXPECT_EQ(*found[2]->on, found[1]->id);
  EXPECT_FALSE(found[0]->on.has_value());
  EXPECT_FALSE(found[1]->on.has_value());
  EXPECT_TRUE(HasRelation(*g, found[2]->id, "on", found[1]->id));
  EXPECT_TRUE(HasRelation(*g, found[1]->id, "supports", found[2]->id));
  EXPECT_TRUE(HasRelation(*g, found[0]->id, "on", -1));
  // Box 0 is at T's -x: left of box 1 seen from the camera (which looks along +y).
  EXPECT_TRUE(HasRelation(*g, found[0]->id, "left_of", found[1]->id));
  EXPECT_TRUE(HasRelation(*g, found[1]->id, "right_of", found[0]->id));
  EXPECT_FALSE(HasRelation(*g, found[0]->id, "right_of", found[1]->id));
  // Footprint sizes of the visible boxes (the hidden back faces do not shrink the footprint much
  // for boxes seen from above).
  EXPECT_NEAR(std::max(found[1]->footprint_size_m.x(), found[1]->footprint_size_m.y()), 0.18, 0.02);
  // Per-pixel assignment agrees with the labels.
  auto score = ScoreAgainstLabels(*g, s.cloud_C, ScoreOptions{10, 500, 0.5});
  ASSERT_TRUE(score.ok()) << score.status();
  EXPECT_EQ(score->n_segments, 3);
  EXPECT_DOUBLE_EQ(score->precision, 1.0);
  EXPECT_DOUBLE_EQ(score->recall, 1.0);
  EXPECT_LT(score->median_centroid_error_m, 0.005);
}

TEST(BuildSceneGraph, CloudInTableFrameGivesSupportFrameEqualToTableFrame) {
  const Synthetic s = MakeScene(8);
  const PointCloud cloud_T = Transformed(s.cloud_C, s.camera.X_WC());
  BuilderOptions options;
  options.viewpoint_F = s.camera.X_WC().translation();
  auto g = BuildSceneGraph(cloud_T, options);
  ASSERT_TRUE(g.ok()) << g.status();
  const Isometry3& X = g->support.X_FS;
  EXPECT_LT((X.linear() - Eigen::Matrix3d::Identity()).norm(), 0.01);
  EXPECT_LT(X.translation().norm(), 0.005);
  EXPECT_NEAR(g->support.normal.z(), 1.0, 1e-3);
  ASSERT_EQ(g->objects.size(), 3u);
  // Footprints in S are then in T: the lone box's footprint centre and size.
  const SceneObject* o = ObjectNear(*g, Vector3(-0.19, 0.01, 0.05), 0.06);
  ASSERT_NE(o, nullptr);
  EXPECT_NEAR(o->footprint_pose_S.x, -0.19, 0.015);
  EXPECT_NEAR(o->footprint_pose_S.y, 0.01, 0.015);
  EXPECT_NEAR(o->footprint_size_m.x(), 0.12, 0.02);
  EXPECT_NEAR(o->footprint_size_m.y(), 0.12, 0.02);
  for (const auto& p : o->footprint_S) {
    EXPECT_GT(p.x(), -0.26);
    EXPECT_LT(p.x(), -0.12);
  }
}

TEST(BuildSceneGraph, TableFrameCloudWithoutViewpointUsesZUp) {
  // The default viewpoint (F's origin) lies on the table: F's z orients the support.
  const Synthetic s = MakeScene(14);
  const PointCloud cloud_T = Transformed(s.cloud_C, s.camera.X_WC());
  auto g = BuildSceneGraph(cloud_T, BuilderOptions{});
  ASSERT_TRUE(g.ok()) << g.status();
  EXPECT_LT((g->support.X_FS.linear() - Eigen::Matrix3d::Identity()).norm(), 0.01);
  EXPECT_LT(g->support.X_FS.translation().norm(), 0.005);
  ASSERT_EQ(g->objects.size(), 3u);
  int stacked = 0;
  for (const auto& o : g->objects) stacked += o.on.has_value();
  EXPECT_EQ(stacked, 1);
}

TEST(BuildSceneGraph, RobustToNaNs) {
  Synthetic s = MakeScene(9);
  RandomGenerator rng(99);
  for (auto& p : s.cloud_C.points) {
    if (rng.Bernoulli(0.3)) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  }
  auto g = BuildSceneGraph(s.cloud_C, BuilderOptions{});
  ASSERT_TRUE(g.ok()) << g.status();
  EXPECT_EQ(g->objects.size(), 3u);
}

TEST(BuildSceneGraph, EmptyAndAllInvalidCloudsAreErrors) {
  PointCloud empty;
  auto g = BuildSceneGraph(empty, BuilderOptions{});
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(g.status().message().find("empty"), std::string::npos);
  PointCloud nans;
  nans.width = 10;
  nans.height = 10;
  nans.points.resize(100);
  g = BuildSceneGraph(nans, BuilderOptions{});
  ASSERT_FALSE(g.ok());
  EXPECT_NE(g.status().message().find("valid"), std::string::npos);
}

TEST(BuildSceneGraph, NoPlaneIsNotFound) {
  // Points on a sphere of radius 0.5 m: any 2 cm slab holds at most 2% of them.
  PointCloud ball;
  RandomGenerator rng(5);
  for (int i = 0; i < 20000; ++i) {
    Vector3 p(rng.Normal(), rng.Normal(), rng.Normal());
    p = p.normalized() * 0.5 + Vector3(0, 0, 2);
    CloudPoint q;
    q.x = static_cast<float>(p.x());
    q.y = static_cast<float>(p.y());
    q.z = static_cast<float>(p.z());
    ball.points.push_back(q);
  }
  ball.width = static_cast<int>(ball.points.size());
  auto g = BuildSceneGraph(ball, BuilderOptions{});
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.status().code(), StatusCode::kNotFound);
  EXPECT_NE(g.status().message().find("no support plane"), std::string::npos);
}

TEST(BuildSceneGraph, MillimetreCloudsAreRejectedOrConverted) {
  const Synthetic s = MakeScene(10);
  PointCloud mm = s.cloud_C;
  ScaleCloud(mm, 1000.0);
  auto g = BuildSceneGraph(mm, BuilderOptions{});
  ASSERT_FALSE(g.ok());
  EXPECT_NE(g.status().message().find("millimetres"), std::string::npos);
  // Through a file: auto converts, explicit mm converts, explicit m keeps (and the builder
  // rejects).
  const fs::path dir = fs::temp_directory_path() / ("sg_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "mm.pcd";
  ASSERT_TRUE(WritePcd(file, mm).ok());
  for (LengthUnits units : {LengthUnits::kAuto, LengthUnits::kMillimetres}) {
    LoadOptions lo;
    lo.units = units;
    auto cloud = LoadPointCloud(file, lo);
    ASSERT_TRUE(cloud.ok()) << cloud.status();
    EXPECT_EQ(cloud->width, 640);
    EXPECT_EQ(cloud->height, 480);
    EXPECT_LT(MedianRange(*cloud), 3.0);
    auto g2 = BuildSceneGraph(*cloud, BuilderOptions{});
    ASSERT_TRUE(g2.ok()) << g2.status();
    EXPECT_EQ(g2->objects.size(), 3u);
  }
  LoadOptions metres;
  metres.units = LengthUnits::kMetres;
  auto raw = LoadPointCloud(file, metres);
  ASSERT_TRUE(raw.ok());
  EXPECT_GT(MedianRange(*raw), 100.0);
  // Labels survive the round trip.
  size_t labelled = 0;
  for (const auto& p : raw->points) labelled += p.label >= 20;
  EXPECT_GT(labelled, 1000u);
  fs::remove_all(dir);
}

// Found by fuzzing (fuzz/corpus/cloud_pcd/found-*): "SIZE 8 8 -8" made PCL put the z field past
// the end of each point, and reading it ran off the cloud's data (ASan); with "COUNT 2 1 1" PCL's
// ASCII body reader freed a pointer it had not allocated. Such headers are refused first.
TEST(LoadPointCloud, AFieldPastTheEndOfThePointIsAMalformedHeader) {
  const fs::path dir = fs::temp_directory_path() / ("sg_load_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return dir / name;
  };
  const std::string fields = "VERSION 0.7\nFIELDS x y z\n";
  const std::string head =
      "TYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n100 200 900\n200 200 950\n-100 0 1000\n";
  const Result<PointCloud> bad = LoadPointCloud(write("bad.pcd", fields + "SIZE 8 8 -8\n" + head));
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("malformed header"), std::string::npos) << bad.status();
  // A 250-byte header declaring 8 GB of points (found-huge-size) is refused before PCL allocates.
  const Result<PointCloud> huge = LoadPointCloud(
      write("huge.pcd", fields + "SIZE 4444444444444444444 4 4\n" + head));
  ASSERT_FALSE(huge.ok());
  EXPECT_NE(huge.status().message().find("malformed header"), std::string::npos) << huge.status();
  // ... also after a DATA line of an unknown kind, which PCL reads past (found-huge-size-after-*).
  const Result<PointCloud> after_data = LoadPointCloud(write(
      "after.pcd", fields + "SIZE 4 4 4\nDATA bin?\nSIZE 4444444444444444444 4 4\n" + head));
  ASSERT_FALSE(after_data.ok());
  EXPECT_NE(after_data.status().message().find("malformed header"), std::string::npos)
      << after_data.status();
  const Result<PointCloud> many = LoadPointCloud(write(
      "many.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH "
                  "100000000\nHEIGHT 1\nPOINTS 100000000\nDATA binary\n0000"));
  ASSERT_FALSE(many.ok());
  EXPECT_NE(many.status().message().find("more than a file of"), std::string::npos)
      << many.status();
  // POINTS must be WIDTH x HEIGHT.
  const Result<PointCloud> disagree = LoadPointCloud(write(
      "disagree.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH "
                      "100000000\nHEIGHT 100\nPOINTS 4\nDATA binary\n0000"));
  ASSERT_FALSE(disagree.ok());
  EXPECT_NE(disagree.status().message().find("is not WIDTH x HEIGHT"), std::string::npos)
      << disagree.status();
  // PCL takes a keyword by its first letters, so "POINTSE" declared points to it
  // (found-points-keyword-prefix: 3.3 billion points, a 33 GB allocation): a keyword that is not
  // whole is refused.
  const Result<PointCloud> prefixed =
      LoadPointCloud(write("prefixed.pcd",
                           "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                           "WIDTHS 3\nHEIGHT 1\nPOINTSE 333333333\nDATA ascii\n1 2 3\n"));
  ASSERT_FALSE(prefixed.ok());
  EXPECT_NE(prefixed.status().message().find("unknown header line 'WIDTHS'"), std::string::npos)
      << prefixed.status();
  // Only the PCD v0.7 layout reaches PCL (its readHeader corrupted the heap on others): COUNT
  // before SIZE, or SIZE with another number of values than FIELDS, is refused.
  for (const std::string header :
       {"FIELDS x y z\nCOUNT 1 1 1\nSIZE 4 4 4\nTYPE F F F\n", "FIELDS x y z\nSIZE 4 4\n"}) {
    const Result<PointCloud> layout =
        LoadPointCloud(write("layout.pcd", "VERSION 0.7\n" + header +
                                               "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n"));
    ASSERT_FALSE(layout.ok()) << header;
    EXPECT_NE(layout.status().message().find("malformed header"), std::string::npos)
        << layout.status();
  }
  // binary_compressed data whose uncompressed size is not the header's points: PCL read and
  // wrote past its buffers (found-compressed-size-mismatch; heap corruption while fuzzing).
  std::string compressed =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
      "WIDTH 100\nHEIGHT 1\nPOINTS 100\nDATA binary_compressed\n";
  const uint32_t sizes[2] = {17, 16};  // an LZF literal run of 16 zero bytes
  compressed.append(reinterpret_cast<const char*>(sizes), sizeof(sizes));
  compressed += std::string(1, '\x0f') + std::string(16 + 64, '\0');
  const Result<PointCloud> mismatch = LoadPointCloud(write("mismatch.pcd", compressed));
  ASSERT_FALSE(mismatch.ok());
  EXPECT_NE(mismatch.status().message().find("binary_compressed data of 16 bytes"),
            std::string::npos)
      << mismatch.status();
  // The same file with consistent sizes loads (millimetres, converted by the auto rule).
  const Result<PointCloud> good = LoadPointCloud(write("good.pcd", fields + "SIZE 8 8 8\n" + head));
  ASSERT_TRUE(good.ok()) << good.status();
  ASSERT_EQ(good->points.size(), 3u);
  EXPECT_FLOAT_EQ(good->points[2].z, 1.0f);
  fs::remove_all(dir);
}

// Found by fuzzing (fuzz/corpus/cloud_ply/found-broken-element-line): with the face element's
// line broken ("elemeint face 0"), its list property fell to the vertex element and PCL's reader
// aborted on an assert. The header is now checked before PCL sees it.
TEST(LoadPointCloud, AMalformedPlyHeaderIsRefusedBeforePcl) {
  const fs::path dir = fs::temp_directory_path() / ("sg_ply_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto load = [&](const std::string& header, const std::string& body) {
    std::ofstream(dir / "c.ply") << "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                                    "property float y\nproperty float z\n"
                                 << header << "end_header\n" << body;
    return LoadPointCloud(dir / "c.ply");
  };
  // ... and (found-lone-blue) PCL aborted on a vertex colour without red and green.
  for (const std::string header : {"elemeint face 0\nproperty list uchar int vertex_indices\n",
                                   "property list uchar int vertex_indices\n",
                                   "property uchar blue\n"}) {
    const Result<PointCloud> bad = load(header, "0 0 1\n1 0 1\n");
    ASSERT_FALSE(bad.ok()) << header;
    EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(bad.status().message().find("PLY"), std::string::npos) << bad.status();
  }
  const Result<PointCloud> good =
      load("element face 0\nproperty list uchar int vertex_indices\n", "0 0 1\n1 0 1\n");
  ASSERT_TRUE(good.ok()) << good.status();
  EXPECT_EQ(good->points.size(), 2u);
  // PCL allocates the declared vertices at end_header (found-huge-vertex-count: 2.6 billion,
  // 30 GB): more vertices than the file has bytes are refused first.
  std::ofstream(dir / "many.ply") << "ply\nformat ascii 1.0\nelement vertex 255555555\n"
                                     "property float x\nproperty float y\nproperty float z\n"
                                     "end_header\n0 0 1\n";
  const Result<PointCloud> many = LoadPointCloud(dir / "many.ply");
  ASSERT_FALSE(many.ok());
  EXPECT_NE(many.status().message().find("255555555 vertices"), std::string::npos) << many.status();
  fs::remove_all(dir);
}

TEST(BuildSceneGraph, UnorganizedCloudGivesTheSameObjects) {
  const Synthetic s = MakeScene(11);
  PointCloud flat;
  for (const auto& p : s.cloud_C.points) {
    if (std::isfinite(p.x)) flat.points.push_back(p);
  }
  flat.width = static_cast<int>(flat.points.size());
  BuilderOptions options;
  options.assign_points_unorganized = true;
  auto g = BuildSceneGraph(flat, options);
  ASSERT_TRUE(g.ok()) << g.status();
  EXPECT_EQ(g->objects.size(), 3u);
  auto score = ScoreAgainstLabels(*g, flat, ScoreOptions{10, 500, 0.5});
  ASSERT_TRUE(score.ok()) << score.status();
  EXPECT_GE(score->recall, 1.0);
  EXPECT_GE(score->precision, 1.0);
}

TEST(BuildSceneGraph, SegmentByLabelsUsesInstanceLabelsAndCategories) {
  const Synthetic s = MakeScene(12, 320, 240);
  BuilderOptions options;
  options.segment_by_labels = true;
  options.label_categories = {{20, "cup"}, {30, "box"}, {40, "book"}};
  auto g = BuildSceneGraph(s.cloud_C, options);
  ASSERT_TRUE(g.ok()) << g.status();
  ASSERT_EQ(g->objects.size(), 3u);
  EXPECT_EQ(ObjectsOfCategory(*g, "box").size(), 1u);
  EXPECT_EQ(ObjectsOfCategory(*g, "BOOK").size(), 1u);
  EXPECT_TRUE(ObjectsOfCategory(*g, "plate").empty());
  const SceneObject* book = ObjectsOfCategory(*g, "book")[0];
  const SceneObject* box = ObjectsOfCategory(*g, "box")[0];
  ASSERT_TRUE(book->on.has_value());
  EXPECT_EQ(*book->on, box->id);
  const auto rels = RelationsBetween(*g, book->id, box->id);
  EXPECT_NE(std::find(rels.begin(), rels.end(), "on"), rels.end());
}

const SceneObject* ObjectWithLabel(const SceneGraph& g, uint32_t label) {
  for (const auto& o : g.objects) {
    if (o.label == label) return &o;
  }
  return nullptr;
}

// The builder's view of a thin-object scene: the cloud in the table frame (S == T).
Result<SceneGraph> BuildThin(const Synthetic& s, BuilderOptions options) {
  options.viewpoint_F = s.camera.X_WC().translation();
  return BuildSceneGraph(Transformed(s.cloud_C, s.camera.X_WC()), options);
}

TEST(BuildSceneGraph, SegmentByLabelsKeepsThinLabelledObjectsOnAnUnlabelledTable) {
  // Simulated-sensor convention: the table is label 0. Every labelled segment is an object, the
  // napkin (3 mm) and the slab (5 mm) included, although all their points are support inliers.
  const Synthetic s = MakeThinScene(31, 0);
  BuilderOptions options;
  options.segment_by_labels = true;
  options.label_categories = {{kNapkin, "napkin"}, {kSlab, "plate"}};
  auto g = BuildThin(s, options);
  ASSERT_TRUE(g.ok()) << g.status();
  EXPECT_EQ(g->objects.size(), 5u);
  struct Expected {
    uint32_t label;
    Vector2 centre, size;
    double thickness;
  };
  for (const Expected& e : {Expected{kNapkin, {0.02, -0.20}, {0.15, 0.12}, 0.003},
                            Expected{kSlab, {-0.30, -0.22}, {0.10, 0.10}, 0.005}}) {
    SCOPED_TRACE("label " + std::to_string(e.label));
    const SceneObject* o = ObjectWithLabel(*g, e.label);
    ASSERT_NE(o, nullptr);
    EXPECT_FALSE(o->on.has_value());
    // The footprint (in S == T): centre, axis-aligned size (either order), hull within 5 mm.
    EXPECT_NEAR(o->footprint_pose_S.x, e.centre.x(), 0.005);
    EXPECT_NEAR(o->footprint_pose_S.y, e.centre.y(), 0.005);
    const double c = std::abs(std::cos(o->footprint_pose_S.yaw_rad));
    const Vector2 size = c > std::sqrt(0.5)
                             ? o->footprint_size_m
                             : Vector2(o->footprint_size_m.y(), o->footprint_size_m.x());
    EXPECT_NEAR(size.x(), e.size.x(), 0.01);
    EXPECT_NEAR(size.y(), e.size.y(), 0.01);
    EXPECT_LT(std::min(c, std::sqrt(1 - c * c)), 0.05);  // axis-aligned
    for (const auto& v : o->footprint_S) {
      EXPECT_LT(std::abs(v.x() - e.centre.x()), 0.5 * e.size.x() + 0.005);
      EXPECT_LT(std::abs(v.y() - e.centre.y()), 0.5 * e.size.y() + 0.005);
    }
    EXPECT_LT(o->height_m, e.thickness + 0.006);
    EXPECT_LT(o->bottom_m, 0.003);
    EXPECT_GT(o->n_points, 1000);
  }
  EXPECT_EQ(ObjectsOfCategory(*g, "napkin").size(), 1u);
  EXPECT_EQ(ObjectsOfCategory(*g, "plate").size(), 1u);
  // Every labelled point is assigned to its object, the table's points to the support.
  auto score =
      ScoreAgainstLabels(*g, Transformed(s.cloud_C, s.camera.X_WC()), ScoreOptions{10, 500, 0.99});
  ASSERT_TRUE(score.ok()) << score.status();
  EXPECT_EQ(score->n_segments, 5);
  EXPECT_DOUBLE_EQ(score->precision, 1.0);
  EXPECT_DOUBLE_EQ(score->recall, 1.0);
  int table_points = 0, table_on_support = 0;
  for (size_t i = 0; i < s.cloud_C.points.size(); ++i) {
    if (!std::isfinite(s.cloud_C.points[i].x) || s.cloud_C.points[i].label != 0) continue;
    ++table_points;
    table_on_support += g->point_object[i] == -1;
  }
  EXPECT_GT(table_on_support, 0.99 * table_points);
}

TEST(BuildSceneGraph, SegmentByLabelsOnALabelledTable) {
  // mOSD convention: the table carries a label (1). Found from the cloud, the support's labels are
  // those made mostly of support inliers, which takes the thin objects too; naming the support's
  // labels makes every other label an object.
  const Synthetic s = MakeThinScene(32, 1);
  BuilderOptions options;
  options.segment_by_labels = true;
  auto g = BuildThin(s, options);
  ASSERT_TRUE(g.ok()) << g.status();
  EXPECT_EQ(g->objects.size(), 3u);
  EXPECT_EQ(ObjectWithLabel(*g, kNapkin), nullptr);
  EXPECT_EQ(ObjectWithLabel(*g, 1), nullptr);
  options.support_labels = {1};
  g = BuildThin(s, options);
  ASSERT_TRUE(g.ok()) << g.status();
  EXPECT_EQ(g->objects.size(), 5u);
  EXPECT_EQ(ObjectWithLabel(*g, 1), nullptr);
  const SceneObject* napkin = ObjectWithLabel(*g, kNapkin);
  ASSERT_NE(napkin, nullptr);
  EXPECT_NEAR(napkin->footprint_pose_S.x, 0.02, 0.005);
  EXPECT_NEAR(napkin->footprint_pose_S.y, -0.20, 0.005);
  EXPECT_NEAR(napkin->footprint_size_m.maxCoeff(), 0.15, 0.01);
  EXPECT_NEAR(napkin->footprint_size_m.minCoeff(), 0.12, 0.01);
  // A support label that is not in the cloud changes nothing else; label 0 is never an object.
  options.support_labels = {0, 1, 7};
  g = BuildThin(s, options);
  ASSERT_TRUE(g.ok()) << g.status();
  EXPECT_EQ(g->objects.size(), 5u);
}

TEST(BuildSceneGraph, GeometricModeIgnoresLabelsAndNeedsHeight) {
  // The geometric pipeline is unchanged: the same objects whatever the labels say, and objects
  // lower than min_object_height_m (1.2 cm) are part of the table.
  for (uint32_t table_label : {0u, 1u}) {
    const Synthetic s = MakeThinScene(33, table_label);
    BuilderOptions options;
    options.support_labels = {1};  // not used without segment_by_labels
    auto g = BuildThin(s, options);
    ASSERT_TRUE(g.ok()) << g.status();
    ASSERT_EQ(g->objects.size(), 3u);
    for (const auto& o : g->objects) {
      EXPECT_GT(o.height_m, 0.05);
      EXPECT_NE(o.label, kNapkin);
      EXPECT_NE(o.label, kSlab);
    }
    // Stripping the labels gives the identical graph.
    PointCloud unlabelled = Transformed(s.cloud_C, s.camera.X_WC());
    for (auto& p : unlabelled.points) p.label = 0;
    options.viewpoint_F = s.camera.X_WC().translation();
    auto g0 = BuildSceneGraph(unlabelled, options);
    ASSERT_TRUE(g0.ok()) << g0.status();
    ASSERT_EQ(g0->objects.size(), g->objects.size());
    for (size_t i = 0; i < g->objects.size(); ++i) {
      EXPECT_EQ(g0->objects[i].n_points, g->objects[i].n_points);
      EXPECT_EQ(g0->objects[i].centroid_F, g->objects[i].centroid_F);
    }
    EXPECT_EQ(g0->point_object, g->point_object);
  }
}

TEST(BuildSceneGraph, DepthFilterKeepsFootprintsTight) {
  // Depth noise moves points along their rays; a hull of them grows by about three sigma per
  // side unless ranges are filtered first.
  double err_on = 0, err_off = 0;
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const Synthetic s = MakeScene(seed);
    BuilderOptions on;
    on.segment_by_labels = true;
    BuilderOptions off = on;
    off.footprint_depth_filter_px = 0;
    const auto g_on = BuildSceneGraph(s.cloud_C, on);
    const auto g_off = BuildSceneGraph(s.cloud_C, off);
    ASSERT_TRUE(g_on.ok() && g_off.ok());
    for (const SceneGraph* g : {&*g_on, &*g_off}) {
      // The left box, 0.12 x 0.12 m, unoccluded.
      const Isometry3 X_CW = s.camera.X_WC().inverse();
      const SceneObject* o = ObjectNear(*g, X_CW * Vector3(-0.19, 0.01, 0.05), 0.05);
      ASSERT_NE(o, nullptr);
      const double err = (o->footprint_size_m - Vector2(0.12, 0.12)).cwiseAbs().maxCoeff();
      (g == &*g_on ? err_on : err_off) = std::max(g == &*g_on ? err_on : err_off, err);
    }
  }
  EXPECT_LT(err_on, 0.002);
  EXPECT_LT(err_on, err_off);
}

TEST(BuildSceneGraph, DepthFilterLeavesExactSlantedFacesInPlace) {
  // Without noise the filter must (nearly) not move anything: a tall box off to the side shows
  // a side face at a slant whose foot borders the table (a one-sided window), where a median of
  // the window's ranges pulls the foot towards the camera (2.5 and 6.7 mm here); a plane fitted
  // across a crease still moves points a little (0.5 mm).
  const Synthetic s =
      Render({{Vector3(0.30, -0.02, 0), Vector3(0.345, 0.13, 0.055), 20, 200, 40, 40},
              {Vector3(-0.32, 0.10, 0), Vector3(-0.30, 0.24, 0.012), 30, 40, 200, 40}},
             1, 640, 480, 1, 0.0);
  BuilderOptions on;
  on.segment_by_labels = true;
  on.viewpoint_F = Vector3::Zero();  // the camera, in C = F
  BuilderOptions off = on;
  off.footprint_depth_filter_px = 0;
  const auto g_on = BuildSceneGraph(s.cloud_C, on);
  const auto g_off = BuildSceneGraph(s.cloud_C, off);
  ASSERT_TRUE(g_on.ok() && g_off.ok());
  ASSERT_EQ(g_on->objects.size(), 2u);
  ASSERT_EQ(g_off->objects.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    const Vector2 on_m = g_on->objects[i].footprint_size_m,
                  off_m = g_off->objects[i].footprint_size_m;
    EXPECT_LT((on_m - off_m).cwiseAbs().maxCoeff(), 1e-3)
        << on_m.transpose() << " vs " << off_m.transpose();
  }
}

// Flat boxes 2 cm tall near and far on a table seen with 4 mm depth noise: the 99th-percentile
// top stands out of the true top by about 2.3 sigmas of the noise; the noise-aware top
// (top_noise_sigmas = 2.326 of the table's noise beside each box; off by default) reads them
// closer to 2 cm, and never below their median height.
TEST(BuildSceneGraph, NoiseAwareTopReadsFlatObjectsNearTheirHeight) {
  const double kTop = 0.02;
  std::vector<Box> boxes;
  for (int k = 0; k < 4; ++k) {
    const double x = -0.40 + 0.22 * k, y = -0.20 + 0.15 * k;
    boxes.push_back({Vector3(x, y, 0), Vector3(x + 0.12, y + 0.10, kTop),
                     static_cast<uint32_t>(20 + 10 * k), 200, 40, 40});
  }
  const Synthetic s = Render(boxes, 5, 640, 480, 1, 0.004);
  auto mean_error = [&](double sigmas) {
    BuilderOptions options;
    options.top_noise_sigmas = sigmas;
    auto g = BuildSceneGraph(s.cloud_C, options);
    EXPECT_TRUE(g.ok()) << g.status();
    if (!g.ok()) return std::numeric_limits<double>::infinity();
    EXPECT_EQ(g->objects.size(), boxes.size());
    double sum = 0.0;
    for (const SceneObject& o : g->objects) {
      EXPECT_GT(o.height_m, kTop - 0.004) << o.id;
      sum += std::abs(o.height_m - kTop);
    }
    return g->objects.empty() ? std::numeric_limits<double>::infinity()
                              : sum / static_cast<double>(g->objects.size());
  };
  const double plain = mean_error(0.0), aware = mean_error(2.326);
  EXPECT_GT(plain, 0.004) << "the plain percentile top should stand out by the noise";
  EXPECT_LT(aware, 0.5 * plain) << "plain " << plain << " m, noise-aware " << aware << " m";
}

TEST(BuildSceneGraph, OptionsValidate) {
  BuilderOptions o;
  EXPECT_NO_THROW(o.Validate());
  o.plane_distance_threshold_m = 0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = BuilderOptions{};
  o.up_hint_F = Vector3::Zero();
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  EXPECT_THROW((void)BuildSceneGraph(PointCloud{}, o), std::invalid_argument);
}

// ---------- Queries ----------

TEST(Queries, ObjectAtPixelObjectAtAndFreeRadius) {
  const Synthetic s = MakeScene(13);
  auto g = BuildSceneGraph(s.cloud_C, BuilderOptions{});
  ASSERT_TRUE(g.ok()) << g.status();
  // Camera in F (= C): the identity pose with the same intrinsics.
  const PinholeCamera cam_F(s.camera.intrinsics(), Isometry3::Identity());
  const Isometry3 X_CW = s.camera.X_WC().inverse();
  for (const auto& b : s.boxes) {
    // The centre of the front face (facing the camera at -y).
    const Vector3 front_W(0.5 * (b.lo.x() + b.hi.x()), b.lo.y(), 0.5 * (b.lo.z() + b.hi.z()));
    auto xy = s.camera.ProjectToNormalized(front_W);
    ASSERT_TRUE(xy.ok());
    const SceneObject* a = ObjectAtPixel(*g, *xy);
    ASSERT_NE(a, nullptr);
    EXPECT_EQ(a->label, b.label);
    const SceneObject* c = ObjectAt(*g, cam_F, *xy);
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(c->id, a->id);
    (void)X_CW;
  }
  // A table pixel far from everything: no object within the radius.
  auto table_xy = s.camera.ProjectToNormalized(Vector3(-0.45, -0.2, 0));
  ASSERT_TRUE(table_xy.ok());
  EXPECT_EQ(ObjectAtPixel(*g, *table_xy), nullptr);
  // Free radius: 0 inside a footprint, positive on the free table, smaller near objects.
  const SceneObject& o0 = g->objects[0];
  EXPECT_EQ(FreeRadiusAt(*g, o0.footprint_pose_S.p()), 0.0);
  const Isometry3 X_SF = g->support.X_FS.inverse();
  const Vector3 free_S = X_SF * (X_CW * Vector3(-0.45, -0.2, 0));
  const Vector3 near_S = X_SF * (X_CW * Vector3(-0.05, 0.0, 0));
  const double r_free = FreeRadiusAt(*g, free_S.head<2>());
  const double r_near = FreeRadiusAt(*g, near_S.head<2>());
  EXPECT_GT(r_free, 0.05);
  EXPECT_GT(r_near, 0.0);
  EXPECT_LT(r_near, 0.1);
  // Outside the table: no free area.
  const Vector3 off_S = X_SF * (X_CW * Vector3(0.0, -1.0, 0));
  EXPECT_EQ(FreeRadiusAt(*g, off_S.head<2>()), 0.0);
}

// ---------- Real data ----------

// The mOSD scenes (research-use licence) are not in the repository's data/: their tests skip
// unless SPATIALCOT_DATA or ../shared/data holds them.

TEST(RealData, MugSceneHasTheTableAndExactlyTheMug) {
  SPATIALCOT_DATA_OR_SKIP(path, "pointclouds/pcl/table_scene_mug_stereo_textured.pcd");
  auto cloud = LoadPointCloud(path);
  ASSERT_TRUE(cloud.ok()) << cloud.status();
  EXPECT_EQ(cloud->width, 640);
  EXPECT_EQ(cloud->height, 480);
  auto g = BuildSceneGraph(*cloud, BuilderOptions{});
  ASSERT_TRUE(g.ok()) << g.status();
  EXPECT_GT(g->support.n_inliers, 50000);
  // The normal points towards the sensor at the origin.
  EXPECT_LT(g->support.offset, 0.0 + 1e9);
  EXPECT_GT(g->support.offset, 0.0);  // n.(0) + offset > 0: the origin is above the plane
  ASSERT_EQ(g->objects.size(), 1u);
  const SceneObject& mug = g->objects[0];
  EXPECT_FALSE(mug.on.has_value());
  // A mug: about 8-12 cm tall, 7-13 cm wide, standing on the table.
  EXPECT_GT(mug.height_m, 0.08);
  EXPECT_LT(mug.height_m, 0.13);
  EXPECT_LT(mug.bottom_m, 0.02);
  EXPECT_GT(mug.footprint_size_m.maxCoeff(), 0.07);
  EXPECT_LT(mug.footprint_size_m.maxCoeff(), 0.16);
  EXPECT_GT(mug.n_points, 5000);
}

class MosdTest : public ::testing::TestWithParam<std::string> {};

TEST_P(MosdTest, PrecisionRecallAndCentroidError) {
  SPATIALCOT_DATA_OR_SKIP(path, "pointclouds/mosd/" + GetParam() + ".pcd");
  auto cloud = LoadPointCloud(path);
  ASSERT_TRUE(cloud.ok()) << cloud.status();
  BuilderOptions options;  // the geometric pipeline: labels are not used
  auto g = BuildSceneGraph(*cloud, options);
  ASSERT_TRUE(g.ok()) << g.status();
  auto score = ScoreAgainstLabels(*g, *cloud);
  ASSERT_TRUE(score.ok()) << score.status();
  SCOPED_TRACE(score->Report());
  EXPECT_GE(score->n_segments, 2);
  EXPECT_GE(score->precision, 0.9);
  EXPECT_GE(score->recall, 0.9);
  EXPECT_LE(score->median_centroid_error_m, 0.01);
  // The oracle mode reproduces the labels exactly.
  options.segment_by_labels = true;
  auto gl = BuildSceneGraph(*cloud, options);
  ASSERT_TRUE(gl.ok()) << gl.status();
  auto sl = ScoreAgainstLabels(*gl, *cloud);
  ASSERT_TRUE(sl.ok());
  EXPECT_DOUBLE_EQ(sl->recall, 1.0);
  EXPECT_LT(sl->median_centroid_error_m, 1e-6);
  // Naming mOSD's table labels (1..9) gives the same objects as finding them from the cloud.
  options.support_labels = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  auto gn = BuildSceneGraph(*cloud, options);
  ASSERT_TRUE(gn.ok()) << gn.status();
  ASSERT_EQ(gn->objects.size(), gl->objects.size());
  EXPECT_EQ(gn->point_object, gl->point_object);
  auto sn = ScoreAgainstLabels(*gn, *cloud);
  ASSERT_TRUE(sn.ok());
  EXPECT_DOUBLE_EQ(sn->precision, 1.0);
  EXPECT_DOUBLE_EQ(sn->recall, 1.0);
}

INSTANTIATE_TEST_SUITE_P(Scenes, MosdTest,
                         ::testing::Values("test0", "test16", "test31", "test55"));

TEST(RealData, Test16StackedBoxesSeparateWithOnRelation) {
  SPATIALCOT_DATA_OR_SKIP(path, "pointclouds/mosd/test16.pcd");
  auto cloud = LoadPointCloud(path);
  ASSERT_TRUE(cloud.ok()) << cloud.status();
  auto g = BuildSceneGraph(*cloud, BuilderOptions{});
  ASSERT_TRUE(g.ok()) << g.status();
  int stacked = 0;
  for (const auto& o : g->objects) {
    if (!o.on) continue;
    ++stacked;
    const SceneObject& below = g->Get(*o.on);
    // Different ground-truth objects (label / 10), the upper one higher.
    EXPECT_NE(o.label / 10, below.label / 10);
    EXPECT_GT(o.bottom_m, 0.03);
    EXPECT_NEAR(o.bottom_m, below.height_m, 0.03);
    EXPECT_TRUE(HasRelation(*g, o.id, "on", below.id));
    EXPECT_TRUE(HasRelation(*g, below.id, "supports", o.id));
  }
  EXPECT_GE(stacked, 1);
}

TEST(LoadPointCloud, ErrorsAreClear) {
  auto missing = LoadPointCloud("/nonexistent/cloud.pcd");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
  const fs::path dir = fs::temp_directory_path() / ("sg_load_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    std::ofstream(dir / "cloud.xyz") << "1 2 3\n";
    std::ofstream(dir / "bad.pcd") << "this is not a PCD file\n";
  }
  auto ext = LoadPointCloud(dir / "cloud.xyz");
  ASSERT_FALSE(ext.ok());
  EXPECT_NE(ext.status().message().find(".pcd or .ply"), std::string::npos);
  auto bad = LoadPointCloud(dir / "bad.pcd");
  EXPECT_FALSE(bad.ok());
  fs::remove_all(dir);
  EXPECT_FALSE(ParseLengthUnits("inch").ok());
  EXPECT_EQ(*ParseLengthUnits("mm"), LengthUnits::kMillimetres);
}

TEST(LoadPointCloud, KeepsMosdLabelsAndOrganization) {
  SPATIALCOT_DATA_OR_SKIP(path, "pointclouds/mosd/test0.pcd");
  auto cloud = LoadPointCloud(path);
  ASSERT_TRUE(cloud.ok()) << cloud.status();
  EXPECT_TRUE(cloud->organized());
  size_t table = 0, object = 0;
  for (const auto& p : cloud->points) {
    table += p.label >= 1 && p.label <= 9;
    object += p.label >= 10;
  }
  EXPECT_GT(table, 50000u);
  EXPECT_GT(object, 5000u);
}

// ---------- Command line ----------

TEST(Cli, JsonHasTheDocumentedFieldsAndBadFilesFail) {
  const std::string bin = SPATIALCOT_BIN_DIR "/spatialcot";
  if (!fs::exists(bin)) GTEST_SKIP() << "spatialcot binary not built: " << bin;
  SPATIALCOT_DATA_OR_SKIP(test16, "pointclouds/mosd/test16.pcd");
  const fs::path dir = fs::temp_directory_path() / ("sg_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string cmd = bin + " scenegraph " + test16.string() + " --json " +
                          (dir / "g.json").string() + " --png " + (dir / "g.png").string() +
                          " --score > " + (dir / "out.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  auto j = ReadJsonFile(dir / "g.json");
  ASSERT_TRUE(j.ok()) << j.status();
  ASSERT_TRUE(j->contains("support"));
  EXPECT_EQ((*j)["support"]["normal"].size(), 3u);
  EXPECT_TRUE((*j)["support"].contains("offset"));
  EXPECT_GT((*j)["support"]["n_inliers"].get<int>(), 1000);
  ASSERT_GE((*j)["objects"].size(), 2u);
  bool any_on_object = false;
  for (const auto& o : (*j)["objects"]) {
    for (const char* k : {"id", "centroid", "bbox_min", "bbox_max", "n_points", "on"}) {
      EXPECT_TRUE(o.contains(k)) << k;
    }
    EXPECT_EQ(o["centroid"].size(), 3u);
    any_on_object |= o["on"].is_number();
  }
  EXPECT_TRUE(any_on_object);
  ASSERT_GE((*j)["relations"].size(), 1u);
  EXPECT_TRUE((*j)["relations"][0].contains("relation"));
  EXPECT_GT(fs::file_size(dir / "g.png"), 1000u);
  auto out = ReadTextFile(dir / "out.txt");
  ASSERT_TRUE(out.ok());
  EXPECT_NE(out->find("precision"), std::string::npos);
  // Bad input: non-zero exit, a message, the earlier JSON untouched.
  std::ofstream(dir / "bad.pcd") << "garbage\n";
  const std::string bad = bin + " scenegraph " + (dir / "bad.pcd").string() + " --json " +
                          (dir / "g.json").string() + " > " + (dir / "err.txt").string() + " 2>&1";
  EXPECT_NE(std::system(bad.c_str()), 0);
  auto err = ReadTextFile(dir / "err.txt");
  ASSERT_TRUE(err.ok());
  EXPECT_NE(err->find("error"), std::string::npos);
  EXPECT_TRUE(ReadJsonFile(dir / "g.json").ok());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace spatialcot::scenegraph
