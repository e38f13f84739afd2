// ParseJson's limits (size, depth, syntax) and the message helpers that quote input briefly.
#include "foothold/base/json_parse.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "foothold/base/error.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

std::string Nested(int levels) {
  return std::string(static_cast<std::size_t>(levels), '[') +
         std::string(static_cast<std::size_t>(levels), ']');
}

std::string ErrorOf(std::string_view text, std::size_t max_bytes = 1 << 20) {
  try {
    ParseJson(text, "test input 'x'", max_bytes);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ParseJson, AcceptsTheDepthLimitAndRejectsOneLevelMore) {
  EXPECT_EQ(ParseJson(Nested(kMaxJsonDepth), "x", 1 << 20).dump(), Nested(kMaxJsonDepth));
  const std::string objects = [] {
    std::string s;
    for (int k = 0; k < kMaxJsonDepth; ++k) s += "{\"a\":";
    s += "1";
    for (int k = 0; k < kMaxJsonDepth; ++k) s += "}";
    return s;
  }();
  EXPECT_NO_THROW(ParseJson(objects, "x", 1 << 20));
  EXPECT_EQ(ErrorOf(Nested(kMaxJsonDepth + 1)),
            "test input 'x': arrays and objects nest deeper than 64 levels, the limit of "
            "foothold's JSON readers");
  EXPECT_NE(ErrorOf("{\"a\":" + objects + "}").find("deeper than 64 levels"), std::string::npos);
}

TEST(ParseJson, HundredThousandOpenBracketsAreAnInputErrorNotACrash) {
  std::string objects;
  for (int k = 0; k < 100000; ++k) objects += "{\"a\":";
  for (const std::string& text : {std::string(100000, '['), Nested(100000), objects,
                                  "[" + objects + std::string(50000, '[')}) {
    const std::string error = ErrorOf(text);
    EXPECT_NE(error.find("test input 'x': arrays and objects nest deeper than 64 levels"),
              std::string::npos)
        << error;
  }
}

TEST(ParseJson, SizeAndSyntaxErrorsNameTheInputAndStayShort) {
  EXPECT_EQ(ErrorOf("[1,2]", 4), "test input 'x': 5 bytes, more than the limit of 4 bytes");
  EXPECT_NO_THROW(ParseJson("[1,2]", "x", 5));
  const std::string bad = ErrorOf("[1, tru]");
  EXPECT_EQ(bad.rfind("test input 'x': not valid JSON ([json.exception.parse_error.101]", 0), 0u)
      << bad;
  // An unterminated 1 MB string: nlohmann quotes the whole token; the message keeps 200 chars.
  const std::string long_token = ErrorOf("\"" + std::string(1000000, 'a'));
  EXPECT_LT(long_token.size(), 260u) << long_token;
  EXPECT_NE(long_token.find("...)"), std::string::npos);
  EXPECT_NE(ErrorOf("").find("not valid JSON"), std::string::npos);
  EXPECT_NE(ErrorOf("1e999").find("not valid JSON"), std::string::npos);
  EXPECT_NE(ErrorOf("\"\xff\"").find("not valid JSON"), std::string::npos);
}

TEST(QuoteForMessage, CutsLongTextAtACharacterAndBlanksControlCharacters) {
  EXPECT_EQ(QuoteForMessage("short"), "short");
  EXPECT_EQ(QuoteForMessage("a\nb\tc\r"), "a b c ");
  const std::string cut = QuoteForMessage(std::string(1000, 'x'));
  EXPECT_EQ(cut, std::string(kMaxQuotedChars, 'x') + "...");
  // "é" is two bytes; a cut between them keeps neither.
  EXPECT_EQ(QuoteForMessage("abc\xC3\xA9", 4), "abc...");
  EXPECT_EQ(QuoteForMessage("abc\xC3\xA9", 5), "abc\xC3\xA9");
}

TEST(JsonForMessage, QuotesAPrefixOfDeepOrHugeValues) {
  EXPECT_EQ(JsonForMessage(nlohmann::json::parse(R"({"a":[1,2.5,"x"],"b":null})")),
            R"({"a":[1,2.5,"x"],"b":null})");
  // 5 million elements: the message quotes 80 characters.
  const nlohmann::json huge(5000000, 7);
  EXPECT_EQ(
      JsonForMessage(huge), "[" + [] {
        std::string s;
        while (s.size() < kMaxQuotedChars - 1) s += "7,";
        return s.substr(0, kMaxQuotedChars - 1);
      }() + "...");
  // A value 100,000 levels deep (built without the parser) costs 80 levels of recursion.
  nlohmann::json deep = nlohmann::json::array();
  nlohmann::json* innermost = &deep;
  for (int k = 0; k < 100000; ++k) {
    innermost->push_back(nlohmann::json::array());
    innermost = &innermost->back();
  }
  EXPECT_EQ(JsonForMessage(deep), std::string(kMaxQuotedChars, '[') + "...");
  EXPECT_EQ(JsonForMessage(std::string(500, 'q')).size(), kMaxQuotedChars + 3);
  EXPECT_EQ(JsonForMessage(std::string("\xff")), "\"\xEF\xBF\xBD\"");  // U+FFFD
}

}  // namespace
}  // namespace foothold
