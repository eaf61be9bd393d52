#include "image_codec.h"

#include <zlib.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string>

#include "jpeg_rows.h"

namespace spatialcot::datagen::internal {
namespace {

constexpr int kBandRows = 16;
constexpr uint8_t kPaeth = 4;

bool SizeMatches(const ImageRgb8& image) {
  return image.width > 0 && image.height > 0 &&
         image.data.size() == static_cast<size_t>(image.width) * image.height * 3;
}

// Row `row` filtered with Paeth (PNG's filter type 4; the row above the first is zeros) into
// out[0 .. 1 + 3 * width): the filter byte, then the bytes. Written without branches, so that
// the compiler vectorizes it.
__attribute__((target_clones("avx2", "default"))) void PaethRow(const ImageRgb8& image, int row,
                                                                 uint8_t* out) {
  const size_t stride = static_cast<size_t>(image.width) * 3;
  const uint8_t* cur = image.data.data() + row * stride;
  out[0] = kPaeth;
  uint8_t* o = out + 1;
  if (row == 0) {
    // b = c = 0: the predictor is a (the byte to the left).
    for (size_t i = 0; i < 3; ++i) o[i] = cur[i];
    for (size_t i = 3; i < stride; ++i) o[i] = static_cast<uint8_t>(cur[i] - cur[i - 3]);
    return;
  }
  const uint8_t* up = cur - stride;
  // The first pixel: a = c = 0, the predictor is b.
  for (size_t i = 0; i < 3; ++i) o[i] = static_cast<uint8_t>(cur[i] - up[i]);
  for (size_t i = 3; i < stride; ++i) {
    const int a = cur[i - 3];
    const int b = up[i];
    const int c = up[i - 3];
    const int pa = std::abs(b - c);
    const int pb = std::abs(a - c);
    const int pc = std::abs(a + b - 2 * c);
    const int pred = (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
    o[i] = static_cast<uint8_t>(cur[i] - pred);
  }
}

void PutU32(std::vector<uint8_t>& out, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<uint8_t>(v >> s));
}

// The chunk's length, type, data and CRC.
void PutChunk(std::vector<uint8_t>& out, const char type[4], const uint8_t* data, size_t size) {
  PutU32(out, static_cast<uint32_t>(size));
  const size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data, data + size);
  const uLong crc = crc32(0L, out.data() + start, static_cast<uInt>(out.size() - start));
  PutU32(out, static_cast<uint32_t>(crc));
}

// A raw deflate compressor reset for each band: a band's bytes depend on its rows alone.
class BandCompressor {
 public:
  BandCompressor() {
    ok_ = deflateInit2(&z_, 1, Z_DEFLATED, -15, 8, Z_RLE) == Z_OK;
  }
  ~BandCompressor() {
    if (ok_) deflateEnd(&z_);
  }
  BandCompressor(const BandCompressor&) = delete;
  BandCompressor& operator=(const BandCompressor&) = delete;

  // Band `band` of `image`: filtered, compressed (ending with a sync flush, or as the last
  // block of the stream), its Adler-32 and length.
  Status Compress(const ImageRgb8& image, int band, std::vector<uint8_t>& out, uint32_t& adler,
                  size_t& raw_bytes) {
    if (!ok_) return InternalError("zlib: deflateInit2 failed");
    const size_t row_bytes = 1 + static_cast<size_t>(image.width) * 3;
    const int first = band * kBandRows;
    const int end = std::min(image.height, first + kBandRows);
    raw_.resize(row_bytes * static_cast<size_t>(end - first));
    for (int r = first; r < end; ++r) PaethRow(image, r, raw_.data() + (r - first) * row_bytes);
    raw_bytes = raw_.size();
    adler = static_cast<uint32_t>(adler32(1L, raw_.data(), static_cast<uInt>(raw_.size())));
    if (deflateReset(&z_) != Z_OK) return InternalError("zlib: deflateReset failed");
    out.resize(deflateBound(&z_, static_cast<uLong>(raw_.size())) + 16);
    z_.next_in = raw_.data();
    z_.avail_in = static_cast<uInt>(raw_.size());
    z_.next_out = out.data();
    z_.avail_out = static_cast<uInt>(out.size());
    const bool last = end == image.height;
    const int rc = deflate(&z_, last ? Z_FINISH : Z_SYNC_FLUSH);
    if (rc != (last ? Z_STREAM_END : Z_OK) || z_.avail_in != 0) {
      return InternalError("zlib: deflate failed");
    }
    out.resize(out.size() - z_.avail_out);
    return Status();
  }

 private:
  z_stream z_{};
  bool ok_ = false;
  std::vector<uint8_t> raw_;
};

// The PNG file of the bands: signature, IHDR, one IDAT (zlib header, the bands, the Adler-32 of
// all filtered rows), IEND.
std::vector<uint8_t> AssemblePng(const EncodedImage& e) {
  size_t compressed = 0;
  for (const auto& b : e.bands) compressed += b.size();
  std::vector<uint8_t> idat;
  idat.reserve(compressed + 6);
  idat.push_back(0x78);  // deflate, 32K window
  idat.push_back(0x01);  // no preset dictionary, fastest; (0x78 * 256 + 0x01) % 31 == 0
  uLong adler = 1L;
  for (size_t i = 0; i < e.bands.size(); ++i) {
    idat.insert(idat.end(), e.bands[i].begin(), e.bands[i].end());
    adler = adler32_combine(adler, e.band_adler[i], static_cast<z_off_t>(e.band_raw_bytes[i]));
  }
  PutU32(idat, static_cast<uint32_t>(adler));
  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  png.reserve(idat.size() + 64);
  std::vector<uint8_t> ihdr;
  PutU32(ihdr, static_cast<uint32_t>(e.width));
  PutU32(ihdr, static_cast<uint32_t>(e.height));
  // 8 bits, RGB, deflate, adaptive filtering, no interlace.
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});
  PutChunk(png, "IHDR", ihdr.data(), ihdr.size());
  PutChunk(png, "IDAT", idat.data(), idat.size());
  PutChunk(png, "IEND", nullptr, 0);
  return png;
}

Result<EncodedImage> EncodePngParts(const ImageRgb8& image) {
  EncodedImage e;
  e.format = ImageFormat::kPng;
  e.width = image.width;
  e.height = image.height;
  const int bands = (image.height + kBandRows - 1) / kBandRows;
  e.bands.resize(static_cast<size_t>(bands));
  e.band_adler.resize(e.bands.size());
  e.band_raw_bytes.resize(e.bands.size());
  BandCompressor z;
  for (int b = 0; b < bands; ++b) {
    const size_t i = static_cast<size_t>(b);
    SPATIALCOT_RETURN_IF_ERROR(z.Compress(image, b, e.bands[i], e.band_adler[i], e.band_raw_bytes[i]));
  }
  e.bytes = AssemblePng(e);
  return e;
}

Result<EncodedImage> EncodeJpegParts(const ImageRgb8& image, int quality) {
  if (quality < 1 || quality > 100) {
    return InvalidArgumentError("EncodeImage: JPEG quality " + std::to_string(quality) +
                                " is outside 1..100");
  }
  EncodedImage e;
  e.format = ImageFormat::kJpeg;
  e.width = image.width;
  e.height = image.height;
  e.jpeg_quality = quality;
  e.jpeg_header = JpegHeader(image.width, image.height, quality);
  e.bands.resize(static_cast<size_t>(JpegMcuRows(image.height, quality)));
  for (size_t m = 0; m < e.bands.size(); ++m) {
    JpegMcuRow(image, quality, static_cast<int>(m), e.bands[m]);
  }
  e.bytes = JpegAssemble(e.jpeg_header, e.bands);
  return e;
}

}  // namespace

Result<EncodedImage> EncodeImageParts(ImageFormat format, int jpeg_quality, const ImageRgb8& image) {
  if (!SizeMatches(image)) {
    return InvalidArgumentError("EncodeImage: image size and data do not match");
  }
  if (format == ImageFormat::kPng) return EncodePngParts(image);
  return EncodeJpegParts(image, jpeg_quality);
}

Result<EncodedImage> EncodeEditedImage(const EncodedImage& base, const ImageRgb8& base_image,
                                       const ImageRgb8& edited) {
  if (!SizeMatches(edited) || edited.width != base_image.width ||
      edited.height != base_image.height || base.width != edited.width ||
      base.height != edited.height) {
    return InvalidArgumentError("EncodeEditedImage: the edited image is not the base's size");
  }
  const bool png = base.format == ImageFormat::kPng;
  // Rows per band; a PNG row's filter also reads the row above, so a changed row changes the
  // band of the row below it too.
  const int band_rows = png ? kBandRows : JpegMcuHeight(base.jpeg_quality);
  EncodedImage e = base;
  const size_t stride = static_cast<size_t>(edited.width) * 3;
  std::vector<uint8_t> redo(e.bands.size(), 0);
  for (int r = 0; r < edited.height; ++r) {
    if (std::memcmp(edited.data.data() + r * stride, base_image.data.data() + r * stride, stride) ==
        0) {
      continue;
    }
    redo[static_cast<size_t>(r / band_rows)] = 1;
    if (png && r + 1 < edited.height) redo[static_cast<size_t>((r + 1) / band_rows)] = 1;
  }
  if (std::find(redo.begin(), redo.end(), 1) == redo.end()) return e;
  if (!png) {
    for (size_t m = 0; m < redo.size(); ++m) {
      if (redo[m]) JpegMcuRow(edited, base.jpeg_quality, static_cast<int>(m), e.bands[m]);
    }
    e.bytes = JpegAssemble(e.jpeg_header, e.bands);
    return e;
  }
  BandCompressor z;
  for (size_t b = 0; b < redo.size(); ++b) {
    if (!redo[b]) continue;
    SPATIALCOT_RETURN_IF_ERROR(z.Compress(edited, static_cast<int>(b), e.bands[b], e.band_adler[b],
                                          e.band_raw_bytes[b]));
  }
  e.bytes = AssemblePng(e);
  return e;
}

}  // namespace spatialcot::datagen::internal
