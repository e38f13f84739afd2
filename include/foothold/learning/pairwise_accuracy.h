#pragma once
/// @file
/// Pairwise ordering accuracy of a cost function on labelled groups (Section 5.2 and Table 5 of
/// the paper; docs/LEARNING.md): of the C(4,2) = 6 ordered pairs of every group, the fraction whose
/// better candidate (earlier in `order`) has a strictly lower cost W^T xi (Eq. 22).

#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "foothold/base/leg.h"
#include "foothold/learning/label_group.h"
#include "foothold/planning/cost_weights.h"

namespace foothold {

/// Ordered pairs in one group of four: C(4,2) (Section 5.2).
inline constexpr int kPairsPerGroup = 6;

/// Pair counts of one leg.
struct PairwiseCounts {
  int groups{0};   ///< Groups scored.
  int pairs{0};    ///< Ordered pairs scored (6 per group).
  int correct{0};  ///< Pairs whose better candidate has a strictly lower cost.

  /// correct / pairs in [0, 1]; std::nullopt when no pair was scored.
  std::optional<double> accuracy() const {
    if (pairs == 0) return std::nullopt;
    return static_cast<double>(correct) / static_cast<double>(pairs);
  }
};

/// Pair counts of all four legs.
struct PairwiseReport {
  /// Counts in kAllLegs order; legs without groups have zero counts.
  PerLeg<PairwiseCounts> legs{};

  /// The counts of `leg`.
  const PairwiseCounts& ForLeg(Leg leg) const { return legs[leg]; }
};

/// Number of the 6 ordered pairs of `group` (0..6) whose better candidate has the strictly lower
/// of `cost` (indexed like group.features; a tie counts as wrong).
int CorrectPairsOfCosts(const LabelGroup& group, const std::array<double, kGroupSize>& cost);

/// Number of the 6 ordered pairs of `group` (0..6) that `w` orders correctly, i.e. with
/// w . xi_better < w . xi_worse strictly (a tie counts as wrong). Precondition (checked): `w`
/// has one weight per feature of the group's set.
int CorrectPairs(const LabelGroup& group, const WeightVector& w);

/// Scores every group with the weights of its own leg (CostWeights::Cost: W^T xi, or -score of
/// a boosted model), the groups' feature vectors reduced to the weights' feature set
/// (ProjectGroups; InputError naming `what` and the group when a group lacks a feature the weights
/// need).
PairwiseReport EvaluatePairwise(const std::vector<LabelGroup>& groups, const CostWeights& weights,
                                std::string_view what = "labels");

/// Scores the groups of `leg` only (other groups are skipped) with the weight vector `w`.
PairwiseCounts EvaluatePairwiseForLeg(const std::vector<LabelGroup>& groups, Leg leg,
                                      const WeightVector& w);

/// The accuracies the paper reports in Table 5 for its Table 4 weights on its training data
/// (fractions, kAllLegs order): 92.98541 %, 93.8 %, 91.145633 %, 94.24623 %.
inline constexpr PerLeg<double> kPaperTable5Accuracy{0.9298541, 0.938, 0.91145633, 0.9424623};

}  // namespace foothold
