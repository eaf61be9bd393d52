// libFuzzer entry of the studio_request target (body: FuzzStudioRequest in fuzz/targets.h). Run: scripts/fuzz.sh studio_request SECONDS.
#include "targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return spatialcot::fuzz::FuzzStudioRequest(data, size);
}
