// What each goal relation means, once: the signed value of a Relation on placed footprints.
// The world's check (sim CheckPredicate), the placement solvers' residuals and exact check and the
// heuristic reasoner all call these functions; none keeps a definition of its own.
//
// Convention: value >= 0 holds, value < 0 is violated by -value. Directional relations, `near`
// and `aligned` are in metres; `parallel` and `facing` in radians. Frames: table frame T (x to the
// robot's right, y away from it); a subject S and a reference R placed at X_TS, X_TR.
#pragma once

#include <string>
#include <vector>

#include "spatialcot/core/footprint.h"
#include "spatialcot/core/geometry.h"
#include "spatialcot/core/tabletop.h"

namespace spatialcot {

/// left_of, right_of, in_front_of, behind.
inline bool IsDirectionalRelation(Relation relation);
/// parallel, facing (values in radians).
bool IsAngularRelation(Relation relation);
/// Relations between each subject and a reference footprint (directional, near, parallel,
/// facing): PairRelationValue applies. `on` is about supports, not footprints: not a pair relation.
bool IsPairRelation(Relation relation);

/// Derivatives of a pair value with respect to the subject's and the reference's pose. Piecewise:
/// where the value has a kink (the active side of `near`, the extent of a box at yaw 0, the edge
/// of a reference box that is nearest) it is the gradient of the active piece.
struct PairGradient {
  Vector2 d_p_TS = Vector2::Zero();
  double d_yaw_S = 0.0;
  Vector2 d_p_TR = Vector2::Zero();
  double d_yaw_R = 0.0;
};

/// The signed value of a pair relation (IsPairRelation) for subject S at X_TS and reference R at
/// X_TR, reading the predicate's margin_m, min_m / max_m or tolerance_rad:
/// - left_of: (R's min x) - (S's max x) - margin_m, extents of the footprints at their poses
///   (the axis-aligned box that bounds each, FootprintHalfExtents); right_of: S's min x - R's
///   max x - margin_m; in_front_of: R's min y - S's max y - margin_m; behind: S's min y - R's max
///   y - margin_m.
/// - near: min(d - min_m, max_m - d), d = |p_TS - p_TR| (the centres).
/// - parallel: tolerance_rad - the angle between S's long axis and the edge of R it is parallel
///   to (ParallelValue).
/// - facing: tolerance_rad - the angle between S's front (+x of its yaw) and the direction from
///   S's centre to R's centre (FacingValue).
/// Throws std::invalid_argument for a relation that is not a pair relation.
double PairRelationValue(const Predicate& predicate, const Footprint& subject, const Pose2& X_TS,
                         const Footprint& reference, const Pose2& X_TR,
                         PairGradient* gradient = nullptr);

/// The directional value from centres and the bounding half extents in T (what a fixed yaw
/// fixes: FootprintHalfExtents). Linear in the centres: *d_p_TS gets the gradient with respect
/// to p_TS (that with respect to p_TR is its negative). Throws for a non-directional relation.
/// (Inline: the solvers evaluate it in their inner loops.)
inline double DirectionalValue(Relation relation, const Vector2& p_TS, const Vector2& half_TS,
                               const Vector2& p_TR, const Vector2& half_TR, double margin_m,
                               Vector2* d_p_TS = nullptr);

/// The near value min(d - min_m, max_m - d), d = |p_TS - p_TR|; either bound may be infinite
/// (one-sided pieces: min_m = -inf gives max_m - d, max_m = inf gives d - min_m). *d_p_TS: the
/// gradient of the active piece with respect to p_TS (with respect to p_TR: its negative); at
/// d = 0 the direction +x is taken.
inline double NearValue(const Vector2& p_TS, const Vector2& p_TR, double min_m, double max_m,
                        Vector2* d_p_TS = nullptr);

/// kParallel: tolerance_rad - theta, theta the angle in [0, pi/2] between the subject's long axis
/// and the reference's edge nearest the subject's centre, as undirected lines.
/// - The subject's long axis: a box's x axis when size x > size y, its y axis when smaller; a
///   square box has two (angles taken modulo pi/2); a disc has none: it is parallel to anything
///   (value tolerance_rad).
/// - The reference's edge: a box's edge whose outward side the subject's centre lies farthest
///   beyond (in R's frame, |q_x| - h_x against |q_y| - h_y; ties: the x-sides), i.e. the long
///   side for a knife beside a tray; a disc's tangent at the point nearest the subject's centre
///   (perpendicular to p_TS - p_TR; coincident centres: any line, value tolerance_rad).
double ParallelValue(const Footprint& subject, const Pose2& X_TS, const Footprint& reference,
                     const Pose2& X_TR, double tolerance_rad, PairGradient* gradient = nullptr);

/// kFacing: tolerance_rad - theta, theta in [0, pi] the angle between the subject's front
/// (cos yaw, sin yaw) and p_TR - p_TS (centres; coincident centres: theta = 0).
double FacingValue(const Pose2& X_TS, const Vector2& p_TR, double tolerance_rad,
                   PairGradient* gradient = nullptr);

/// kAligned over the subjects' centres: tolerance_m - w, w half the width of the narrowest strip
/// that holds all centres: for axis "x" (a row left to right) half the spread of their y, for
/// "y" half the spread of their x, for "any" the narrowest strip in any direction (one side of
/// it runs along the direction of a pair of centres). Fewer than two centres: w = 0. Throws
/// std::invalid_argument for another axis.
double AlignedValue(const std::vector<Vector2>& centres_T, const std::string& axis,
                    double tolerance_m);

/// The linear pieces of kAligned along one coordinate (k = 1: axis "x", k = 0: axis "y"):
/// AlignedValue >= 0 exactly when every ordered pair (a, b) of centres has
/// AlignedPairValue = 2 tolerance_m - (c_a[k] - c_b[k]) >= 0. *d_c_a: the gradient with respect
/// to c_a (-e_k; with respect to c_b: +e_k).
inline double AlignedPairValue(const Vector2& c_a, const Vector2& c_b, int k, double tolerance_m,
                               Vector2* d_c_a = nullptr);

// ---- Inline definitions ----------------------------------------------------------------------

namespace relations_internal {
[[noreturn]] void ThrowNotDirectional(Relation relation);
}  // namespace relations_internal

inline bool IsDirectionalRelation(Relation r) {
  return r == Relation::kLeftOf || r == Relation::kRightOf || r == Relation::kInFrontOf ||
         r == Relation::kBehind;
}

inline double DirectionalValue(Relation relation, const Vector2& p_TS, const Vector2& half_TS,
                               const Vector2& p_TR, const Vector2& half_TR, double margin_m,
                               Vector2* d_p_TS) {
  if (!IsDirectionalRelation(relation)) relations_internal::ThrowNotDirectional(relation);
  const int k = relation == Relation::kLeftOf || relation == Relation::kRightOf ? 0 : 1;
  // left_of / in_front_of: the subject has the smaller coordinate.
  const bool subject_first = relation == Relation::kLeftOf || relation == Relation::kInFrontOf;
  if (d_p_TS) {
    *d_p_TS = Vector2::Zero();
    (*d_p_TS)[k] = subject_first ? -1.0 : 1.0;
  }
  const double gap = subject_first ? (p_TR[k] - half_TR[k]) - (p_TS[k] + half_TS[k])
                                   : (p_TS[k] - half_TS[k]) - (p_TR[k] + half_TR[k]);
  return gap - margin_m;
}

inline double NearValue(const Vector2& p_TS, const Vector2& p_TR, double min_m, double max_m,
                        Vector2* d_p_TS) {
  const Vector2 d = p_TS - p_TR;
  const double n = d.norm();
  const double lower = n - min_m, upper = max_m - n;
  if (d_p_TS) {
    const Vector2 u = n > 1e-12 ? Vector2(d / n) : Vector2(1, 0);
    *d_p_TS = lower < upper ? u : Vector2(-u);
  }
  return lower < upper ? lower : upper;
}

inline double AlignedPairValue(const Vector2& c_a, const Vector2& c_b, int k, double tolerance_m,
                               Vector2* d_c_a) {
  if (d_c_a) {
    *d_c_a = Vector2::Zero();
    (*d_c_a)[k] = -1.0;
  }
  return 2.0 * tolerance_m - (c_a[k] - c_b[k]);
}

}  // namespace spatialcot
