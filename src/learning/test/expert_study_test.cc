// The learning curve and the noise curve of the synthetic expert's labels.
#include "foothold/learning/expert_study.h"

#include <gtest/gtest.h>

#include "foothold/base/error.h"
#include "foothold/terrain/terrain.h"
#include "foothold_testing/progress_recorder.h"

namespace foothold {
namespace {

const ElevationMap& TrainingMap() {
  static const ElevationMap map = [] {
    const auto terrain = MakeTrainingTerrain(7);
    MapOptions options;
    options.origin = Eigen::Vector2d(0.0, 0.0);
    return BuildElevationMap(SampleTerrain(*terrain), options, "training terrain").map;
  }();
  return map;
}

ExpertStudyOptions SmallStudy() {
  ExpertStudyOptions o;
  o.labeling.groups.seed = 17;
  o.group_counts = {20, 150};
  o.noise_levels = {0.0, 0.5};
  o.noise_curve_groups = 150;
  o.test_groups = 150;
  o.svm.folds = 3;
  o.svm.c_grid = {1.0, 100.0};
  return o;
}

TEST(ExpertStudy, CurvesHaveOnePointPerSettingAndSensibleAccuracies) {
  const RobotModel model;
  const ExpertStudyResult r = RunExpertStudy(model, TrainingMap(), SmallStudy());
  ASSERT_EQ(r.learning_curve.size(), 2u);
  ASSERT_EQ(r.noise_curve.size(), 2u);
  EXPECT_EQ(r.learning_curve[0].groups_per_leg, 20);
  EXPECT_EQ(r.learning_curve[1].x, 150.0);
  EXPECT_EQ(r.noise_curve[1].noise, 0.5);
  // One draw of 150 training + 150 test poses.
  EXPECT_EQ(r.labeling.total.pairs(), 4 * 300 * 6);
  for (const StudyPoint& p : r.learning_curve) {
    for (const StudyLegResult& leg : p.legs) {
      EXPECT_GT(leg.test_accuracy, 0.6);  // far above chance (0.5)
      EXPECT_LE(leg.test_accuracy, 1.0);
    }
  }
  // The noise-free point of the noise curve is the last learning-curve point (same labels).
  for (const Leg l : kAllLegs) {
    EXPECT_EQ(r.noise_curve[0].legs[l].test_accuracy, r.learning_curve[1].legs[l].test_accuracy);
  }
  // At p = 0.5 half the adjacent pairs are swapped: the labels contradict the geometry, so the
  // cost fits them worse and agrees less with the clean held-out orders.
  EXPECT_LT(r.noise_curve[1].mean_train_accuracy, r.noise_curve[0].mean_train_accuracy - 0.1);
  EXPECT_LT(r.noise_curve[1].mean_test_accuracy, r.noise_curve[0].mean_test_accuracy);
  // The per-rule breakdown covers every held-out pair, and its total matches the accuracy.
  for (const StudyPoint& p : r.learning_curve) {
    int pairs = 0, correct = 0;
    for (const RulePairCounts& c : p.test_by_rule) {
      pairs += c.pairs;
      correct += c.correct;
    }
    EXPECT_EQ(pairs, 4 * 150 * 6);
    double mean = 0.0;
    for (const StudyLegResult& leg : p.legs) mean += leg.test_accuracy * (150 * 6);
    EXPECT_NEAR(correct, mean, 1e-6);
  }
  const auto j = ExpertStudyToJson(r);
  EXPECT_TRUE(j["learning_curve"][0]["test_by_rule"].contains("collision"));
  EXPECT_EQ(j["learning_curve"].size(), 2u);
  EXPECT_TRUE(j["noise_curve"][1]["legs"].contains("RB"));
}

TEST(ExpertStudy, ProgressReportsPosesGroupsAndEverySvmFit) {
  ExpertStudyOptions o;
  o.labeling.groups.seed = 17;
  o.group_counts = {10, 12};
  o.noise_levels = {0.1};
  o.noise_curve_groups = 10;
  o.test_groups = 10;
  o.svm.folds = 2;
  o.svm.c_grid = {1.0};
  ::foothold::testing::ProgressRecorder recorder;
  o.progress = recorder.Callback();
  // The nested options' callbacks are replaced by o.progress.
  int nested_calls = 0;
  const ProgressCallback count = [&](std::string_view, std::size_t, std::size_t) {
    ++nested_calls;
  };
  o.labeling.groups.progress = count;
  o.svm.progress = count;
  const RobotModel model;
  RunExpertStudy(model, TrainingMap(), o);
  EXPECT_EQ(recorder.Stages(),
            (std::vector<std::string>{"drawing poses", "ordering groups", "training"}));
  recorder.ExpectCountsUpTo("drawing poses", 12 + 10);  // the largest training count + test
  recorder.ExpectCountsUpTo("ordering groups", 4 * 22);
  // 3 points x 4 legs x (1 C x 2 folds + the final fit).
  recorder.ExpectCountsUpTo("training", 3 * 4 * 3);
  EXPECT_EQ(nested_calls, 0);
}

TEST(ExpertStudy, TooFewGroupsForTheSvmIsAnError) {
  ExpertStudyOptions o = SmallStudy();
  o.group_counts = {2};
  EXPECT_THROW(o.Validate(), InputError);
  o = SmallStudy();
  o.noise_levels = {1.5};
  EXPECT_THROW(o.Validate(), InputError);
}

TEST(ExpertStudy, CountsAboveTheLimitsAreUsageErrors) {
  // 5,000,000 groups per leg were drawn (and allocated) before the limit.
  ExpertStudyOptions o = SmallStudy();
  o.group_counts = {20, 5000000};
  try {
    o.Validate();
    ADD_FAILURE();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("group_counts must be from 10 (the ranking SVM's "
                                         "minimum) to 10000 groups per leg, got 5000000"),
              std::string::npos)
        << e.what();
  }
  o = SmallStudy();
  o.test_groups = kMaxStudyGroupsPerLeg + 1;
  EXPECT_THROW(o.Validate(), UsageError);
  o = SmallStudy();
  o.noise_curve_groups = kMaxStudyGroupsPerLeg + 1;
  EXPECT_THROW(o.Validate(), UsageError);
  o = SmallStudy();
  o.noise_levels.assign(kMaxStudyCurvePoints + 1, 0.1);
  EXPECT_THROW(o.Validate(), UsageError);
  o = SmallStudy();
  o.group_counts.assign(kMaxStudyCurvePoints, 20);
  EXPECT_NO_THROW(o.Validate());
}

}  // namespace
}  // namespace foothold
