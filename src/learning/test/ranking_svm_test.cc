#include "foothold/learning/ranking_svm.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "foothold/base/error.h"
#include "foothold_testing/progress_recorder.h"
#include "foothold_testing/synthetic_groups.h"

namespace foothold {
namespace {

using test::Cosine;
using test::MakeGroups;
using test::TrueWeights;

// The true weights in the standardised units of `s`: the influence of each feature on the
// ranking, comparable across features whatever their raw scale.
WeightVector Standardised(const WeightVector& w_raw, const FeatureStandardisation& s) {
  return w_raw.cwiseProduct(s.scale);
}

TEST(RankingSvm, StandardisationOfKnownData) {
  LabelGroup g;
  for (int c = 0; c < 4; ++c) {
    g.features[c].setConstant(90.0);  // constant feature everywhere but entry 0 and 1
    g.features[c](0) = c;             // 0,1,2,3: mean 1.5, population std sqrt(1.25)
    g.features[c](1) = 0.01 * c;
  }
  const auto s = FeatureStandardisation::Fit({g, g});
  EXPECT_DOUBLE_EQ(s.mean(0), 1.5);
  EXPECT_DOUBLE_EQ(s.scale(0), std::sqrt(1.25));
  EXPECT_NEAR(s.scale(1), 0.01 * std::sqrt(1.25), 1e-17);
  EXPECT_FALSE(s.constant[0]);
  EXPECT_FALSE(s.constant[1]);
  for (int k = 2; k < 11; ++k) {
    EXPECT_TRUE(s.constant[k]) << k;
    EXPECT_EQ(s.scale(k), 1.0);
  }
}

TEST(RankingSvm, RecoversKnownCostDirection) {
  const WeightVector w_true = TrueWeights();
  // Low noise: 0.5 % of the typical cost spread between candidates.
  const auto probe = MakeGroups(400, Leg::kLF, w_true, 0.0, 1);
  const auto s_true = FeatureStandardisation::Fit(probe);
  const double spread = Standardised(w_true, s_true).norm();
  const auto groups = MakeGroups(400, Leg::kLF, w_true, 0.005 * spread, 2);
  RankingSvmOptions options;
  const RankingFit fit = FitRankingSvm(groups, 100.0, options);
  const double cos_raw = Cosine(fit.weights, w_true);
  const double cos_std =
      Cosine(fit.standardised_weights, Standardised(w_true, fit.standardisation));
  EXPECT_GT(cos_raw, 0.99);
  EXPECT_GT(cos_std, 0.99);
  // The two spaces describe the same cost: standardised = raw * scale.
  for (int k = 0; k < 11; ++k) {
    EXPECT_NEAR(fit.standardised_weights(k), fit.weights(k) * fit.standardisation.scale(k),
                1e-12 * std::abs(fit.standardised_weights(k)) + 1e-15);
  }
  // Every sign is right (each feature matters in TrueWeights).
  for (int k = 0; k < 11; ++k) EXPECT_EQ(fit.weights(k) > 0, w_true(k) > 0) << k;
  const PairwiseCounts train = EvaluatePairwiseForLeg(groups, Leg::kLF, fit.weights);
  EXPECT_GT(*train.accuracy(), 0.97);
}

TEST(RankingSvm, ConstantFeatureGetsZeroWeight) {
  auto groups = MakeGroups(100, Leg::kRB, TrueWeights(), 0.0, 7);
  for (auto& g : groups) {
    for (auto& xi : g.features) xi(3) = 90.0;  // uphill_2cm flat everywhere
  }
  const RankingFit fit = FitRankingSvm(groups, 10.0, RankingSvmOptions{});
  EXPECT_TRUE(fit.standardisation.constant[3]);
  EXPECT_EQ(fit.weights(3), 0.0);
  EXPECT_EQ(fit.standardised_weights(3), 0.0);
  EXPECT_GT(Cosine(fit.weights, TrueWeights()), 0.95);
}

TEST(RankingSvm, FoldsPartitionGroupsDeterministically) {
  const auto folds = MakeGroupFolds(23, 5, 42);
  ASSERT_EQ(folds.size(), 5u);
  std::multiset<int> all;
  for (const auto& f : folds) {
    EXPECT_TRUE(f.size() == 4u || f.size() == 5u) << f.size();
    all.insert(f.begin(), f.end());
  }
  // Every group lands in exactly one fold: it is never split between training and test.
  EXPECT_EQ(all.size(), 23u);
  for (int i = 0; i < 23; ++i) EXPECT_EQ(all.count(i), 1u) << i;
  EXPECT_EQ(MakeGroupFolds(23, 5, 42), folds);
  EXPECT_NE(MakeGroupFolds(23, 5, 43), folds);
  // Seeded shuffle, not blocks of consecutive groups.
  bool consecutive = true;
  for (const auto& f : folds) {
    for (std::size_t k = 1; k < f.size(); ++k) consecutive &= f[k] == f[k - 1] + 1;
  }
  EXPECT_FALSE(consecutive);
}

TEST(RankingSvm, CrossValidationHoldsOutWholeGroups) {
  // Reference: redo the cross-validation by hand from the group folds. Every group (all 6 of
  // its pairs) is either in the training set or in the held-out fold, never split.
  const auto groups = MakeGroups(62, Leg::kLB, TrueWeights(), 0.3, 9);
  RankingSvmOptions options;
  options.folds = 4;
  options.seed = 77;
  options.c_grid = {0.1, 10.0};
  const auto cv = CrossValidateRankingSvm(groups, options);
  ASSERT_EQ(cv.size(), 2u);
  const auto folds = MakeGroupFolds(62, 4, 77);
  for (std::size_t ci = 0; ci < cv.size(); ++ci) {
    ASSERT_EQ(cv[ci].fold_accuracy.size(), 4u);
    double sum = 0.0;
    for (std::size_t f = 0; f < folds.size(); ++f) {
      std::vector<LabelGroup> train, held_out;
      for (int i = 0; i < 62; ++i) {
        const bool in_fold = std::count(folds[f].begin(), folds[f].end(), i) > 0;
        (in_fold ? held_out : train).push_back(groups[i]);
      }
      EXPECT_EQ(train.size() + held_out.size(), 62u);
      const RankingFit fit = FitRankingSvm(train, cv[ci].c, options);
      const PairwiseCounts counts = EvaluatePairwiseForLeg(held_out, Leg::kLB, fit.weights);
      EXPECT_EQ(counts.pairs, 6 * static_cast<int>(folds[f].size()));
      EXPECT_DOUBLE_EQ(cv[ci].fold_accuracy[f], *counts.accuracy())
          << "C " << cv[ci].c << " fold " << f;
      sum += *counts.accuracy();
    }
    EXPECT_DOUBLE_EQ(cv[ci].mean_accuracy, sum / 4.0);
    double sq = 0.0;
    for (double a : cv[ci].fold_accuracy)
      sq += (a - cv[ci].mean_accuracy) * (a - cv[ci].mean_accuracy);
    EXPECT_NEAR(cv[ci].std_accuracy, std::sqrt(sq / 3.0), 1e-15);
    EXPECT_GT(cv[ci].mean_accuracy, 0.8);
  }
}

TEST(RankingSvm, TrainLegSelectsCAndReports) {
  const WeightVector w_true = TrueWeights();
  auto groups = MakeGroups(150, Leg::kRF, w_true, 0.0, 21);
  auto other = MakeGroups(30, Leg::kLF, -w_true, 0.0, 22);  // ignored: another leg
  groups.insert(groups.end(), other.begin(), other.end());
  RankingSvmOptions options;
  options.seed = 5;
  const LegTrainingResult r = TrainLegWeights(groups, Leg::kRF, options, "synthetic.jsonl");
  EXPECT_EQ(r.leg, Leg::kRF);
  EXPECT_EQ(r.groups, 150);
  EXPECT_EQ(r.train.pairs, 900);
  EXPECT_EQ(r.cv_grid.size(), options.c_grid.size());
  // The chosen C has the best mean CV accuracy.
  for (const auto& p : r.cv_grid) EXPECT_LE(p.mean_accuracy, r.cv_accuracy);
  EXPECT_GT(r.cv_accuracy, 0.95);
  EXPECT_GE(r.cv_std, 0.0);
  EXPECT_GT(*r.train.accuracy(), 0.97);
  EXPECT_GT(Cosine(r.fit.weights, w_true), 0.98);
  const nlohmann::json j = LegTrainingResultToJson(r);
  EXPECT_EQ(j.at("groups"), 150);
  EXPECT_DOUBLE_EQ(j.at("C").get<double>(), r.c);
  EXPECT_DOUBLE_EQ(j.at("cv_accuracy").get<double>(), r.cv_accuracy);
  // Same seed, same result.
  const LegTrainingResult again = TrainLegWeights(groups, Leg::kRF, options, "synthetic.jsonl");
  EXPECT_EQ(again.fit.weights, r.fit.weights);
  EXPECT_EQ(again.c, r.c);
}

TEST(RankingSvm, ProgressCountsEverySvmFitAndChangesNothing) {
  const auto groups = MakeGroups(40, Leg::kLB, TrueWeights(), 0.0, 23);
  RankingSvmOptions options;
  options.folds = 3;
  options.c_grid = {0.1, 1.0, 10.0, 100.0};
  const LegTrainingResult plain = TrainLegWeights(groups, Leg::kLB, options, "synthetic.jsonl");
  ::foothold::testing::ProgressRecorder recorder;
  options.progress = recorder.Callback();
  const LegTrainingResult r = TrainLegWeights(groups, Leg::kLB, options, "synthetic.jsonl");
  // 4 C values x 3 folds, then the final fit on all groups.
  EXPECT_EQ(recorder.Stages(), std::vector<std::string>{"training LB"});
  recorder.ExpectCountsUpTo("training LB", 4 * 3 + 1);
  EXPECT_EQ(r.fit.weights, plain.fit.weights);
  EXPECT_EQ(r.c, plain.c);

  ::foothold::testing::ProgressRecorder cv;
  options.progress = cv.Callback();
  CrossValidateRankingSvm(groups, options);
  EXPECT_EQ(cv.Stages(), std::vector<std::string>{"cross-validating"});
  cv.ExpectCountsUpTo("cross-validating", 4 * 3);
}

TEST(RankingSvm, TooFewGroupsOrBadOptionsAreInputErrors) {
  const auto groups = MakeGroups(9, Leg::kLB, TrueWeights(), 0.0, 4);
  try {
    TrainLegWeights(groups, Leg::kLB, RankingSvmOptions{}, "few.jsonl");
    ADD_FAILURE();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("few.jsonl"), std::string::npos) << msg;
    EXPECT_NE(msg.find("9 groups for leg LB"), std::string::npos) << msg;
    EXPECT_NE(msg.find("at least 10"), std::string::npos) << msg;
  }
  // No groups at all for the leg.
  EXPECT_THROW(TrainLegWeights(groups, Leg::kRF, RankingSvmOptions{}, "few.jsonl"), InputError);
  // More folds than groups.
  const auto twelve = MakeGroups(12, Leg::kLB, TrueWeights(), 0.0, 4);
  RankingSvmOptions options;
  options.folds = 13;
  EXPECT_THROW(TrainLegWeights(twelve, Leg::kLB, options, "x"), InputError);
  options.folds = 1;
  EXPECT_THROW(TrainLegWeights(twelve, Leg::kLB, options, "x"), InputError);
  options = RankingSvmOptions{};
  options.c_grid = {1.0, -1.0};
  EXPECT_THROW(TrainLegWeights(twelve, Leg::kLB, options, "x"), InputError);
  options.c_grid = {};
  EXPECT_THROW(TrainLegWeights(twelve, Leg::kLB, options, "x"), InputError);
  // C outside [kMinSvmC, kMaxSvmC] (1e8 made the solver run for hours) and too long a grid.
  for (const double c : {1e8, 1e4 * 1.0000001, 1e-7, std::nan("")}) {
    options.c_grid = {1.0, c};
    try {
      TrainLegWeights(twelve, Leg::kLB, options, "x");
      ADD_FAILURE() << c;
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("every C must lie in [1e-06, 10000]"), std::string::npos)
          << e.what();
    }
  }
  options.c_grid.assign(kMaxSvmCGridSize + 1, 1.0);
  EXPECT_THROW(TrainLegWeights(twelve, Leg::kLB, options, "x"), UsageError);
  options.c_grid = {kMinSvmC, kMaxSvmC};  // both limits themselves are fine
  EXPECT_EQ(TrainLegWeights(twelve, Leg::kLB, options, "x").cv_grid.size(), 2u);
  // Nothing varies.
  auto flat = twelve;
  for (auto& g : flat) {
    for (auto& xi : g.features) xi.setConstant(1.0);
  }
  EXPECT_THROW(TrainLegWeights(flat, Leg::kLB, RankingSvmOptions{}, "flat"), InputError);
}

}  // namespace
}  // namespace foothold
