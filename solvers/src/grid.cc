#include <algorithm>
#include <cmath>
#include <queue>
#include <sstream>
#include <stdexcept>

#include "spatialcot/core/io.h"
#include "spatialcot/solvers/navigation.h"

namespace spatialcot::solvers {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool IsFreeChar(char c) { return c == '.' || c == 'G' || c == 'S'; }

// Distance from a point to the closed axis-aligned square [lo, hi].
double PointBoxDistance(const Vector2& p, const Vector2& lo, const Vector2& hi) {
  const double dx = std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()});
  const double dy = std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()});
  return std::sqrt(dx * dx + dy * dy);  // not std::hypot: this is the collision checks' inner loop
}

double PointSegmentDistance(const Vector2& p, const Vector2& a, const Vector2& b) {
  const Vector2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// True when the segment meets the closed box (Liang-Barsky clipping).
bool SegmentHitsBox(const Vector2& a, const Vector2& b, const Vector2& lo, const Vector2& hi) {
  double t0 = 0.0, t1 = 1.0;
  const Vector2 d = b - a;
  for (int k = 0; k < 2; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (a[k] < lo[k] || a[k] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - a[k]) / d[k];
    double tb = (hi[k] - a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

double SegmentBoxDistance(const Vector2& a, const Vector2& b, const Vector2& lo,
                          const Vector2& hi) {
  if (SegmentHitsBox(a, b, lo, hi)) return 0.0;
  double d = std::min(PointBoxDistance(a, lo, hi), PointBoxDistance(b, lo, hi));
  for (const Vector2& c : {lo, hi, Vector2(lo.x(), hi.y()), Vector2(hi.x(), lo.y())}) {
    d = std::min(d, PointSegmentDistance(c, a, b));
  }
  return d;
}

}  // namespace

OccupancyGrid OccupancyGrid::Empty(int width, int height, double resolution_m,
                                   const Vector2& origin_m) {
  if (width <= 0 || height <= 0 || !(resolution_m > 0.0)) {
    throw std::invalid_argument("OccupancyGrid::Empty: width, height and resolution must be > 0");
  }
  OccupancyGrid g;
  g.width = width;
  g.height = height;
  g.resolution_m = resolution_m;
  g.origin_m = origin_m;
  g.occupied.assign(static_cast<size_t>(width) * height, 0);
  return g;
}

void OccupancyGrid::SetBlocked(const GridCell& c, bool blocked) {
  if (!InBounds(c)) throw std::invalid_argument("OccupancyGrid::SetBlocked: cell out of bounds");
  occupied[static_cast<size_t>(c.row) * width + c.col] = blocked ? 1 : 0;
}

GridCell OccupancyGrid::CellAt(const Vector2& p_m) const {
  const Vector2 q = (p_m - origin_m) / resolution_m;
  return {static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y()))};
}

Vector2 OccupancyGrid::CellCenter(const GridCell& c) const {
  return origin_m + resolution_m * Vector2(c.col + 0.5, c.row + 0.5);
}

OccupancyGrid OccupancyGrid::Inflated(double radius_m) const {
  OccupancyGrid out = *this;
  if (radius_m <= 0.0) return out;
  const int k = static_cast<int>(std::ceil(radius_m / resolution_m));
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) {
      if (!IsBlocked({c, r})) continue;
      for (int dr = -k; dr <= k; ++dr) {
        for (int dc = -k; dc <= k; ++dc) {
          const GridCell n{c + dc, r + dr};
          if (!InBounds(n)) continue;
          // Gap between the two squares.
          const double gx = std::max(0, std::abs(dc) - 1) * resolution_m;
          const double gy = std::max(0, std::abs(dr) - 1) * resolution_m;
          if (std::hypot(gx, gy) < radius_m) out.SetBlocked(n);
        }
      }
    }
  }
  return out;
}

Status OccupancyGrid::Validate() const {
  if (width <= 0 || height <= 0) return InvalidArgumentError("grid: width and height must be > 0");
  if (!(resolution_m > 0.0)) return InvalidArgumentError("grid: resolution_m must be > 0");
  if (occupied.size() != static_cast<size_t>(width) * height) {
    return InvalidArgumentError(
        "grid: occupied has " + std::to_string(occupied.size()) +
        " cells, expected width * height = " + std::to_string(static_cast<size_t>(width) * height));
  }
  return Status::Ok();
}

Result<OccupancyGrid> ParseMovingAiMap(const std::string& text) {
  std::istringstream in(text);
  std::string word;
  int width = -1, height = -1;
  bool saw_map = false;
  while (in >> word) {
    if (word == "type") {
      in >> word;
      if (word != "octile") {
        return InvalidArgumentError("MovingAI map: unsupported type '" + word + "' (octile only)");
      }
    } else if (word == "height") {
      in >> height;
    } else if (word == "width") {
      in >> width;
    } else if (word == "map") {
      saw_map = true;
      break;
    } else {
      return InvalidArgumentError("MovingAI map: unexpected header word '" + word + "'");
    }
  }
  if (!saw_map || width <= 0 || height <= 0) {
    return InvalidArgumentError("MovingAI map: header needs 'height H', 'width W' and 'map'");
  }
  // Every row holds `width` characters: a header promising more cells than the text has bytes is
  // refused before the grid is allocated (fuzzing found 30-byte headers allocating over 1 GB).
  if (static_cast<uint64_t>(width) * static_cast<uint64_t>(height) > text.size()) {
    return InvalidArgumentError("MovingAI map: header says " + std::to_string(width) + " x " +
                                std::to_string(height) + " cells but the text has only " +
                                std::to_string(text.size()) + " characters");
  }
  OccupancyGrid grid = OccupancyGrid::Empty(width, height);
  std::string line;
  std::getline(in, line);  // rest of the "map" line
  for (int r = 0; r < height; ++r) {
    if (!std::getline(in, line)) {
      return InvalidArgumentError("MovingAI map: expected " + std::to_string(height) +
                                  " rows, found " + std::to_string(r));
    }
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (static_cast<int>(line.size()) < width) {
      return InvalidArgumentError("MovingAI map: row " + std::to_string(r) + " has " +
                                  std::to_string(line.size()) + " characters, expected " +
                                  std::to_string(width));
    }
    for (int c = 0; c < width; ++c) grid.SetBlocked({c, r}, !IsFreeChar(line[c]));
  }
  return grid;
}

Result<OccupancyGrid> ReadMovingAiMap(const std::filesystem::path& path) {
  SPATIALCOT_ASSIGN_OR_RETURN(const std::string text, ReadTextFile(path));
  auto grid = ParseMovingAiMap(text);
  if (!grid.ok()) return grid.status().WithContext(path.string());
  return grid;
}

Result<std::vector<MovingAiQuery>> ParseMovingAiScenario(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::vector<MovingAiQuery> out;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line.rfind("version", 0) == 0) continue;
    std::istringstream ls(line);
    MovingAiQuery q;
    if (!(ls >> q.bucket >> q.map_name >> q.map_width >> q.map_height >> q.start.col >>
          q.start.row >> q.goal.col >> q.goal.row >> q.optimal_length)) {
      return InvalidArgumentError("MovingAI scenario line " + std::to_string(line_no) +
                                  ": expected 'bucket map width height sx sy gx gy optimal'");
    }
    out.push_back(q);
  }
  return out;
}

Result<std::vector<MovingAiQuery>> ReadMovingAiScenario(const std::filesystem::path& path) {
  SPATIALCOT_ASSIGN_OR_RETURN(const std::string text, ReadTextFile(path));
  auto q = ParseMovingAiScenario(text);
  if (!q.ok()) return q.status().WithContext(path.string());
  return q;
}

GridDistanceField::GridDistanceField(const OccupancyGrid& grid,
                                     const std::vector<GridCell>& sources)
    : grid_(grid), dist_(static_cast<size_t>(grid.width) * grid.height, kInf) {
  const Status st = grid.Validate();
  if (!st.ok()) throw std::invalid_argument("GridDistanceField: " + st.message());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  for (const GridCell& s : sources) {
    if (!grid.InBounds(s)) throw std::invalid_argument("GridDistanceField: source out of bounds");
    if (grid.IsBlocked(s)) continue;
    const int idx = s.row * grid.width + s.col;
    dist_[idx] = 0.0;
    open.emplace(0.0, idx);
  }
  const double kDiag = std::sqrt(2.0);
  while (!open.empty()) {
    const auto [d, idx] = open.top();
    open.pop();
    if (d > dist_[idx]) continue;
    const int c = idx % grid.width, r = idx / grid.width;
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        if (dr == 0 && dc == 0) continue;
        const GridCell n{c + dc, r + dr};
        if (grid.IsBlocked(n)) continue;
        if (dr != 0 && dc != 0 && (grid.IsBlocked({c + dc, r}) || grid.IsBlocked({c, r + dr}))) {
          continue;  // no corner cutting
        }
        const double nd = d + ((dr != 0 && dc != 0) ? kDiag : 1.0);
        const int nidx = n.row * grid.width + n.col;
        if (nd < dist_[nidx]) {
          dist_[nidx] = nd;
          open.emplace(nd, nidx);
        }
      }
    }
  }
  for (double& v : dist_) v *= grid.resolution_m;
}

double GridDistanceField::Distance(const GridCell& c) const {
  if (!grid_.InBounds(c)) return kInf;
  return dist_[static_cast<size_t>(c.row) * grid_.width + c.col];
}

std::vector<GridCell> GridDistanceField::PathToSource(const GridCell& start) const {
  std::vector<GridCell> path;
  if (!Reachable(start)) return path;
  GridCell c = start;
  path.push_back(c);
  const double kDiag = std::sqrt(2.0) * grid_.resolution_m;
  const double tol = 1e-9 * std::max(1.0, Distance(start));
  while (Distance(c) > 0.0) {
    GridCell best = c;
    double best_d = Distance(c);
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        if (dr == 0 && dc == 0) continue;
        const GridCell n{c.col + dc, c.row + dr};
        if (grid_.IsBlocked(n)) continue;
        const bool diag = dr != 0 && dc != 0;
        if (diag &&
            (grid_.IsBlocked({c.col + dc, c.row}) || grid_.IsBlocked({c.col, c.row + dr}))) {
          continue;
        }
        const double step = diag ? kDiag : grid_.resolution_m;
        // A predecessor on a shortest path: dist(n) + step == dist(c).
        if (std::abs(Distance(n) + step - Distance(c)) <= tol && Distance(n) < best_d) {
          best = n;
          best_d = Distance(n);
        }
      }
    }
    if (best == c) break;  // cannot happen on a consistent field
    c = best;
    path.push_back(c);
  }
  return path;
}

bool SegmentIsFree(const OccupancyGrid& grid, const Vector2& a, const Vector2& b,
                   double robot_radius_m) {
  const double res = grid.resolution_m;
  const double margin = robot_radius_m + res;
  // Cells whose squares can come within the radius of the segment: walk along the segment in
  // steps of half a cell and test the neighbourhood of each step exactly.
  const double len = (b - a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(len / (0.5 * res))));
  const int k = static_cast<int>(std::ceil(margin / res));
  GridCell last{std::numeric_limits<int>::min(), 0};
  for (int s = 0; s <= steps; ++s) {
    const Vector2 p = a + (b - a) * (static_cast<double>(s) / steps);
    const GridCell c = grid.CellAt(p);
    if (c == last) continue;
    last = c;
    for (int dr = -k; dr <= k; ++dr) {
      for (int dc = -k; dc <= k; ++dc) {
        const GridCell n{c.col + dc, c.row + dr};
        if (!grid.IsBlocked(n)) continue;
        const Vector2 lo = grid.origin_m + res * Vector2(n.col, n.row);
        const Vector2 hi = lo + Vector2(res, res);
        if (SegmentBoxDistance(a, b, lo, hi) <= robot_radius_m + 1e-9) return false;
      }
    }
  }
  return true;
}

}  // namespace spatialcot::solvers
