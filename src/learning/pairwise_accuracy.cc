#include "foothold/learning/pairwise_accuracy.h"

#include "foothold/base/error.h"

namespace foothold {

int CorrectPairs(const LabelGroup& group, const WeightVector& w) {
  FOOTHOLD_CHECK(w.size() == group.feature_set->size(),
                 w.size() << " weights for a group of the " << group.feature_set->name() << " set");
  std::array<double, kGroupSize> cost{};
  for (int c = 0; c < kGroupSize; ++c) {
    cost[static_cast<std::size_t>(c)] = w.dot(group.features[static_cast<std::size_t>(c)]);
  }
  return CorrectPairsOfCosts(group, cost);
}

int CorrectPairsOfCosts(const LabelGroup& group, const std::array<double, kGroupSize>& cost) {
  int correct = 0;
  for (int a = 0; a < kGroupSize; ++a) {
    for (int b = a + 1; b < kGroupSize; ++b) {
      // order[a] is ranked better than order[b] by the expert (Eq. 24).
      const double better =
          cost[static_cast<std::size_t>(group.order[static_cast<std::size_t>(a)])];
      const double worse = cost[static_cast<std::size_t>(group.order[static_cast<std::size_t>(b)])];
      if (better < worse) ++correct;
    }
  }
  return correct;
}

PairwiseCounts EvaluatePairwiseForLeg(const std::vector<LabelGroup>& groups, Leg leg,
                                      const WeightVector& w) {
  PairwiseCounts counts;
  for (const auto& g : groups) {
    if (g.leg != leg) continue;
    ++counts.groups;
    counts.pairs += kPairsPerGroup;
    counts.correct += CorrectPairs(g, w);
  }
  return counts;
}

PairwiseReport EvaluatePairwise(const std::vector<LabelGroup>& groups, const CostWeights& weights,
                                std::string_view what) {
  PairwiseReport report;
  for (const auto& g : ProjectGroups(groups, weights.feature_set(), what)) {
    PairwiseCounts& counts = report.legs[g.leg];
    ++counts.groups;
    counts.pairs += kPairsPerGroup;
    if (!weights.is_boosted()) {
      counts.correct += CorrectPairs(g, weights.ForLeg(g.leg));
      continue;
    }
    std::array<double, kGroupSize> cost{};
    for (int c = 0; c < kGroupSize; ++c) {
      cost[static_cast<std::size_t>(c)] =
          weights.Cost(g.leg, g.features[static_cast<std::size_t>(c)]);
    }
    counts.correct += CorrectPairsOfCosts(g, cost);
  }
  return report;
}

}  // namespace foothold
