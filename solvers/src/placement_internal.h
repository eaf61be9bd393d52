// Internal model shared by the placement refiners: every requirement as a term g(p) <= 0 over the
// positions of one or two objects, with its gradient.
#pragma once

#include <cstdlib>
#include <functional>
#include <initializer_list>
#include <string>
#include <vector>

#include "spatialcot/solvers/placement.h"

namespace spatialcot::solvers::internal {

/// Whether `poly` is convex and counter-clockwise (turns below -1e-12 count as straight).
bool IsConvexCcw(const Polygon2& poly);

struct ObjInfo {
  std::string id;
  Footprint footprint;
  double yaw_rad = 0.0;
  /// cos / sin of yaw_rad (computed once by BuildModel).
  double cos_yaw = 1.0, sin_yaw = 0.0;
  bool movable = true;
  /// Index into the movable positions, -1 for fixed objects.
  int var = -1;
  Vector2 fixed_p = Vector2::Zero();
  Vector2 candidate_p = Vector2::Zero();
  /// Half extents of the footprint's axis-aligned box in the problem frame.
  Vector2 half_aabb = Vector2::Zero();
  double bounding_radius = 0.0;
  /// Half projection length of the footprint on a unit axis.
  double ProjectionRadius(const Vector2& u) const;
};

enum class TermType {
  kSeparation,  // convex in the positions (pairs, outside): linearize conservatively
  kLinear,      // linear already (relations, convex region edges, aligned)
  kNearMax,     // |pA - pB| - max <= 0 (convex, nonlinear)
  kGeneric,     // anything else (non-convex region): linearized locally
};

/// The one or two object indices of a term (no allocation).
class ObjList {
 public:
  ObjList() = default;
  ObjList(std::initializer_list<int> ids) {
    if (ids.size() > 2) std::abort();  // terms are over one or two objects
    for (int id : ids) v_[n_++] = id;
  }
  size_t size() const { return static_cast<size_t>(n_); }
  int operator[](size_t k) const { return v_[k]; }
  const int* begin() const { return v_; }
  const int* end() const { return v_ + n_; }

 private:
  int v_[2] = {-1, -1};
  int n_ = 0;
};

struct Term {
  TermType type = TermType::kLinear;
  std::string kind;  // "overlap", "region", relation name
  std::string a, b;
  /// Object indices involved (1 or 2).
  ObjList objs;
  /// g(p) with p[k] the position of objs[k]; fills grad[k] = dg/dp_k.
  std::function<double(const Vector2* p, Vector2* grad)> eval;
  /// Extra requirement added on top of the solve margin (e.g. clearance is inside eval).
  double max_value = 0.0;
};

struct Model {
  const PlacementProblem* problem = nullptr;
  std::vector<ObjInfo> objs;
  std::vector<int> movable;        // object index of each variable block
  std::vector<Term> static_terms;  // region, relations
  bool region_convex = false;
  std::vector<std::pair<Vector2, double>> region_halfplanes;  // n.x <= b
  /// Pair separation term (c - sep <= 0).
  Term PairTerm(int i, int j) const;
  /// Pairs (movable-movable, movable-fixed) whose bounding circles come within `slack` of each
  /// other (beyond the clearance) at positions p.
  std::vector<std::pair<int, int>> NearbyPairs(const std::vector<Vector2>& p, double slack) const;
  /// Positions of all objects from the variable vector (2 per movable object).
  std::vector<Vector2> Positions(const double* x) const;
  std::vector<Pose2> Poses(const std::vector<Vector2>& p) const;
  double EvalTerm(const Term& t, const std::vector<Vector2>& p, std::vector<Vector2>* grad) const;
};

/// Builds the model; kInvalidArgument for malformed constraints.
Result<Model> BuildModel(const PlacementProblem& problem);

/// Separation (SAT, a lower bound of the exact distance; minus the penetration depth when
/// overlapping) of objects a, b and its gradient with respect to d = p_b - p_a.
double PairSeparation(const ObjInfo& a, const ObjInfo& b, const Vector2& d, Vector2* grad_d);

struct SolveStats {
  int iterations = 0;
  std::string termination;
};

/// Soft-penalty continuation with Ceres from positions p0 (all objects); returns all positions.
std::vector<Vector2> SolveCeres(const Model& model, const std::vector<Vector2>& p0,
                                const RefineOptions& options, SolveStats* stats);
/// Hard constraints linearized at the current point, re-linearized for a few rounds, Ipopt.
std::vector<Vector2> SolveIpopt(const Model& model, const std::vector<Vector2>& p0,
                                const RefineOptions& options, SolveStats* stats);

/// Fast stage (placement_fast.cc): sequential convex programming from the candidates, every
/// requirement a row linearized at the current layout (pairs conservatively: their separation is
/// convex), each QP solved by dual coordinate ascent (identity Hessian), rows re-linearized until
/// the layout stops moving. p holds all positions (fixed ones are reset to theirs); true when the
/// layout found satisfies every term (SAT separation, static terms) with the margin.
/// Pairs get rows when their axis-aligned boxes come within clearance + 3 cm + extra_slack_m
/// (a pair left out can only be caught one round later, re-linearized while overlapping).
bool SolveFast(const Model& model, std::vector<Vector2>* p, const RefineOptions& options,
               SolveStats* stats, double extra_slack_m = 0.0);

/// Alternating projections onto the violated terms (push-apart): each sweep moves the movable
/// objects of every violated term along its gradient until the term holds with the margin.
/// Returns true when a sweep found no violated term.
bool ProjectFeasible(const Model& model, std::vector<Vector2>* p, const RefineOptions& options,
                     RandomGenerator& rng, int max_sweeps, SolveStats* stats);

/// Constructive layout: objects placed one by one (largest first, `shuffle` > 0 swaps some of
/// the order) at the free spot nearest their candidate found by a spiral search of step
/// `step_m`, every term over already placed objects holding with the margin. False when an object
/// finds no spot.
bool GreedyConstruct(const Model& model, std::vector<Vector2>* p, const RefineOptions& options,
                     RandomGenerator& rng, double shuffle, double step_m, SolveStats* stats);

/// The fixed-yaw refinement (placement.cc): every object at its candidate yaw.
Result<PlacementSolution> RefineFixedYaw(const PlacementProblem& problem,
                                         const RefineOptions& options, SolverKind kind);
/// The reasons seen without solving that no turn can change (area, contradictory orderings, near
/// bounds; placement.cc); empty when none.
std::string RotationInvariantInfeasibility(const PlacementProblem& problem);
/// The refinement with RefineOptions::rotation applied (placement_se2.cc): kFixed is
/// RefineFixedYaw, kAllowed / kAuto add the SE(2) refinement.
Result<PlacementSolution> RefineWithRotation(const PlacementProblem& problem,
                                             const RefineOptions& options, SolverKind kind);

/// Largest violation (exact check) of the layout.
double MaxViolation(const PlacementProblem& problem, const std::vector<Pose2>& poses,
                    double tolerance_m, std::string* worst = nullptr);

}  // namespace spatialcot::solvers::internal
