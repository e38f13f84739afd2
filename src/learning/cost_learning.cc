#include "foothold/learning/cost_learning.h"

#include "foothold/base/error.h"
#include "foothold/base/format.h"
#include "foothold/base/json_parse.h"

namespace foothold {

std::string_view CostModelName(CostModel model) {
  return EnumName(kCostModelNames, model).value_or("unknown");
}

CostModel ParseCostModel(std::string_view text, std::string_view what) {
  if (const std::optional<CostModel> model = ParseEnum(kCostModelNames, text)) return *model;
  throw UsageError(std::string(what) + ": unknown model '" + QuoteForMessage(text) + "'" +
                   "; the models are " + JoinEnumNames(kCostModelNames, " and "));
}

CostModel ModelOf(const CostWeights& weights) {
  return weights.is_boosted() ? CostModel::kBoosted : CostModel::kLinear;
}

void CostLearningOptions::SetSeedAndProgress(std::uint64_t seed, const ProgressCallback& progress) {
  svm.seed = boosted.seed = seed;
  svm.progress = boosted.progress = progress;
}

std::size_t CostLearningOptions::FitsPerLeg() const {
  if (model == CostModel::kBoosted) return static_cast<std::size_t>(boosted.folds) + 1;
  return svm.c_grid.size() * static_cast<std::size_t>(svm.folds) + 1;
}

LegCostResult TrainLegCost(const std::vector<LabelGroup>& groups, Leg leg,
                           const CostLearningOptions& options, std::string_view what) {
  LegCostResult r;
  r.leg = leg;
  if (options.model == CostModel::kBoosted) {
    r.boosted = TrainLegBoosted(groups, leg, options.boosted, what);
    r.groups = r.boosted->groups;
    r.train = r.boosted->train;
    r.cv_accuracy = r.boosted->cv.mean_accuracy;
    r.cv_std = r.boosted->cv.std_accuracy;
    return r;
  }
  r.linear = TrainLegWeights(groups, leg, options.svm, what);
  r.groups = r.linear->groups;
  r.train = r.linear->train;
  r.cv_accuracy = r.linear->cv_accuracy;
  r.cv_std = r.linear->cv_std;
  return r;
}

LearnedCostModel LearnCostModel(const std::vector<LabelGroup>& labels, const FeatureSet& set,
                                const CostLearningOptions& options, std::string_view what) {
  const std::vector<LabelGroup> groups =
      ProjectGroups(labels, set, "label file '" + std::string(what) + "'");
  LearnedCostModel out;
  PerLeg<TreeEnsemble> trees;
  out.weights = CostWeights::Zero(set);
  for (const Leg leg : kAllLegs) {
    out.legs.push_back(TrainLegCost(groups, leg, options, what));
    const LegCostResult& r = out.legs.back();
    if (r.boosted) {
      trees[leg] = r.boosted->fit.ensemble;
    } else {
      out.weights.ForLeg(leg) = r.linear->fit.weights;
    }
  }
  if (options.model == CostModel::kBoosted) out.weights = CostWeights::Boosted(set, trees);
  return out;
}

nlohmann::ordered_json LegCostResultToJson(const LegCostResult& r) {
  if (r.boosted) return BoostedLegResultToJson(*r.boosted);
  // LegTrainingResultToJson's keys in its order (nlohmann::json sorts them; reorder as written).
  const nlohmann::json linear = LegTrainingResultToJson(*r.linear);
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const char* key : {"groups", "train_accuracy", "train_pairs", "train_correct", "cv_accuracy",
                          "cv_std", "C", "cv_grid"}) {
    j[key] = linear.at(key);
  }
  return j;
}

std::vector<std::vector<std::string>> ImportanceRows(const FeatureSet& set,
                                                     const std::vector<BoostedLegResult>& results) {
  std::vector<std::vector<std::string>> rows;
  for (int k = 0; k < set.size(); ++k) {
    std::vector<std::string> row{std::string(set.at(k).name)};
    for (const BoostedLegResult& r : results) {
      FOOTHOLD_CHECK(
          r.features == &set && r.fit.importance.size() == static_cast<std::size_t>(set.size()),
          "importance of another feature set than " << set.name());
      row.push_back(FormatFixed(r.fit.importance[static_cast<std::size_t>(k)], 3));
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace foothold
