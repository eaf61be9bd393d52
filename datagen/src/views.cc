#include "views.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "house_frame.h"
#include "spatialcot/core/coord_text.h"
#include "spatialcot/core/words.h"
#include "spatialcot/sim/generator.h"
#include "spatialcot/sim/render.h"
#include "table_render.h"

namespace spatialcot::datagen::internal {
namespace {

// Independent random streams: one for views, one for samples (alignment.cc).
constexpr uint64_t kViewStream = 0x7669657773ULL;       // "views"
constexpr uint64_t kSpareViewStream = 0x7370617265ULL;  // "spare"
// A view is drawn again (new pose or task) when it shows too little to ask about.
constexpr int kMaxViewAttempts = 64;
// A house view needs this much navigable floor in the image to ask where one can go.
constexpr int kMinNavigablePixels = 400;
// House views are taken level or one 30-degree look-down step below (the navigation loop's
// walking tilt), as the navigation episodes see the house.
constexpr double kTiltStepRad = 30.0 * std::numbers::pi / 180.0;

PixelTruth TruthFromLabels(const std::vector<uint32_t>& labels, int width, int height) {
  PixelTruth t;
  t.width = width;
  t.height = height;
  t.label = labels;
  // Per label (flat arrays, labels are small): pixel count and the sum of the pixel centres in
  // raster order.
  // The sums of the centres (u + 0.5, v + 0.5) are multiples of 0.5 far below 2^52: summed as
  // integers they are the exact doubles the raster-order sum of Vector2s gives.
  const uint32_t top = labels.empty() ? 0 : *std::max_element(labels.begin(), labels.end());
  std::vector<int64_t> pixels(static_cast<size_t>(top) + 1, 0);
  std::vector<int64_t> sum_u(pixels.size(), 0);
  std::vector<int64_t> sum_v(pixels.size(), 0);
  for (int v = 0; v < height; ++v) {
    const uint32_t* row = labels.data() + static_cast<size_t>(v) * width;
    for (int u = 0; u < width; ++u) {
      const uint32_t l = row[u];
      ++pixels[l];
      sum_u[l] += u;
      sum_v[l] += v;
    }
  }
  for (uint32_t l = 1; l <= top; ++l) {
    if (pixels[l] == 0) continue;
    PixelTruth::Instance& inst = t.instances[l];
    inst.pixels = static_cast<int>(pixels[l]);
    const Vector2 sum(static_cast<double>(sum_u[l]) + 0.5 * static_cast<double>(pixels[l]),
                      static_cast<double>(sum_v[l]) + 0.5 * static_cast<double>(pixels[l]));
    inst.centroid_px = sum / inst.pixels;
  }
  return t;
}

// Computes the view's interior pixels and reports whether some object can be pointed at:
// enough visible pixels and a pixel that keeps the margin (a thin fork may have none).
bool HasPointableObject(const AlignmentOptions& options, View& view) {
  view.interior =
      UniformWithin(view.truth.label, view.truth.width, view.truth.height, options.point_margin_px);
  const uint32_t top = view.truth.instances.empty() ? 0 : view.truth.instances.rbegin()->first;
  std::vector<uint8_t> has_interior(static_cast<size_t>(top) + 1, 0);
  for (size_t i = 0; i < view.interior.size(); ++i) {
    if (view.interior[i]) has_interior[view.truth.label[i]] = 1;
  }
  view.with_interior.clear();
  for (uint32_t l = 0; l <= top; ++l) {
    if (has_interior[l]) view.with_interior.push_back(l);
  }
  for (const auto& [label, inst] : view.truth.instances) {
    if (inst.object >= 0 && inst.pixels >= options.min_object_pixels && has_interior[label]) {
      return true;
    }
  }
  return false;
}

Result<View> DrawTabletopView(const AlignmentOptions& options, RandomGenerator& rng) {
  for (int attempt = 0; attempt < kMaxViewAttempts; ++attempt) {
    sim::GeneratorOptions g;
    g.level = static_cast<int>(rng.UniformInt(1, 4));
    g.seed = rng.NextU64() & 0xffffffffULL;
    const bool reference = rng.Bernoulli(0.5);
    Result<TabletopTask> task = sim::GenerateTask(g);
    if (!task.ok()) continue;
    View view;
    if (reference && task->reference_layout) task->scene = *task->reference_layout;
    view.camera = sim::TabletopCamera(task->scene, sim::CameraView::kOblique, options.width_px,
                                      options.height_px);
    // sim::Render's RGB and labels (no depth noise).
    TableFrame obs = RenderTable(task->scene, *view.camera);
    view.truth = TruthFromLabels(obs.label_image, options.width_px, options.height_px);
    for (auto& [label, inst] : view.truth.instances) {
      inst.object = static_cast<int>(label) - 1;
      inst.words = NormalizeWords(task->scene.objects[static_cast<size_t>(inst.object)].category);
    }
    if (!HasPointableObject(options, view)) continue;
    view.rgb = std::move(obs.rgb);
    view.source =
        Json{{"world", "tabletop"},        {"level", g.level},
             {"task_seed", g.seed},        {"layout", reference ? "reference" : "initial"},
             {"camera", "oblique"},        {"width", options.width_px},
             {"height", options.height_px}};
    view.task = std::move(task).value();
    return view;
  }
  return InfeasibleError("no tabletop task found in " + std::to_string(kMaxViewAttempts) +
                         " attempts");
}

// Floor and navigable-floor masks of a house view: the pixel shows a floor, and the floor point
// its centre's ray meets lies in a navigable cell of the map.
void HouseFloorMasks(const sim::HouseObservation& obs, const HouseCache::Entry& house, View& view) {
  const int w = view.truth.width;
  const int h = view.truth.height;
  view.floor.assign(static_cast<size_t>(w) * h, 0);
  view.navigable.assign(static_cast<size_t>(w) * h, 0);
  const uint16_t floor_category = static_cast<uint16_t>(sim::HouseSurface::kFloor);
  // camera.NormalizedToPlane(PixelCentre(u, v, w, h), floor plane), step for step: the ray
  // through the normalized centre, IntersectRayPlane (refused when parallel or behind).
  const PixelRays rays(obs.camera, w, h);
  const Plane floor{Vector3::UnitZ(), 0.0};
  const Vector3 origin = rays.origin();
  const double distance = floor.SignedDistance(origin);
  const solvers::OccupancyGrid& grid = house.map->grid();
  std::vector<double> dx(static_cast<size_t>(w)), dy(dx.size()), dz(dx.size());
  for (int v = 0; v < h; ++v) {
    rays.Row(v, dx.data(), dy.data(), dz.data());
    for (int u = 0; u < w; ++u) {
      const size_t i = view.truth.Index(u, v);
      if (obs.category_image[i] != floor_category) continue;
      view.floor[i] = 1;
      const size_t k = static_cast<size_t>(u);
      const Vector3 d(dx[k], dy[k], dz[k]);
      const double denom = floor.normal.dot(d);
      if (std::abs(denom) < 1e-12) continue;
      const double t = -distance / denom;
      if (t < 0.0) continue;
      const Vector3 p = origin + t * d;
      // HouseMap::IsNavigable(FloorPointOf(p)): the free cell of OccupancyGrid::CellAt.
      const Vector2 q = (sim::FloorPointOf(p) - grid.origin_m) / grid.resolution_m;
      const solvers::GridCell c{static_cast<int>(std::floor(q.x())),
                                static_cast<int>(std::floor(q.y()))};
      if (grid.IsFree(c)) view.navigable[i] = 1;
    }
  }
}

Result<View> DrawHouseView(const AlignmentOptions& options, RandomGenerator& rng,
                           HouseCache& houses) {
  sim::HouseRenderOptions render;
  render.depth_noise = false;
  render.camera.width_px = options.width_px;
  render.camera.height_px = options.height_px;
  for (int attempt = 0; attempt < kMaxViewAttempts; ++attempt) {
    const size_t index =
        static_cast<size_t>(rng.UniformInt(0, static_cast<int64_t>(houses.size()) - 1));
    const HouseCache::Entry& house = houses.Get(index);
    if (house.navigable.empty()) continue;
    const solvers::GridCell cell = house.navigable[static_cast<size_t>(
        rng.UniformInt(0, static_cast<int64_t>(house.navigable.size()) - 1))];
    sim::HouseAgentPose pose;
    pose.p_F = house.map->CellCentre(cell);
    pose.yaw_rad = rng.Uniform(-std::numbers::pi, std::numbers::pi);
    pose.tilt_rad = rng.Bernoulli(0.5) ? 0.0 : -kTiltStepRad;
    // sim::RenderHouse's RGB and label images (no depth or cloud: nothing here reads them).
    sim::HouseObservation obs = RenderHouseFrame(*house.scene, pose, render);
    View view;
    view.truth = TruthFromLabels(obs.label_image, options.width_px, options.height_px);
    for (auto& [label, inst] : view.truth.instances) {
      const sim::HouseInstance& hi = house.scene->instances()[label - 1];
      if (hi.surface != sim::HouseSurface::kObject) continue;
      inst.object = hi.index;
      inst.words = TypeWords(house.scene->categories()[hi.category]);
    }
    if (!HasPointableObject(options, view)) continue;
    HouseFloorMasks(obs, house, view);
    const auto navigable_pixels = std::count(view.navigable.begin(), view.navigable.end(), 1);
    if (navigable_pixels < kMinNavigablePixels) continue;
    view.rgb = obs.rgb;
    view.camera = obs.camera;
    view.house = &house;
    view.pose = pose;
    view.observation = std::make_shared<const sim::HouseObservation>(std::move(obs));
    view.ground.resize(view.floor.size());
    for (size_t i = 0; i < view.ground.size(); ++i) {
      view.ground[i] = view.navigable[i] ? 2 : (view.floor[i] ? 1 : 0);
    }
    view.ground_uniform =
        UniformWithin(view.ground, options.width_px, options.height_px, options.point_margin_px);
    view.source = Json{{"world", "house"},          {"house_index", house.house.index},
                       {"x", pose.p_F.x()},         {"z", pose.p_F.y()},
                       {"yaw_rad", pose.yaw_rad},   {"tilt_rad", pose.tilt_rad},
                       {"width", options.width_px}, {"height", options.height_px}};
    return view;
  }
  return InfeasibleError("no house view with an object and navigable floor in " +
                         std::to_string(kMaxViewAttempts) + " poses");
}

}  // namespace

std::pair<int, int> PixelOf(const Vector2& xy, int width, int height) {
  const int u = std::clamp(static_cast<int>(std::floor(xy.x() * width)), 0, width - 1);
  const int v = std::clamp(static_cast<int>(std::floor(xy.y() * height)), 0, height - 1);
  return {u, v};
}

Vector2 PixelCentre(int u, int v, int width, int height) {
  return {(u + 0.5) / width, (v + 0.5) / height};
}

Vector2 AsWritten(const Vector2& xy, int decimals) {
  const Vector2 clamped(std::clamp(xy.x(), 0.0, 1.0), std::clamp(xy.y(), 0.0, 1.0));
  const Result<Vector2> back = ParsePoint(FormatPoint(clamped, decimals));
  if (!back.ok()) std::abort();  // FormatPoint's output always parses
  return *back;
}

std::vector<uint8_t> UniformWithin(const std::vector<uint32_t>& key, int width, int height,
                                   int radius) {
  // Horizontal runs first: row_ok when the pixel's row run reaches `radius` both ways.
  std::vector<uint8_t> row_ok(key.size(), 0);
  for (int v = 0; v < height; ++v) {
    const size_t base = static_cast<size_t>(v) * width;
    int run_start = 0;
    for (int u = 0; u <= width; ++u) {
      if (u < width && (u == 0 || key[base + u] == key[base + u - 1])) continue;
      // [run_start, u) share a key.
      for (int x = run_start + radius; x < u - radius; ++x) row_ok[base + x] = 1;
      run_start = u;
    }
  }
  // Then vertical runs of row_ok pixels with one key, row by row: `run[u]` is the length of the
  // run ending at row v in column u; a run of 2 radius + 1 ending at v makes row v - radius's
  // pixel uniform (its window is in the image and has one key).
  std::vector<uint8_t> out(key.size(), 0);
  std::vector<int> run(static_cast<size_t>(width), 0);
  const int need = 2 * radius + 1;
  for (int v = 0; v < height; ++v) {
    const size_t base = static_cast<size_t>(v) * width;
    for (int u = 0; u < width; ++u) {
      const size_t i = base + u;
      int& r = run[static_cast<size_t>(u)];
      if (!row_ok[i]) {
        r = 0;
      } else if (v > 0 && r > 0 && key[i] == key[i - width]) {
        ++r;
      } else {
        r = 1;
      }
      if (r >= need) out[i - static_cast<size_t>(radius) * width] = 1;
    }
  }
  return out;
}

Result<std::unique_ptr<HouseCache>> HouseCache::Load(const std::filesystem::path& houses,
                                                     const std::filesystem::path& assets) {
  SPATIALCOT_ASSIGN_OR_RETURN(const sim::AssetDatabase db, sim::AssetDatabase::Read(assets));
  SPATIALCOT_ASSIGN_OR_RETURN(sim::HouseFile file, sim::ReadHouseFile(houses, db));
  if (file.houses.empty()) {
    return InvalidArgumentError("'" + houses.string() + "' has no usable house");
  }
  auto cache = std::make_unique<HouseCache>();
  cache->houses_ = std::move(file.houses);
  cache->entries_.resize(cache->houses_.size());
  for (size_t i = 0; i < cache->houses_.size(); ++i) {
    cache->once_.push_back(std::make_unique<std::once_flag>());
  }
  return cache;
}

const HouseCache::Entry& HouseCache::Get(size_t index) {
  std::call_once(*once_.at(index), [&] {
    auto e = std::make_unique<Entry>();
    e->house = houses_[index];
    e->scene = std::make_unique<sim::HouseScene>(sim::HouseScene::Build(e->house));
    e->map = std::make_unique<sim::HouseMap>(sim::HouseMap::Build(e->house));
    e->navigable = e->map->NavigableCells();
    entries_[index] = std::move(e);
  });
  return *entries_[index];
}

std::optional<size_t> HouseCache::FindLine(int line) const {
  for (size_t i = 0; i < houses_.size(); ++i) {
    if (houses_[i].index == line) return i;
  }
  return std::nullopt;
}

Result<View> DrawFrom(const AlignmentOptions& options, RandomGenerator& rng, HouseCache* houses) {
  if (options.world == DataWorld::kHouse && !houses) std::abort();  // the caller loads them
  return options.world == DataWorld::kTabletop ? DrawTabletopView(options, rng)
                                               : DrawHouseView(options, rng, *houses);
}

Result<View> DrawView(const AlignmentOptions& options, int64_t index, HouseCache* houses) {
  RandomGenerator rng =
      RandomGenerator(options.seed ^ kViewStream).Fork(static_cast<uint64_t>(index));
  return DrawFrom(options, rng, houses);
}

Result<View> DrawSpareView(const AlignmentOptions& options, int64_t sample, int attempt,
                           HouseCache* houses) {
  RandomGenerator rng =
      RandomGenerator(options.seed ^ kSpareViewStream)
          .Fork(static_cast<uint64_t>(sample) * 1024 + static_cast<uint64_t>(attempt));
  return DrawFrom(options, rng, houses);
}

}  // namespace spatialcot::datagen::internal
