// Planner "ompl": the exact grid path as a start solution shortened by OMPL's PathSimplifier, and
// the sampling planner (BIT* in the plane, RRT* for Reeds-Shepp), within one time budget.
#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <optional>

#include "path_internal.h"

namespace spatialcot::solvers::internal {
namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace {

// Collision checks per simplification pass: the budget is checked between passes, so a pass
// must stay short (a check costs microseconds on a 128 x 128 grid).
constexpr unsigned kPassSteps = 64;
// Passes in a row that shorten the path by less than kMinPassGain (relative) end the
// simplification: shortcutting samples random points, so one idle pass is not yet convergence.
constexpr int kMaxIdlePasses = 8;
constexpr double kMinPassGain = 1e-4;
// The shortest shortcut range, in cells: two ends around one corner of a one-cell corridor.
constexpr double kMinShortcutRangeCells = 2.0;

void ConfigureOmplOnce(uint64_t seed) {
  static std::once_flag once;
  std::call_once(once, [seed] {
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    // OMPL has one process-wide seed; it must be set before the first RNG is made.
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed == 0 ? 1 : seed));
  });
}

bool PointIsFree(const OccupancyGrid& grid, const Vector2& p, double radius) {
  return SegmentIsFree(grid, p, p, radius);
}

bool PolylineIsFree(const OccupancyGrid& grid, const std::vector<Vector2>& w, double radius) {
  for (size_t i = 1; i < w.size(); ++i) {
    if (!SegmentIsFree(grid, w[i - 1], w[i], radius)) return false;
  }
  return !w.empty();
}

ob::PlannerTerminationCondition Until(Clock::time_point t0, double end_s) {
  return ob::PlannerTerminationCondition([t0, end_s] { return SecondsSince(t0) >= end_s; });
}

// Straight motions in the plane are checked exactly against the blocked squares.
class SegmentMotionValidator : public ob::MotionValidator {
 public:
  SegmentMotionValidator(const ob::SpaceInformationPtr& si, const OccupancyGrid* grid,
                         double radius)
      : ob::MotionValidator(si), grid_(grid), radius_(radius) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const auto* a = s1->as<ob::RealVectorStateSpace::StateType>();
    const auto* b = s2->as<ob::RealVectorStateSpace::StateType>();
    const bool ok =
        SegmentIsFree(*grid_, {a->values[0], a->values[1]}, {b->values[0], b->values[1]}, radius_);
    if (ok)
      ++valid_;
    else
      ++invalid_;
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    // Bisection for the last valid point (used by some planners for approximate solutions).
    if (checkMotion(s1, s2)) return true;
    double lo = 0.0, hi = 1.0;
    ob::State* mid = si_->allocState();
    for (int i = 0; i < 20; ++i) {
      const double t = 0.5 * (lo + hi);
      si_->getStateSpace()->interpolate(s1, s2, t, mid);
      if (checkMotion(s1, mid))
        lo = t;
      else
        hi = t;
    }
    if (last_valid.first != nullptr)
      si_->getStateSpace()->interpolate(s1, s2, lo, last_valid.first);
    last_valid.second = lo;
    si_->freeState(mid);
    return false;
  }

 private:
  const OccupancyGrid* grid_;
  double radius_;
};

// PathSimplifier with its own seeded random source (OMPL's default draws from the process-wide
// seed sequence, so a result would depend on the calls made before).
class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, uint64_t seed) : og::PathSimplifier(si) {
    rng_.setLocalSeed(static_cast<std::uint_fast32_t>(seed == 0 ? 1 : seed));
  }
};

// Reeds-Shepp: draws a share of the positions uniformly in the corridor of the grid path (its
// cells and their free neighbours), the rest, and every heading, as OMPL's default sampler does:
// uniform samples almost never land in a passage one or two cells wide.
class CorridorSampler : public ob::StateSampler {
 public:
  CorridorSampler(const ob::StateSpace* space, std::shared_ptr<const std::vector<Vector2>> lo_m,
                  double resolution_m, double share, uint64_t seed)
      : ob::StateSampler(space),
        base_(space->allocDefaultStateSampler()),
        lo_m_(std::move(lo_m)),
        res_(resolution_m),
        share_(share) {
    rng_.setLocalSeed(static_cast<std::uint_fast32_t>(seed == 0 ? 1 : seed));
  }
  void sampleUniform(ob::State* state) override {
    base_->sampleUniform(state);
    if (lo_m_->empty() || rng_.uniform01() >= share_) return;
    const Vector2& lo = (*lo_m_)[static_cast<size_t>(rng_.uniformInt(0, lo_m_->size() - 1))];
    state->as<ob::SE2StateSpace::StateType>()->setXY(lo.x() + res_ * rng_.uniform01(),
                                                     lo.y() + res_ * rng_.uniform01());
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    base_->sampleUniformNear(state, near, distance);
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double sigma) override {
    base_->sampleGaussian(state, mean, sigma);
  }

 private:
  ob::StateSamplerPtr base_;
  std::shared_ptr<const std::vector<Vector2>> lo_m_;
  double res_;
  double share_;
};

// Corners of the cells within corridor_radius_cells (Chebyshev) of the grid path's cells that are
// free on the grid inflated by the robot radius.
std::shared_ptr<const std::vector<Vector2>> CorridorCells(const OccupancyGrid& grid,
                                                          const std::vector<Vector2>& grid_path,
                                                          const PathOptions& options) {
  const OccupancyGrid inflated = grid.Inflated(options.robot_radius_m);
  std::vector<uint8_t> in(inflated.occupied.size(), 0);
  auto out = std::make_shared<std::vector<Vector2>>();
  const int k = options.corridor_radius_cells;
  for (const Vector2& p : grid_path) {
    const GridCell c = grid.CellAt(p);
    for (int dr = -k; dr <= k; ++dr) {
      for (int dc = -k; dc <= k; ++dc) {
        const GridCell n{c.col + dc, c.row + dr};
        if (inflated.IsBlocked(n)) continue;
        const size_t idx = static_cast<size_t>(n.row) * grid.width + n.col;
        if (in[idx] != 0) continue;
        in[idx] = 1;
        out->push_back(grid.CellCenter(n) - Vector2::Constant(0.5 * grid.resolution_m));
      }
    }
  }
  return out;
}

ob::SpaceInformationPtr MakeSpaceInformation(const OccupancyGrid& grid,
                                             const std::vector<Vector2>& grid_path,
                                             const PathOptions& options) {
  const Vector2 lo = grid.origin_m;
  const Vector2 hi = lo + grid.resolution_m * Vector2(grid.width, grid.height);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, lo.x());
  bounds.setLow(1, lo.y());
  bounds.setHigh(0, hi.x());
  bounds.setHigh(1, hi.y());
  ob::StateSpacePtr space;
  if (options.reeds_shepp) {
    auto rs = std::make_shared<ob::ReedsSheppStateSpace>(options.turning_radius_m);
    rs->setBounds(bounds);
    if (options.corridor_sample_fraction > 0.0) {
      auto cells = CorridorCells(grid, grid_path, options);
      const double res = grid.resolution_m, share = options.corridor_sample_fraction;
      const uint64_t seed = options.seed;
      rs->setStateSamplerAllocator([cells, res, share, seed](const ob::StateSpace* sp) {
        return std::make_shared<CorridorSampler>(sp, cells, res, share, seed);
      });
    }
    space = rs;
  } else {
    auto rv = std::make_shared<ob::RealVectorStateSpace>(2);
    rv->setBounds(bounds);
    space = rv;
  }
  auto si = std::make_shared<ob::SpaceInformation>(space);
  const OccupancyGrid* grid_ptr = &grid;
  const double radius = options.robot_radius_m;
  if (options.reeds_shepp) {
    si->setStateValidityChecker([grid_ptr, radius](const ob::State* st) {
      const auto* s = st->as<ob::SE2StateSpace::StateType>();
      return PointIsFree(*grid_ptr, {s->getX(), s->getY()}, radius);
    });
    si->setStateValidityCheckingResolution(
        std::min(1.0, options.check_resolution_m / space->getMaximumExtent()));
  } else {
    si->setStateValidityChecker([grid_ptr, radius](const ob::State* st) {
      const auto* s = st->as<ob::RealVectorStateSpace::StateType>();
      return PointIsFree(*grid_ptr, {s->values[0], s->values[1]}, radius);
    });
    si->setMotionValidator(std::make_shared<SegmentMotionValidator>(si, grid_ptr, radius));
  }
  si->setup();
  return si;
}

og::PathGeometric ToOmplPath(const ob::SpaceInformationPtr& si, const std::vector<Vector2>& w) {
  og::PathGeometric path(si);
  ob::State* st = si->allocState();
  for (const Vector2& p : w) {
    auto* q = st->as<ob::RealVectorStateSpace::StateType>();
    q->values[0] = p.x();
    q->values[1] = p.y();
    path.append(st);  // copies
  }
  si->freeState(st);
  return path;
}

std::vector<Vector2> FromOmplPath(const og::PathGeometric& path, bool reeds_shepp) {
  std::vector<Vector2> w;
  for (std::size_t i = 0; i < path.getStateCount(); ++i) {
    const ob::State* st = path.getState(i);
    if (reeds_shepp) {
      const auto* q = st->as<ob::SE2StateSpace::StateType>();
      w.emplace_back(q->getX(), q->getY());
    } else {
      const auto* q = st->as<ob::RealVectorStateSpace::StateType>();
      w.emplace_back(q->values[0], q->values[1]);
    }
  }
  return w;
}

// The same polyline without the interior vertices of straight runs (a grid path has one per
// cell), so that the simplifier's passes work on its corners.
std::vector<Vector2> DropCollinearVertices(const std::vector<Vector2>& w) {
  if (w.size() < 3) return w;
  std::vector<Vector2> out{w.front()};
  for (size_t i = 1; i + 1 < w.size(); ++i) {
    const Vector2 a = w[i] - out.back(), b = w[i + 1] - w[i];
    const double cross = a.x() * b.y() - a.y() * b.x();
    if (std::abs(cross) > 1e-12 * std::max(1.0, a.norm() * b.norm()) || a.dot(b) < 0.0) {
      out.push_back(w[i]);
    }
  }
  out.push_back(w.back());
  return out;
}

// Shortens a plane path with OMPL's PathSimplifier in bounded passes until kMaxIdlePasses
// passes in a row gain nothing or `ptc` fires (checked between the calls of a pass). A pass
// reduces vertices and shortcuts between random points on the path at ranges from half the path
// down to kMinShortcutRangeCells: OMPL draws a shortcut's two ends within a share of the path
// length of each other, and along a maze corridor only ends a few cells apart see each other.
void Tighten(og::PathGeometric& path, og::PathSimplifier& simplifier, double resolution_m,
             const ob::PlannerTerminationCondition& ptc) {
  const double min_range = kMinShortcutRangeCells * resolution_m;
  double length = path.length();
  // The longest range tried in a pass: twice the longest that shortened the path in the last one
  // (in a maze the long ranges fail every time and cost the most collision checks).
  double top_range = 0.5 * length;
  int idle = 0;
  while (idle < kMaxIdlePasses && !ptc && path.getStateCount() > 2) {
    const double n = static_cast<double>(path.getStateCount());
    simplifier.reduceVertices(path, kPassSteps, kPassSteps, 0.33);
    if (ptc) break;
    simplifier.reduceVertices(path, kPassSteps, kPassSteps, std::min(1.0, 4.0 / n));
    double best_range = 0.0;
    for (double range = top_range; range >= min_range && !ptc; range *= 0.5) {
      const double total = path.length();
      // Snap to a vertex only within a thousandth of a cell.
      if (simplifier.shortcutPath(path, kPassSteps, kPassSteps, std::min(1.0, range / total),
                                  1e-3 * resolution_m / total)) {
        best_range = std::max(best_range, range);
      }
    }
    top_range = std::clamp(2.0 * best_range, min_range, 0.5 * path.length());
    const double now = path.length();
    idle = now < length * (1.0 - kMinPassGain) ? 0 : idle + 1;
    length = now;
  }
}

struct Candidate {
  std::vector<Vector2> waypoints;
  double length_m = 0.0;
  PathMethod method = PathMethod::kNone;
};

struct SamplerOutcome {
  std::optional<Candidate> exact;
  std::optional<Candidate> approximate;
  std::string summary;
};

std::shared_ptr<ob::ProblemDefinition> MakeProblem(const ob::SpaceInformationPtr& si,
                                                   const OccupancyGrid& grid, const Vector2& start,
                                                   const Vector2& goal,
                                                   const PathOptions& options) {
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  const ob::StateSpacePtr& space = si->getStateSpace();
  ob::ScopedState<> s(space), g(space);
  if (options.reeds_shepp) {
    auto* ss = s->as<ob::SE2StateSpace::StateType>();
    ss->setXY(start.x(), start.y());
    ss->setYaw(std::atan2(goal.y() - start.y(), goal.x() - start.x()));
    pdef->addStartState(s);
    // Heading free at the goal: 16 goal states the planner can sample and connect to exactly.
    auto goals = std::make_shared<ob::GoalStates>(si);
    for (int k = 0; k < 16; ++k) {
      ob::ScopedState<> gk(space);
      auto* gs = gk->as<ob::SE2StateSpace::StateType>();
      gs->setXY(goal.x(), goal.y());
      gs->setYaw(-M_PI + k * M_PI / 8);
      goals->addState(gk);
    }
    goals->setThreshold(0.5 * grid.resolution_m);
    pdef->setGoal(goals);
  } else {
    s[0] = start.x();
    s[1] = start.y();
    g[0] = goal.x();
    g[1] = goal.y();
    pdef->setStartAndGoalStates(s, g);
  }
  return pdef;
}

// Runs the sampling planner until `sampling_end_s`, then simplifies its path until the deadline.
SamplerOutcome RunSampler(const ob::SpaceInformationPtr& si, const OccupancyGrid& grid,
                          const Vector2& start, const Vector2& goal, double grid_length_m,
                          const PathOptions& options, Clock::time_point t0,
                          const PathBudget& budget, PathResult& timing) {
  SamplerOutcome out;
  auto pdef = MakeProblem(si, grid, start, goal, options);
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  // Stop as soon as the path is no longer than the grid shortest path (times the factor): a
  // straight-line-shortcut path in the plane is never longer than that.
  objective->setCostThreshold(
      ob::Cost(options.cost_threshold_factor * grid_length_m * (options.reeds_shepp ? 1.5 : 1.0)));
  pdef->setOptimizationObjective(objective);
  ob::PlannerPtr planner;
  if (options.reeds_shepp) {
    planner = std::make_shared<og::RRTstar>(si);
  } else {
    planner = std::make_shared<og::BITstar>(si);
  }
  planner->setProblemDefinition(pdef);
  planner->setup();
  const double s0 = SecondsSince(t0);
  const ob::PlannerStatus status = planner->solve(Until(t0, budget.sampling_end_s));
  const double s1 = SecondsSince(t0);
  timing.sampling_ms += 1e3 * (s1 - s0);
  out.summary = std::string(planner->getName()) + ": " + status.asString();
  if (status != ob::PlannerStatus::EXACT_SOLUTION &&
      status != ob::PlannerStatus::APPROXIMATE_SOLUTION) {
    return out;
  }
  auto path = pdef->getSolutionPath()->as<og::PathGeometric>();
  SeededSimplifier simplifier(si, options.seed);
  const ob::PlannerTerminationCondition until_deadline = Until(t0, budget.deadline_s);
  if (!options.reeds_shepp) {
    Tighten(*path, simplifier, grid.resolution_m, until_deadline);
  } else {
    simplifier.simplify(*path, until_deadline, /*atLeastOnce=*/false);
    path->interpolate();
  }
  timing.simplify_ms += 1e3 * (SecondsSince(t0) - s1);
  Candidate c;
  c.waypoints = FromOmplPath(*path, options.reeds_shepp);
  c.length_m = options.reeds_shepp ? path->length() : PolylineLength(c.waypoints);
  c.method = PathMethod::kSampling;
  // Independent verification of the final path (straight segments in the plane).
  if (!options.reeds_shepp && !PolylineIsFree(grid, c.waypoints, options.robot_radius_m)) {
    out.summary += "; internal: its simplified path failed the segment check, dropped";
    return out;
  }
  if (status == ob::PlannerStatus::EXACT_SOLUTION) {
    out.exact = std::move(c);
  } else {
    out.approximate = std::move(c);
  }
  return out;
}

// The grid path shortened by the simplifier until the deadline (the raw grid path when there is
// no time or the simplified one fails the independent check; none if the grid path itself fails
// it, which the inflation's margin rules out).
std::optional<Candidate> SimplifySeed(const ob::SpaceInformationPtr& si, const OccupancyGrid& grid,
                                      const std::vector<Vector2>& grid_path,
                                      const PathOptions& options, Clock::time_point t0,
                                      const PathBudget& budget, PathResult& timing) {
  Candidate raw{grid_path, PolylineLength(grid_path), PathMethod::kSeededGridPath};
  if (!PolylineIsFree(grid, grid_path, options.robot_radius_m)) return std::nullopt;
  const double s0 = SecondsSince(t0);
  og::PathGeometric path = ToOmplPath(si, DropCollinearVertices(grid_path));
  SeededSimplifier simplifier(si, options.seed);
  Tighten(path, simplifier, grid.resolution_m, Until(t0, budget.deadline_s));
  timing.simplify_ms += 1e3 * (SecondsSince(t0) - s0);
  Candidate c{FromOmplPath(path, false), 0.0, PathMethod::kSeededGridPath};
  c.length_m = PolylineLength(c.waypoints);
  if (c.length_m > raw.length_m || !PolylineIsFree(grid, c.waypoints, options.robot_radius_m)) {
    return raw;
  }
  return c;
}

}  // namespace

double PolylineLength(const std::vector<Vector2>& w) {
  double len = 0.0;
  for (size_t i = 1; i < w.size(); ++i) len += (w[i] - w[i - 1]).norm();
  return len;
}

PathBudget SplitPathBudget(const PathOptions& options, bool has_seed, double now_s) {
  PathBudget b;
  b.deadline_s = options.time_limit_s;
  const double latest = options.time_limit_s * (1.0 - options.simplify_time_fraction);
  b.sampling_end_s =
      has_seed ? std::min(now_s + options.sampling_time_fraction * options.time_limit_s, latest)
               : latest;
  b.sampling_end_s = std::max(b.sampling_end_s, std::min(now_s, b.deadline_s));
  return b;
}

PathResult PlanOmpl(const OccupancyGrid& grid, const Vector2& start, const Vector2& goal,
                    const std::vector<Vector2>& grid_path, double grid_length_m,
                    const PathOptions& options, Clock::time_point t0) {
  ConfigureOmplOnce(options.seed);
  PathResult result;
  result.grid_length_m = grid_length_m;
  const ob::SpaceInformationPtr si = MakeSpaceInformation(grid, grid_path, options);
  const bool seeded = options.seed_with_grid_path && !options.reeds_shepp;
  std::optional<Candidate> seed;
  if (seeded) {
    seed =
        SimplifySeed(si, grid, grid_path, options, t0, SplitPathBudget(options, true, 0.0), result);
  }
  const PathBudget budget = SplitPathBudget(options, seeded, SecondsSince(t0));
  SamplerOutcome sampled;
  if (budget.sampling_end_s > SecondsSince(t0)) {
    sampled = RunSampler(si, grid, start, goal, grid_length_m, options, t0, budget, result);
  } else {
    sampled.summary = "no time left for the sampling planner";
  }
  std::optional<Candidate> best = seed;
  if (sampled.exact && (!best || sampled.exact->length_m < best->length_m)) best = sampled.exact;
  if (best) {
    result.status = PathStatus::kExactSolution;
  } else if (sampled.approximate) {
    best = sampled.approximate;
    result.status = PathStatus::kApproximate;
  } else {
    result.status = PathStatus::kTimeout;
    result.message = "OMPL found no path within " + std::to_string(options.time_limit_s) + " s (" +
                     sampled.summary + ")";
    return result;
  }
  result.waypoints = std::move(best->waypoints);
  result.length_m = best->length_m;
  result.method = best->method;
  result.message = PathMethodName(result.method) + " path; " + sampled.summary +
                   (seed ? "; seeded path " + std::to_string(seed->length_m) : "") +
                   "; grid distance " + std::to_string(grid_length_m);
  return result;
}

}  // namespace spatialcot::solvers::internal
