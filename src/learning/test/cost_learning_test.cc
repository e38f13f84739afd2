// Learning either model through one function (cost_learning.h): the same numbers as the learner
// called directly, a complete CostWeights of the model, the importance rows as train prints them.
#include "foothold/learning/cost_learning.h"

#include <gtest/gtest.h>

#include "foothold/base/error.h"
#include "foothold/base/format.h"
#include "foothold_testing/synthetic_groups.h"

namespace foothold {
namespace {

using test::MakeGroups;
using test::TrueWeights;

// 30 groups per leg ordered by a known linear cost (the lateral weight mirrored on the right).
std::vector<LabelGroup> FourLegs() {
  std::vector<LabelGroup> groups;
  for (Leg leg : kAllLegs) {
    WeightVector w = TrueWeights();
    if (!IsLeft(leg)) w(9) = -w(9);
    auto g = MakeGroups(30, leg, w, 0.0, 40 + LegIndex(leg));
    groups.insert(groups.end(), g.begin(), g.end());
  }
  return groups;
}

CostLearningOptions Options(CostModel model) {
  CostLearningOptions o;
  o.model = model;
  o.svm.folds = o.boosted.folds = 3;
  o.svm.c_grid = {1.0, 100.0};
  o.boosted.trees = 30;
  o.SetSeedAndProgress(5, {});
  return o;
}

TEST(CostLearning, ModelNamesParseAndAnUnknownOneIsOneSentence) {
  EXPECT_EQ(ParseCostModel("linear", "--model"), CostModel::kLinear);
  EXPECT_EQ(ParseCostModel("boosted", "--model"), CostModel::kBoosted);
  EXPECT_EQ(CostModelName(CostModel::kBoosted), kBoostedModelName);
  EXPECT_EQ(CostModelName(CostModel::kLinear), kLinearModelName);
  try {
    ParseCostModel("Boosted", "--model");
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "--model: unknown model 'Boosted'; the models are linear and boosted");
  }
  EXPECT_EQ(ModelOf(PaperWeights()), CostModel::kLinear);
}

TEST(CostLearning, FitsPerLegCountTheLearnersFits) {
  EXPECT_EQ(Options(CostModel::kLinear).FitsPerLeg(), 2u * 3u + 1u);
  EXPECT_EQ(Options(CostModel::kBoosted).FitsPerLeg(), 3u + 1u);
}

// TrainLegCost gives exactly what the learner gives when called itself.
TEST(CostLearning, EachLegIsTheLearnersOwnResult) {
  const std::vector<LabelGroup> groups = FourLegs();
  const CostLearningOptions linear = Options(CostModel::kLinear);
  const LegCostResult l = TrainLegCost(groups, Leg::kRF, linear, "labels");
  const LegTrainingResult svm = TrainLegWeights(groups, Leg::kRF, linear.svm, "labels");
  ASSERT_TRUE(l.linear && !l.boosted);
  EXPECT_EQ(l.linear->fit.weights, svm.fit.weights);
  EXPECT_EQ(l.cv_accuracy, svm.cv_accuracy);
  EXPECT_EQ(l.train.correct, svm.train.correct);
  EXPECT_EQ(l.groups, 30);

  const CostLearningOptions boosted = Options(CostModel::kBoosted);
  const LegCostResult b = TrainLegCost(groups, Leg::kRF, boosted, "labels");
  const BoostedLegResult trees = TrainLegBoosted(groups, Leg::kRF, boosted.boosted, "labels");
  ASSERT_TRUE(b.boosted && !b.linear);
  EXPECT_EQ(b.boosted->fit.ensemble, trees.fit.ensemble);
  EXPECT_EQ(b.cv_accuracy, trees.cv.mean_accuracy);
  EXPECT_EQ(b.cv_std, trees.cv.std_accuracy);
  EXPECT_EQ(b.train.correct, trees.train.correct);
  EXPECT_EQ(LegCostResultToJson(b)["trees"], 30);
  EXPECT_EQ(LegCostResultToJson(l)["C"], l.linear->c);
}

// The weights hold the model of every leg; scored on the labels they give each leg's training
// counts back.
TEST(CostLearning, TheWeightsScoreTheLabelsAsTrainingReported) {
  const std::vector<LabelGroup> groups = FourLegs();
  for (CostModel model : {CostModel::kLinear, CostModel::kBoosted}) {
    const LearnedCostModel m = LearnCostModel(groups, FeatureSet::Paper(), Options(model), "x");
    EXPECT_EQ(ModelOf(m.weights), model);
    ASSERT_EQ(m.legs.size(), 4u);
    const PairwiseReport report = EvaluatePairwise(groups, m.weights);
    for (const LegCostResult& r : m.legs) {
      EXPECT_EQ(report.ForLeg(r.leg).correct, r.train.correct) << LegName(r.leg);
      EXPECT_EQ(report.ForLeg(r.leg).pairs, 30 * 6);
      EXPECT_GT(r.train.accuracy().value_or(0.0), 0.8);  // a learnable linear order
    }
  }
}

TEST(CostLearning, ALegWithTooFewGroupsNamesTheLabelFileAndTheLeg) {
  std::vector<LabelGroup> groups = FourLegs();
  groups.erase(std::remove_if(groups.begin(), groups.end(),
                              [](const LabelGroup& g) { return g.leg == Leg::kLB; }),
               groups.end());
  try {
    LearnCostModel(groups, FeatureSet::Paper(), Options(CostModel::kBoosted), "some.jsonl");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("label file 'some.jsonl' has 0 groups for leg LB", 0), 0u)
        << e.what();
  }
}

TEST(CostLearning, ImportanceRowsAreTheFitsImportanceAsTrainPrintsIt) {
  const std::vector<LabelGroup> groups = FourLegs();
  const CostLearningOptions o = Options(CostModel::kBoosted);
  std::vector<BoostedLegResult> results;
  for (Leg leg : {Leg::kLF, Leg::kRB}) {
    results.push_back(TrainLegBoosted(groups, leg, o.boosted, "x"));
  }
  const auto rows = ImportanceRows(FeatureSet::Paper(), results);
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(kFeatureCount));
  for (int k = 0; k < kFeatureCount; ++k) {
    const auto& row = rows[static_cast<std::size_t>(k)];
    ASSERT_EQ(row.size(), 3u);
    EXPECT_EQ(row[0], FeatureSet::Paper().at(k).name);
    EXPECT_EQ(row[2], FormatFixed(results[1].fit.importance[static_cast<std::size_t>(k)], 3));
  }
  EXPECT_THROW(ImportanceRows(FeatureSet::Extended(), results), InternalError);
}

}  // namespace
}  // namespace foothold
