#include "spatialcot/core/words.h"

#include <cctype>

namespace spatialcot {

std::string NormalizeWords(std::string_view text) {
  std::string out;
  bool space = false;
  for (char c : text) {
    if (c == '_') c = ' ';
    if (std::isspace(static_cast<unsigned char>(c))) {
      space = !out.empty();
      continue;
    }
    if (space) out.push_back(' ');
    space = false;
    out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  return out;
}

std::string TypeWords(std::string_view type) {
  std::string spaced;
  for (size_t i = 0; i < type.size(); ++i) {
    const auto c = static_cast<unsigned char>(type[i]);
    // A capital starts a word after a lower-case letter or digit ("AlarmClock"), or before a
    // lower-case letter after capitals ("TVStand" -> "TV Stand").
    const bool upper = std::isupper(c) != 0;
    const bool after_lower = i > 0 && (std::islower(static_cast<unsigned char>(type[i - 1])) ||
                                       std::isdigit(static_cast<unsigned char>(type[i - 1])));
    const bool before_lower = i > 0 && i + 1 < type.size() &&
                              std::isupper(static_cast<unsigned char>(type[i - 1])) &&
                              std::islower(static_cast<unsigned char>(type[i + 1]));
    if (upper && (after_lower || before_lower)) spaced.push_back(' ');
    spaced.push_back(type[i]);
  }
  return NormalizeWords(spaced);
}

}  // namespace spatialcot
