// Geodesic distances for stage-2 navigation data, the same numbers as sim::HouseMap's fields
// (solvers::GridDistanceField) in a fraction of the time. Private to datagen.
#pragma once

#include <limits>
#include <optional>
#include <vector>

#include "spatialcot/sim/house_map.h"
#include "spatialcot/solvers/navigation.h"

namespace spatialcot::datagen::internal {

/// solvers::GridDistanceField(grid, sources), bit for bit: 8-connected, no corner cutting,
/// steps of 1 and sqrt(2) cells, blocked sources ignored, times the resolution at the end.
///
/// Computed with unit-width buckets (Dial's algorithm) instead of a binary heap. Every step
/// costs at least one cell, so a distance in [k, k + 1) comes from a neighbour below k: when
/// bucket k is reached, its cells are final, and each cell ends as the minimum over its
/// neighbours of (neighbour + step), rounded as the heap version rounds it. That minimum
/// (the fixed point of the rounded Bellman equations) is unique, so the doubles are the same.
/// tests/datagen: DatagenTest.FastFieldEqualsTheSolversField.
class DistanceField {
 public:
  /// The moves of a grid's cells, prepared once per grid for all its fields.
  class Moves {
   public:
    explicit Moves(const solvers::OccupancyGrid& grid);

   private:
    friend class DistanceField;
    int width_ = 0;
    int height_ = 0;
    double resolution_m_ = 1.0;
    /// Per cell of the grid with a one-cell blocked border (row-major, (width + 2) wide): bit k
    /// set when move k of kSteps is allowed (the neighbour free, a diagonal's two sides free).
    std::vector<uint8_t> allowed_;
    /// Per cell of the bordered grid: 1 when free.
    std::vector<uint8_t> free_;
  };

  /// Throws std::invalid_argument when a source is out of bounds. With `needed`, the expansion
  /// stops once every free cell of it is final: the distance is then exact at those cells (and
  /// at the blocked ones: infinity), not at the others.
  DistanceField(const Moves& moves, const std::vector<solvers::GridCell>& sources,
                const std::vector<solvers::GridCell>* needed = nullptr);
  DistanceField(const solvers::OccupancyGrid& grid, const std::vector<solvers::GridCell>& sources)
      : DistanceField(Moves(grid), sources) {}

  /// Metres; infinity when unreachable or blocked (GridDistanceField::Distance).
  double Distance(const solvers::GridCell& c) const {
    if (c.col < 0 || c.row < 0 || c.col >= width_ || c.row >= height_) {
      return std::numeric_limits<double>::infinity();
    }
    // The heap version scales every cell at the end; the same product here.
    return cells_[static_cast<size_t>(c.row + 1) * (width_ + 2) + c.col + 1] * resolution_m_;
  }
  bool Reachable(const solvers::GridCell& c) const {
    return Distance(c) < std::numeric_limits<double>::infinity();
  }

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_m_ = 1.0;
  /// Distances in cells on the bordered grid.
  std::vector<double> cells_;
};

/// planner::objectnav::GeodesicAt on a DistanceField: the distance at p_F's cell when it is
/// navigable and reachable, else at the nearest such cell within snap_m (nullopt when none).
std::optional<double> GeodesicAt(const sim::HouseMap& map, const DistanceField& field,
                                 const Vector2& p_F, double snap_m);

/// The cells GeodesicAt(map, field, p_F, snap_m) reads, appended to `cells`.
void CellsGeodesicAtReads(const sim::HouseMap& map, const Vector2& p_F, double snap_m,
                          std::vector<solvers::GridCell>& cells);

}  // namespace spatialcot::datagen::internal
