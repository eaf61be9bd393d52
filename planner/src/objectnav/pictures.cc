#include "objectnav/pictures.h"

#include "spatialcot/core/words.h"
#include "spatialcot/sim/house_map_image.h"
#include "spatialcot/sim/overlay.h"

namespace spatialcot::planner::objectnav {
namespace {

constexpr std::array<uint8_t, 3> kTrajectory = {40, 90, 230};
constexpr std::array<uint8_t, 3> kSubgoal = {30, 170, 60};
constexpr std::array<uint8_t, 3> kSnapped = {240, 150, 30};
constexpr std::array<uint8_t, 3> kFrontier = {210, 40, 210};
constexpr std::array<uint8_t, 3> kTarget = {220, 30, 30};

}  // namespace

ImageRgb8 DrawEpisodeMap(const NavWorld& world, const NavEpisodeRecord& record,
                         const std::string& target_type) {
  sim::HouseMapImageOptions image;
  image.labels = true;
  const ImageRgb8 base = sim::DrawHouseMap(world.map, image);
  const solvers::OccupancyGrid& g = world.map.grid();
  const double top = g.origin_m.y() + g.height * g.resolution_m;
  // DrawHouseMap's frame: x right from the grid corner, z up from the top edge.
  auto norm = [&](const Vector2& p_F) {
    return Vector2((p_F.x() - g.origin_m.x()) * image.pixels_per_m / base.width,
                   (top - p_F.y()) * image.pixels_per_m / base.height);
  };
  sim::Overlay overlay(base);
  for (size_t i = 1; i < record.trajectory_F.size(); ++i) {
    overlay.Arrow(norm(record.trajectory_F[i - 1]), norm(record.trajectory_F[i]), kTrajectory);
  }
  for (const Vector2& f : record.final_frontiers_F) overlay.Point(norm(f), kFrontier);
  for (const NavStepRecord& s : record.log) {
    if (s.subgoal_F) overlay.Point(norm(*s.subgoal_F), s.snapped ? kSnapped : kSubgoal);
  }
  for (const int i : world.house.ObjectsOfType(target_type)) {
    overlay.Point(norm(world.house.objects[static_cast<size_t>(i)].p_F), kTarget,
                  TypeWords(target_type));
  }
  if (!record.trajectory_F.empty()) overlay.Point(norm(record.trajectory_F.front()), kTrajectory, "start");
  overlay.Title((record.success ? "success: " : "failure: ") + std::string("find the ") +
                TypeWords(target_type) + " (level " + std::to_string(record.level) + ", " +
                std::to_string(record.steps) + " steps)");
  return overlay.Finish();
}

ImageRgb8 DrawStepFrame(const ImageRgb8& view, const PinholeCamera& camera,
                        const std::optional<Vector2>& proposed_norm,
                        const std::optional<Vector2>& floor_F, const std::string& title) {
  sim::Overlay overlay(view);
  if (proposed_norm) overlay.Point(*proposed_norm, kTarget, "proposed");
  if (floor_F) {
    const Result<Vector2> xy = camera.ProjectToNormalized(Vector3(floor_F->x(), floor_F->y(), 0.0));
    if (xy.ok() && PinholeCamera::InImage(*xy)) overlay.Point(*xy, kSubgoal, "subgoal");
  }
  overlay.Title(title);
  return overlay.Finish();
}

}  // namespace spatialcot::planner::objectnav
