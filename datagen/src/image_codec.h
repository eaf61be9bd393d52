// The image files of a data set (docs/datagen.md, "Images"), written by this module in bands of
// rows that are encoded independently. PNG: each row filtered with Paeth, bands of 16 rows
// compressed apart with zlib's run-length strategy, one zlib stream. JPEG: stb's baseline
// encoder (its tables, DCT and sampling) with a restart marker after every row of MCUs
// (jpeg_rows.h). So an edited copy of an image (a view with a drawing on it) is encoded by
// encoding again only the bands its changed rows touch, and gives the bytes the copy encoded
// from scratch gives. Private to datagen.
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
/// The manifest's name of the JPEG encoding ("jpeg_encoder"; data sets without it were written
/// with core's EncodeJpeg, stb's, without restart markers).
inline constexpr const char* kJpegEncoder = "stb-baseline-restart-per-mcu-row";

/// An encoded image and the parts it is made of.
struct EncodedImage {
  ImageFormat format = ImageFormat::kPng;
  int width = 0;
  int height = 0;
  /// The file.
  std::vector<uint8_t> bytes;
  /// JPEG: the quality, and everything before the entropy-coded rows.
  int jpeg_quality = 0;
  std::vector<uint8_t> jpeg_header;
  /// Per band of rows: PNG, its filtered rows compressed (raw deflate, ending byte-aligned),
  /// their Adler-32 and length; JPEG, its row of MCUs entropy-coded.
  std::vector<std::vector<uint8_t>> bands;
  std::vector<uint32_t> band_adler;
  std::vector<size_t> band_raw_bytes;
};

/// The image encoded as the options say (kInvalidArgument for a bad image or quality).
Result<EncodedImage> EncodeImageParts(ImageFormat format, int jpeg_quality, const ImageRgb8& image);

/// `edited`, a copy of `base_image` (encoded as `base`) with some pixels changed, encoded: the
/// bytes of EncodeImageParts(base.format, base.jpeg_quality, edited), encoding again only the
/// bands with a changed row.
Result<EncodedImage> EncodeEditedImage(const EncodedImage& base, const ImageRgb8& base_image,
                                       const ImageRgb8& edited);

}  // namespace spatialcot::datagen::internal
