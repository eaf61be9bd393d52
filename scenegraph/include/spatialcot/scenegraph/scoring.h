// Scoring a segmentation against per-point instance labels (mOSD convention).
#pragma once

#include <string>
#include <vector>

#include "spatialcot/core/image.h"
#include "spatialcot/core/scene_graph.h"
#include "spatialcot/core/status.h"

namespace spatialcot::scenegraph {

struct ScoreOptions {
  /// Labels below this are background (0) or support (1..9 in mOSD).
  uint32_t first_object_label = 10;
  /// Ground-truth segments with fewer points are not scored.
  int min_segment_points = 2000;
  /// A detected object matches a segment when the IoU of their point sets reaches this.
  double min_iou = 0.5;
};

struct SegmentationScore {
  int n_segments = 0;    // scored ground-truth segments
  int n_detections = 0;  // detected objects
  int n_matched = 0;     // one-to-one matches (greedy by IoU)
  /// Detections that matched no segment but mostly cover unscored (small) segments or no label
  /// are not counted against precision (they are neither right nor wrong).
  int n_detections_ignored = 0;
  double precision = 0.0;                // n_matched / (n_detections - n_detections_ignored)
  double recall = 0.0;                   // n_matched / n_segments
  double median_centroid_error_m = 0.0;  // over matches, detected centroid vs labelled points'
  double mean_iou = 0.0;                 // over matches
  std::string Report() const;
};

/// Scores `graph` (built from `cloud`) against `cloud`'s labels. Needs graph.point_object for all
/// points (organized clouds, or BuilderOptions::assign_points_unorganized). Segment label l >=
/// first_object_label is one segment (mOSD: 10k+j = part j of object k-1).
Result<SegmentationScore> ScoreAgainstLabels(const SceneGraph& graph, const PointCloud& cloud,
                                             const ScoreOptions& options = {});

}  // namespace spatialcot::scenegraph
