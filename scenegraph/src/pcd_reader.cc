// Our own PCD reader. PCL's reader accepted malformed headers and bodies that corrupted its heap
// (docs/reliability.md, cloud_pcd findings 5, 8, 11, 12 and the one still open after them); this
// one reads only the v0.7 layout and bounds every access by the file's bytes.
#include "pcd_reader.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

namespace spatialcot::scenegraph::internal {

const BlobField* FieldBlob::Find(const std::string& name) const {
  for (const BlobField& f : fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

bool LzfDecompress(const uint8_t* in, size_t in_bytes, uint8_t* out, size_t out_bytes) {
  size_t ip = 0, op = 0;
  while (ip < in_bytes) {
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) {  // a literal run of ctrl + 1 bytes
      const size_t len = ctrl + 1;
      if (len > in_bytes - ip || len > out_bytes - op) return false;
      std::memcpy(out + op, in + ip, len);
      ip += len;
      op += len;
      continue;
    }
    size_t len = ctrl >> 5;  // a back reference of len + 2 bytes
    if (len == 7) {
      if (ip >= in_bytes) return false;
      len += in[ip++];
    }
    if (ip >= in_bytes) return false;
    const size_t back = ((ctrl & 0x1f) << 8) + in[ip++] + 1;
    if (back > op || len + 2 > out_bytes - op) return false;
    for (size_t k = 0; k < len + 2; ++k, ++op) out[op] = out[op - back];  // may overlap
  }
  return op == out_bytes;
}

namespace {

struct PcdHeader {
  std::vector<std::string> names;
  std::vector<uint64_t> sizes, counts;
  std::vector<char> types;
  uint64_t width = 0, height = 1, points = 0;
  bool has_width = false, has_points = false;
  std::string data_kind;
  std::streamoff body = 0;
};

// A decimal of at most 9 digits (no overflow in the products below).
bool SmallNumber(const std::string& w, uint64_t* v) {
  if (w.empty() || w.size() > 9) return false;
  for (const char c : w) {
    if (c < '0' || c > '9') return false;
  }
  *v = std::stoull(w);
  return true;
}

// The header: comments, then each keyword once, whole, in the order VERSION, FIELDS (or
// COLUMNS), SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS, DATA (those after FIELDS may be
// left out), SIZE / TYPE / COUNT with one value per field.
Result<PcdHeader> ReadHeader(std::istream& in, const std::string& file) {
  auto bad = [&](const std::string& why) {
    return InvalidArgumentError(file + ": " + why + " (malformed header)");
  };
  static const std::vector<std::string> kOrder = {"VERSION", "FIELDS", "SIZE",   "TYPE",
                                                  "COUNT",   "WIDTH",  "HEIGHT", "VIEWPOINT",
                                                  "POINTS",  "DATA"};
  PcdHeader h;
  size_t next = 0;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream split(line);
    std::vector<std::string> values;
    for (std::string t; split >> t;) values.push_back(t);
    if (values.empty() || values.front()[0] == '#') continue;
    const std::string key = values.front() == "COLUMNS" ? "FIELDS" : values.front();
    values.erase(values.begin());
    const auto at = std::find(kOrder.begin(), kOrder.end(), key);
    if (at == kOrder.end()) return bad("unknown header line '" + key.substr(0, 20) + "'");
    const size_t index = static_cast<size_t>(at - kOrder.begin());
    if (index < next) return bad(key + " out of order or twice");
    next = index + 1;
    if (key == "FIELDS") {
      if (values.empty()) return bad("FIELDS names no field");
      h.names = values;
    } else if (key == "SIZE" || key == "TYPE" || key == "COUNT") {
      if (h.names.empty()) return bad(key + " before FIELDS");
      if (values.size() != h.names.size()) {
        return bad(key + " has " + std::to_string(values.size()) + " values for " +
                   std::to_string(h.names.size()) + " fields");
      }
      for (const std::string& w : values) {
        if (key == "TYPE") {
          if (w != "I" && w != "U" && w != "F") return bad("TYPE '" + w.substr(0, 8) + "' is not I, U or F");
          h.types.push_back(w[0]);
          continue;
        }
        uint64_t v = 0;
        if (!SmallNumber(w, &v)) return bad(key + " '" + w.substr(0, 12) + "' is not a small integer");
        if (key == "SIZE" && v != 1 && v != 2 && v != 4 && v != 8) {
          return bad("SIZE " + w + " is not 1, 2, 4 or 8");
        }
        if (key == "COUNT" && (v == 0 || v > 4096)) return bad("COUNT " + w + " outside [1, 4096]");
        (key == "SIZE" ? h.sizes : h.counts).push_back(v);
      }
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      uint64_t v = 0;
      if (values.empty() || !SmallNumber(values.front(), &v)) return bad(key + " is not a small integer");
      if (key == "WIDTH") {
        h.width = v;
        h.has_width = true;
      } else if (key == "HEIGHT") {
        h.height = v;
      } else {
        h.points = v;
        h.has_points = true;
      }
    } else if (key == "DATA") {
      h.data_kind = values.empty() ? "" : values.front();
      if (h.data_kind != "ascii" && h.data_kind != "binary" && h.data_kind != "binary_compressed") {
        return bad("DATA '" + h.data_kind.substr(0, 20) + "' is not ascii, binary or binary_compressed");
      }
      h.body = in.tellg();
      break;
    }
  }
  if (h.data_kind.empty()) return bad("no DATA line");
  if (h.names.empty()) return bad("no FIELDS line");
  if (h.sizes.empty()) return bad("no SIZE line");
  if (h.types.empty()) h.types.assign(h.names.size(), 'F');
  if (h.counts.empty()) h.counts.assign(h.names.size(), 1);
  if (!h.has_width) {
    if (!h.has_points) return bad("neither WIDTH nor POINTS");
    h.width = h.points;
    h.height = 1;
  }
  if (h.has_points && h.points != h.width * h.height) {
    return bad("POINTS " + std::to_string(h.points) + " is not WIDTH x HEIGHT " +
               std::to_string(h.width) + " x " + std::to_string(h.height));
  }
  return h;
}

ScalarType TypeOf(char type, uint64_t size) {
  ScalarType t;
  t.bytes = static_cast<int>(size);
  t.kind = type == 'I' ? ScalarType::Kind::kInt
           : type == 'U' ? ScalarType::Kind::kUint
           : (size == 4 || size == 8) ? ScalarType::Kind::kFloat
                                      : ScalarType::Kind::kUnknown;
  return t;
}

// One ASCII value into its bytes (as PCL writes them: integers in decimal, floats as printed,
// "nan" for a missing value).
bool StoreAscii(const std::string& word, const ScalarType& t, uint8_t* at) {
  const char* s = word.c_str();
  char* end = nullptr;
  errno = 0;
  auto put = [&](auto v) { std::memcpy(at, &v, sizeof(v)); };
  if (t.kind == ScalarType::Kind::kFloat) {
    const double v = std::strtod(s, &end);
    if (end == s || *end != '\0') return false;
    if (t.bytes == 4) {
      put(static_cast<float>(v));
    } else {
      put(v);
    }
    return true;
  }
  if (t.kind == ScalarType::Kind::kInt) {
    const long long v = std::strtoll(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE) return false;
    switch (t.bytes) {
      case 1:
        if (v < INT8_MIN || v > INT8_MAX) return false;
        put(static_cast<int8_t>(v));
        return true;
      case 2:
        if (v < INT16_MIN || v > INT16_MAX) return false;
        put(static_cast<int16_t>(v));
        return true;
      case 4:
        if (v < INT32_MIN || v > INT32_MAX) return false;
        put(static_cast<int32_t>(v));
        return true;
      default:
        put(static_cast<int64_t>(v));
        return true;
    }
  }
  if (t.kind == ScalarType::Kind::kUint) {
    if (word[0] == '-') return false;
    const unsigned long long v = std::strtoull(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE) return false;
    switch (t.bytes) {
      case 1:
        if (v > UINT8_MAX) return false;
        put(static_cast<uint8_t>(v));
        return true;
      case 2:
        if (v > UINT16_MAX) return false;
        put(static_cast<uint16_t>(v));
        return true;
      case 4:
        if (v > UINT32_MAX) return false;
        put(static_cast<uint32_t>(v));
        return true;
      default:
        put(static_cast<uint64_t>(v));
        return true;
    }
  }
  return false;
}

Status ReadAsciiBody(std::istream& in, FieldBlob& blob, uint64_t points, const std::string& file) {
  size_t values_per_point = 0;
  for (const BlobField& f : blob.fields) values_per_point += f.count;
  std::string line;
  uint64_t point = 0;
  for (int line_no = 1; point < points && std::getline(in, line); ++line_no) {
    std::istringstream split(line);
    std::vector<std::string> words;
    for (std::string w; split >> w;) words.push_back(w);
    if (words.empty()) continue;
    if (words.size() != values_per_point) {
      return InvalidArgumentError(file + ": point " + std::to_string(point + 1) + " has " +
                                  std::to_string(words.size()) + " values, the header says " +
                                  std::to_string(values_per_point));
    }
    uint8_t* row = blob.data.data() + point * blob.point_step;
    size_t w = 0;
    for (const BlobField& f : blob.fields) {
      for (uint32_t c = 0; c < f.count; ++c, ++w) {
        if (!StoreAscii(words[w], f.type, row + f.offset + c * static_cast<uint32_t>(f.type.bytes))) {
          return InvalidArgumentError(file + ": point " + std::to_string(point + 1) + ": '" +
                                      words[w].substr(0, 24) + "' is no value of field '" +
                                      f.name + "'");
        }
      }
    }
    ++point;
  }
  if (point < points) {
    return InvalidArgumentError(file + " is truncated: " + std::to_string(point) + " of " +
                                std::to_string(points) + " points");
  }
  return Status::Ok();
}

}  // namespace

Result<FieldBlob> ReadPcd(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  const uint64_t file_bytes = std::filesystem::file_size(path, ec);
  if (ec) return IoError("cannot read " + file + ": " + ec.message());
  std::ifstream in(path, std::ios::binary);
  if (!in) return IoError("cannot open " + file);
  SPATIALCOT_ASSIGN_OR_RETURN(const PcdHeader h, ReadHeader(in, file));
  if (h.body < 0) return InvalidArgumentError(file + ": no data after the header");

  FieldBlob blob;
  uint64_t point_bytes = 0, values = 0;
  for (size_t i = 0; i < h.names.size(); ++i) {
    BlobField f;
    f.name = h.names[i];
    f.offset = static_cast<uint32_t>(point_bytes);
    f.type = TypeOf(h.types[i], h.sizes[i]);
    f.count = static_cast<uint32_t>(h.counts[i]);
    point_bytes += h.sizes[i] * h.counts[i];
    values += h.counts[i];
    blob.fields.push_back(f);
  }
  const uint64_t points = h.width * h.height;
  // Every value takes at least one byte of an ASCII body, a point its bytes of a binary one; LZF
  // expands at most about 100 times: the declared points must fit the file before any allocation.
  const uint64_t per_point = std::max<uint64_t>(1, h.data_kind == "ascii" ? values : point_bytes);
  const uint64_t limit = h.data_kind == "binary_compressed" ? file_bytes * 100 : file_bytes;
  if (points > limit / per_point) {
    return InvalidArgumentError(file + ": the header declares " + std::to_string(points) +
                                " points, more than a file of " + std::to_string(file_bytes) +
                                " bytes holds (malformed header)");
  }
  blob.point_step = static_cast<uint32_t>(point_bytes);
  blob.width = static_cast<uint32_t>(h.width);
  blob.height = static_cast<uint32_t>(h.height);
  blob.data.assign(points * point_bytes, 0);
  const uint64_t body_bytes = file_bytes - static_cast<uint64_t>(h.body);

  if (h.data_kind == "ascii") {
    SPATIALCOT_RETURN_IF_ERROR(ReadAsciiBody(in, blob, points, file));
  } else if (h.data_kind == "binary") {
    if (body_bytes < blob.data.size()) {
      return InvalidArgumentError(file + " is truncated: " + std::to_string(body_bytes) +
                                  " bytes of binary data for " + std::to_string(blob.data.size()));
    }
    in.read(reinterpret_cast<char*>(blob.data.data()), static_cast<std::streamsize>(blob.data.size()));
    if (!in) return IoError("cannot read the binary data of " + file);
  } else {
    // binary_compressed: compressed and uncompressed sizes, then LZF of the points stored field
    // by field (all x, then all y, ...), without the padding fields "_" (as PCL writes it).
    uint64_t packed_point_bytes = 0;
    for (const BlobField& f : blob.fields) {
      if (f.name != "_") packed_point_bytes += uint64_t(f.type.bytes) * f.count;
    }
    uint32_t compressed = 0, uncompressed = 0;
    in.read(reinterpret_cast<char*>(&compressed), sizeof(compressed));
    in.read(reinterpret_cast<char*>(&uncompressed), sizeof(uncompressed));
    if (!in || body_bytes < 8) return InvalidArgumentError(file + ": binary_compressed data without its sizes");
    if (uint64_t{uncompressed} != points * packed_point_bytes) {
      return InvalidArgumentError(file + ": binary_compressed data of " + std::to_string(uncompressed) +
                                  " bytes for " + std::to_string(points) + " points of " +
                                  std::to_string(packed_point_bytes) + " bytes (malformed header)");
    }
    if (uint64_t{compressed} > body_bytes - 8) {
      return InvalidArgumentError(file + ": binary_compressed data of " + std::to_string(compressed) +
                                  " bytes past the end of the file");
    }
    std::vector<uint8_t> packed(compressed), columns(uncompressed);
    in.read(reinterpret_cast<char*>(packed.data()), static_cast<std::streamsize>(packed.size()));
    if (!in) return IoError("cannot read the compressed data of " + file);
    if (!LzfDecompress(packed.data(), packed.size(), columns.data(), columns.size())) {
      return InvalidArgumentError(file + ": the binary_compressed data does not decompress to " +
                                  std::to_string(uncompressed) + " bytes");
    }
    uint64_t column = 0;
    for (const BlobField& f : blob.fields) {
      if (f.name == "_") continue;
      const uint64_t field_bytes = uint64_t(f.type.bytes) * f.count;
      for (uint64_t p = 0; p < points; ++p) {
        std::memcpy(blob.data.data() + p * point_bytes + f.offset,
                    columns.data() + column + p * field_bytes, field_bytes);
      }
      column += field_bytes * points;
    }
  }
  return blob;
}

}  // namespace spatialcot::scenegraph::internal
