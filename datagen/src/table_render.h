// The tabletop view a data set shows, rendered faster: sim::Render's RGB and label images pixel
// for pixel (the independent check renders with sim::Render and compares), without the depth
// image and the cloud, and testing at each pixel only the objects and table edges whose
// projection can cover it. Private to datagen.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "spatialcot/core/camera.h"
#include "spatialcot/core/image.h"
#include "spatialcot/core/tabletop.h"

namespace spatialcot::datagen::internal {

/// The rays of PinholeCamera::RayThroughPixel through the pixel centres, the same doubles, with
/// what a column and a row share computed once. tests/datagen:
/// DatagenFastPathsTest.PixelRaysAreTheCamerasRays.
class PixelRays {
 public:
  explicit PixelRays(const PinholeCamera& camera);
  /// The rays camera.RayThroughNormalized(xy) through the normalized pixel centres xy =
  /// ((u + 0.5) / image_width, (v + 0.5) / image_height) (PixelCentre), whose pixel coordinates
  /// xy * camera size are not always exactly u + 0.5: what NormalizedToPlane casts.
  PixelRays(const PinholeCamera& camera, int image_width, int image_height);
  /// camera.RayThroughPixel({u + 0.5, v + 0.5}).direction.
  Vector3 Direction(int u, int v) const {
    const size_t c = static_cast<size_t>(u);
    const size_t r = static_cast<size_t>(v) * 3;
    // (R * d_C) row by row, R(i, 0) * x + R(i, 1) * y + R(i, 2) * 1, then normalized (divided
    // by the root of ((x^2 + y^2) + z^2)), as Eigen evaluates RayThroughPixel's expression.
    const double x = (column_[0][c] + row_[r]) + last_[0];
    const double y = (column_[1][c] + row_[r + 1]) + last_[1];
    const double z = (column_[2][c] + row_[r + 2]) + last_[2];
    const double n = std::sqrt((x * x + y * y) + z * z);
    return Vector3(x / n, y / n, z / n);
  }
  /// Direction(u, v) for the whole row v, into dx, dy, dz (width each): the same operations,
  /// pixel by pixel, in a loop the compiler vectorizes.
  void Row(int v, double* dx, double* dy, double* dz) const;
  const Vector3& origin() const { return origin_; }

 private:
  PixelRays(const PinholeCamera& camera, const std::vector<double>& u_px,
            const std::vector<double>& v_px);
  Vector3 origin_;
  std::vector<double> column_[3];  // R(i, 0) * (u + 0.5 - cx) / fx per column
  std::vector<double> row_;        // R(i, 1) * (v + 0.5 - cy) / fy per row
  double last_[3];                 // R(i, 2) * 1
};

/// The shaded channels of a row of pixels: out[j] = std::lround(base[j] * factor[j]) (the
/// renderers' rounding of a palette channel times its shading, 0 <= the product < 2^31), in a
/// loop the compiler vectorizes.
void ShadeRow(const uint8_t* base, const double* factor, uint8_t* out, size_t n);

struct TableFrame {
  ImageRgb8 rgb;
  /// sim::Observation::label_image: index in scene.objects + 1, 0 for the table or nothing.
  std::vector<uint32_t> label_image;
};

/// sim::Render(scene, camera, options).rgb and .label_image for options.draw_floor =
/// `draw_floor` (the depth noise changes neither). tests/datagen:
/// DatagenFastPathsTest.TheTableRendererDrawsSimsPixels.
TableFrame RenderTable(const TabletopScene& scene, const PinholeCamera& camera,
                       bool draw_floor = true);

}  // namespace spatialcot::datagen::internal
