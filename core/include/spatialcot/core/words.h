// Words as the project compares them: one normalizer for category names, labels in answers and
// instruction text.
#pragma once

#include <string>
#include <string_view>

namespace spatialcot {

/// Lower case (ASCII), underscores as spaces, runs of white space collapsed to one space, trimmed:
/// "  Cutting_Board " -> "cutting board".
std::string NormalizeWords(std::string_view text);

/// A type name as words: CamelCase split, then NormalizeWords: "AlarmClock" -> "alarm clock",
/// "LivingRoom" -> "living room", "TV_Stand" -> "tv stand".
std::string TypeWords(std::string_view type);

}  // namespace spatialcot
