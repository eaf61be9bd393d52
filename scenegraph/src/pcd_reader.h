// Point cloud files as field blobs: our own PCD reader (ascii, binary, binary_compressed) and the
// blob both readers hand to LoadPointCloud. Private to scenegraph.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "spatialcot/core/status.h"

namespace spatialcot::scenegraph::internal {

/// A scalar type of a field: kind and bytes (1, 2, 4 or 8). kUnknown fields are carried but
/// never read (e.g. PLY list properties).
struct ScalarType {
  enum class Kind { kInt, kUint, kFloat, kUnknown };
  Kind kind = Kind::kUnknown;
  int bytes = 0;
  /// Readable as a double (every kind of 1, 2 or 4 bytes, floats of 8; not 8-byte integers).
  bool readable() const {
    return kind != Kind::kUnknown &&
           (bytes == 1 || bytes == 2 || bytes == 4 || (bytes == 8 && kind == Kind::kFloat));
  }
};

struct BlobField {
  std::string name;
  uint32_t offset = 0;
  ScalarType type;
  uint32_t count = 1;
};

/// Points as rows of point_step bytes (width x height of them).
struct FieldBlob {
  std::vector<BlobField> fields;
  uint32_t point_step = 0;
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<uint8_t> data;
  const BlobField* Find(const std::string& name) const;
};

/// Reads a PCD file: a header in the v0.7 layout (docs/scenegraph.md, "Loading"), then an ascii,
/// binary or binary_compressed (LZF) body, every size bounded by the file. kInvalidArgument
/// naming the malformed part, kIoError when the file cannot be read.
Result<FieldBlob> ReadPcd(const std::filesystem::path& path);

/// LZF decompression (liblzf's format, which PCD's binary_compressed uses) of `in` into exactly
/// `out_bytes` bytes; false when the data is malformed or does not fill them exactly.
bool LzfDecompress(const uint8_t* in, size_t in_bytes, uint8_t* out, size_t out_bytes);

}  // namespace spatialcot::scenegraph::internal
