#include "spatialcot/sim/overlay.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace spatialcot::sim {

struct Overlay::Impl {
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = nullptr;
  int width = 0;
  int height = 0;
  bool finished = false;

  double Scale() const { return std::max(1.0, height / 480.0); }
  void Colour(std::array<uint8_t, 3> rgb, double alpha = 1.0) const {
    cairo_set_source_rgba(cr, rgb[0] / 255.0, rgb[1] / 255.0, rgb[2] / 255.0, alpha);
  }
  void Check() const {
    if (finished) throw std::logic_error("Overlay: used after Finish()");
  }
};

Overlay::Overlay(const ImageRgb8& base) : impl_(std::make_unique<Impl>()) {
  if (base.width <= 0 || base.height <= 0 ||
      base.data.size() != size_t(base.width) * base.height * 3)
    throw std::invalid_argument("Overlay: the base image is empty or inconsistent");
  impl_->width = base.width;
  impl_->height = base.height;
  impl_->surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, base.width, base.height);
  cairo_surface_flush(impl_->surface);
  unsigned char* data = cairo_image_surface_get_data(impl_->surface);
  const int stride = cairo_image_surface_get_stride(impl_->surface);
  for (int v = 0; v < base.height; ++v) {
    auto* row = reinterpret_cast<uint32_t*>(data + size_t(v) * stride);
    for (int u = 0; u < base.width; ++u) {
      const uint8_t* p = base.at(u, v);
      row[u] = (uint32_t(p[0]) << 16) | (uint32_t(p[1]) << 8) | uint32_t(p[2]);
    }
  }
  cairo_surface_mark_dirty(impl_->surface);
  impl_->cr = cairo_create(impl_->surface);
  cairo_select_font_face(impl_->cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
}

Overlay::~Overlay() {
  if (impl_->cr) cairo_destroy(impl_->cr);
  if (impl_->surface) cairo_surface_destroy(impl_->surface);
}

void Overlay::Point(const Vector2& xy, std::array<uint8_t, 3> rgb, const std::string& label) {
  impl_->Check();
  cairo_t* cr = impl_->cr;
  const double s = impl_->Scale();
  const double u = xy.x() * impl_->width, v = xy.y() * impl_->height;
  cairo_new_path(cr);
  cairo_arc(cr, u, v, 5.0 * s, 0, 2 * M_PI);
  impl_->Colour(rgb);
  cairo_fill_preserve(cr);
  cairo_set_line_width(cr, 1.5 * s);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_stroke(cr);
  if (!label.empty())
    Text(Vector2(xy.x() + 8.0 * s / impl_->width, xy.y() - 6.0 * s / impl_->height), label, rgb);
}

void Overlay::Arrow(const Vector2& from, const Vector2& to, std::array<uint8_t, 3> rgb) {
  impl_->Check();
  cairo_t* cr = impl_->cr;
  const double s = impl_->Scale();
  const Vector2 a(from.x() * impl_->width, from.y() * impl_->height);
  const Vector2 b(to.x() * impl_->width, to.y() * impl_->height);
  const Vector2 d = b - a;
  const double len = d.norm();
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  // Dark outline, then the colour.
  for (int pass = 0; pass < 2; ++pass) {
    cairo_set_line_width(cr, (pass == 0 ? 5.0 : 3.0) * s);
    if (pass == 0) {
      cairo_set_source_rgba(cr, 0, 0, 0, 0.6);
    } else {
      impl_->Colour(rgb);
    }
    cairo_new_path(cr);
    cairo_move_to(cr, a.x(), a.y());
    cairo_line_to(cr, b.x(), b.y());
    cairo_stroke(cr);
    if (len > 1e-6) {
      const Vector2 dir = d / len;
      const Vector2 n(-dir.y(), dir.x());
      const double head = 12.0 * s;
      const Vector2 base = b - head * dir;
      cairo_new_path(cr);
      cairo_move_to(cr, b.x(), b.y());
      cairo_line_to(cr, base.x() + 0.5 * head * n.x(), base.y() + 0.5 * head * n.y());
      cairo_line_to(cr, base.x() - 0.5 * head * n.x(), base.y() - 0.5 * head * n.y());
      cairo_close_path(cr);
      if (pass == 0) {
        cairo_stroke_preserve(cr);
      }
      cairo_fill(cr);
    }
  }
}

void Overlay::Text(const Vector2& xy, const std::string& text, std::array<uint8_t, 3> rgb) {
  impl_->Check();
  cairo_t* cr = impl_->cr;
  const double s = impl_->Scale();
  cairo_set_font_size(cr, 13.0 * s);
  cairo_new_path(cr);
  cairo_move_to(cr, xy.x() * impl_->width, xy.y() * impl_->height);
  cairo_text_path(cr, text.c_str());
  cairo_set_line_width(cr, 3.0 * s);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_source_rgba(cr, 0, 0, 0, 0.75);
  cairo_stroke_preserve(cr);
  impl_->Colour(rgb);
  cairo_fill(cr);
}

void Overlay::Title(const std::string& title) {
  impl_->Check();
  cairo_t* cr = impl_->cr;
  const double s = impl_->Scale();
  const double h = 24.0 * s;
  cairo_new_path(cr);
  cairo_rectangle(cr, 0, 0, impl_->width, h);
  cairo_set_source_rgba(cr, 0, 0, 0, 0.6);
  cairo_fill(cr);
  cairo_set_font_size(cr, 14.0 * s);
  cairo_move_to(cr, 8.0 * s, 17.0 * s);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_show_text(cr, title.c_str());
}

ImageRgb8 Overlay::Finish() {
  impl_->Check();
  impl_->finished = true;
  cairo_surface_flush(impl_->surface);
  const unsigned char* data = cairo_image_surface_get_data(impl_->surface);
  const int stride = cairo_image_surface_get_stride(impl_->surface);
  ImageRgb8 out(impl_->width, impl_->height);
  for (int v = 0; v < out.height; ++v) {
    const auto* row = reinterpret_cast<const uint32_t*>(data + size_t(v) * stride);
    for (int u = 0; u < out.width; ++u) {
      uint8_t* p = out.at(u, v);
      p[0] = static_cast<uint8_t>((row[u] >> 16) & 0xff);
      p[1] = static_cast<uint8_t>((row[u] >> 8) & 0xff);
      p[2] = static_cast<uint8_t>(row[u] & 0xff);
    }
  }
  return out;
}

}  // namespace spatialcot::sim
