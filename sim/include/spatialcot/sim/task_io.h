// Task JSON files (the format of core ToJson(TabletopTask), docs/sim.md). These wrappers also
// carry the `outside` relation through JSON, which core's relation name table lacks.
#pragma once

#include <filesystem>

#include "spatialcot/core/io.h"
#include "spatialcot/core/tabletop.h"

namespace spatialcot::sim {

Json EncodeTask(const TabletopTask& task);
Result<TabletopTask> DecodeTask(const Json& json);
/// Atomic write (never leaves a partial file).
Status WriteTaskFile(const std::filesystem::path& path, const TabletopTask& task);
Result<TabletopTask> ReadTaskFile(const std::filesystem::path& path);

}  // namespace spatialcot::sim
