// Placement refinement: the nearest collision-free layout to a VLM's candidate poses that also
// satisfies the layout constraints. All positions in the support frame (the table frame T for
// objects on the table), metres. Yaw stays at the candidate yaw unless RefineOptions::rotation
// lets the refinement turn objects (placements in SE(2), docs/solvers.md "Rotation").
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "spatialcot/core/footprint.h"
#include "spatialcot/core/geometry.h"
#include "spatialcot/core/io.h"
#include "spatialcot/core/random.h"
#include "spatialcot/core/status.h"
#include "spatialcot/core/tabletop.h"

namespace spatialcot::solvers {

/// One object on the support level. Fixed objects (movable = false) are obstacles at
/// current_pose; movable ones start from candidate_pose (the proposal) and move in x, y.
struct PlacementObject {
  std::string id;
  Footprint footprint;
  Pose2 current_pose;
  Pose2 candidate_pose;
  bool movable = true;
  /// Whether the refinement may change this object's yaw when RefineOptions::rotation allows
  /// turning (false: a yaw that matters as proposed). Discs never turn (their footprint has no
  /// yaw).
  bool may_turn = true;
};

/// All objects of one support level (the caller builds one problem per level). Every movable
/// object must stay inside `region`; every pair (movable-movable and movable-fixed) must be at
/// least clearance_m apart; `constraints` are core Predicates over the object ids (left_of,
/// right_of, in_front_of, behind, near, inside, outside, aligned; within_table / no_overlap are
/// implied; `on` is ignored here: it is a matter of which level an object is on).
struct PlacementProblem {
  Polygon2 region;
  std::vector<PlacementObject> objects;
  std::vector<Predicate> constraints;
  double clearance_m = 0.01;

  /// Caller-side structural check: region has >= 3 vertices, ids unique and non-empty,
  /// constraint ids exist, sizes positive. kInvalidArgument naming the problem.
  Status Validate() const;
  /// Index of an object id, or -1.
  int FindIndex(const std::string& id) const;
};

/// kCeres / kIpopt: that solver from the candidates (with restarts); kFast: the fast stage only
/// (our sequential linearization + dual coordinate ascent, then construction + the same polish;
/// no Ceres or Ipopt); kAuto: kFast first, the Ceres / Ipopt path when it finds nothing.
enum class SolverKind { kCeres, kIpopt, kAuto, kFast };
std::string SolverKindName(SolverKind kind);
/// "ceres", "ipopt", "auto", "fast"; kInvalidArgument otherwise.
Result<SolverKind> ParseSolverKind(const std::string& name);

/// Whether yaw is a variable of the refinement. kFixed: every object keeps its candidate yaw.
/// kAllowed: the yaw of every movable box with may_turn is a variable from the start (SE(2)).
/// kAuto: the fixed-yaw refinement first; the SE(2) one when that finds no layout (or, when
/// rotation_trigger_move_m is set, moves an object farther than it), the cheaper feasible answer
/// kept.
enum class RotationMode { kFixed, kAllowed, kAuto };
std::string RotationModeName(RotationMode mode);
/// "fixed", "allowed", "auto"; kInvalidArgument otherwise.
Result<RotationMode> ParseRotationMode(const std::string& name);

struct RefineOptions {
  SolverKind solver = SolverKind::kAuto;
  /// Whether objects may turn (see RotationMode).
  RotationMode rotation = RotationMode::kAuto;
  /// Solver of the SE(2) refinement: kCeres (penalty), kIpopt (hard constraints, exact first and
  /// second derivatives) or kAuto (Ceres, then Ipopt from Ceres's layout when that fails the
  /// exact check). kFast is refused.
  SolverKind rotation_solver = SolverKind::kAuto;
  /// Cost of turning, as metres of movement per radian: the turn term is candidate_weight *
  /// (turn_cost_m_per_rad * |yaw - candidate yaw|)^2. The proposed yaw carries intent (a knife
  /// along the plate's edge, a book's spine out), so with 0.1 a quarter turn costs as much as
  /// moving the object 16 cm: it is chosen over long moves, not over short ones.
  double turn_cost_m_per_rad = 0.1;
  /// kAuto: a fixed-yaw answer moving some object farther than this from its candidate (m) is
  /// also tried in SE(2). Off (infinity) by default: at 0.15 m (what a quarter turn costs, see
  /// above) it turned an object in 63 of 84 such problems and cut their mean move from 130-203 to
  /// 58-98 mm, but fired on 38 of 88 hard 40-object fixed-yaw problems and took their p90 time
  /// from 3.3 to 654 ms (docs/bench-solvers.md, Rotation). Set it where moving less is worth that.
  double rotation_trigger_move_m = std::numeric_limits<double>::infinity();
  /// SE(2) starts: the candidates at their yaws, then every turnable box a quarter turn on, then
  /// seeded mixes of 0, +-45 and 90 degree turns (the problem is nonconvex in the yaws).
  int rotation_starts = 4;
  /// Iteration cap of each inner solve (Ceres LM iterations / Ipopt iterations).
  int max_iterations = 200;
  /// Weight of the squared distance to the candidate position (1/m^2); the constraint penalties
  /// are scaled relative to it.
  double candidate_weight = 1.0;
  /// Largest violation (m) the exact check accepts as feasible.
  double feasibility_tolerance_m = 1e-6;
  /// The solvers aim at clearance + this, so the exact check passes with room to spare.
  double solve_margin_m = 1e-4;
  /// Outer rounds (re-choosing separating axes / raising penalties) per start.
  int max_outer_rounds = 12;
  /// Restarts from perturbed starts (auto) before declaring infeasible.
  int max_restarts = 6;
  /// Standard deviation of a restart's perturbation, metres.
  double restart_sigma_m = 0.05;
  uint64_t seed = 1;
  /// auto: try the fast stage (sequential linearization + dual coordinate ascent, no Ceres or
  /// Ipopt) first and use the Ceres / Ipopt path only when it finds no exactly feasible layout.
  bool fast_stage = true;
  /// Throws std::invalid_argument on a bad value.
  void Validate() const;
};

/// One violated requirement found by the exact check.
struct Violation {
  /// "overlap", "region", or the relation name ("left_of", "near", ...).
  std::string kind;
  std::string a;
  /// The other object (empty for region / unary relations).
  std::string b;
  /// How much the requirement is missed, metres (> tolerance).
  double amount_m = 0.0;
  std::string ToString() const;
};

struct RefineSummary {
  bool feasible = false;
  /// Largest violation found by the exact check, metres (0 when everything holds).
  double max_violation_m = 0.0;
  /// Inner iterations summed over all solves.
  int iterations = 0;
  int restarts = 0;
  double time_ms = 0.0;
  /// "fast", "construction+fast", "construction" (fast stage), "ceres", "ipopt", "ceres+ipopt"
  /// or "ceres+construction"; with turned objects "se2-ceres", "se2-ipopt" or "se2-ceres+ipopt".
  std::string solver_used;
  /// Largest |yaw - candidate yaw| of the answer, radians (0 at fixed yaw).
  double max_turn_rad = 0.0;
  /// Objects whose yaw the answer changes.
  int turned_objects = 0;
  /// "converged", "infeasible", "iteration_limit", ...
  std::string termination;
  std::string message;
  std::string BriefReport() const;
};

struct PlacementSolution {
  /// Same order as problem.objects (fixed objects keep current_pose).
  std::vector<Pose2> poses;
  RefineSummary summary;
};

/// Exact check of a layout (core footprint geometry): pairwise clearance, region containment and
/// every constraint. Violations larger than tolerance_m are returned, the largest first.
std::vector<Violation> CheckPlacement(const PlacementProblem& problem,
                                      const std::vector<Pose2>& poses, double tolerance_m = 1e-6);

/// Refines the candidates into a feasible layout. Errors: kInvalidArgument (malformed problem),
/// kInfeasible with the reason when no exactly feasible layout is found (never a colliding one).
Result<PlacementSolution> Refine(const PlacementProblem& problem,
                                 const RefineOptions& options = {});
/// Soft penalties (penetration depth incl. clearance, region, relations) + candidate term, Ceres.
Result<PlacementSolution> RefineWithCeres(const PlacementProblem& problem,
                                          const RefineOptions& options = {});
/// The same objective with non-overlap, region and relations as hard constraints, Ipopt.
Result<PlacementSolution> RefineWithIpopt(const PlacementProblem& problem,
                                          const RefineOptions& options = {});

// JSON (docs/solvers.md).
Json ToJson(const PlacementProblem& problem);
Result<PlacementProblem> PlacementProblemFromJson(const Json& json);
Json ToJson(const RefineSummary& summary);
Json ToJson(const PlacementSolution& solution, const PlacementProblem& problem);

/// Seeded generator of benchmark/test problems.
struct PlacementGeneratorOptions {
  int num_objects = 10;
  /// Fraction of the region covered by the footprints (ground-truth layout), e.g. 0.2 or 0.45.
  double coverage = 0.3;
  /// Candidate offset from the ground truth, metres, uniform in [min, max].
  double candidate_offset_min_m = 0.0;
  double candidate_offset_max_m = 0.05;
  /// Fraction of objects that are fixed obstacles.
  double fixed_fraction = 0.1;
  /// Number of relation constraints drawn from the ground-truth layout.
  int num_relations = 2;
  /// Probability that the problem is made infeasible by construction.
  double infeasible_probability = 0.0;
  double clearance_m = 0.01;
  void Validate() const;
};

struct GeneratedPlacementProblem {
  PlacementProblem problem;
  /// A layout that passes CheckPlacement (feasible problems only).
  std::vector<Pose2> ground_truth;
  bool feasible = true;
  /// How the problem was made infeasible ("area", "contradiction", "too_large", "near").
  std::string infeasible_kind;
};

GeneratedPlacementProblem GeneratePlacementProblem(const PlacementGeneratorOptions& options,
                                                   RandomGenerator& rng);

/// Kinds of problems that are feasible only when some object turns.
/// kTurned: a dense layout (grid cells, fixed obstacles) whose elongated boxes are proposed a
/// quarter turn off their ground-truth yaw; kShelf: a narrow region whose long object is proposed
/// across it; kDiagonal: a long thin object that fits the region only diagonally.
enum class RotationProblemKind { kTurned, kShelf, kDiagonal };
std::string RotationProblemKindName(RotationProblemKind kind);

/// A problem with a ground-truth layout (that passes CheckPlacement, some yaws changed from the
/// candidates') made to need a turn. Whether the fixed-yaw refinement fails on it is for the
/// caller to verify (GenerateRotationProblem does not solve).
GeneratedPlacementProblem GenerateRotationProblem(RotationProblemKind kind, int num_objects,
                                                  RandomGenerator& rng);

}  // namespace spatialcot::solvers
