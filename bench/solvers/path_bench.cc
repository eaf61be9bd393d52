// Path planning on narrow passages: seeded perfect mazes (GenerateMaze, corridors 1 and 2 cells
// wide) and, optionally, the MovingAI maps of a folder. For each planner configuration: queries
// solved, length / exact grid path length, wall and CPU time per query (figures for
// docs/bench-solvers.md; no assertions).
//
//   solvers_path_bench [--size 128] [--widths 1,2] [--mazes 3] [--queries 20] [--seed 1]
//                      [--time-limit 10] [--configs grid,sampling,seeded,seeded-only]
//                      [--movingai DIR] [--movingai-limit N] [--write-maps DIR]
//                      [--sampling-fraction F] [--turning-radius CELLS]
//
// Configurations: grid = planner "grid"; sampling = "ompl" without the grid-path seed (BIT* alone,
// the planner before the seed existed); seeded = "ompl" defaults; seeded-only = the seed with
// sampling_time_fraction 0; rs = Reeds-Shepp (turning radius --turning-radius cells, no seed,
// half of RRT*'s samples in the grid path's corridor); rs-uniform = the same, OMPL's sampler alone.
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "spatialcot/core/random.h"
#include "spatialcot/solvers/navigation.h"

namespace {
using namespace spatialcot;
using namespace spatialcot::solvers;

double ProcessCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

struct Query {
  GridCell start, goal;
};

struct MapSet {
  std::string name;
  std::vector<std::pair<OccupancyGrid, std::vector<Query>>> maps;
};

std::vector<GridCell> FreeCells(const OccupancyGrid& g) {
  std::vector<GridCell> out;
  for (int r = 0; r < g.height; ++r) {
    for (int c = 0; c < g.width; ++c) {
      if (g.IsFree({c, r})) out.push_back({c, r});
    }
  }
  return out;
}

// Uniform pairs of distinct free cells (a perfect maze connects them all).
std::vector<Query> SampleQueries(const OccupancyGrid& g, int n, RandomGenerator& rng) {
  const std::vector<GridCell> free = FreeCells(g);
  std::vector<Query> out;
  while (static_cast<int>(out.size()) < n) {
    const auto i = rng.UniformInt(0, static_cast<int64_t>(free.size()) - 1);
    const auto j = rng.UniformInt(0, static_cast<int64_t>(free.size()) - 1);
    if (i != j) out.push_back({free[i], free[j]});
  }
  return out;
}

void WriteMovingAi(const std::filesystem::path& dir, const std::string& name,
                   const OccupancyGrid& g, const std::vector<Query>& queries) {
  std::filesystem::create_directories(dir);
  std::ofstream map(dir / (name + ".map"));
  map << "type octile\nheight " << g.height << "\nwidth " << g.width << "\nmap\n";
  for (int r = 0; r < g.height; ++r) {
    for (int c = 0; c < g.width; ++c) map << (g.IsFree({c, r}) ? '.' : '@');
    map << "\n";
  }
  std::ofstream scen(dir / (name + ".scen"));
  scen << "version 1\n";
  char line[256];
  for (const Query& q : queries) {
    const GridDistanceField f(g, {q.goal});
    std::snprintf(line, sizeof line, "0\t%s.map\t%d\t%d\t%d\t%d\t%d\t%d\t%.8f\n", name.c_str(),
                  g.width, g.height, q.start.col, q.start.row, q.goal.col, q.goal.row,
                  f.Distance(q.start));
    scen << line;
  }
}

PathOptions ConfigOptions(const std::string& config, double time_limit_s, double turning_cells,
                          double sampling_fraction) {
  PathOptions o;
  o.time_limit_s = time_limit_s;
  if (sampling_fraction >= 0.0) o.sampling_time_fraction = sampling_fraction;
  if (config == "grid") {
    o.planner = PathPlanner::kGrid;
  } else if (config == "sampling") {
    o.seed_with_grid_path = false;
  } else if (config == "seeded-only") {
    o.sampling_time_fraction = 0.0;
  } else if (config == "rs" || config == "rs-uniform") {
    o.reeds_shepp = true;
    o.turning_radius_m = turning_cells;
    if (config == "rs-uniform") o.corridor_sample_fraction = 0.0;
  } else if (config != "seeded") {
    throw std::invalid_argument("unknown configuration '" + config + "'");
  }
  return o;
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5))];
}

void RunSet(const MapSet& set, const std::string& config, const PathOptions& options) {
  if (set.maps.empty()) return;
  int solved = 0, total = 0, shorter = 0, longer = 0;
  double sum_ratio = 0.0, max_ratio = 0.0, sum_sampling = 0.0, sum_simplify = 0.0;
  std::vector<double> wall_ms;
  std::map<std::string, int> methods;
  const double cpu0 = ProcessCpuSeconds();
  for (const auto& [grid, queries] : set.maps) {
    for (const Query& q : queries) {
      const PathResult r =
          PlanPath(grid, grid.CellCenter(q.start), grid.CellCenter(q.goal), options);
      ++total;
      wall_ms.push_back(r.time_ms);
      sum_sampling += r.sampling_ms;
      sum_simplify += r.simplify_ms;
      if (!r.solved()) continue;
      bool free = true;
      for (size_t i = 1; i < r.waypoints.size(); ++i) {
        free =
            free && SegmentIsFree(grid, r.waypoints[i - 1], r.waypoints[i], options.robot_radius_m);
      }
      if (!free && !options.reeds_shepp) {
        std::cerr << set.name << " " << config << ": a path failed the segment check\n";
        continue;
      }
      ++solved;
      ++methods[PathMethodName(r.method)];
      const double ratio = r.grid_length_m > 0.0 ? r.length_m / r.grid_length_m : 1.0;
      sum_ratio += ratio;
      max_ratio = std::max(max_ratio, ratio);
      if (ratio < 1.0 - 1e-9) ++shorter;
      if (ratio > 1.0 + 1e-9) ++longer;
    }
  }
  const double cpu_ms = 1e3 * (ProcessCpuSeconds() - cpu0);
  std::string method_text;
  for (const auto& [m, n] : methods) {
    method_text += (method_text.empty() ? "" : ", ") + m + " " + std::to_string(n);
  }
  char line[512];
  std::snprintf(line, sizeof line,
                "| %s | %s | %d/%d | %.4f | %.4f | %d / %d | %.1f | %.1f | %.1f | %.1f | %.1f / "
                "%.1f | %s |\n",
                set.name.c_str(), config.c_str(), solved, total,
                solved > 0 ? sum_ratio / solved : 0.0, max_ratio, shorter, longer,
                Percentile(wall_ms, 0.5), Percentile(wall_ms, 0.9),
                wall_ms.empty() ? 0.0 : *std::max_element(wall_ms.begin(), wall_ms.end()),
                total > 0 ? cpu_ms / total : 0.0, total > 0 ? sum_sampling / total : 0.0,
                total > 0 ? sum_simplify / total : 0.0, method_text.c_str());
  std::cout << line << std::flush;
}

}  // namespace

int main(int argc, char** argv) {
  int size = 128, mazes = 3, queries = 20, movingai_limit = 0;
  uint64_t seed = 1;
  double time_limit_s = 10.0, turning_cells = 1.0, sampling_fraction = -1.0;
  std::vector<int> widths{1, 2};
  std::vector<std::string> configs{"grid", "sampling", "seeded", "seeded-only"};
  std::string movingai, write_maps;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--size")
      size = std::stoi(next());
    else if (a == "--mazes")
      mazes = std::stoi(next());
    else if (a == "--queries")
      queries = std::stoi(next());
    else if (a == "--seed")
      seed = std::stoull(next());
    else if (a == "--time-limit")
      time_limit_s = std::stod(next());
    else if (a == "--sampling-fraction")
      sampling_fraction = std::stod(next());
    else if (a == "--turning-radius")
      turning_cells = std::stod(next());
    else if (a == "--movingai")
      movingai = next();
    else if (a == "--movingai-limit")
      movingai_limit = std::stoi(next());
    else if (a == "--write-maps")
      write_maps = next();
    else if (a == "--configs")
      configs = Split(next());
    else if (a == "--widths") {
      widths.clear();
      for (const auto& w : Split(next())) widths.push_back(std::stoi(w));
    } else {
      std::cerr << "unknown argument " << a << "\n";
      return 2;
    }
  }
  std::vector<MapSet> sets;
  for (int w : widths) {
    MapSet set;
    set.name =
        "maze " + std::to_string(size) + "x" + std::to_string(size) + " w" + std::to_string(w);
    for (int m = 0; m < mazes; ++m) {
      RandomGenerator rng = RandomGenerator(seed).Fork(static_cast<uint64_t>(w * 1000 + m));
      OccupancyGrid g = GenerateMaze(size, size, w, rng.NextU64());
      std::vector<Query> qs = SampleQueries(g, queries, rng);
      if (!write_maps.empty()) {
        WriteMovingAi(
            write_maps,
            "maze-" + std::to_string(size) + "-w" + std::to_string(w) + "-" + std::to_string(m), g,
            qs);
      }
      set.maps.emplace_back(std::move(g), std::move(qs));
    }
    sets.push_back(std::move(set));
  }
  if (!movingai.empty()) {
    std::vector<std::filesystem::path> maps;
    for (const auto& e : std::filesystem::directory_iterator(movingai)) {
      if (e.path().extension() == ".map") maps.push_back(e.path());
    }
    std::sort(maps.begin(), maps.end());
    for (const auto& m : maps) {
      std::filesystem::path scen = m;
      scen.replace_extension(".scen");
      if (!std::filesystem::exists(scen))
        scen = m.parent_path() / (m.stem().string() + "-random-1.scen");
      const auto grid = ReadMovingAiMap(m);
      const auto qs = ReadMovingAiScenario(scen);
      if (!grid.ok() || !qs.ok()) {
        std::cerr << "skipping " << m << ": " << (grid.ok() ? qs.status() : grid.status()) << "\n";
        continue;
      }
      MapSet set;
      set.name = m.stem().string();
      std::vector<Query> list;
      for (const auto& q : *qs) {
        if (movingai_limit > 0 && static_cast<int>(list.size()) >= movingai_limit) break;
        list.push_back({q.start, q.goal});
      }
      set.maps.emplace_back(*grid, std::move(list));
      sets.push_back(std::move(set));
    }
  }
  std::cout
      << "| map set | config | solved | mean length / grid | max | shorter / longer than grid "
         "| median wall ms | p90 wall ms | max wall ms | CPU ms per query | sampling / "
         "simplify ms per query | method |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const MapSet& set : sets) {
    for (const std::string& config : configs) {
      RunSet(set, config, ConfigOptions(config, time_limit_s, turning_cells, sampling_fraction));
    }
  }
  return 0;
}
