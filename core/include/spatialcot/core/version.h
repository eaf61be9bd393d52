#pragma once
namespace spatialcot {
/// The project version, "MAJOR.MINOR.PATCH".
const char* Version();
}  // namespace spatialcot
