#include <gtest/gtest.h>

#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/nn/json.hpp"

using hybridnav::core::InputError;
using hybridnav::nn::firstDifference;
using hybridnav::nn::JsonValue;

namespace {

JsonValue parse(const std::string& text) {
  return JsonValue::parse(text, "test.json");
}

/// The InputError message of parsing `text` ("" when it parses).
std::string parseError(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Json, ParsesNestedValuesInDocumentOrder) {
  const JsonValue v = parse(R"( {"b": [1, -2, 3.5e2, true, false, null], "a": {"x": "y"}} )");
  ASSERT_TRUE(v.isObject());
  ASSERT_EQ(v.asObject().size(), 2u);
  EXPECT_EQ(v.asObject()[0].first, "b");
  const auto& b = v.find("b")->asArray();
  ASSERT_EQ(b.size(), 6u);
  EXPECT_EQ(b[0].integer(), 1);
  EXPECT_EQ(b[1].integer(), -2);
  EXPECT_FALSE(b[2].integer().has_value());
  EXPECT_DOUBLE_EQ(b[2].asDouble(), 350.0);
  EXPECT_TRUE(b[3].asBool());
  EXPECT_FALSE(b[4].asBool());
  EXPECT_EQ(b[5].type(), JsonValue::Type::Null);
  EXPECT_EQ(v.find("a")->find("x")->asString(), "y");
  EXPECT_EQ(v.find("missing"), nullptr);
}

TEST(Json, DecodesEscapesToUtf8) {
  const JsonValue v = parse(R"("q\" b\\ s\/ \n\t\r\b\f \u00e9 \ud83d\ude00")");
  EXPECT_EQ(v.asString(), "q\" b\\ s/ \n\t\r\b\f \xC3\xA9 \xF0\x9F\x98\x80");
}

TEST(Json, IntegersAreExactOverTheWholeInt64Range) {
  EXPECT_EQ(parse("9223372036854775807").integer(), INT64_MAX);
  EXPECT_EQ(parse("-9223372036854775808").integer(), INT64_MIN);
  EXPECT_FALSE(parse("9223372036854775808").integer().has_value());
  EXPECT_FALSE(parse("1e3").integer().has_value());
}

TEST(Json, DumpRoundTripsThroughTheParser) {
  const std::string text = R"({"a":[1,2.5,"x\ny\u0001"],"b":{"c":null,"d":true}})";
  EXPECT_EQ(parse(text).dump(), text);
  EXPECT_EQ(parse(parse(text).dump()).dump(), text);
}

TEST(Json, RejectsMalformedTextWithTheContextAndPosition) {
  const std::string e = parseError(R"({"a": 1,})");
  EXPECT_NE(e.find("test.json"), std::string::npos) << e;
  EXPECT_NE(e.find("byte 8"), std::string::npos) << e;
  for (const char* bad : {"",
                          "{",
                          "[1 2]",
                          "[1,]",
                          "01",
                          "-",
                          "1.",
                          "1e",
                          ".5",
                          "+1",
                          "tru",
                          "nul",
                          "\"abc",
                          "\"a\tb\"",
                          R"("\x")",
                          R"("\u12")",
                          R"("\ud800")",
                          R"("\udc00")",
                          R"("\ud800\u0041")",
                          R"({"a":1,"a":2})",
                          "{1: 2}",
                          R"({"a" 1})",
                          "[] []",
                          "{} x",
                          "NaN",
                          "Infinity"})
    EXPECT_FALSE(parseError(bad).empty()) << bad;
  EXPECT_NE(parseError(R"({"a":1,"a":2})").find("duplicate key \"a\""), std::string::npos);
}

TEST(Json, RejectsNestingDeeperThanSixtyFourLevels) {
  EXPECT_TRUE(parseError(std::string(64, '[') + std::string(64, ']')).empty());
  const std::string e = parseError(std::string(100000, '['));
  EXPECT_NE(e.find("nesting"), std::string::npos) << e;
}

TEST(Json, FirstDifferenceNamesThePath) {
  const JsonValue a = parse(R"({"env":"nav","lidar":{"bins":36,"fov":[0,1]},"k":1})");
  EXPECT_FALSE(firstDifference(a, a).has_value());
  EXPECT_FALSE(
      firstDifference(a, parse(R"({"k":1.0,"lidar":{"fov":[0,1e0],"bins":36},"env":"nav"})")));

  auto d = firstDifference(a, parse(R"({"env":"nav","lidar":{"bins":72,"fov":[0,1]},"k":1})"));
  ASSERT_TRUE(d);
  EXPECT_EQ(d->path, "lidar.bins");
  EXPECT_EQ(d->here, "36");
  EXPECT_EQ(d->there, "72");

  d = firstDifference(a, parse(R"({"env":"nav","lidar":{"bins":36,"fov":[0,2]},"k":1})"));
  ASSERT_TRUE(d);
  EXPECT_EQ(d->path, "lidar.fov[1]");

  d = firstDifference(a, parse(R"({"env":"nav","lidar":{"bins":36,"fov":[0,1]}})"));
  ASSERT_TRUE(d);
  EXPECT_EQ(d->path, "k");
  EXPECT_EQ(d->there, "(missing)");

  d = firstDifference(a, parse(R"({"env":"nav","lidar":{"bins":36,"fov":[0,1]},"k":1,"z":0})"));
  ASSERT_TRUE(d);
  EXPECT_EQ(d->path, "z");
  EXPECT_EQ(d->here, "(missing)");

  d = firstDifference(parse("[1,2]"), parse("[1,2,3]"));
  ASSERT_TRUE(d);
  EXPECT_EQ(d->path, "");
  d = firstDifference(parse(R"({"a":"1"})"), parse(R"({"a":1})"));
  ASSERT_TRUE(d);
  EXPECT_EQ(d->path, "a");
}

TEST(Json, QuoteReplacesEveryIllFormedUtf8ByteWithTheReplacementCharacter) {
  using hybridnav::nn::jsonQuote;
  const std::string fffd = "\xef\xbf\xbd";
  // Well-formed sequences of every length pass unchanged.
  EXPECT_EQ(jsonQuote("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80"),
            "\"caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80\"");
  EXPECT_EQ(jsonQuote("a\xff"
                      "b"),
            "\"a" + fffd + "b\"");                                         // never a UTF-8 byte
  EXPECT_EQ(jsonQuote("\xc0\xaf"), "\"" + fffd + fffd + "\"");             // overlong '/'
  EXPECT_EQ(jsonQuote("\xed\xa0\x80"), "\"" + fffd + fffd + fffd + "\"");  // a surrogate
  EXPECT_EQ(jsonQuote("\xf4\x90\x80\x80"), "\"" + fffd + fffd + fffd + fffd + "\"");  // > U+10FFFF
  EXPECT_EQ(jsonQuote("x\xe2\x82"), "\"x" + fffd + fffd + "\"");  // cut short at the end
  EXPECT_EQ(jsonQuote("\x80z"), "\"" + fffd + "z\"");             // a lone continuation byte
  // The parser reads the result back (and what it reads is valid UTF-8 again).
  EXPECT_EQ(parse(jsonQuote("n\xe9w\nline")).asString(), "n" + fffd + "w\nline");
}
