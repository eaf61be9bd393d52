#include "spatialcot/vlm/parse.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "spatialcot/core/coord_text.h"
#include "spatialcot/core/tabletop.h"

namespace spatialcot::vlm {
namespace {

using Json = nlohmann::json;

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f'; }

std::string Trim(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && IsSpace(s[b])) ++b;
  while (e > b && IsSpace(s[e - 1])) --e;
  return std::string(s.substr(b, e - b));
}

/// Strips white space, quotes, brackets, markdown and trailing punctuation from both ends.
std::string StripDecoration(std::string_view s) {
  const std::string_view kChars = " \t\r\n\"'`*[]{}<>.!,;:";
  size_t b = 0, e = s.size();
  while (b < e && kChars.find(s[b]) != std::string_view::npos) ++b;
  while (e > b && kChars.find(s[e - 1]) != std::string_view::npos) --e;
  return std::string(s.substr(b, e - b));
}

std::string Abbreviate(std::string_view s, size_t max_len = 80) {
  std::string t = Trim(s);
  for (char& c : t)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  if (t.size() > max_len) t = t.substr(0, max_len - 3) + "...";
  return "'" + t + "'";
}

/// Full-width punctuation to ASCII, CRLF to LF, code-fence lines, bold markers and backticks
/// removed.
std::string Clean(const std::string& text) {
  const std::string normalized = NormalizeFullWidthPunctuation(text);
  std::string out;
  out.reserve(normalized.size());
  size_t i = 0;
  while (i < normalized.size()) {
    size_t eol = normalized.find('\n', i);
    if (eol == std::string::npos) eol = normalized.size();
    std::string_view line(normalized.data() + i, eol - i);
    const std::string trimmed = Trim(line);
    if (trimmed.rfind("```", 0) != 0) {
      for (size_t k = 0; k < line.size(); ++k) {
        const char c = line[k];
        if (c == '\r' || c == '`') continue;
        if (c == '*' && k + 1 < line.size() && line[k + 1] == '*') {
          ++k;
          continue;
        }
        out.push_back(c);
      }
      out.push_back('\n');
    }
    i = eol + 1;
  }
  return out;
}

enum class LabelKind { kThought, kAction, kAnswer, kPlan, kRelations };

struct LabelDef {
  const char* word;
  LabelKind kind;
};

// Longest first so that "thoughts" wins over "thought" and "final answer" over "answer".
constexpr LabelDef kLabels[] = {
    {"final answer", LabelKind::kAnswer}, {"next action", LabelKind::kAction},
    {"thoughts", LabelKind::kThought},    {"thought", LabelKind::kThought},
    {"reasoning", LabelKind::kThought},   {"rationale", LabelKind::kThought},
    {"relations", LabelKind::kRelations}, {"action", LabelKind::kAction},
    {"answer", LabelKind::kAnswer},       {"plan", LabelKind::kPlan},
};

struct Section {
  LabelKind kind;
  size_t label_begin;    // where the label starts
  size_t content_begin;  // after the colon
  size_t content_end = 0;
};

bool IsWordChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

/// Finds the section labels. At a line start (after markdown "#", "-", "*", ">") a label is
/// matched case-insensitively and may be a heading without colon; inside a line only a
/// capitalized Thought or Action label followed by a colon counts ("... Action: move ...").
bool EqualsIgnoreCase(std::string_view text, const char* word) {
  for (size_t k = 0; k < text.size(); ++k) {
    if (word[k] == '\0' ||
        std::tolower(static_cast<unsigned char>(text[k])) != static_cast<unsigned char>(word[k]))
      return false;
  }
  return word[text.size()] == '\0';
}

bool IsLineMarkup(char c) {
  return IsSpace(c) || c == '#' || c == '-' || c == '*' || c == '>' || c == '_';
}

std::vector<Section> FindSections(const std::string& t) {
  std::vector<Section> sections;
  // True while only white space and markdown markup precede `i` on its line.
  bool at_line_start = true;
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] == '\n') {
      at_line_start = true;
      continue;
    }
    const bool was_at_line_start = at_line_start;
    if (!IsLineMarkup(t[i])) at_line_start = false;
    if (i > 0 && IsWordChar(t[i - 1])) continue;
    if (!std::isalpha(static_cast<unsigned char>(t[i]))) continue;
    if (!was_at_line_start && !std::isupper(static_cast<unsigned char>(t[i]))) continue;
    for (const auto& def : kLabels) {
      const size_t n = std::char_traits<char>::length(def.word);
      if (i + n > t.size()) continue;
      if (!EqualsIgnoreCase(std::string_view(t).substr(i, n), def.word)) continue;
      // Inside a line only Thought and Action start a section (the paper's one-line "Thought:
      // ... Action: ..."); "my Plan: ..." or "the Answer: ..." in free text stay text.
      if (!was_at_line_start && def.kind != LabelKind::kThought && def.kind != LabelKind::kAction)
        continue;
      if (i + n < t.size() && IsWordChar(t[i + n])) continue;
      size_t j = i + n;
      while (j < t.size() && (t[j] == ' ' || t[j] == '\t' || t[j] == '*' || t[j] == '_')) ++j;
      if (j < t.size() && t[j] == ':') {
        sections.push_back({def.kind, i, j + 1});
        i = j;
        break;
      }
      // A heading ("### Action") alone on its line.
      if (was_at_line_start && (j >= t.size() || t[j] == '\n')) {
        sections.push_back({def.kind, i, j});
        i = j > i ? j - 1 : i;
        break;
      }
    }
  }
  for (size_t s = 0; s < sections.size(); ++s) {
    sections[s].content_end = s + 1 < sections.size() ? sections[s + 1].label_begin : t.size();
  }
  return sections;
}

/// A coordinate group as written, before its format is known.
struct RawPoint {
  std::string x, y;
  size_t begin = 0, end = 0;  // span in the text
  bool molmo = false;
};

bool LooksNumeric(std::string_view token) {
  const std::string t = Lower(Trim(token));
  if (t.empty()) return false;
  if (t == "nan" || t == "inf" || t == "-inf" || t == "+inf" || t == "infinity" || t == "-nan")
    return true;
  bool digit = false;
  for (char c : t) {
    if (std::isdigit(static_cast<unsigned char>(c))) {
      digit = true;
    } else if (c != '.' && c != '-' && c != '+' && c != 'e') {
      return false;
    }
  }
  return digit;
}

std::vector<std::string> Split(std::string_view s, char sep) {
  std::vector<std::string> parts;
  size_t b = 0;
  for (size_t i = 0; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == sep) {
      parts.emplace_back(s.substr(b, i - b));
      b = i + 1;
    }
  }
  return parts;
}

/// Parses `name="value"` attributes of a tag body.
std::vector<std::pair<std::string, std::string>> TagAttributes(std::string_view body) {
  std::vector<std::pair<std::string, std::string>> attrs;
  size_t i = 0;
  while (i < body.size()) {
    while (i < body.size() && !IsWordChar(body[i])) ++i;
    size_t name_b = i;
    while (i < body.size() && IsWordChar(body[i])) ++i;
    std::string name(body.substr(name_b, i - name_b));
    while (i < body.size() && body[i] == ' ') ++i;
    if (i >= body.size() || body[i] != '=') continue;
    ++i;
    while (i < body.size() && body[i] == ' ') ++i;
    std::string value;
    if (i < body.size() && (body[i] == '"' || body[i] == '\'')) {
      const char q = body[i++];
      const size_t e = body.find(q, i);
      if (e == std::string_view::npos) {
        value = std::string(body.substr(i));
        i = body.size();
      } else {
        value = std::string(body.substr(i, e - i));
        i = e + 1;
      }
    } else {
      size_t b = i;
      while (i < body.size() && !IsSpace(body[i])) ++i;
      value = std::string(body.substr(b, i - b));
    }
    attrs.emplace_back(Lower(name), value);
  }
  return attrs;
}

/// Finds every coordinate group in `text` ("(x, y)", "[x, y]", Molmo tags), in order.
Result<std::vector<RawPoint>> ScanPoints(std::string_view text) {
  std::vector<RawPoint> points;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '<') {
      const std::string head = Lower(text.substr(i, 7));
      if (head.rfind("<point", 0) != 0) continue;
      const bool plural = head.size() > 6 && head[6] == 's';
      const size_t body_b = i + (plural ? 7 : 6);
      if (!plural && body_b < text.size() && IsWordChar(text[body_b])) continue;
      const size_t close = text.find('>', body_b);
      if (close == std::string_view::npos) {
        return InvalidArgumentError("unterminated Molmo point tag " + Abbreviate(text.substr(i)));
      }
      const auto attrs = TagAttributes(text.substr(body_b, close - body_b));
      auto find = [&](const std::string& name) -> const std::string* {
        for (const auto& [n, v] : attrs)
          if (n == name) return &v;
        return nullptr;
      };
      const std::string tag(text.substr(i, close + 1 - i));
      if (!plural) {
        const std::string* x = find("x");
        const std::string* y = find("y");
        if (x == nullptr || y == nullptr) {
          return InvalidArgumentError("Molmo tag " + Abbreviate(tag) + " needs both x and y");
        }
        points.push_back({*x, *y, i, close + 1, true});
      } else {
        int count = 0;
        for (int k = 1;; ++k) {
          const std::string* x = find("x" + std::to_string(k));
          const std::string* y = find("y" + std::to_string(k));
          if (x == nullptr && y == nullptr) break;
          if (x == nullptr || y == nullptr) {
            return InvalidArgumentError("Molmo tag " + Abbreviate(tag) + " has x" +
                                        std::to_string(k) + " without y" + std::to_string(k) +
                                        " or the reverse");
          }
          points.push_back({*x, *y, i, close + 1, true});
          ++count;
        }
        if (count == 0) {
          return InvalidArgumentError("Molmo tag " + Abbreviate(tag) + " has no x1/y1 attributes");
        }
      }
      i = close;
      continue;
    }
    if (c != '(' && c != '[') continue;
    const char closer = c == '(' ? ')' : ']';
    size_t e = i + 1;
    bool nested = false;
    while (e < text.size() && text[e] != closer) {
      if (text[e] == '(' || text[e] == '[' || text[e] == '\n') {
        nested = true;
        break;
      }
      ++e;
    }
    if (nested || e >= text.size()) continue;
    const std::string_view inner = text.substr(i + 1, e - i - 1);
    const auto parts = Split(inner, ',');
    if (parts.size() < 2) {
      // "(0.5)" where a point was meant; "(1)" or "(s)" are prose.
      const std::string only = Trim(parts[0]);
      if (LooksNumeric(only) && only.find('.') != std::string::npos) {
        return InvalidArgumentError("'" + std::string(text.substr(i, e + 1 - i)) +
                                    "' has one number; expected a point (x, y)");
      }
      continue;
    }
    bool numeric = true;
    for (const auto& p : parts) numeric = numeric && LooksNumeric(p);
    if (!numeric) continue;
    const std::string group(text.substr(i, e + 1 - i));
    if (parts.size() == 4) {
      return InvalidArgumentError("'" + group +
                                  "' has four numbers (a bounding box?); expected a point (x, y)");
    }
    if (parts.size() != 2) {
      return InvalidArgumentError("'" + group + "' has " + std::to_string(parts.size()) +
                                  " numbers; expected a point (x, y)");
    }
    points.push_back({Trim(parts[0]), Trim(parts[1]), i, e + 1, false});
    i = e;
  }
  return points;
}

/// A plain decimal (optional sign for a range message), no exponent, finite.
Result<double> ParseNumber(const std::string& token, const std::string& context) {
  const std::string t = Trim(token);
  size_t k = 0;
  if (k < t.size() && (t[k] == '-' || t[k] == '+')) ++k;
  bool digits = false, dot = false, ok = k < t.size();
  for (size_t j = k; j < t.size(); ++j) {
    if (std::isdigit(static_cast<unsigned char>(t[j]))) {
      digits = true;
    } else if (t[j] == '.' && !dot) {
      dot = true;
    } else {
      ok = false;
    }
  }
  if (!ok || !digits) {
    return InvalidArgumentError("'" + t + "' in " + context +
                                " is not a plain decimal number (no exponent, NaN or infinity)");
  }
  double value = 0.0;
  const char* first = t.data() + (t[0] == '+' ? 1 : 0);
  const auto [ptr, ec] = std::from_chars(first, t.data() + t.size(), value);
  if (ec != std::errc() || ptr != t.data() + t.size() || !std::isfinite(value)) {
    return InvalidArgumentError("'" + t + "' in " + context + " is not a finite number");
  }
  return value;
}

std::string GroupText(std::string_view text, const RawPoint& p) {
  return std::string(text.substr(p.begin, p.end - p.begin));
}

/// Decides the format of an answer's points in auto mode (docs/vlm.md).
Result<CoordFormat> DetectFormat(std::string_view text, const std::vector<RawPoint>& points,
                                 const ParseOptions& options) {
  bool any_molmo = false, any_plain = false;
  for (const auto& p : points) (p.molmo ? any_molmo : any_plain) = true;
  if (any_molmo && any_plain) {
    return InvalidArgumentError(
        "the answer mixes Molmo <point> tags and (x, y) coordinates; set an explicit format");
  }
  if (any_molmo) return CoordFormat::kMolmo;
  bool any_decimal = false;
  double max_value = 0.0;
  for (const auto& p : points) {
    const std::string group = GroupText(text, p);
    SPATIALCOT_ASSIGN_OR_RETURN(const double x, ParseNumber(p.x, "'" + group + "'"));
    SPATIALCOT_ASSIGN_OR_RETURN(const double y, ParseNumber(p.y, "'" + group + "'"));
    if (x < 0 || y < 0) {
      return OutOfRangeError("negative coordinate in '" + group + "'");
    }
    any_decimal =
        any_decimal || p.x.find('.') != std::string::npos || p.y.find('.') != std::string::npos;
    max_value = std::max({max_value, x, y});
  }
  const bool has_size = options.image_width_px > 0 && options.image_height_px > 0;
  if (max_value <= 1.0) {
    if (any_decimal) return CoordFormat::kNormalized;
    return InvalidArgumentError(
        "cannot tell the coordinate format: every value is the integer 0 or 1 (normalized or "
        "0-1000?); set an explicit format");
  }
  if (any_decimal) {
    if (has_size && max_value > 1000.0) return CoordFormat::kPixels;
    return InvalidArgumentError(
        "cannot tell the coordinate format: decimals above 1 (pixels, percentages?); set an "
        "explicit format (pixels with the image size, or molmo)");
  }
  if (!has_size) {
    if (max_value <= 1000.0) return CoordFormat::kQwen1000;
    return OutOfRangeError(
        "integer coordinates above 1000 without an image size: give the image "
        "size for pixels or set an explicit format");
  }
  if (max_value <= 1000.0) {
    return InvalidArgumentError(
        "cannot tell the coordinate format: integers up to 1000 with an image size may be "
        "0-1000 (Qwen2-VL/Qwen3-VL) or pixels (Qwen2.5-VL); set an explicit format");
  }
  return CoordFormat::kPixels;
}

Result<Vector2> ConvertPoint(std::string_view text, const RawPoint& p, CoordFormat format,
                             const ParseOptions& options) {
  const std::string group = GroupText(text, p);
  const std::string where = "'" + group + "' (format " + CoordFormatName(format) + ")";
  if (format == CoordFormat::kNormalized) {
    if (p.molmo) {
      return InvalidArgumentError("Molmo tag " + Abbreviate(group) +
                                  " in an answer parsed as normalized; use format molmo or auto");
    }
    auto parsed = ParsePoint("(" + p.x + ", " + p.y + ")");
    if (!parsed.ok()) return parsed.status().WithContext("point " + Abbreviate(group));
    return parsed;
  }
  SPATIALCOT_ASSIGN_OR_RETURN(const double x, ParseNumber(p.x, where));
  SPATIALCOT_ASSIGN_OR_RETURN(const double y, ParseNumber(p.y, where));
  double sx = 1.0, sy = 1.0;
  std::string range;
  switch (format) {
    case CoordFormat::kQwen1000:
      sx = sy = 1000.0;
      range = "[0, 1000]";
      break;
    case CoordFormat::kMolmo:
      sx = sy = 100.0;
      range = "[0, 100]";
      break;
    case CoordFormat::kPixels:
      if (options.image_width_px <= 0 || options.image_height_px <= 0) {
        return InvalidArgumentError("pixel coordinates " + where +
                                    " need the image size (image_width_px, image_height_px)");
      }
      sx = options.image_width_px;
      sy = options.image_height_px;
      range = "[0, " + std::to_string(options.image_width_px) + "] x [0, " +
              std::to_string(options.image_height_px) + "]";
      break;
    default:
      return InternalError("unexpected coordinate format");
  }
  if (x < 0 || y < 0 || x > sx || y > sy) {
    return OutOfRangeError("point " + where + " is outside " + range);
  }
  return Vector2(x / sx, y / sy);
}

bool IsDoneText(std::string_view action) {
  const std::string t = Lower(StripDecoration(action));
  static const char* kDone[] = {"done",
                                "stop",
                                "finished",
                                "finish",
                                "complete",
                                "completed",
                                "task complete",
                                "task completed",
                                "task done",
                                "task finished",
                                "i am done",
                                "i'm done",
                                "all done",
                                "no more moves",
                                "no move",
                                "nothing to move",
                                "the task is complete",
                                "the task is done",
                                "the task is finished"};
  for (const char* d : kDone)
    if (t == d) return true;
  // "done." / "Done - the table is set" / "stop: the target is in view".
  for (const char* d : {"done", "stop", "finished"}) {
    const size_t n = std::char_traits<char>::length(d);
    if (t.size() > n && t.rfind(d, 0) == 0 && !IsWordChar(t[n])) return true;
  }
  return false;
}

/// Everything of one answer, split by section, before interpretation.
struct Sections {
  std::string thought;
  bool has_thought_label = false;
  std::vector<std::string> actions;  // in order; empty when there is no action label
  bool answer_labels_only = false;
  std::string plan;
  std::string relations;
};

std::string JsonText(const Json& j, const char* separator) {
  if (j.is_string()) return j.get<std::string>();
  if (j.is_array()) {
    std::string out;
    for (const auto& e : j) {
      if (!out.empty()) out += separator;
      out += JsonText(e, separator);
    }
    return out;
  }
  return j.dump();
}

/// A structured-output answer: {"thought": ..., "action": ..., "plan": ..., "relations": ...}.
bool FromJson(const std::string& cleaned, Sections* sections) {
  const std::string t = Trim(cleaned);
  if (t.empty() || t.front() != '{') return false;
  Json j = Json::parse(t, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return false;
  const Json* action = nullptr;
  for (const char* key : {"action", "Action", "answer", "Answer"}) {
    if (j.contains(key)) {
      action = &j[key];
      break;
    }
  }
  if (action == nullptr) return false;
  for (const char* key : {"thought", "Thought", "reasoning", "rationale"}) {
    if (j.contains(key)) {
      sections->thought = Trim(JsonText(j[key], " "));
      sections->has_thought_label = true;
      break;
    }
  }
  sections->actions.push_back(JsonText(*action, " "));
  for (const char* key : {"plan", "Plan"})
    if (j.contains(key)) sections->plan = JsonText(j[key], "; ");
  for (const char* key : {"relations", "Relations"})
    if (j.contains(key)) sections->relations = JsonText(j[key], "; ");
  return true;
}

Sections SplitSections(const std::string& cleaned) {
  Sections out;
  if (FromJson(cleaned, &out)) return out;
  const auto found = FindSections(cleaned);
  std::vector<std::string> answers;
  std::string thought;
  for (const auto& s : found) {
    const std::string content =
        Trim(std::string_view(cleaned).substr(s.content_begin, s.content_end - s.content_begin));
    switch (s.kind) {
      case LabelKind::kThought:
        out.has_thought_label = true;
        if (!content.empty()) thought += (thought.empty() ? "" : "\n") + content;
        break;
      case LabelKind::kAction:
        out.actions.push_back(content);
        break;
      case LabelKind::kAnswer:
        answers.push_back(content);
        break;
      case LabelKind::kPlan:
        out.plan += (out.plan.empty() ? "" : "; ") + content;
        break;
      case LabelKind::kRelations:
        out.relations += (out.relations.empty() ? "" : "; ") + content;
        break;
    }
  }
  if (out.actions.empty() && !answers.empty()) {
    out.actions = answers;
    out.answer_labels_only = true;
  }
  const size_t first_label = found.empty() ? cleaned.size() : found.front().label_begin;
  const std::string preamble = Trim(std::string_view(cleaned).substr(0, first_label));
  if (found.empty()) {
    out.actions.push_back(preamble);
  } else if (!out.has_thought_label && !preamble.empty() && !out.actions.empty()) {
    // Free text before "Action:" is the rationale.
    thought = preamble;
  }
  out.thought = thought;
  return out;
}

/// The words of a text, lower case (letters, digits, apostrophes).
std::vector<std::string> LowerWords(std::string_view text) {
  std::vector<std::string> words;
  std::string current;
  for (char c : Lower(text)) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '\'') {
      current.push_back(c);
    } else if (!current.empty()) {
      words.push_back(current);
      current.clear();
    }
  }
  if (!current.empty()) words.push_back(current);
  return words;
}

/// The view adjustment a navigation action names ("turn left", "turn to the right", "look
/// around"), read before its "to find ..." part; nullopt when it names none. Errors: two
/// different adjustments, "turn around", a turn without a direction when `has_points` is false.
Result<std::optional<ViewAdjustment>> FindViewAdjustment(const std::string& action,
                                                         bool has_points) {
  std::string head = Lower(StripDecoration(action));
  if (const size_t find = head.find("to find"); find != std::string::npos) head.resize(find);
  const std::vector<std::string> w = LowerWords(head);
  static const std::set<std::string> kTurn = {"turn", "turning", "rotate", "look", "looking"};
  static const std::set<std::string> kFiller = {"to",     "towards", "toward",   "the",    "a",
                                                "bit",    "little",  "slightly", "my",     "head",
                                                "camera", "view",    "more",     "further"};
  std::optional<ViewAdjustment> found;
  bool directionless_turn = false;
  for (size_t i = 0; i < w.size(); ++i) {
    if (!kTurn.count(w[i])) continue;
    size_t j = i + 1;
    while (j < w.size() && j < i + 5 && kFiller.count(w[j])) ++j;
    const std::string next = j < w.size() ? w[j] : "";
    std::optional<ViewAdjustment> here;
    if (next == "left") here = ViewAdjustment::kTurnLeft;
    if (next == "right") here = ViewAdjustment::kTurnRight;
    if (next == "around" || next == "round") {
      if (w[i] == "look" || w[i] == "looking") {
        here = ViewAdjustment::kLookAround;
      } else {
        return InvalidArgumentError(
            "the action " + Abbreviate(action) +
            " turns around, which is no view adjustment of the grammar; expected 'turn left', "
            "'turn right' or 'look around'");
      }
    }
    if (!here) {
      directionless_turn = directionless_turn || w[i] == "turn" || w[i] == "rotate";
      continue;
    }
    if (found && *found != *here) {
      return InvalidArgumentError("the action " + Abbreviate(action) +
                                  " names two different view adjustments; expected one of "
                                  "'turn left', 'turn right', 'look around'");
    }
    found = here;
  }
  if (!found && directionless_turn && !has_points) {
    return InvalidArgumentError("the action " + Abbreviate(action) +
                                " turns without a direction; expected 'turn left', 'turn right' "
                                "or 'look around'");
  }
  return found;
}

/// Interprets one action text.
Result<ReasonerOutput> ParseAction(const std::string& action, const std::vector<Vector2>& points,
                                   const ParseOptions& options) {
  ReasonerOutput out;
  const std::string stripped = Trim(action);
  if (StripDecoration(stripped).empty() && points.empty()) {
    return InvalidArgumentError(
        "the action is empty; expected " +
        std::string(options.kind == TaskKind::kTabletop     ? "'move (x, y) to (x, y)' or 'done'"
                    : options.kind == TaskKind::kNavigation ? "'I should go to (x, y) to find ...'"
                                                            : "an answer or a point"));
  }
  const bool done = IsDoneText(stripped);
  switch (options.kind) {
    case TaskKind::kTabletop: {
      if (done && !points.empty()) {
        return InvalidArgumentError("conflicting action " + Abbreviate(stripped) +
                                    ": it says done and gives coordinates");
      }
      if (done) {
        out.action = ActionKind::kDone;
        return out;
      }
      if (points.empty()) {
        return InvalidArgumentError("the action " + Abbreviate(stripped) +
                                    " has no coordinates; expected 'move (x, y) to (x, y)' or "
                                    "'done'");
      }
      if (points.size() == 1) {
        return InvalidArgumentError("the move " + Abbreviate(stripped) +
                                    " has one point; a move needs a start and an end point");
      }
      if (points.size() > 2) {
        return InvalidArgumentError("the action " + Abbreviate(stripped) + " has " +
                                    std::to_string(points.size()) +
                                    " points; expected exactly one move (start and end)");
      }
      out.action = ActionKind::kMove;
      out.move = ImageMove{points[0], points[1]};
      return out;
    }
    case TaskKind::kNavigation: {
      if (done && !points.empty()) {
        return InvalidArgumentError("conflicting action " + Abbreviate(stripped) +
                                    ": it says stop and gives coordinates");
      }
      if (done) {
        out.action = ActionKind::kDone;
        return out;
      }
      SPATIALCOT_ASSIGN_OR_RETURN(const std::optional<ViewAdjustment> adjustment,
                                  FindViewAdjustment(stripped, !points.empty()));
      if (adjustment && !points.empty()) {
        return InvalidArgumentError("conflicting action " + Abbreviate(stripped) + ": it says " +
                                    ViewAdjustmentWords(*adjustment) +
                                    " and gives coordinates; expected a point or a view "
                                    "adjustment, not both");
      }
      if (adjustment) {
        out.action = ActionKind::kAdjustView;
        out.adjustment = adjustment;
        return out;
      }
      std::vector<Vector2> unique;
      for (const auto& p : points) {
        if (std::none_of(unique.begin(), unique.end(), [&](const Vector2& u) { return u == p; }))
          unique.push_back(p);
      }
      if (unique.empty()) {
        return InvalidArgumentError("the action " + Abbreviate(stripped) +
                                    " has no coordinates; expected 'I should go to (x, y) to "
                                    "find ...' or 'I should turn left / turn right / look "
                                    "around to find ...'");
      }
      if (unique.size() > 1) {
        return InvalidArgumentError("the action " + Abbreviate(stripped) + " names " +
                                    std::to_string(unique.size()) +
                                    " different points; expected one subgoal");
      }
      out.action = ActionKind::kGoTo;
      out.points = unique;
      return out;
    }
    case TaskKind::kAlignment: {
      const std::string lower = Lower(StripDecoration(stripped));
      auto first_word = [&]() {
        size_t n = 0;
        while (n < lower.size() && IsWordChar(lower[n])) ++n;
        return lower.substr(0, n);
      }();
      if (first_word == "yes" || first_word == "no") {
        // "Yes, (0.45, 0.97) is navigable.": the answer is the word; the point repeats the query.
        out.action = ActionKind::kAnswer;
        out.answer = first_word;
        return out;
      }
      const size_t detected = lower.find("detected ");
      if (!points.empty() ||
          (detected != std::string::npos && Lower(stripped).find("[]") != std::string::npos)) {
        out.action = ActionKind::kPoints;
        out.points = points;
        if (detected != std::string::npos) {
          const size_t b = detected + 9;
          size_t e = lower.find(':', b);
          if (e == std::string::npos) e = lower.size();
          const std::string original = StripDecoration(stripped);
          std::string category = Trim(std::string_view(original).substr(b, e - b));
          if (category.size() > 3 && category.compare(category.size() - 3, 3, "(s)") == 0)
            category.resize(category.size() - 3);
          out.answer = StripDecoration(category);
        }
        return out;
      }
      out.action = ActionKind::kAnswer;
      out.answer = StripDecoration(stripped);
      return out;
    }
  }
  return InternalError("unknown task kind");
}

// The optional orientation after a move's end point: "rotated 90 degrees", "rotated by -45
// degrees", "rotated 30 deg" / "°". nullopt when the tail names no rotation; an error when it
// does but gives no angle in [-360, 360] degrees.
Result<std::optional<double>> ParseRotation(std::string_view tail) {
  std::string t;
  for (char c : tail) t += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const size_t at = t.find("rotated");
  if (at == std::string::npos) return std::optional<double>();
  size_t i = at + 7;
  auto skip_space = [&] {
    while (i < t.size() && std::isspace(static_cast<unsigned char>(t[i]))) ++i;
  };
  skip_space();
  if (t.compare(i, 2, "by") == 0) i += 2;
  skip_space();
  const size_t start = i;
  if (i < t.size() && (t[i] == '-' || t[i] == '+')) ++i;
  while (i < t.size() && (std::isdigit(static_cast<unsigned char>(t[i])) || t[i] == '.')) ++i;
  const std::string number = t.substr(start, i - start);
  const std::string shown =
      "'" + std::string(tail.substr(at, std::min<size_t>(40, tail.size() - at))) + "'";
  double deg = 0.0;
  const char* b = number.data() + (!number.empty() && number[0] == '+' ? 1 : 0);
  const auto [end, ec] = std::from_chars(b, number.data() + number.size(), deg);
  if (number.empty() || ec != std::errc() || end != number.data() + number.size()) {
    return InvalidArgumentError("rotation " + shown +
                                ": expected 'rotated N degrees' with N a number of degrees");
  }
  skip_space();
  const bool unit = t.compare(i, 3, "deg") == 0 || t.compare(i, 2, "\xc2\xb0") == 0;
  if (!unit) {
    return InvalidArgumentError("rotation " + shown +
                                ": expected the angle in degrees ('rotated N degrees')");
  }
  if (!std::isfinite(deg) || std::abs(deg) > 360.0) {
    return InvalidArgumentError("rotation " + shown +
                                ": the angle must be within -360 to 360 degrees");
  }
  return std::optional<double>(deg);
}

bool SameOutput(const ReasonerOutput& a, const ReasonerOutput& b) {
  if (a.action != b.action || a.answer != b.answer || a.points != b.points ||
      a.adjustment != b.adjustment)
    return false;
  if (a.move.has_value() != b.move.has_value()) return false;
  if (a.move && (a.move->start_norm != b.move->start_norm || a.move->end_norm != b.move->end_norm))
    return false;
  return true;
}

std::vector<std::string> SplitEntries(const std::string& text) {
  std::vector<std::string> entries;
  std::string current;
  for (char c : text) {
    if (c == ';' || c == '\n') {
      if (!StripDecoration(current).empty()) entries.push_back(Trim(current));
      current.clear();
    } else {
      current.push_back(c);
    }
  }
  if (!StripDecoration(current).empty()) entries.push_back(Trim(current));
  return entries;
}

Result<Relation> ParseRelationWords(const std::string& words) {
  std::string t = Lower(StripDecoration(words));
  for (char& c : t)
    if (c == ' ' || c == '-') c = '_';
  static const std::pair<const char*, const char*> kSynonyms[] = {
      {"to_the_left_of", "left_of"},
      {"left", "left_of"},
      {"to_the_right_of", "right_of"},
      {"right", "right_of"},
      {"in_front", "in_front_of"},
      {"front_of", "in_front_of"},
      {"behind_of", "behind"},
      {"next_to", "near"},
      {"close_to", "near"},
      {"beside", "near"},
      {"on_top_of", "on"},
      {"in", "inside"},
      {"within", "inside"},
  };
  for (const auto& [from, to] : kSynonyms)
    if (t == from) t = to;
  return ParseRelation(t);
}

/// The object name in the text before a point: "move the fork from" -> "fork", "the cutting
/// board" -> "cutting board"; "" when no name is left.
std::string ObjectLabel(std::string_view text) {
  std::vector<std::string> words;
  std::string current;
  for (char c : Lower(text)) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-') {
      current.push_back(c == '_' ? ' ' : c);
    } else if (!current.empty()) {
      words.push_back(current);
      current.clear();
    }
  }
  if (!current.empty()) words.push_back(current);
  static const std::set<std::string> kLead = {"move", "the",   "a",    "an",  "pick",   "up",
                                              "put",  "place", "then", "and", "action", "plan"};
  static const std::set<std::string> kTrail = {"from", "at", "located", "which", "is", "the"};
  size_t b = 0, e = words.size();
  for (size_t k = 0; k < words.size(); ++k) {
    if (words[k] == "move" || words[k] == "pick" || words[k] == "put") b = k + 1;  // "I move ..."
  }
  while (b < e && kLead.count(words[b])) ++b;
  while (e > b && kTrail.count(words[e - 1])) --e;
  std::string label;
  for (size_t k = b; k < e; ++k) label += (label.empty() ? "" : " ") + words[k];
  return label;
}

/// The words between a relation's two points: the relation, then maybe the reference's name
/// ("left_of the plate"). The longest leading run of words that names a relation wins.
Result<std::pair<Relation, std::string>> ParseRelationAndLabel(const std::string& words) {
  if (auto whole = ParseRelationWords(words); whole.ok())
    return std::make_pair(*whole, std::string());
  std::vector<std::string> tokens;
  {
    std::string t = StripDecoration(words), cur;
    for (char c : t) {
      if (IsSpace(c)) {
        if (!cur.empty()) tokens.push_back(cur);
        cur.clear();
      } else {
        cur.push_back(c);
      }
    }
    if (!cur.empty()) tokens.push_back(cur);
  }
  for (size_t n = tokens.size(); n-- > 1;) {
    std::string head;
    for (size_t k = 0; k < n; ++k) head += (k ? " " : "") + tokens[k];
    auto relation = ParseRelationWords(head);
    if (!relation.ok()) continue;
    std::string rest;
    for (size_t k = n; k < tokens.size(); ++k) rest += (k > n ? " " : "") + tokens[k];
    return std::make_pair(*relation, ObjectLabel(rest));
  }
  return ParseRelationWords(words).status();
}

}  // namespace

std::string CoordFormatName(CoordFormat format) {
  switch (format) {
    case CoordFormat::kNormalized:
      return "normalized";
    case CoordFormat::kQwen1000:
      return "qwen1000";
    case CoordFormat::kPixels:
      return "pixels";
    case CoordFormat::kMolmo:
      return "molmo";
    case CoordFormat::kAuto:
      return "auto";
  }
  return "unknown";
}

Result<CoordFormat> ParseCoordFormat(std::string_view name) {
  for (CoordFormat f : {CoordFormat::kNormalized, CoordFormat::kQwen1000, CoordFormat::kPixels,
                        CoordFormat::kMolmo, CoordFormat::kAuto}) {
    if (Lower(name) == CoordFormatName(f)) return f;
  }
  return InvalidArgumentError("unknown coordinate format '" + std::string(name) +
                              "' (known: normalized, qwen1000, pixels, molmo, auto)");
}

Result<ReasonerOutput> ParseAnswer(const std::string& text, const ParseOptions& options) {
  const std::string cleaned = Clean(text);
  if (Trim(cleaned).empty()) return InvalidArgumentError("the answer is empty");
  const Sections sections = SplitSections(cleaned);
  if (sections.actions.empty()) {
    return InvalidArgumentError("missing action: the answer has a Thought but no 'Action:' line");
  }

  // Scan every coordinate group first so that the auto format is decided once per answer.
  std::vector<std::vector<RawPoint>> action_points;
  std::vector<RawPoint> all;
  for (const auto& a : sections.actions) {
    SPATIALCOT_ASSIGN_OR_RETURN(auto pts, ScanPoints(a));
    all.insert(all.end(), pts.begin(), pts.end());
    action_points.push_back(std::move(pts));
  }
  const auto plan_entries = SplitEntries(sections.plan);
  const auto relation_entries = SplitEntries(sections.relations);
  std::vector<std::vector<RawPoint>> plan_points, relation_points;
  for (const auto& e : plan_entries) {
    auto pts = ScanPoints(e);
    if (!pts.ok()) return pts.status().WithContext("Plan entry " + Abbreviate(e));
    all.insert(all.end(), pts->begin(), pts->end());
    plan_points.push_back(std::move(pts).value());
  }
  for (const auto& e : relation_entries) {
    auto pts = ScanPoints(e);
    if (!pts.ok()) return pts.status().WithContext("Relations entry " + Abbreviate(e));
    all.insert(all.end(), pts->begin(), pts->end());
    relation_points.push_back(std::move(pts).value());
  }
  CoordFormat format = options.format;
  if (format == CoordFormat::kAuto && !all.empty()) {
    // DetectFormat quotes groups by span; give it a text where the spans are meaningful.
    std::vector<RawPoint> copies = all;
    std::string joined;
    for (auto& p : copies) {
      const std::string g = "(" + p.x + ", " + p.y + ")";
      p.begin = joined.size();
      joined += g;
      p.end = joined.size();
      joined += ' ';
    }
    SPATIALCOT_ASSIGN_OR_RETURN(format, DetectFormat(joined, copies, options));
  }
  if (format == CoordFormat::kMolmo) {
    for (const auto& p : all) {
      if (!p.molmo) {
        return InvalidArgumentError(
            "plain coordinates in an answer parsed as molmo (Molmo writes <point> tags); set "
            "the format to normalized, qwen1000, pixels or auto");
      }
    }
  }
  if (format != CoordFormat::kMolmo && format != CoordFormat::kAuto) {
    for (const auto& p : all) {
      if (p.molmo) {
        return InvalidArgumentError("a Molmo <point> tag in an answer parsed as " +
                                    CoordFormatName(format) + "; set the format to molmo or auto");
      }
    }
  }
  auto convert = [&](const std::string& source,
                     const std::vector<RawPoint>& raw) -> Result<std::vector<Vector2>> {
    std::vector<Vector2> out;
    for (const auto& p : raw) {
      SPATIALCOT_ASSIGN_OR_RETURN(Vector2 v, ConvertPoint(source, p, format, options));
      out.push_back(v);
    }
    return out;
  };

  std::optional<ReasonerOutput> result;
  std::string result_text;
  for (size_t a = 0; a < sections.actions.size(); ++a) {
    SPATIALCOT_ASSIGN_OR_RETURN(auto pts, convert(sections.actions[a], action_points[a]));
    SPATIALCOT_ASSIGN_OR_RETURN(ReasonerOutput parsed,
                                ParseAction(sections.actions[a], pts, options));
    if (!result) {
      result = std::move(parsed);
      result_text = sections.actions[a];
    } else if (!SameOutput(*result, parsed)) {
      return InvalidArgumentError("two conflicting actions: " + Abbreviate(result_text) + " and " +
                                  Abbreviate(sections.actions[a]));
    }
  }
  ReasonerOutput out = std::move(*result);
  out.raw_text = text;
  out.thought = sections.thought;
  if (out.move) {  // the name before the first point of the first action that has one
    for (size_t a = 0; a < sections.actions.size() && out.move->label.empty(); ++a) {
      if (action_points[a].empty()) continue;
      out.move->label =
          ObjectLabel(std::string_view(sections.actions[a]).substr(0, action_points[a][0].begin));
    }
    // The orientation after the end point of the first action that has two points.
    for (size_t a = 0; a < sections.actions.size(); ++a) {
      if (action_points[a].size() != 2) continue;
      SPATIALCOT_ASSIGN_OR_RETURN(
          out.move->rotation_deg,
          ParseRotation(std::string_view(sections.actions[a]).substr(action_points[a][1].end)));
      break;
    }
  }

  if (!plan_entries.empty()) {
    if (options.kind != TaskKind::kTabletop) {
      return InvalidArgumentError("a Plan line is only expected in manipulation answers");
    }
    for (size_t e = 0; e < plan_entries.size(); ++e) {
      if (plan_points[e].empty() && IsDoneText(plan_entries[e])) continue;
      SPATIALCOT_ASSIGN_OR_RETURN(auto pts, convert(plan_entries[e], plan_points[e]));
      if (pts.size() != 2) {
        return InvalidArgumentError(
            "Plan entry " + std::to_string(e + 1) + " " + Abbreviate(plan_entries[e]) + " has " +
            std::to_string(pts.size()) + " points; expected 'move (x, y) to (x, y)'");
      }
      SPATIALCOT_ASSIGN_OR_RETURN(
          const std::optional<double> rotation,
          ParseRotation(std::string_view(plan_entries[e]).substr(plan_points[e][1].end)));
      out.layout.push_back(ImageMove{
          pts[0], pts[1],
          ObjectLabel(std::string_view(plan_entries[e]).substr(0, plan_points[e][0].begin)),
          rotation});
    }
    if (!out.layout.empty()) {
      if (out.action == ActionKind::kDone) {
        return InvalidArgumentError("conflicting answer: the Action is done but the Plan lists " +
                                    std::to_string(out.layout.size()) + " moves");
      }
      if (out.move->label.empty()) out.move->label = out.layout.front().label;
      if (out.layout.front().label.empty()) out.layout.front().label = out.move->label;
      if (!out.move->rotation_deg) out.move->rotation_deg = out.layout.front().rotation_deg;
      const ImageMove& first = out.layout.front();
      if ((first.start_norm - out.move->start_norm).norm() > 1e-9 ||
          (first.end_norm - out.move->end_norm).norm() > 1e-9) {
        return InvalidArgumentError("the Plan's first move " + FormatMoveAction(first) +
                                    " differs from the Action " + FormatMoveAction(*out.move));
      }
    }
  }
  if (!relation_entries.empty()) {
    if (options.kind != TaskKind::kTabletop) {
      return InvalidArgumentError("a Relations line is only expected in manipulation answers");
    }
    for (size_t e = 0; e < relation_entries.size(); ++e) {
      const std::string& entry = relation_entries[e];
      const auto& raw = relation_points[e];
      const std::string where =
          "Relations entry " + std::to_string(e + 1) + " " + Abbreviate(entry);
      if (raw.size() != 2) {
        return InvalidArgumentError(where + " has " + std::to_string(raw.size()) +
                                    " points; expected '(x, y) relation (x, y)'");
      }
      SPATIALCOT_ASSIGN_OR_RETURN(auto pts, convert(entry, raw));
      const std::string words = entry.substr(raw[0].end, raw[1].begin - raw[0].end);
      auto relation = ParseRelationAndLabel(words);
      if (!relation.ok()) return relation.status().WithContext(where);
      IntendedRelation r;
      r.relation = relation->first;
      r.subject_norm = pts[0];
      r.reference_norm = pts[1];
      r.subject_label = ObjectLabel(std::string_view(entry).substr(0, raw[0].begin));
      r.reference_label = relation->second;
      out.relations.push_back(r);
    }
  }
  return out;
}

std::string TaskKindName(TaskKind kind) {
  switch (kind) {
    case TaskKind::kTabletop:
      return "tabletop";
    case TaskKind::kNavigation:
      return "navigation";
    case TaskKind::kAlignment:
      return "alignment";
  }
  return "unknown";
}

Result<KindedOutput> ParseAnswerOfAnyKind(const std::string& text, ParseOptions options) {
  std::string why;
  bool all_out_of_range = true;
  for (const TaskKind kind : {TaskKind::kTabletop, TaskKind::kNavigation, TaskKind::kAlignment}) {
    options.kind = kind;
    Result<ReasonerOutput> parsed = ParseAnswer(text, options);
    if (parsed.ok()) return KindedOutput{kind, *std::move(parsed)};
    all_out_of_range = all_out_of_range && parsed.status().code() == StatusCode::kOutOfRange;
    why += (why.empty() ? "" : "; ") + std::string("as ") + TaskKindName(kind) + ": " +
           parsed.status().message();
  }
  const std::string message = "the answer fits no kind (" + why + ")";
  return all_out_of_range ? OutOfRangeError(message) : InvalidArgumentError(message);
}

std::string ActionKindName(ActionKind kind) {
  switch (kind) {
    case ActionKind::kMove:
      return "move";
    case ActionKind::kDone:
      return "done";
    case ActionKind::kGoTo:
      return "goto";
    case ActionKind::kPoints:
      return "points";
    case ActionKind::kAnswer:
      return "answer";
    case ActionKind::kAdjustView:
      return "adjust_view";
  }
  return "unknown";
}

std::string ViewAdjustmentName(ViewAdjustment adjustment) {
  switch (adjustment) {
    case ViewAdjustment::kTurnLeft:
      return "turn_left";
    case ViewAdjustment::kTurnRight:
      return "turn_right";
    case ViewAdjustment::kLookAround:
      return "look_around";
  }
  return "unknown";
}

std::string ViewAdjustmentWords(ViewAdjustment adjustment) {
  std::string words = ViewAdjustmentName(adjustment);
  std::replace(words.begin(), words.end(), '_', ' ');
  return words;
}

Json OutputToJson(const ReasonerOutput& output) {
  auto point = [](const Vector2& p) { return Json::array({p.x(), p.y()}); };
  Json j = Json::object();
  j["thought"] = output.thought;
  j["action"] = ActionKindName(output.action);
  Json points = Json::array();
  if (output.move) {
    points.push_back(point(output.move->start_norm));
    points.push_back(point(output.move->end_norm));
    j["move"] = Json::array({point(output.move->start_norm), point(output.move->end_norm)});
  }
  for (const auto& p : output.points) points.push_back(point(p));
  j["points"] = points;
  if (output.move && !output.move->label.empty()) j["move_label"] = output.move->label;
  if (!output.layout.empty()) {
    Json plan = Json::array(), labels = Json::array();
    bool named = false;
    for (const auto& m : output.layout) {
      plan.push_back({point(m.start_norm), point(m.end_norm)});
      labels.push_back(m.label);
      named = named || !m.label.empty();
    }
    j["plan"] = plan;
    if (named) j["plan_labels"] = labels;
  }
  if (!output.relations.empty()) {
    Json relations = Json::array();
    for (const auto& r : output.relations) {
      Json rj = {{"relation", RelationName(r.relation)},
                 {"subject", point(r.subject_norm)},
                 {"reference", point(r.reference_norm)}};
      if (!r.subject_label.empty()) rj["subject_label"] = r.subject_label;
      if (!r.reference_label.empty()) rj["reference_label"] = r.reference_label;
      relations.push_back(rj);
    }
    j["relations"] = relations;
  }
  if (!output.answer.empty()) j["answer"] = output.answer;
  if (output.adjustment) j["adjustment"] = ViewAdjustmentName(*output.adjustment);
  return j;
}

std::string FormatMoveAction(const ImageMove& move) {
  std::string rotation;
  if (move.rotation_deg) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), " rotated %g degrees", *move.rotation_deg);
    rotation = buf;
  }
  if (move.label.empty()) {
    return "move " + FormatPoint(move.start_norm) + " to " + FormatPoint(move.end_norm) + rotation;
  }
  return "move the " + move.label + " from " + FormatPoint(move.start_norm) + " to " +
         FormatPoint(move.end_norm) + rotation;
}

std::string FormatIntendedRelation(const IntendedRelation& relation) {
  auto named = [](const std::string& label, const Vector2& p) {
    return label.empty() ? FormatPoint(p) : "the " + label + " " + FormatPoint(p);
  };
  return named(relation.subject_label, relation.subject_norm) + " " +
         RelationName(relation.relation) + " " +
         named(relation.reference_label, relation.reference_norm);
}

std::string FormatManipulationAnswer(const ReasonerOutput& output, bool with_rationale) {
  std::string text;
  if (with_rationale && !Trim(output.thought).empty()) {
    text += "Thought: " + Trim(output.thought) + "\n";
  }
  if (output.action == ActionKind::kDone) {
    text += "Action: done";
  } else if (output.action == ActionKind::kMove) {
    if (!output.move) throw std::invalid_argument("FormatManipulationAnswer: kMove without a move");
    text += "Action: " + FormatMoveAction(*output.move);
  } else {
    throw std::invalid_argument(
        "FormatManipulationAnswer: only kMove and kDone are manipulation actions");
  }
  if (!output.layout.empty()) {
    text += "\nPlan: ";
    for (size_t i = 0; i < output.layout.size(); ++i) {
      text += (i ? "; " : "") + FormatMoveAction(output.layout[i]);
    }
  }
  if (!output.relations.empty()) {
    text += "\nRelations: ";
    for (size_t i = 0; i < output.relations.size(); ++i) {
      text += (i ? "; " : "") + FormatIntendedRelation(output.relations[i]);
    }
  }
  return text;
}

std::string FormatNavigationAnswer(const std::string& thought, const Vector2& point_norm,
                                   const std::string& target) {
  std::string text;
  if (!Trim(thought).empty()) text += "Thought: " + Trim(thought) + "\n";
  text += "Action: I should go to " + FormatPoint(point_norm) + " to find the " + target + ".";
  return text;
}

std::string FormatViewAdjustmentAnswer(const std::string& thought, ViewAdjustment adjustment,
                                       const std::string& target) {
  std::string text;
  if (!Trim(thought).empty()) text += "Thought: " + Trim(thought) + "\n";
  text += "Action: I should " + ViewAdjustmentWords(adjustment) + " to find the " + target + ".";
  return text;
}

}  // namespace spatialcot::vlm
