// sim/src/house_render_frame.cc's RenderHouse loop (rays through the pixel centres one image row
// at a time, HouseScene::CastAll, Shade with the palette) with its arithmetic kept expression for
// expression, less what only the depth image and the cloud need.
#include "house_frame.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "table_render.h"

namespace spatialcot::datagen::internal {
namespace {

using Rgb = std::array<uint8_t, 3>;

// sim/src/house_render_frame.cc's sky.
constexpr Rgb kBackgroundRgb{176, 204, 228};

// sim's Shade(rgb, n, view) is std::lround(rgb[i] * ShadeFactor(n, view)) per channel.
double ShadeFactor(const Vector3& normal_W, const Vector3& view_W) {
  static const Vector3 light = Vector3(0.45, 0.25, 1.0).normalized();
  const double sun = std::max(0.0, normal_W.dot(light));
  const double head = std::max(0.0, -normal_W.dot(view_W));
  return std::min(1.0, 0.22 + 0.45 * sun + 0.40 * head);
}

}  // namespace

sim::HouseObservation RenderHouseFrame(const sim::HouseScene& scene,
                                       const sim::HouseAgentPose& pose,
                                       const sim::HouseRenderOptions& options) {
  options.Validate();
  const PinholeCamera camera = sim::HouseAgentCamera(pose, options.camera);
  const int W = camera.width_px(), H = camera.height_px();
  sim::HouseObservation obs;
  obs.camera = camera;
  obs.rgb = ImageRgb8(W, H);
  obs.label_image.assign(static_cast<size_t>(W) * H, 0);
  obs.category_image.assign(static_cast<size_t>(W) * H, 0);
  std::vector<Rgb> palette(scene.instances().size() + 1);
  for (size_t l = 0; l < palette.size(); ++l) {
    palette[l] = sim::HouseSurfaceColour(scene, static_cast<uint32_t>(l));
  }
  const std::vector<sim::HouseInstance>& instances = scene.instances();
  const PixelRays pixel_rays(camera);
  std::vector<Ray> rays(static_cast<size_t>(W));
  std::vector<double> dx(rays.size()), dy(rays.size()), dz(rays.size());
  // Per channel of the row: the palette colour and the shading (1 for the sky: not shaded).
  std::vector<uint8_t> base(rays.size() * 3);
  std::vector<double> factor(base.size());
  for (int v = 0; v < H; ++v) {
    pixel_rays.Row(v, dx.data(), dy.data(), dz.data());
    for (size_t u = 0; u < rays.size(); ++u) {
      rays[u].origin = pixel_rays.origin();
      rays[u].direction = Vector3(dx[u], dy[u], dz[u]);
    }
    const std::vector<std::optional<sim::HouseHit>> hits = scene.CastAll(rays);
    for (int u = 0; u < W; ++u) {
      const size_t idx = static_cast<size_t>(v) * W + u;
      const std::optional<sim::HouseHit>& hit = hits[static_cast<size_t>(u)];
      uint8_t* px = base.data() + static_cast<size_t>(u) * 3;
      double* k = factor.data() + static_cast<size_t>(u) * 3;
      if (!hit) {
        px[0] = kBackgroundRgb[0], px[1] = kBackgroundRgb[1], px[2] = kBackgroundRgb[2];
        k[0] = k[1] = k[2] = 1.0;  // x * 1.0 is x
        continue;
      }
      const Rgb& rgb = palette[hit->label];
      px[0] = rgb[0], px[1] = rgb[1], px[2] = rgb[2];
      k[0] = k[1] = k[2] = ShadeFactor(hit->normal_W, rays[static_cast<size_t>(u)].direction);
      obs.label_image[idx] = hit->label;
      obs.category_image[idx] = instances[hit->label - 1].category;
    }
    ShadeRow(base.data(), factor.data(), obs.rgb.at(0, v), base.size());
  }
  return obs;
}

}  // namespace spatialcot::datagen::internal
