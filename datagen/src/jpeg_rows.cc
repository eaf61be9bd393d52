// Baseline JPEG with a restart marker after every row of MCUs, for image_codec.cc: stb_image_write's
// encoder (its quality scaling, quantization tables, AAN float DCT, 4:2:0 sampling up to quality
// 90, the standard Huffman tables), the same coefficients, so a file decodes to the pixels stb's
// own file of the image decodes to. Each MCU row is coded from zero DC predictions and ends
// byte-aligned: its bytes depend on its pixels alone.
#include "jpeg_rows.h"

#include <algorithm>
#include <array>
#include <initializer_list>
#include <mutex>

namespace spatialcot::datagen::internal {
namespace {

constexpr uint8_t kZigZag[64] = {0,  1,  5,  6,  14, 15, 27, 28, 2,  4,  7,  13, 16, 26, 29, 42,
                                 3,  8,  12, 17, 25, 30, 41, 43, 9,  11, 18, 24, 31, 40, 44, 53,
                                 10, 19, 23, 32, 39, 45, 52, 54, 20, 22, 33, 38, 46, 51, 55, 60,
                                 21, 34, 37, 47, 50, 56, 59, 61, 35, 36, 48, 49, 57, 58, 62, 63};

// The standard tables (ITU T.81 Annex K), as stb writes them.
constexpr uint8_t kDcLumBits[16] = {0, 1, 5, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0};
constexpr uint8_t kDcLumValues[12] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
constexpr uint8_t kAcLumBits[16] = {0, 2, 1, 3, 3, 2, 4, 3, 5, 5, 4, 4, 0, 0, 1, 0x7d};
constexpr uint8_t kAcLumValues[162] = {
    0x01, 0x02, 0x03, 0x00, 0x04, 0x11, 0x05, 0x12, 0x21, 0x31, 0x41, 0x06, 0x13, 0x51, 0x61, 0x07,
    0x22, 0x71, 0x14, 0x32, 0x81, 0x91, 0xa1, 0x08, 0x23, 0x42, 0xb1, 0xc1, 0x15, 0x52, 0xd1, 0xf0,
    0x24, 0x33, 0x62, 0x72, 0x82, 0x09, 0x0a, 0x16, 0x17, 0x18, 0x19, 0x1a, 0x25, 0x26, 0x27, 0x28,
    0x29, 0x2a, 0x34, 0x35, 0x36, 0x37, 0x38, 0x39, 0x3a, 0x43, 0x44, 0x45, 0x46, 0x47, 0x48, 0x49,
    0x4a, 0x53, 0x54, 0x55, 0x56, 0x57, 0x58, 0x59, 0x5a, 0x63, 0x64, 0x65, 0x66, 0x67, 0x68, 0x69,
    0x6a, 0x73, 0x74, 0x75, 0x76, 0x77, 0x78, 0x79, 0x7a, 0x83, 0x84, 0x85, 0x86, 0x87, 0x88, 0x89,
    0x8a, 0x92, 0x93, 0x94, 0x95, 0x96, 0x97, 0x98, 0x99, 0x9a, 0xa2, 0xa3, 0xa4, 0xa5, 0xa6, 0xa7,
    0xa8, 0xa9, 0xaa, 0xb2, 0xb3, 0xb4, 0xb5, 0xb6, 0xb7, 0xb8, 0xb9, 0xba, 0xc2, 0xc3, 0xc4, 0xc5,
    0xc6, 0xc7, 0xc8, 0xc9, 0xca, 0xd2, 0xd3, 0xd4, 0xd5, 0xd6, 0xd7, 0xd8, 0xd9, 0xda, 0xe1, 0xe2,
    0xe3, 0xe4, 0xe5, 0xe6, 0xe7, 0xe8, 0xe9, 0xea, 0xf1, 0xf2, 0xf3, 0xf4, 0xf5, 0xf6, 0xf7, 0xf8,
    0xf9, 0xfa};
constexpr uint8_t kDcChromBits[16] = {0, 3, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0};
constexpr uint8_t kDcChromValues[12] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
constexpr uint8_t kAcChromBits[16] = {0, 2, 1, 2, 4, 4, 3, 4, 7, 5, 4, 4, 0, 1, 2, 0x77};
constexpr uint8_t kAcChromValues[162] = {
    0x00, 0x01, 0x02, 0x03, 0x11, 0x04, 0x05, 0x21, 0x31, 0x06, 0x12, 0x41, 0x51, 0x07, 0x61, 0x71,
    0x13, 0x22, 0x32, 0x81, 0x08, 0x14, 0x42, 0x91, 0xa1, 0xb1, 0xc1, 0x09, 0x23, 0x33, 0x52, 0xf0,
    0x15, 0x62, 0x72, 0xd1, 0x0a, 0x16, 0x24, 0x34, 0xe1, 0x25, 0xf1, 0x17, 0x18, 0x19, 0x1a, 0x26,
    0x27, 0x28, 0x29, 0x2a, 0x35, 0x36, 0x37, 0x38, 0x39, 0x3a, 0x43, 0x44, 0x45, 0x46, 0x47, 0x48,
    0x49, 0x4a, 0x53, 0x54, 0x55, 0x56, 0x57, 0x58, 0x59, 0x5a, 0x63, 0x64, 0x65, 0x66, 0x67, 0x68,
    0x69, 0x6a, 0x73, 0x74, 0x75, 0x76, 0x77, 0x78, 0x79, 0x7a, 0x82, 0x83, 0x84, 0x85, 0x86, 0x87,
    0x88, 0x89, 0x8a, 0x92, 0x93, 0x94, 0x95, 0x96, 0x97, 0x98, 0x99, 0x9a, 0xa2, 0xa3, 0xa4, 0xa5,
    0xa6, 0xa7, 0xa8, 0xa9, 0xaa, 0xb2, 0xb3, 0xb4, 0xb5, 0xb6, 0xb7, 0xb8, 0xb9, 0xba, 0xc2, 0xc3,
    0xc4, 0xc5, 0xc6, 0xc7, 0xc8, 0xc9, 0xca, 0xd2, 0xd3, 0xd4, 0xd5, 0xd6, 0xd7, 0xd8, 0xd9, 0xda,
    0xe2, 0xe3, 0xe4, 0xe5, 0xe6, 0xe7, 0xe8, 0xe9, 0xea, 0xf2, 0xf3, 0xf4, 0xf5, 0xf6, 0xf7, 0xf8,
    0xf9, 0xfa};
constexpr int kYQT[64] = {16, 11, 10, 16, 24,  40,  51,  61,  12, 12, 14, 19, 26,  58,  60,  55,
                          14, 13, 16, 24, 40,  57,  69,  56,  14, 17, 22, 29, 51,  87,  80,  62,
                          18, 22, 37, 56, 68,  109, 103, 77,  24, 35, 55, 64, 81,  104, 113, 92,
                          49, 64, 78, 87, 103, 121, 120, 101, 72, 92, 95, 98, 112, 100, 103, 99};
constexpr int kUVQT[64] = {17, 18, 24, 47, 99, 99, 99, 99, 18, 21, 26, 66, 99, 99, 99, 99,
                           24, 26, 56, 99, 99, 99, 99, 99, 47, 66, 99, 99, 99, 99, 99, 99,
                           99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99,
                           99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99};
constexpr float kAasf[8] = {1.0f * 2.828427125f,         1.387039845f * 2.828427125f,
                            1.306562965f * 2.828427125f, 1.175875602f * 2.828427125f,
                            1.0f * 2.828427125f,         0.785694958f * 2.828427125f,
                            0.541196100f * 2.828427125f, 0.275899379f * 2.828427125f};

// A Huffman code: the bits (right-aligned) and their count.
struct Code {
  uint16_t bits = 0;
  uint16_t length = 0;
};

// The canonical codes of a table (T.81 Annex C), indexed by symbol.
std::array<Code, 256> Codes(const uint8_t counts[16], const uint8_t* values) {
  std::array<Code, 256> out{};
  uint16_t code = 0;
  int k = 0;
  for (int length = 1; length <= 16; ++length) {
    for (int i = 0; i < counts[length - 1]; ++i, ++k) {
      out[values[k]] = Code{code, static_cast<uint16_t>(length)};
      ++code;
    }
    code = static_cast<uint16_t>(code << 1);
  }
  return out;
}

struct Tables {
  bool subsample = true;
  uint8_t y_table[64];
  uint8_t uv_table[64];
  float fdtbl_y[64];
  float fdtbl_uv[64];
  std::array<Code, 256> ydc, yac, uvdc, uvac;
};

Tables MakeTables(int quality) {
  Tables t;
  quality = quality ? quality : 90;
  t.subsample = quality <= 90;
  quality = quality < 1 ? 1 : quality > 100 ? 100 : quality;
  quality = quality < 50 ? 5000 / quality : 200 - quality * 2;
  for (int i = 0; i < 64; ++i) {
    const int yti = (kYQT[i] * quality + 50) / 100;
    t.y_table[kZigZag[i]] = static_cast<uint8_t>(yti < 1 ? 1 : yti > 255 ? 255 : yti);
    const int uvti = (kUVQT[i] * quality + 50) / 100;
    t.uv_table[kZigZag[i]] = static_cast<uint8_t>(uvti < 1 ? 1 : uvti > 255 ? 255 : uvti);
  }
  for (int row = 0, k = 0; row < 8; ++row) {
    for (int col = 0; col < 8; ++col, ++k) {
      t.fdtbl_y[k] = 1 / (t.y_table[kZigZag[k]] * kAasf[row] * kAasf[col]);
      t.fdtbl_uv[k] = 1 / (t.uv_table[kZigZag[k]] * kAasf[row] * kAasf[col]);
    }
  }
  t.ydc = Codes(kDcLumBits, kDcLumValues);
  t.yac = Codes(kAcLumBits, kAcLumValues);
  t.uvdc = Codes(kDcChromBits, kDcChromValues);
  t.uvac = Codes(kAcChromBits, kAcChromValues);
  return t;
}

// The entropy-coded bytes of one restart interval.
class BitWriter {
 public:
  explicit BitWriter(std::vector<uint8_t>& out) : out_(out) {}
  void Put(uint16_t bits, int length) {
    count_ += length;
    buffer_ |= static_cast<uint32_t>(bits) << (24 - count_);
    while (count_ >= 8) {
      const uint8_t c = static_cast<uint8_t>((buffer_ >> 16) & 255);
      out_.push_back(c);
      if (c == 255) out_.push_back(0);
      buffer_ <<= 8;
      count_ -= 8;
    }
  }
  void Put(const Code& c) { Put(c.bits, c.length); }
  // Pads the last byte with ones (stb's fill bits).
  void Align() {
    Put(0x7F, 7);
    buffer_ = 0;
    count_ = 0;
  }

 private:
  std::vector<uint8_t>& out_;
  uint32_t buffer_ = 0;
  int count_ = 0;
};

void Dct(float* d0p, float* d1p, float* d2p, float* d3p, float* d4p, float* d5p, float* d6p,
         float* d7p) {
  float d0 = *d0p, d1 = *d1p, d2 = *d2p, d3 = *d3p, d4 = *d4p, d5 = *d5p, d6 = *d6p, d7 = *d7p;
  float tmp0 = d0 + d7;
  float tmp7 = d0 - d7;
  float tmp1 = d1 + d6;
  float tmp6 = d1 - d6;
  float tmp2 = d2 + d5;
  float tmp5 = d2 - d5;
  float tmp3 = d3 + d4;
  float tmp4 = d3 - d4;
  float tmp10 = tmp0 + tmp3;
  float tmp13 = tmp0 - tmp3;
  float tmp11 = tmp1 + tmp2;
  float tmp12 = tmp1 - tmp2;
  d0 = tmp10 + tmp11;
  d4 = tmp10 - tmp11;
  float z1 = (tmp12 + tmp13) * 0.707106781f;
  d2 = tmp13 + z1;
  d6 = tmp13 - z1;
  tmp10 = tmp4 + tmp5;
  tmp11 = tmp5 + tmp6;
  tmp12 = tmp6 + tmp7;
  const float z5 = (tmp10 - tmp12) * 0.382683433f;
  const float z2 = tmp10 * 0.541196100f + z5;
  const float z4 = tmp12 * 1.306562965f + z5;
  const float z3 = tmp11 * 0.707106781f;
  const float z11 = tmp7 + z3;
  const float z13 = tmp7 - z3;
  *d5p = z13 + z2;
  *d3p = z13 - z2;
  *d1p = z11 + z4;
  *d7p = z11 - z4;
  *d0p = d0;
  *d2p = d2;
  *d4p = d4;
  *d6p = d6;
}

// The amplitude bits of a value and their count.
Code AmplitudeOf(int val) {
  const int magnitude = val < 0 ? -val : val;
  const int v = val < 0 ? val - 1 : val;
  uint16_t length = 1;
  for (int m = magnitude >> 1; m; m >>= 1) ++length;
  return Code{static_cast<uint16_t>(v & ((1 << length) - 1)), length};
}

// stb's processDU: DCT, quantization, DC difference and AC run lengths; returns the DC.
int CodeBlock(BitWriter& w, float* cdu, int stride, const float* fdtbl, int dc,
              const std::array<Code, 256>& htdc, const std::array<Code, 256>& htac) {
  for (int off = 0, n = stride * 8; off < n; off += stride) {
    Dct(&cdu[off], &cdu[off + 1], &cdu[off + 2], &cdu[off + 3], &cdu[off + 4], &cdu[off + 5],
        &cdu[off + 6], &cdu[off + 7]);
  }
  for (int off = 0; off < 8; ++off) {
    Dct(&cdu[off], &cdu[off + stride], &cdu[off + stride * 2], &cdu[off + stride * 3],
        &cdu[off + stride * 4], &cdu[off + stride * 5], &cdu[off + stride * 6],
        &cdu[off + stride * 7]);
  }
  int du[64];
  for (int y = 0, j = 0; y < 8; ++y) {
    for (int x = 0; x < 8; ++x, ++j) {
      const float v = cdu[y * stride + x] * fdtbl[j];
      du[kZigZag[j]] = static_cast<int>(v < 0 ? v - 0.5f : v + 0.5f);
    }
  }
  const int diff = du[0] - dc;
  if (diff == 0) {
    w.Put(htdc[0]);
  } else {
    const Code bits = AmplitudeOf(diff);
    w.Put(htdc[bits.length]);
    w.Put(bits);
  }
  int end0pos = 63;
  while (end0pos > 0 && du[end0pos] == 0) --end0pos;
  if (end0pos == 0) {
    w.Put(htac[0x00]);
    return du[0];
  }
  for (int i = 1; i <= end0pos; ++i) {
    const int start = i;
    while (du[i] == 0 && i <= end0pos) ++i;
    int zeroes = i - start;
    if (zeroes >= 16) {
      for (int m = 1; m <= (zeroes >> 4); ++m) w.Put(htac[0xF0]);
      zeroes &= 15;
    }
    const Code bits = AmplitudeOf(du[i]);
    w.Put(htac[static_cast<size_t>((zeroes << 4) + bits.length)]);
    w.Put(bits);
  }
  if (end0pos != 63) w.Put(htac[0x00]);
  return du[0];
}

// The colour of pixel (col, row) clamped into the image, as stb converts it.
inline void Ycc(const ImageRgb8& image, int col, int row, float& y, float& u, float& v) {
  const uint8_t* p = image.at(std::min(col, image.width - 1), std::min(row, image.height - 1));
  const float r = p[0], g = p[1], b = p[2];
  y = +0.29900f * r + 0.58700f * g + 0.11400f * b - 128;
  u = -0.16874f * r - 0.33126f * g + 0.50000f * b;
  v = +0.50000f * r - 0.41869f * g - 0.08131f * b;
}

// The tables of each quality, made once.
const Tables& TablesFor(int quality) {
  static std::array<std::once_flag, 101> once;
  static std::array<Tables, 101> tables;
  const size_t q = static_cast<size_t>(std::clamp(quality, 0, 100));
  std::call_once(once[q], [&] { tables[q] = MakeTables(static_cast<int>(q)); });
  return tables[q];
}

}  // namespace

int JpegMcuHeight(int quality) { return TablesFor(quality).subsample ? 16 : 8; }

int JpegMcuRows(int height, int quality) {
  const int mcu = JpegMcuHeight(quality);
  return (height + mcu - 1) / mcu;
}

std::vector<uint8_t> JpegHeader(int width, int height, int quality) {
  const Tables& t = TablesFor(quality);
  std::vector<uint8_t> h;
  h.reserve(640);
  auto put = [&h](std::initializer_list<uint8_t> bytes) { h.insert(h.end(), bytes); };
  auto put_n = [&h](const uint8_t* bytes, size_t n) { h.insert(h.end(), bytes, bytes + n); };
  // SOI, APP0 JFIF, DQT with both tables (stb's header).
  put({0xFF, 0xD8, 0xFF, 0xE0, 0, 0x10, 'J', 'F', 'I', 'F', 0, 1, 1, 0, 0, 1, 0, 1, 0, 0, 0xFF,
       0xDB, 0, 0x84, 0});
  put_n(t.y_table, 64);
  put({1});
  put_n(t.uv_table, 64);
  // SOF0: 8 bits, the size, Y (2x2 or 1x1 sampling), Cb, Cr; then DHT with the four tables.
  put({0xFF, 0xC0, 0, 0x11, 8, static_cast<uint8_t>(height >> 8), static_cast<uint8_t>(height),
       static_cast<uint8_t>(width >> 8), static_cast<uint8_t>(width), 3, 1,
       static_cast<uint8_t>(t.subsample ? 0x22 : 0x11), 0, 2, 0x11, 1, 3, 0x11, 1, 0xFF, 0xC4,
       0x01, 0xA2, 0});
  put_n(kDcLumBits, 16);
  put_n(kDcLumValues, 12);
  put({0x10});
  put_n(kAcLumBits, 16);
  put_n(kAcLumValues, 162);
  put({1});
  put_n(kDcChromBits, 16);
  put_n(kDcChromValues, 12);
  put({0x11});
  put_n(kAcChromBits, 16);
  put_n(kAcChromValues, 162);
  // DRI: a restart interval of one row of MCUs.
  const int mcu = t.subsample ? 16 : 8;
  const int per_row = (width + mcu - 1) / mcu;
  put({0xFF, 0xDD, 0, 4, static_cast<uint8_t>(per_row >> 8), static_cast<uint8_t>(per_row)});
  // SOS: three components, tables 0/0, 1/1, 1/1, full spectral range.
  put({0xFF, 0xDA, 0, 0xC, 3, 1, 0, 2, 0x11, 3, 0x11, 0, 0x3F, 0});
  return h;
}

void JpegMcuRow(const ImageRgb8& image, int quality, int mcu_row, std::vector<uint8_t>& out) {
  const Tables& t = TablesFor(quality);
  out.clear();
  BitWriter w(out);
  int dcy = 0, dcu = 0, dcv = 0;
  if (t.subsample) {
    const int y0 = mcu_row * 16;
    for (int x0 = 0; x0 < image.width; x0 += 16) {
      float Y[256], U[256], V[256];
      for (int row = y0, pos = 0; row < y0 + 16; ++row) {
        for (int col = x0; col < x0 + 16; ++col, ++pos) Ycc(image, col, row, Y[pos], U[pos], V[pos]);
      }
      dcy = CodeBlock(w, Y + 0, 16, t.fdtbl_y, dcy, t.ydc, t.yac);
      dcy = CodeBlock(w, Y + 8, 16, t.fdtbl_y, dcy, t.ydc, t.yac);
      dcy = CodeBlock(w, Y + 128, 16, t.fdtbl_y, dcy, t.ydc, t.yac);
      dcy = CodeBlock(w, Y + 136, 16, t.fdtbl_y, dcy, t.ydc, t.yac);
      float sub_u[64], sub_v[64];
      for (int yy = 0, pos = 0; yy < 8; ++yy) {
        for (int xx = 0; xx < 8; ++xx, ++pos) {
          const int j = yy * 32 + xx * 2;
          sub_u[pos] = (U[j + 0] + U[j + 1] + U[j + 16] + U[j + 17]) * 0.25f;
          sub_v[pos] = (V[j + 0] + V[j + 1] + V[j + 16] + V[j + 17]) * 0.25f;
        }
      }
      dcu = CodeBlock(w, sub_u, 8, t.fdtbl_uv, dcu, t.uvdc, t.uvac);
      dcv = CodeBlock(w, sub_v, 8, t.fdtbl_uv, dcv, t.uvdc, t.uvac);
    }
  } else {
    const int y0 = mcu_row * 8;
    for (int x0 = 0; x0 < image.width; x0 += 8) {
      float Y[64], U[64], V[64];
      for (int row = y0, pos = 0; row < y0 + 8; ++row) {
        for (int col = x0; col < x0 + 8; ++col, ++pos) Ycc(image, col, row, Y[pos], U[pos], V[pos]);
      }
      dcy = CodeBlock(w, Y, 8, t.fdtbl_y, dcy, t.ydc, t.yac);
      dcu = CodeBlock(w, U, 8, t.fdtbl_uv, dcu, t.uvdc, t.uvac);
      dcv = CodeBlock(w, V, 8, t.fdtbl_uv, dcv, t.uvdc, t.uvac);
    }
  }
  w.Align();
}

std::vector<uint8_t> JpegAssemble(const std::vector<uint8_t>& header,
                                  const std::vector<std::vector<uint8_t>>& rows) {
  size_t size = header.size() + 2;
  for (const auto& r : rows) size += r.size() + 2;
  std::vector<uint8_t> out;
  out.reserve(size);
  out.insert(out.end(), header.begin(), header.end());
  for (size_t m = 0; m < rows.size(); ++m) {
    out.insert(out.end(), rows[m].begin(), rows[m].end());
    if (m + 1 < rows.size()) {
      out.push_back(0xFF);
      out.push_back(static_cast<uint8_t>(0xD0 + m % 8));  // RST0..RST7 in turn
    }
  }
  out.push_back(0xFF);
  out.push_back(0xD9);
  return out;
}

}  // namespace spatialcot::datagen::internal
