// The house renderer (Embree) against an independent brute-force ray caster written here:
// ray-polygon for floors and ceilings, ray-rectangle with holes for walls, ray-box (slabs) for
// objects. On a hand-made house (two rooms, one L-shaped, a door, a window, a sofa) and on
// ProcTHOR tiny-val houses from ../shared/data.
#include "spatialcot/sim/house_render.h"

#include <gtest/gtest.h>

#include "../cli_helpers.h"
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>

#include "spatialcot/core/io.h"
#include "spatialcot/sim/house.h"

namespace spatialcot::sim {
namespace {

using ::spatialcot::test::RunCli;

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;
constexpr double kFrameM = 0.06;  // HouseSceneOptions::door_frame_width_m's default

// ---- The independent caster --------------------------------------------------------------

// What the reference hit: a kind and an index into the House's rooms, walls, doors or objects.
struct RefHit {
  HouseSurface surface = HouseSurface::kNone;
  int index = -1;
  double t = std::numeric_limits<double>::infinity();
};

bool EvenOddInside(const Polygon2& poly, const Vector2& p) {
  bool inside = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vector2 &a = poly[i], &b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

double RoomCeiling(const House& h, int r) {
  double top = 0.0, any = 0.0;
  for (const HouseWall& w : h.walls) {
    any = std::max(any, w.height_m);
    if (w.room == r) top = std::max(top, w.height_m);
  }
  return top > 0.0 ? top : any;
}

// Ray in W = (x_F, z_F, height). Brute force over every primitive.
RefHit ReferenceCast(const House& h, const Vector3& o, const Vector3& d) {
  RefHit best;
  auto take = [&](HouseSurface s, int i, double t) {
    if (t > 1e-6 && t < best.t) best = {s, i, t};
  };
  for (size_t r = 0; r < h.rooms.size(); ++r) {
    if (std::abs(d.z()) < 1e-12) break;
    for (const auto& [s, z] : {std::pair{HouseSurface::kFloor, 0.0},
                               std::pair{HouseSurface::kCeiling, RoomCeiling(h, int(r))}}) {
      const double t = (z - o.z()) / d.z();
      const Vector3 p = o + t * d;
      if (EvenOddInside(h.rooms[r].floor_F, Vector2(p.x(), p.y()))) take(s, int(r), t);
    }
  }
  for (size_t w = 0; w < h.walls.size(); ++w) {
    const HouseWall& wall = h.walls[w];
    if (wall.empty) continue;
    const Vector2 e = wall.end_F - wall.start_F;
    const double L = e.norm();
    const Vector2 u = e / L;
    const Vector3 n(-u.y(), u.x(), 0.0);
    const double denom = n.dot(d);
    if (std::abs(denom) < 1e-12) continue;
    const double t = n.dot(Vector3(wall.start_F.x(), wall.start_F.y(), 0.0) - o) / denom;
    const Vector3 p = o + t * d;
    const double s = (Vector2(p.x(), p.y()) - wall.start_F).dot(u), z = p.z();
    if (s < 0 || s > L || z < 0 || z > wall.height_m) continue;
    HouseSurface kind = HouseSurface::kWall;
    int index = int(w);
    bool hole = false;
    for (const WallOpening& op : wall.openings) {
      if (s > op.start_m && s < op.end_m && z > op.bottom_m && z < op.top_m) hole = true;
    }
    if (hole) continue;
    for (const WallOpening& op : wall.openings) {
      if (op.kind == OpeningKind::kDoor && s > op.start_m - kFrameM && s < op.end_m + kFrameM &&
          z > op.bottom_m && z < op.top_m + kFrameM) {
        kind = HouseSurface::kDoorFrame;
        index = op.door;
      }
    }
    take(kind, index, t);
  }
  for (size_t i = 0; i < h.objects.size(); ++i) {
    const HouseObject& ob = h.objects[i];
    if (!(ob.size_m.minCoeff() > 0.0)) continue;
    // Box frame: x along yaw, y along yaw + 90 degrees (the box's local +z), z up.
    const double c = std::cos(ob.yaw_rad), s = std::sin(ob.yaw_rad);
    const Vector3 q = o - Vector3(ob.p_F.x(), ob.p_F.y(), ob.centre_height_m);
    const Vector3 ol(c * q.x() + s * q.y(), -s * q.x() + c * q.y(), q.z());
    const Vector3 dl(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
    const Vector3 half(0.5 * ob.size_m.x(), 0.5 * ob.size_m.z(), 0.5 * ob.size_m.y());
    double t0 = -std::numeric_limits<double>::infinity(), t1 = -t0;
    bool miss = false;
    for (int k = 0; k < 3 && !miss; ++k) {
      if (std::abs(dl[k]) < 1e-15) {
        miss = std::abs(ol[k]) > half[k];
        continue;
      }
      double a = (-half[k] - ol[k]) / dl[k], b = (half[k] - ol[k]) / dl[k];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
    }
    if (!miss && t0 <= t1) take(HouseSurface::kObject, int(i), t0 > 1e-6 ? t0 : t1);
  }
  return best;
}

bool SameWallSegment(const House& h, int a, int b) {
  const HouseWall &wa = h.walls[a], &wb = h.walls[b];
  return ((wa.start_F - wb.start_F).norm() < 1e-3 && (wa.end_F - wb.end_F).norm() < 1e-3) ||
         ((wa.start_F - wb.end_F).norm() < 1e-3 && (wa.end_F - wb.start_F).norm() < 1e-3);
}

// The rendered instance is what the reference hit (walls: any copy of the same segment).
bool Agrees(const HouseScene& scene, uint32_t label, const RefHit& ref) {
  if (ref.surface == HouseSurface::kNone) return label == 0;
  if (label == 0) return false;
  const HouseInstance& inst = scene.instances()[label - 1];
  if (inst.surface != ref.surface) return false;
  if (inst.surface == HouseSurface::kWall)
    return SameWallSegment(scene.house(), inst.index, ref.index);
  return inst.index == ref.index;
}

struct Comparison {
  int sampled = 0;
  int compared = 0;  // depth within range and agreed
  int edge = 0;      // disagreements explained by a ray within 1e-4 rad of another surface
  int bad = 0;
  double max_depth_error_m = 0.0;
  std::string first_bad;
};

// Samples every `step`-th pixel of a noise-free frame and compares with the reference.
Comparison Compare(const HouseScene& scene, const HouseObservation& obs, double max_range_m,
                   int step) {
  Comparison c;
  const House& h = scene.house();
  const PinholeCamera& cam = obs.camera;
  const Vector3 z_W = cam.X_WC().linear().col(2);
  for (int v = step / 2; v < cam.height_px(); v += step) {
    for (int u = step / 2; u < cam.width_px(); u += step) {
      ++c.sampled;
      const size_t idx = size_t(v) * cam.width_px() + u;
      const Ray ray = cam.RayThroughPixel(Vector2(u + 0.5, v + 0.5));
      const RefHit ref = ReferenceCast(h, ray.origin, ray.direction);
      const uint32_t label = obs.label_image[idx];
      if (!Agrees(scene, label, ref)) {
        // An edge ray: a slightly turned ray sees what the renderer saw.
        bool explained = false;
        for (int k = 0; k < 8 && !explained; ++k) {
          const double a = 2 * kPi * k / 8;
          const Vector3 jitter = 1e-4 * (std::cos(a) * cam.X_WC().linear().col(0) +
                                         std::sin(a) * cam.X_WC().linear().col(1));
          const Vector3 d = (ray.direction + jitter).normalized();
          explained = Agrees(scene, label, ReferenceCast(h, ray.origin, d));
        }
        if (explained) {
          ++c.edge;
        } else if (++c.bad == 1) {
          c.first_bad = "pixel (" + std::to_string(u) + ", " + std::to_string(v) + ") label " +
                        std::to_string(label) + " vs reference kind " +
                        std::to_string(int(ref.surface)) + " index " + std::to_string(ref.index);
        }
        continue;
      }
      const double ref_depth = ref.t * ray.direction.dot(z_W);
      const float depth = obs.depth.depth_m[idx];
      if (ref.surface == HouseSurface::kNone || ref_depth > max_range_m) {
        if (!std::isnan(depth) && ++c.bad == 1) c.first_bad = "depth where none expected";
        continue;
      }
      ++c.compared;
      c.max_depth_error_m = std::max(c.max_depth_error_m, std::abs(double(depth) - ref_depth));
      if (std::abs(double(depth) - ref_depth) > 1e-3 && ++c.bad == 1)
        c.first_bad = "depth " + std::to_string(depth) + " vs " + std::to_string(ref_depth);
    }
  }
  return c;
}

// ---- The hand-made house -----------------------------------------------------------------

HouseWall Wall(const std::string& id, int room, Vector2 a, Vector2 b) {
  HouseWall w;
  w.id = id;
  w.room = room;
  w.start_F = a;
  w.end_F = b;
  w.height_m = 2.5;
  return w;
}

// Room 0 "Kitchen" [0, 4] x [0, 4]; room 1 "Bedroom" an L: (8,2) (6,2) (6,4) (4,4) (4,0)
// (8,0). The shared wall x = 4 (twice, once per room, opposite directions) has a door at
// z in [1.0, 1.9] up to 2.1 m; room 0's wall z = 0 has a window x in [1, 2], heights [1, 2].
// A sofa in room 1 at (7, 1), yawed 30 degrees.
House HandMadeHouse() {
  House h;
  h.name = "hand-made";
  h.rooms.push_back({"room|0", "Kitchen", {{0, 0}, {4, 0}, {4, 4}, {0, 4}}});
  // Listed from (8, 2), a vertex that does not see the whole L: a fan from it would cover the
  // notch, only ear clipping gives the floor.
  h.rooms.push_back({"room|1", "Bedroom", {{8, 2}, {6, 2}, {6, 4}, {4, 4}, {4, 0}, {8, 0}}});
  for (int r = 0; r < 2; ++r) {
    const Polygon2& p = h.rooms[r].floor_F;
    for (size_t i = 0; i < p.size(); ++i)
      h.walls.push_back(Wall("wall|" + std::to_string(r) + "|" + std::to_string(i), r, p[i],
                             p[(i + 1) % p.size()]));
  }
  HouseDoor door;
  door.id = "door|0|1";
  door.room0 = 0;
  door.room1 = 1;
  door.start_F = {4, 1.0};
  door.end_F = {4, 1.9};
  door.top_m = 2.1;
  h.doors.push_back(door);
  // Room 0's wall 1 runs (4,0) -> (4,4); room 1's wall 7 runs (4,4) -> (4,0).
  h.walls[1].openings.push_back({OpeningKind::kDoor, 0, 1.0, 1.9, 0.0, 2.1});
  h.walls[7].openings.push_back({OpeningKind::kDoor, 0, 2.1, 3.0, 0.0, 2.1});
  h.walls[0].openings.push_back({OpeningKind::kWindow, -1, 1.0, 2.0, 1.0, 2.0});
  HouseObject sofa;
  sofa.id = "sofa|1";
  sofa.type = "Sofa";
  sofa.p_F = {7.0, 1.0};
  sofa.size_m = {1.6, 0.8, 0.8};
  sofa.centre_height_m = 0.4;
  sofa.yaw_rad = kPi / 6;
  h.objects.push_back(sofa);
  return h;
}

HouseRenderOptions Exact(double max_range_m = 20.0) {
  HouseRenderOptions o;
  o.depth_noise = false;
  o.max_range_m = max_range_m;
  return o;
}

TEST(HouseRenderCamera, AgentCameraFollowsThePose) {
  HouseAgentPose pose;
  pose.p_F = {1.0, 2.0};
  pose.yaw_rad = kPi / 2;  // facing +z_F = +y_W
  const PinholeCamera cam = HouseAgentCamera(pose);
  EXPECT_TRUE(cam.X_WC().translation().isApprox(Vector3(1.0, 2.0, 0.88)));
  EXPECT_TRUE(cam.X_WC().linear().col(2).isApprox(Vector3(0, 1, 0)));
  EXPECT_TRUE(cam.X_WC().linear().col(0).isApprox(Vector3(1, 0, 0)));   // right of +z_F is +x_F
  EXPECT_TRUE(cam.X_WC().linear().col(1).isApprox(Vector3(0, 0, -1)));  // image down
  EXPECT_NEAR(cam.intrinsics().fx_px, 320.0 / std::tan(39.5 * kPi / 180), 1e-9);
  EXPECT_EQ(cam.width_px(), 640);
  EXPECT_EQ(cam.height_px(), 480);
  // A point ahead and to the agent's left (-x_F) is in the left half of the image.
  const Vector2 uv = *cam.ProjectToPixel(HouseToWorld({0.5, 4.0}, 0.88));
  EXPECT_LT(uv.x(), 320.0);
  EXPECT_NEAR(uv.y(), 240.0, 1e-9);
  pose.tilt_rad = kPi / 6;  // look up 30 degrees
  const PinholeCamera up = HouseAgentCamera(pose);
  EXPECT_NEAR(up.X_WC().linear().col(2).z(), 0.5, 1e-12);
  EXPECT_TRUE(FloorPointOf(up.X_WC().translation()).isApprox(pose.p_F));
  pose.tilt_rad = kPi / 2;
  EXPECT_THROW(HouseAgentCamera(pose), std::invalid_argument);
}

TEST(HouseRender, HandMadeDepthAndLabelsMatchIndependentCasting) {
  const HouseScene scene = HouseScene::Build(HandMadeHouse());
  const std::vector<HouseAgentPose> poses{
      {{2.0, 1.45}, 0.0, 0.0},           // through the door
      {{1.0, 3.0}, -kPi / 4, -kPi / 6},  // down at the window wall
      {{7.2, 0.5}, kPi * 0.75, 0.0},     // the L room, the sofa behind
      {{5.0, 3.5}, -kPi / 2, kPi / 6},   // looking up: ceilings
      {{0.5, 0.5}, kPi / 4, -kPi / 3},   // a corner, steeply down
  };
  for (const HouseAgentPose& pose : poses) {
    SCOPED_TRACE(::testing::Message() << "pose " << pose.p_F.transpose() << " " << pose.yaw_rad);
    const HouseObservation obs = RenderHouse(scene, pose, Exact());
    const Comparison c = Compare(scene, obs, 20.0, 5);
    EXPECT_EQ(c.bad, 0) << c.first_bad;
    EXPECT_GT(c.compared, c.sampled * 9 / 10);
    EXPECT_LE(c.edge, c.sampled / 100);
    EXPECT_LT(c.max_depth_error_m, 1e-3);
  }
}

TEST(HouseRender, PacketCastsEqualSingleCasts) {
  const HouseScene scene = HouseScene::Build(HandMadeHouse());
  const PinholeCamera cam = HouseAgentCamera({{2.0, 1.45}, 0.2, -0.1});
  std::vector<Ray> rays;
  for (int v = 0; v < 480; v += 7) {
    for (int u = 0; u < 640; u += 3) rays.push_back(cam.RayThroughPixel({u + 0.5, v + 0.5}));
  }
  rays.resize(rays.size() - 5);  // not a multiple of the packet size
  const auto hits = scene.CastAll(rays);
  ASSERT_EQ(hits.size(), rays.size());
  int hit = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    const auto single = scene.Cast(rays[i]);
    ASSERT_EQ(single.has_value(), hits[i].has_value()) << i;
    if (!single) continue;
    ++hit;
    EXPECT_EQ(single->label, hits[i]->label) << i;
    EXPECT_EQ(single->t, hits[i]->t) << i;
  }
  EXPECT_GT(hit, int(rays.size()) * 9 / 10);
}

TEST(HouseRender, FloorOfTheLShapedRoomFromAbove) {
  // High camera (below the 2.5 m ceiling) looking straight-ish down at the L's notch: the notch
  // is no floor (the walls around it and what lies beyond are seen instead).
  const HouseScene scene = HouseScene::Build(HandMadeHouse());
  HouseRenderOptions o = Exact();
  o.camera.height_m = 2.4;
  const HouseObservation obs = RenderHouse(scene, {{6.0, 2.0}, 0.0, -80 * kPi / 180}, o);
  const Comparison c = Compare(scene, obs, 20.0, 4);
  EXPECT_EQ(c.bad, 0) << c.first_bad;
  EXPECT_LT(c.max_depth_error_m, 1e-3);
  int floor1 = 0;
  for (uint32_t l : obs.label_image) {
    if (l == 0) continue;
    const HouseInstance& inst = scene.instances()[l - 1];
    floor1 += inst.surface == HouseSurface::kFloor && inst.index == 1;
  }
  EXPECT_GT(floor1, 1000);
}

TEST(HouseRender, WallInFrontGivesItsDistance) {
  const HouseScene scene = HouseScene::Build(HandMadeHouse());
  // 2 m in front of the shared wall, away from the door: the centre ray stops at the wall,
  // never the bedroom behind it.
  const HouseObservation obs = RenderHouse(scene, {{2.0, 3.0}, 0.0, 0.0}, Exact());
  const size_t centre = size_t(240) * 640 + 320;
  EXPECT_NEAR(obs.depth.depth_m[centre], 2.0, 1e-4);
  const uint32_t l = obs.label_image[centre];
  ASSERT_GT(l, 0u);
  EXPECT_EQ(scene.instances()[l - 1].surface, HouseSurface::kWall);
  EXPECT_EQ(obs.category_image[centre], 2);
  EXPECT_EQ(scene.categories()[obs.category_image[centre]], "wall");
  // No pixel's depth lies beyond the wall plane where the wall is solid (outside the door).
  for (int v = 0; v < 480; v += 3) {
    for (int u = 0; u < 640; u += 3) {
      const Ray ray = obs.camera.RayThroughPixel(Vector2(u + 0.5, v + 0.5));
      if (ray.direction.x() <= 1e-6) continue;
      const double t_wall = (4.0 - ray.origin.x()) / ray.direction.x();
      const Vector3 p = ray.origin + t_wall * ray.direction;
      const bool in_door = p.y() > 1.0 && p.y() < 1.9 && p.z() < 2.1;
      if (in_door || p.y() < 0 || p.y() > 4 || p.z() < 0 || p.z() > 2.5) continue;
      const double depth = obs.depth.depth_m[size_t(v) * 640 + u];
      EXPECT_LE(depth, t_wall * ray.direction.dot(obs.camera.X_WC().linear().col(2)) + 1e-4)
          << u << "," << v;
    }
  }
}

TEST(HouseRender, DoorOpeningIsSeenThrough) {
  const HouseScene scene = HouseScene::Build(HandMadeHouse());
  // Facing the door: the centre ray passes the opening (z = 1.45, height 0.88) into the bedroom
  // and hits its far wall x = 8 (6 m), past the 5 m of the default range: NaN depth there.
  const HouseAgentPose pose{{2.0, 1.45}, 0.0, 0.0};
  const HouseObservation exact = RenderHouse(scene, pose, Exact());
  const size_t centre = size_t(240) * 640 + 320;
  EXPECT_NEAR(exact.depth.depth_m[centre], 6.0, 1e-4);
  const HouseInstance& seen = scene.instances()[exact.label_image[centre] - 1];
  EXPECT_EQ(seen.surface, HouseSurface::kWall);
  EXPECT_EQ(seen.index, 9);  // room 1's wall (8,0) -> (8,2)
  HouseRenderOptions o = Exact();
  o.max_range_m = 5.0;
  const HouseObservation ranged = RenderHouse(scene, pose, o);
  EXPECT_TRUE(std::isnan(ranged.depth.depth_m[centre]));
  EXPECT_TRUE(std::isnan(ranged.cloud.points[centre].z));
  EXPECT_EQ(ranged.label_image[centre], exact.label_image[centre]);  // still seen
  // The door's frame is seen beside the opening.
  bool frame = false;
  for (uint32_t l : exact.label_image)
    frame = frame || (l > 0 && scene.instances()[l - 1].surface == HouseSurface::kDoorFrame);
  EXPECT_TRUE(frame);
}

TEST(HouseRender, CloudIsTheDepthInTheCameraFrameAndMapsBackToTheFloor) {
  const HouseScene scene = HouseScene::Build(HandMadeHouse());
  const HouseObservation obs = RenderHouse(scene, {{1.0, 3.0}, -kPi / 4, -kPi / 6}, Exact());
  int floor_points = 0;
  for (size_t i = 0; i < obs.cloud.points.size(); ++i) {
    const CloudPoint& p = obs.cloud.points[i];
    if (std::isnan(obs.depth.depth_m[i])) {
      EXPECT_TRUE(std::isnan(p.z));
      continue;
    }
    EXPECT_FLOAT_EQ(p.z, obs.depth.depth_m[i]);
    EXPECT_EQ(p.label, obs.label_image[i]);
    const HouseInstance& inst = scene.instances()[p.label - 1];
    if (inst.surface != HouseSurface::kFloor) continue;
    ++floor_points;
    const Vector3 p_W = obs.camera.X_WC() * Vector3(p.x, p.y, p.z);
    EXPECT_NEAR(p_W.z(), 0.0, 1e-4);
    EXPECT_EQ(scene.house().RoomAt(FloorPointOf(p_W)), inst.index);
  }
  EXPECT_GT(floor_points, 10000);
}

std::vector<uint8_t> Bytes(const HouseObservation& o) {
  std::vector<uint8_t> b(o.rgb.data);
  const auto* d = reinterpret_cast<const uint8_t*>(o.depth.depth_m.data());
  b.insert(b.end(), d, d + o.depth.depth_m.size() * sizeof(float));
  // Field by field: CloudPoint has padding.
  for (const CloudPoint& p : o.cloud.points) {
    for (const float f : {p.x, p.y, p.z}) {
      const auto* fb = reinterpret_cast<const uint8_t*>(&f);
      b.insert(b.end(), fb, fb + sizeof(float));
    }
    b.insert(b.end(), {p.r, p.g, p.b});
    const auto* lb = reinterpret_cast<const uint8_t*>(&p.label);
    b.insert(b.end(), lb, lb + sizeof(uint32_t));
  }
  return b;
}

TEST(HouseRender, SameSeedSameBytesOtherSeedOtherNoise) {
  const HouseAgentPose pose{{2.0, 1.45}, 0.3, -0.2};
  HouseRenderOptions o;
  o.seed = 11;
  const HouseObservation a = RenderHouse(HouseScene::Build(HandMadeHouse()), pose, o);
  const HouseObservation b = RenderHouse(HouseScene::Build(HandMadeHouse()), pose, o);
  EXPECT_EQ(Bytes(a), Bytes(b));
  o.seed = 12;
  const HouseObservation c = RenderHouse(HouseScene::Build(HandMadeHouse()), pose, o);
  EXPECT_EQ(a.rgb.data, c.rgb.data);
  EXPECT_EQ(a.label_image, c.label_image);
  EXPECT_NE(a.depth.depth_m, c.depth.depth_m);
  // The noise has the model's size: sigma = 0.002 m * depth^2.
  const HouseObservation exact = RenderHouse(HouseScene::Build(HandMadeHouse()), pose, Exact(5.0));
  double sum = 0.0, sum_sigma = 0.0;
  int n = 0;
  for (size_t i = 0; i < a.depth.depth_m.size(); ++i) {
    const double z = exact.depth.depth_m[i];
    if (std::isnan(z) || std::isnan(a.depth.depth_m[i])) continue;
    const double e = (a.depth.depth_m[i] - z) / (0.002 * z * z);
    sum += e * e;
    ++n;
  }
  sum_sigma = std::sqrt(sum / n);
  EXPECT_NEAR(sum_sigma, 1.0, 0.05);
}

TEST(HouseRender, MarksNameTheVisibleObjectsAndRooms) {
  const HouseScene scene = HouseScene::Build(HandMadeHouse());
  const HouseObservation obs = RenderHouse(scene, {{5.0, 0.4}, 0.2, -0.3}, Exact());
  const std::vector<HouseMark> marks = HouseMarks(scene, obs);
  std::set<std::string> texts;
  for (const HouseMark& m : marks) {
    texts.insert(m.text);
    // The mark sits on a pixel of its instance.
    const int u = int(m.xy_norm.x() * 640), v = int(m.xy_norm.y() * 480);
    EXPECT_EQ(obs.label_image[size_t(v) * 640 + u], m.label) << m.text;
  }
  EXPECT_TRUE(texts.count("Sofa"));
  // The sofa (object 0) is in view; from the kitchen, facing away from the door, it is not.
  const std::map<int, int> seen = VisibleObjectPixels(scene, obs);
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_GT(seen.at(0), 1000);
  EXPECT_TRUE(
      VisibleObjectPixels(scene, RenderHouse(scene, {{2.0, 2.0}, kPi, 0.0}, Exact())).empty());
  EXPECT_TRUE(texts.count("Bedroom"));
  EXPECT_FALSE(texts.count("Kitchen"));  // behind the agent
  const ImageRgb8 annotated = AnnotateHouseImage(scene, obs);
  EXPECT_EQ(annotated.width, 640);
  EXPECT_NE(annotated.data, obs.rgb.data);
}

// ---- tiny-val ----------------------------------------------------------------------------

// The ProcTHOR folder (FindDataFile: $SPATIALCOT_DATA, data/, ../shared/data); the repository's
// data/ path when no folder has it, so that the tests skip naming it.
fs::path ProcthorDir() {
  const Result<fs::path> found = FindDataFile("houses/procthor/tiny-val.jsonl.gz");
  return found.ok() ? found->parent_path() : fs::path("data/houses/procthor");
}

const HouseFile* TinyVal() {
  static const HouseFile* file = []() -> const HouseFile* {
    const fs::path houses = ProcthorDir() / "tiny-val.jsonl.gz";
    if (!fs::exists(houses) || !fs::exists(ProcthorDir() / "asset-database.json")) return nullptr;
    const Result<AssetDatabase> db = AssetDatabase::Read(ProcthorDir() / "asset-database.json");
    if (!db.ok()) return nullptr;
    Result<HouseFile> f = ReadHouseFile(houses, *db);
    return f.ok() ? new HouseFile(std::move(f).value()) : nullptr;
  }();
  return file;
}

TEST(HouseRenderTinyVal, DepthAndLabelsMatchIndependentCasting) {
  if (TinyVal() == nullptr)
    GTEST_SKIP() << "ProcTHOR tiny-val not found under " << ProcthorDir()
                 << " (set SPATIALCOT_DATA or provide ../shared/data/houses/procthor)";
  const std::vector<House>& houses = TinyVal()->houses;
  for (size_t i = 0; i < houses.size(); i += 4) {
    const House& h = houses[i];
    SCOPED_TRACE(h.name);
    const HouseScene scene = HouseScene::Build(h);
    // The suggested start, facing four ways, level and looking down.
    for (int k = 0; k < 4; ++k) {
      const HouseAgentPose pose{h.agent_start_F, h.agent_start_yaw_rad + k * kPi / 2,
                                k % 2 ? -kPi / 6 : 0.0};
      const HouseObservation obs = RenderHouse(scene, pose, Exact());
      const Comparison c = Compare(scene, obs, 20.0, 9);
      EXPECT_EQ(c.bad, 0) << c.first_bad;
      EXPECT_LE(c.edge, c.sampled / 100);
      EXPECT_LT(c.max_depth_error_m, 1e-3);
      EXPECT_GT(c.compared, c.sampled / 2);
    }
  }
}

TEST(HouseRenderTinyVal, EveryRoomFloorIsCoveredExactlyOnce) {
  if (TinyVal() == nullptr) GTEST_SKIP() << "ProcTHOR tiny-val not found under " << ProcthorDir();
  // Vertical rays down from 0.5 m on a 10 cm grid, away from objects: a point on a room's floor
  // hits that floor (the ear-clipped triangles cover the polygon), a point on no floor hits none.
  for (const House& h : TinyVal()->houses) {
    SCOPED_TRACE(h.name);
    const HouseScene scene = HouseScene::Build(h);
    const auto [lo, hi] = h.FloorBounds();
    std::vector<Polygon2> footprints;
    std::vector<std::pair<Vector2, Vector2>> boxes;
    for (const HouseObject& o : h.objects) {
      footprints.push_back(o.Footprint());
      boxes.push_back(PolygonBounds(footprints.back()));
    }
    int checked = 0, wrong = 0;
    for (double x = lo.x() + 0.05; x < hi.x(); x += 0.1) {
      for (double z = lo.y() + 0.05; z < hi.y(); z += 0.1) {
        const Vector2 p(x, z);
        bool near_object = false;
        for (size_t i = 0; i < footprints.size() && !near_object; ++i) {
          const auto& [bl, bh] = boxes[i];
          if (p.x() < bl.x() - 0.02 || p.x() > bh.x() + 0.02 || p.y() < bl.y() - 0.02 ||
              p.y() > bh.y() + 0.02)
            continue;
          near_object = PolygonContains(footprints[i], p, 0.02);
        }
        int room = -1;
        bool on_edge = false;
        for (size_t r = 0; r < h.rooms.size(); ++r) {
          if (PolygonContains(h.rooms[r].floor_F, p, 0.0)) room = int(r);
          on_edge = on_edge || std::abs(SignedDistanceToPolygon(h.rooms[r].floor_F, p)) < 0.01;
        }
        if (near_object || on_edge) continue;
        const auto hit = scene.Cast({HouseToWorld(p, 0.5), -Vector3::UnitZ()});
        const bool floor = hit && scene.instances()[hit->label - 1].surface == HouseSurface::kFloor;
        ++checked;
        if (room >= 0) {
          wrong += !(floor && scene.instances()[hit->label - 1].index == room &&
                     std::abs(hit->t - 0.5) < 1e-6);
        } else {
          wrong += floor;
        }
      }
    }
    EXPECT_EQ(wrong, 0) << "of " << checked;
    EXPECT_GT(checked, 1000);
  }
}

// `spatialcot house render`, run as a user would.
const std::string kBin = SPATIALCOT_BIN_DIR "/spatialcot";

std::string FileBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(HouseRenderCli, WritesTheFrameFilesIdenticallyAndRefusesBadPoses) {
  if (TinyVal() == nullptr) GTEST_SKIP() << "ProcTHOR tiny-val not found under " << ProcthorDir();
  if (!fs::exists(kBin)) GTEST_SKIP() << "spatialcot binary not built: " << kBin;
  const fs::path dir = fs::temp_directory_path() / ("house_render_cli_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string base = "house render " + (ProcthorDir() / "tiny-val.jsonl.gz").string() +
                           " --assets " + (ProcthorDir() / "asset-database.json").string() +
                           " --index 11 --pose 6.25,3.75,-90 --tilt-deg -10 --annotated --out ";
  ASSERT_EQ(RunCli(base + (dir / "a").string() + " --seed 3", dir / "log.txt"), 0)
      << FileBytes(dir / "log.txt");
  ASSERT_EQ(RunCli(base + (dir / "b").string() + " --seed 3", dir / "log.txt"), 0);
  ASSERT_EQ(RunCli(base + (dir / "c").string() + " --seed 4", dir / "log.txt"), 0);
  for (const char* f :
       {"rgb.png", "depth.png", "depth_mm.png", "labels.png", "cloud.pcd", "annotated.png"}) {
    SCOPED_TRACE(f);
    EXPECT_GT(fs::file_size(dir / "a" / f), 1000u);
    EXPECT_EQ(FileBytes(dir / "a" / f), FileBytes(dir / "b" / f));
  }
  EXPECT_EQ(FileBytes(dir / "a" / "rgb.png"), FileBytes(dir / "c" / "rgb.png"));
  EXPECT_NE(FileBytes(dir / "a" / "cloud.pcd"), FileBytes(dir / "c" / "cloud.pcd"));
  EXPECT_NE(FileBytes(dir / "a" / "rgb.png"), FileBytes(dir / "a" / "annotated.png"));
  // A malformed pose or a vertical tilt fails with a message and leaves the outputs as they were.
  const std::string before = FileBytes(dir / "a" / "rgb.png");
  const std::string bad = "house render " + (ProcthorDir() / "tiny-val.jsonl.gz").string() +
                          " --assets " + (ProcthorDir() / "asset-database.json").string() +
                          " --index 11 --out " + (dir / "a").string();
  EXPECT_EQ(RunCli(bad + " --pose 6.25,3.75", dir / "err.txt"), 2);
  EXPECT_NE(FileBytes(dir / "err.txt").find("x,z,yaw_deg"), std::string::npos);
  EXPECT_EQ(RunCli(bad + " --pose 6.25,3.75,0 --tilt-deg 90", dir / "err.txt"), 2);
  EXPECT_NE(FileBytes(dir / "err.txt").find("tilt"), std::string::npos);
  EXPECT_EQ(FileBytes(dir / "a" / "rgb.png"), before);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace spatialcot::sim
