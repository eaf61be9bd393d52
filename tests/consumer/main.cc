// A downstream program: formats a point through the installed SpatialCoT::core.
#include <iostream>

#include "spatialcot/core/camera.h"
#include "spatialcot/core/coord_text.h"
#include "spatialcot/core/version.h"

int main() {
  const auto camera = spatialcot::PinholeCamera::LookAt(spatialcot::CameraIntrinsics{},
                                                        {0.0, -1.0, 1.0}, {0.0, 0.0, 0.0});
  const auto xy = camera.ProjectToNormalized({0.0, 0.0, 0.0});
  if (!xy.ok()) return 1;
  std::cout << "spatialcot " << spatialcot::Version() << " " << spatialcot::FormatPoint(*xy)
            << "\n";
  return spatialcot::FormatPoint(*xy) == "(0.50, 0.50)" ? 0 : 1;
}
