// The train and evaluate commands run as a user would run them (the built CLI via popen).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "foothold/learning/label_group.h"
#include "foothold/planning/cost_weights.h"
#include "foothold_testing/cli_run.h"
#include "foothold_testing/scratch_dir.h"
#include "foothold_testing/synthetic_groups.h"

namespace foothold {
namespace {

namespace fs = std::filesystem;

struct RunResult {
  int status{-1};
  std::string out;  // stdout and stderr
};

RunResult RunCli(const std::string& args) {
  const std::string cmd = std::string(FOOTHOLD_CLI) + " " + args + " 2>&1";
  RunResult r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe) != nullptr) r.out += buf.data();
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

class LearnCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::foothold::testing::ScratchDir();
    labels_ = (dir_ / "labels.jsonl").string();
    // 40 groups per leg, only the required keys, ordered by a known cost (the sign of the
    // lateral weight mirrors between left and right legs).
    std::vector<LabelGroup> groups;
    for (Leg leg : kAllLegs) {
      WeightVector w = test::TrueWeights();
      if (!IsLeft(leg)) w(9) = -w(9);
      auto g = test::MakeGroups(40, leg, w, 0.0, 100 + LegIndex(leg));
      groups.insert(groups.end(), g.begin(), g.end());
    }
    WriteLabelGroups(labels_, groups);
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
  std::string labels_;
};

TEST_F(LearnCli, TrainThenEvaluate) {
  const std::string weights = Path("trained.json");
  fs::remove(weights);
  const RunResult train =
      RunCli("train " + labels_ + " -o " + weights + " --folds 4 --seed 3 --json");
  ASSERT_EQ(train.status, 0) << train.out;
  const auto j = nlohmann::json::parse(train.out);
  for (const char* leg : {"LF", "RF", "LB", "RB"}) {
    const auto& e = j.at("legs").at(leg);
    EXPECT_EQ(e.at("groups"), 40);
    EXPECT_GT(e.at("train_accuracy").get<double>(), 0.95) << leg;
    EXPECT_GT(e.at("cv_accuracy").get<double>(), 0.85) << leg;
    EXPECT_GE(e.at("cv_std").get<double>(), 0.0);
    EXPECT_GT(e.at("C").get<double>(), 0.0);
  }
  EXPECT_DOUBLE_EQ(j.at("legs").at("RF").at("paper_table5_accuracy").get<double>(), 0.938);
  EXPECT_EQ(j.at("skipped_groups"), 0);

  // The written weights are complete and score the groups as the report says.
  const CostWeights w = LoadWeights(weights);
  EXPECT_EQ(w.source, "train:" + labels_);
  EXPECT_EQ(w.training.at("folds"), 4);
  const RunResult eval = RunCli("evaluate " + labels_ + " --weights " + weights + " --json");
  ASSERT_EQ(eval.status, 0) << eval.out;
  const auto e = nlohmann::json::parse(eval.out);
  for (const char* leg : {"LF", "RF", "LB", "RB"}) {
    EXPECT_EQ(e.at("legs").at(leg).at("groups"), 40);
    EXPECT_EQ(e.at("legs").at(leg).at("pairs"), 240);
    EXPECT_DOUBLE_EQ(e.at("legs").at(leg).at("accuracy").get<double>(),
                     j.at("legs").at(leg).at("train_accuracy").get<double>());
  }

  // Text output: a table with the paper's Table 5 next to it.
  const RunResult text = RunCli("train " + labels_ + " -o " + weights + " --folds 4");
  ASSERT_EQ(text.status, 0) << text.out;
  EXPECT_NE(text.out.find("92.98541 %"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("94.24623 %"), std::string::npos) << text.out;
  const RunResult eval_text = RunCli("evaluate " + labels_ + " --weights paper");
  ASSERT_EQ(eval_text.status, 0) << eval_text.out;
  EXPECT_NE(eval_text.out.find("RB"), std::string::npos);
}

TEST_F(LearnCli, LegSubsetNeedsBase) {
  const std::string weights = Path("subset.json");
  fs::remove(weights);
  const RunResult no_base = RunCli("train " + labels_ + " -o " + weights + " --legs LF,RB");
  EXPECT_EQ(no_base.status, 2);  // a missing option: bad usage
  EXPECT_NE(no_base.out.find("--base"), std::string::npos) << no_base.out;
  EXPECT_NE(no_base.out.find("RF, LB"), std::string::npos) << no_base.out;
  EXPECT_FALSE(fs::exists(weights));

  const RunResult with_base =
      RunCli("train " + labels_ + " -o " + weights + " --legs LF,RB --base paper --json");
  ASSERT_EQ(with_base.status, 0) << with_base.out;
  const auto j = nlohmann::json::parse(with_base.out);
  EXPECT_TRUE(j.at("legs").contains("LF"));
  EXPECT_FALSE(j.at("legs").contains("RF"));
  EXPECT_EQ(j.at("skipped_groups"), 80);
  const CostWeights w = LoadWeights(weights);
  const CostWeights paper = PaperWeights();
  EXPECT_EQ(w.ForLeg(Leg::kRF), paper.ForLeg(Leg::kRF));
  EXPECT_EQ(w.ForLeg(Leg::kLB), paper.ForLeg(Leg::kLB));
  EXPECT_NE(w.ForLeg(Leg::kLF), paper.ForLeg(Leg::kLF));
}

TEST_F(LearnCli, BoostedModelTrainsAndServesEveryWeightsOption) {
  const std::string weights = Path("boosted.json");
  fs::remove(weights);
  const RunResult train = RunCli("train " + labels_ + " -o " + weights +
                                 " --model boosted --trees 40 --folds 4 --seed 3 --json");
  ASSERT_EQ(train.status, 0) << train.out;
  const auto j = nlohmann::json::parse(train.out);
  EXPECT_EQ(j.at("model"), "boosted");
  EXPECT_EQ(j.at("options").at("trees"), 40);
  for (const char* leg : {"LF", "RF", "LB", "RB"}) {
    const auto& e = j.at("legs").at(leg);
    EXPECT_EQ(e.at("groups"), 40);
    EXPECT_EQ(e.at("trees"), 40);
    EXPECT_GT(e.at("train_accuracy").get<double>(), 0.9) << leg;
    EXPECT_GT(e.at("cv_accuracy").get<double>(), 0.7) << leg;
    EXPECT_EQ(e.at("cv_folds").size(), 4U);
    EXPECT_EQ(e.at("importance").size(), 11U);  // the labels' paper set
  }
  const CostWeights w = LoadWeights(weights);
  ASSERT_TRUE(w.is_boosted());
  EXPECT_EQ(w.training.at("model"), "boosted");
  // evaluate takes it as --weights and scores as the report says.
  const RunResult eval = RunCli("evaluate " + labels_ + " --weights " + weights + " --json");
  ASSERT_EQ(eval.status, 0) << eval.out;
  const auto e = nlohmann::json::parse(eval.out);
  for (const char* leg : {"LF", "RF", "LB", "RB"}) {
    EXPECT_DOUBLE_EQ(e.at("legs").at(leg).at("accuracy").get<double>(),
                     j.at("legs").at(leg).at("train_accuracy").get<double>());
  }
  // Text: accuracies beside Table 5 and the importance table.
  const RunResult text =
      RunCli("train " + labels_ + " -o " + weights +
             " --model boosted --trees 10 --folds 4 --legs RF --base " + weights);
  ASSERT_NE(text.status, 0);  // -o is the --base file
  const std::string other = Path("boosted2.json");
  const RunResult subset =
      RunCli("train " + labels_ + " -o " + other +
             " --model boosted --trees 10 --folds 4 --legs RF --base " + weights);
  ASSERT_EQ(subset.status, 0) << subset.out;
  EXPECT_NE(subset.out.find("feature importance"), std::string::npos) << subset.out;
  EXPECT_NE(subset.out.find("93.8 %"), std::string::npos) << subset.out;
  const CostWeights mixed = LoadWeights(other);
  EXPECT_EQ((*mixed.boosted)[Leg::kLF], (*w.boosted)[Leg::kLF]);
  EXPECT_NE((*mixed.boosted)[Leg::kRF], (*w.boosted)[Leg::kRF]);
}

TEST_F(LearnCli, ModelOptionsAreCheckedAndNothingIsWrittenOnError) {
  const std::string weights = Path("never_boosted.json");
  fs::remove(weights);
  RunResult r = RunCli("train " + labels_ + " -o " + weights + " --model forest");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("--model"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("forest"), std::string::npos) << r.out;
  r = RunCli("train " + labels_ + " -o " + weights + " --model boosted --c-grid 1,10");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("--c-grid is an option of --model linear"), std::string::npos) << r.out;
  r = RunCli("train " + labels_ + " -o " + weights + " --trees 10");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("--trees is an option of --model boosted"), std::string::npos) << r.out;
  r = RunCli("train " + labels_ + " -o " + weights + " --model boosted --depth 13");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("--depth"), std::string::npos) << r.out;
  r = RunCli("train " + labels_ + " -o " + weights + " --model boosted --legs LF --base paper");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("holds linear weights"), std::string::npos) << r.out;
  r = RunCli("train " + labels_ + " -o " + weights + " --model boosted --min-groups 50");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("has 40 groups for leg LF"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(weights));
}

TEST_F(LearnCli, ErrorsNameTheInput) {
  const std::string weights = Path("never.json");
  fs::remove(weights);
  // A malformed line: file and line number in the message, nothing written.
  const std::string bad = Path("bad.jsonl");
  {
    std::FILE* f = std::fopen(bad.c_str(), "w");
    std::fputs("\n{\"leg\":\"LF\",\"order\":[0,1,2,3],\"features\":[[1]]}\n", f);
    std::fclose(f);
  }
  RunResult r = RunCli("train " + bad + " -o " + weights);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find(bad + "' line 2"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(weights));
  r = RunCli("evaluate " + bad + " --weights paper");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("line 2"), std::string::npos) << r.out;

  // Too few groups for a leg (40 < 50 folds).
  r = RunCli("train " + labels_ + " -o " + weights + " --folds 50");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("40 groups for leg LF"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(weights));

  r = RunCli("evaluate " + labels_ + " --weights " + Path("missing_weights.json"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("missing_weights.json"), std::string::npos) << r.out;
  r = RunCli("train " + labels_ + " -o " + weights + " --legs LF,XX --base paper");
  EXPECT_EQ(r.status, 2);  // a bad option value
  EXPECT_NE(r.out.find("--legs"), std::string::npos) << r.out;
}

TEST_F(LearnCli, DeepJsonIsOneLineNamingTheFileNotACrash) {
  // 100,000 '[' on one line: refused for its size (a label line holds at most 64 KiB).
  const std::string huge = Path("huge.jsonl");
  {
    std::FILE* f = std::fopen(huge.c_str(), "w");
    const std::string text = std::string(100000, '[') + "\n";
    std::fputs(text.c_str(), f);
    std::fclose(f);
  }
  ::foothold::testing::CliRun r =
      ::foothold::testing::RunCli("evaluate " + huge + " --weights paper");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "foothold: error: label file '" + huge +
                       "' line 1: 100000 bytes, more than the limit of 65536 bytes\n");
  // 60,000 levels fit in a line: refused for their depth.
  const std::string deep = Path("deep.jsonl");
  {
    std::FILE* f = std::fopen(deep.c_str(), "w");
    const std::string text = std::string(60000, '[') + "\n";
    std::fputs(text.c_str(), f);
    std::fclose(f);
  }
  const std::string line_error = "foothold: error: label file '" + deep +
                                 "' line 1: arrays and objects nest deeper than 64 levels, the "
                                 "limit of foothold's JSON readers\n";
  r = ::foothold::testing::RunCli("evaluate " + deep + " --weights paper");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, line_error);
  const std::string weights = Path("deep_out.json");
  fs::remove(weights);
  r = ::foothold::testing::RunCli("train " + deep + " -o " + weights);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, line_error);
  EXPECT_FALSE(fs::exists(weights));
  // 100,000 '[' as --weights (a weights file may hold 32 MiB): refused for their depth.
  r = ::foothold::testing::RunCli("evaluate " + labels_ + " --weights " + huge);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "foothold: error: weights file '" + huge +
                       "': arrays and objects nest deeper than 64 levels, the limit of "
                       "foothold's JSON readers\n");
}

}  // namespace
}  // namespace foothold
