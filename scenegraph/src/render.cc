// Scene-graph overlay drawing with Cairo.
#include "spatialcot/scenegraph/render.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

namespace spatialcot::scenegraph {
namespace {

Vector3 Palette(int id) {
  static const double kColours[][3] = {{0.90, 0.10, 0.10}, {0.10, 0.60, 0.95}, {0.10, 0.80, 0.20},
                                       {0.95, 0.70, 0.05}, {0.70, 0.20, 0.90}, {0.05, 0.85, 0.85},
                                       {0.95, 0.40, 0.70}, {0.55, 0.35, 0.10}, {0.60, 0.90, 0.20},
                                       {0.20, 0.20, 0.80}};
  const auto& c = kColours[id % 10];
  return {c[0], c[1], c[2]};
}

void Label(cairo_t* cr, double x, double y, const std::string& text, const Vector3& colour) {
  cairo_set_font_size(cr, 14);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  cairo_set_source_rgba(cr, 0, 0, 0, 0.7);
  cairo_rectangle(cr, x - ext.width / 2 - 3, y - ext.height / 2 - 3, ext.width + 6, ext.height + 6);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, colour.x(), colour.y(), colour.z());
  cairo_move_to(cr, x - ext.width / 2 - ext.x_bearing, y - ext.height / 2 - ext.y_bearing);
  cairo_show_text(cr, text.c_str());
}

void Arrow(cairo_t* cr, const Vector2& a, const Vector2& b) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_set_line_width(cr, 2);
  cairo_move_to(cr, a.x(), a.y());
  cairo_line_to(cr, b.x(), b.y());
  cairo_stroke(cr);
  const Vector2 d = (b - a).normalized();
  const Vector2 nrm(-d.y(), d.x());
  const Vector2 p1 = b - 10 * d + 5 * nrm, p2 = b - 10 * d - 5 * nrm;
  cairo_move_to(cr, b.x(), b.y());
  cairo_line_to(cr, p1.x(), p1.y());
  cairo_line_to(cr, p2.x(), p2.y());
  cairo_close_path(cr);
  cairo_fill(cr);
}

}  // namespace

Result<ImageRgb8> RenderSceneGraph(const SceneGraph& graph, const PointCloud& cloud) {
  const bool organized = cloud.organized() && !graph.point_object.empty() &&
                         graph.point_object.size() == cloud.points.size();
  const int W = organized ? cloud.width : 800;
  const int H = organized ? cloud.height : 600;
  if (W <= 0 || H <= 0) return InvalidArgumentError("nothing to draw: empty cloud");
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, H), &cairo_surface_destroy);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> ctx(cairo_create(surface.get()),
                                                         &cairo_destroy);
  cairo_t* cr = ctx.get();
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_paint(cr);
  cairo_surface_flush(surface.get());
  std::vector<Vector2> anchor(graph.objects.size(), Vector2::Zero());
  std::vector<int> anchor_n(graph.objects.size(), 0);
  auto index_of = [&](int id) -> int {
    for (size_t i = 0; i < graph.objects.size(); ++i) {
      if (graph.objects[i].id == id) return static_cast<int>(i);
    }
    return -1;
  };
  const Isometry3 X_SF = graph.support.X_FS.inverse();
  // Top view mapping for unorganized clouds.
  double s_min_x = -0.5, s_min_y = -0.5, scale = 1;
  if (!organized) {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    auto grow = [&](const Vector2& p) {
      x0 = std::min(x0, p.x());
      x1 = std::max(x1, p.x());
      y0 = std::min(y0, p.y());
      y1 = std::max(y1, p.y());
    };
    for (const auto& p : graph.support.hull_S) grow(p);
    for (const auto& o : graph.objects) {
      for (const auto& p : o.footprint_S) grow(p);
    }
    if (x0 > x1) x0 = -0.5, x1 = 0.5, y0 = -0.5, y1 = 0.5;
    scale = 0.9 * std::min(W / std::max(x1 - x0, 1e-3), H / std::max(y1 - y0, 1e-3));
    s_min_x = 0.5 * (x0 + x1) - 0.5 * W / scale;
    s_min_y = 0.5 * (y0 + y1) - 0.5 * H / scale;
  }
  auto to_img = [&](const Vector2& p_S) {
    return Vector2((p_S.x() - s_min_x) * scale, H - (p_S.y() - s_min_y) * scale);
  };
  unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  if (organized) {
    for (int v = 0; v < H; ++v) {
      for (int u = 0; u < W; ++u) {
        const size_t i = size_t(v) * W + u;
        const auto& p = cloud.points[i];
        const bool valid = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
        Vector3 c = valid ? Vector3(p.r, p.g, p.b) / 255.0 : Vector3(0.05, 0.05, 0.05);
        const int id = graph.point_object[i];
        if (id >= 0) {
          const int k = index_of(id);
          if (k >= 0) {
            c = 0.45 * c + 0.55 * Palette(id);
            anchor[k] += Vector2(u + 0.5, v + 0.5);
            ++anchor_n[k];
          }
        } else if (id == -1) {
          c = 0.7 * c + 0.3 * Vector3(0.3, 0.3, 0.6);
        }
        uint32_t* px = reinterpret_cast<uint32_t*>(data + size_t(v) * stride) + u;
        *px = (uint32_t(std::clamp(c.x(), 0.0, 1.0) * 255) << 16) |
              (uint32_t(std::clamp(c.y(), 0.0, 1.0) * 255) << 8) |
              uint32_t(std::clamp(c.z(), 0.0, 1.0) * 255);
      }
    }
    cairo_surface_mark_dirty(surface.get());
    for (size_t k = 0; k < anchor.size(); ++k) {
      if (anchor_n[k] > 0) anchor[k] /= anchor_n[k];
    }
  } else {
    // Points (subsampled) in the top view.
    const size_t step = std::max<size_t>(1, cloud.points.size() / 100000);
    for (size_t i = 0; i < cloud.points.size(); i += step) {
      const auto& p = cloud.points[i];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      const Vector3 s = X_SF * Vector3(p.x, p.y, p.z);
      const Vector2 q = to_img({s.x(), s.y()});
      cairo_set_source_rgb(cr, p.r / 255.0, p.g / 255.0, p.b / 255.0);
      cairo_rectangle(cr, q.x(), q.y(), 1.5, 1.5);
      cairo_fill(cr);
    }
    auto poly = [&](const Polygon2& pg, const Vector3& colour, double width) {
      if (pg.size() < 2) return;
      cairo_set_source_rgb(cr, colour.x(), colour.y(), colour.z());
      cairo_set_line_width(cr, width);
      for (size_t i = 0; i < pg.size(); ++i) {
        const Vector2 q = to_img(pg[i]);
        if (i == 0) {
          cairo_move_to(cr, q.x(), q.y());
        } else {
          cairo_line_to(cr, q.x(), q.y());
        }
      }
      cairo_close_path(cr);
      cairo_stroke(cr);
    };
    poly(graph.support.hull_S, Vector3(0.5, 0.5, 0.9), 1.5);
    for (size_t k = 0; k < graph.objects.size(); ++k) {
      const auto& o = graph.objects[k];
      poly(o.footprint_S, Palette(o.id), 2.5);
      anchor[k] = to_img(o.footprint_pose_S.p());
      anchor_n[k] = 1;
    }
  }
  std::vector<std::string> legend;
  for (const auto& r : graph.relations) {
    if (r.relation != "on" || r.object < 0) continue;
    const int a = index_of(r.subject), b = index_of(r.object);
    if (a >= 0 && b >= 0 && anchor_n[a] && anchor_n[b]) Arrow(cr, anchor[a], anchor[b]);
    legend.push_back(std::to_string(r.subject) + " on " + std::to_string(r.object));
  }
  for (size_t k = 0; k < graph.objects.size(); ++k) {
    if (!anchor_n[k]) continue;
    const auto& o = graph.objects[k];
    std::string text = std::to_string(o.id);
    if (!o.category.empty()) text += " " + o.category;
    Label(cr, anchor[k].x(), anchor[k].y(), text, Palette(o.id));
  }
  cairo_set_font_size(cr, 13);
  double y = 18;
  const std::string head = std::to_string(graph.objects.size()) + " objects, support " +
                           std::to_string(graph.support.n_inliers) + " pts";
  for (const std::string& line : [&] {
         std::vector<std::string> l{head};
         l.insert(l.end(), legend.begin(), legend.end());
         return l;
       }()) {
    cairo_set_source_rgba(cr, 0, 0, 0, 0.6);
    cairo_rectangle(cr, 4, y - 13, 8 * line.size() + 8, 17);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_move_to(cr, 8, y);
    cairo_show_text(cr, line.c_str());
    y += 18;
  }
  cairo_surface_flush(surface.get());
  ImageRgb8 image(W, H);
  for (int v = 0; v < H; ++v) {
    const uint32_t* row = reinterpret_cast<const uint32_t*>(data + size_t(v) * stride);
    for (int u = 0; u < W; ++u) {
      uint8_t* px = image.at(u, v);
      px[0] = (row[u] >> 16) & 0xff;
      px[1] = (row[u] >> 8) & 0xff;
      px[2] = row[u] & 0xff;
    }
  }
  return image;
}

}  // namespace spatialcot::scenegraph
