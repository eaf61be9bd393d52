#include "report_util.h"

#include <algorithm>
#include <cstdio>

namespace spatialcot::planner {

ImageRgb8 TileImages(const std::vector<ImageRgb8>& images, int columns) {
  if (images.empty()) return ImageRgb8(1, 1, 255);
  int w = 0, h = 0;
  for (const ImageRgb8& im : images) {
    w = std::max(w, im.width);
    h = std::max(h, im.height);
  }
  const int cols = std::min<int>(columns, static_cast<int>(images.size()));
  const int rows = (static_cast<int>(images.size()) + cols - 1) / cols;
  ImageRgb8 out(cols * w, rows * h, 255);
  for (size_t i = 0; i < images.size(); ++i) {
    const int ox = static_cast<int>(i % cols) * w, oy = static_cast<int>(i / cols) * h;
    for (int v = 0; v < images[i].height; ++v) {
      for (int u = 0; u < images[i].width; ++u) {
        const uint8_t* s = images[i].at(u, v);
        uint8_t* d = out.at(ox + u, oy + v);
        d[0] = s[0];
        d[1] = s[1];
        d[2] = s[2];
      }
    }
  }
  return out;
}

void PrintProgress(size_t done, size_t total, const std::string& label) {
  const int width = 30;
  const int filled = static_cast<int>(width * done / std::max<size_t>(total, 1));
  std::fprintf(stderr, "\r[%s%s] %zu/%zu episodes  %-28s", std::string(filled, '#').c_str(),
               std::string(width - filled, ' ').c_str(), done, total, label.c_str());
  std::fflush(stderr);
}

}  // namespace spatialcot::planner
