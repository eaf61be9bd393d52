// Loading point clouds (PCD, PLY) into core's PointCloud, with explicit length units.
#pragma once

#include <filesystem>
#include <string>

#include "spatialcot/core/image.h"
#include "spatialcot/core/status.h"

namespace spatialcot::scenegraph {

/// Length unit of a cloud file's coordinates.
enum class LengthUnits {
  kMetres,
  kMillimetres,
  /// Guess from the data: millimetres when the median distance of the valid points from the
  /// origin exceeds `LoadOptions::auto_mm_threshold` (default 20, i.e. 20 m or 20 mm), else metres.
  kAuto,
};

/// "m" / "mm" / "auto" (also "metres", "millimetres"); error on anything else.
Result<LengthUnits> ParseLengthUnits(const std::string& text);
std::string ToString(LengthUnits units);

struct LoadOptions {
  LengthUnits units = LengthUnits::kAuto;
  /// Median point range (in file units) above which kAuto decides millimetres.
  double auto_mm_threshold = 20.0;
  /// Frame name given to the loaded cloud.
  std::string frame = "camera";
};

/// The median distance from the origin of the valid (finite) points, in the cloud's units; NaN
/// when no point is valid.
double MedianRange(const PointCloud& cloud);

/// Multiplies all coordinates by `scale` (e.g. 1e-3 for millimetres to metres).
void ScaleCloud(PointCloud& cloud, double scale);

/// Loads a .pcd or .ply file through PCL's I/O. Keeps the organization (width x height), the
/// colour (rgb or rgba field; grey when absent) and the `label` field when present (0 otherwise).
/// Coordinates are returned in metres: millimetre files are converted (kMillimetres, or kAuto
/// deciding millimetres). Errors: missing file (kNotFound), unknown extension or unreadable
/// contents (kInvalidArgument / kIoError), no x/y/z fields (kInvalidArgument).
Result<PointCloud> LoadPointCloud(const std::filesystem::path& path,
                                  const LoadOptions& options = {});

}  // namespace spatialcot::scenegraph
