#include "foothold/learning/pairwise_accuracy.h"

#include <gtest/gtest.h>

#include "foothold_testing/synthetic_groups.h"

namespace foothold {
namespace {

// A hand-made group: with w = e_1 the cost of candidate c is its first feature.
LabelGroup HandGroup(Leg leg, std::array<double, 4> first_feature, std::array<int, 4> order) {
  LabelGroup g;
  g.leg = leg;
  g.order = order;
  for (int c = 0; c < 4; ++c) {
    g.features[c].setZero();
    g.features[c](0) = first_feature[c];
  }
  return g;
}

WeightVector E1() {
  WeightVector w = WeightVector::Zero(kFeatureCount);
  w(0) = 1.0;
  return w;
}

TEST(PairwiseAccuracy, HandMadeGroupCounts) {
  // Costs 3, 1, 4, 2; expert order best..worst = 1, 3, 0, 2 (all consistent): 6 of 6.
  EXPECT_EQ(CorrectPairs(HandGroup(Leg::kLF, {3, 1, 4, 2}, {1, 3, 0, 2}), E1()), 6);
  // Fully reversed order: 0 of 6.
  EXPECT_EQ(CorrectPairs(HandGroup(Leg::kLF, {3, 1, 4, 2}, {2, 0, 3, 1}), E1()), 0);
  // One adjacent swap (0 and 3): pairs (1,0),(1,3),(1,2),(0,3)x,(0,2),(3,2) -> 5 of 6.
  EXPECT_EQ(CorrectPairs(HandGroup(Leg::kLF, {3, 1, 4, 2}, {1, 0, 3, 2}), E1()), 5);
  // Ties are wrong: costs 1, 1, 2, 2 with order 0,1,2,3 -> pairs (0,1) and (2,3) tie: 4 of 6.
  EXPECT_EQ(CorrectPairs(HandGroup(Leg::kLF, {1, 1, 2, 2}, {0, 1, 2, 3}), E1()), 4);
  // All equal: nothing strictly lower.
  EXPECT_EQ(CorrectPairs(HandGroup(Leg::kLF, {5, 5, 5, 5}, {0, 1, 2, 3}), E1()), 0);
}

TEST(PairwiseAccuracy, PerLegReport) {
  std::vector<LabelGroup> groups = {
      HandGroup(Leg::kLF, {3, 1, 4, 2}, {1, 3, 0, 2}),  // 6
      HandGroup(Leg::kLF, {3, 1, 4, 2}, {1, 0, 3, 2}),  // 5
      HandGroup(Leg::kRB, {3, 1, 4, 2}, {2, 0, 3, 1}),  // 0 with e_1, 6 with -e_1
  };
  CostWeights w;
  w.ForLeg(Leg::kLF) = E1();
  w.ForLeg(Leg::kRB) = -E1();
  const PairwiseReport report = EvaluatePairwise(groups, w);
  EXPECT_EQ(report.ForLeg(Leg::kLF).groups, 2);
  EXPECT_EQ(report.ForLeg(Leg::kLF).pairs, 12);
  EXPECT_EQ(report.ForLeg(Leg::kLF).correct, 11);
  EXPECT_DOUBLE_EQ(*report.ForLeg(Leg::kLF).accuracy(), 11.0 / 12.0);
  EXPECT_EQ(report.ForLeg(Leg::kRB).correct, 6);
  EXPECT_DOUBLE_EQ(*report.ForLeg(Leg::kRB).accuracy(), 1.0);
  EXPECT_EQ(report.ForLeg(Leg::kRF).groups, 0);
  EXPECT_FALSE(report.ForLeg(Leg::kRF).accuracy().has_value());

  const PairwiseCounts lf = EvaluatePairwiseForLeg(groups, Leg::kLF, E1());
  EXPECT_EQ(lf.groups, 2);
  EXPECT_EQ(lf.correct, 11);
}

TEST(PairwiseAccuracy, TrueWeightsScorePerfectly) {
  const WeightVector w = test::TrueWeights();
  const auto groups = test::MakeGroups(200, Leg::kRF, w, 0.0, 3);
  const PairwiseCounts counts = EvaluatePairwiseForLeg(groups, Leg::kRF, w);
  EXPECT_EQ(counts.pairs, 1200);
  EXPECT_EQ(counts.correct, 1200);
  EXPECT_DOUBLE_EQ(*counts.accuracy(), 1.0);
  // The reversed cost gets every pair wrong; the zero cost ties everywhere.
  EXPECT_EQ(EvaluatePairwiseForLeg(groups, Leg::kRF, -w).correct, 0);
  EXPECT_EQ(EvaluatePairwiseForLeg(groups, Leg::kRF, WeightVector::Zero(kFeatureCount)).correct, 0);
}

TEST(PairwiseAccuracy, PaperTable5) {
  // Table 5 of the paper, as fractions.
  EXPECT_DOUBLE_EQ(kPaperTable5Accuracy[Leg::kLF], 0.9298541);
  EXPECT_DOUBLE_EQ(kPaperTable5Accuracy[Leg::kRF], 0.938);
  EXPECT_DOUBLE_EQ(kPaperTable5Accuracy[Leg::kLB], 0.91145633);
  EXPECT_DOUBLE_EQ(kPaperTable5Accuracy[Leg::kRB], 0.9424623);
}

}  // namespace
}  // namespace foothold
