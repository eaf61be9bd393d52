// What both evaluations' reports and progress output share (tabletop eval.cc, object-goal
// objectnav_eval.cc / objectnav_report.cc). Private to the planner.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "spatialcot/core/image.h"

namespace spatialcot::planner {

/// The images in a grid of up to `columns` across, each in a cell of the largest width and
/// height, padded with white; a 1 x 1 white image when there is none.
ImageRgb8 TileImages(const std::vector<ImageRgb8>& images, int columns);

/// The progress bar on stderr: "[####    ] done/total episodes  label".
void PrintProgress(size_t done, size_t total, const std::string& label);

}  // namespace spatialcot::planner
