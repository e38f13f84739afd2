#include "foothold/planning/cost_weights.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>

#include "foothold/base/error.h"
#include "foothold/base/json_parse.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

namespace fs = std::filesystem;

using ::foothold::testing::ScratchPath;

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// Expects `fn` to throw InputError whose message contains every string of `parts`.
template <typename Fn>
void ExpectInputError(Fn fn, const std::vector<std::string>& parts) {
  try {
    fn();
    ADD_FAILURE() << "no InputError thrown";
  } catch (const InputError& e) {
    for (const auto& part : parts) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
          << "message '" << e.what() << "' lacks '" << part << "'";
    }
  }
}

TEST(PaperWeights, EveryEntryOfTable4) {
  // Table 4 of the paper, typed in again column by column (W_LF, W_RF, W_LB, W_RB).
  const double lf[11] = {3.78e-5,  3.46e-4, -1.91e-4, 1.46e-4, 1.88e-5, 3.39e-4,
                         -0.98e-4, 9.56e-5, 1.68e-5,  1.67e-6, 1.70e-6};
  const double rf[11] = {1.77e-5,  2.90e-4, -1.95e-4, -3.89e-5, 2.99e-5, 3.88e-4,
                         -2.17e-4, 3.25e-5, 3.76e-6,  -1.13e-5, 4.67e-6};
  const double lb[11] = {3.86e-6,  4.60e-4,  4.83e-5, -1.65e-4, 2.63e-5, 3.68e-4,
                         -2.37e-5, -1.29e-4, 1.58e-5, -6.89e-6, 5.77e-6};
  const double rb[11] = {7.87e-6,  4.67e-4,  9.17e-6,  1.37e-4,  2.58e-5, 4.65e-4,
                         -8.65e-6, -1.48e-4, -8.64e-6, -1.66e-5, 1.33e-5};
  const CostWeights w = PaperWeights();
  for (int k = 0; k < 11; ++k) {
    EXPECT_EQ(w.ForLeg(Leg::kLF)(k), lf[k]) << "row " << k + 1;
    EXPECT_EQ(w.ForLeg(Leg::kRF)(k), rf[k]) << "row " << k + 1;
    EXPECT_EQ(w.ForLeg(Leg::kLB)(k), lb[k]) << "row " << k + 1;
    EXPECT_EQ(w.ForLeg(Leg::kRB)(k), rb[k]) << "row " << k + 1;
  }
  // Spot checks of the brief's examples and the sign pattern.
  EXPECT_EQ(w.ForLeg(Leg::kLF)(0), 3.78e-5);
  EXPECT_EQ(w.ForLeg(Leg::kLF)(6), -9.8e-5);
  EXPECT_NE(w.source.find("Table 4"), std::string::npos);
}

TEST(CostWeights, CostIsDotProduct) {
  CostWeights w;
  w.ForLeg(Leg::kRB) << 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11;
  Eigen::Matrix<double, 11, 1> xi;
  xi << 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, -1;  // 1*1 + 11*(-1)
  EXPECT_DOUBLE_EQ(w.Cost(Leg::kRB, xi), -10.0);
  EXPECT_DOUBLE_EQ(w.Cost(Leg::kLF, xi), 0.0);  // LF left at zero
  // Paper weights on flat ground at the default foothold: slope 0, concavity 90, uphill 90.
  const CostWeights paper = PaperWeights();
  xi << 0, 0, 90, 90, 0, 0, 90, 90, 0, 0, 0;
  EXPECT_NEAR(paper.Cost(Leg::kLF, xi), 90 * (-1.91e-4 + 1.46e-4 - 0.98e-4 + 9.56e-5), 1e-15);
}

TEST(CostWeights, JsonRoundTripIsExact) {
  std::mt19937_64 rng(20190101);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-12, 4);
  CostWeights w;
  for (auto& v : w.legs) {
    for (int k = 0; k < 11; ++k) v(k) = mantissa(rng) * std::pow(10.0, exponent(rng));
  }
  w.legs[Leg::kLB](5) = 0.1 + 0.2;  // a value with a long decimal expansion
  w.legs[Leg::kRB](0) = std::numeric_limits<double>::denorm_min();
  w.legs[Leg::kRB](1) = -std::numeric_limits<double>::max();
  w.source = "test";
  w.units = std::string(kRawFeatureUnits);
  w.training = {{"folds", 5}};
  const std::string path = ScratchPath("roundtrip.json");
  SaveWeights(path, w);
  const CostWeights back = LoadWeights(path);
  for (const Leg leg : kAllLegs) {
    for (int k = 0; k < 11; ++k) {
      const double a = w.legs[leg](k), b = back.legs[leg](k);
      EXPECT_EQ(std::memcmp(&a, &b, sizeof(double)), 0) << "leg " << LegIndex(leg) << " k " << k;
    }
  }
  EXPECT_EQ(back.source, "test");
  EXPECT_EQ(back.units, std::string(kRawFeatureUnits));
  EXPECT_EQ(back.training.at("folds").get<int>(), 5);
  // Paper preset survives a round trip too.
  SaveWeights(path, PaperWeights());
  const CostWeights paper = LoadWeights(path);
  for (const Leg leg : kAllLegs) EXPECT_EQ(paper.legs[leg], PaperWeights().legs[leg]);
}

TEST(CostWeights, FileFormatMatchesDesign) {
  const nlohmann::ordered_json j = WeightsToJson(PaperWeights());
  ASSERT_TRUE(j.at("features").is_array());
  EXPECT_EQ(j.at("features").size(), 11u);
  EXPECT_EQ(j.at("features").at(0), "curvature_2cm");
  EXPECT_EQ(j.at("features").at(7), "uphill_5cm");
  EXPECT_EQ(j.at("features").at(10), "forward");
  for (const char* leg : {"LF", "RF", "LB", "RB"}) EXPECT_EQ(j.at("legs").at(leg).size(), 11u);
  EXPECT_DOUBLE_EQ(j.at("legs").at("RB").at(10).get<double>(), 1.33e-5);
  EXPECT_FALSE(j.contains("training"));
  // Keys in the order of docs/LEARNING.md, legs in Table 4 order.
  EXPECT_EQ(j.begin().key(), "features");
  std::vector<std::string> legs;
  for (const auto& [key, value] : j.at("legs").items()) legs.push_back(key);
  EXPECT_EQ(legs, (std::vector<std::string>{"LF", "RF", "LB", "RB"}));
}

// A valid weights file text with one edit applied.
std::string EditedPaperJson(const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json j = nlohmann::json::parse(WeightsToJson(PaperWeights()).dump());
  edit(j);
  return j.dump();
}

TEST(CostWeights, BadFilesNameTheFile) {
  const std::string path = ScratchPath("bad.json");
  auto load = [&] { return LoadWeights(path); };

  WriteText(path, "{not json");
  ExpectInputError(load, {path, "not valid JSON"});

  WriteText(path, EditedPaperJson([](nlohmann::json& j) { j["legs"].erase("LB"); }));
  ExpectInputError(load, {path, "leg LB"});

  WriteText(path, EditedPaperJson([](nlohmann::json& j) { j["legs"]["RF"].erase(3); }));
  ExpectInputError(load, {path, "RF", "11"});

  WriteText(path, EditedPaperJson([](nlohmann::json& j) { j["legs"]["RB"][4] = nullptr; }));
  ExpectInputError(load, {path, "RB", "curvature_5cm"});

  WriteText(path, EditedPaperJson([](nlohmann::json& j) { j["legs"]["LF"][0] = "1.0"; }));
  ExpectInputError(load, {path, "LF"});

  WriteText(path, EditedPaperJson([](nlohmann::json& j) { j["legs"]["XX"] = j["legs"]["LF"]; }));
  ExpectInputError(load, {path, "XX"});

  WriteText(path, EditedPaperJson([](nlohmann::json& j) { j["features"][1] = "slope"; }));
  ExpectInputError(load, {path, "slope", "slope_2cm"});

  WriteText(path, EditedPaperJson([](nlohmann::json& j) { j.erase("features"); }));
  ExpectInputError(load, {path, "features"});

  WriteText(path, EditedPaperJson([](nlohmann::json& j) { j["features"].erase(10); }));
  ExpectInputError(load, {path, "features"});

  // Overflowing literal: nlohmann refuses it while parsing.
  std::string text = EditedPaperJson([](nlohmann::json&) {});
  text.replace(text.find("3.78e-05"), 8, "1e999");
  WriteText(path, text);
  ExpectInputError(load, {path, "1e999"});

  ExpectInputError([] { LoadWeights("/nonexistent/w.json"); }, {"/nonexistent/w.json"});
}

TEST(CostWeights, DeepOrLargeFilesAreAnInputErrorNamingTheFile) {
  const std::string path = ScratchPath("deep.json");
  auto load = [&] { return LoadWeights(path); };
  WriteText(path, std::string(100000, '['));
  ExpectInputError(load, {"weights file '" + path + "'", "deeper than 64 levels"});
  WriteText(path, std::string(100000, '[') + std::string(100000, ']'));
  ExpectInputError(load, {path, "deeper than 64 levels"});
  // Through --weights too.
  ExpectInputError([&] { return LoadWeightsOrPreset(path); }, {path, "deeper than 64 levels"});
  // A deep training report (a free-form object) is bounded the same way.
  WriteText(path, EditedPaperJson([](nlohmann::json& j) {
              nlohmann::json* inner = &j["training"];
              for (int k = 0; k < 64; ++k) inner = &(*inner)["x"];
              *inner = 1;
            }));
  ExpectInputError(load, {path, "deeper than 64 levels"});

  WriteText(path, std::string(kMaxWeightsFileBytes + 1, ' '));
  const std::string over = std::to_string(kMaxWeightsFileBytes + 1);
  const std::string limit = std::to_string(kMaxWeightsFileBytes);
  ExpectInputError(load, {"weights file '" + path + "' has " + over +
                          " bytes, more than the limit of " + limit + " bytes"});
  ExpectInputError([&] { return ParseWeights(std::string(kMaxWeightsFileBytes + 1, ' '), "t"); },
                   {"weights file 't': " + over + " bytes"});
}

TEST(CostWeights, MessagesQuoteAtMostEightyCharactersOfAValue) {
  const nlohmann::json huge(100000, 0.5);
  const std::vector<std::function<void(nlohmann::json&)>> edits{
      [&](nlohmann::json& j) { j["features"] = huge; },
      [&](nlohmann::json& j) { j["features"][3] = huge; },
      [&](nlohmann::json& j) { j["legs"]["LB"] = huge; },
      [&](nlohmann::json& j) { j["legs"]["LB"][7] = huge; },
      [&](nlohmann::json& j) { j["legs"]["LB"][7] = std::string(100000, 'w'); },
  };
  for (const auto& edit : edits) {
    try {
      ParseWeights(EditedPaperJson(edit), "w.json");
      ADD_FAILURE();
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_LT(msg.size(), 250u) << msg;
      EXPECT_NE(msg.find("w.json"), std::string::npos) << msg;
      EXPECT_NE(msg.find("..."), std::string::npos) << msg;
    }
  }
}

TEST(CostWeights, SaveRefusesNonFinite) {
  CostWeights w = PaperWeights();
  w.ForLeg(Leg::kLB)(2) = std::nan("");
  const std::string path = ScratchPath("nan.json");
  fs::remove(path);
  ExpectInputError([&] { SaveWeights(path, w); }, {path, "LB", "concavity_2cm"});
  EXPECT_FALSE(fs::exists(path));  // nothing written
}

TEST(CostWeights, LoadWeightsOrPreset) {
  const CostWeights paper = LoadWeightsOrPreset("paper");
  EXPECT_EQ(paper.ForLeg(Leg::kRF)(1), 2.90e-4);

  const std::string path = ScratchPath("preset.json");
  CostWeights w;
  w.ForLeg(Leg::kLB)(8) = 42.0;
  SaveWeights(path, w);
  EXPECT_EQ(LoadWeightsOrPreset(path).ForLeg(Leg::kLB)(8), 42.0);

  ExpectInputError([] { LoadWeightsOrPreset(""); }, {"--weights"});
  ExpectInputError([] { LoadWeightsOrPreset("no_such_weights.json"); }, {"no_such_weights.json"});
  // A mistyped preset names the presets.
  ExpectInputError([] { LoadWeightsOrPreset("papr"); },
                   {"weights file 'papr' does not exist; the presets are: paper, default"});

  if (!fs::exists(DefaultWeightsPath())) {
    ExpectInputError([] { LoadWeightsOrPreset("default"); }, {"no shipped weights"});
  } else {
    const CostWeights def = LoadWeightsOrPreset("default");
    for (const auto& v : def.legs) EXPECT_TRUE(v.allFinite());
  }

  // FOOTHOLD_DEFAULT_WEIGHTS overrides the shipped file, and a missing one is named.
  ASSERT_EQ(::setenv("FOOTHOLD_DEFAULT_WEIGHTS", path.c_str(), 1), 0);
  EXPECT_EQ(DefaultWeightsPath(), path);
  EXPECT_EQ(LoadWeightsOrPreset("default").ForLeg(Leg::kLB)(8), 42.0);
  const std::string missing = ScratchPath("missing_default.json");
  ASSERT_EQ(::setenv("FOOTHOLD_DEFAULT_WEIGHTS", missing.c_str(), 1), 0);
  ExpectInputError([] { LoadWeightsOrPreset("default"); },
                   {"no shipped weights", "missing_default.json"});
  ASSERT_EQ(::unsetenv("FOOTHOLD_DEFAULT_WEIGHTS"), 0);
}

// The shipped weights say how they were made (commands, seed, terrain), not a temporary path of
// the machine that made them.
TEST(CostWeights, ShippedWeightsSourceNamesTheRecipe) {
  const std::string path = DefaultWeightsPath();
  if (!fs::exists(path)) GTEST_SKIP() << "no shipped weights at " << path;
  const CostWeights shipped = LoadWeights(path);
  EXPECT_EQ(shipped.source.find("/tmp"), std::string::npos) << shipped.source;
  for (const char* part : {"make_default_weights.sh", "--scene steps", "--seed 7", "train"}) {
    EXPECT_NE(shipped.source.find(part), std::string::npos) << part << ": " << shipped.source;
  }
}

}  // namespace
}  // namespace foothold
