// The only translation unit that includes XGBoost.
#include "foothold/learning/boosted_ranker.h"

#include <xgboost/c_api.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/learning/ranking_svm.h"

namespace foothold {
namespace {

// nlohmann's JSON with float32 numbers: XGBoost writes its float32 thresholds and leaves in the
// shortest decimal form of the float, which std::strtof (this type's parser) reads back exactly;
// going through a double could round twice.
using FloatJson = nlohmann::basic_json<std::map, std::vector, std::string, bool, std::int64_t,
                                       std::uint64_t, float>;

// Throws InputError with XGBoost's last message when `rc` reports a failure.
void Check(int rc, std::string_view call) {
  if (rc != 0) {
    throw InputError("XGBoost " + std::string(call) + " failed: " + XGBGetLastError());
  }
}

struct DMatrixDeleter {
  void operator()(void* h) const { XGDMatrixFree(h); }
};
struct BoosterDeleter {
  void operator()(void* h) const { XGBoosterFree(h); }
};
using DMatrix = std::unique_ptr<void, DMatrixDeleter>;
using Booster = std::unique_ptr<void, BoosterDeleter>;

// Silences XGBoost's own log once (its warnings would go to stderr).
void QuietXgboost() {
  static const bool done = [] {
    Check(XGBSetGlobalConfig(R"({"verbosity":0})"), "XGBSetGlobalConfig");
    return true;
  }();
  (void)done;
}

// The training matrix: 4 rows per group (candidates 0..3), relevance 3, 2, 1, 0 along `order`.
DMatrix MakeTrainingMatrix(const std::vector<LabelGroup>& groups) {
  const int m = groups.front().feature_set->size();
  std::vector<float> data;
  std::vector<float> labels;
  data.reserve(groups.size() * kGroupSize * static_cast<std::size_t>(m));
  labels.reserve(groups.size() * kGroupSize);
  for (const LabelGroup& g : groups) {
    std::array<float, kGroupSize> relevance{};
    for (int k = 0; k < kGroupSize; ++k) {
      relevance[static_cast<std::size_t>(g.order[static_cast<std::size_t>(k)])] =
          static_cast<float>(kGroupSize - 1 - k);
    }
    for (int c = 0; c < kGroupSize; ++c) {
      const Eigen::VectorXd& xi = g.features[static_cast<std::size_t>(c)];
      for (int k = 0; k < m; ++k) data.push_back(static_cast<float>(xi(k)));
      labels.push_back(relevance[static_cast<std::size_t>(c)]);
    }
  }
  DMatrixHandle handle = nullptr;
  Check(XGDMatrixCreateFromMat(data.data(), labels.size(), static_cast<bst_ulong>(m), std::nanf(""),
                               &handle),
        "XGDMatrixCreateFromMat");
  DMatrix matrix(handle);
  Check(XGDMatrixSetFloatInfo(handle, "label", labels.data(), labels.size()),
        "XGDMatrixSetFloatInfo");
  const std::vector<unsigned> sizes(groups.size(), static_cast<unsigned>(kGroupSize));
  Check(XGDMatrixSetUIntInfo(handle, "group", sizes.data(), sizes.size()), "XGDMatrixSetUIntInfo");
  return matrix;
}

std::string Number(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

void SetParam(void* booster, const char* name, const std::string& value) {
  Check(XGBoosterSetParam(booster, name, value.c_str()), "XGBoosterSetParam");
}

// Pairwise accuracy of `ensemble` on `groups`, in [0, 1].
double Accuracy(const std::vector<LabelGroup>& groups, const TreeEnsemble& ensemble) {
  int correct = 0;
  for (const auto& g : groups) correct += CorrectPairs(g, ensemble);
  return static_cast<double>(correct) / static_cast<double>(kPairsPerGroup * groups.size());
}

std::vector<LabelGroup> Select(const std::vector<LabelGroup>& groups, const std::vector<int>& idx) {
  std::vector<LabelGroup> out;
  out.reserve(idx.size());
  for (int i : idx) out.push_back(groups[static_cast<std::size_t>(i)]);
  return out;
}

// An integer of a JSON array entry (XGBoost writes some as numbers, some as booleans).
std::int64_t IntAt(const FloatJson& array, std::size_t i) {
  const FloatJson& v = array.at(i);
  if (v.is_boolean()) return v.get<bool>() ? 1 : 0;
  if (!v.is_number_integer()) throw InputError("not an integer");
  return v.get<std::int64_t>();
}

float FloatAt(const FloatJson& array, std::size_t i) {
  const FloatJson& v = array.at(i);
  if (!v.is_number()) throw InputError("not a number");
  return v.get<float>();
}

// One XGBoost tree (its JSON object) renumbered breadth first from the root.
Tree TreeFromXgboost(const FloatJson& t, int feature_count, std::vector<double>* gain) {
  const auto& left = t.at("left_children");
  const auto& right = t.at("right_children");
  const auto& split = t.at("split_indices");
  const auto& cond = t.at("split_conditions");
  const auto& def = t.at("default_left");
  const auto& loss = t.at("loss_changes");
  const std::size_t n = left.size();
  if (n == 0 || right.size() != n || split.size() != n || cond.size() != n || def.size() != n ||
      loss.size() != n) {
    throw InputError("node arrays of different lengths");
  }
  if (t.contains("split_type")) {
    for (std::size_t i = 0; i < t.at("split_type").size(); ++i) {
      if (IntAt(t.at("split_type"), i) != 0) throw InputError("a categorical split");
    }
  }
  Tree tree;
  std::vector<std::size_t> queue{0};  // XGBoost node ids in our order
  for (std::size_t head = 0; head < queue.size(); ++head) {
    if (queue.size() > kMaxTreeNodes) throw InputError("too many nodes");
    const std::size_t id = queue[head];
    TreeNode node;
    const std::int64_t l = IntAt(left, id);
    if (l == -1) {
      node.value = FloatAt(cond, id);
    } else {
      const std::int64_t r = IntAt(right, id);
      if (l < 0 || r < 0 || static_cast<std::size_t>(l) >= n || static_cast<std::size_t>(r) >= n) {
        throw InputError("a child out of range");
      }
      node.feature = static_cast<int>(IntAt(split, id));
      if (node.feature < 0 || node.feature >= feature_count) {
        throw InputError("a split on feature " + std::to_string(node.feature));
      }
      node.threshold = FloatAt(cond, id);
      node.missing_left = IntAt(def, id) != 0;
      node.left = static_cast<int>(queue.size());
      node.right = node.left + 1;
      queue.push_back(static_cast<std::size_t>(l));
      queue.push_back(static_cast<std::size_t>(r));
      if (gain != nullptr) {
        (*gain)[static_cast<std::size_t>(node.feature)] += static_cast<double>(FloatAt(loss, id));
      }
    }
    tree.nodes.push_back(node);
  }
  return tree;
}

std::string XgboostVersion() {
  int major = 0, minor = 0, patch = 0;
  XGBoostVersion(&major, &minor, &patch);
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(patch);
}

}  // namespace

void BoostedRankerOptions::Validate() const {
  if (trees < 1 || static_cast<std::size_t>(trees) > kMaxTrees) {
    throw UsageError("the boosted ranker's tree count (--trees) must lie in [1, " +
                     std::to_string(kMaxTrees) + "], got " + std::to_string(trees));
  }
  if (max_depth < 1 || max_depth > kMaxTreeDepth) {
    throw UsageError("the boosted ranker's depth (--depth) must lie in [1, " +
                     std::to_string(kMaxTreeDepth) + "], got " + std::to_string(max_depth));
  }
  if (!(eta > 0.0 && eta <= 1.0)) {
    throw UsageError("the boosted ranker's eta (--eta) must lie in (0, 1], got " + Number(eta));
  }
  if (!(min_child_weight >= 0.0 && std::isfinite(min_child_weight))) {
    throw UsageError("the boosted ranker's min_child_weight (--min-child-weight) must be >= 0, " +
                     std::string("got ") + Number(min_child_weight));
  }
  if (!(lambda >= 0.0 && std::isfinite(lambda))) {
    throw UsageError("the boosted ranker's lambda (--lambda) must be >= 0, got " + Number(lambda));
  }
  if (folds < 2) throw UsageError("--folds must be at least 2, got " + std::to_string(folds));
  if (min_groups < 1) {
    throw UsageError("the minimum group count must be at least 1, got " +
                     std::to_string(min_groups));
  }
}

int CorrectPairs(const LabelGroup& group, const TreeEnsemble& ensemble) {
  FOOTHOLD_CHECK(ensemble.feature_count == group.feature_set->size(),
                 "trees of " << ensemble.feature_count << " features for a group of the "
                             << group.feature_set->name() << " set");
  std::array<double, kGroupSize> cost{};
  for (int c = 0; c < kGroupSize; ++c) {
    cost[static_cast<std::size_t>(c)] =
        -ensemble.Evaluate(group.features[static_cast<std::size_t>(c)]);
  }
  return CorrectPairsOfCosts(group, cost);
}

PairwiseCounts EvaluatePairwiseForLeg(const std::vector<LabelGroup>& groups, Leg leg,
                                      const TreeEnsemble& ensemble) {
  PairwiseCounts counts;
  for (const auto& g : groups) {
    if (g.leg != leg) continue;
    ++counts.groups;
    counts.pairs += kPairsPerGroup;
    counts.correct += CorrectPairs(g, ensemble);
  }
  return counts;
}

BoostedFit FitBoostedRanker(const std::vector<LabelGroup>& groups,
                            const BoostedRankerOptions& options) {
  FOOTHOLD_CHECK(!groups.empty(), "the boosted ranker needs at least one group");
  const FeatureSet* set = groups.front().feature_set;
  for (const auto& g : groups) {
    FOOTHOLD_CHECK(g.feature_set == set, "groups of the " << set->name() << " and the "
                                                          << g.feature_set->name() << " sets");
  }
  options.Validate();
  QuietXgboost();
  const DMatrix train = MakeTrainingMatrix(groups);
  DMatrixHandle handles[1] = {train.get()};
  BoosterHandle handle = nullptr;
  Check(XGBoosterCreate(handles, 1, &handle), "XGBoosterCreate");
  const Booster booster(handle);
  SetParam(handle, "objective", "rank:pairwise");
  SetParam(handle, "tree_method", "exact");  // deterministic, no binning
  SetParam(handle, "nthread", "1");
  SetParam(handle, "seed", std::to_string(options.seed % 2147483648ULL));
  SetParam(handle, "max_depth", std::to_string(options.max_depth));
  SetParam(handle, "eta", Number(options.eta));
  SetParam(handle, "min_child_weight", Number(options.min_child_weight));
  SetParam(handle, "lambda", Number(options.lambda));
  SetParam(handle, "verbosity", "0");
  for (int round = 0; round < options.trees; ++round) {
    Check(XGBoosterUpdateOneIter(handle, round, train.get()), "XGBoosterUpdateOneIter");
  }
  bst_ulong length = 0;
  const char* bytes = nullptr;
  Check(XGBoosterSaveModelToBuffer(handle, R"({"format":"json"})", &length, &bytes),
        "XGBoosterSaveModelToBuffer");
  BoostedFit fit;
  fit.xgboost_model.assign(bytes, length);
  std::vector<double> gain(static_cast<std::size_t>(set->size()), 0.0);
  fit.ensemble = internal::EnsembleFromXgboostJson(fit.xgboost_model, set->size(), &gain);
  double total = 0.0;
  for (double g : gain) total += g;
  fit.importance.assign(gain.size(), 0.0);
  if (total > 0.0) {
    for (std::size_t k = 0; k < gain.size(); ++k) fit.importance[k] = gain[k] / total;
  }
  return fit;
}

BoostedCrossValidation CrossValidateBoostedRanker(const std::vector<LabelGroup>& groups,
                                                  const BoostedRankerOptions& options) {
  const auto folds = MakeGroupFolds(static_cast<int>(groups.size()), options.folds, options.seed);
  ProgressCounter progress(options.progress, "cross-validating", folds.size());
  BoostedCrossValidation cv;
  for (std::size_t f = 0; f < folds.size(); ++f) {
    std::vector<int> train_idx;
    for (std::size_t other = 0; other < folds.size(); ++other) {
      if (other != f) train_idx.insert(train_idx.end(), folds[other].begin(), folds[other].end());
    }
    BoostedRankerOptions fold_options = options;
    fold_options.progress = {};
    const BoostedFit fit = FitBoostedRanker(Select(groups, train_idx), fold_options);
    cv.fold_accuracy.push_back(Accuracy(Select(groups, folds[f]), fit.ensemble));
    progress.Advance();
  }
  SummariseFolds(cv.fold_accuracy, &cv.mean_accuracy, &cv.std_accuracy);
  return cv;
}

BoostedLegResult TrainLegBoosted(const std::vector<LabelGroup>& all_groups, Leg leg,
                                 const BoostedRankerOptions& options, std::string_view what) {
  options.Validate();
  const std::vector<LabelGroup> groups = GroupsOfLeg(all_groups, leg);
  const int n = static_cast<int>(groups.size());
  const int needed = std::max(options.min_groups, options.folds);
  if (n < needed) {
    std::ostringstream msg;
    msg << "label file '" << what << "' has " << n << " groups for leg " << LegName(leg)
        << "; training needs at least " << needed << " (at least " << options.min_groups
        << " and at least --folds " << options.folds << ")";
    throw InputError(msg.str());
  }
  BoostedLegResult r;
  r.leg = leg;
  r.groups = n;
  r.features = groups.front().feature_set;
  ProgressCounter progress(options.progress, "training " + std::string(LegName(leg)),
                           static_cast<std::size_t>(options.folds) + 1);
  BoostedRankerOptions cv_options = options;
  cv_options.progress = options.progress ? progress.Nested() : ProgressCallback{};
  r.cv = CrossValidateBoostedRanker(groups, cv_options);
  r.fit = FitBoostedRanker(groups, options);
  progress.Advance();
  r.train = EvaluatePairwiseForLeg(groups, leg, r.fit.ensemble);
  return r;
}

nlohmann::ordered_json BoostedLegResultToJson(const BoostedLegResult& r) {
  nlohmann::ordered_json importance = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < r.fit.importance.size(); ++k) {
    importance[std::string(r.features->at(static_cast<int>(k)).name)] = r.fit.importance[k];
  }
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  j["groups"] = r.groups;
  j["train_accuracy"] = r.train.accuracy().value_or(0.0);
  j["train_pairs"] = r.train.pairs;
  j["train_correct"] = r.train.correct;
  j["cv_accuracy"] = r.cv.mean_accuracy;
  j["cv_std"] = r.cv.std_accuracy;
  j["cv_folds"] = r.cv.fold_accuracy;
  j["trees"] = r.fit.ensemble.trees.size();
  j["nodes"] = r.fit.ensemble.node_count();
  j["depth"] = r.fit.ensemble.depth();
  j["importance"] = std::move(importance);
  return j;
}

nlohmann::ordered_json BoostedRankerOptionsToJson(const BoostedRankerOptions& o) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  j["objective"] = "rank:pairwise";
  j["trees"] = o.trees;
  j["max_depth"] = o.max_depth;
  j["eta"] = o.eta;
  j["min_child_weight"] = o.min_child_weight;
  j["lambda"] = o.lambda;
  j["library"] = "xgboost " + XgboostVersion();
  return j;
}

namespace internal {

TreeEnsemble EnsembleFromXgboostJson(std::string_view model_json, int feature_count,
                                     std::vector<double>* gain) {
  FloatJson j = FloatJson::parse(model_json, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) throw InputError("XGBoost's model is not JSON");
  if (gain != nullptr) gain->assign(static_cast<std::size_t>(feature_count), 0.0);
  TreeEnsemble e;
  e.feature_count = feature_count;
  const FloatJson* trees = nullptr;
  try {
    const FloatJson& learner = j.at("learner");
    // base_score is a string, e.g. "5E-1"; rank:pairwise's margin is base_score itself.
    const std::string base = learner.at("learner_model_param").at("base_score").get<std::string>();
    char* end = nullptr;
    e.base_score = std::strtof(base.c_str(), &end);
    if (end == base.c_str()) throw InputError("base_score '" + base + "' is not a number");
    trees = &learner.at("gradient_booster").at("model").at("trees");
  } catch (const nlohmann::json::exception& ex) {
    throw InputError(std::string("XGBoost's model lacks a key: ") + ex.what());
  }
  for (std::size_t t = 0; t < trees->size(); ++t) {
    try {
      e.trees.push_back(TreeFromXgboost(trees->at(t), feature_count, gain));
    } catch (const nlohmann::json::exception& ex) {
      throw InputError("XGBoost's tree " + std::to_string(t) + ": " + ex.what());
    } catch (const InputError& ex) {
      throw InputError("XGBoost's tree " + std::to_string(t) + ": " + ex.what());
    }
  }
  e.Validate("the converted XGBoost model", feature_count);
  return e;
}

}  // namespace internal
}  // namespace foothold
