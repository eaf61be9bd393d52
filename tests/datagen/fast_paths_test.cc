// The generator's fast paths give the numbers, pixels and bytes of the code they stand in for:
// the bucketed distance field equals solvers::GridDistanceField bit for bit; an edited image
// encoded band by band gives the bytes of encoding it whole, and decodes to its pixels.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include <stb_image.h>

#include "../../datagen/src/geodesic.h"
#include "../../datagen/src/image_codec.h"
#include "../data_files.h"
#include "spatialcot/sim/house.h"
#include "spatialcot/sim/house_episodes.h"
#include "spatialcot/sim/house_map.h"
#include "spatialcot/sim/overlay.h"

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
    }
  }
  EXPECT_GT(fields, 20);
  std::printf("%d fields: solvers %.1f ms, bucketed %.1f ms each\n", fields,
              1e3 * slow_s / fields, 1e3 * fast_s / fields);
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
    const Result<EncodedImage> banded = EncodeEditedImage(*plain, base, edited, 90);
    ASSERT_TRUE(whole.ok() && banded.ok());
    EXPECT_EQ(banded->bytes, whole->bytes);
    EXPECT_EQ(Decode(banded->bytes).data, edited.data);
  }
  // JPEG is encoded whole: the same bytes as core's encoder.
  const Result<EncodedImage> jpeg = EncodeImageParts(ImageFormat::kJpeg, 85, base);
  ASSERT_TRUE(jpeg.ok());
  EXPECT_EQ(jpeg->bytes, *EncodeJpeg(base, 85));
}

}  // namespace
}  // namespace spatialcot::datagen::internal
