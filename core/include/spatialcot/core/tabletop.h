// Tabletop scene, task and goal types, with their JSON form (docs/formats.md).
//
// Table frame T: origin at the centre of the table top, z up, x to the robot's right, y away from
// the robot. "In front of" means closer to the robot (smaller y), "behind" farther (larger y),
// "left of" smaller x, "right of" larger x.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "spatialcot/core/footprint.h"
#include "spatialcot/core/geometry.h"
#include "spatialcot/core/io.h"
#include "spatialcot/core/status.h"

namespace spatialcot {

/// An object on the table or on another object.
struct TableObject {
  std::string id;
  std::string category;
  ShapeType shape = ShapeType::kBox;
  /// Box: extents along the object's x, y, z axes. Cylinder: diameter, diameter, height.
  Vector3 size_m = Vector3::Constant(0.1);
  /// Pose of the object's footprint centre in T (yaw about z).
  Pose2 pose;
  /// Id of the object this one stands on; nullopt when it stands on the table.
  std::optional<std::string> on;

  /// The footprint outline in T (4 corners for a box, `segments` points for a cylinder), CCW.
  Polygon2 Outline(int segments = 24) const;
  double height_m() const { return size_m.z(); }
  /// Radius of the circle that encloses the footprint.
  double BoundingRadius() const;
  /// The footprint shape (size_m.x, size_m.y).
  spatialcot::Footprint footprint() const { return {shape, size_m.head<2>()}; }
};

struct Table {
  /// The table top outline in T, counter-clockwise.
  Polygon2 polygon_T;
  /// Height of the top above the floor.
  double height_m = 0.75;
};

/// A table with objects. Lookups follow Has/Find (nullptr)/Get (throws std::out_of_range).
struct TabletopScene {
  Table table;
  std::vector<TableObject> objects;

  bool Has(const std::string& id) const { return Find(id) != nullptr; }
  const TableObject* Find(const std::string& id) const;
  TableObject* Find(const std::string& id);
  const TableObject& Get(const std::string& id) const;
  TableObject& Get(const std::string& id);
  /// Height of the object's bottom above the table top (sum of the heights of its supports).
  /// Throws on a support cycle or a missing support (broken invariant).
  double BaseHeight(const std::string& id) const;
  /// Ids of the objects standing directly on `id`.
  std::vector<std::string> ObjectsOn(const std::string& id) const;
  /// Checks ids unique, supports exist, no cycles, sizes positive and finite.
  Status Validate() const;
};

/// A goal relation. The signed value of each geometric one (what "holds" means, in metres or
/// radians) is defined once in core/relations.h; the world's check, the solvers and the reasoners
/// call it.
enum class Relation {
  kLeftOf,  // every subject left of reference by at least margin (x gap between extents)
  kRightOf,
  kInFrontOf,
  kBehind,
  kNear,         // centre distance between subject and reference in [min_m, max_m]
  kOn,           // subject stands (directly) on reference; reference "table": on the table
  kInside,       // subject footprint inside region_T
  kOutside,      // subject footprint entirely outside region_T (subjects empty = all objects)
  kAligned,      // subjects' centres in a strip along `axis` of half-width <= tolerance_m
  kWithinTable,  // subject footprints inside the table
  kNoOverlap,    // no two objects at the same level overlap
  kParallel,     // subject's long axis parallel to the reference's nearest edge (tolerance_rad)
  kFacing,       // subject's front (+x of its yaw) points at the reference (tolerance_rad)
};

std::string RelationName(Relation relation);
Result<Relation> ParseRelation(const std::string& name);

/// One checkable statement about the layout.
struct Predicate {
  Relation relation = Relation::kNoOverlap;
  /// Object ids the predicate is about (empty for kNoOverlap / kWithinTable = all objects).
  std::vector<std::string> subjects;
  /// The reference object id for binary relations.
  std::string reference;
  /// Instead of one reference: the predicate holds when the subjects can be matched one-to-one to
  /// distinct references from this list so that every pair satisfies the relation ("each fork
  /// left of its own plate"). Used when `reference` is empty.
  std::vector<std::string> references;
  double margin_m = 0.0;
  double min_m = 0.0;
  double max_m = std::numeric_limits<double>::infinity();
  Polygon2 region_T;
  /// For kAligned: "x" (a row left-right), "y" (a column front-back) or "any".
  std::string axis = "x";
  double tolerance_m = 0.02;
  /// For kParallel / kFacing: the angle allowed, radians. Default 10 degrees: a utensil laid by
  /// hand beside a plate is within a few degrees of its edge; 10 leaves room for perceived yaw.
  double tolerance_rad = kDefaultAngleToleranceRad;

  static constexpr double kDefaultAngleToleranceRad = 10.0 * 3.14159265358979323846 / 180.0;
};

/// The objects that placing `id` at `pose` on `on` (nullopt: the table) would run into: those on
/// the same support whose footprints come within `clearance_m`, and those at other levels whose
/// height range overlaps the placed object's and whose footprints come within `clearance_m` (a
/// book stacked with an overhang into a taller neighbour). With `vertical_clearance_m` > 0,
/// height ranges that come within it count as overlapping too (perceived heights carry their
/// error; the support chain under `on` is left out). `id` itself is left out; heights are those
/// of `scene` (where `id` still is at its old place). Throws std::out_of_range for an unknown id
/// or support.
std::vector<std::string> PlacementConflicts(const TabletopScene& scene, const std::string& id,
                                            const Pose2& pose, const std::optional<std::string>& on,
                                            double clearance_m = 0.0,
                                            double vertical_clearance_m = 0.0);

/// The goal holds when all predicates of at least one alternative hold.
struct Goal {
  std::vector<std::vector<Predicate>> any_of;
};

/// A rearrangement task. `reference_layout` is one goal layout known to pass the check; it is
/// ground truth, for tests and the generator only: reasoners never see it.
struct TabletopTask {
  std::string id;
  int level = 1;
  std::string family;
  std::string instruction;
  uint64_t seed = 0;
  int step_limit = 20;
  TabletopScene scene;
  Goal goal;
  std::optional<TabletopScene> reference_layout;
};

// JSON (docs/formats.md). The readers return kInvalidArgument naming the offending field.
Json ToJson(const TableObject& object);
Json ToJson(const TabletopScene& scene);
Json ToJson(const Predicate& predicate);
Json ToJson(const Goal& goal);
Json ToJson(const TabletopTask& task);
Result<TableObject> TableObjectFromJson(const Json& json);
Result<TabletopScene> SceneFromJson(const Json& json);
Result<Predicate> PredicateFromJson(const Json& json);
Result<Goal> GoalFromJson(const Json& json);
Result<TabletopTask> TaskFromJson(const Json& json);

}  // namespace spatialcot
