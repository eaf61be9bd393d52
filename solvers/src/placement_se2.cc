// Placements in SE(2): the refinement with yaw as a variable (RefineOptions::rotation), from
// several yaw starts, through Ceres and / or Ipopt (placement_se2_solvers.cc); the exact check
// (CheckPlacement) stays the judge, and kAuto keeps the fixed-yaw answer unless turning is needed
// or cheaper.
#include "placement_se2.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

namespace spatialcot::solvers {

std::string RotationModeName(RotationMode mode) {
  switch (mode) {
    case RotationMode::kFixed:
      return "fixed";
    case RotationMode::kAllowed:
      return "allowed";
    case RotationMode::kAuto:
      return "auto";
  }
  return "?";
}

Result<RotationMode> ParseRotationMode(const std::string& name) {
  for (RotationMode m : {RotationMode::kFixed, RotationMode::kAllowed, RotationMode::kAuto}) {
    if (RotationModeName(m) == name) return m;
  }
  return InvalidArgumentError("unknown rotation mode '" + name +
                              "' (expected fixed, allowed or auto)");
}

namespace internal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// rotation_solver kAuto: Ipopt polishes a Ceres layout only when its worst requirement is missed
// by at most this much (m); see RunSe2.
constexpr double kIpoptPolishViolationM = 0.01;

double NowMs() {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

double WrapPi(double a) {
  a = std::remainder(a, 2 * M_PI);
  return a <= -M_PI ? a + 2 * M_PI : a;
}

// The objective of both refinements at a layout (turns measured from the candidate yaw).
double LayoutCost(const PlacementProblem& problem, const std::vector<Pose2>& poses,
                  const RefineOptions& options) {
  const double wt = options.turn_cost_m_per_rad * options.turn_cost_m_per_rad;
  double f = 0.0;
  for (size_t k = 0; k < problem.objects.size(); ++k) {
    const PlacementObject& o = problem.objects[k];
    if (!o.movable) continue;
    const double dt = WrapPi(poses[k].yaw_rad - o.candidate_pose.yaw_rad);
    f += (poses[k].p() - o.candidate_pose.p()).squaredNorm() + wt * dt * dt;
  }
  return options.candidate_weight * f;
}

double MaxMove(const PlacementProblem& problem, const std::vector<Pose2>& poses) {
  double m = 0.0;
  for (size_t k = 0; k < problem.objects.size(); ++k) {
    if (problem.objects[k].movable) {
      m = std::max(m, (poses[k].p() - problem.objects[k].candidate_pose.p()).norm());
    }
  }
  return m;
}

bool AnyTurnable(const PlacementProblem& problem) {
  return std::any_of(problem.objects.begin(), problem.objects.end(), [](const PlacementObject& o) {
    return o.movable && o.may_turn && o.footprint.shape != ShapeType::kCylinder;
  });
}

// Whether a p x q rectangle fits in an a x b one at some yaw (Carver's condition for a
// rectangle in a rectangle; checked against a scan of 200,001 angles on 300 random cases).
bool RectangleFitsAtSomeYaw(double p, double q, double a, double b) {
  if (p < q) std::swap(p, q);
  if (a < b) std::swap(a, b);
  if (p <= a && q <= b) return true;
  if (q > b) return false;
  const double d2 = p * p + q * q;
  if (d2 <= a * a) return true;
  return b >= (2 * p * q * a + (p * p - q * q) * std::sqrt(d2 - a * a)) / d2;
}

// An object that fits the region's bounding box at no yaw it may take: no turn helps. Empty
// when every object may fit.
std::string FitsNowhere(const PlacementProblem& problem) {
  const auto [lo, hi] = PolygonBounds(problem.region);
  const Vector2 box = hi - lo;
  for (const PlacementObject& o : problem.objects) {
    if (!o.movable || o.footprint.shape == ShapeType::kCylinder) continue;
    const Vector2 s = o.footprint.size_m;
    const bool fits = o.may_turn
                          ? RectangleFitsAtSomeYaw(s.x(), s.y(), box.x(), box.y())
                          : (2 * FootprintHalfExtents(o.footprint, o.candidate_pose).array() <=
                             box.array() + 1e-12)
                                .all();
    if (!fits) {
      std::ostringstream os;
      os << "object '" << o.id << "' (" << s.x() << " x " << s.y()
         << " m) fits the region's bounding box (" << box.x() << " x " << box.y() << " m) at no "
         << (o.may_turn ? "yaw" : "yaw it may take");
      return os.str();
    }
  }
  return "";
}

struct Se2Attempt {
  bool found = false;
  std::vector<Pose2> poses;
  int iterations = 0;
  int start = 0;
  std::string solver, termination;
  double best_violation = kInf;
  std::string worst;
};

// The layout at X (at the candidates when `candidates`).
std::vector<Pose2> PosesAt(const Se2Model& model, const PlacementProblem& problem,
                           const std::vector<double>& X, bool candidates = false) {
  std::vector<Pose2> poses(problem.objects.size());
  for (size_t k = 0; k < poses.size(); ++k) {
    if (!problem.objects[k].movable) {
      poses[k] = problem.objects[k].current_pose;
      continue;
    }
    if (candidates) {
      poses[k] = problem.objects[k].candidate_pose;
      continue;
    }
    poses[k] = model.PoseAt(static_cast<int>(k), X.data());
    if (model.objs[k].iyaw >= 0) poses[k].yaw_rad = WrapPi(poses[k].yaw_rad);
  }
  return poses;
}

// The SE(2) refinement from rotation_starts yaw starts; the first exactly feasible layout wins.
Se2Attempt RunSe2(const Se2Model& model, const PlacementProblem& problem,
                  const RefineOptions& options, SolverKind solver) {
  Se2Attempt out;
  RandomGenerator rng(options.seed);
  const double offsets[] = {0.0, M_PI / 4, -M_PI / 4, M_PI / 2};
  auto judge = [&](const std::vector<double>& X, const std::string& name, const Se2Stats& st,
                   int start) {
    std::string worst;
    const std::vector<Pose2> poses = PosesAt(model, problem, X);
    const double v = MaxViolation(problem, poses, options.feasibility_tolerance_m, &worst);
    if (v < out.best_violation) out.best_violation = v, out.worst = worst;
    if (v > 0.0) return false;
    out.found = true;
    out.poses = poses;
    out.solver = name;
    out.termination = st.termination;
    out.start = start;
    return true;
  };
  // The turnable boxes in trouble at the candidates (an overlap or the region): the turned starts
  // turn those (all turnable boxes when none is).
  std::vector<char> involved(model.objs.size(), 0);
  bool any_involved = false;
  for (const Violation& v : CheckPlacement(problem, PosesAt(model, problem, {}, true))) {
    for (const std::string& id : {v.a, v.b}) {
      const int k = problem.FindIndex(id);
      if (k >= 0 && model.objs[k].iyaw >= 0) involved[k] = 1, any_involved = true;
    }
  }
  for (int start = 0; start < options.rotation_starts; ++start) {
    std::vector<double> X(model.num_object_vars);
    for (const Se2Object& o : model.objs) {
      if (o.ix < 0) continue;
      X[o.ix] = o.candidate_p.x();
      X[o.ix + 1] = o.candidate_p.y();
      if (start >= 2) {
        const double sigma = options.restart_sigma_m * (start - 1);
        X[o.ix] += rng.Normal(0, sigma);
        X[o.ix + 1] += rng.Normal(0, sigma);
      }
      if (o.iyaw < 0) continue;
      const bool turn = !any_involved || involved[&o - model.objs.data()];
      double off = start == 1 && turn ? M_PI / 2 : 0.0;
      if (start >= 2 && turn) off = offsets[rng.UniformInt(0, 3)];
      X[o.iyaw] = o.candidate_yaw_rad + off;
    }
    std::vector<std::pair<int, int>> pairs;
    Se2Stats st;
    if (solver == SolverKind::kIpopt) {
      X = SolveSe2Ipopt(model, X, &pairs, options, &st);
      out.iterations += st.iterations;
      if (judge(X, "se2-ipopt", st, start)) return out;
      continue;
    }
    X = SolveSe2Ceres(model, X, &pairs, options, &st);
    out.iterations += st.iterations;
    if (judge(X, "se2-ceres", st, start)) return out;
    if (solver == SolverKind::kCeres) continue;
    // Ipopt from a layout Ceres left far from feasible spends its iteration cap (seconds at 40
    // objects) and rarely lands; from a nearly feasible one it converges in a few iterations.
    std::vector<std::pair<int, int>> all = model.NearbyPairs(X.data(), 0.0);
    if (Se2WorstRow(model, X, all) > kIpoptPolishViolationM) continue;
    Se2Stats ist;
    X = SolveSe2Ipopt(model, X, &pairs, options, &ist);
    out.iterations += ist.iterations;
    if (judge(X, "se2-ceres+ipopt", ist, start)) return out;
  }
  return out;
}

PlacementSolution Se2Solution(const PlacementProblem& problem, const Se2Attempt& a) {
  PlacementSolution sol;
  sol.poses = a.poses;
  RefineSummary& s = sol.summary;
  s.feasible = true;
  s.iterations = a.iterations;
  s.restarts = a.start;
  s.solver_used = a.solver;
  s.termination = a.termination;
  s.message = "exact check passed";
  for (size_t k = 0; k < problem.objects.size(); ++k) {
    if (!problem.objects[k].movable) continue;
    const double dt =
        std::abs(WrapPi(a.poses[k].yaw_rad - problem.objects[k].candidate_pose.yaw_rad));
    s.max_turn_rad = std::max(s.max_turn_rad, dt);
    if (dt > 1e-6) ++s.turned_objects;
  }
  return sol;
}

SolverKind Se2Solver(const RefineOptions& options, SolverKind kind) {
  if (kind == SolverKind::kCeres || kind == SolverKind::kIpopt) return kind;
  return options.rotation_solver;
}

}  // namespace

Result<PlacementSolution> RefineWithRotation(const PlacementProblem& problem,
                                             const RefineOptions& options, SolverKind kind) {
  options.Validate();
  // kFast is the fast stage alone (no Ceres or Ipopt): at the candidates' yaws.
  if (options.rotation == RotationMode::kFixed || kind == SolverKind::kFast ||
      !AnyTurnable(problem)) {
    return RefineFixedYaw(problem, options, kind);
  }
  const double t0 = NowMs();
  std::optional<Result<PlacementSolution>> fixed;
  if (options.rotation == RotationMode::kAuto) {
    fixed = RefineFixedYaw(problem, options, kind);
    if (fixed->ok() && MaxMove(problem, (*fixed)->poses) <= options.rotation_trigger_move_m) {
      return *fixed;
    }
    if (!fixed->ok() && fixed->status().code() != StatusCode::kInfeasible) return *fixed;
  }
  std::string invariant = RotationInvariantInfeasibility(problem);
  if (invariant.empty()) invariant = FitsNowhere(problem);
  Result<Se2Model> model = invariant.empty() ? BuildSe2Model(problem, options)
                                             : Result<Se2Model>(InfeasibleError(invariant));
  Se2Attempt attempt;
  std::string why_not;
  if (model.ok()) {
    attempt = RunSe2(*model, problem, options, Se2Solver(options, kind));
  } else {
    why_not = model.status().message();
  }
  if (!fixed && !attempt.found) {
    // kAllowed: the fixed-yaw pipeline (its construction) when no start found a layout.
    fixed = RefineFixedYaw(problem, options, kind);
  }
  if (attempt.found) {
    PlacementSolution sol = Se2Solution(problem, attempt);
    if (fixed && fixed->ok()) {
      sol.summary.iterations += (*fixed)->summary.iterations;
      if (LayoutCost(problem, (*fixed)->poses, options) <=
          LayoutCost(problem, sol.poses, options)) {
        PlacementSolution kept = **fixed;
        kept.summary.time_ms = NowMs() - t0;
        kept.summary.message += "; turning tried, not cheaper";
        return kept;
      }
    }
    sol.summary.time_ms = NowMs() - t0;
    return sol;
  }
  std::ostringstream note;
  if (!why_not.empty()) {
    note << "rotation not tried: " << why_not;
  } else {
    note << "turning (" << options.rotation_starts << " yaw starts, "
         << SolverKindName(Se2Solver(options, kind)) << ") found no layout either";
    if (std::isfinite(attempt.best_violation)) {
      note << ": largest violation " << attempt.best_violation << " m: " << attempt.worst;
    }
  }
  if (fixed->ok()) {
    PlacementSolution kept = **fixed;
    kept.summary.iterations += attempt.iterations;
    kept.summary.time_ms = NowMs() - t0;
    kept.summary.message += "; " + note.str();
    return kept;
  }
  return Status(fixed->status().code(), fixed->status().message() + "; " + note.str());
}

}  // namespace internal
}  // namespace spatialcot::solvers
