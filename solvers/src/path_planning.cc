#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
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

#include <chrono>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include "spatialcot/solvers/navigation.h"

namespace spatialcot::solvers {
namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double Now() {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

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

double PathLength(const std::vector<Vector2>& w) {
  double len = 0.0;
  for (size_t i = 1; i < w.size(); ++i) len += (w[i] - w[i - 1]).norm();
  return len;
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

PathResult GridPath(const OccupancyGrid& grid, const GridDistanceField& field, const Vector2& start,
                    const Vector2& goal) {
  PathResult r;
  const std::vector<GridCell> cells = field.PathToSource(grid.CellAt(start));
  r.waypoints.push_back(start);
  for (size_t i = 1; i + 1 < cells.size(); ++i) r.waypoints.push_back(grid.CellCenter(cells[i]));
  r.waypoints.push_back(goal);
  r.length_m = field.Distance(grid.CellAt(start));
  r.status = PathStatus::kExactSolution;
  r.message = "grid shortest path (" + std::to_string(cells.size()) + " cells)";
  return r;
}

}  // namespace

std::string PathStatusName(PathStatus status) {
  switch (status) {
    case PathStatus::kExactSolution:
      return "exact";
    case PathStatus::kApproximate:
      return "approximate";
    case PathStatus::kUnreachable:
      return "unreachable";
    case PathStatus::kTimeout:
      return "timeout";
    case PathStatus::kInvalidStart:
      return "invalid_start";
    case PathStatus::kInvalidGoal:
      return "invalid_goal";
  }
  return "unknown";
}

void PathOptions::Validate() const {
  if (planner != "ompl" && planner != "grid") {
    throw std::invalid_argument("PathOptions: planner must be 'ompl' or 'grid', got '" + planner +
                                "'");
  }
  if (!(robot_radius_m >= 0.0) || !std::isfinite(robot_radius_m)) {
    throw std::invalid_argument("PathOptions: robot_radius_m must be finite and >= 0");
  }
  if (reeds_shepp && !(turning_radius_m > 0.0)) {
    throw std::invalid_argument("PathOptions: turning_radius_m must be > 0");
  }
  if (!(time_limit_s > 0.0)) throw std::invalid_argument("PathOptions: time_limit_s must be > 0");
  if (!(cost_threshold_factor >= 1.0) || !std::isfinite(cost_threshold_factor)) {
    throw std::invalid_argument("PathOptions: cost_threshold_factor must be finite and >= 1");
  }
  if (!(check_resolution_m > 0.0))
    throw std::invalid_argument("PathOptions: check_resolution_m must be > 0");
  if (reeds_shepp && planner == "grid") {
    throw std::invalid_argument("PathOptions: reeds_shepp needs planner 'ompl'");
  }
}

PathResult PlanPath(const OccupancyGrid& grid, const Vector2& start, const Vector2& goal,
                    const PathOptions& options) {
  options.Validate();
  const Status gs = grid.Validate();
  if (!gs.ok()) throw std::invalid_argument("PlanPath: " + gs.message());
  const double t0 = Now();
  PathResult result;
  auto finish = [&](PathResult r) {
    r.time_ms = Now() - t0;
    return r;
  };
  const double radius = options.robot_radius_m;
  if (!PointIsFree(grid, start, radius)) {
    result.status = PathStatus::kInvalidStart;
    result.message = "start is in collision (blocked cell or within the robot radius of one)";
    return finish(result);
  }
  if (!PointIsFree(grid, goal, radius)) {
    result.status = PathStatus::kInvalidGoal;
    result.message = "goal is in collision (blocked cell or within the robot radius of one)";
    return finish(result);
  }
  // Reachability on the grid inflated by the radius (a conservative test for radius > 0: a
  // disconnected inflated grid can still be connected in the continuous plane only through gaps
  // narrower than a cell, which the planner would not find reliably either).
  const OccupancyGrid inflated = grid.Inflated(radius);
  const GridCell gc = grid.CellAt(goal), sc = grid.CellAt(start);
  const GridDistanceField field(inflated, {gc});
  if (!field.Reachable(sc)) {
    result.status = PathStatus::kUnreachable;
    result.message = "goal not reachable from start on the 8-connected grid (robot radius " +
                     std::to_string(radius) + " m)";
    return finish(result);
  }
  if (options.planner == "grid") return finish(GridPath(inflated, field, start, goal));

  ConfigureOmplOnce(options.seed);
  const double grid_length = field.Distance(sc) + (start - grid.CellCenter(sc)).norm() +
                             (goal - grid.CellCenter(gc)).norm();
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
    space = rs;
  } else {
    auto rv = std::make_shared<ob::RealVectorStateSpace>(2);
    rv->setBounds(bounds);
    space = rv;
  }
  auto si = std::make_shared<ob::SpaceInformation>(space);
  const OccupancyGrid* grid_ptr = &grid;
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

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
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
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  // Stop as soon as the path is no longer than the grid shortest path (times the factor): a
  // straight-line-shortcut path in the plane is never longer than that.
  objective->setCostThreshold(
      ob::Cost(options.cost_threshold_factor * grid_length * (options.reeds_shepp ? 1.5 : 1.0)));
  pdef->setOptimizationObjective(objective);

  ob::PlannerPtr planner;
  if (options.reeds_shepp) {
    planner = std::make_shared<og::RRTstar>(si);
  } else {
    planner = std::make_shared<og::BITstar>(si);
  }
  planner->setProblemDefinition(pdef);
  planner->setup();
  const ob::PlannerStatus status = planner->solve(options.time_limit_s);
  if (status != ob::PlannerStatus::EXACT_SOLUTION &&
      status != ob::PlannerStatus::APPROXIMATE_SOLUTION) {
    result.status = PathStatus::kTimeout;
    result.message = "OMPL found no path within " + std::to_string(options.time_limit_s) + " s (" +
                     status.asString() + ")";
    return finish(result);
  }
  auto path = pdef->getSolutionPath()->as<og::PathGeometric>();
  og::PathSimplifier simplifier(si);
  if (!options.reeds_shepp) {
    // Shortcutting pulls the path taut (towards the any-angle shortest path).
    simplifier.simplifyMax(*path);
    simplifier.shortcutPath(*path, 0, 0, 0.5, 0.005);
    simplifier.reduceVertices(*path);
  } else {
    simplifier.simplify(*path, 0.2);
    path->interpolate();
  }
  for (std::size_t i = 0; i < path->getStateCount(); ++i) {
    const ob::State* st = path->getState(i);
    if (options.reeds_shepp) {
      const auto* q = st->as<ob::SE2StateSpace::StateType>();
      result.waypoints.emplace_back(q->getX(), q->getY());
    } else {
      const auto* q = st->as<ob::RealVectorStateSpace::StateType>();
      result.waypoints.emplace_back(q->values[0], q->values[1]);
    }
  }
  result.length_m = options.reeds_shepp ? path->length() : PathLength(result.waypoints);
  // Independent verification of the final path (straight segments in the plane).
  if (!options.reeds_shepp) {
    for (size_t i = 1; i < result.waypoints.size(); ++i) {
      if (!SegmentIsFree(grid, result.waypoints[i - 1], result.waypoints[i], radius)) {
        result.status = PathStatus::kTimeout;
        result.message = "internal: simplified path failed the segment check";
        return finish(result);
      }
    }
  }
  const bool exact = status == ob::PlannerStatus::EXACT_SOLUTION;
  result.status = exact ? PathStatus::kExactSolution : PathStatus::kApproximate;
  result.message = std::string(planner->getName()) + ": " + status.asString() + ", grid distance " +
                   std::to_string(grid_length);
  return finish(result);
}

}  // namespace spatialcot::solvers
