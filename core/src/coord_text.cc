#include "spatialcot/core/coord_text.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace spatialcot {
namespace {

std::string Quote(std::string_view s) {
  constexpr size_t kMax = 40;
  std::string out = "\"";
  out += s.size() > kMax ? std::string(s.substr(0, kMax)) + "..." : std::string(s);
  out += "\"";
  return out;
}

// A recursive-descent reader over ASCII text (full-width punctuation already normalized).
class Reader {
 public:
  explicit Reader(std::string_view text) : text_(text) {}

  void SkipSpace() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t' ||
                                   text_[pos_] == '\n' || text_[pos_] == '\r')) {
      ++pos_;
    }
  }
  bool AtEnd() const { return pos_ >= text_.size(); }
  size_t pos() const { return pos_; }
  char Peek() const { return AtEnd() ? '\0' : text_[pos_]; }

  Status Expect(char c, std::string_view what) {
    SkipSpace();
    if (Peek() != c) return Error(std::string("expected ") + std::string(what));
    ++pos_;
    return Status::Ok();
  }

  Status Error(const std::string& expected) const {
    std::ostringstream msg;
    msg << expected << " at offset " << pos_;
    if (AtEnd()) {
      msg << ", found the end of the text";
    } else {
      msg << ", found " << Quote(text_.substr(pos_, 8));
    }
    return InvalidArgumentError(msg.str());
  }

  Result<double> Number(const char* axis) {
    SkipSpace();
    const size_t start = pos_;
    // Words a model might emit in place of a number.
    for (std::string_view word : {"nan", "NaN", "NAN", "inf", "Inf", "INF", "infinity"}) {
      if (text_.substr(pos_, word.size()) == word) {
        return InvalidArgumentError(std::string(axis) + " coordinate at offset " +
                                    std::to_string(pos_) + " is not a number (" +
                                    std::string(word) + ")");
      }
    }
    if (Peek() == '-' || Peek() == '+') {
      return InvalidArgumentError(std::string(axis) + " coordinate at offset " +
                                  std::to_string(pos_) +
                                  " has a sign; coordinates are unsigned decimals in [0, 1]");
    }
    size_t int_digits = 0, frac_digits = 0;
    while (!AtEnd() && std::isdigit(static_cast<unsigned char>(Peek()))) {
      ++pos_;
      ++int_digits;
    }
    if (Peek() == '.') {
      ++pos_;
      while (!AtEnd() && std::isdigit(static_cast<unsigned char>(Peek()))) {
        ++pos_;
        ++frac_digits;
      }
      if (frac_digits == 0 && int_digits == 0) {
        pos_ = start;
        return Error(std::string("expected the ") + axis + " coordinate (a decimal number)");
      }
    }
    if (int_digits == 0 && frac_digits == 0) {
      return Error(std::string("expected the ") + axis + " coordinate (a decimal number)");
    }
    if (Peek() == 'e' || Peek() == 'E') {
      return InvalidArgumentError(std::string(axis) + " coordinate at offset " +
                                  std::to_string(start) +
                                  " uses an exponent; write a plain decimal such as 0.05");
    }
    if (Peek() == '.') {
      return InvalidArgumentError(std::string(axis) + " coordinate at offset " +
                                  std::to_string(start) + " has more than one decimal point");
    }
    if (std::isalpha(static_cast<unsigned char>(Peek())) || Peek() == '%') {
      return Error(std::string("expected a plain number for the ") + axis + " coordinate");
    }
    const std::string token(text_.substr(start, pos_ - start));
    const double value = std::strtod(token.c_str(), nullptr);
    if (!(value >= 0.0 && value <= 1.0)) {
      return OutOfRangeError(std::string(axis) + " coordinate " + token + " at offset " +
                             std::to_string(start) + " is outside [0, 1]");
    }
    return value;
  }

  Result<Vector2> Point() {
    SkipSpace();
    if (AtEnd()) return Error("expected a point \"(x, y)\"");
    if (Peek() != '(') return Error("expected \"(\" to open a point \"(x, y)\"");
    ++pos_;
    SPATIALCOT_ASSIGN_OR_RETURN(const double x, Number("x"));
    SkipSpace();
    if (Peek() == ')')
      return Error("expected \",\" and the y coordinate (a point has two coordinates)");
    SPATIALCOT_RETURN_IF_ERROR(Expect(',', "\",\" between x and y"));
    SkipSpace();
    if (Peek() == ')') return Error("expected the y coordinate (a decimal number)");
    SPATIALCOT_ASSIGN_OR_RETURN(const double y, Number("y"));
    SkipSpace();
    if (Peek() == ',')
      return Error("expected \")\" to close the point (a point has exactly two coordinates)");
    SPATIALCOT_RETURN_IF_ERROR(Expect(')', "\")\" to close the point"));
    return Vector2(x, y);
  }

 private:
  std::string_view text_;
  size_t pos_ = 0;
};

Status CheckForbiddenWide(std::string_view text) {
  // Full-width digits U+FF10..U+FF19 are EF BC 90..99; full-width brackets U+FF3B/U+FF3D are
  // EF BC BB / EF BC BD.
  for (size_t i = 0; i + 2 < text.size(); ++i) {
    const auto b0 = static_cast<unsigned char>(text[i]);
    const auto b1 = static_cast<unsigned char>(text[i + 1]);
    const auto b2 = static_cast<unsigned char>(text[i + 2]);
    if (b0 == 0xEF && b1 == 0xBC && b2 >= 0x90 && b2 <= 0x99) {
      return InvalidArgumentError("full-width digit at offset " + std::to_string(i) +
                                  "; write coordinates with ASCII digits");
    }
    if (b0 == 0xEF && b1 == 0xBC && (b2 == 0xBB || b2 == 0xBD)) {
      return InvalidArgumentError("full-width bracket at offset " + std::to_string(i) +
                                  "; lists use ASCII \"[\" and \"]\"");
    }
  }
  return Status::Ok();
}

Result<std::string> Prepare(std::string_view text, const CoordParseOptions& options) {
  SPATIALCOT_RETURN_IF_ERROR(CheckForbiddenWide(text));
  std::string normalized = NormalizeFullWidthPunctuation(text);
  if (!options.accept_full_width && normalized != text) {
    return InvalidArgumentError(
        "full-width punctuation is not accepted here; use ASCII \"(\", \",\" and \")\"");
  }
  for (size_t i = 0; i < normalized.size(); ++i) {
    if (static_cast<unsigned char>(normalized[i]) >= 0x80) {
      return InvalidArgumentError("unexpected non-ASCII character at offset " + std::to_string(i));
    }
  }
  return normalized;
}

}  // namespace

std::string FormatCoordinate(double value, int decimals) {
  if (!std::isfinite(value)) throw std::invalid_argument("FormatCoordinate: value is not finite");
  if (decimals < 0 || decimals > 6)
    throw std::invalid_argument("FormatCoordinate: decimals must be in [0, 6]");
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, value);
  std::string s(buf);
  if (s[0] == '-') {  // "-0.00" after rounding a tiny negative value
    bool all_zero = true;
    for (char c : s.substr(1)) all_zero &= (c == '0' || c == '.');
    if (all_zero) s = s.substr(1);
  }
  return s;
}

std::string FormatPoint(const Vector2& xy, int decimals) {
  for (int i = 0; i < 2; ++i) {
    if (!std::isfinite(xy[i]) || xy[i] < 0.0 || xy[i] > 1.0) {
      std::ostringstream msg;
      msg << "FormatPoint: coordinate " << (i == 0 ? "x" : "y") << " = " << xy[i]
          << " is outside [0, 1]; clamp it with ClampToImage first";
      throw std::invalid_argument(msg.str());
    }
  }
  return "(" + FormatCoordinate(xy.x(), decimals) + ", " + FormatCoordinate(xy.y(), decimals) + ")";
}

std::string FormatPointList(const std::vector<Vector2>& points, int decimals) {
  std::string out = "[";
  for (size_t i = 0; i < points.size(); ++i) {
    if (i) out += ", ";
    out += FormatPoint(points[i], decimals);
  }
  return out + "]";
}

Vector2 ClampToImage(const Vector2& xy) { return xy.cwiseMax(0.0).cwiseMin(1.0); }

std::string NormalizeFullWidthPunctuation(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    if (i + 2 < text.size()) {
      const auto b0 = static_cast<unsigned char>(text[i]);
      const auto b1 = static_cast<unsigned char>(text[i + 1]);
      const auto b2 = static_cast<unsigned char>(text[i + 2]);
      if (b0 == 0xEF && b1 == 0xBC && (b2 == 0x88 || b2 == 0x89 || b2 == 0x8C)) {
        out += b2 == 0x88 ? '(' : (b2 == 0x89 ? ')' : ',');
        i += 2;
        continue;
      }
      if (b0 == 0xE3 && b1 == 0x80 && b2 == 0x80) {
        out += ' ';
        i += 2;
        continue;
      }
    }
    out += text[i];
  }
  return out;
}

Result<Vector2> ParsePoint(std::string_view text, const CoordParseOptions& options) {
  SPATIALCOT_ASSIGN_OR_RETURN(const std::string prepared, Prepare(text, options));
  Reader reader(prepared);
  reader.SkipSpace();
  if (reader.AtEnd()) return InvalidArgumentError("empty text; expected a point \"(x, y)\"");
  SPATIALCOT_ASSIGN_OR_RETURN(const Vector2 p, reader.Point());
  reader.SkipSpace();
  if (!reader.AtEnd()) return reader.Error("expected the end of the text after the point");
  return p;
}

Result<std::vector<Vector2>> ParsePointList(std::string_view text,
                                            const CoordParseOptions& options) {
  SPATIALCOT_ASSIGN_OR_RETURN(const std::string prepared, Prepare(text, options));
  Reader reader(prepared);
  reader.SkipSpace();
  if (reader.AtEnd()) return InvalidArgumentError("empty text; expected a list \"[(x, y), ...]\"");
  if (reader.Peek() != '[') return reader.Error("expected \"[\" to open a list of points");
  SPATIALCOT_RETURN_IF_ERROR(reader.Expect('[', "\"[\""));
  std::vector<Vector2> points;
  reader.SkipSpace();
  if (reader.Peek() == ']') {
    SPATIALCOT_RETURN_IF_ERROR(reader.Expect(']', "\"]\""));
    if (!options.allow_empty_list)
      return InvalidArgumentError("empty list; expected at least one point");
  } else {
    while (true) {
      SPATIALCOT_ASSIGN_OR_RETURN(const Vector2 p, reader.Point());
      points.push_back(p);
      reader.SkipSpace();
      if (reader.Peek() == ',') {
        SPATIALCOT_RETURN_IF_ERROR(reader.Expect(',', "\",\""));
        reader.SkipSpace();
        if (reader.Peek() == ']')
          return reader.Error("expected a point after \",\" (trailing comma)");
        continue;
      }
      if (reader.AtEnd())
        return reader.Error("expected \"]\" to close the list (unbalanced brackets)");
      SPATIALCOT_RETURN_IF_ERROR(reader.Expect(']', "\",\" or \"]\" after a point"));
      break;
    }
  }
  reader.SkipSpace();
  if (!reader.AtEnd()) {
    if (reader.Peek() == ']')
      return reader.Error("unbalanced brackets: expected the end of the text");
    return reader.Error("expected the end of the text after the list");
  }
  return points;
}

}  // namespace spatialcot
