#include "spatialcot/core/coord_text.h"

#include <gtest/gtest.h>

namespace spatialcot {
namespace {

TEST(CoordTextTest, FormatsTwoAndThreeDecimals) {
  EXPECT_EQ(FormatPoint({0.81, 0.9}), "(0.81, 0.90)");
  EXPECT_EQ(FormatPoint({0.171, 0.2649}, 3), "(0.171, 0.265)");
  EXPECT_EQ(FormatPoint({0.0, 1.0}), "(0.00, 1.00)");
  EXPECT_EQ(FormatPointList({{0.12, 0.31}, {0.31, 0.35}}), "[(0.12, 0.31), (0.31, 0.35)]");
  EXPECT_EQ(FormatPointList({}), "[]");
  EXPECT_EQ(FormatCoordinate(-1e-9), "0.00");
}

TEST(CoordTextTest, FormatRejectsOutOfRange) {
  EXPECT_THROW(FormatPoint({1.2, 0.3}), std::invalid_argument);
  EXPECT_THROW(FormatPoint({std::nan(""), 0.3}), std::invalid_argument);
  EXPECT_THROW(FormatCoordinate(0.5, 9), std::invalid_argument);
  EXPECT_EQ(FormatPoint(ClampToImage({1.2, -0.1})), "(1.00, 0.00)");
}

TEST(CoordTextTest, ParsesValidPoints) {
  struct Case {
    const char* text;
    double x, y;
  };
  const Case cases[] = {
      {"(0.81, 0.90)", 0.81, 0.90},
      {"(0.5,0.5)", 0.5, 0.5},
      {"  ( 0.1 , 0.2 )  ", 0.1, 0.2},
      {"(.5, .25)", 0.5, 0.25},
      {"(0, 1)", 0.0, 1.0},
      {"(1.000, 0.125)", 1.0, 0.125},
      {"(0.171, 0.265)", 0.171, 0.265},
      {"\xEF\xBC\x88"
       "0.5\xEF\xBC\x8C"
       "0.5\xEF\xBC\x89",
       0.5, 0.5},  // （0.5，0.5）
      {"(0.3,\xE3\x80\x80"
       "0.4)",
       0.3, 0.4},  // ideographic space
  };
  for (const Case& c : cases) {
    const Result<Vector2> r = ParsePoint(c.text);
    ASSERT_TRUE(r.ok()) << c.text << ": " << r.status();
    EXPECT_DOUBLE_EQ(r->x(), c.x) << c.text;
    EXPECT_DOUBLE_EQ(r->y(), c.y) << c.text;
  }
}

TEST(CoordTextTest, ParsesValidLists) {
  const auto r = ParsePointList("[(0.12, 0.31), (0.31, 0.35)]");
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->size(), 2u);
  EXPECT_DOUBLE_EQ((*r)[1].y(), 0.35);
  const auto one = ParsePointList(" [ (0.06, 0.78) ] ");
  ASSERT_TRUE(one.ok());
  EXPECT_EQ(one->size(), 1u);
  CoordParseOptions allow_empty;
  allow_empty.allow_empty_list = true;
  const auto empty = ParsePointList("[]", allow_empty);
  ASSERT_TRUE(empty.ok());
  EXPECT_TRUE(empty->empty());
}

TEST(CoordTextTest, RoundTripsFormattedText) {
  for (double x = 0.0; x <= 1.0; x += 0.07) {
    for (double y = 0.0; y <= 1.0; y += 0.11) {
      const std::string text = FormatPoint({x, y});
      const auto r = ParsePoint(text);
      ASSERT_TRUE(r.ok());
      EXPECT_EQ(FormatPoint(*r), text);
    }
  }
}

struct Malformed {
  const char* text;
  bool list;
  StatusCode code;
  const char* message;  // expected substring of the error message
};

void PrintTo(const Malformed& m, std::ostream* os) { *os << '"' << m.text << '"'; }

class MalformedTest : public ::testing::TestWithParam<Malformed> {};

TEST_P(MalformedTest, GivesThePreciseError) {
  const Malformed& m = GetParam();
  const Status s = m.list ? ParsePointList(m.text).status() : ParsePoint(m.text).status();
  ASSERT_FALSE(s.ok()) << "accepted: " << m.text;
  EXPECT_EQ(s.code(), m.code) << m.text << " -> " << s;
  EXPECT_NE(s.message().find(m.message), std::string::npos)
      << "input " << m.text << "\n  got: " << s.message()
      << "\n  expected to contain: " << m.message;
}

constexpr StatusCode kArg = StatusCode::kInvalidArgument;
constexpr StatusCode kRange = StatusCode::kOutOfRange;

INSTANTIATE_TEST_SUITE_P(
    Points, MalformedTest,
    ::testing::Values(
        Malformed{"(0.5,)", false, kArg,
                  "expected the y coordinate (a decimal number) at offset 5"},
        Malformed{"(1.2, 0.3)", false, kRange, "x coordinate 1.2 at offset 1 is outside [0, 1]"},
        Malformed{"(0.3, 1.01)", false, kRange, "y coordinate 1.01 at offset 6 is outside [0, 1]"},
        Malformed{"(nan, 0.5)", false, kArg, "x coordinate at offset 1 is not a number (nan)"},
        Malformed{"(0.5, NaN)", false, kArg, "y coordinate at offset 6 is not a number (NaN)"},
        Malformed{"(inf, 0.5)", false, kArg, "is not a number (inf)"},
        Malformed{"", false, kArg, "empty text; expected a point"},
        Malformed{"   ", false, kArg, "empty text; expected a point"},
        Malformed{"0.5, 0.5", false, kArg, "expected \"(\" to open a point \"(x, y)\" at offset 0"},
        Malformed{"(0.5, 0.5", false, kArg,
                  "expected \")\" to close the point at offset 9, found the end of the text"},
        Malformed{"(0.5 0.5)", false, kArg, "expected \",\" between x and y at offset 5"},
        Malformed{"(0.5)", false, kArg, "a point has two coordinates"},
        Malformed{"(0.1, 0.2, 0.3)", false, kArg, "a point has exactly two coordinates"},
        Malformed{"(-0.1, 0.5)", false, kArg, "x coordinate at offset 1 has a sign"},
        Malformed{"(+0.1, 0.5)", false, kArg, "has a sign"},
        Malformed{"(5e-1, 0.5)", false, kArg, "uses an exponent"},
        Malformed{"(0.5.1, 0.5)", false, kArg, "has more than one decimal point"},
        Malformed{"(., 0.5)", false, kArg,
                  "expected the x coordinate (a decimal number) at offset 1"},
        Malformed{"(x, y)", false, kArg, "expected the x coordinate"},
        Malformed{"(0.5, 0.5) extra", false, kArg,
                  "expected the end of the text after the point at offset 11"},
        Malformed{"(0.5, 0.5)(0.1, 0.1)", false, kArg,
                  "expected the end of the text after the point"},
        Malformed{"(50%, 0.5)", false, kArg, "expected a plain number for the x coordinate"},
        Malformed{"(0.5px, 0.5)", false, kArg, "expected a plain number for the x coordinate"},
        Malformed{"(\xEF\xBC\x90.5, 0.5)", false, kArg, "full-width digit at offset 1"},
        Malformed{"(0.5\xEF\xBC\x9B 0.5)", false, kArg, "unexpected non-ASCII character"},
        Malformed{"(,0.5)", false, kArg,
                  "expected the x coordinate (a decimal number) at offset 1"},
        Malformed{"((0.5, 0.5))", false, kArg, "expected the x coordinate"},
        Malformed{"(500, 300)", false, kRange, "x coordinate 500 at offset 1 is outside [0, 1]"},
        Malformed{"[(0.5, 0.5)]", false, kArg, "expected \"(\" to open a point"}),
    [](const auto& info) { return "p" + std::to_string(info.index); });

INSTANTIATE_TEST_SUITE_P(
    Lists, MalformedTest,
    ::testing::Values(Malformed{"[]", true, kArg, "empty list; expected at least one point"},
                      Malformed{"[ ]", true, kArg, "empty list"},
                      Malformed{"", true, kArg, "empty text; expected a list"},
                      Malformed{"[(0.1, 0.2)", true, kArg,
                                "expected \"]\" to close the list (unbalanced brackets)"},
                      Malformed{"[(0.1, 0.2)]]", true, kArg,
                                "unbalanced brackets: expected the end of the text at offset 12"},
                      Malformed{"(0.1, 0.2), (0.3, 0.4)", true, kArg,
                                "expected \"[\" to open a list of points at offset 0"},
                      Malformed{"[(0.1, 0.2), ]", true, kArg, "trailing comma"},
                      Malformed{"[(0.1, 0.2) (0.3, 0.4)]", true, kArg,
                                "expected \",\" or \"]\" after a point at offset 12"},
                      Malformed{"[(0.1, 0.2), (1.5, 0.4)]", true, kRange,
                                "x coordinate 1.5 at offset 14 is outside [0, 1]"},
                      Malformed{"[(0.1, 0.2), (0.3,)]", true, kArg, "expected the y coordinate"},
                      Malformed{"[[(0.1, 0.2)]]", true, kArg, "expected \"(\" to open a point"},
                      Malformed{"\xEF\xBC\xBB(0.1, 0.2)\xEF\xBC\xBD", true, kArg,
                                "full-width bracket at offset 0"},
                      Malformed{"[(0.1, 0.2)] and more", true, kArg,
                                "expected the end of the text after the list"}),
    [](const auto& info) { return "l" + std::to_string(info.index); });

TEST(CoordTextTest, FullWidthRejectedWhenDisabled) {
  CoordParseOptions strict;
  strict.accept_full_width = false;
  const auto r = ParsePoint(
      "\xEF\xBC\x88"
      "0.5\xEF\xBC\x8C"
      "0.5\xEF\xBC\x89",
      strict);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("full-width punctuation is not accepted"), std::string::npos);
}

}  // namespace
}  // namespace spatialcot
