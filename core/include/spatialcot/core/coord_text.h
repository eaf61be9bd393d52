// The paper's coordinate text: a point is "(x, y)" with x, y normalized image coordinates in
// [0, 1] (origin top-left, x right, y down), written with two decimals (three where a prompt asks);
// a list is "[(x1, y1), (x2, y2)]".
//
// Parsing rules (strict; no guessing):
//  - surrounding white space is ignored; inside, spaces may follow "(", "," and precede ")";
//  - numbers are plain decimals: digits with an optional fraction ("0.5", ".5", "1", "1.00");
//    a sign, exponent, thousands separator or trailing text is an error; "nan"/"inf" are errors;
//  - each coordinate must lie in [0, 1];
//  - full-width punctuation, as Chinese-trained models emit it, is accepted when
//    CoordParseOptions::accept_full_width is true (the default): "（" U+FF08, "）" U+FF09,
//    "，" U+FF0C and the ideographic space U+3000 read as "(", ")", "," and " ". Full-width
//    digits and brackets ("［", "］") are always rejected;
//  - a list needs at least one point unless allow_empty_list is set.
// Every error is kInvalidArgument (syntax) or kOutOfRange (a value outside [0, 1]), with the byte
// offset and what was expected.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "spatialcot/core/geometry.h"
#include "spatialcot/core/status.h"

namespace spatialcot {

struct CoordParseOptions {
  bool accept_full_width = true;
  bool allow_empty_list = false;
};

/// "0.81" for decimals = 2. Throws std::invalid_argument for a non-finite value or decimals
/// outside [0, 6].
std::string FormatCoordinate(double value, int decimals = 2);
/// "(0.81, 0.90)". Throws std::invalid_argument when a coordinate is outside [0, 1] or not
/// finite: clamp first (see ClampToImage) when a projection may leave the image.
std::string FormatPoint(const Vector2& xy_norm, int decimals = 2);
/// "[(0.12, 0.31), (0.31, 0.35)]"; "[]" for an empty list.
std::string FormatPointList(const std::vector<Vector2>& points_norm, int decimals = 2);
/// Clamps both coordinates into [0, 1].
Vector2 ClampToImage(const Vector2& xy_norm);

/// Parses exactly one point (the whole text).
Result<Vector2> ParsePoint(std::string_view text, const CoordParseOptions& options = {});
/// Parses exactly one list of points (the whole text).
Result<std::vector<Vector2>> ParsePointList(std::string_view text,
                                            const CoordParseOptions& options = {});
/// Replaces the accepted full-width punctuation (see above) with ASCII; other bytes unchanged.
std::string NormalizeFullWidthPunctuation(std::string_view text);

}  // namespace spatialcot
