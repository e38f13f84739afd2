#pragma once
/// @file
/// Learning one leg's boosted tree ranker from expert-ordered groups (docs/LEARNING.md, "The
/// boosted ranker"): gradient-boosted regression trees (XGBoost 1.7, objective rank:pairwise)
/// whose score is higher for the better candidate, evaluated by this project's TreeEnsemble
/// (foothold/planning/tree_ensemble.h); the foothold cost is -score. Beside the linear cost of
/// Eq. 22 learned by the ranking SVM (ranking_svm.h), which it does not replace; not in the
/// paper.
///
/// Method: each group of four is one XGBoost query group with relevance labels 3, 2, 1, 0 from
/// the expert's order (best first); the raw features are used as they are (trees need no
/// standardisation). Training is deterministic: one thread, a fixed seed, the exact split
/// finder. K-fold cross-validation uses the ranking SVM's folds (MakeGroupFolds) and pairwise
/// accuracy (a tie counts as wrong, as CorrectPairs).

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "foothold/base/leg.h"
#include "foothold/base/progress.h"
#include "foothold/learning/label_group.h"
#include "foothold/learning/pairwise_accuracy.h"
#include "foothold/planning/tree_ensemble.h"

namespace foothold {

/// Options of the boosted ranker. The defaults were chosen by 5-fold cross-validation on the
/// synthetic expert's labels of the built-in training terrain (seed 3; docs/LEARNING.md, "The
/// boosted ranker"), not on any walking trial.
struct BoostedRankerOptions {
  /// Boosting rounds: the number of trees, in [1, kMaxTrees].
  int trees{1000};
  /// XGBoost max_depth: deepest split level of a tree, in [1, kMaxTreeDepth].
  int max_depth{2};
  /// XGBoost eta: the shrinkage of each tree's leaves, in (0, 1].
  double eta{0.05};
  /// XGBoost min_child_weight: the least hessian sum a child may hold, >= 0.
  double min_child_weight{1.0};
  /// XGBoost lambda: the L2 penalty on leaf values, >= 0.
  double lambda{1.0};
  /// K of K-fold cross-validation; each group stays whole in one fold. At least 2.
  int folds{5};
  /// Seed of the fold shuffle (MakeGroupFolds, as the ranking SVM's) and, modulo 2^31, of
  /// XGBoost.
  std::uint64_t seed{1};
  /// A leg needs at least max(min_groups, folds) groups.
  int min_groups{10};
  /// Progress, one item per fit: TrainLegBoosted reports stage "training <leg>" (folds + 1
  /// items). Empty: no reports.
  ProgressCallback progress;

  /// Throws UsageError naming the option outside its range.
  void Validate() const;
};

/// A trained ensemble with what the training knows of it.
struct BoostedFit {
  /// The ranker: score higher = better candidate (the cost is -score).
  TreeEnsemble ensemble;
  /// Total gain of the splits on each feature over all trees, normalised to sum 1 (all 0 when
  /// no tree splits); one entry per feature of the groups' set.
  std::vector<double> importance;
  /// The model as XGBoost saved it (its JSON format), for checks against XGBoost itself.
  std::string xgboost_model;
};

/// Fits the boosted ranker on `groups` (typically all of one leg). Preconditions (checked):
/// `groups` not empty, all of one feature set, options valid. Throws InputError when XGBoost
/// fails (its message quoted).
BoostedFit FitBoostedRanker(const std::vector<LabelGroup>& groups,
                            const BoostedRankerOptions& options);

/// Number of the 6 ordered pairs of `group` that `ensemble` orders correctly: a strictly higher
/// score (lower cost) for the better candidate; a tie counts as wrong. Precondition (checked):
/// the ensemble has one feature per feature of the group's set.
int CorrectPairs(const LabelGroup& group, const TreeEnsemble& ensemble);

/// Pairwise counts of `ensemble` on the groups of `leg` in `groups` (others skipped).
PairwiseCounts EvaluatePairwiseForLeg(const std::vector<LabelGroup>& groups, Leg leg,
                                      const TreeEnsemble& ensemble);

/// Cross-validated pairwise accuracy of the boosted ranker.
struct BoostedCrossValidation {
  double mean_accuracy{0.0};          ///< Mean over folds of the held-out accuracy.
  double std_accuracy{0.0};           ///< Sample standard deviation over folds (K - 1).
  std::vector<double> fold_accuracy;  ///< Held-out accuracy of each fold.
};

/// K-fold cross-validation on `groups` (all of one leg) with the folds
/// MakeGroupFolds(groups.size(), options.folds, options.seed), the same as
/// CrossValidateRankingSvm's at equal seed. Preconditions (checked): options.folds <=
/// groups.size(). `progress` gets one item per fold.
BoostedCrossValidation CrossValidateBoostedRanker(const std::vector<LabelGroup>& groups,
                                                  const BoostedRankerOptions& options);

/// Everything learned for one leg.
struct BoostedLegResult {
  Leg leg{Leg::kLF};
  int groups{0};                        ///< Groups of this leg used.
  BoostedFit fit;                       ///< Fitted on all groups.
  PairwiseCounts train;                 ///< Pairwise accuracy of fit.ensemble on all groups.
  BoostedCrossValidation cv;            ///< Cross-validated accuracy.
  const FeatureSet* features{nullptr};  ///< The groups' feature set.
};

/// Trains the ranker of `leg` from the groups of that leg in `groups` (others are ignored).
/// `what` names the label input in messages. Throws UsageError for invalid options and
/// InputError when the leg has fewer than max(options.min_groups, options.folds) groups.
BoostedLegResult TrainLegBoosted(const std::vector<LabelGroup>& groups, Leg leg,
                                 const BoostedRankerOptions& options, std::string_view what);

/// {"groups":n,"train_accuracy":a,"train_pairs":p,"train_correct":m,"cv_accuracy":a,
///  "cv_std":s,"cv_folds":[a,...],"trees":t,"nodes":n,"depth":d,
///  "importance":{"<feature>":g,...}} (importance in the set's order).
nlohmann::ordered_json BoostedLegResultToJson(const BoostedLegResult& result);

/// {"trees":t,"max_depth":d,"eta":e,"min_child_weight":w,"lambda":l,"objective":"rank:pairwise",
///  "library":"xgboost 1.7.x"} (the version XGBoost reports).
nlohmann::ordered_json BoostedRankerOptionsToJson(const BoostedRankerOptions& options);

namespace internal {

/// Converts a model in XGBoost's JSON format (XGBoosterSaveModelToBuffer, {"format":"json"}) of
/// one output and no categorical split to a TreeEnsemble of `feature_count` features, the nodes
/// of each tree renumbered breadth first from the root (nodes XGBoost pruned are dropped), and
/// the total gain per feature into *gain (unnormalised; may be null). Throws InputError naming
/// the tree when the model is not of that form or the ensemble is invalid.
TreeEnsemble EnsembleFromXgboostJson(std::string_view model_json, int feature_count,
                                     std::vector<double>* gain);

}  // namespace internal
}  // namespace foothold
