// Navigation on occupancy grids: exact 8-connected grid distances (diagonal sqrt(2), no corner
// cutting) and continuous path planning (OMPL) with a robot radius. Cell (col, row) covers
// [origin + col * res, origin + (col + 1) * res) x [origin + row * res, ...); metres.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "spatialcot/core/geometry.h"
#include "spatialcot/core/status.h"

namespace spatialcot::solvers {

struct GridCell {
  int col = 0;
  int row = 0;
  friend bool operator==(const GridCell&, const GridCell&) = default;
};

struct OccupancyGrid {
  int width = 0;
  int height = 0;
  double resolution_m = 1.0;
  /// Position of the corner of cell (0, 0).
  Vector2 origin_m = Vector2::Zero();
  /// Row-major, 1 = blocked.
  std::vector<uint8_t> occupied;

  static OccupancyGrid Empty(int width, int height, double resolution_m = 1.0,
                             const Vector2& origin_m = Vector2::Zero());
  bool InBounds(const GridCell& c) const {
    return c.col >= 0 && c.row >= 0 && c.col < width && c.row < height;
  }
  /// Out-of-bounds cells count as blocked.
  bool IsBlocked(const GridCell& c) const {
    return !InBounds(c) || occupied[static_cast<size_t>(c.row) * width + c.col] != 0;
  }
  bool IsFree(const GridCell& c) const { return !IsBlocked(c); }
  void SetBlocked(const GridCell& c, bool blocked = true);
  GridCell CellAt(const Vector2& p_m) const;
  Vector2 CellCenter(const GridCell& c) const;
  /// Cells whose squares come closer than radius_m to a blocked cell become blocked (radius 0: a
  /// copy).
  OccupancyGrid Inflated(double radius_m) const;
  /// kInvalidArgument when sizes do not match.
  Status Validate() const;
};

/// MovingAI `.map` (type octile): '.', 'G', 'S' free; '@', 'O', 'T', 'W' blocked (and any other
/// character). Resolution 1, origin 0: cell (x = column, y = row).
Result<OccupancyGrid> ReadMovingAiMap(const std::filesystem::path& path);
Result<OccupancyGrid> ParseMovingAiMap(const std::string& text);

struct MovingAiQuery {
  int bucket = 0;
  std::string map_name;
  int map_width = 0;
  int map_height = 0;
  GridCell start;
  GridCell goal;
  double optimal_length = 0.0;
};
Result<std::vector<MovingAiQuery>> ReadMovingAiScenario(const std::filesystem::path& path);
Result<std::vector<MovingAiQuery>> ParseMovingAiScenario(const std::string& text);

/// Exact 8-connected distances (cells of length 1, diagonals sqrt(2); a diagonal step needs
/// both side cells free) from one or more source cells, times resolution_m.
class GridDistanceField {
 public:
  /// Throws std::invalid_argument when a source is out of bounds. Blocked sources are ignored.
  GridDistanceField(const OccupancyGrid& grid, const std::vector<GridCell>& sources);
  /// Metres; infinity when unreachable or blocked.
  double Distance(const GridCell& c) const;
  bool Reachable(const GridCell& c) const {
    return Distance(c) < std::numeric_limits<double>::infinity();
  }
  /// Cells from `c` down to its nearest source (inclusive); empty when unreachable.
  std::vector<GridCell> PathToSource(const GridCell& c) const;
  const OccupancyGrid& grid() const { return grid_; }

 private:
  OccupancyGrid grid_;
  std::vector<double> dist_;
};

enum class PathStatus {
  kExactSolution,
  kApproximate,
  kUnreachable,
  kTimeout,
  kInvalidStart,
  kInvalidGoal
};
std::string PathStatusName(PathStatus status);

/// Which method produced a PathResult's path.
enum class PathMethod {
  kNone,  ///< no path
  /// planner "grid": the exact 8-connected grid path through cell centres.
  kGrid,
  /// planner "ompl": the sampling planner's path (BIT*; RRT* with Reeds-Shepp), simplified.
  kSampling,
  /// planner "ompl": the exact grid path as a start solution, shortened by OMPL's PathSimplifier.
  kSeededGridPath,
};
std::string PathMethodName(PathMethod method);

/// Which planner answers a path query.
enum class PathPlanner {
  kOmpl,  ///< continuous: OMPL (see PathMethod for how)
  kGrid,  ///< the exact 8-connected grid path through cell centres
};
/// "ompl" or "grid": the name on the command line and in JSON.
std::string PathPlannerName(PathPlanner planner);
/// The planner of that name; kInvalidArgument naming the known ones otherwise.
Result<PathPlanner> ParsePathPlanner(const std::string& name);

struct PathOptions {
  PathPlanner planner = PathPlanner::kOmpl;
  /// Disc robot radius; blocked cells are kept at least this far from the robot's centre.
  double robot_radius_m = 0.0;
  /// Car-like robot (OMPL Reeds-Shepp state space, heading free at start and goal).
  bool reeds_shepp = false;
  double turning_radius_m = 1.0;
  /// Wall-clock budget of OMPL planning and simplification together ("ompl"), from the call.
  double time_limit_s = 1.0;
  /// The sampling planner stops once its path is at most this times the grid distance.
  double cost_threshold_factor = 1.0;
  /// "ompl" in the plane: the exact grid path (from the reachability check's distance field) is a
  /// start solution that OMPL's PathSimplifier shortens, so that every reachable goal gets a path
  /// even through passages a sampler rarely hits (mazes, doorways); the sampling planner then
  /// looks for a shorter one and the shorter is returned. Not used with reeds_shepp.
  bool seed_with_grid_path = true;
  /// With the seed: the share of time_limit_s the sampling planner may use after the seed is
  /// simplified (it stops earlier at the cost threshold); 0 = the seeded path alone,
  /// deterministic for a seed. Without a seed the sampler has the budget but
  /// simplify_time_fraction.
  double sampling_time_fraction = 0.25;
  /// Reeds-Shepp: share of RRT*'s samples whose position is drawn in the grid path's corridor
  /// (cells within corridor_radius_cells of it), since uniform samples rarely land in a passage
  /// a cell or two wide; 0 = OMPL's uniform sampler alone.
  double corridor_sample_fraction = 0.5;
  int corridor_radius_cells = 2;
  /// Share of time_limit_s kept for simplifying the sampled path after the sampler stops.
  double simplify_time_fraction = 0.1;
  /// Collision-check resolution along motions for Reeds-Shepp, metres (straight segments are
  /// checked exactly).
  double check_resolution_m = 0.05;
  uint64_t seed = 1;
  void Validate() const;
};

struct PathResult {
  PathStatus status = PathStatus::kUnreachable;
  /// Start to goal, metres (the start and goal themselves included).
  std::vector<Vector2> waypoints;
  double length_m = 0.0;
  PathMethod method = PathMethod::kNone;
  /// Length of the exact grid path from start to goal (the "grid" planner's answer); infinity
  /// when there is none.
  double grid_length_m = std::numeric_limits<double>::infinity();
  /// Wall-clock total, and the parts spent in the sampling planner and in simplification.
  double time_ms = 0.0;
  double sampling_ms = 0.0;
  double simplify_ms = 0.0;
  std::string message;
  bool solved() const { return status == PathStatus::kExactSolution; }
};

/// Plans from start to goal (points in metres). Unreachable goals (checked on the grid distance
/// field first) return kUnreachable at once; the path is collision-free for the robot radius.
/// "ompl" in the plane with seed_with_grid_path answers every reachable goal with a path no longer
/// than grid_length_m; planning and simplification stop at time_limit_s (checked between bounded
/// simplification passes).
PathResult PlanPath(const OccupancyGrid& grid, const Vector2& start, const Vector2& goal,
                    const PathOptions& options = {});

/// True when the segment from a to b keeps robot_radius_m from every blocked cell (exact:
/// blocked cells as closed squares).
bool SegmentIsFree(const OccupancyGrid& grid, const Vector2& a, const Vector2& b,
                   double robot_radius_m = 0.0);

/// A perfect maze (recursive backtracker, seeded): corridors corridor_width_cells wide between
/// walls one cell thick, as the MovingAI maze maps; the outer border (and the columns / rows past
/// the last whole corridor) blocked. Resolution 1, origin 0. Throws std::invalid_argument when
/// corridor_width_cells < 1 or the grid cannot hold one corridor cell.
OccupancyGrid GenerateMaze(int width, int height, int corridor_width_cells, uint64_t seed);

}  // namespace spatialcot::solvers
