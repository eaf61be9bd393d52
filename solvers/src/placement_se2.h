// Internal model of the SE(2) refinement (placements with yaw as a variable): every requirement a
// smooth row g(X) <= 0 over the variables X = [x, y(, yaw) per movable object][phi, b per pair
// separator], with exact first and second derivatives. Pairs stay apart by a separating line
// n(phi) . q = b with every point of one footprint on its side by half the clearance (exact for
// convex footprints: such a line exists iff their distance is at least the clearance).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "placement_internal.h"

namespace spatialcot::solvers::internal {

struct Se2Object {
  Footprint footprint;
  bool movable = true;
  /// Index of x in X (y at ix + 1), -1 for fixed objects.
  int ix = -1;
  /// Index of the yaw in X, -1 when the yaw is not a variable.
  int iyaw = -1;
  /// The pose of a fixed object / the start pose of a movable one.
  Pose2 pose;
  Vector2 candidate_p = Vector2::Zero();
  double candidate_yaw_rad = 0.0;
  /// Points of the footprint in its own frame (box corners; the centre of a disc) and the radius
  /// around them (0 for boxes, the disc's radius).
  std::vector<Vector2> points;
  double point_radius_m = 0.0;
};

/// One projection sign * n(phi) . (p + R(yaw) v) of a footprint point on a direction.
struct Se2Projection {
  int obj = -1;
  Vector2 v = Vector2::Zero();
  double sign = 1.0;
};

enum class Se2RowKind {
  kProjections,    // sum of projections (+ b_coef * b) + constant <= 0
  kDistance,       // sign * |p_a - p_b| + constant <= 0 (near)
  kYawDifference,  // sign * (yaw_a - yaw_b) + constant <= 0 (obj b may be -1)
  kPairRelation,   // constant - PairRelationValue(*predicate, a, b) <= 0 (core relations.h)
};

struct Se2Row {
  Se2RowKind kind = Se2RowKind::kProjections;
  int num_projections = 0;
  Se2Projection proj[2];
  /// The separator (phi at X[iphi], b at X[iphi + 1]) or -1: phi = phi_rad, no b.
  int iphi = -1;
  double phi_rad = 0.0;
  double b_coef = 0.0;
  double constant = 0.0;
  /// kDistance / kYawDifference.
  int obj_a = -1, obj_b = -1;
  double sign = 1.0;
  /// kPairRelation: the predicate (owned by the problem); first derivatives from core's
  /// PairGradient, no second derivatives (its pieces are linear in the yaws).
  const Predicate* predicate = nullptr;
};

/// Gradient of one row: up to 8 (index, value) entries.
struct Se2Gradient {
  int n = 0;
  int idx[8];
  double val[8];
  void Add(int i, double v);
};

/// Called with (row index i >= column j, value) for each second derivative of a row.
using Se2HessianSink = std::function<void(int, int, double)>;

struct Se2Model {
  const PlacementProblem* problem = nullptr;
  std::vector<Se2Object> objs;
  /// Rows that do not depend on the pair set (region, relations).
  std::vector<Se2Row> static_rows;
  /// Number of object variables (the separators come after them).
  int num_object_vars = 0;
  double candidate_weight = 1.0;
  double turn_weight = 0.0;
  double margin_m = 1e-4;

  /// The pose of object k at X.
  Pose2 PoseAt(int k, const double* X) const;
  /// Row value at X; fills grad (when non-null) and reports lambda-weighted second derivatives
  /// to hess (when non-null; every structurally non-zero entry, also where it is 0 at X).
  double Eval(const Se2Row& row, const double* X, Se2Gradient* grad, const Se2HessianSink* hess,
              double lambda) const;
  /// Objective: candidate_weight |p - c|^2 + turn_weight (yaw - candidate yaw)^2.
  double Objective(const double* X, double* grad) const;
  /// Rows keeping pair (i, j) apart through the separator at X[iphi], X[iphi + 1].
  void AddPairRows(int i, int j, int iphi, std::vector<Se2Row>* rows) const;
  /// A separator (phi, b) for pair (i, j) at X: the best of the candidate axes.
  std::pair<double, double> InitialSeparator(int i, int j, const double* X) const;
  /// Pairs whose enclosing circles come within clearance + slack at X.
  std::vector<std::pair<int, int>> NearbyPairs(const double* X, double slack_m) const;
};

/// Builds the SE(2) model for the problem, or the reason it cannot be modelled (a relation or a
/// region the SE(2) rows do not cover).
Result<Se2Model> BuildSe2Model(const PlacementProblem& problem, const RefineOptions& options);

struct Se2Stats {
  int iterations = 0;
  std::string termination;
};

/// X: object variables followed by the separators of `pairs` (in order). Both return the final X
/// (same layout); the pairs list is extended with any new nearby pair found between rounds.
std::vector<double> SolveSe2Ceres(const Se2Model& model, std::vector<double> X,
                                  std::vector<std::pair<int, int>>* pairs,
                                  const RefineOptions& options, Se2Stats* stats);
std::vector<double> SolveSe2Ipopt(const Se2Model& model, std::vector<double> X,
                                  std::vector<std::pair<int, int>>* pairs,
                                  const RefineOptions& options, Se2Stats* stats);

/// All rows at X for the given pairs (static rows first).
std::vector<Se2Row> Se2Rows(const Se2Model& model, const std::vector<std::pair<int, int>>& pairs);
/// Largest row value over the static rows and every nearby pair's SAT separation at X.
double Se2WorstRow(const Se2Model& model, const std::vector<double>& X,
                   const std::vector<std::pair<int, int>>& pairs);

}  // namespace spatialcot::solvers::internal
