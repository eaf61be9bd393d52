#include "spatialcot/core/version.h"
namespace spatialcot {
const char* Version() { return SPATIALCOT_VERSION_STRING; }
}  // namespace spatialcot
