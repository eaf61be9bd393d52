#include "geodesic.h"

#include <cmath>
#include <stdexcept>

namespace spatialcot::datagen::internal {

namespace {

// The eight moves in the order the heap version tries them (rows -1..1, columns -1..1).
constexpr int kStepRow[8] = {-1, -1, -1, 0, 0, 1, 1, 1};
constexpr int kStepCol[8] = {-1, 0, 1, -1, 1, -1, 0, 1};

}  // namespace

DistanceField::Moves::Moves(const solvers::OccupancyGrid& grid)
    : width_(grid.width), height_(grid.height), resolution_m_(grid.resolution_m) {
  const Status st = grid.Validate();
  if (!st.ok()) throw std::invalid_argument("DistanceField: " + st.message());
  const int pw = width_ + 2;
  allowed_.assign(static_cast<size_t>(pw) * (height_ + 2), 0);
  free_.assign(allowed_.size(), 0);
  auto free = [&](int col, int row) {  // OccupancyGrid::IsFree: out of bounds is blocked
    return col >= 0 && row >= 0 && col < width_ && row < height_ &&
           grid.occupied[static_cast<size_t>(row) * width_ + col] == 0;
  };
  for (int r = 0; r < height_; ++r) {
    for (int c = 0; c < width_; ++c) {
      uint8_t bits = 0;
      for (int k = 0; k < 8; ++k) {
        const int dr = kStepRow[k];
        const int dc = kStepCol[k];
        if (!free(c + dc, r + dr)) continue;
        if (dr != 0 && dc != 0 && (!free(c + dc, r) || !free(c, r + dr))) continue;
        bits = static_cast<uint8_t>(bits | (1u << k));
      }
      allowed_[static_cast<size_t>(r + 1) * pw + c + 1] = bits;
      free_[static_cast<size_t>(r + 1) * pw + c + 1] = free(c, r) ? 1 : 0;
    }
  }
}

DistanceField::DistanceField(const Moves& moves, const std::vector<solvers::GridCell>& sources,
                             const std::vector<solvers::GridCell>* needed)
    : width_(moves.width_),
      height_(moves.height_),
      resolution_m_(moves.resolution_m_),
      cells_(moves.allowed_.size(), std::numeric_limits<double>::infinity()) {
  const int pw = width_ + 2;
  int offset[8];
  for (int k = 0; k < 8; ++k) offset[k] = kStepRow[k] * pw + kStepCol[k];
  const double kDiag = std::sqrt(2.0);
  double step[8];
  for (int k = 0; k < 8; ++k) step[k] = (kStepRow[k] != 0 && kStepCol[k] != 0) ? kDiag : 1.0;
  // Bucket b holds the cells given a distance in [b, b + 1) (a cell may be given several; it is
  // expanded once, from its final one). A step adds 1 or sqrt(2) < 2, so expanding bucket b
  // fills only b + 1 and b + 2: three buckets in turn.
  std::vector<int> buckets[3];
  for (const solvers::GridCell& s : sources) {
    if (s.col < 0 || s.row < 0 || s.col >= width_ || s.row >= height_) {
      throw std::invalid_argument("DistanceField: source out of bounds");
    }
    const int idx = (s.row + 1) * pw + s.col + 1;
    if (!moves.free_[static_cast<size_t>(idx)]) continue;  // blocked sources are ignored
    cells_[static_cast<size_t>(idx)] = 0.0;
    buckets[0].push_back(idx);
  }
  // done: 1 when final; 2 for a needed cell not final yet (`waiting` of them).
  std::vector<uint8_t> done(cells_.size(), 0);
  int64_t waiting = -1;  // no limit
  if (needed) {
    waiting = 0;
    for (const solvers::GridCell& c : *needed) {
      if (c.col < 0 || c.row < 0 || c.col >= width_ || c.row >= height_) continue;
      const size_t i = static_cast<size_t>((c.row + 1) * pw + c.col + 1);
      if (moves.free_[i] && done[i] == 0) done[i] = 2, ++waiting;
    }
    if (waiting == 0) return;
  }
  for (size_t b = 0; !buckets[b % 3].empty() || !buckets[(b + 1) % 3].empty() ||
                     !buckets[(b + 2) % 3].empty();
       ++b) {
    std::vector<int>& cells = buckets[b % 3];
    for (const int idx : cells) {
      uint8_t& state = done[static_cast<size_t>(idx)];
      if (state == 1) continue;
      if (state == 2 && --waiting == 0) {
        // The last needed cell is final; the ones still in the buckets are not needed.
        state = 1;
        return;
      }
      state = 1;
      const double d = cells_[static_cast<size_t>(idx)];
      const unsigned bits = moves.allowed_[static_cast<size_t>(idx)];
      for (int k = 0; k < 8; ++k) {
        if (!(bits & (1u << k))) continue;
        const double nd = d + step[k];
        const size_t n = static_cast<size_t>(idx + offset[k]);
        if (nd < cells_[n]) {
          cells_[n] = nd;
          buckets[static_cast<size_t>(nd) % 3].push_back(static_cast<int>(n));
        }
      }
    }
    cells.clear();
  }
}

void CellsGeodesicAtReads(const sim::HouseMap& map, const Vector2& p_F, double snap_m,
                          std::vector<solvers::GridCell>& cells) {
  const solvers::GridCell c = map.CellAt(p_F);
  const int r = static_cast<int>(std::ceil(snap_m / map.grid().resolution_m));
  for (int dr = -r; dr <= r; ++dr) {
    for (int dc = -r; dc <= r; ++dc) cells.push_back({c.col + dc, c.row + dr});
  }
}

std::optional<double> GeodesicAt(const sim::HouseMap& map, const DistanceField& field,
                                 const Vector2& p_F, double snap_m) {
  // planner::objectnav::GeodesicAt, step for step.
  const solvers::GridCell c = map.CellAt(p_F);
  if (map.IsNavigable(c) && field.Reachable(c)) return field.Distance(c);
  const double res = map.grid().resolution_m;
  const int r = static_cast<int>(std::ceil(snap_m / res));
  double best_gap = std::numeric_limits<double>::infinity();
  std::optional<double> best;
  for (int dr = -r; dr <= r; ++dr) {
    for (int dc = -r; dc <= r; ++dc) {
      const solvers::GridCell n{c.col + dc, c.row + dr};
      if (!map.IsNavigable(n) || !field.Reachable(n)) continue;
      const double gap = (map.CellCentre(n) - p_F).norm();
      if (gap <= snap_m && gap < best_gap) {
        best_gap = gap;
        best = field.Distance(n);
      }
    }
  }
  return best;
}

}  // namespace spatialcot::datagen::internal
