// The C++ side of the Open3D comparison (bench/scenegraph/compare_open3d.py): for each cloud,
// the median build time over --repeat runs and the mOSD-style score, as one JSON line per file.
//   scenegraph_compare [--repeat N] [--dump-labels DIR] [--unorganized] [--no-stack] [--no-crease]
//   [--verbose] CLOUD...
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "spatialcot/core/io.h"
#include "spatialcot/scenegraph/scenegraph.h"

int main(int argc, char** argv) {
  namespace sg = spatialcot::scenegraph;
  int repeat = 5;
  double concave = -1;
  int radius = -1;
  bool unorganized = false, verbose = false, no_stack = false, no_crease = false;
  std::vector<std::string> files;
  std::string dump_dir;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) {
      repeat = std::max(1, std::stoi(argv[++i]));
    } else if (a == "--unorganized") {
      unorganized = true;
    } else if (a == "--concave" && i + 1 < argc) {
      concave = std::stod(argv[++i]);
    } else if (a == "--radius" && i + 1 < argc) {
      radius = std::stoi(argv[++i]);
    } else if (a == "--dump-labels" && i + 1 < argc) {
      dump_dir = argv[++i];
    } else if (a == "--no-stack") {
      no_stack = true;
    } else if (a == "--no-crease") {
      no_crease = true;
    } else if (a == "--verbose") {
      verbose = true;
    } else {
      files.push_back(a);
    }
  }
  int rc = 0;
  for (const auto& f : files) {
    auto loaded = sg::LoadPointCloud(f);
    if (!loaded.ok()) {
      std::cerr << f << ": " << loaded.status() << "\n";
      rc = 1;
      continue;
    }
    spatialcot::PointCloud cloud = std::move(loaded).value();
    if (!dump_dir.empty()) {
      // The per-point labels as raw little-endian uint32, for compare_open3d.py.
      std::string bytes(cloud.points.size() * 4, '\0');
      for (size_t k = 0; k < cloud.points.size(); ++k) {
        std::memcpy(&bytes[4 * k], &cloud.points[k].label, 4);
      }
      const auto out =
          std::filesystem::path(dump_dir) / (std::filesystem::path(f).stem().string() + ".labels");
      if (!spatialcot::WriteFileAtomic(out, bytes).ok()) rc = 1;
    }
    if (unorganized) {
      // Drop the organization (and the invalid points), keeping labels: the unorganized path.
      std::vector<spatialcot::CloudPoint> pts;
      for (const auto& p : cloud.points) {
        if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) pts.push_back(p);
      }
      cloud.points = std::move(pts);
      cloud.width = static_cast<int>(cloud.points.size());
      cloud.height = 1;
    }
    sg::BuilderOptions options;
    options.assign_points_unorganized = true;
    if (concave >= 0) options.concave_angle_deg = concave;
    if (radius > 0) options.normal_radius_px = radius;
    if (no_stack) options.min_stack_surface_height_m = -1;
    if (no_crease) options.concave_angle_deg = 0;
    std::vector<double> times, cpu_times;
    std::vector<sg::BuildStepTimes> steps;
    spatialcot::Result<spatialcot::SceneGraph> graph = spatialcot::InternalError("not run");
    for (int r = 0; r < repeat; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      const std::clock_t c0 = std::clock();
      sg::BuildSummary summary;
      graph = sg::BuildSceneGraph(cloud, options, &summary);
      cpu_times.push_back(1000.0 * double(std::clock() - c0) / CLOCKS_PER_SEC);
      steps.push_back(summary.steps);
      times.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    const double cpu_times_first = cpu_times.front();  // the cold call
    std::sort(times.begin(), times.end());
    std::sort(cpu_times.begin(), cpu_times.end());
    spatialcot::Json j{{"file", f},
                       {"median_ms", times[times.size() / 2]},
                       {"min_ms", times.front()},
                       {"median_cpu_ms", cpu_times[cpu_times.size() / 2]},
                       {"first_cpu_ms", cpu_times_first}};
    // Median CPU time per step over the repeats.
    const auto med = [&](double sg::BuildStepTimes::*f) {
      std::vector<double> v;
      for (const auto& st : steps) v.push_back(st.*f);
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    const sg::BuildStepTimes& f0 = steps.front();
    j["first_steps_cpu_ms"] = {{"work", f0.work_ms},       {"plane", f0.plane_ms},
                               {"normals", f0.normals_ms}, {"segment", f0.segment_ms},
                               {"objects", f0.objects_ms}, {"relations", f0.relations_ms}};
    j["steps_cpu_ms"] = {{"work", med(&sg::BuildStepTimes::work_ms)},
                         {"plane", med(&sg::BuildStepTimes::plane_ms)},
                         {"normals", med(&sg::BuildStepTimes::normals_ms)},
                         {"segment", med(&sg::BuildStepTimes::segment_ms)},
                         {"objects", med(&sg::BuildStepTimes::objects_ms)},
                         {"relations", med(&sg::BuildStepTimes::relations_ms)}};
    if (!graph.ok()) {
      j["error"] = graph.status().message();
      rc = 1;
    } else {
      j["n_objects"] = graph->objects.size();
      j["n_support_inliers"] = graph->support.n_inliers;
      auto score = sg::ScoreAgainstLabels(*graph, cloud);
      if (score.ok()) {
        j["precision"] = score->precision;
        j["recall"] = score->recall;
        j["median_centroid_error_m"] = score->median_centroid_error_m;
        j["mean_iou"] = score->mean_iou;
        j["n_segments"] = score->n_segments;
        j["n_matched"] = score->n_matched;
      }
      if (verbose) {
        std::map<uint32_t, int> gt;
        std::map<std::pair<int, uint32_t>, int> inter;
        std::map<int, int> det;
        for (size_t i = 0; i < cloud.points.size(); ++i) {
          const auto& p = cloud.points[i];
          if (std::isfinite(p.z)) ++gt[p.label];
          const int id = graph->point_object[i];
          if (id >= 0) {
            ++det[id];
            ++inter[{id, p.label}];
          }
        }
        for (const auto& [l, c] : gt) {
          if (l < 10) continue;
          std::cerr << "  gt " << l << " n=" << c << ":";
          for (const auto& [k, v] : inter) {
            if (k.second == l)
              std::cerr << " det" << k.first << " iou=" << double(v) / (c + det[k.first] - v);
          }
          std::cerr << "\n";
        }
        for (const auto& o : graph->objects) {
          std::cerr << "  " << o.id << " n=" << o.n_points << " label=" << o.label << " c=["
                    << o.centroid_F.transpose() << "] bottom=" << o.bottom_m
                    << " top=" << o.height_m << " on=" << (o.on ? *o.on : -1) << "\n";
        }
      }
    }
    std::cout << j.dump() << std::endl;
  }
  return rc;
}
