// `foothold expert` run as a user runs it (the built CLI via popen).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "foothold/learning/label_group.h"
#include "foothold/perception/map_io.h"
#include "foothold_testing/cli_run.h"
#include "foothold_testing/function_maps.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

using ::foothold::testing::CliRun;
using ::foothold::testing::RunCli;
using ::foothold::testing::ScratchPath;

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The training terrain's map, saved once.
const std::string& TrainingMapPath() {
  static const std::string path = [] {
    const auto terrain = MakeTrainingTerrain(7);
    MapOptions options;
    options.origin = Eigen::Vector2d(0.0, 0.0);
    const ElevationMap map =
        BuildElevationMap(SampleTerrain(*terrain), options, "training terrain").map;
    const std::string p = ScratchPath("expert_cli_training.map");
    SaveElevationMap(p, map);
    return p;
  }();
  return path;
}

TEST(ExpertCli, WritesGroupsPerLegAndReportsRuleCounts) {
  const std::string out = ScratchPath("expert_cli_labels.jsonl");
  std::remove(out.c_str());
  const CliRun r =
      RunCli("expert '" + TrainingMapPath() + "' --groups 6 --seed 3 -o '" + out + "' --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["groups"].get<int>(), 6);
  for (const char* leg : {"LF", "RF", "LB", "RB"}) EXPECT_EQ(j["legs"][leg].get<int>(), 6) << leg;
  EXPECT_EQ(j["output"].get<std::string>(), out);
  int decided = 0;
  for (const char* rule : {"shallow_pit", "slope", "collision", "edge", "slide_stick", "distance",
                           "front", "support_triangle", "undecided"}) {
    ASSERT_TRUE(j["rules_decided"].contains(rule)) << rule;
    decided += j["rules_decided"][rule].get<int>();
  }
  EXPECT_EQ(decided, 24 * 6);
  EXPECT_EQ(j["pairs"].get<int>(), 24 * 6);
  const auto groups = ReadLabelGroups(out);
  ASSERT_EQ(groups.size(), 24u);
  for (const LabelGroup& g : groups) {
    ASSERT_TRUE(g.map_path.has_value());
    EXPECT_EQ(*g.map_path, TrainingMapPath());
    EXPECT_EQ(g.source.value_or(""), "expert:rules");
    EXPECT_EQ(g.seed.value_or(0), 3u);
    EXPECT_TRUE(g.p_W_center && g.heading_deg && g.p_W_default && g.p_W_candidates);
  }
  // The same seed writes the same file.
  const std::string first = Slurp(out);
  const CliRun again =
      RunCli("expert '" + TrainingMapPath() + "' --groups 6 --seed 3 -o '" + out + "'");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(Slurp(out), first);
  EXPECT_NE(again.out.find("pairs decided by rule"), std::string::npos) << again.out;
  std::remove(out.c_str());
}

TEST(ExpertCli, NoiseOneRotatesEveryOrder) {
  const std::string clean = ScratchPath("expert_cli_clean.jsonl");
  const std::string noisy = ScratchPath("expert_cli_noisy.jsonl");
  ASSERT_EQ(
      RunCli("expert '" + TrainingMapPath() + "' --groups 4 --seed 8 -o '" + clean + "'").status,
      0);
  const CliRun r = RunCli("expert '" + TrainingMapPath() + "' --groups 4 --seed 8 --noise 1 -o '" +
                          noisy + "' --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["noise_swaps"].get<int>(), 16 * 3);
  const auto a = ReadLabelGroups(clean);
  const auto b = ReadLabelGroups(noisy);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t g = 0; g < a.size(); ++g) {
    const auto& o = a[g].order;
    EXPECT_EQ(b[g].order, (std::array<int, 4>{o[1], o[2], o[3], o[0]}));
    EXPECT_EQ(b[g].features, a[g].features);
  }
  std::remove(clean.c_str());
  std::remove(noisy.c_str());
}

TEST(ExpertCli, ErrorsNameTheInputAndWriteNothing) {
  const std::string out = ScratchPath("expert_cli_never.jsonl");
  std::remove(out.c_str());
  const std::string missing = ScratchPath("no_such_expert.map");
  CliRun r = RunCli("expert '" + missing + "' --groups 2 -o '" + out + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;

  r = RunCli("expert '" + TrainingMapPath() + "' --groups 2 --noise 1.5 -o '" + out + "'");
  EXPECT_EQ(r.status, 2);  // a bad option value is a usage error
  EXPECT_NE(r.err.find("--noise"), std::string::npos) << r.err;

  r = RunCli("expert '" + TrainingMapPath() + "' --groups 0 -o '" + out + "'");
  EXPECT_EQ(r.status, 2);  // a bad option value is a usage error
  EXPECT_NE(r.err.find("--groups"), std::string::npos) << r.err;

  r = RunCli("expert '" + TrainingMapPath() + "' --groups 2 --pool all -o '" + out + "'");
  EXPECT_EQ(r.status, 2);  // a bad option value is a usage error
  EXPECT_NE(r.err.find("--pool"), std::string::npos) << r.err;

  // A map smaller than the robot.
  const std::string small = ScratchPath("expert_cli_small.map");
  SaveElevationMap(small, test::MapOf(test::FunctionTerrain([](double, double) { return 0.0; },
                                                            Eigen::Vector4d(0.0, 0.7, 0.0, 0.7))));
  r = RunCli("expert '" + small + "' --groups 2 -o '" + out + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(small), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cannot host the robot"), std::string::npos) << r.err;
  std::remove(small.c_str());

  EXPECT_FALSE(std::ifstream(out).good()) << "nothing may be written on error";
}

// `foothold study --model boosted` learns the boosted ranker at every point (the small
// configuration of the progress test, 50 trees): the accuracies are numbers computed from the
// labels (above chance: the rules are learnable), the SVM's C is null, and study.json holds what
// --json prints.
TEST(StudyCli, BoostedModelAtEveryPoint) {
  const std::string out = ScratchPath("study_cli_boosted");
  const std::string small =
      " --group-counts 10,20 --noise-levels 0 --test-groups 10 --noise-groups 10 --quiet";
  const CliRun r = RunCli("study '" + TrainingMapPath() + "' --out '" + out +
                          "' --model boosted --trees 50 --json" + small);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["model"], "boosted");
  ASSERT_EQ(j["learning_curve"].size(), 2u);
  for (const auto& point : j["learning_curve"]) {
    double mean = 0.0;
    for (const char* leg : {"LF", "RF", "LB", "RB"}) {
      const auto& l = point["legs"][leg];
      EXPECT_TRUE(l["C"].is_null()) << leg;
      for (const char* key : {"train_accuracy", "test_accuracy", "cv_accuracy"}) {
        EXPECT_GE(l[key].get<double>(), 0.0) << leg << key;
        EXPECT_LE(l[key].get<double>(), 1.0) << leg << key;
      }
      mean += l["test_accuracy"].get<double>() / 4.0;
    }
    EXPECT_NEAR(point["test_accuracy"].get<double>(), mean, 1e-12);
    EXPECT_GT(point["test_accuracy"].get<double>(), 0.6);
    EXPECT_GT(point["train_accuracy"].get<double>(), point["test_accuracy"].get<double>());
  }
  auto written = nlohmann::json::parse(Slurp(out + "/study.json"));
  written["out"] = out;
  EXPECT_EQ(written, j);
  // The linear study of the same points: its own numbers, with C.
  const CliRun linear =
      RunCli("study '" + TrainingMapPath() + "' --out '" + out + "_linear' --json" + small);
  ASSERT_EQ(linear.status, 0) << linear.err;
  const auto l = nlohmann::json::parse(linear.out);
  EXPECT_EQ(l["model"], "linear");
  EXPECT_TRUE(l["learning_curve"][0]["legs"]["LF"]["C"].is_number());
  EXPECT_NE(l["learning_curve"][0]["test_accuracy"], j["learning_curve"][0]["test_accuracy"]);
}

TEST(StudyCli, AnUnknownModelOrABoostedOptionWithLinearIsAUsageError) {
  const std::string out = ScratchPath("study_cli_never");
  CliRun r = RunCli("study '" + TrainingMapPath() + "' --out '" + out + "' --model tree");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err,
            "foothold: error: --model: unknown model 'tree'; the models are linear and boosted\n");
  r = RunCli("study '" + TrainingMapPath() + "' --out '" + out + "' --trees 50");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "foothold: error: --trees is an option of --model boosted\n");
  EXPECT_FALSE(std::ifstream(out + "/study.json").good()) << "nothing may be written on error";
}

}  // namespace
}  // namespace foothold
