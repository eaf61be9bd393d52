// Top-down pictures of house maps with Cairo (docs/sim.md, "House world").
#include "spatialcot/sim/house_map_image.h"

#include <cairo.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace spatialcot::sim {
namespace {

using Rgb = std::array<uint8_t, 3>;

constexpr Rgb kOutside = {64, 64, 64};
constexpr Rgb kWall = {20, 20, 20};
constexpr Rgb kDoor = {226, 116, 24};
constexpr Rgb kWindow = {90, 170, 230};
constexpr Rgb kObject = {118, 104, 92};
constexpr Rgb kHighObject = {150, 150, 150};
// Cells of a room the robot cannot stand on: the room colour times this.
constexpr double kBlockedShade = 0.68;

// Image coordinates of a floor point: x right, z up.
struct Frame {
  Vector2 origin_F;  // the grid corner
  double top_z_m = 0.0;
  double ppm = 1.0;
  Vector2 Pixel(const Vector2& p_F) const {
    return {(p_F.x() - origin_F.x()) * ppm, (top_z_m - p_F.y()) * ppm};
  }
};

void SetColour(cairo_t* cr, const Rgb& c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c[0] / 255.0, c[1] / 255.0, c[2] / 255.0, alpha);
}

// The floor: one rectangle per cell in its room's colour (shaded when not navigable).
void DrawCells(cairo_t* cr, const HouseMap& map, const Frame& f) {
  const double s = map.grid().resolution_m * f.ppm;
  for (int row = 0; row < map.height(); ++row) {
    for (int col = 0; col < map.width(); ++col) {
      const int room = map.RoomAt({col, row});
      Rgb c = kOutside;
      if (room >= 0) {
        c = RoomTypeColour(map.house().rooms[static_cast<size_t>(room)].type);
        if (!map.IsNavigable(solvers::GridCell{col, row})) {
          for (uint8_t& k : c) k = static_cast<uint8_t>(std::lround(k * kBlockedShade));
        }
      }
      SetColour(cr, c);
      const Vector2 corner =
          f.Pixel(map.CellCentre({col, row}) - Vector2::Constant(0.5 * map.grid().resolution_m));
      cairo_rectangle(cr, corner.x(), corner.y() - s, s, s);
      cairo_fill(cr);
    }
  }
}

void PolygonPath(cairo_t* cr, const Polygon2& polygon, const Frame& f) {
  cairo_new_path(cr);
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Vector2 p = f.Pixel(polygon[i]);
    if (i == 0)
      cairo_move_to(cr, p.x(), p.y());
    else
      cairo_line_to(cr, p.x(), p.y());
  }
  cairo_close_path(cr);
}

void Line(cairo_t* cr, const Vector2& a_F, const Vector2& b_F, const Frame& f, double width,
          const Rgb& c) {
  const Vector2 a = f.Pixel(a_F), b = f.Pixel(b_F);
  SetColour(cr, c);
  cairo_set_line_width(cr, width);
  cairo_new_path(cr);
  cairo_move_to(cr, a.x(), a.y());
  cairo_line_to(cr, b.x(), b.y());
  cairo_stroke(cr);
}

// Objects: those in the robot's height band filled, others (wall-mounted) outlined.
void DrawObjects(cairo_t* cr, const HouseMap& map, const Frame& f) {
  const House& house = map.house();
  for (const HouseObject& o : house.objects) {
    const bool blocks = ObjectBlocksRobot(o, map.options());
    PolygonPath(cr, o.Footprint(), f);
    if (blocks) {
      SetColour(cr, o.parent >= 0 ? kHighObject : kObject, 0.85);
      cairo_fill_preserve(cr);
    }
    SetColour(cr, kWall, blocks ? 0.9 : 0.5);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
  }
}

// Walls (their blocking pieces), then windows and doors over their openings.
void DrawWalls(cairo_t* cr, const HouseMap& map, const Frame& f) {
  const double w = std::max(2.0, 0.06 * f.ppm);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_SQUARE);
  for (const auto& [a, b] : map.blocking_wall_segments()) Line(cr, a, b, f, w, kWall);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  for (const HouseWall& wall : map.house().walls) {
    for (const WallOpening& o : wall.openings) {
      if (o.kind == OpeningKind::kWindow)
        Line(cr, wall.PointAt(o.start_m), wall.PointAt(o.end_m), f, 0.6 * w, kWindow);
    }
  }
  for (const HouseDoor& d : map.house().doors) Line(cr, d.start_F, d.end_F, f, 1.6 * w, kDoor);
}

void DrawLabels(cairo_t* cr, const HouseMap& map, const Frame& f) {
  const std::vector<double> area = map.NavigableAreaByRoomM2();
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, std::max(10.0, 0.3 * f.ppm));
  for (size_t r = 0; r < map.house().rooms.size(); ++r) {
    const HouseRoom& room = map.house().rooms[r];
    char text[160];
    std::snprintf(text, sizeof(text), "%s %.1f m2", room.type.c_str(), area[r]);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, text, &ext);
    const Vector2 c = f.Pixel(PolygonCentroid(room.floor_F));
    cairo_new_path(cr);
    cairo_move_to(cr, c.x() - 0.5 * ext.width, c.y() + 0.5 * ext.height);
    cairo_text_path(cr, text);
    SetColour(cr, {255, 255, 255}, 0.85);
    cairo_set_line_width(cr, 3.0);
    cairo_stroke_preserve(cr);
    SetColour(cr, kWall);
    cairo_fill(cr);
  }
}

ImageRgb8 ToImage(cairo_surface_t* surface, int width, int height) {
  cairo_surface_flush(surface);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  ImageRgb8 out(width, height);
  for (int v = 0; v < height; ++v) {
    const auto* row = reinterpret_cast<const uint32_t*>(data + size_t(v) * stride);
    for (int u = 0; u < width; ++u) {
      uint8_t* p = out.at(u, v);
      p[0] = (row[u] >> 16) & 0xff;
      p[1] = (row[u] >> 8) & 0xff;
      p[2] = row[u] & 0xff;
    }
  }
  return out;
}

}  // namespace

void HouseMapImageOptions::Validate() const {
  if (!(pixels_per_m > 0 && pixels_per_m <= 1000))
    throw std::invalid_argument("HouseMapImageOptions: pixels_per_m must be in (0, 1000]");
}

Rgb RoomTypeColour(const std::string& room_type) {
  if (room_type == "Kitchen") return {250, 214, 150};
  if (room_type == "LivingRoom") return {168, 208, 240};
  if (room_type == "Bedroom") return {204, 184, 232};
  if (room_type == "Bathroom") return {158, 222, 196};
  return {222, 222, 200};
}

ImageRgb8 DrawHouseMap(const HouseMap& map, const HouseMapImageOptions& options) {
  options.Validate();
  const solvers::OccupancyGrid& g = map.grid();
  Frame f;
  f.origin_F = g.origin_m;
  f.top_z_m = g.origin_m.y() + g.height * g.resolution_m;
  f.ppm = options.pixels_per_m;
  const int width = std::max(1, static_cast<int>(std::lround(g.width * g.resolution_m * f.ppm)));
  const int height = std::max(1, static_cast<int>(std::lround(g.height * g.resolution_m * f.ppm)));
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  cairo_t* cr = cairo_create(surface);
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
  DrawCells(cr, map, f);
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
  if (options.objects) DrawObjects(cr, map, f);
  DrawWalls(cr, map, f);
  if (options.labels) DrawLabels(cr, map, f);
  ImageRgb8 out = ToImage(surface, width, height);
  cairo_destroy(cr);
  cairo_surface_destroy(surface);
  return out;
}

}  // namespace spatialcot::sim
