// Exact checks of goal predicates (core Relation) on a tabletop scene, with the semantics of
// docs/tasks.md and docs/sim.md. All lengths in metres, table frame T.
#pragma once

#include <string>
#include <vector>

#include "spatialcot/core/tabletop.h"

namespace spatialcot::sim {

/// Default margins of docs/tasks.md.
inline constexpr double kRelationMarginM = 0.01;
inline constexpr double kNextToExtraM = 0.15;
inline constexpr double kAlignedToleranceM = 0.03;

struct PredicateCheck {
  Predicate predicate;
  bool holds = false;
  /// How far the layout is from satisfying the predicate (0 when it holds), metres (radians for
  /// `parallel` / `facing`): minus core's signed value (core/relations.h); for relations without
  /// a metric (e.g. `on`) the distance between the footprint centres, or 1.
  double violation_m = 0.0;
  /// A human-readable account ("fork_1 left_of plate_1: gap 0.034 m >= 0.010 m").
  std::string detail;
};

struct GoalCheck {
  bool holds = false;
  /// Index of the first alternative that holds; else the one with the fewest failed predicates.
  int alternative = -1;
  /// The checks of that alternative.
  std::vector<PredicateCheck> checks;
  /// One line per predicate: "[ok] ..." / "[FAIL] ...".
  std::string Summary() const;
};

/// Checks one predicate. Unknown object ids make it fail (with a detail naming the id).
PredicateCheck CheckPredicate(const Predicate& predicate, const TabletopScene& scene);
/// The goal holds when all predicates of at least one alternative hold. An empty goal fails.
GoalCheck CheckGoal(const Goal& goal, const TabletopScene& scene);

/// The axis-aligned half extents in T of a placed footprint (for the left/right/front/behind
/// gaps): core FootprintHalfExtents of object.footprint() at object.pose.
Vector2 FootprintHalfExtentsT(const TableObject& object);
/// True when the point lies on the object's footprint (boundary included): core
/// FootprintContainsPoint of object.footprint() at object.pose.
bool FootprintContainsPoint(const TableObject& object, const Vector2& p_T);

/// Predicate builders with the default margins.
Predicate MakeBinary(Relation relation, const std::string& subject, const std::string& reference,
                     double margin_m = kRelationMarginM);
Predicate MakeMatched(Relation relation, std::vector<std::string> subjects,
                      std::vector<std::string> references, double margin_m = kRelationMarginM);
Predicate MakeNear(const std::string& subject, const std::string& reference, double max_m,
                   double min_m = 0.0);
Predicate MakeOn(const std::string& subject, const std::string& reference);
/// All `subjects` stand on the table (on nothing else).
Predicate MakeOnTable(std::vector<std::string> subjects);
Predicate MakeInside(std::vector<std::string> subjects, Polygon2 region_T);
Predicate MakeOutside(std::vector<std::string> subjects, Polygon2 region_T);
Predicate MakeAligned(std::vector<std::string> subjects, const std::string& axis,
                      double tolerance_m = kAlignedToleranceM);
Predicate MakeWithinTable();
Predicate MakeNoOverlap();

}  // namespace spatialcot::sim
