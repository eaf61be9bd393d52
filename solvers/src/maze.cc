// Seeded perfect mazes (recursive backtracker) for tests and benchmarks of the path planners.
#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "spatialcot/core/random.h"
#include "spatialcot/solvers/navigation.h"

namespace spatialcot::solvers {

OccupancyGrid GenerateMaze(int width, int height, int corridor_width_cells, uint64_t seed) {
  if (corridor_width_cells < 1) {
    throw std::invalid_argument("GenerateMaze: corridor_width_cells must be >= 1, got " +
                                std::to_string(corridor_width_cells));
  }
  const int pitch = corridor_width_cells + 1;  // a corridor plus one wall cell
  if (width < pitch + 1) {
    throw std::invalid_argument("GenerateMaze: width must be >= corridor_width_cells + 2");
  }
  if (height < pitch + 1) {
    throw std::invalid_argument("GenerateMaze: height must be >= corridor_width_cells + 2");
  }
  const int nx = (width - 1) / pitch, ny = (height - 1) / pitch;
  OccupancyGrid grid = OccupancyGrid::Empty(width, height);
  std::fill(grid.occupied.begin(), grid.occupied.end(), uint8_t{1});
  // Maze cell (i, j) is the square of corridor_width_cells x corridor_width_cells grid cells whose
  // corner is (1 + i * pitch, 1 + j * pitch); carving opens it, or the wall strip towards a
  // neighbour.
  auto carve = [&](int col0, int row0, int cols, int rows) {
    for (int r = row0; r < row0 + rows; ++r) {
      for (int c = col0; c < col0 + cols; ++c) grid.SetBlocked({c, r}, false);
    }
  };
  const int w = corridor_width_cells;
  auto carve_cell = [&](int i, int j) { carve(1 + i * pitch, 1 + j * pitch, w, w); };
  std::vector<uint8_t> visited(static_cast<size_t>(nx) * ny, 0);
  RandomGenerator rng(seed);
  std::vector<std::array<int, 2>> stack;
  const int i0 = static_cast<int>(rng.UniformInt(0, nx - 1));
  const int j0 = static_cast<int>(rng.UniformInt(0, ny - 1));
  stack.push_back({i0, j0});
  visited[static_cast<size_t>(j0) * nx + i0] = 1;
  carve_cell(i0, j0);
  constexpr std::array<std::array<int, 2>, 4> kSteps{{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}};
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    std::array<int, 4> open{};
    int n_open = 0;
    for (int k = 0; k < 4; ++k) {
      const int ni = i + kSteps[k][0], nj = j + kSteps[k][1];
      if (ni < 0 || nj < 0 || ni >= nx || nj >= ny) continue;
      if (visited[static_cast<size_t>(nj) * nx + ni] == 0) open[n_open++] = k;
    }
    if (n_open == 0) {
      stack.pop_back();
      continue;
    }
    const int k = open[static_cast<size_t>(rng.UniformInt(0, n_open - 1))];
    const int di = kSteps[k][0], dj = kSteps[k][1];
    const int ni = i + di, nj = j + dj;
    // The wall strip between the two maze cells.
    if (di != 0) {
      carve(1 + std::max(i, ni) * pitch - 1, 1 + j * pitch, 1, w);
    } else {
      carve(1 + i * pitch, 1 + std::max(j, nj) * pitch - 1, w, 1);
    }
    carve_cell(ni, nj);
    visited[static_cast<size_t>(nj) * nx + ni] = 1;
    stack.push_back({ni, nj});
  }
  return grid;
}

}  // namespace spatialcot::solvers
