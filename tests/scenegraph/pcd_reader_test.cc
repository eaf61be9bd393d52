// Our PCD reader against the PCL reader it replaced (PCL stays in this test only as the
// reference): the same points, colours and labels on the real scans and on files PCL writes in
// each DATA kind, with and without padding fields.
#include <gtest/gtest.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>

#include "../data_files.h"
#include "spatialcot/scenegraph/cloud_io.h"

namespace spatialcot::scenegraph {
namespace {

namespace fs = std::filesystem;

// Compares our load of `file` (metres, no scaling) with PCL's reading of it.
void ExpectSameAsPcl(const fs::path& file) {
  LoadOptions metres;
  metres.units = LengthUnits::kMetres;
  const Result<PointCloud> ours = LoadPointCloud(file, metres);
  ASSERT_TRUE(ours.ok()) << ours.status();
  pcl::PCLPointCloud2 blob;
  ASSERT_EQ(pcl::io::loadPCDFile(file.string(), blob), 0) << file;
  ASSERT_EQ(ours->points.size(), size_t(blob.width) * blob.height) << file;
  EXPECT_EQ(ours->width, static_cast<int>(blob.width));
  EXPECT_EQ(ours->height, static_cast<int>(blob.height));
  auto field = [&](const std::string& name) -> const pcl::PCLPointField* {
    for (const auto& f : blob.fields) {
      if (f.name == name) return &f;
    }
    return nullptr;
  };
  const auto* fx = field("x");
  const auto* fy = field("y");
  const auto* fz = field("z");
  const auto* frgb = field("rgba") ? field("rgba") : field("rgb");
  const auto* flabel = field("label");
  ASSERT_TRUE(fx && fy && fz);
  ASSERT_EQ(fx->datatype, pcl::PCLPointField::FLOAT32);
  size_t mismatches = 0;
  for (size_t i = 0; i < ours->points.size(); ++i) {
    const uint8_t* row = blob.data.data() + i * blob.point_step;
    float x, y, z;
    std::memcpy(&x, row + fx->offset, 4);
    std::memcpy(&y, row + fy->offset, 4);
    std::memcpy(&z, row + fz->offset, 4);
    const CloudPoint& p = ours->points[i];
    const bool finite = std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
    bool same = finite ? (p.x == x && p.y == y && p.z == z) : std::isnan(p.x);
    if (frgb) {
      uint32_t packed;
      std::memcpy(&packed, row + frgb->offset, 4);
      same = same && p.r == ((packed >> 16) & 0xff) && p.g == ((packed >> 8) & 0xff) &&
             p.b == (packed & 0xff);
    }
    if (flabel) {
      uint32_t label;
      std::memcpy(&label, row + flabel->offset, 4);
      same = same && p.label == label;
    }
    mismatches += !same;
  }
  EXPECT_EQ(mismatches, 0u) << file;
}

TEST(PcdReader, ReadsTheRealScansAsPclDoes) {
  int files = 0;
  for (const char* relative :
       {"pointclouds/pcl/table_scene_mug_stereo_textured.pcd", "pointclouds/pcl/milk.pcd",
        "pointclouds/pcl/milk_cartoon_all_small_clorox.pcd", "pointclouds/mosd/test0.pcd",
        "pointclouds/mosd/test16.pcd", "pointclouds/mosd/test31.pcd",
        "pointclouds/mosd/test55.pcd"}) {
    const Result<fs::path> file = FindDataFile(relative);
    if (!file.ok()) continue;
    SCOPED_TRACE(*file);
    ExpectSameAsPcl(*file);
    ++files;
  }
  if (files == 0) GTEST_SKIP() << "no real PCD scan found (data/, $SPATIALCOT_DATA, ../shared/data)";
}

TEST(PcdReader, ReadsWhatPclWritesInEveryDataKind) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  pcl::PointCloud<pcl::PointXYZRGBL> cloud(40, 30);
  for (auto& p : cloud.points) {
    p.x = u(rng);
    p.y = u(rng);
    p.z = 1.0f + u(rng);
    p.r = static_cast<uint8_t>(rng() & 0xff);
    p.g = static_cast<uint8_t>(rng() & 0xff);
    p.b = static_cast<uint8_t>(rng() & 0xff);
    p.label = rng() % 50;
  }
  cloud.points[5].x = cloud.points[5].y = cloud.points[5].z = std::numeric_limits<float>::quiet_NaN();
  pcl::PointCloud<pcl::PointXYZ> xyz(25, 1);  // PointXYZ carries 4 bytes of padding
  for (auto& p : xyz.points) p = {u(rng), u(rng), 1.0f + u(rng)};
  const fs::path dir = fs::temp_directory_path() / ("pcd_reader_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  pcl::PCDWriter writer;
  for (const std::string kind : {"ascii", "binary", "binary_compressed"}) {
    SCOPED_TRACE(kind);
    const fs::path a = dir / ("rgbl_" + kind + ".pcd");
    const fs::path b = dir / ("xyz_" + kind + ".pcd");
    if (kind == "ascii") {
      ASSERT_EQ(writer.writeASCII(a.string(), cloud), 0);
      ASSERT_EQ(writer.writeASCII(b.string(), xyz), 0);
    } else if (kind == "binary") {
      ASSERT_EQ(writer.writeBinary(a.string(), cloud), 0);
      ASSERT_EQ(writer.writeBinary(b.string(), xyz), 0);
    } else {
      ASSERT_EQ(writer.writeBinaryCompressed(a.string(), cloud), 0);
      ASSERT_EQ(writer.writeBinaryCompressed(b.string(), xyz), 0);
    }
    ExpectSameAsPcl(a);
    ExpectSameAsPcl(b);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace spatialcot::scenegraph
