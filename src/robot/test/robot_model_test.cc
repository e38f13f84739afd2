#include "foothold/robot/robot_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "foothold/base/error.h"
#include "foothold/base/json_parse.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

// Runs `fn`, expects InputError, returns its message.
template <typename Fn>
std::string ErrorOf(Fn&& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

using ::foothold::testing::ScratchPath;

// Writes `text` to the scratch file `name` and returns its path.
std::string WriteScratch(const std::string& name, const std::string& text) {
  const std::string path = ScratchPath(name);
  std::ofstream(path) << text;
  return path;
}

TEST(RobotModelTest, PaperValues) {
  const RobotModel m = RobotModel::Paper();
  // Table 1.
  EXPECT_EQ(m.a, 0.5007);
  EXPECT_EQ(m.b, 0.175);
  EXPECT_EQ(m.c, 0.0852);
  EXPECT_EQ(m.d, 0.31);
  EXPECT_EQ(m.e, 0.3557);
  // Table 2.
  EXPECT_EQ(m.alpha_deg.min_deg, -42.6426);
  EXPECT_EQ(m.alpha_deg.max_deg, 31.0461);
  EXPECT_EQ(m.beta_deg.min_deg, 14.1359);
  EXPECT_EQ(m.beta_deg.max_deg, 120.3034);
  EXPECT_EQ(m.gamma_deg.min_deg, 81.5307);
  EXPECT_EQ(m.gamma_deg.max_deg, 180.7252);
  // Section 2.2 and 6.2.
  EXPECT_EQ(m.d_l, 0.96);
  EXPECT_EQ(m.d_r, 1.02);
  EXPECT_EQ(m.delta_b, 0.125);
  EXPECT_EQ(m.body_height_m, 0.62);
  EXPECT_EQ(m.foot_radius_m, 0.03);
  EXPECT_NEAR(m.MaxReach(), 0.7509, 1e-12);
  EXPECT_NO_THROW(m.Validate());
  // The paper's d_r = 1.02 m exceeds 2a = 1.0014 m: Eq. 2's upper bound is only a warning.
  const auto warnings = m.ValidationWarnings();
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("d_r <= 2a"), std::string::npos) << warnings[0];
}

TEST(RobotModelTest, ValidateNamesTheBrokenInequality) {
  RobotModel m;
  m.d_l = 1.1;  // > d_r
  EXPECT_NE(ErrorOf([&] { m.Validate(); }).find("Eq. 2 requires 0 < d_l <= d_r, got d_l = 1.1"),
            std::string::npos);
  m = RobotModel{};
  m.d_l = 0.0;
  EXPECT_NE(ErrorOf([&] { m.Validate(); }).find("d_l must be a positive length"),
            std::string::npos);
  m = RobotModel{};
  m.delta_b = 0.6;  // 0.62 tan(42.6426 deg) = 0.57097 m
  const std::string eq3 = ErrorOf([&] { m.Validate(); });
  EXPECT_NE(eq3.find("Eq. 3 requires 0 < delta_b <= h tan(alpha_max)"), std::string::npos) << eq3;
  EXPECT_NE(eq3.find("0.57097"), std::string::npos) << eq3;
  m = RobotModel{};
  m.delta_b = -0.1;
  EXPECT_NE(ErrorOf([&] { m.Validate(); }).find("delta_b must be a positive length"),
            std::string::npos);
  m = RobotModel{};
  m.e = -0.3;
  EXPECT_NE(ErrorOf([&] { m.Validate(); }).find("e must be a positive length"), std::string::npos);
  m = RobotModel{};
  m.beta_deg = {50.0, 20.0};
  EXPECT_NE(ErrorOf([&] { m.Validate(); }).find("joint range beta_deg"), std::string::npos);
  m = RobotModel{};
  m.gamma_deg = {-180.0, 200.0};
  EXPECT_NE(ErrorOf([&] { m.Validate(); }).find("less than 360"), std::string::npos);
}

TEST(RobotModelTest, LimitsHelpers) {
  const RobotModel m;
  EXPECT_TRUE(WithinLimits(m, JointAngles::FromDegrees(-11.4, 53.5, 110.4)));
  EXPECT_TRUE(DescribeLimitViolations(m, JointAngles::FromDegrees(0, 50, 100)).empty());
  const JointAngles bad = JointAngles::FromDegrees(35.0, 10.0, 100.0);
  EXPECT_FALSE(WithinLimits(m, bad));
  EXPECT_EQ(DescribeLimitViolations(m, bad),
            "alpha = 35.0000 deg outside [-42.6426, 31.0461], beta = 10.0000 deg outside "
            "[14.1359, 120.3034]");
}

TEST(RobotModelTest, LoadJsonAndYamlKeepDefaultsForMissingKeys) {
  const RobotModel json = LoadRobotModel(
      WriteScratch("robot.json", R"({"a": 0.6, "beta_deg": [10, 130], "body_height": 0.7})"));
  EXPECT_EQ(json.a, 0.6);
  EXPECT_EQ(json.beta_deg.min_deg, 10.0);
  EXPECT_EQ(json.beta_deg.max_deg, 130.0);
  EXPECT_EQ(json.body_height_m, 0.7);
  EXPECT_EQ(json.b, 0.175);  // default kept
  EXPECT_EQ(json.gamma_deg.max_deg, 180.7252);

  const RobotModel yaml = LoadRobotModel(
      WriteScratch("robot.yaml", "d: 0.33\ngamma_deg: [80, 175]\nfoot_radius: 0.02\n"));
  EXPECT_EQ(yaml.d, 0.33);
  EXPECT_EQ(yaml.gamma_deg.min_deg, 80.0);
  EXPECT_EQ(yaml.foot_radius_m, 0.02);
  EXPECT_EQ(yaml.a, 0.5007);

  const RobotModel empty_yaml = LoadRobotModel(WriteScratch("empty.yml", ""));
  EXPECT_EQ(empty_yaml.e, 0.3557);
  const RobotModel empty_json = LoadRobotModel(WriteScratch("empty.json", "{}"));
  EXPECT_EQ(empty_json.delta_b, 0.125);
}

TEST(RobotModelTest, SaveLoadRoundTrip) {
  RobotModel m;
  m.a = 0.55;
  m.alpha_deg = {-40.0, 30.0};
  m.foot_radius_m = 0.025;
  const std::string path = ScratchPath("saved.json");
  SaveRobotModelJson(m, path);
  const RobotModel back = LoadRobotModel(path);
  EXPECT_EQ(back.a, 0.55);
  EXPECT_EQ(back.alpha_deg.min_deg, -40.0);
  EXPECT_EQ(back.alpha_deg.max_deg, 30.0);
  EXPECT_EQ(back.foot_radius_m, 0.025);
  EXPECT_EQ(back.d_r, 1.02);
  // The saved text is also valid YAML with the same meaning.
  const RobotModel as_yaml = ParseRobotModel(RobotModelToJsonString(m), true, "text");
  EXPECT_EQ(as_yaml.a, 0.55);
  EXPECT_EQ(as_yaml.alpha_deg.min_deg, -40.0);
}

TEST(RobotModelTest, LoadErrorsNameKeyAndFile) {
  const std::string unknown = WriteScratch("unknown.json", R"({"a": 0.5, "legs": 4})");
  std::string msg = ErrorOf([&] { LoadRobotModel(unknown); });
  EXPECT_NE(msg.find("unknown key 'legs'"), std::string::npos) << msg;
  EXPECT_NE(msg.find(unknown), std::string::npos) << msg;

  const std::string unknown_yaml = WriteScratch("unknown.yaml", "a: 0.5\nthigh: 0.3\n");
  msg = ErrorOf([&] { LoadRobotModel(unknown_yaml); });
  EXPECT_NE(msg.find("unknown key 'thigh'"), std::string::npos) << msg;
  EXPECT_NE(msg.find(unknown_yaml), std::string::npos) << msg;

  msg = ErrorOf([&] { LoadRobotModel(WriteScratch("type.json", R"({"c": "long"})")); });
  EXPECT_NE(msg.find("key 'c' must be a number"), std::string::npos) << msg;
  msg = ErrorOf([&] { LoadRobotModel(WriteScratch("type.yaml", "c: long\n")); });
  EXPECT_NE(msg.find("key 'c' must be a number"), std::string::npos) << msg;
  msg = ErrorOf([&] { LoadRobotModel(WriteScratch("range.yaml", "alpha_deg: [1, 2, 3]\n")); });
  EXPECT_NE(msg.find("key 'alpha_deg' must be a pair"), std::string::npos) << msg;
  msg = ErrorOf([&] { LoadRobotModel(WriteScratch("bad.json", "{\"a\": 0.5,")); });
  EXPECT_NE(msg.find("not valid JSON"), std::string::npos) << msg;
  msg = ErrorOf([&] { LoadRobotModel(WriteScratch("bad.yaml", "a: [0.5\n")); });
  EXPECT_NE(msg.find("not valid YAML"), std::string::npos) << msg;
  msg = ErrorOf([&] { LoadRobotModel(WriteScratch("list.yaml", "- 1\n- 2\n")); });
  EXPECT_NE(msg.find("must be a YAML mapping"), std::string::npos) << msg;
  msg = ErrorOf([&] { LoadRobotModel(WriteScratch("list.json", "[1, 2]")); });
  EXPECT_NE(msg.find("must be a JSON object"), std::string::npos) << msg;
  msg = ErrorOf([&] { LoadRobotModel(WriteScratch("bool.json", R"({"d": true})")); });
  EXPECT_NE(msg.find("key 'd' must be a number"), std::string::npos) << msg;
  msg = ErrorOf([&] { LoadRobotModel(WriteScratch("robot.txt", "{}")); });
  EXPECT_NE(msg.find("unknown extension"), std::string::npos) << msg;
  msg = ErrorOf([&] { LoadRobotModel(ScratchPath("missing.json")); });
  EXPECT_NE(msg.find("missing.json"), std::string::npos) << msg;
  // Validation failures name the file too.
  const std::string eq2 = WriteScratch("eq2.yaml", "d_l: 1.5\n");
  msg = ErrorOf([&] { LoadRobotModel(eq2); });
  EXPECT_NE(msg.find(eq2), std::string::npos) << msg;
  EXPECT_NE(msg.find("Eq. 2"), std::string::npos) << msg;
}

TEST(RobotModelTest, ImplausibleLengthsAndAnglesAreRejectedNamingTheField) {
  const char* lengths[] = {"a",   "b",   "c",       "d",           "e",
                           "d_l", "d_r", "delta_b", "body_height", "foot_radius"};
  for (const char* name : lengths) {
    SCOPED_TRACE(name);
    const std::string path =
        WriteScratch("implausible.json", std::string("{\"") + name + "\": 1e6}");
    const std::string message = ErrorOf([&] { LoadRobotModel(path); });
    // d_l and d_r may trip Eq. 2 first; every other field is named by its own limit.
    if (std::string(name) == "d_l") {
      EXPECT_NE(message.find("d_l"), std::string::npos) << message;
      continue;
    }
    EXPECT_EQ(message, "robot model file '" + path + "': robot model: " + name +
                           " must be a positive length of at most 5 m, got 1000000");
  }
  RobotModel m;
  m.a = kMaxRobotLengthM;
  EXPECT_NO_THROW(m.Validate());
  m.a = 5.000001;
  EXPECT_NE(ErrorOf([&] { m.Validate(); }).find("a must be a positive length of at most 5 m"),
            std::string::npos);
  m = RobotModel{};
  m.alpha_deg = {-400.0, 31.0};
  EXPECT_EQ(ErrorOf([&] { m.Validate(); }),
            "robot model: joint range alpha_deg needs min < max inside [-360, 360] deg spanning "
            "less than 360 deg, got [-400, 31]");
  m = RobotModel{};
  m.gamma_deg = {80.0, 1e9};
  EXPECT_NE(ErrorOf([&] { m.Validate(); }).find("gamma_deg"), std::string::npos);
  m = RobotModel{};
  m.beta_deg = {NAN, 10.0};
  EXPECT_NE(ErrorOf([&] { m.Validate(); }).find("beta_deg"), std::string::npos);
}

TEST(RobotModelTest, DeepOrLargeFilesAreAnInputErrorNamingTheFile) {
  const std::string open(100000, '[');
  const std::string closed = open + std::string(100000, ']');
  for (const std::string& text : {open, closed, "{\"a\": " + closed + "}"}) {
    const std::string json = WriteScratch("deep.json", text);
    std::string msg = ErrorOf([&] { LoadRobotModel(json); });
    EXPECT_NE(msg.find("robot model file '" + json + "': arrays and objects nest deeper than 64"),
              std::string::npos)
        << msg;
    // yaml-cpp's parser recurses once per level and stops at 500 levels itself.
    const std::string yaml = WriteScratch("deep.yaml", text);
    msg = ErrorOf([&] { LoadRobotModel(yaml); });
    EXPECT_NE(msg.find("robot model file '" + yaml + "': not valid YAML"), std::string::npos)
        << msg;
  }
  std::string block;  // block sequences nest without brackets
  for (int k = 0; k < 100000; ++k) block += "- ";
  std::string msg = ErrorOf([&] { LoadRobotModel(WriteScratch("block.yaml", block + "1\n")); });
  EXPECT_NE(msg.find("nested deeper than the YAML parser's limit of 500 levels at line 1"),
            std::string::npos)
      << msg;
  msg = ErrorOf([&] { ParseRobotModel(closed, /*yaml=*/true, "text"); });
  EXPECT_EQ(msg,
            "text: not valid YAML (nested deeper than the YAML parser's limit of 500 levels "
            "at line 1)");

  const std::string big(kMaxRobotModelFileBytes + 1, ' ');
  for (const char* name : {"big.json", "big.yaml"}) {
    const std::string path = WriteScratch(name, big);
    msg = ErrorOf([&] { LoadRobotModel(path); });
    EXPECT_EQ(msg, "robot model file '" + path +
                       "' has 1048577 bytes, more than the limit of 1048576 bytes");
  }
  msg = ErrorOf([&] { ParseRobotModel(big, /*yaml=*/true, "text"); });
  EXPECT_EQ(msg, "text: 1048577 bytes, more than the limit of 1048576 bytes");
}

TEST(RobotModelTest, MessagesQuoteAtMostEightyCharactersOfAKeyOrValue) {
  // YAML's plain keys end at 1024 characters; JSON keys and YAML values may be longer.
  const std::string cut_k = std::string(kMaxQuotedChars, 'k') + "...'";
  const std::string cut_v = std::string(kMaxQuotedChars, 'v') + "...'";
  const struct {
    std::string text;
    bool yaml;
    std::string cut;
  } cases[] = {
      {"{\"" + std::string(100000, 'k') + "\": 1}", false, cut_k},
      {std::string(1000, 'k') + ": 1\n", true, cut_k},
      {"c: " + std::string(100000, 'v') + "\n", true, cut_v},
  };
  for (const auto& c : cases) {
    const std::string msg = ErrorOf([&] { ParseRobotModel(c.text, c.yaml, "text"); });
    EXPECT_LT(msg.size(), 300u) << msg;
    EXPECT_NE(msg.find(c.cut), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace foothold
