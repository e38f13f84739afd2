#pragma once
/// @file
/// Learning one leg's weight vector W (Eq. 21) from expert-ordered groups (Eq. 23-24) with a
/// linear ranking SVM (Section 5.2), C chosen by K-fold cross-validation over whole groups.
///
/// Method (docs/LEARNING.md): every group gives its 6 ordered pairs; features are standardised
/// with the training set's mean and standard deviation; dlib's svm_rank_trainer learns a score
/// s(z) = v . z that should be higher for the better candidate; the cost is -s, mapped back to
/// raw units, w_k = -v_k / sigma_k (a constant feature gets w_k = 0), so that cost = w . xi in the
/// raw units of kWeightFeatureNames. The offset of the mapping is dropped: it is the same for all
/// candidates and does not change any ordering.

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string_view>
#include <vector>

#include "foothold/base/leg.h"
#include "foothold/base/progress.h"
#include "foothold/learning/label_group.h"
#include "foothold/learning/pairwise_accuracy.h"
#include "foothold/planning/cost_weights.h"

namespace foothold {

/// Smallest C a RankingSvmOptions::c_grid may hold. Below it the regularisation swamps the loss
/// (C times the mean hinge loss of the pairs is at most ~1e-6 against |v|^2 / 2): every weight
/// is ~0 and the cost orders nothing.
inline constexpr double kMinSvmC = 1e-6;
/// Largest C a RankingSvmOptions::c_grid may hold. dlib's cutting-plane solver needs more
/// cutting planes the larger C is (each solving an SMO subproblem to a precision of 0.1 gap / C):
/// cross-validating one leg of 1,000 groups takes 0.87 s of CPU at C = 1e4, 5.1 s at 1e6, and
/// had not finished at 1e8 (docs/LEARNING.md). The default grid ends at 1e3.
inline constexpr double kMaxSvmC = 1e4;
/// Most values a RankingSvmOptions::c_grid may hold: each costs K + 1 SVM fits per leg, and 20
/// is three times the default grid's 7 (one per decade from 1e-3 to 1e3).
inline constexpr std::size_t kMaxSvmCGridSize = 20;

/// Options of the ranking SVM training. The paper gives none of these (Section 5.2 says only
/// "support vector machine"); the defaults are this project's choices.
struct RankingSvmOptions {
  /// K of K-fold cross-validation; each group stays whole in one fold. At least 2.
  int folds{5};
  /// Candidate values of the SVM's C (dlib normalises C by the number of pairs); the one with
  /// the best mean cross-validated accuracy is used, the smallest on a tie. Each in
  /// [kMinSvmC, kMaxSvmC], at most kMaxSvmCGridSize of them.
  std::vector<double> c_grid{1e-3, 1e-2, 1e-1, 1.0, 1e1, 1e2, 1e3};
  /// Seed of the shuffle that assigns groups to folds.
  std::uint64_t seed{1};
  /// A leg needs at least max(min_groups, folds) groups.
  int min_groups{10};
  /// dlib's stopping tolerance on the risk gap (its default is 1e-3).
  double epsilon{1e-4};
  /// dlib's iteration cap.
  unsigned long max_iterations{10000};
  /// Progress, one item per SVM fit: CrossValidateRankingSvm reports stage "cross-validating"
  /// (c_grid.size() x folds items), TrainLegWeights stage "training <leg>" (those and the final
  /// fit). Empty: no reports.
  ProgressCallback progress;
};

/// Per-feature mean and standard deviation of the candidates' raw features.
struct FeatureStandardisation {
  WeightVector mean;   ///< Mean of each feature (raw units).
  WeightVector scale;  ///< Population standard deviation (raw units).
  /// True where a feature is constant over the set (std <= 1e-12 |mean| or exactly 0); such a
  /// feature is fed to the SVM as 0 and gets weight 0.
  std::vector<bool> constant;

  /// Fits over all 4 candidates of every group. Preconditions (checked): `groups` is not empty
  /// and all its groups have one feature set.
  static FeatureStandardisation Fit(const std::vector<LabelGroup>& groups);
};

/// A ranking SVM fitted at one C.
struct RankingFit {
  /// Cost weights in raw feature units: cost = weights . xi, lower is better (one per feature of
  /// the groups' set).
  WeightVector weights;
  /// The same cost in standardised units: cost = standardised_weights . z + const, with
  /// z_k = (xi_k - mean_k) / scale_k; standardised_weights_k = weights_k * scale_k.
  WeightVector standardised_weights;
  /// The standardisation fitted on the training groups.
  FeatureStandardisation standardisation;
};

/// Fits the ranking SVM with regularisation `c` on the 6 ordered pairs of every group in
/// `groups` (typically all of one leg). Preconditions (checked): `groups` not empty, c > 0.
RankingFit FitRankingSvm(const std::vector<LabelGroup>& groups, double c,
                         const RankingSvmOptions& options);

/// Splits group indices 0..group_count-1 into `folds` disjoint folds whose sizes differ by at most
/// one, after a shuffle seeded with `seed` (a Fisher-Yates shuffle over DeterministicRandom, so
/// the folds are the same on every platform). Preconditions (checked): 2 <= folds <= group_count.
std::vector<std::vector<int>> MakeGroupFolds(int group_count, int folds, std::uint64_t seed);

/// Cross-validated accuracy at one C.
struct CrossValidationPoint {
  double c{0.0};              ///< The SVM's C.
  double mean_accuracy{0.0};  ///< Mean over folds of the held-out pairwise accuracy.
  double std_accuracy{0.0};   ///< Sample standard deviation over folds (K - 1 in the denominator).
  std::vector<double> fold_accuracy;  ///< Held-out accuracy of each fold.
};

/// The mean and the sample standard deviation (K - 1 in the denominator) of the held-out
/// accuracies of K >= 2 folds (checked): the one summary of the folds for every model
/// cross-validated (the SVM here, the boosted ranker in boosted_ranker.h).
void SummariseFolds(const std::vector<double>& fold_accuracy, double* mean, double* std);

/// K-fold cross-validation of every C in options.c_grid on `groups` (all of one leg): each fold
/// is held out in turn, the SVM (with its standardisation) is fitted on the other folds and the
/// held-out groups are scored with EvaluatePairwiseForLeg semantics. Preconditions (checked):
/// options.folds <= groups.size().
std::vector<CrossValidationPoint> CrossValidateRankingSvm(const std::vector<LabelGroup>& groups,
                                                          const RankingSvmOptions& options);

/// Everything learned for one leg.
struct LegTrainingResult {
  Leg leg{Leg::kLF};
  int groups{0};                              ///< Groups of this leg used.
  double c{0.0};                              ///< C chosen by cross-validation.
  RankingFit fit;                             ///< Fitted on all groups at `c`.
  PairwiseCounts train;                       ///< Pairwise accuracy of fit.weights on all groups.
  double cv_accuracy{0.0};                    ///< Mean cross-validated accuracy at `c`.
  double cv_std{0.0};                         ///< Its standard deviation over folds.
  std::vector<CrossValidationPoint> cv_grid;  ///< Every C tried.
};

/// Trains the weights of `leg` from the groups of that leg in `groups` (others are ignored).
/// `what` names the label input in messages. Throws InputError when the options are invalid
/// (folds < 2, empty or non-positive C grid), when the leg has fewer than
/// max(options.min_groups, options.folds) groups, or when every feature is constant over them.
LegTrainingResult TrainLegWeights(const std::vector<LabelGroup>& groups, Leg leg,
                                  const RankingSvmOptions& options, std::string_view what);

/// {"groups":n,"train_accuracy":a,"train_pairs":p,"train_correct":m,"cv_accuracy":a,
///  "cv_std":s,"C":c,"cv_grid":[{"C":c,"cv_accuracy":a,"cv_std":s},...]}.
nlohmann::json LegTrainingResultToJson(const LegTrainingResult& result);

}  // namespace foothold
