// Scoring against per-point instance labels.
#include "spatialcot/scenegraph/scoring.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace spatialcot::scenegraph {

std::string SegmentationScore::Report() const {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(3);
  os << "segments " << n_segments << ", detections " << n_detections << " (" << n_detections_ignored
     << " on unscored segments), matched " << n_matched << ", precision " << precision
     << ", recall " << recall << ", median centroid error " << median_centroid_error_m * 100
     << " cm, mean IoU " << mean_iou;
  return os.str();
}

Result<SegmentationScore> ScoreAgainstLabels(const SceneGraph& graph, const PointCloud& cloud,
                                             const ScoreOptions& options) {
  const size_t n = cloud.points.size();
  if (graph.point_object.size() != n) {
    return FailedPreconditionError(
        "scoring needs the per-point object assignment (an organized cloud, or "
        "BuilderOptions::assign_points_unorganized)");
  }
  // Ground-truth segments.
  std::map<uint32_t, int> seg_count;
  std::map<uint32_t, Vector3> seg_sum;
  bool any_label = false;
  for (size_t i = 0; i < n; ++i) {
    const auto& p = cloud.points[i];
    if (p.label != 0) any_label = true;
    if (p.label < options.first_object_label) continue;
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    auto [it, inserted] = seg_sum.emplace(p.label, Vector3::Zero());
    it->second += Vector3(p.x, p.y, p.z);
    ++seg_count[p.label];
  }
  if (!any_label) return FailedPreconditionError("the cloud has no labels to score against");
  const int n_det = static_cast<int>(graph.objects.size());
  std::map<int, int> det_index;
  for (int i = 0; i < n_det; ++i) det_index[graph.objects[i].id] = i;
  std::vector<int> det_count(n_det, 0);
  std::vector<int> det_on_scored(n_det, 0);
  std::map<std::pair<uint32_t, int>, int> inter;
  for (size_t i = 0; i < n; ++i) {
    const int id = graph.point_object[i];
    if (id < 0) continue;
    auto it = det_index.find(id);
    if (it == det_index.end()) continue;
    const int d = it->second;
    ++det_count[d];
    const uint32_t l = cloud.points[i].label;
    auto sc = seg_count.find(l);
    if (sc != seg_count.end() && sc->second >= options.min_segment_points) ++det_on_scored[d];
    if (l >= options.first_object_label) ++inter[{l, d}];
  }
  // Candidate pairs by IoU, greedy one-to-one.
  struct Pair {
    double iou;
    uint32_t label;
    int det;
  };
  std::vector<Pair> pairs;
  SegmentationScore s;
  for (const auto& [l, c] : seg_count) {
    if (c >= options.min_segment_points) ++s.n_segments;
  }
  for (const auto& [key, c] : inter) {
    const int sc = seg_count[key.first];
    if (sc < options.min_segment_points) continue;
    const double iou = double(c) / double(sc + det_count[key.second] - c);
    if (iou >= options.min_iou) pairs.push_back({iou, key.first, key.second});
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.iou > b.iou; });
  std::map<uint32_t, bool> seg_used;
  std::vector<bool> det_used(n_det, false);
  std::vector<double> errors;
  double iou_sum = 0;
  for (const auto& p : pairs) {
    if (seg_used[p.label] || det_used[p.det]) continue;
    seg_used[p.label] = true;
    det_used[p.det] = true;
    ++s.n_matched;
    iou_sum += p.iou;
    const Vector3 c = seg_sum[p.label] / seg_count[p.label];
    errors.push_back((graph.objects[p.det].centroid_F - c).norm());
  }
  s.n_detections = n_det;
  for (int d = 0; d < n_det; ++d) {
    // Unmatched detections mostly made of points of unscored object segments are ignored.
    if (!det_used[d] && det_count[d] > 0) {
      int on_small = 0;
      for (const auto& [key, c] : inter) {
        if (key.second == d && seg_count[key.first] < options.min_segment_points) on_small += c;
      }
      if (on_small * 2 > det_count[d]) ++s.n_detections_ignored;
    }
  }
  const int counted = n_det - s.n_detections_ignored;
  s.precision = counted > 0 ? double(s.n_matched) / counted : (s.n_segments == 0 ? 1.0 : 0.0);
  s.recall = s.n_segments > 0 ? double(s.n_matched) / s.n_segments : 1.0;
  s.mean_iou = s.n_matched > 0 ? iou_sum / s.n_matched : 0.0;
  if (!errors.empty()) {
    std::sort(errors.begin(), errors.end());
    const size_t m = errors.size();
    s.median_centroid_error_m = m % 2 ? errors[m / 2] : 0.5 * (errors[m / 2 - 1] + errors[m / 2]);
  }
  return s;
}

}  // namespace spatialcot::scenegraph
