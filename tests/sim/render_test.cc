#include "spatialcot/sim/render.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "spatialcot/sim/categories.h"
#include "spatialcot/sim/generator.h"
#include "spatialcot/sim/overlay.h"

namespace spatialcot::sim {
namespace {

TabletopTask Generated(int level, uint64_t seed) {
  GeneratorOptions o;
  o.level = level;
  o.seed = seed;
  auto t = GenerateTask(o);
  EXPECT_TRUE(t.ok());
  return *t;
}

std::string ReadBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::filesystem::path TempDir() {
  auto d =
      std::filesystem::temp_directory_path() / ("sim_render_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

TEST(CameraTest, ObliqueCameraIsInFrontHighAndSeesTheWholeTable) {
  const TabletopTask t = Generated(3, 1);
  const PinholeCamera cam = TabletopCamera(t.scene);
  const auto [lo, hi] = PolygonBounds(t.scene.table.polygon_T);
  const Vector3 p = cam.X_WC().translation();
  EXPECT_LT(p.y(), lo.y());  // the robot's side
  EXPECT_GT(p.z(), 0.5);
  const Vector3 axis = cam.X_WC().linear().col(2);
  const double down_deg = std::asin(-axis.z()) * 180.0 / M_PI;
  EXPECT_GT(down_deg, 50.0);
  EXPECT_LT(down_deg, 60.0);
  for (const auto& c : t.scene.table.polygon_T) {
    for (const double z : {0.0, 0.25}) {
      const auto xy = cam.ProjectToNormalized(Vector3(c.x(), c.y(), z));
      ASSERT_TRUE(xy.ok());
      EXPECT_TRUE(PinholeCamera::InImage(*xy));
    }
  }
  // Image right = table right, image up = away from the robot.
  const Vector2 l = *cam.ProjectToNormalized(Vector3(-0.3, 0, 0));
  const Vector2 r = *cam.ProjectToNormalized(Vector3(0.3, 0, 0));
  const Vector2 f = *cam.ProjectToNormalized(Vector3(0, -0.3, 0));
  const Vector2 b = *cam.ProjectToNormalized(Vector3(0, 0.3, 0));
  EXPECT_LT(l.x(), r.x());
  EXPECT_LT(b.y(), f.y());
}

TEST(CameraTest, TopDownCameraLooksStraightDown) {
  const TabletopTask t = Generated(1, 2);
  const PinholeCamera cam = TabletopCamera(t.scene, CameraView::kTopDown, 320, 240);
  EXPECT_EQ(cam.width_px(), 320);
  EXPECT_NEAR(cam.X_WC().linear().col(2).z(), -1.0, 1e-12);
  const Vector2 f = *cam.ProjectToNormalized(Vector3(0, -0.3, 0));
  const Vector2 b = *cam.ProjectToNormalized(Vector3(0, 0.3, 0));
  EXPECT_LT(b.y(), f.y());
  EXPECT_NEAR(f.x(), b.x(), 1e-12);
  EXPECT_THROW(TabletopCamera(t.scene, CameraView::kTopDown, 8, 8), std::invalid_argument);
  EXPECT_TRUE(ParseCameraView("top").ok());
  EXPECT_FALSE(ParseCameraView("side").ok());
}

TEST(RenderTest, ExactDepthLabelsAndCloudWithoutNoise) {
  const TabletopTask t = Generated(3, 5);
  for (const CameraView view : {CameraView::kOblique, CameraView::kTopDown}) {
    const PinholeCamera cam = TabletopCamera(t.scene, view, 320, 240);
    RenderOptions ro;
    ro.depth_noise = false;
    const Observation obs = Render(t.scene, cam, ro);
    ASSERT_EQ(obs.cloud.width, 320);
    ASSERT_EQ(obs.cloud.height, 240);
    ASSERT_EQ(obs.cloud.points.size(), 320u * 240u);
    EXPECT_EQ(obs.cloud.frame, "camera");
    EXPECT_TRUE(obs.cloud.organized());
    ASSERT_EQ(obs.labels.size(), t.scene.objects.size());
    int table_points = 0, object_points = 0;
    for (int v = 0; v < 240; ++v) {
      for (int u = 0; u < 320; ++u) {
        const size_t i = size_t(v) * 320 + u;
        const CloudPoint& p = obs.cloud.points[i];
        if (std::isnan(p.z)) continue;
        EXPECT_NEAR(p.z, obs.depth.depth_m[i], 1e-6);
        // Back to the world: on the table top, on an object, or on the floor.
        const Vector3 p_W = cam.X_WC() * Vector3(p.x, p.y, p.z);
        const auto hit = CastRay(t.scene, cam.RayThroughPixel(Vector2(u + 0.5, v + 0.5)));
        ASSERT_TRUE(hit.has_value());
        EXPECT_LT((hit->p_W - p_W).norm(), 1e-4);
        if (p.label == 0 && hit->kind == SceneHit::Kind::kTable && hit->top_surface) {
          EXPECT_NEAR(p_W.z(), 0.0, 1e-4);
          ++table_points;
        }
        if (p.label > 0) {
          ++object_points;
          const TableObject& o = t.scene.objects[p.label - 1];
          EXPECT_EQ(obs.labels[p.label - 1].object_id, o.id);
          // Within the object's vertical extent and near its footprint.
          const double base = t.scene.BaseHeight(o.id);
          EXPECT_GE(p_W.z(), base - 1e-4);
          EXPECT_LE(p_W.z(), base + o.height_m() + 1e-4);
          EXPECT_LE((p_W.head<2>() - o.pose.p()).norm(), o.BoundingRadius() + 1e-4);
          EXPECT_EQ(obs.label_image[i], p.label);
        }
      }
    }
    EXPECT_GT(table_points, 10000);
    EXPECT_GT(object_points, 500);
  }
}

TEST(RenderTest, VisibleObjectTopsCarryTheirLabel) {
  const TabletopTask t = Generated(2, 9);
  const PinholeCamera cam = TabletopCamera(t.scene, CameraView::kTopDown);
  RenderOptions ro;
  ro.depth_noise = false;
  const Observation obs = Render(t.scene, cam, ro);
  for (size_t k = 0; k < t.scene.objects.size(); ++k) {
    const TableObject& o = t.scene.objects[k];
    if (!t.scene.ObjectsOn(o.id).empty()) continue;  // covered by what stands on it
    const double top = t.scene.BaseHeight(o.id) + o.height_m();
    const Vector2 uv = *cam.ProjectToPixel(Vector3(o.pose.x, o.pose.y, top));
    const size_t i = size_t(std::floor(uv.y())) * cam.width_px() + size_t(std::floor(uv.x()));
    EXPECT_EQ(obs.label_image[i], k + 1) << o.id;
    const CategoryInfo& c = GetCategory(o.category);
    // Shaded category colour: same hue order as the category colour (brightest channel kept).
    const uint8_t* px = obs.rgb.at(int(uv.x()), int(uv.y()));
    const int cmax = int(std::max_element(c.rgb.begin(), c.rgb.end()) - c.rgb.begin());
    EXPECT_EQ(px[cmax], *std::max_element(px, px + 3)) << o.id;
  }
}

TEST(RenderTest, DepthNoiseFollowsTheModel) {
  const TabletopTask t = Generated(1, 3);
  const PinholeCamera cam = TabletopCamera(t.scene);
  RenderOptions exact;
  exact.depth_noise = false;
  RenderOptions noisy;
  noisy.seed = 17;
  noisy.noise_sigma_m_at_1m = 0.004;
  const Observation a = Render(t.scene, cam, exact);
  const Observation b = Render(t.scene, cam, noisy);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (size_t i = 0; i < a.depth.depth_m.size(); ++i) {
    const float z = a.depth.depth_m[i];
    if (std::isnan(z) || std::isnan(b.depth.depth_m[i]) || z > 3.0) continue;
    const double e = (b.depth.depth_m[i] - z) / (0.004 * z * z);
    sum += e;
    sum2 += e * e;
    ++n;
  }
  ASSERT_GT(n, 50000);
  EXPECT_NEAR(sum / n, 0.0, 0.02);
  EXPECT_NEAR(std::sqrt(sum2 / n), 1.0, 0.02);
  // The RGB image and the labels do not depend on the noise.
  EXPECT_EQ(a.rgb.data, b.rgb.data);
  EXPECT_EQ(a.label_image, b.label_image);
}

TEST(RenderTest, SameSeedGivesByteIdenticalPngAndPcd) {
  const auto dir = TempDir();
  const TabletopTask t = Generated(4, 21);
  const PinholeCamera cam = TabletopCamera(t.scene);
  RenderOptions ro;
  ro.seed = 5;
  const Observation a = Render(t.scene, cam, ro);
  const Observation b = Render(t.scene, cam, ro);
  ro.seed = 6;
  const Observation c = Render(t.scene, cam, ro);
  ASSERT_TRUE(WritePng(dir / "a.png", a.rgb).ok());
  ASSERT_TRUE(WritePng(dir / "b.png", b.rgb).ok());
  ASSERT_TRUE(WritePcd(dir / "a.pcd", a.cloud).ok());
  ASSERT_TRUE(WritePcd(dir / "b.pcd", b.cloud).ok());
  ASSERT_TRUE(WritePcd(dir / "c.pcd", c.cloud).ok());
  ASSERT_TRUE(WriteDepthPng(dir / "a_d.png", a.depth).ok());
  ASSERT_TRUE(WriteDepthPng(dir / "b_d.png", b.depth).ok());
  EXPECT_EQ(ReadBytes(dir / "a.png"), ReadBytes(dir / "b.png"));
  EXPECT_EQ(ReadBytes(dir / "a.pcd"), ReadBytes(dir / "b.pcd"));
  EXPECT_EQ(ReadBytes(dir / "a_d.png"), ReadBytes(dir / "b_d.png"));
  EXPECT_NE(ReadBytes(dir / "a.pcd"), ReadBytes(dir / "c.pcd"));
  EXPECT_GT(ReadBytes(dir / "a.png").size(), 1000u);
  std::filesystem::remove_all(dir);
}

TEST(OverlayTest, DrawsPointsArrowsTextAndTitle) {
  ImageRgb8 base(200, 100, 40);
  Overlay overlay(base);
  overlay.Point(Vector2(0.25, 0.5), {255, 0, 0}, "cup_1");
  overlay.Arrow(Vector2(0.5, 0.8), Vector2(0.9, 0.8), {0, 255, 0});
  overlay.Text(Vector2(0.05, 0.95), "text", {0, 0, 255});
  overlay.Title("Put the cup on the plate.");
  const ImageRgb8 out = overlay.Finish();
  ASSERT_EQ(out.width, 200);
  ASSERT_EQ(out.height, 100);
  const uint8_t* dot = out.at(50, 50);
  EXPECT_EQ(dot[0], 255);
  EXPECT_EQ(dot[1], 0);
  const uint8_t* arrow = out.at(140, 80);
  EXPECT_EQ(arrow[1], 255);
  EXPECT_EQ(arrow[0], 0);
  // The title banner darkens the top rows; untouched pixels keep the base.
  EXPECT_LT(out.at(199, 2)[0], 40);
  EXPECT_EQ(out.at(150, 40)[0], 40);
  EXPECT_THROW(overlay.Finish(), std::logic_error);
  const ImageRgb8 empty;
  EXPECT_THROW(Overlay{empty}, std::invalid_argument);
}

TEST(RenderTest, LabelImageColoursEveryInstance) {
  const TabletopTask t = Generated(2, 4);
  RenderOptions ro;
  ro.depth_noise = false;
  const Observation obs =
      Render(t.scene, TabletopCamera(t.scene, CameraView::kOblique, 160, 120), ro);
  const ImageRgb8 labels = LabelImage(obs);
  EXPECT_EQ(labels.width, 160);
  for (size_t i = 0; i < obs.label_image.size(); ++i) {
    const uint8_t* p = &labels.data[i * 3];
    EXPECT_EQ(obs.label_image[i] == 0, p[0] == 0 && p[1] == 0 && p[2] == 0);
  }
}

}  // namespace
}  // namespace spatialcot::sim
