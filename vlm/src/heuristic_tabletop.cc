// The heuristic's tabletop reasoning: commonsense target layouts, move sequencing and its own
// check of the instruction (instruction.cc reads the instruction). Everything is in the support
// frame S of the scene graph (the table frame T for tabletop observations), metres.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>

#include "spatialcot/core/coord_text.h"
#include "spatialcot/core/footprint.h"
#include "spatialcot/core/free_space.h"
#include "spatialcot/core/random.h"
#include "spatialcot/core/relations.h"
#include "spatialcot/core/words.h"
#include "spatialcot/vlm/heuristic.h"

namespace spatialcot::vlm {

void HeuristicOptions::Validate() const {
  if (!(clearance_m >= 0.0) || !std::isfinite(clearance_m)) {
    throw std::invalid_argument("HeuristicOptions::clearance_m must be finite and >= 0");
  }
  if (!(edge_margin_m >= 0.0) || !std::isfinite(edge_margin_m)) {
    throw std::invalid_argument("HeuristicOptions::edge_margin_m must be finite and >= 0");
  }
  if (!(grid_step_m >= 0.001 && grid_step_m <= 0.1)) {
    throw std::invalid_argument("HeuristicOptions::grid_step_m must be in [0.001, 0.1] m");
  }
  navigation.Validate();
}

// ---------------------------------------------------------------------------------------------
// The working model of the table.

namespace {

constexpr double kRelationMargin = 0.01;  // docs/tasks.md binary-relation margin
// Relations are stated with room to spare (a refiner projects noisy proposals onto their
// boundary, and footprints are perceived to a few millimetres), and checked with a little.
constexpr double kStatedMargin = kRelationMargin + 0.01;
constexpr double kStatedNearSlack = 0.02;
constexpr double kCheckSlack = 0.004;
constexpr double kNearBase = 0.15;        // "next to": 0.15 m plus both bounding radii
constexpr double kDiningNear = 0.25;      // fork/knife to plate
constexpr double kGlassNear = 0.35;       // glass/cup to plate
constexpr double kAlignTolerance = 0.03;  // line_up
// Footprint areas within this fraction of each other are too close to order from one view: a
// row already in place keeps their order (perceived areas change by a few percent between
// views, and re-sorting on each would shuffle the row back and forth).
constexpr double kSizeTolerance = 0.06;
constexpr double kMakeRoomGrow = 0.05;    // make_room region growth per side
constexpr double kPoseTolerance = 0.005;  // a target this close to the current pose is no move

struct Item {
  int id = 0;
  std::string category;  // normalized ("cutting board"), may be empty
  Footprint fp;
  Pose2 pose;
  double own_height = 0.01;
  double bottom = 0.0;
  std::optional<int> on;
  double top() const { return bottom + own_height; }
};

struct World {
  Polygon2 hull;
  Vector2 lo = Vector2::Zero(), hi = Vector2::Zero();
  std::vector<Item> items;

  const Item* Find(int id) const {
    for (const auto& it : items)
      if (it.id == id) return &it;
    return nullptr;
  }
  Item* Find(int id) {
    for (auto& it : items)
      if (it.id == id) return &it;
    return nullptr;
  }
  const Item& Get(int id) const {
    const Item* it = Find(id);
    if (it == nullptr) throw std::out_of_range("heuristic: no object " + std::to_string(id));
    return *it;
  }
  std::vector<int> On(int id) const {
    std::vector<int> out;
    for (const auto& it : items)
      if (it.on && *it.on == id) out.push_back(it.id);
    return out;
  }
  double MidX() const { return 0.5 * (lo.x() + hi.x()); }
  double MidY() const { return 0.5 * (lo.y() + hi.y()); }
  // Sets bottoms from the support chain.
  void UpdateHeights() {
    for (int pass = 0; pass < static_cast<int>(items.size()) + 1; ++pass) {
      for (auto& it : items) {
        if (!it.on) {
          it.bottom = 0.0;
        } else if (const Item* s = Find(*it.on)) {
          it.bottom = s->top();
        }
      }
    }
  }
};

Vector2 HalfExtents(const Footprint& fp, double yaw) {
  return FootprintHalfExtents(fp, Pose2{0.0, 0.0, yaw});
}

ShapeType InferShape(const SceneObject& o) {
  if (const HeuristicCategory* c = FindHeuristicCategory(o.category)) return c->shape;
  // The outline's enclosing rectangle (the fitted one may cut a disc's outline).
  const Vector2 size = o.footprint_S.size() >= 3
                           ? MinAreaRectangle(o.footprint_S).size_m.cwiseMax(0.005)
                           : o.footprint_size_m.cwiseMax(0.005);
  const double box_area = size.x() * size.y();
  const double hull_area = o.footprint_S.size() >= 3 ? std::abs(SignedArea(o.footprint_S)) : 0;
  const double aspect = size.maxCoeff() / size.minCoeff();
  return (aspect < 1.15 && hull_area > 0.0 && hull_area / box_area < 0.88) ? ShapeType::kCylinder
                                                                           : ShapeType::kBox;
}

Result<World> MakeWorld(const SceneGraph& graph) {
  World w;
  if (graph.support.hull_S.size() < 3) {
    return FailedPreconditionError("the scene graph has no table outline (support.hull_S has " +
                                   std::to_string(graph.support.hull_S.size()) + " points)");
  }
  w.hull = MakeCounterClockwise(graph.support.hull_S);
  std::tie(w.lo, w.hi) = PolygonBounds(w.hull);
  for (const SceneObject& o : graph.objects) {
    Item it;
    it.id = o.id;
    it.category = NormalizeWords(o.category);
    const Vector2 size = o.footprint_size_m.cwiseMax(0.005);
    it.fp.shape = InferShape(o);
    if (it.fp.shape == ShapeType::kCylinder) {
      // The circle fitted to the outline (the rectangle's sides carry more of the noise).
      const bool fitted = o.disc_radius_m > 0.0;
      it.fp.size_m = Vector2::Constant(fitted ? 2.0 * o.disc_radius_m : size.maxCoeff());
      const Vector2 c = fitted ? o.disc_centre_S : o.footprint_pose_S.p();
      it.pose = Pose2{c.x(), c.y(), 0.0};
    } else {
      it.fp.size_m = size;
      it.pose = o.footprint_pose_S;
    }
    // SceneObject::height_m is the highest point above the support plane.
    it.own_height = std::max(0.005, o.height_m - o.bottom_m);
    it.bottom = o.bottom_m;
    it.on = o.on;
    w.items.push_back(it);
  }
  for (auto& it : w.items) {
    if (it.on && (!w.Find(*it.on) || *it.on == it.id)) it.on.reset();
  }
  std::sort(w.items.begin(), w.items.end(),
            [](const Item& a, const Item& b) { return a.id < b.id; });
  return w;
}

struct Box2 {
  Vector2 lo, hi;
};

// A pair relation's one meaning (core/relations.h): `margin` for the directional relations,
// `max_m` for near (from 0).
bool RelationHolds(Relation r, const Item& a, const Pose2& pa, const Item& b, const Pose2& pb,
                   double margin, double max_m) {
  if (!IsPairRelation(r)) return false;
  Predicate p;
  p.relation = r;
  p.margin_m = margin;
  p.max_m = max_m;
  return PairRelationValue(p, a.fp, pa, b.fp, pb) >= 0.0;
}
bool LeftOf(const Item& a, const Pose2& pa, const Item& b, const Pose2& pb, double m) {
  return RelationHolds(Relation::kLeftOf, a, pa, b, pb, m, 0.0);
}
double NearMax(const Item& a, const Item& b) {
  return kNearBase + a.fp.BoundingRadius() + b.fp.BoundingRadius();
}

Polygon2 LeftZone(const World& w) { return ClipToHalfPlane(w.hull, {1, 0}, w.MidX()); }
Polygon2 RightZone(const World& w) { return ClipToHalfPlane(w.hull, {-1, 0}, -w.MidX()); }
Polygon2 BackZone(const World& w) { return ClipToHalfPlane(w.hull, {0, -1}, -w.MidY()); }

bool InsideRegion(const Item& it, const Pose2& pose, const Polygon2& region, double margin) {
  return region.size() >= 3 && FootprintExcursion(it.fp, pose, region) <= -margin;
}

std::string Centimetres(double m) {
  return std::to_string(static_cast<int>(std::lround(100.0 * m))) + " cm";
}

// A polygon with an inside (a zone the free space can be cut with).
bool IsZone(const Polygon2& p) { return p.size() >= 3 && std::abs(SignedArea(p)) > 1e-9; }

// A zone whose edges do not cross.
bool IsSimpleZone(const Polygon2& p) {
  if (!IsZone(p)) return false;
  const size_t n = p.size();
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 2; j < n; ++j)
      if (!(i == 0 && j == n - 1) &&
          SegmentsCrossProperly(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n]))
        return false;
  return true;
}

std::string Describe(const World& w, const Item& it) {
  if (it.on) {
    const Item* s = w.Find(*it.on);
    return "on the " + (s && !s->category.empty() ? s->category : std::string("object below"));
  }
  const double fx = (it.pose.x - w.lo.x()) / std::max(1e-6, w.hi.x() - w.lo.x());
  const double fy = (it.pose.y - w.lo.y()) / std::max(1e-6, w.hi.y() - w.lo.y());
  const std::string col = fx < 0.33 ? "left" : (fx > 0.67 ? "right" : "");
  const std::string row = fy < 0.33 ? "front" : (fy > 0.67 ? "back" : "");
  if (col.empty() && row.empty()) return "in the middle of the table";
  if (row.empty()) return "on the " + col + " side";
  if (col.empty()) return "at the " + row;
  return "at the " + row + " " + col;
}

std::string Name(const Item& it) { return it.category.empty() ? "object" : it.category; }
std::string The(const Item& it) { return "the " + Name(it); }
std::string Capital(std::string s) {
  if (!s.empty()) s[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])));
  return s;
}

// ---------------------------------------------------------------------------------------------
// Target layouts.

struct Target {
  Pose2 pose;
  std::optional<int> on;
  std::string reason;
};

struct Obstacle {
  Footprint fp;
  Pose2 pose;
  double top_m = 0.0;  // top of what stands there in the final layout, above the table
};

class Layout {
 public:
  Layout(const World& world, const HeuristicOptions& options)
      : w_(&world), opt_(&options), rng_(options.seed), hull_valid_(IsSimpleZone(world.hull)) {}

  const World& world() const { return *w_; }
  const HeuristicOptions& options() const { return *opt_; }
  bool HasTarget(int id) const { return targets_.count(id) > 0; }
  const std::map<int, Target>& targets() const { return targets_; }
  const std::vector<int>& order() const { return order_; }
  void Reserve(const Obstacle& o) { reserved_.push_back(o); }
  // Where the camera is (S, metres): table spots are then chosen where the camera sees the table
  // at the spot's centre, so that the end point names the table there, not what stands in front.
  void SetEye(const Vector3& eye_S) { eye_S_ = eye_S; }
  const std::optional<Vector3>& eye() const { return eye_S_; }
  void MarkPending(int id) { pending_.insert(id); }
  void Unpend(int id) { pending_.erase(id); }
  bool IsPending(int id) const { return pending_.count(id) > 0; }

  void SetTarget(int id, const Target& t) {
    pending_.erase(id);
    if (!targets_.count(id)) order_.push_back(id);
    targets_[id] = t;
  }

  // The final pose of an object (its target, else where it is).
  Pose2 FinalPose(int id) const {
    auto it = targets_.find(id);
    return it != targets_.end() ? it->second.pose : w_->Get(id).pose;
  }
  std::optional<int> FinalOn(int id) const {
    auto it = targets_.find(id);
    return it != targets_.end() ? it->second.on : w_->Get(id).on;
  }

  // Table-level footprints in the final layout, except `exclude` and pending objects.
  std::vector<Obstacle> Obstacles(int exclude, bool with_reserved = true) const {
    std::vector<Obstacle> out;
    if (with_reserved) out = reserved_;
    for (const Item& it : w_->items) {
      if (it.id == exclude || pending_.count(it.id)) continue;
      if (FinalOn(it.id)) continue;
      out.push_back({it.fp, FinalPose(it.id), FinalTop(it.id)});
    }
    return out;
  }

  // The top of the final stack on a table-level object, above the table.
  double FinalTop(int id, int depth = 0) const {
    const Item& it = w_->Get(id);
    double above = 0.0;
    if (depth < 20) {
      for (const Item& o : w_->items)
        if (o.id != id && FinalOn(o.id) == id) above = std::max(above, FinalTop(o.id, depth + 1));
    }
    return it.own_height + above;
  }

  // What may hide a table spot for `exclude` from the camera: the final `obstacles` and every
  // other object where it stands now (its footprint up to its top).
  std::vector<Obstacle> SightBlockers(const std::vector<Obstacle>& obstacles, int exclude) const {
    std::vector<Obstacle> all = obstacles;
    for (const Item& it : w_->items)
      if (it.id != exclude) all.push_back({it.fp, it.pose, it.top()});
    return all;
  }

  // Whether the camera sees the table at `p`: the ray to it passes through none of `blockers`
  // (SightBlockers). True when no eye is set.
  bool SeesTable(const Vector2& p, const std::vector<Obstacle>& blockers) const {
    if (!eye_S_ || eye_S_->z() <= 0.0) return true;
    const Vector3& e = *eye_S_;
    for (const Obstacle& o : blockers) {
      if (o.top_m <= 0.0) continue;
      // The stretch of the ray below the obstacle's top, sampled every ~5 mm.
      const double t0 = std::clamp((e.z() - o.top_m) / e.z(), 0.0, 1.0);
      const Vector2 a = e.head<2>() + t0 * (p - e.head<2>());
      const int n = 1 + static_cast<int>((p - a).norm() / 0.005);
      for (int k = 0; k < n; ++k) {
        const Vector2 q = a + (static_cast<double>(k) / n) * (p - a);
        if (FootprintPointSignedDistance(o.fp, o.pose, q) < -0.002) return false;
      }
    }
    return true;
  }

  // The free table spot nearest `desired` for `item` (keeping its yaw) that is inside the table,
  // inside `region` when given, satisfies `accept`, and keeps the clearance from the obstacles
  // (relaxed step by step when nothing fits).
  std::optional<Pose2> FindSpot(const Item& item, const Vector2& desired,
                                const std::function<bool(const Pose2&)>& accept = nullptr,
                                const Polygon2* region = nullptr,
                                const std::vector<Obstacle>* extra = nullptr) const {
    const std::vector<Obstacle> obstacles = [&] {
      std::vector<Obstacle> o = Obstacles(item.id);
      if (extra) o.insert(o.end(), extra->begin(), extra->end());
      return o;
    }();
    const std::vector<Obstacle> blockers =
        eye_S_ ? SightBlockers(obstacles, item.id) : std::vector<Obstacle>{};
    const double c0 = opt_->clearance_m;
    const std::vector<std::pair<double, double>> levels = {
        {c0, opt_->edge_margin_m},
        {0.5 * c0, 0.5 * opt_->edge_margin_m},
        {std::min(c0, 0.008), std::min(opt_->edge_margin_m, 0.004)},
        {0.002, 0.001}};
    // The search's first candidate is `desired` at the strictest level: when it is a spot, the
    // grid need not be built.
    const Pose2 at{desired.x(), desired.y(), item.pose.yaw_rad};
    if (IsSpot(item, at, accept, region, obstacles, levels.front()) &&
        (!eye_S_ || SeesTable(desired, blockers))) {
      return at;
    }
    const Vector2 h = HalfExtents(item.fp, item.pose.yaw_rad);
    std::vector<Vector2> candidates = {desired};
    const double step = opt_->grid_step_m;
    for (double x = w_->lo.x() + h.x(); x <= w_->hi.x() - h.x() + 1e-9; x += step)
      for (double y = w_->lo.y() + h.y(); y <= w_->hi.y() - h.y() + 1e-9; y += step)
        candidates.emplace_back(x, y);
    // Tiny seeded jitter breaks ties between equally distant cells reproducibly.
    RandomGenerator rng = rng_.Fork(static_cast<uint64_t>(item.id) + 1);
    std::vector<std::pair<double, Vector2>> scored;
    scored.reserve(candidates.size());
    for (const auto& c : candidates) {
      scored.emplace_back((c - desired).norm() + 1e-7 * rng.Uniform(), c);
    }
    scored[0].first = -1.0;
    std::sort(scored.begin(), scored.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    // At each clearance, a spot the camera sees first, then any.
    for (const auto& [clearance, edge] : levels) {
      for (const bool seen : {true, false}) {
        if (!seen && !eye_S_) break;
        for (const auto& [score, p] : scored) {
          (void)score;
          const Pose2 pose{p.x(), p.y(), item.pose.yaw_rad};
          // The sight test samples every blocker along the ray: last, on clear spots only.
          if (IsSpot(item, pose, accept, region, obstacles, {clearance, edge}) &&
              (!seen || SeesTable(p, blockers))) {
            return pose;
          }
        }
      }
    }
    return std::nullopt;
  }

  // Whether `pose` is a spot at one level (clearance, edge margin): inside the table by the
  // margin, inside `region` by 3 mm, accepted, and the clearance from every obstacle.
  bool IsSpot(const Item& item, const Pose2& pose, const std::function<bool(const Pose2&)>& accept,
              const Polygon2* region, const std::vector<Obstacle>& obstacles,
              const std::pair<double, double>& level) const {
    const auto [clearance, edge] = level;
    if (FootprintExcursion(item.fp, pose, w_->hull) > -edge) return false;
    if (region && !InsideRegion(item, pose, *region, 0.003)) return false;
    if (accept && !accept(pose)) return false;
    for (const auto& o : obstacles) {
      if (FootprintsOverlap(item.fp, pose, o.fp, o.pose, clearance)) return false;
    }
    return true;
  }

  // How much room the table has left for a move of `exclude` (for the message when nothing
  // fits): the largest free disc at the least clearance.
  std::string RoomLeft(int exclude) const {
    if (!hull_valid_) return "the table outline has no inside";
    std::vector<PlacedFootprint> placed;
    for (const Obstacle& o : Obstacles(exclude)) placed.push_back({o.fp, o.pose});
    FreeSpaceOptions o;
    o.clearance_m = std::min(0.002, 0.5 * opt_->clearance_m);
    o.edge_margin_m = std::min(0.001, 0.5 * opt_->edge_margin_m);
    o.disc_tolerance_m = 0.005;
    const std::optional<Circle> disc = LargestFreeDisc(w_->hull, placed, o);
    return disc ? "largest free disc " + Centimetres(2 * disc->radius_m) : "no free place at all";
  }

  // Places `id` on the table at the spot nearest `desired`; error when none is found.
  Status PlaceOnTable(int id, const Vector2& desired, const std::string& reason,
                      const std::function<bool(const Pose2&)>& accept = nullptr,
                      const Polygon2* region = nullptr) {
    const Item& it = w_->Get(id);
    const auto spot = FindSpot(it, desired, accept, region);
    if (!spot) {
      return InfeasibleError("heuristic: no free spot on the table for the " + Name(it) + " (id " +
                             std::to_string(id) + ", " + Centimetres(2 * it.fp.BoundingRadius()) +
                             " across): " + RoomLeft(it.id));
    }
    SetTarget(id, {*spot, std::nullopt, reason});
    return Status::Ok();
  }

  // Objects standing on an object that moves, or on a support that receives another object,
  // must leave first: they go to the nearest free table spot.
  Status ForceUnstack() {
    for (int pass = 0; pass < 50; ++pass) {
      bool changed = false;
      for (const Item& it : w_->items) {
        if (!it.on || HasTarget(it.id) || pending_.count(it.id)) continue;
        const int support = *it.on;
        bool support_moves = HasTarget(support) || pending_.count(support);
        bool support_receives = false;
        for (const auto& [id, t] : targets_) {
          if (t.on && *t.on == support && id != it.id) support_receives = true;
        }
        if (!support_moves && !support_receives) continue;
        const Item& s = w_->Get(support);
        const std::string why = Capital(The(it)) + " stands on the " + Name(s) + ", which " +
                                (support_moves ? "has to move" : "has to take another object") +
                                ", so I first put it on the table nearby.";
        SPATIALCOT_RETURN_IF_ERROR(PlaceOnTable(it.id, it.pose.p(), why));
        changed = true;
      }
      if (!changed) return Status::Ok();
    }
    return InternalError("heuristic: unstacking did not settle");
  }

  // Table-level objects that stay but overlap another or stick out of the table move to the
  // nearest free spot (every goal also asks for no_overlap and within_table).
  Status FixViolations() {
    for (const Item& it : w_->items) {
      if (HasTarget(it.id) || pending_.count(it.id) || it.on) continue;
      bool bad = FootprintExcursion(it.fp, it.pose, w_->hull) > 0.0;
      std::string why = Capital(The(it)) + " sticks out of the table, so I move it inside.";
      if (!bad) {
        for (const auto& o : Obstacles(it.id, /*with_reserved=*/false)) {
          if (FootprintSignedDistance(it.fp, it.pose, o.fp, o.pose) < 0.0) {
            bad = true;
            why = Capital(The(it)) + " overlaps another object, so I move it to a free spot.";
            break;
          }
        }
      }
      if (bad) {
        MarkPending(it.id);
        SPATIALCOT_RETURN_IF_ERROR(PlaceOnTable(it.id, it.pose.p(), why));
      }
    }
    return Status::Ok();
  }

  RandomGenerator& rng() { return rng_; }

 private:
  const World* w_;
  std::optional<Vector3> eye_S_;
  const HeuristicOptions* opt_;
  RandomGenerator rng_;
  std::map<int, Target> targets_;
  std::vector<int> order_;
  std::set<int> pending_;
  std::vector<Obstacle> reserved_;
  bool hull_valid_ = false;  // the outline is a polygon the free space can be computed for
};

std::vector<const Item*> OfCategory(const World& w, const std::string& category) {
  std::vector<const Item*> out;
  for (const auto& it : w.items)
    if (it.category == category) out.push_back(&it);
  return out;
}

std::string GroupOf(const std::string& category) {
  const HeuristicCategory* c = FindHeuristicCategory(category);
  return c ? c->group : "";
}

Result<const Item*> Unique(const World& w, const std::string& category) {
  const auto items = OfCategory(w, category);
  if (items.empty()) {
    return FailedPreconditionError("heuristic: the instruction names a " + category +
                                   " but the scene graph has none");
  }
  return items.front();
}

// ---------------------------------------------------------------------------------------------
// The heuristic's check of an instruction (docs/tasks.md semantics, own implementation).

bool OverlapsAny(const World& w, std::vector<std::string>* unmet) {
  bool any = false;
  for (size_t i = 0; i < w.items.size(); ++i) {
    const Item& a = w.items[i];
    if (FootprintExcursion(a.fp, a.pose, w.hull) > 1e-6) {
      if (unmet) unmet->push_back("the " + Name(a) + " sticks out of the table");
      any = true;
    }
    for (size_t j = i + 1; j < w.items.size(); ++j) {
      const Item& b = w.items[j];
      if (a.on != b.on) continue;  // same level = same support
      if (FootprintSignedDistance(a.fp, a.pose, b.fp, b.pose) < -1e-6) {
        if (unmet) unmet->push_back("the " + Name(a) + " overlaps the " + Name(b));
        any = true;
      }
    }
  }
  return any;
}

// Bipartite matching: every subject gets a distinct reference with ok(subject, reference).
bool MatchAll(const std::vector<const Item*>& subjects, const std::vector<const Item*>& refs,
              const std::function<bool(const Item&, const Item&)>& ok) {
  std::vector<int> owner(refs.size(), -1);
  std::function<bool(size_t, std::vector<bool>&)> augment = [&](size_t s, std::vector<bool>& seen) {
    for (size_t r = 0; r < refs.size(); ++r) {
      if (seen[r] || !ok(*subjects[s], *refs[r])) continue;
      seen[r] = true;
      if (owner[r] < 0 || augment(static_cast<size_t>(owner[r]), seen)) {
        owner[r] = static_cast<int>(s);
        return true;
      }
    }
    return false;
  };
  for (size_t s = 0; s < subjects.size(); ++s) {
    std::vector<bool> seen(refs.size(), false);
    if (!augment(s, seen)) return false;
  }
  return true;
}

double Area(const Item& it) { return it.fp.Area(); }

// Checks one stack of all `items` with the largest at the bottom.
void CheckStack(const World& w, const std::vector<const Item*>& items, const std::string& cat,
                std::vector<std::string>& unmet) {
  if (items.size() < 2) return;
  int bottoms = 0;
  for (const Item* it : items) {
    if (!it->on || w.Get(*it->on).category != cat) {
      ++bottoms;
      continue;
    }
    if (Area(w.Get(*it->on)) + 1e-9 < Area(*it)) {
      unmet.push_back("a " + cat + " stands on a smaller " + cat);
    }
  }
  if (bottoms != 1) unmet.push_back("the " + CategoryPlural(cat) + " are not in one stack");
  // One chain: no two on the same support.
  std::map<int, int> count;
  for (const Item* it : items)
    if (it->on) ++count[*it->on];
  for (const auto& [id, n] : count)
    if (n > 1) unmet.push_back("two objects stand on the same " + w.Get(id).category);
}

std::vector<std::string> Check(const TabletopInstruction& in, const World& w) {
  std::vector<std::string> unmet;
  OverlapsAny(w, &unmet);
  const Pose2 id_pose;
  (void)id_pose;
  switch (in.family) {
    case TabletopFamily::kDining: {
      const auto plates = OfCategory(w, "plate");
      const size_t n = in.people > 0 ? static_cast<size_t>(in.people) : 1;
      if (plates.size() < n) unmet.push_back("there are fewer plates than people");
      auto rel = [](Relation r, double margin, double max_m) {
        return [=](const Item& a, const Item& b) {
          bool ok = RelationHolds(r, a, a.pose, b, b.pose, margin, max_m);
          if (ok && std::isfinite(max_m) && max_m > 0) {
            ok = (a.pose.p() - b.pose.p()).norm() <= max_m;
          }
          return ok;
        };
      };
      const double inf = std::numeric_limits<double>::infinity();
      auto on_table = [](std::vector<const Item*> v) {
        return v;  // stacked items still count; the relations are on footprints
      };
      const auto forks = on_table(OfCategory(w, "fork"));
      const auto knives = on_table(OfCategory(w, "knife"));
      if (!MatchAll(
              forks, plates,
              rel(Relation::kLeftOf, kRelationMargin + kCheckSlack, kDiningNear - kCheckSlack))) {
        unmet.push_back("not every fork is left of and next to its own plate");
      }
      if (!MatchAll(
              knives, plates,
              rel(Relation::kRightOf, kRelationMargin + kCheckSlack, kDiningNear - kCheckSlack))) {
        unmet.push_back("not every knife is right of and next to its own plate");
      }
      if (!MatchAll(OfCategory(w, "spoon"), knives,
                    rel(Relation::kRightOf, kRelationMargin + kCheckSlack, inf))) {
        unmet.push_back("not every spoon is right of its own knife");
      }
      std::vector<const Item*> drinks = OfCategory(w, "glass");
      for (const Item* c : OfCategory(w, "cup")) drinks.push_back(c);
      if (drinks.size() > plates.size()) drinks.resize(plates.size());
      if (!MatchAll(
              drinks, plates,
              rel(Relation::kBehind, kRelationMargin + kCheckSlack, kGlassNear - kCheckSlack))) {
        unmet.push_back("not every glass or cup is behind and near its own plate");
      }
      if (!MatchAll(OfCategory(w, "napkin"), forks,
                    rel(Relation::kLeftOf, kRelationMargin + kCheckSlack, inf))) {
        unmet.push_back("not every napkin is left of its own fork");
      }
      break;
    }
    case TabletopFamily::kTidyDesk:
    case TabletopFamily::kStack: {
      const auto items = OfCategory(w, in.category_a);
      CheckStack(w, items, in.category_a, unmet);
      if (in.family == TabletopFamily::kTidyDesk) {
        const Polygon2 back = BackZone(w);
        for (const auto& it : w.items) {
          if (it.category == in.category_a) continue;
          if (!InsideRegion(it, it.pose, back, -1e-6)) {
            unmet.push_back("the " + Name(it) + " is not at the back");
          }
        }
      }
      break;
    }
    case TabletopFamily::kSort: {
      const Polygon2 left = LeftZone(w), right = RightZone(w);
      for (const auto& it : w.items) {
        const bool is_left = in.group_left.empty() ? it.category == in.category_a
                                                   : GroupOf(it.category) == in.group_left;
        const bool is_right = in.group_right.empty() ? it.category == in.category_b
                                                     : GroupOf(it.category) == in.group_right;
        if (is_left && !InsideRegion(it, it.pose, left, -1e-6)) {
          unmet.push_back("the " + Name(it) + " is not on the left");
        }
        if (is_right && !InsideRegion(it, it.pose, right, -1e-6)) {
          unmet.push_back("the " + Name(it) + " is not on the right");
        }
      }
      break;
    }
    case TabletopFamily::kLineUp: {
      std::vector<const Item*> items;
      for (const auto& it : w.items) {
        if (it.on) unmet.push_back("the " + Name(it) + " is not on the table");
        items.push_back(&it);
      }
      if (items.empty()) break;
      double ymin = 1e9, ymax = -1e9;
      for (const Item* it : items) {
        ymin = std::min(ymin, it->pose.y);
        ymax = std::max(ymax, it->pose.y);
      }
      if (ymax - ymin > kAlignTolerance - kCheckSlack)
        unmet.push_back("the objects are not in one row");
      std::sort(items.begin(), items.end(),
                [](const Item* a, const Item* b) { return a->pose.x < b->pose.x; });
      for (size_t k = 0; k + 1 < items.size(); ++k) {
        const Item& a = *items[k];
        const Item& b = *items[k + 1];
        if (Area(a) > (1.0 + kSizeTolerance) * Area(b)) {
          unmet.push_back("the " + Name(a) + " is larger than the " + Name(b) + " on its right");
        } else if (!LeftOf(a, a.pose, b, b.pose, kRelationMargin + kCheckSlack)) {
          unmet.push_back("the " + Name(a) + " is not clearly left of the " + Name(b));
        }
      }
      break;
    }
    case TabletopFamily::kUnstack:
      for (const auto& it : w.items)
        if (it.on) unmet.push_back("the " + Name(it) + " is not on the table");
      break;
    case TabletopFamily::kPutOn: {
      const auto a = OfCategory(w, in.category_a), b = OfCategory(w, in.category_b);
      if (a.empty() || b.empty()) {
        unmet.push_back("a named object is missing");
      } else if (!(a[0]->on && *a[0]->on == b[0]->id)) {
        unmet.push_back("the " + in.category_a + " is not on the " + in.category_b);
      }
      break;
    }
    case TabletopFamily::kMakeRoom: {
      const HeuristicCategory* c = FindHeuristicCategory(in.category_a);
      const double side = (c ? c->longest_side_prior_m : 0.3) + 2 * kMakeRoomGrow;
      const Footprint region = Footprint::Box(side, side);
      const Pose2 centre{w.MidX(), w.MidY(), 0.0};
      for (const auto& it : w.items) {
        if (FootprintSignedDistance(it.fp, it.pose, region, centre) < 0.0) {
          unmet.push_back("the " + Name(it) + " is in the middle of the table");
        }
      }
      break;
    }
    case TabletopFamily::kSingleRelation: {
      const auto a = OfCategory(w, in.category_a), b = OfCategory(w, in.category_b);
      if (a.empty() || b.empty()) {
        unmet.push_back("a named object is missing");
      } else if (!RelationHolds(in.relation, *a[0], a[0]->pose, *b[0], b[0]->pose,
                                kRelationMargin + kCheckSlack,
                                NearMax(*a[0], *b[0]) - kCheckSlack)) {
        unmet.push_back("the " + in.category_a + " is not " + RelationName(in.relation) + " the " +
                        in.category_b);
      }
      break;
    }
  }
  return unmet;
}

// ---------------------------------------------------------------------------------------------
// Family layouts.

struct Plan {
  std::string intent;
  std::vector<HeuristicRelation> relations;
};

std::string SideWords(double x, const World& w) { return x < w.MidX() ? "left" : "right"; }

Status DiningLayout(const TabletopInstruction& in, Layout& L, Plan& plan) {
  const World& w = L.world();
  const double g = L.options().clearance_m;
  std::vector<const Item*> plates = OfCategory(w, "plate");
  if (plates.empty()) {
    return FailedPreconditionError(
        "heuristic: a dining table needs a plate and the scene has "
        "none");
  }
  // Plates on the table first, then the larger ones.
  std::stable_sort(plates.begin(), plates.end(), [](const Item* a, const Item* b) {
    if (a->on.has_value() != b->on.has_value()) return !a->on.has_value();
    return Area(*a) > Area(*b);
  });
  size_t n = in.people > 0 ? static_cast<size_t>(in.people) : plates.size();
  n = std::min(n, plates.size());
  plan.intent = "A dining table " +
                (in.people > 0 ? "for " + std::to_string(in.people) + " people"
                               : std::string("for me (one setting per plate)")) +
                " has a plate in front of each seat with the fork on its left, the knife on its "
                "right, the spoon right of the knife, the glass or cup behind it on the right and "
                "the napkin left of the fork.";
  plates.resize(n);

  // Assign utensils to seats: for each category, the nearest unused item to each plate.
  struct Seat {
    const Item* plate = nullptr;
    const Item *fork = nullptr, *knife = nullptr, *spoon = nullptr, *napkin = nullptr,
               *drink = nullptr;
  };
  std::vector<Seat> seats(n);
  for (size_t k = 0; k < n; ++k) seats[k].plate = plates[k];
  auto assign = [&](std::vector<const Item*> pool, const Item* Seat::*slot) {
    std::set<int> used;
    for (auto& seat : seats) {
      const Item* best = nullptr;
      double best_d = 1e9;
      for (const Item* it : pool) {
        if (used.count(it->id)) continue;
        const double d = (it->pose.p() - seat.plate->pose.p()).norm();
        if (d < best_d) best_d = d, best = it;
      }
      if (best) used.insert(best->id);
      seat.*slot = best;
    }
  };
  assign(OfCategory(w, "fork"), &Seat::fork);
  assign(OfCategory(w, "knife"), &Seat::knife);
  assign(OfCategory(w, "spoon"), &Seat::spoon);
  assign(OfCategory(w, "napkin"), &Seat::napkin);
  std::vector<const Item*> drinks = OfCategory(w, "glass");
  for (const Item* c : OfCategory(w, "cup")) drinks.push_back(c);
  assign(drinks, &Seat::drink);

  std::set<int> members;
  for (const auto& s : seats)
    for (const Item* it : {s.plate, s.fork, s.knife, s.spoon, s.napkin, s.drink})
      if (it) members.insert(it->id);

  // Canonical offsets from the plate centre, from each item's extents at its current yaw.
  struct Offsets {
    std::map<int, Vector2> d;
    Box2 box;
  };
  auto offsets = [&](const Seat& s, double gap) {
    Offsets o;
    const Vector2 hp = HalfExtents(s.plate->fp, 0.0);
    auto h = [](const Item* it) { return HalfExtents(it->fp, it->pose.yaw_rad); };
    o.d[s.plate->id] = Vector2::Zero();
    double left = -hp.x(), right = hp.x();
    if (s.fork) {
      const double dx = left - gap - h(s.fork).x();
      o.d[s.fork->id] = {dx, 0.0};
      left = dx - h(s.fork).x();
    }
    if (s.napkin) {
      const double dx = left - gap - h(s.napkin).x();
      o.d[s.napkin->id] = {dx, 0.0};
      left = dx - h(s.napkin).x();
    }
    double knife_dx = right + gap;
    if (s.knife) {
      knife_dx = right + gap + h(s.knife).x();
      o.d[s.knife->id] = {knife_dx, 0.0};
      right = knife_dx + h(s.knife).x();
    }
    if (s.spoon) {
      const double dx = right + gap + h(s.spoon).x();
      o.d[s.spoon->id] = {dx, 0.0};
      right = dx + h(s.spoon).x();
    }
    if (s.drink) {
      const double dy = hp.y() + gap + h(s.drink).y();
      double dx = std::min(knife_dx, 0.6 * hp.x() + h(s.drink).x());
      const double limit = kGlassNear - 0.03;
      if (std::hypot(dx, dy) > limit) dx = std::sqrt(std::max(0.0, limit * limit - dy * dy));
      o.d[s.drink->id] = {dx, dy};
    }
    o.box = {Vector2::Constant(1e9), Vector2::Constant(-1e9)};
    for (const auto& [id, d] : o.d) {
      const Item& it = w.Get(id);
      const Vector2 hh = HalfExtents(it.fp, it.pose.yaw_rad);
      o.box.lo = o.box.lo.cwiseMin(d - hh);
      o.box.hi = o.box.hi.cwiseMax(d + hh);
    }
    return o;
  };

  // Seats: keep a plate where it is when its whole setting fits there; else the free seat slot
  // along the front edge (then the back edge) nearest to it.
  const double edge = L.options().edge_margin_m;
  const size_t front_n = (n + 1) / 2;
  std::vector<Obstacle> clusters;
  std::vector<Vector2> plate_pos(n);
  std::vector<Offsets> seat_offsets(n);
  for (size_t k = 0; k < n; ++k) {
    // Tight tables: retry with the gaps between the pieces shrunk.
    std::optional<Vector2> chosen;
    Offsets o;
    Item cluster;
    Vector2 centre_off = Vector2::Zero();
    for (const double gap : {g, std::min(g, 0.015)}) {
      o = offsets(seats[k], gap);
      for (const Item* u : {seats[k].fork, seats[k].knife}) {
        if (u && o.d[u->id].norm() > kDiningNear - 0.02) o = offsets(seats[k], 0.015);
      }
      const Vector2 size = o.box.hi - o.box.lo;
      centre_off = 0.5 * (o.box.hi + o.box.lo);
      cluster.id = -1000 - static_cast<int>(k);
      cluster.fp = Footprint::Box(size.x(), size.y());
      auto fits_at = [&](const Vector2& plate_p) {
        const Pose2 pose{plate_p.x() + centre_off.x(), plate_p.y() + centre_off.y(), 0.0};
        if (FootprintExcursion(cluster.fp, pose, w.hull) > -std::min(edge, gap)) return false;
        for (const auto& c : clusters)
          if (FootprintsOverlap(cluster.fp, pose, c.fp, c.pose, gap)) return false;
        return true;
      };
      const Item& plate = *seats[k].plate;
      // With several people the seats are along the front and back edges: a plate stays only
      // when its setting already touches one of them.
      const double lo_y = plate.pose.y + o.box.lo.y(), hi_y = plate.pose.y + o.box.hi.y();
      const bool at_edge =
          lo_y <= w.lo.y() + edge + gap + 0.05 || hi_y >= w.hi.y() - edge - gap - 0.05;
      if (!plate.on && (n == 1 || at_edge) && fits_at(plate.pose.p())) {
        chosen = plate.pose.p();
        break;
      }
      // Slot: front row for the first half of the seats, back row for the rest.
      const bool front = n == 1 || k < front_n;
      const size_t row_n = front ? front_n : n - front_n;
      const size_t idx = front ? k : k - front_n;
      const double x = w.lo.x() + (w.hi.x() - w.lo.x()) * (idx + 0.5) / std::max<size_t>(row_n, 1);
      const double y =
          front ? w.lo.y() + edge + gap - o.box.lo.y() : w.hi.y() - edge - gap - o.box.hi.y();
      const Vector2 slot(x - centre_off.x(), y);
      // The nearest fitting plate position around the slot.
      double best_d = 1e9;
      const double step = std::max(0.01, L.options().grid_step_m);
      for (double px = w.lo.x(); px <= w.hi.x(); px += step) {
        for (double py = w.lo.y(); py <= w.hi.y(); py += step) {
          const Vector2 p(px, py);
          const double d = (p - slot).norm();
          if (d < best_d && fits_at(p)) best_d = d, chosen = p;
        }
      }
      if (chosen) break;
    }
    if (!chosen) {
      return InfeasibleError("heuristic: the place setting for seat " + std::to_string(k + 1) +
                             " does not fit on the table");
    }
    seat_offsets[k] = o;
    plate_pos[k] = *chosen;
    clusters.push_back(
        {cluster.fp, Pose2{chosen->x() + centre_off.x(), chosen->y() + centre_off.y(), 0.0}});
  }

  // Objects that are not part of a setting and stand where a setting goes move away.
  for (const Item& it : w.items) {
    if (members.count(it.id) || it.on) continue;
    for (const auto& c : clusters) {
      if (FootprintsOverlap(it.fp, it.pose, c.fp, c.pose, 0.5 * g)) {
        L.MarkPending(it.id);
        break;
      }
    }
  }
  for (const auto& c : clusters) L.Reserve(c);

  // Members: plate, fork, knife, spoon, napkin, drink, each at its canonical offset (or the
  // nearest spot that keeps its relation), unless it already stands well.
  auto seat_name = [&](size_t k) {
    const Vector2& p = plate_pos[k];
    const std::string row = p.y() < w.MidY() ? "front" : "back";
    if (n == 1) return std::string("the seat at the ") + row;
    return "the seat at the " + row + " " + SideWords(p.x(), w);
  };
  for (int id : members) L.MarkPending(id);
  for (size_t k = 0; k < n; ++k) {
    const Seat& s = seats[k];
    const Offsets& o = seat_offsets[k];
    const Pose2 plate_final{plate_pos[k].x(), plate_pos[k].y(), s.plate->pose.yaw_rad};
    const bool plate_moves = !(s.plate->on == std::nullopt &&
                               (s.plate->pose.p() - plate_pos[k]).norm() < kPoseTolerance);
    const std::string seat = seat_name(k);
    if (!plate_moves) {
      L.Unpend(s.plate->id);
    } else {
      L.SetTarget(s.plate->id, {plate_final, std::nullopt,
                                "Each seat needs a plate in front of it; the plate " +
                                    Describe(w, *s.plate) + " goes to " + seat + "."});
    }
    struct Rule {
      const Item* item;
      const Item* ref;
      Relation rel;
      double max_m;
      std::string why;
    };
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<Rule> rules;
    if (s.fork)
      rules.push_back({s.fork, s.plate, Relation::kLeftOf, kDiningNear, "left of the plate"});
    if (s.knife)
      rules.push_back({s.knife, s.plate, Relation::kRightOf, kDiningNear, "right of the plate"});
    if (s.spoon && s.knife)
      rules.push_back({s.spoon, s.knife, Relation::kRightOf, inf, "right of the knife"});
    else if (s.spoon)
      rules.push_back({s.spoon, s.plate, Relation::kRightOf, kDiningNear, "right of the plate"});
    if (s.napkin && s.fork)
      rules.push_back({s.napkin, s.fork, Relation::kLeftOf, inf, "left of the fork"});
    else if (s.napkin)
      rules.push_back({s.napkin, s.plate, Relation::kLeftOf, inf, "left of the plate"});
    if (s.drink)
      rules.push_back(
          {s.drink, s.plate, Relation::kBehind, kGlassNear, "behind the plate on the right"});
    for (const Rule& r : rules) {
      const Item& it = *r.item;
      const Item& ref = *r.ref;
      const Vector2 desired = plate_pos[k] + o.d.at(it.id);
      auto holds = [&, r](const Pose2& pose) {
        const Pose2 ref_pose = L.FinalPose(ref.id);
        const double slack = 0.005;
        if (!RelationHolds(r.rel, it, pose, ref, ref_pose, kRelationMargin + slack, inf)) {
          return false;
        }
        return !std::isfinite(r.max_m) || (pose.p() - ref_pose.p()).norm() <= r.max_m - 0.01;
      };
      // Already standing well: on the table, keeping its relation, clear of the other targets.
      if (!it.on && holds(it.pose)) {
        bool clear = true;
        for (const auto& ob : L.Obstacles(it.id)) {
          bool own_cluster = ob.pose == clusters[k].pose && ob.fp.size_m == clusters[k].fp.size_m;
          if (own_cluster) continue;
          if (FootprintsOverlap(it.fp, it.pose, ob.fp, ob.pose, 0.005)) clear = false;
        }
        if (clear && (it.pose.p() - desired).norm() < 0.08) {
          L.Unpend(it.id);
          continue;
        }
      }
      const std::string reason = Capital(The(it)) + " belongs " + r.why + " for " + seat +
                                 "; it is now " + Describe(w, it) + ", so I move it next to the " +
                                 Name(ref) + ".";
      // Search against the final layout without the reserved setting boxes (members may stand
      // inside their own box), keeping other seats' boxes clear.
      Layout probe(w, L.options());
      for (const auto& [id, t] : L.targets()) probe.SetTarget(id, t);
      for (const Item& other : w.items) {
        if (L.IsPending(other.id)) probe.MarkPending(other.id);
      }
      auto accept = [&](const Pose2& pose) {
        if (!holds(pose)) return false;
        for (size_t j = 0; j < clusters.size(); ++j) {
          if (j != k && FootprintsOverlap(it.fp, pose, clusters[j].fp, clusters[j].pose, 0.0)) {
            return false;
          }
        }
        return true;
      };
      const std::optional<Pose2> spot = probe.FindSpot(it, desired, accept);
      if (!spot) {
        return InfeasibleError("heuristic: no spot for the " + Name(it) + " " + r.why + " at " +
                               seat);
      }
      L.SetTarget(it.id, {*spot, std::nullopt, reason});
      plan.relations.push_back({r.rel, it.id, ref.id, kStatedMargin, 0.0});
      if (std::isfinite(r.max_m)) {
        plan.relations.push_back({Relation::kNear, it.id, ref.id, 0.0, r.max_m - kStatedNearSlack});
      }
    }
  }
  // The displaced objects: nearest free spot outside every setting.
  for (const Item& it : w.items) {
    if (!L.IsPending(it.id)) continue;
    SPATIALCOT_RETURN_IF_ERROR(
        L.PlaceOnTable(it.id, it.pose.p(),
                       Capital(The(it)) + " is " + Describe(w, it) +
                           ", where a place setting goes, so I move it out of the way."));
  }
  return Status::Ok();
}

// The stack of all `cat` items, largest at the bottom. The base stays if it is on the table.
Status StackLayout(const std::string& cat, Layout& L, Plan& plan, const std::string& context) {
  const World& w = L.world();
  std::vector<const Item*> items = OfCategory(w, cat);
  if (items.empty()) {
    return FailedPreconditionError("heuristic: the instruction asks to stack " + cat +
                                   "s but the scene has none");
  }
  std::stable_sort(items.begin(), items.end(),
                   [](const Item* a, const Item* b) { return Area(*a) > Area(*b) + 1e-9; });
  const Item& base = *items[0];
  if (base.on) {
    SPATIALCOT_RETURN_IF_ERROR(L.PlaceOnTable(
        base.id, base.pose.p(),
        "The largest " + cat + " is the bottom of the stack " + context + "; it is now " +
            Describe(w, base) + ", so I put it on the table first."));
  }
  const Pose2 base_pose = L.FinalPose(base.id);
  for (size_t k = 1; k < items.size(); ++k) {
    const Item& it = *items[k];
    const Item& below = *items[k - 1];
    plan.relations.push_back({Relation::kOn, it.id, below.id, 0.0, 0.0});
    if (it.on && *it.on == below.id && !L.HasTarget(below.id)) continue;
    // Everything above an already correct prefix moves; a correct item whose support moves
    // also moves.
    const std::string reason = Capital(The(it)) + " is the " +
                               (k + 1 == items.size() ? std::string("smallest") : "next largest") +
                               " " + cat + ", so it goes on top of the " + Name(below) +
                               (k == 1 ? " at the bottom" : "") + "; it is now " + Describe(w, it) +
                               ".";
    L.SetTarget(it.id, {Pose2{base_pose.x, base_pose.y, it.pose.yaw_rad}, below.id, reason});
  }
  // Once an item moves, all above it in the chain move too (the chain is rebuilt upwards).
  bool moving = false;
  for (size_t k = 1; k < items.size(); ++k) {
    const Item& it = *items[k];
    if (L.HasTarget(it.id)) moving = true;
    if (moving && !L.HasTarget(it.id)) {
      L.SetTarget(it.id,
                  {Pose2{base_pose.x, base_pose.y, it.pose.yaw_rad}, items[k - 1]->id,
                   Capital(The(it)) + " goes back on top of the " + Name(*items[k - 1]) + "."});
    }
  }
  return Status::Ok();
}

Status TidyLayout(const TabletopInstruction& in, Layout& L, Plan& plan) {
  const World& w = L.world();
  plan.intent = "Tidying the desk means one neat stack of the " + CategoryPlural(in.category_a) +
                " with the largest at the bottom and everything else in the back half.";
  SPATIALCOT_RETURN_IF_ERROR(
      StackLayout(in.category_a, L, plan, "of " + CategoryPlural(in.category_a)));
  const Polygon2 back = BackZone(w);
  // Others: the larger first (they are the hardest to fit).
  std::vector<const Item*> others;
  for (const auto& it : w.items) {
    if (it.category == in.category_a) continue;
    const bool support_ok =
        !it.on || (w.Get(*it.on).category != in.category_a && !L.HasTarget(*it.on));
    if (support_ok && InsideRegion(it, it.pose, back, 0.0)) continue;
    others.push_back(&it);
    L.MarkPending(it.id);
  }
  std::stable_sort(others.begin(), others.end(),
                   [](const Item* a, const Item* b) { return Area(*a) > Area(*b); });
  for (const Item* it : others) {
    SPATIALCOT_RETURN_IF_ERROR(L.PlaceOnTable(it->id, {it->pose.x, 0.5 * (w.MidY() + w.hi.y())},
                                              Capital(The(*it)) + " is not a " + in.category_a +
                                                  " and is " + Describe(w, *it) +
                                                  ", so it goes to the back of the desk.",
                                              nullptr, &back));
  }
  return Status::Ok();
}

Status SortLayout(const TabletopInstruction& in, Layout& L, Plan& plan) {
  const World& w = L.world();
  const bool by_group = in.category_a.empty();
  const std::string left_name =
      by_group ? in.group_left + " things" : CategoryPlural(in.category_a);
  const std::string right_name =
      by_group ? in.group_right + " things" : CategoryPlural(in.category_b);
  plan.intent = "Sorting means the " + left_name + " in the left half of the table and the " +
                right_name + " in the right half.";
  const Polygon2 left = LeftZone(w), right = RightZone(w);
  std::vector<std::pair<const Item*, bool>> movers;  // (item, to the left)
  for (const auto& it : w.items) {
    const bool is_left =
        by_group ? GroupOf(it.category) == in.group_left : it.category == in.category_a;
    const bool is_right =
        by_group ? GroupOf(it.category) == in.group_right : it.category == in.category_b;
    if (!is_left && !is_right) continue;
    const Polygon2& zone = is_left ? left : right;
    if (InsideRegion(it, it.pose, zone, 0.0) && (!it.on || !L.HasTarget(*it.on))) {
      continue;
    }
    movers.emplace_back(&it, is_left);
    L.MarkPending(it.id);
  }
  std::stable_sort(movers.begin(), movers.end(),
                   [](const auto& a, const auto& b) { return Area(*a.first) > Area(*b.first); });
  for (const auto& [it, to_left] : movers) {
    const Polygon2& zone = to_left ? left : right;
    const double quarter = 0.25 * (w.hi.x() - w.lo.x());
    const double x = to_left ? std::min(it->pose.x, w.MidX() - quarter)
                             : std::max(it->pose.x, w.MidX() + quarter);
    const std::string what =
        by_group ? "one of the " + (to_left ? in.group_left : in.group_right) + " things"
                 : "a " + it->category;
    SPATIALCOT_RETURN_IF_ERROR(L.PlaceOnTable(
        it->id, {x, it->pose.y},
        Capital(The(*it)) + " is " + what + " and belongs on the " + (to_left ? "left" : "right") +
            "; it is now " + Describe(w, *it) + ", so I move it.",
        nullptr, &zone));
  }
  return Status::Ok();
}

Status LineUpLayout(Layout& L, Plan& plan) {
  // Objects within 1 cm of their row slot stay: perceived sizes change by millimetres between
  // observations, and the 3 cm gaps keep the 1 cm margin even then.
  constexpr double kRowTolerance = 0.01;
  const World& w = L.world();
  plan.intent =
      "Lining up means every object on the table in one left-to-right row, from the "
      "smallest footprint to the largest.";
  std::vector<const Item*> items;
  for (const auto& it : w.items) items.push_back(&it);
  std::stable_sort(items.begin(), items.end(), [](const Item* a, const Item* b) {
    if (std::abs(Area(*a) - Area(*b)) > 1e-9) return Area(*a) < Area(*b);
    return a->pose.x < b->pose.x;
  });
  if (items.empty()) return Status::Ok();
  // Objects of nearly the same size already in one row keep their left-to-right order there:
  // an object moves ahead of a neighbour in the order only past one at most kSizeTolerance
  // smaller, both on the table, their rows within kAlignTolerance.
  for (bool swapped = true; swapped;) {
    swapped = false;
    for (size_t k = 0; k + 1 < items.size(); ++k) {
      const Item& a = *items[k];
      const Item& b = *items[k + 1];
      if (b.pose.x < a.pose.x && Area(b) <= (1.0 + kSizeTolerance) * Area(a) && !a.on && !b.on &&
          std::abs(a.pose.y - b.pose.y) <= kAlignTolerance) {
        std::swap(items[k], items[k + 1]);
        swapped = true;
      }
    }
  }
  const double edge = L.options().edge_margin_m;
  double width = 0, max_hy = 0;
  for (const Item* it : items) {
    const Vector2 h = HalfExtents(it->fp, it->pose.yaw_rad);
    width += 2 * h.x();
    max_hy = std::max(max_hy, h.y());
  }
  const double avail = w.hi.x() - w.lo.x() - 2 * edge;
  const double slots = static_cast<double>(items.size() - 1);
  double gap = L.options().clearance_m;
  if (slots > 0 && width + slots * gap > avail) gap = (avail - width) / slots;
  if (slots > 0 && gap < kRelationMargin + 0.004) {
    return InfeasibleError("heuristic: the objects are too wide for one row on this table (" +
                           FormatCoordinate(width, 2) + " m of footprints on a " +
                           FormatCoordinate(avail, 2) + " m table)");
  }
  const double total = width + slots * gap;
  // The row: centred in x; the y with the fewest objects in the way (ties: nearest the middle).
  std::optional<std::vector<Pose2>> best;
  double best_cost = 1e18;
  for (double y = w.lo.y() + edge + max_hy; y <= w.hi.y() - edge - max_hy + 1e-9; y += 0.01) {
    std::vector<Pose2> poses;
    double x = w.MidX() - 0.5 * total;
    bool inside = true;
    for (const Item* it : items) {
      const Vector2 h = HalfExtents(it->fp, it->pose.yaw_rad);
      poses.push_back({x + h.x(), y, it->pose.yaw_rad});
      x += 2 * h.x() + gap;
      if (FootprintExcursion(it->fp, poses.back(), w.hull) > -0.5 * edge) inside = false;
    }
    if (!inside) continue;
    double cost = 0.001 * std::abs(y - w.MidY());
    for (size_t k = 0; k < items.size(); ++k) {
      if ((items[k]->pose.p() - poses[k].p()).norm() < kRowTolerance && !items[k]->on) continue;
      cost += 1.0;  // a move
      for (const Item& other : w.items) {
        if (other.id == items[k]->id || other.on) continue;
        if (FootprintsOverlap(items[k]->fp, poses[k], other.fp, other.pose, 0.0)) cost += 0.5;
      }
    }
    if (cost < best_cost) best_cost = cost, best = poses;
  }
  if (!best) {
    return InfeasibleError("heuristic: no straight row fits inside the table outline");
  }
  for (size_t k = 0; k < items.size(); ++k) {
    const Item& it = *items[k];
    if (k + 1 < items.size()) {
      plan.relations.push_back({Relation::kLeftOf, it.id, items[k + 1]->id, kStatedMargin, 0.0});
      plan.relations.push_back({Relation::kAligned, it.id, items[k + 1]->id, 0.0, 0.0});
    }
    if (!it.on && (it.pose.p() - (*best)[k].p()).norm() < kRowTolerance) continue;
    std::string why = Capital(The(it)) + " is number " + std::to_string(k + 1) + " of " +
                      std::to_string(items.size()) + " by size";
    if (k > 0) why += ", larger than the " + Name(*items[k - 1]);
    why += "; it is now " + Describe(w, it) + ", so it goes to its place in the row.";
    L.SetTarget(it.id, {(*best)[k], std::nullopt, why});
  }
  return Status::Ok();
}

Status UnstackLayout(Layout& L, Plan& plan) {
  const World& w = L.world();
  plan.intent = "Unstacking means every object stands directly on the table.";
  // The highest first, so that the search sees the lower ones' final places.
  std::vector<const Item*> stacked;
  for (const auto& it : w.items)
    if (it.on) stacked.push_back(&it);
  std::stable_sort(stacked.begin(), stacked.end(),
                   [](const Item* a, const Item* b) { return a->bottom > b->bottom; });
  for (const Item* it : stacked) L.MarkPending(it->id);
  for (const Item* it : stacked) {
    SPATIALCOT_RETURN_IF_ERROR(
        L.PlaceOnTable(it->id, it->pose.p(),
                       Capital(The(*it)) + " stands " + Describe(w, *it) +
                           ", so I put it on the table in the nearest free spot."));
  }
  return Status::Ok();
}

Status PutOnLayout(const TabletopInstruction& in, Layout& L, Plan& plan) {
  const World& w = L.world();
  SPATIALCOT_ASSIGN_OR_RETURN(const Item* a, Unique(w, in.category_a));
  SPATIALCOT_ASSIGN_OR_RETURN(const Item* b, Unique(w, in.category_b));
  plan.intent = "The " + in.category_a + " has to stand on the " + in.category_b + ".";
  plan.relations.push_back({Relation::kOn, a->id, b->id, 0.0, 0.0});
  if (a->on && *a->on == b->id) return Status::Ok();
  // The reference must not stand on the moved object.
  if (b->on && *b->on == a->id) {
    SPATIALCOT_RETURN_IF_ERROR(L.PlaceOnTable(b->id, b->pose.p(),
                                              "The " + in.category_b + " stands on the " +
                                                  in.category_a + ", so I first put the " +
                                                  in.category_b + " on the table."));
  }
  const Pose2 bp = L.FinalPose(b->id);
  L.SetTarget(a->id, {Pose2{bp.x, bp.y, a->pose.yaw_rad}, b->id,
                      "The " + in.category_a + " is " + Describe(w, *a) + " and has to go on the " +
                          in.category_b + ", so I put it there."});
  return Status::Ok();
}

Status MakeRoomLayout(const TabletopInstruction& in, Layout& L, Plan& plan) {
  const World& w = L.world();
  const HeuristicCategory* c = FindHeuristicCategory(in.category_a);
  // The region for an absent object: the prior of its longest side (in any orientation), grown
  // by 0.05 m per side, plus a little.
  const double side = (c ? c->longest_side_prior_m : 0.3) + 2 * kMakeRoomGrow + 0.02;
  const Footprint region = Footprint::Box(side, side);
  const Pose2 centre{w.MidX(), w.MidY(), 0.0};
  plan.intent = "A " + in.category_a + " needs about " + FormatCoordinate(side, 2) + " m x " +
                FormatCoordinate(side, 2) +
                " m of free space in the middle of the table, so nothing may stand there.";
  L.Reserve({region, centre});
  std::vector<const Item*> movers;
  for (const auto& it : w.items) {
    if (FootprintSignedDistance(it.fp, it.pose, region, centre) < 0.005) {
      movers.push_back(&it);
      L.MarkPending(it.id);
    }
  }
  std::stable_sort(movers.begin(), movers.end(),
                   [](const Item* a, const Item* b) { return a->bottom > b->bottom; });
  for (const Item* it : movers) {
    // Push outwards from the centre.
    Vector2 dir = it->pose.p() - centre.p();
    if (dir.norm() < 1e-3) dir = Vector2(0, 1);
    const Vector2 desired = centre.p() + dir.normalized() * (0.5 * side * 1.5 + 0.1);
    SPATIALCOT_RETURN_IF_ERROR(L.PlaceOnTable(it->id, desired,
                                              Capital(The(*it)) + " is " + Describe(w, *it) +
                                                  ", in the space the " + in.category_a +
                                                  " needs, so I move it aside."));
  }
  return Status::Ok();
}

Status SingleRelationLayout(const TabletopInstruction& in, Layout& L, Plan& plan) {
  const World& w = L.world();
  SPATIALCOT_ASSIGN_OR_RETURN(const Item* a, Unique(w, in.category_a));
  SPATIALCOT_ASSIGN_OR_RETURN(const Item* b, Unique(w, in.category_b));
  const std::map<Relation, std::string> words = {{Relation::kLeftOf, "to the left of"},
                                                 {Relation::kRightOf, "to the right of"},
                                                 {Relation::kInFrontOf, "in front of"},
                                                 {Relation::kBehind, "behind"},
                                                 {Relation::kNear, "next to"}};
  const std::string rel_words = words.at(in.relation);
  plan.intent = "The " + in.category_a + " has to be " + rel_words + " the " + in.category_b + ".";
  const double near_max = NearMax(*a, *b);
  plan.relations.push_back({in.relation, a->id, b->id,
                            in.relation == Relation::kNear ? 0.0 : kStatedMargin,
                            in.relation == Relation::kNear ? near_max - kStatedNearSlack : 0.0});
  if (b->on && *b->on == a->id) {
    SPATIALCOT_RETURN_IF_ERROR(L.PlaceOnTable(b->id, b->pose.p(),
                                              "The " + in.category_b + " stands on the " +
                                                  in.category_a + ", so I first put the " +
                                                  in.category_b + " on the table."));
  }
  const Pose2 bp = L.FinalPose(b->id);
  // The relation with a little room, for where the object stands now and for a new spot.
  auto accept_at = [&](const Pose2& ref_pose) {
    return [&, ref_pose](const Pose2& pose) {
      return RelationHolds(in.relation, *a, pose, *b, ref_pose, kRelationMargin + 0.005,
                           near_max - 0.01);
    };
  };
  if (!a->on && accept_at(bp)(a->pose)) return Status::Ok();
  const Vector2 ha = HalfExtents(a->fp, a->pose.yaw_rad);
  const Vector2 hb = HalfExtents(b->fp, b->pose.yaw_rad);
  const double g = L.options().clearance_m;
  Vector2 desired = bp.p();
  switch (in.relation) {
    case Relation::kLeftOf:
      desired.x() -= ha.x() + hb.x() + g;
      break;
    case Relation::kRightOf:
      desired.x() += ha.x() + hb.x() + g;
      break;
    case Relation::kInFrontOf:
      desired.y() -= ha.y() + hb.y() + g;
      break;
    case Relation::kBehind:
      desired.y() += ha.y() + hb.y() + g;
      break;
    default: {
      const double sx = a->pose.x < bp.x ? -1.0 : 1.0;
      desired.x() += sx * (ha.x() + hb.x() + g);
      break;
    }
  }
  const std::string reason = "The " + in.category_a + " has to be " + rel_words + " the " +
                             in.category_b + "; it is now " + Describe(w, *a) +
                             ", so I move it there.";
  if (L.PlaceOnTable(a->id, desired, reason, accept_at(bp)).ok()) return Status::Ok();
  // No room on that side of the reference: move the reference too, to the nearest spot that
  // leaves room (coarse search around it).
  if (L.HasTarget(b->id)) {
    return InfeasibleError("heuristic: no room to put the " + in.category_a + " " + rel_words +
                           " the " + in.category_b);
  }
  std::vector<std::pair<double, Vector2>> spots;
  for (double x = w.lo.x(); x <= w.hi.x(); x += 0.04)
    for (double y = w.lo.y(); y <= w.hi.y(); y += 0.04)
      spots.emplace_back((Vector2(x, y) - b->pose.p()).norm(), Vector2(x, y));
  std::sort(spots.begin(), spots.end(),
            [](const auto& p, const auto& q) { return p.first < q.first; });
  L.MarkPending(a->id);
  for (const auto& [d, p] : spots) {
    (void)d;
    const auto b_spot = L.FindSpot(*b, p);
    if (!b_spot || (b_spot->p() - p).norm() > 0.03) continue;
    Layout trial = L;
    trial.SetTarget(b->id,
                    {*b_spot, std::nullopt,
                     "There is no room " + rel_words + " the " + in.category_b +
                         " where it is, so I first move the " + in.category_b + " to make room."});
    const Vector2 d_ab = desired - bp.p();
    if (trial.PlaceOnTable(a->id, b_spot->p() + d_ab, reason, accept_at(*b_spot)).ok()) {
      L = trial;
      return Status::Ok();
    }
  }
  return InfeasibleError("heuristic: no room to put the " + in.category_a + " " + rel_words +
                         " the " + in.category_b + " on this table");
}

// ---------------------------------------------------------------------------------------------
// Sequencing: an order of moves that picks only top objects, builds stacks from the bottom and
// avoids placing onto occupied spots (parking an object when a cycle blocks every move).

Result<std::vector<HeuristicMove>> Sequence(const World& start, const Layout& L) {
  World sim = start;
  std::vector<int> pending = L.order();
  std::vector<HeuristicMove> moves;
  std::map<int, Target> targets = L.targets();
  auto top_clear = [&](int id) { return sim.On(id).empty(); };
  std::map<int, int> parked;
  auto is_pending = [&](int id) {
    return std::find(pending.begin(), pending.end(), id) != pending.end();
  };
  auto execute = [&](int id, const Pose2& pose, std::optional<int> on, const std::string& why) {
    Item& it = *sim.Find(id);
    HeuristicMove m;
    m.object_id = id;
    m.category = it.category;
    m.start_S = Vector3(it.pose.x, it.pose.y, it.top());
    const double z = on ? sim.Get(*on).top() : 0.0;
    m.end_S = Vector3(pose.x, pose.y, z);
    m.target_pose_S = pose;
    m.target_on = on;
    m.reason = why;
    it.pose = pose;
    it.on = on;
    sim.UpdateHeights();
    moves.push_back(m);
  };
  auto blocked_by = [&](int id) -> std::vector<int> {
    const Target& t = targets.at(id);
    const Item& it = sim.Get(id);
    std::vector<int> out;
    for (int b : sim.On(id)) out.push_back(b);
    if (t.on) {
      for (int b : sim.On(*t.on))
        if (b != id) out.push_back(b);
      if (is_pending(*t.on)) out.push_back(*t.on);
    } else {
      for (const Item& o : sim.items) {
        if (o.id == id || o.on) continue;
        if (FootprintsOverlap(it.fp, t.pose, o.fp, o.pose, 0.0)) out.push_back(o.id);
      }
    }
    return out;
  };
  const int limit = 8 * static_cast<int>(pending.size()) + 20;
  for (int iter = 0; !pending.empty(); ++iter) {
    if (iter > limit) {
      // A crowded table where parking keeps cycling: give the remaining moves in layout order
      // (the geometric layer re-sequences them; the layout itself is collision-free).
      for (int id : pending) {
        const Target& t = targets.at(id);
        execute(id, t.pose, t.on, t.reason);
      }
      break;
    }
    bool moved = false;
    for (size_t k = 0; k < pending.size(); ++k) {
      const int id = pending[k];
      if (!blocked_by(id).empty()) continue;
      const Target& t = targets.at(id);
      execute(id, t.pose, t.on, t.reason);
      pending.erase(pending.begin() + static_cast<long>(k));
      moved = true;
      break;
    }
    if (moved) continue;
    // Deadlock: park a clear-topped blocker at a free spot away from every pending target
    // (the least parked first; a crowded table allows any spot free right now).
    std::vector<int> candidates;
    for (int id : pending) {
      for (int b : blocked_by(id)) {
        if (b != id && top_clear(b) &&
            std::find(candidates.begin(), candidates.end(), b) == candidates.end()) {
          candidates.push_back(b);
        }
      }
    }
    if (candidates.empty()) {
      return InternalError("heuristic: no move can start (a stacking cycle)");
    }
    std::stable_sort(candidates.begin(), candidates.end(),
                     [&](int a, int b) { return parked[a] < parked[b]; });
    Layout probe(sim, L.options());
    if (L.eye()) probe.SetEye(*L.eye());
    std::optional<std::pair<int, Pose2>> choice;
    for (const bool strict : {true, false}) {
      for (int c : candidates) {
        std::vector<Obstacle> extra;
        if (strict) {
          for (int id : pending) {
            const Target& t = targets.at(id);
            if (!t.on && id != c) extra.push_back({sim.Get(id).fp, t.pose});
          }
        }
        const Item& it = sim.Get(c);
        if (auto spot = probe.FindSpot(it, it.pose.p(), nullptr, nullptr, &extra)) {
          choice = std::make_pair(c, *spot);
          break;
        }
      }
      if (choice) break;
    }
    if (!choice) return InfeasibleError("heuristic: no free spot to set an object aside");
    const Item& it = sim.Get(choice->first);
    ++parked[choice->first];
    execute(choice->first, choice->second, std::nullopt,
            Capital(The(it)) + " is in the way, so I set it aside for now.");
  }
  return moves;
}

Result<World> WorldAfter(const World& w, const std::vector<HeuristicMove>& moves) {
  World out = w;
  for (const auto& m : moves) {
    Item* it = out.Find(m.object_id);
    if (!it) return InternalError("heuristic: move of an unknown object");
    it->pose = m.target_pose_S;
    it->on = m.target_on;
  }
  out.UpdateHeights();
  return out;
}

}  // namespace

Result<std::vector<std::string>> CheckTabletop(std::string_view instruction,
                                               const SceneGraph& graph,
                                               const HeuristicOptions& options) {
  options.Validate();
  SPATIALCOT_ASSIGN_OR_RETURN(const TabletopInstruction in, ParseTabletopInstruction(instruction));
  SPATIALCOT_ASSIGN_OR_RETURN(const World w, MakeWorld(graph));
  return Check(in, w);
}

Result<HeuristicPlan> PlanTabletop(std::string_view instruction, const SceneGraph& graph,
                                   const HeuristicOptions& options, const PinholeCamera* camera) {
  options.Validate();
  HeuristicPlan out;
  SPATIALCOT_ASSIGN_OR_RETURN(out.instruction, ParseTabletopInstruction(instruction));
  SPATIALCOT_ASSIGN_OR_RETURN(const World w, MakeWorld(graph));
  const TabletopInstruction& in = out.instruction;
  Layout layout(w, options);
  if (camera != nullptr) layout.SetEye(graph.support.X_FS.inverse() * camera->X_WC().translation());
  Plan plan;
  Status s;
  switch (in.family) {
    case TabletopFamily::kDining:
      s = DiningLayout(in, layout, plan);
      break;
    case TabletopFamily::kTidyDesk:
      s = TidyLayout(in, layout, plan);
      break;
    case TabletopFamily::kSort:
      s = SortLayout(in, layout, plan);
      break;
    case TabletopFamily::kLineUp:
      s = LineUpLayout(layout, plan);
      break;
    case TabletopFamily::kStack:
      plan.intent = "The " + CategoryPlural(in.category_a) +
                    " go in one stack with the largest at the bottom.";
      s = StackLayout(in.category_a, layout, plan, "");
      break;
    case TabletopFamily::kUnstack:
      s = UnstackLayout(layout, plan);
      break;
    case TabletopFamily::kPutOn:
      s = PutOnLayout(in, layout, plan);
      break;
    case TabletopFamily::kMakeRoom:
      s = MakeRoomLayout(in, layout, plan);
      break;
    case TabletopFamily::kSingleRelation:
      s = SingleRelationLayout(in, layout, plan);
      break;
  }
  SPATIALCOT_RETURN_IF_ERROR(s);
  out.intent = plan.intent;
  out.relations = plan.relations;
  out.unmet = Check(in, w);
  if (out.unmet.empty()) {
    out.done = true;
    return out;
  }
  SPATIALCOT_RETURN_IF_ERROR(layout.ForceUnstack());
  SPATIALCOT_RETURN_IF_ERROR(layout.FixViolations());
  SPATIALCOT_ASSIGN_OR_RETURN(out.moves, Sequence(w, layout));
  SPATIALCOT_ASSIGN_OR_RETURN(const World after, WorldAfter(w, out.moves));
  out.unmet_after = Check(in, after);
  if (out.moves.empty()) {
    return InfeasibleError("heuristic: the instruction is not met (" + out.unmet.front() +
                           ") but no layout change was found");
  }
  return out;
}

SceneGraph ApplyHeuristicMoves(const SceneGraph& graph, const std::vector<HeuristicMove>& moves) {
  SceneGraph out = graph;
  out.relations.clear();
  const Eigen::Matrix3d R_FS = graph.support.X_FS.linear();
  for (const auto& m : moves) {
    SceneObject* o = nullptr;
    for (auto& obj : out.objects)
      if (obj.id == m.object_id) o = &obj;
    if (o == nullptr) throw std::invalid_argument("ApplyHeuristicMoves: unknown object id");
    const Vector2 delta(m.target_pose_S.x - o->footprint_pose_S.x,
                        m.target_pose_S.y - o->footprint_pose_S.y);
    const double own = std::max(0.0, o->height_m - o->bottom_m);
    double bottom = 0.0;
    if (m.target_on) {
      for (const auto& s : out.objects)
        if (s.id == *m.target_on) bottom = s.height_m;
    }
    const double dz = bottom - o->bottom_m;
    const Vector3 d_F = R_FS * Vector3(delta.x(), delta.y(), dz);
    o->footprint_pose_S.x = m.target_pose_S.x;
    o->footprint_pose_S.y = m.target_pose_S.y;
    for (auto& p : o->footprint_S) p += delta;
    o->disc_centre_S += delta;
    o->centroid_F += d_F;
    o->bbox_min_F += d_F;
    o->bbox_max_F += d_F;
    o->bottom_m = bottom;
    o->height_m = bottom + own;
    o->on = m.target_on;
  }
  return out;
}

}  // namespace spatialcot::vlm
