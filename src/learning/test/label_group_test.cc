#include "foothold/learning/label_group.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "foothold/base/error.h"
#include "foothold/base/json_parse.h"
#include "foothold_testing/scratch_dir.h"
#include "foothold_testing/synthetic_groups.h"

namespace foothold {
namespace {

namespace fs = std::filesystem;

using ::foothold::testing::ScratchPath;

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// A valid minimal line: only leg, order and features.
std::string MinimalLine(const std::string& leg = "LF", const std::string& order = "[2,0,3,1]") {
  std::string features = "[";
  for (int c = 0; c < 4; ++c) {
    features += c ? ",[" : "[";
    for (int k = 0; k < 11; ++k) {
      if (k) features += ",";
      features += std::to_string(c * 11 + k);
    }
    features += "]";
  }
  features += "]";
  return "{\"leg\":\"" + leg + "\",\"order\":" + order + ",\"features\":" + features + "}";
}

// Expects ReadLabelGroups(path) to fail with a message naming the file, the line and `part`.
void ExpectLineError(const std::string& path, int line, const std::string& part) {
  try {
    ReadLabelGroups(path);
    ADD_FAILURE() << "no InputError for line " << line;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("line " + std::to_string(line) + ":"), std::string::npos) << msg;
    EXPECT_NE(msg.find(part), std::string::npos) << msg << " lacks " << part;
  }
}

TEST(LabelGroups, MinimalLinesAndBlankLines) {
  const std::string path = ScratchPath("minimal.jsonl");
  WriteText(path, MinimalLine() + "\n\n   \r\n" + MinimalLine("rb", "[0,1,2,3]") + "\r\n");
  const auto groups = ReadLabelGroups(path);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].leg, Leg::kLF);
  EXPECT_EQ(groups[0].order, (std::array<int, 4>{2, 0, 3, 1}));
  EXPECT_EQ(groups[0].features[2](5), 27.0);
  EXPECT_EQ(groups[0].features[3](10), 43.0);
  EXPECT_FALSE(groups[0].map_path.has_value());
  EXPECT_FALSE(groups[0].seed.has_value());
  EXPECT_EQ(groups[1].leg, Leg::kRB);
  EXPECT_EQ(GroupsOfLeg(groups, Leg::kRB).size(), 1u);
  EXPECT_TRUE(GroupsOfLeg(groups, Leg::kLB).empty());

  WriteText(path, "");
  EXPECT_TRUE(ReadLabelGroups(path).empty());
}

TEST(LabelGroups, RoundTripWithContextIsExact) {
  auto groups = test::MakeGroups(5, Leg::kLB, test::TrueWeights(), 0.0, 11);
  groups[0].map_path = "terrain.map";
  groups[0].p_W_center = Eigen::Vector2d(1.5, 1.43);
  groups[0].heading_deg = 12.5;
  groups[0].p_W_default = Eigen::Vector2d(1.02, 1.73);
  groups[0].p_W_candidates =
      std::array<Eigen::Vector2d, 4>{Eigen::Vector2d(1.0, 1.7), Eigen::Vector2d(1.1, 1.71),
                                     Eigen::Vector2d(0.1 + 0.2, 1.8), Eigen::Vector2d(1.05, 1.65)};
  groups[0].source = "expert:rules";
  groups[0].seed = 18446744073709551615ull;
  groups[2].source = "human:ana";
  const std::string path = ScratchPath("roundtrip.jsonl");
  WriteLabelGroups(path, groups);

  // One line per group, leg first.
  std::ifstream in(path);
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) {
    ++lines;
    EXPECT_EQ(line.rfind("{\"leg\":\"LB\",\"order\":", 0), 0u) << line;
  }
  EXPECT_EQ(lines, 5);

  const auto back = ReadLabelGroups(path);
  ASSERT_EQ(back.size(), groups.size());
  for (std::size_t g = 0; g < groups.size(); ++g) {
    EXPECT_EQ(back[g].leg, groups[g].leg);
    EXPECT_EQ(back[g].order, groups[g].order);
    for (int c = 0; c < 4; ++c) {
      for (int k = 0; k < 11; ++k) {
        const double a = groups[g].features[c](k), b = back[g].features[c](k);
        EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0);
      }
    }
    EXPECT_EQ(back[g].source, groups[g].source);
  }
  EXPECT_EQ(back[0].map_path, "terrain.map");
  EXPECT_EQ(*back[0].p_W_center, Eigen::Vector2d(1.5, 1.43));
  EXPECT_EQ(*back[0].heading_deg, 12.5);
  EXPECT_EQ(*back[0].p_W_default, Eigen::Vector2d(1.02, 1.73));
  EXPECT_EQ((*back[0].p_W_candidates)[2], Eigen::Vector2d(0.1 + 0.2, 1.8));
  EXPECT_EQ(*back[0].seed, 18446744073709551615ull);
  EXPECT_FALSE(back[1].map_path.has_value());
  EXPECT_FALSE(back[1].p_W_candidates.has_value());
}

TEST(LabelGroups, MalformedLinesNameFileAndLine) {
  const std::string path = ScratchPath("bad.jsonl");
  const std::string good = MinimalLine() + "\n";
  auto with_line3 = [&](const std::string& bad) {
    WriteText(path, good + "\n" + bad + "\n" + good);
  };

  with_line3("{\"leg\":\"LF\",");
  ExpectLineError(path, 3, "not valid JSON");
  with_line3("[1,2]");
  ExpectLineError(path, 3, "JSON object");
  with_line3(MinimalLine("XF"));
  ExpectLineError(path, 3, "unknown leg");
  with_line3(MinimalLine("LF", "[0,1,2,2]"));
  ExpectLineError(path, 3, "permutation");
  with_line3(MinimalLine("LF", "[0,1,2,4]"));
  ExpectLineError(path, 3, "permutation");
  with_line3(MinimalLine("LF", "[0,1,2]"));
  ExpectLineError(path, 3, "order");
  with_line3(MinimalLine("LF", "[0,1.5,2,3]"));
  ExpectLineError(path, 3, "non-integer");

  std::string text = MinimalLine();
  // Wrong length: drop the last number of candidate 0 ("...,9,10]" -> "...,9]").
  std::string short_vec = text;
  short_vec.replace(short_vec.find(",10]"), 4, "]");
  with_line3(short_vec);
  ExpectLineError(path, 3,
                  "feature vector 0 has 10 numbers, the paper feature set 11 (feature 'forward' "
                  "and on missing)");
  // Wrong count: three feature vectors.
  std::string three = text;
  three.replace(three.find(",[33"), std::string::npos, "]}");
  with_line3(three);
  ExpectLineError(path, 3, "must hold 4 feature vectors, found 3");
  // null in place of a number (what a NaN becomes in JSON).
  std::string with_null = text;
  with_null.replace(with_null.find("[11,"), 3, "[null");
  with_line3(with_null);
  ExpectLineError(path, 3, "curvature_2cm of candidate 1 is null");
  // NaN literal is not JSON at all.
  std::string with_nan = text;
  with_nan.replace(with_nan.find("[11,"), 3, "[NaN");
  with_line3(with_nan);
  ExpectLineError(path, 3, "not valid JSON");
  // Missing required keys.
  with_line3("{\"leg\":\"LF\",\"order\":[0,1,2,3]}");
  ExpectLineError(path, 3, "missing \"features\"");
  with_line3("{\"order\":[0,1,2,3]}");
  ExpectLineError(path, 3, "missing \"leg\"");
  // Optional fields of the wrong shape.
  with_line3(text.substr(0, text.size() - 1) + ",\"center\":[1]}");
  ExpectLineError(path, 3, "center");
  with_line3(text.substr(0, text.size() - 1) + ",\"seed\":-3}");
  ExpectLineError(path, 3, "seed");
  with_line3(text.substr(0, text.size() - 1) + ",\"candidates\":[[0,0]]}");
  ExpectLineError(path, 3, "candidates");

  // The bad line may be the last one, without a trailing newline.
  WriteText(path, good + good + "{");
  ExpectLineError(path, 3, "not valid JSON");

  EXPECT_THROW(ReadLabelGroups(ScratchPath("does_not_exist.jsonl")), InputError);
}

// A line made of `levels` nested arrays, closed or not.
std::string DeepLine(int levels, bool closed) {
  return std::string(static_cast<std::size_t>(levels), '[') +
         (closed ? std::string(static_cast<std::size_t>(levels), ']') : std::string());
}

TEST(LabelGroups, DeepLinesAreAnInputErrorNamingFileLineAndLimit) {
  const std::string path = ScratchPath("deep.jsonl");
  const std::string deeper = "arrays and objects nest deeper than 64 levels";
  // 30,000 levels fit in a line; 100,000 '[' are refused for their size before parsing.
  for (bool closed : {false, true}) {
    WriteText(path, MinimalLine() + "\n" + DeepLine(30000, closed) + "\n");
    ExpectLineError(path, 2, deeper);
  }
  WriteText(path, MinimalLine() + "\n" + DeepLine(100000, false) + "\n");
  ExpectLineError(path, 2, "100000 bytes, more than the limit of 65536 bytes");
  // Deep inside an otherwise valid group (a key the reader ignores).
  std::string group = MinimalLine();
  group.insert(group.size() - 1, ",\"extra\":" + DeepLine(65, true));
  WriteText(path, group + "\n");
  ExpectLineError(path, 1, deeper);
  // 64 levels parse (and the group is then rejected for its shape, not its depth).
  WriteText(path, DeepLine(64, true) + "\n");
  ExpectLineError(path, 1, "a group must be a JSON object, found [[[[");
  // ParseLabelGroups names its input the same way.
  try {
    ParseLabelGroups("\n\n" + DeepLine(60000, false), "text");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "label file 'text' line 3: " + deeper + ", the limit of foothold's JSON readers");
  }
}

TEST(LabelGroups, LongLinesAreRejectedAndMessagesQuoteValuesBriefly) {
  const std::string path = ScratchPath("long.jsonl");
  const std::string big(kMaxLabelLineBytes + 1 - 2, '1');
  WriteText(path, MinimalLine() + "\n[" + big + "]\n");
  ExpectLineError(path, 2, "65537 bytes, more than the limit of 65536 bytes");

  // Every field that quotes a bad value, given a 5,000-element array: short messages.
  const std::string huge = "[" + [] {
    std::string s = "0";
    for (int k = 1; k < 5000; ++k) s += ",0";
    return s;
  }() + "]";
  const std::string good_features = [] {
    const std::string line = MinimalLine();
    const auto at = line.find("\"features\":");
    return line.substr(at + 11, line.size() - at - 12);
  }();
  const std::vector<std::string> lines{
      huge,
      R"({"leg":)" + huge + R"(,"order":[0,1,2,3],"features":)" + good_features + "}",
      R"({"leg":"LF","order":)" + huge + R"(,"features":)" + good_features + "}",
      R"({"leg":"LF","order":[0,1,2,3],"features":[)" + huge + "," + huge + "," + huge + "," +
          huge + "]}",
      R"({"leg":"LF","order":[0,1,2,3],"features":[[)" + huge + ",1,2,3,4,5,6,7,8,9,10]," +
          good_features.substr(good_features.find("],[") + 2) + "}",
      MinimalLine().substr(0, MinimalLine().size() - 1) + R"(,"map":)" + huge + "}",
      MinimalLine().substr(0, MinimalLine().size() - 1) + R"(,"center":)" + huge + "}",
      MinimalLine().substr(0, MinimalLine().size() - 1) + R"(,"center":[)" + huge + ",1]}",
      MinimalLine().substr(0, MinimalLine().size() - 1) + R"(,"heading_deg":)" + huge + "}",
      MinimalLine().substr(0, MinimalLine().size() - 1) + R"(,"candidates":)" + huge + "}",
      MinimalLine().substr(0, MinimalLine().size() - 1) + R"(,"source":)" + huge + "}",
      MinimalLine().substr(0, MinimalLine().size() - 1) + R"(,"seed":)" + huge + "}",
      "\"" + std::string(60000, 'x'),  // nlohmann quotes the unterminated token
  };
  for (const std::string& line : lines) {
    ASSERT_LT(line.size(), kMaxLabelLineBytes);
    WriteText(path, line + "\n");
    try {
      ReadLabelGroups(path);
      ADD_FAILURE() << line.substr(0, 100);
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_LT(msg.size(), path.size() + 330) << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
  }
}

TEST(LabelGroups, AWrittenLineWithEveryFieldIsFarBelowTheLineLimit) {
  auto groups = test::MakeGroups(1, Leg::kRB, test::TrueWeights(), 0.0, 9);
  LabelGroup& g = groups[0];
  for (auto& xi : g.features) xi.setConstant(-0.12345678901234567);
  g.map_path = std::string(200, 'm');
  g.p_W_center = Eigen::Vector2d(-1234.5678901234567, -0.12345678901234567);
  g.heading_deg = -179.12345678901234;
  g.p_W_default = g.p_W_center;
  g.p_W_candidates =
      std::array<Eigen::Vector2d, 4>{*g.p_W_center, *g.p_W_center, *g.p_W_center, *g.p_W_center};
  g.source = "human:" + std::string(64, 'n');
  g.seed = std::numeric_limits<std::uint64_t>::max();
  const std::string line = LabelGroupToJson(g).dump();
  EXPECT_LT(line.size(), 2000u) << line;  // the ~1.5 kB + path of kMaxLabelLineBytes' comment
  EXPECT_EQ(ParseLabelGroups(line, "x").size(), 1u);
}

TEST(LabelGroups, WriteRefusesBadGroupsAndWritesNothing) {
  auto groups = test::MakeGroups(3, Leg::kRF, test::TrueWeights(), 0.0, 5);
  groups[1].features[2](4) = std::nan("");
  const std::string path = ScratchPath("refused.jsonl");
  fs::remove(path);
  try {
    WriteLabelGroups(path, groups);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("group 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("curvature_5cm"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
  groups[1].features[2](4) = 0.0;
  groups[2].order = {0, 0, 1, 2};
  EXPECT_THROW(WriteLabelGroups(path, groups), InputError);
  EXPECT_FALSE(fs::exists(path));
}

}  // namespace
}  // namespace foothold
