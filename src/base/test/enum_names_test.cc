#include "foothold/base/enum_names.h"

#include <gtest/gtest.h>

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "foothold/base/leg.h"

namespace foothold {
namespace {

enum class Shape { kStatic, kLine, kRect };
constexpr EnumNameTable<Shape, 3> kShapeNames{
    {{Shape::kStatic, "static"}, {Shape::kLine, "line"}, {Shape::kRect, "rect"}}};

enum class Pair { kA, kB, kUnnamed };
constexpr EnumNameTable<Pair, 2> kPairNames{{{Pair::kA, "a"}, {Pair::kB, "b"}}};

TEST(EnumNames, NameOfEachValue) {
  EXPECT_EQ(EnumName(kShapeNames, Shape::kStatic), std::optional<std::string_view>("static"));
  EXPECT_EQ(EnumName(kShapeNames, Shape::kLine), std::optional<std::string_view>("line"));
  EXPECT_EQ(EnumName(kShapeNames, Shape::kRect), std::optional<std::string_view>("rect"));
  EXPECT_FALSE(EnumName(kPairNames, Pair::kUnnamed).has_value());
  static_assert(*EnumName(kShapeNames, Shape::kRect) == "rect", "constexpr name");
}

TEST(EnumNames, ParseExactAndIgnoringCase) {
  EXPECT_EQ(ParseEnum(kShapeNames, "line"), Shape::kLine);
  EXPECT_EQ(ParseEnum(kShapeNames, "static"), Shape::kStatic);
  EXPECT_FALSE(ParseEnum(kShapeNames, "Line").has_value());
  EXPECT_FALSE(ParseEnum(kShapeNames, "lin").has_value());
  EXPECT_FALSE(ParseEnum(kShapeNames, "").has_value());
  EXPECT_EQ(ParseEnumIgnoringCase(kShapeNames, "ReCt"), Shape::kRect);
  EXPECT_FALSE(ParseEnumIgnoringCase(kShapeNames, "rects").has_value());
  EXPECT_TRUE(EqualIgnoringAsciiCase("Rect+Check", "rect+CHECK"));
  EXPECT_FALSE(EqualIgnoringAsciiCase("rect", "rect+check"));
  static_assert(*ParseEnum(kShapeNames, "rect") == Shape::kRect, "constexpr parse");
}

TEST(EnumNames, JoinedForMessages) {
  EXPECT_EQ(JoinEnumNames(kShapeNames), "static, line or rect");
  EXPECT_EQ(JoinEnumNames(kShapeNames, ", "), "static, line, rect");
  EXPECT_EQ(JoinEnumNames(kShapeNames, " and ", "; "), "static; line and rect");
  EXPECT_EQ(JoinEnumNames(kPairNames), "a or b");
  constexpr EnumNameTable<Pair, 1> kOne{{{Pair::kA, "a"}}};
  EXPECT_EQ(JoinEnumNames(kOne), "a");
}

TEST(EnumNames, LegTable) {
  EXPECT_EQ(JoinEnumNames(kLegNames), "LF, RF, LB or RB");
  for (const Leg leg : kAllLegs) EXPECT_EQ(ParseEnum(kLegNames, LegName(leg)), leg);
  for (std::size_t k = 0; k < kAllLegs.size(); ++k) EXPECT_EQ(kLegNames[k].first, kAllLegs[k]);
  EXPECT_EQ(ParseLeg("lb"), Leg::kLB);
  EXPECT_FALSE(ParseEnum(kLegNames, "lb").has_value());
}

}  // namespace
}  // namespace foothold
