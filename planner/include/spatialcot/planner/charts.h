// Bar charts for evaluation reports (Cairo inside), written as plain RGB images.
#pragma once

#include <string>
#include <vector>

#include "spatialcot/core/image.h"

namespace spatialcot::planner {

/// A grouped bar chart: one group per category on the x axis, one bar per series in each group.
struct BarChart {
  std::string title;
  std::string y_label;
  std::vector<std::string> groups;  // x axis categories
  std::vector<std::string> series;  // legend entries
  /// values[s][g], in [0, y_max]; NaN draws no bar.
  std::vector<std::vector<double>> values;
  double y_max = 1.0;
  int width_px = 900;
  int height_px = 480;
};

/// Renders the chart. Throws std::invalid_argument when `values` does not match series x groups.
ImageRgb8 RenderBarChart(const BarChart& chart);

}  // namespace spatialcot::planner
