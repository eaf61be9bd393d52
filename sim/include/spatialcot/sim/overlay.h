// Annotations drawn on an observation with Cairo, like the paper's figures: candidate points,
// refined points, move arrows, object labels, a title. Coordinates are normalized image
// coordinates (x right, y down, [0, 1]).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "spatialcot/core/geometry.h"
#include "spatialcot/core/image.h"

namespace spatialcot::sim {

class Overlay {
 public:
  explicit Overlay(const ImageRgb8& base);
  ~Overlay();
  Overlay(const Overlay&) = delete;
  Overlay& operator=(const Overlay&) = delete;

  /// A filled dot with a white rim, and an optional label beside it.
  void Point(const Vector2& xy_norm, std::array<uint8_t, 3> rgb, const std::string& label = "");
  /// A line with an arrow head at `to_norm`.
  void Arrow(const Vector2& from_norm, const Vector2& to_norm, std::array<uint8_t, 3> rgb);
  /// Text with a dark halo, its left baseline at xy_norm.
  void Text(const Vector2& xy_norm, const std::string& text, std::array<uint8_t, 3> rgb);
  /// A banner across the top of the image.
  void Title(const std::string& title);
  /// The annotated image. The overlay may not be used afterwards.
  ImageRgb8 Finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace spatialcot::sim
