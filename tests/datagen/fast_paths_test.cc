// The generator's fast paths give the numbers, pixels and bytes of the code they stand in for:
// the bucketed distance field equals solvers::GridDistanceField bit for bit; an edited image
// encoded band by band gives the bytes of encoding it whole, and decodes to its pixels.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include <stb_image.h>

#include "../../datagen/src/geodesic.h"
#include "../../datagen/src/house_frame.h"
#include "../../datagen/src/image_codec.h"
#include "../../datagen/src/table_render.h"
#include "../../datagen/src/views.h"
#include "../data_files.h"
#include "spatialcot/sim/house.h"
#include "spatialcot/sim/house_episodes.h"
#include "spatialcot/sim/house_map.h"
#include "spatialcot/sim/generator.h"
#include "spatialcot/sim/overlay.h"
#include "spatialcot/sim/render.h"

namespace spatialcot::datagen::internal {
namespace {

TEST(DatagenFastPathsTest, FastFieldEqualsTheSolversField) {
  SPATIALCOT_DATA_OR_SKIP(houses, "houses/procthor/tiny-val.jsonl.gz");
  SPATIALCOT_DATA_OR_SKIP(assets, "houses/procthor/asset-database.json");
  const Result<sim::AssetDatabase> db = sim::AssetDatabase::Read(assets);
  ASSERT_TRUE(db.ok()) << db.status().message();
  const Result<sim::HouseFile> file = sim::ReadHouseFile(houses, *db);
  ASSERT_TRUE(file.ok()) << file.status().message();
  int fields = 0;
  double slow_s = 0.0;
  double fast_s = 0.0;
  for (const sim::House& house : file->houses) {
    const sim::HouseMap map = sim::HouseMap::Build(house);
    const DistanceField::Moves moves(map.grid());
    for (const std::string& type : sim::DefaultObjectNavTargetTypes()) {
      const std::vector<solvers::GridCell> goals = map.GoalCells(type);
      if (goals.empty()) continue;
      const auto t0 = std::chrono::steady_clock::now();
      const solvers::GridDistanceField slow = map.DistanceFrom(goals);
      const auto t1 = std::chrono::steady_clock::now();
      const DistanceField fast(moves, goals);
      const auto t2 = std::chrono::steady_clock::now();
      slow_s += std::chrono::duration<double>(t1 - t0).count();
      fast_s += std::chrono::duration<double>(t2 - t1).count();
      ++fields;
      int differ = 0;
      for (int row = -1; row <= map.height(); ++row) {
        for (int col = -1; col <= map.width(); ++col) {
          const solvers::GridCell c{col, row};
          // Bit for bit: == on doubles (infinity equals infinity).
          if (!(slow.Distance(c) == fast.Distance(c))) ++differ;
        }
      }
      EXPECT_EQ(differ, 0) << "house " << house.index << " " << type;
      // Stopped once the needed cells are final: exact there.
      std::vector<solvers::GridCell> needed;
      for (int k = 0; k < 40; ++k) {
        needed.push_back({(k * 37) % map.width(), (k * 53) % map.height()});
      }
      const DistanceField part(moves, goals, &needed);
      for (const solvers::GridCell& c : needed) {
        EXPECT_TRUE(slow.Distance(c) == part.Distance(c)) << "house " << house.index << " " << type;
      }
    }
  }
  EXPECT_GT(fields, 20);
  std::printf("%d fields: solvers %.1f ms, bucketed %.1f ms each\n", fields,
              1e3 * slow_s / fields, 1e3 * fast_s / fields);
}

TEST(DatagenFastPathsTest, UniformWithinIsTheWindowTest) {
  // Blobs of a few keys; every radius against the definition: the (2r + 1)^2 window is inside
  // the image and shows one key.
  for (int seed = 0; seed < 6; ++seed) {
    const int w = 23 + 7 * seed;
    const int h = 17 + 5 * seed;
    std::vector<uint32_t> key(static_cast<size_t>(w) * h);
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        key[static_cast<size_t>(v) * w + u] =
            static_cast<uint32_t>(((u / (3 + seed)) * 7 + (v / (2 + seed % 3)) * 3 + (u * v) % 5 / 4) % 4);
      }
    }
    for (int radius = 0; radius <= 4; ++radius) {
      const std::vector<uint8_t> fast = UniformWithin(key, w, h, radius);
      for (int v = 0; v < h; ++v) {
        for (int u = 0; u < w; ++u) {
          bool ok = u - radius >= 0 && v - radius >= 0 && u + radius < w && v + radius < h;
          for (int dv = -radius; dv <= radius && ok; ++dv) {
            for (int du = -radius; du <= radius && ok; ++du) {
              ok = key[static_cast<size_t>(v + dv) * w + u + du] == key[static_cast<size_t>(v) * w + u];
            }
          }
          ASSERT_EQ(fast[static_cast<size_t>(v) * w + u], ok ? 1 : 0)
              << "seed " << seed << " radius " << radius << " at " << u << ", " << v;
        }
      }
    }
  }
}

TEST(DatagenFastPathsTest, TheHouseFrameIsSimsFrame) {
  SPATIALCOT_DATA_OR_SKIP(houses, "houses/procthor/tiny-val.jsonl.gz");
  SPATIALCOT_DATA_OR_SKIP(assets, "houses/procthor/asset-database.json");
  const Result<sim::AssetDatabase> db = sim::AssetDatabase::Read(assets);
  ASSERT_TRUE(db.ok()) << db.status().message();
  const Result<sim::HouseFile> file = sim::ReadHouseFile(houses, *db);
  ASSERT_TRUE(file.ok()) << file.status().message();
  int frames = 0;
  for (size_t i = 0; i < file->houses.size(); i += 3) {
    const sim::HouseScene scene = sim::HouseScene::Build(file->houses[i]);
    const sim::HouseMap map = sim::HouseMap::Build(file->houses[i]);
    const std::vector<solvers::GridCell> cells = map.NavigableCells();
    for (size_t k = 0; k < 3 && !cells.empty(); ++k) {
      sim::HouseAgentPose pose;
      pose.p_F = map.CellCentre(cells[(k * 7919 + i * 104729) % cells.size()]);
      pose.yaw_rad = 0.9 * static_cast<double>(k) - 1.3;
      pose.tilt_rad = k == 1 ? -0.5235987755982988 : 0.0;
      sim::HouseRenderOptions r;
      r.depth_noise = false;
      r.camera.width_px = k == 2 ? 320 : 640;
      r.camera.height_px = k == 2 ? 240 : 480;
      const sim::HouseObservation slow = sim::RenderHouse(scene, pose, r);
      const sim::HouseObservation fast = RenderHouseFrame(scene, pose, r);
      EXPECT_EQ(fast.rgb.data, slow.rgb.data) << "house " << i << " pose " << k;
      EXPECT_EQ(fast.label_image, slow.label_image) << "house " << i << " pose " << k;
      EXPECT_EQ(fast.category_image, slow.category_image) << "house " << i << " pose " << k;
      EXPECT_EQ(fast.camera.X_WC().matrix(), slow.camera.X_WC().matrix());
      ++frames;
    }
  }
  EXPECT_GT(frames, 5);
}

TEST(DatagenFastPathsTest, PixelRaysAreTheCamerasRays) {
  sim::GeneratorOptions g;
  g.level = 3;
  const Result<TabletopTask> task = sim::GenerateTask(g);
  ASSERT_TRUE(task.ok());
  for (const sim::CameraView view : {sim::CameraView::kOblique, sim::CameraView::kTopDown}) {
    for (const int w : {640, 320, 97}) {
      const PinholeCamera camera = sim::TabletopCamera(task->scene, view, w, w * 3 / 4);
      const PixelRays rays(camera);
      int differ = 0;
      std::vector<double> dx(static_cast<size_t>(w)), dy(dx.size()), dz(dx.size());
      for (int v = 0; v < camera.height_px(); ++v) {
        rays.Row(v, dx.data(), dy.data(), dz.data());
        for (int u = 0; u < camera.width_px(); ++u) {
          const Ray ray = camera.RayThroughPixel(Vector2(u + 0.5, v + 0.5));
          const Vector3 d = rays.Direction(u, v);
          const size_t i = static_cast<size_t>(u);
          if (!(d.x() == ray.direction.x() && d.y() == ray.direction.y() &&
                d.z() == ray.direction.z() && rays.origin() == ray.origin && dx[i] == d.x() &&
                dy[i] == d.y() && dz[i] == d.z())) {
            ++differ;
          }
        }
      }
      EXPECT_EQ(differ, 0) << w;
      // Through the normalized centres, as NormalizedToPlane casts them.
      const PixelRays normalized(camera, camera.width_px(), camera.height_px());
      int differ_normalized = 0;
      for (int v = 0; v < camera.height_px(); ++v) {
        for (int u = 0; u < camera.width_px(); ++u) {
          const Vector2 xy((u + 0.5) / camera.width_px(), (v + 0.5) / camera.height_px());
          const Ray ray = camera.RayThroughNormalized(xy);
          if (!(normalized.Direction(u, v) == ray.direction)) ++differ_normalized;
        }
      }
      EXPECT_EQ(differ_normalized, 0) << w;
    }
  }
}

TEST(DatagenFastPathsTest, TheTableRendererDrawsSimsPixels) {
  int frames = 0;
  double slow_s = 0.0;
  double fast_s = 0.0;
  for (int level = 1; level <= 4; ++level) {
    for (uint64_t seed = 0; seed < 12; ++seed) {
      sim::GeneratorOptions g;
      g.level = level;
      g.seed = 1000 * seed + 17;
      const Result<TabletopTask> task = sim::GenerateTask(g);
      if (!task.ok()) continue;
      std::vector<TabletopScene> scenes = {task->scene};
      if (task->reference_layout) scenes.push_back(*task->reference_layout);
      for (const TabletopScene& scene : scenes) {
        const bool big = seed % 3 == 0;
        const PinholeCamera camera = sim::TabletopCamera(
            scene, seed % 4 == 1 ? sim::CameraView::kTopDown : sim::CameraView::kOblique,
            big ? 640 : 320, big ? 480 : 240);
        sim::RenderOptions r;
        r.depth_noise = seed % 2 == 0;
        r.draw_floor = seed % 5 != 2;
        const auto t0 = std::chrono::steady_clock::now();
        const sim::Observation slow = sim::Render(scene, camera, r);
        const auto t1 = std::chrono::steady_clock::now();
        const TableFrame fast = RenderTable(scene, camera, r.draw_floor);
        const auto t2 = std::chrono::steady_clock::now();
        if (big) {
          slow_s += std::chrono::duration<double>(t1 - t0).count();
          fast_s += std::chrono::duration<double>(t2 - t1).count();
          ++frames;
        }
        EXPECT_EQ(fast.rgb.data, slow.rgb.data) << "level " << level << " seed " << g.seed;
        EXPECT_EQ(fast.label_image, slow.label_image) << "level " << level << " seed " << g.seed;
      }
    }
  }
  ASSERT_GT(frames, 0);
  std::printf("%d frames of 640 x 480: sim::Render %.1f ms, RenderTable %.1f ms each\n", frames,
              1e3 * slow_s / frames, 1e3 * fast_s / frames);
}

ImageRgb8 Decode(const std::vector<uint8_t>& bytes) {
  int w = 0;
  int h = 0;
  int n = 0;
  uint8_t* p = stbi_load_from_memory(bytes.data(), static_cast<int>(bytes.size()), &w, &h, &n, 3);
  ImageRgb8 image;
  if (p == nullptr) return image;
  image = ImageRgb8(w, h);
  std::copy(p, p + image.data.size(), image.data.begin());
  stbi_image_free(p);
  return image;
}

TEST(DatagenFastPathsTest, AnEditedImageEncodesToTheBytesOfEncodingItWhole) {
  // A picture with flat areas, gradients and noise, 37 rows high (the last band is short).
  ImageRgb8 base(53, 37);
  for (int v = 0; v < base.height; ++v) {
    for (int u = 0; u < base.width; ++u) {
      uint8_t* px = base.at(u, v);
      px[0] = static_cast<uint8_t>(u < 20 ? 90 : 4 * u);
      px[1] = static_cast<uint8_t>(v * 7);
      px[2] = static_cast<uint8_t>((u * 131 + v * 71) % 251);
    }
  }
  const Result<EncodedImage> plain = EncodeImageParts(ImageFormat::kPng, 90, base);
  ASSERT_TRUE(plain.ok()) << plain.status().message();
  const ImageRgb8 decoded = Decode(plain->bytes);
  EXPECT_EQ(decoded.width, base.width);
  EXPECT_EQ(decoded.data, base.data);
  // Drawings that change rows in one band, across a band boundary, the first and last rows.
  sim::Overlay dot(base);
  dot.Point(Vector2(0.5, 0.5), {230, 40, 40}, "subgoal");
  sim::Overlay arrow(base);
  arrow.Arrow(Vector2(0.1, 0.05), Vector2(0.9, 0.97), {230, 40, 40});
  ImageRgb8 rows = base;
  rows.at(3, 0)[1] = 1;
  rows.at(5, 15)[0] = 2;  // the last row of band 0: band 1 changes too (Paeth reads the row above)
  rows.at(7, 36)[2] = 3;
  for (const ImageRgb8& edited : {dot.Finish(), arrow.Finish(), rows, base}) {
    const Result<EncodedImage> whole = EncodeImageParts(ImageFormat::kPng, 90, edited);
    const Result<EncodedImage> banded = EncodeEditedImage(*plain, base, edited);
    ASSERT_TRUE(whole.ok() && banded.ok());
    EXPECT_EQ(banded->bytes, whole->bytes);
    EXPECT_EQ(Decode(banded->bytes).data, edited.data);
  }
}

TEST(DatagenFastPathsTest, JpegRowsDecodeToStbsPixelsAndEditsEncodeAsWholes) {
  // A rendered view (the quality stb subsamples at, and one it does not), 37 rows high in
  // one case (the last MCU row is short, padded with the last row).
  sim::GeneratorOptions g;
  g.level = 3;
  const Result<TabletopTask> task = sim::GenerateTask(g);
  ASSERT_TRUE(task.ok());
  for (const int w : {320, 53}) {
    const PinholeCamera camera =
        sim::TabletopCamera(task->scene, sim::CameraView::kOblique, w, w == 53 ? 37 : 240);
    const ImageRgb8 base = RenderTable(task->scene, camera).rgb;
    for (const int quality : {90, 95, 40}) {
      const Result<EncodedImage> plain = EncodeImageParts(ImageFormat::kJpeg, quality, base);
      ASSERT_TRUE(plain.ok()) << plain.status().message();
      // The same coefficients as stb's file: both decode to the same pixels.
      const ImageRgb8 ours = Decode(plain->bytes);
      const ImageRgb8 stb = Decode(*EncodeJpeg(base, quality));
      ASSERT_EQ(ours.width, base.width);
      ASSERT_EQ(ours.height, base.height);
      EXPECT_EQ(ours.data, stb.data) << w << " q" << quality;
      sim::Overlay arrow(base);
      arrow.Arrow(Vector2(0.2, 0.3), Vector2(0.7, 0.6), {230, 40, 40});
      sim::Overlay dot(base);
      dot.Point(Vector2(0.5, 0.98), {230, 40, 40}, "subgoal");
      for (const ImageRgb8& edited : {arrow.Finish(), dot.Finish(), base}) {
        const Result<EncodedImage> whole = EncodeImageParts(ImageFormat::kJpeg, quality, edited);
        const Result<EncodedImage> rows = EncodeEditedImage(*plain, base, edited);
        ASSERT_TRUE(whole.ok() && rows.ok());
        EXPECT_EQ(rows->bytes, whole->bytes) << w << " q" << quality;
        EXPECT_EQ(Decode(rows->bytes).data, Decode(*EncodeJpeg(edited, quality)).data);
      }
    }
  }
}

}  // namespace
}  // namespace spatialcot::datagen::internal
