#include "spatialcot/planner/charts.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace spatialcot::planner {
namespace {
constexpr double kPalette[][3] = {{0.20, 0.42, 0.69}, {0.89, 0.47, 0.16}, {0.30, 0.63, 0.30},
                                  {0.80, 0.25, 0.25}, {0.55, 0.40, 0.70}, {0.55, 0.35, 0.30},
                                  {0.85, 0.45, 0.70}, {0.50, 0.50, 0.50}};

void CenteredText(cairo_t* cr, double x, double y, const std::string& s) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, x - e.width / 2 - e.x_bearing, y);
  cairo_show_text(cr, s.c_str());
}
}  // namespace

ImageRgb8 RenderBarChart(const BarChart& c) {
  if (c.values.size() != c.series.size()) {
    throw std::invalid_argument("RenderBarChart: values must have one row per series");
  }
  for (const auto& row : c.values) {
    if (row.size() != c.groups.size()) {
      throw std::invalid_argument("RenderBarChart: each values row must have one entry per group");
    }
  }
  if (!(c.y_max > 0.0)) throw std::invalid_argument("RenderBarChart: y_max must be positive");
  const int w = c.width_px, h = c.height_px;
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);

  const double left = 70, right = 20 + 170, top = 50, bottom = 60;
  const double pw = w - left - right, ph = h - top - bottom;
  // Title.
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_font_size(cr, 17);
  CenteredText(cr, left + pw / 2, 30, c.title);
  // Grid and y ticks.
  cairo_set_font_size(cr, 12);
  for (int i = 0; i <= 5; ++i) {
    const double v = c.y_max * i / 5.0;
    const double y = top + ph - ph * i / 5.0;
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_set_line_width(cr, 1);
    cairo_move_to(cr, left, y);
    cairo_line_to(cr, left + pw, y);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.2f", v);
    cairo_move_to(cr, left - 40, y + 4);
    cairo_show_text(cr, buf);
  }
  // Y label, rotated.
  cairo_save(cr);
  cairo_move_to(cr, 18, top + ph / 2 + 40);
  cairo_rotate(cr, -M_PI / 2);
  cairo_show_text(cr, c.y_label.c_str());
  cairo_restore(cr);
  // Bars.
  const size_t ng = c.groups.size(), ns = c.series.size();
  const double gw = ng ? pw / ng : pw;
  const double bw = ns ? 0.8 * gw / ns : 0;
  for (size_t g = 0; g < ng; ++g) {
    for (size_t s = 0; s < ns; ++s) {
      const double v = c.values[s][g];
      if (std::isnan(v)) continue;
      const double bh = ph * std::clamp(v / c.y_max, 0.0, 1.0);
      const double x = left + g * gw + 0.1 * gw + s * bw;
      const auto& col = kPalette[s % 8];
      cairo_set_source_rgb(cr, col[0], col[1], col[2]);
      cairo_rectangle(cr, x, top + ph - bh, bw * 0.92, bh);
      cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    CenteredText(cr, left + g * gw + gw / 2, top + ph + 20, c.groups[g]);
  }
  // Axes.
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.5);
  cairo_move_to(cr, left, top);
  cairo_line_to(cr, left, top + ph);
  cairo_line_to(cr, left + pw, top + ph);
  cairo_stroke(cr);
  // Legend.
  for (size_t s = 0; s < ns; ++s) {
    const auto& col = kPalette[s % 8];
    const double y = top + 10 + 22 * s;
    cairo_set_source_rgb(cr, col[0], col[1], col[2]);
    cairo_rectangle(cr, left + pw + 15, y, 14, 14);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, left + pw + 35, y + 12);
    cairo_show_text(cr, c.series[s].c_str());
  }
  cairo_surface_flush(surface);

  ImageRgb8 image(w, h);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const uint32_t px = *reinterpret_cast<const uint32_t*>(data + v * stride + 4 * u);
      uint8_t* out = image.at(u, v);
      out[0] = (px >> 16) & 0xFF;
      out[1] = (px >> 8) & 0xFF;
      out[2] = px & 0xFF;
    }
  }
  cairo_destroy(cr);
  cairo_surface_destroy(surface);
  return image;
}

}  // namespace spatialcot::planner
