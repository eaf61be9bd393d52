// PCD (our own reader) and PLY (PCL's PCLPointCloud2 reader) loading, any field layout, with
// unit handling.
#include "spatialcot/scenegraph/cloud_io.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "pcd_reader.h"

namespace spatialcot::scenegraph {
namespace {

std::string Lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

using internal::BlobField;
using internal::FieldBlob;
using internal::ScalarType;

template <typename T>
double Load(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return static_cast<double>(v);
}

// Reads one scalar as double (the field's type must be readable()).
double ReadScalar(const uint8_t* p, const ScalarType& t) {
  using Kind = ScalarType::Kind;
  switch (t.bytes) {
    case 1:
      return t.kind == Kind::kInt ? Load<int8_t>(p) : Load<uint8_t>(p);
    case 2:
      return t.kind == Kind::kInt ? Load<int16_t>(p) : Load<uint16_t>(p);
    case 4:
      return t.kind == Kind::kFloat ? Load<float>(p)
             : t.kind == Kind::kInt ? Load<int32_t>(p)
                                    : Load<uint32_t>(p);
    case 8:
      if (t.kind == Kind::kFloat) return Load<double>(p);
      break;
    default:
      break;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// A field we read must be a readable scalar lying inside one point's bytes.
Status CheckFieldFits(const BlobField& field, const FieldBlob& blob, const std::string& file) {
  if (!field.type.readable()) {
    return InvalidArgumentError(file + ": field '" + field.name + "' has a type we do not read");
  }
  if (size_t(field.offset) + size_t(field.type.bytes) > blob.point_step) {
    return InvalidArgumentError(file + ": field '" + field.name + "' (offset " +
                                std::to_string(field.offset) + ", " +
                                std::to_string(field.type.bytes) +
                                " bytes) does not fit in a point of " +
                                std::to_string(blob.point_step) + " bytes (malformed header)");
  }
  return Status::Ok();
}

// PCL's PLY blob as ours.
FieldBlob FromPcl(pcl::PCLPointCloud2&& cloud) {
  FieldBlob blob;
  for (const pcl::PCLPointField& f : cloud.fields) {
    BlobField b;
    b.name = f.name;
    b.offset = f.offset;
    b.count = f.count;
    switch (f.datatype) {
      case pcl::PCLPointField::INT8:
        b.type = {ScalarType::Kind::kInt, 1};
        break;
      case pcl::PCLPointField::UINT8:
        b.type = {ScalarType::Kind::kUint, 1};
        break;
      case pcl::PCLPointField::INT16:
        b.type = {ScalarType::Kind::kInt, 2};
        break;
      case pcl::PCLPointField::UINT16:
        b.type = {ScalarType::Kind::kUint, 2};
        break;
      case pcl::PCLPointField::INT32:
        b.type = {ScalarType::Kind::kInt, 4};
        break;
      case pcl::PCLPointField::UINT32:
        b.type = {ScalarType::Kind::kUint, 4};
        break;
      case pcl::PCLPointField::FLOAT32:
        b.type = {ScalarType::Kind::kFloat, 4};
        break;
      case pcl::PCLPointField::FLOAT64:
        b.type = {ScalarType::Kind::kFloat, 8};
        break;
      default:
        b.type = {};
        break;
    }
    blob.fields.push_back(b);
  }
  blob.point_step = cloud.point_step;
  blob.width = cloud.width;
  blob.height = cloud.height;
  blob.data = std::move(cloud.data);
  return blob;
}

// PCL's PLY reader aborts (an assert) on some malformed headers: found by fuzzing, a broken
// "element face" line left the face's list property on the vertex element. Check the header's
// grammar first. Lines up to end_header
// must be "format", "comment", "obj_info", "element NAME COUNT" or "property TYPE NAME" /
// "property list TYPE TYPE NAME"; vertices take no list property.
bool IsPlyColour(const std::string& name) {
  for (const char* c : {"red", "green", "blue", "alpha", "diffuse_red", "diffuse_green",
                        "diffuse_blue", "diffuse_alpha"}) {
    if (name == c) return true;
  }
  return false;
}

Status CheckPlyHeader(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::getline(in, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != "ply") {
    return InvalidArgumentError(path.string() + " is not a PLY file (no 'ply' magic line)");
  }
  std::string element;
  std::vector<std::string> vertex_colours;
  // PCL allocates the vertices an element line declares at end_header ("element vertex
  // 2555555555": a 30 GB allocation, found by fuzzing). Each takes at least a byte per property
  // in the file.
  std::error_code size_error;
  const uint64_t file_bytes = std::filesystem::file_size(path, size_error);
  uint64_t vertices = 0, vertex_properties = 0;
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string keyword, a, b, c, d, extra;
    words >> keyword;
    auto bad = [&](const std::string& why) {
      return InvalidArgumentError(path.string() + ": malformed PLY header line " +
                                  std::to_string(line_no) + " (" + why + ")");
    };
    if (keyword == "end_header") {
      // PCL's colour callback aborts on an incomplete colour (a lone "blue", found by fuzzing):
      // a vertex has red, green and blue, in that order, or none (alpha optional).
      std::vector<std::string> rgb;
      for (const std::string& c : vertex_colours) {
        if (c.find("alpha") == std::string::npos) rgb.push_back(c);
      }
      const bool complete = rgb.size() == 3 && rgb[0].find("red") != std::string::npos &&
                            rgb[1].find("green") != std::string::npos &&
                            rgb[2].find("blue") != std::string::npos;
      if (!rgb.empty() && !complete) {
        return InvalidArgumentError(path.string() +
                                    ": PLY vertex colour needs red, green and blue, in that order");
      }
      if (!size_error && vertices > file_bytes / std::max<uint64_t>(1, vertex_properties)) {
        return InvalidArgumentError(path.string() + ": the PLY header declares " +
                                    std::to_string(vertices) + " vertices, more than a file of " +
                                    std::to_string(file_bytes) + " bytes holds");
      }
      return Status::Ok();
    }
    if (keyword == "format" || keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "element") {
      if (!(words >> element >> a) || (words >> extra)) return bad("expected 'element NAME COUNT'");
      if (element == "vertex") {
        if (a.empty() || a.size() > 12 || a.find_first_not_of("0123456789") != std::string::npos)
          return bad("the vertex count '" + a + "' is not a count");
        vertices = std::stoull(a);
      }
      continue;
    }
    if (keyword == "property") {
      if (element.empty()) return bad("a property before any element");
      if (!(words >> a >> b)) return bad("expected 'property TYPE NAME'");
      if (a == "list") {
        if (!(words >> c >> d) || (words >> extra)) {
          return bad("expected 'property list TYPE TYPE NAME'");
        }
        if (element == "vertex") return bad("a list property on vertices is not supported");
      } else if (words >> extra) {
        return bad("expected 'property TYPE NAME'");
      } else if (element == "vertex" && IsPlyColour(b)) {
        vertex_colours.push_back(b);
      }
      if (element == "vertex") ++vertex_properties;
      continue;
    }
    return bad("unknown keyword '" + keyword + "'");
  }
  return InvalidArgumentError(path.string() + ": PLY header without end_header");
}

}  // namespace

Result<LengthUnits> ParseLengthUnits(const std::string& text) {
  const std::string t = Lower(text);
  if (t == "m" || t == "metres" || t == "meters") return LengthUnits::kMetres;
  if (t == "mm" || t == "millimetres" || t == "millimeters") return LengthUnits::kMillimetres;
  if (t == "auto") return LengthUnits::kAuto;
  return InvalidArgumentError("unknown length unit '" + text + "' (use m, mm or auto)");
}

std::string ToString(LengthUnits units) {
  switch (units) {
    case LengthUnits::kMetres:
      return "m";
    case LengthUnits::kMillimetres:
      return "mm";
    case LengthUnits::kAuto:
      return "auto";
  }
  return "auto";
}

double MedianRange(const PointCloud& cloud) {
  std::vector<float> r;
  r.reserve(cloud.points.size() / 4 + 1);
  // Every 4th point is plenty for a median.
  for (size_t i = 0; i < cloud.points.size(); i += 4) {
    const auto& p = cloud.points[i];
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) {
      r.push_back(std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z));
    }
  }
  if (r.empty()) {
    for (const auto& p : cloud.points) {
      if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) {
        r.push_back(std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z));
      }
    }
  }
  if (r.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
  return r[r.size() / 2];
}

void ScaleCloud(PointCloud& cloud, double scale) {
  const auto s = static_cast<float>(scale);
  for (auto& p : cloud.points) {
    p.x *= s;
    p.y *= s;
    p.z *= s;
  }
}

Result<PointCloud> LoadPointCloud(const std::filesystem::path& path, const LoadOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return NotFoundError("point cloud file not found: " + path.string());
  }
  const std::string ext = Lower(path.extension().string());
  FieldBlob blob;
  if (ext == ".pcd") {
    // Our own reader (pcd_reader.cc): PCL's corrupted its heap on malformed files.
    SPATIALCOT_ASSIGN_OR_RETURN(blob, internal::ReadPcd(path));
  } else if (ext == ".ply") {
    SPATIALCOT_RETURN_IF_ERROR(CheckPlyHeader(path));
    // Our own messages say what went wrong; PCL's would only add noise on stderr.
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    pcl::PCLPointCloud2 cloud;
    int rc = -1;
    try {
      pcl::PLYReader reader;
      rc = reader.read(path.string(), cloud);
    } catch (const std::exception& e) {
      return IoError("cannot read " + path.string() + ": " + e.what());
    }
    if (rc < 0) return IoError("cannot read point cloud " + path.string() + " (PCL error)");
    blob = FromPcl(std::move(cloud));
  } else {
    return InvalidArgumentError("unsupported point cloud extension '" + ext + "' of " +
                                path.string() + " (use .pcd or .ply)");
  }

  const BlobField* fx = blob.Find("x");
  const BlobField* fy = blob.Find("y");
  const BlobField* fz = blob.Find("z");
  if (!fx || !fy || !fz) {
    return InvalidArgumentError(path.string() + " has no x/y/z fields");
  }
  const BlobField* frgb = blob.Find("rgba");
  if (!frgb) frgb = blob.Find("rgb");
  const BlobField* fr = blob.Find("red");
  const BlobField* fg = blob.Find("green");
  const BlobField* fb = blob.Find("blue");
  const BlobField* flabel = blob.Find("label");

  // An optional field of a type we do not read (e.g. 64-bit integers) is ignored, as before; x,
  // y, z must be readable. Every field read must lie inside the point.
  for (const BlobField** f : {&frgb, &fr, &fg, &fb, &flabel}) {
    if (*f && !(*f)->type.readable()) *f = nullptr;
  }
  if (frgb && frgb->type.bytes != 4) frgb = nullptr;  // packed colour is 4 bytes
  for (const BlobField* f : {fx, fy, fz, frgb, fr, fg, fb, flabel}) {
    if (f) SPATIALCOT_RETURN_IF_ERROR(CheckFieldFits(*f, blob, path.string()));
  }
  // 32-bit width and height: their product fits size_t; the byte count is checked by division.
  const size_t n = size_t(blob.width) * blob.height;
  if (n > 0 && blob.data.size() / n < blob.point_step) {
    return InvalidArgumentError(path.string() + " is truncated");
  }
  if (n > size_t(std::numeric_limits<int>::max())) {
    return InvalidArgumentError(path.string() + " has more points than a cloud can hold");
  }
  PointCloud cloud;
  cloud.frame = options.frame;
  // A cloud of no point (WIDTH or HEIGHT 0) is the empty unorganized cloud.
  cloud.width = n == 0 ? 0 : static_cast<int>(blob.width);
  cloud.height = n == 0 ? 1 : static_cast<int>(blob.height);
  cloud.points.resize(n);
  const bool has_rgb_split = fr && fg && fb;
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* base = blob.data.data() + i * blob.point_step;
    CloudPoint& p = cloud.points[i];
    p.x = static_cast<float>(ReadScalar(base + fx->offset, fx->type));
    p.y = static_cast<float>(ReadScalar(base + fy->offset, fy->type));
    p.z = static_cast<float>(ReadScalar(base + fz->offset, fz->type));
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
    }
    if (frgb) {
      uint32_t packed;
      std::memcpy(&packed, base + frgb->offset, 4);
      p.r = static_cast<uint8_t>((packed >> 16) & 0xff);
      p.g = static_cast<uint8_t>((packed >> 8) & 0xff);
      p.b = static_cast<uint8_t>(packed & 0xff);
    } else if (has_rgb_split) {
      p.r =
          static_cast<uint8_t>(std::clamp(ReadScalar(base + fr->offset, fr->type), 0.0, 255.0));
      p.g =
          static_cast<uint8_t>(std::clamp(ReadScalar(base + fg->offset, fg->type), 0.0, 255.0));
      p.b =
          static_cast<uint8_t>(std::clamp(ReadScalar(base + fb->offset, fb->type), 0.0, 255.0));
    } else {
      p.r = p.g = p.b = 160;
    }
    if (flabel) {
      const double l = ReadScalar(base + flabel->offset, flabel->type);
      // Outside uint32 (a float or double label field) is no label, not an undefined cast.
      p.label = l > 0 && l <= double(std::numeric_limits<uint32_t>::max())
                    ? static_cast<uint32_t>(l)
                    : 0u;
    }
  }

  bool millimetres = options.units == LengthUnits::kMillimetres;
  if (options.units == LengthUnits::kAuto) {
    const double median = MedianRange(cloud);
    millimetres = std::isfinite(median) && median > options.auto_mm_threshold;
  }
  if (millimetres) ScaleCloud(cloud, 1e-3);
  return cloud;
}

}  // namespace spatialcot::scenegraph
