// The image files of a data set (docs/datagen.md, "Images"). PNG is written by this module: each
// row filtered with Paeth, compressed with zlib's run-length strategy in bands of 16 rows that
// are compressed independently, one zlib stream. So an edited copy of an image (a view with a
// drawing on it) is encoded by compressing again only the bands its changed rows touch, and
// gives the bytes the copy encoded from scratch gives. JPEG is stb's baseline encoder (core's
// EncodeJpeg), always encoded whole. Private to datagen.
#pragma once

#include <cstdint>
#include <vector>

#include "spatialcot/core/image.h"
#include "spatialcot/core/status.h"
#include "spatialcot/datagen/alignment.h"

namespace spatialcot::datagen::internal {

/// The manifest's name of the PNG encoding ("png_encoder"; data sets without it were written
/// with stb's PNG encoder before 2026-12-23).
inline constexpr const char* kPngEncoder = "paeth-zlib-rle-16-row-bands";

/// An encoded image and the parts it is made of.
struct EncodedImage {
  ImageFormat format = ImageFormat::kPng;
  int width = 0;
  int height = 0;
  /// The file.
  std::vector<uint8_t> bytes;
  /// PNG: per band of rows, its filtered rows compressed (raw deflate, ending byte-aligned),
  /// their Adler-32 and length.
  std::vector<std::vector<uint8_t>> bands;
  std::vector<uint32_t> band_adler;
  std::vector<size_t> band_raw_bytes;
};

/// The image encoded as the options say (kInvalidArgument for a bad image or quality).
Result<EncodedImage> EncodeImageParts(ImageFormat format, int jpeg_quality, const ImageRgb8& image);

/// `edited`, a copy of `base_image` (encoded as `base`) with some pixels changed, encoded: the
/// bytes of EncodeImageParts(base.format, jpeg_quality, edited), compressing again only the
/// bands with a changed row (PNG; JPEG is encoded whole).
Result<EncodedImage> EncodeEditedImage(const EncodedImage& base, const ImageRgb8& base_image,
                                       const ImageRgb8& edited, int jpeg_quality);

}  // namespace spatialcot::datagen::internal
