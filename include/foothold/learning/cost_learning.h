#pragma once
/// @file
/// Learning a cost of either model from expert-ordered groups, for every command that learns one
/// (reproduce, study, the label page's training; docs/LEARNING.md, "Choosing the model"): the
/// paper's linear cost W^T xi by the ranking SVM (ranking_svm.h) or the boosted tree ranker
/// (boosted_ranker.h), each leg with its cross-validated accuracy, into one CostWeights.

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "foothold/base/enum_names.h"
#include "foothold/base/leg.h"
#include "foothold/learning/boosted_ranker.h"
#include "foothold/learning/label_group.h"
#include "foothold/learning/pairwise_accuracy.h"
#include "foothold/learning/ranking_svm.h"
#include "foothold/planning/cost_weights.h"

namespace foothold {

/// The kind of learned cost.
enum class CostModel {
  kLinear,   ///< W^T xi of Eq. 22, by the ranking SVM (the paper's; the default everywhere).
  kBoosted,  ///< -score of a boosted tree ranker per leg (XGBoost rank:pairwise; not in the paper).
};

/// The names of the CostModel values: kLinearModelName, kBoostedModelName (cost_weights.h).
inline constexpr EnumNameTable<CostModel, 2> kCostModelNames{
    {{CostModel::kLinear, kLinearModelName}, {CostModel::kBoosted, kBoostedModelName}}};

/// "linear" or "boosted".
std::string_view CostModelName(CostModel model);

/// Parses a model name (exact); UsageError naming `what` and quoting `text` otherwise, e.g.
/// "--model: unknown model 'tree'; the models are linear and boosted".
CostModel ParseCostModel(std::string_view text, std::string_view what);

/// The model of `weights` (kBoosted when it holds ensembles).
CostModel ModelOf(const CostWeights& weights);

/// How to learn: the model and the options of both learners (only the chosen one's are read).
/// Callers set the seed, folds and minimum group count of the learner they pick.
struct CostLearningOptions {
  CostModel model{CostModel::kLinear};
  RankingSvmOptions svm;         ///< model kLinear.
  BoostedRankerOptions boosted;  ///< model kBoosted.

  /// The chosen learner's options with `seed` as its fold (and XGBoost) seed and `progress`.
  void SetSeedAndProgress(std::uint64_t seed, const ProgressCallback& progress);
  /// Fits per leg of one training (each fit reports one progress item): the SVM's
  /// c_grid.size() x folds + 1, the boosted ranker's folds + 1.
  std::size_t FitsPerLeg() const;
};

/// One leg's learned cost, whichever the model, with the accuracies every model has.
struct LegCostResult {
  Leg leg{Leg::kLF};
  int groups{0};            ///< Groups of this leg used.
  PairwiseCounts train;     ///< The fitted cost on all of them.
  double cv_accuracy{0.0};  ///< Mean cross-validated (held-out) accuracy.
  double cv_std{0.0};       ///< Its sample standard deviation over folds.
  /// The learner's own result: exactly one is set, the one of the model.
  std::optional<LegTrainingResult> linear;
  std::optional<BoostedLegResult> boosted;
};

/// Trains `leg` from the groups of that leg in `groups` (one feature set) with options.model.
/// `what` names the label input in messages. Throws as TrainLegWeights or TrainLegBoosted.
LegCostResult TrainLegCost(const std::vector<LabelGroup>& groups, Leg leg,
                           const CostLearningOptions& options, std::string_view what);

/// A cost of every leg and what training learned of each.
struct LearnedCostModel {
  CostWeights weights;              ///< Of the groups' set; linear or boosted.
  std::vector<LegCostResult> legs;  ///< kAllLegs order.
};

/// Trains all four legs on `groups` projected onto `set` (ProjectGroups; InputError naming the
/// label file `what`, e.g. its path, when a group lacks a feature of `set`). Throws as
/// TrainLegCost, e.g. when a leg has too few groups.
LearnedCostModel LearnCostModel(const std::vector<LabelGroup>& groups, const FeatureSet& set,
                                const CostLearningOptions& options, std::string_view what);

/// The learner's JSON of one leg: LegTrainingResultToJson or BoostedLegResultToJson.
nlohmann::ordered_json LegCostResultToJson(const LegCostResult& result);

/// The feature importance of boosted results as table rows: one per feature of `set`, its name
/// then each result's importance (total gain normalised to 1, BoostedFit::importance) to 3
/// decimals, in the order of `results`. Precondition (checked): every result of `set`.
std::vector<std::vector<std::string>> ImportanceRows(const FeatureSet& set,
                                                     const std::vector<BoostedLegResult>& results);

}  // namespace foothold
