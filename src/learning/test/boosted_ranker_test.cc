// The boosted tree ranker: trained by XGBoost, evaluated by our TreeEnsemble. The reference test
// loads each trained model into XGBoost again and compares its own predictions with ours.
#include "foothold/learning/boosted_ranker.h"

#include <gtest/gtest.h>
#include <xgboost/c_api.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

#include "foothold/base/error.h"
#include "foothold/learning/expert_labeling.h"
#include "foothold/learning/ranking_svm.h"
#include "foothold/planning/cost_weights.h"
#include "foothold/terrain/terrain.h"
#include "foothold_testing/progress_recorder.h"
#include "foothold_testing/synthetic_groups.h"

namespace foothold {
namespace {

using test::MakeGroups;
using test::TrueWeights;

// The synthetic expert's extended labels on the training terrain (seed 7 terrain, 1 cm map),
// `groups` per leg.
const std::vector<LabelGroup>& ExpertLabels() {
  static const std::vector<LabelGroup> labels = [] {
    const auto terrain = MakeTrainingTerrain(7);
    MapOptions map_options;
    map_options.origin = Eigen::Vector2d(terrain->extent()[0], terrain->extent()[2]);
    const ElevationMap map =
        BuildElevationMap(SampleTerrain(*terrain), map_options, "training terrain").map;
    ExpertLabelingOptions options;
    options.groups.groups_per_leg = 300;
    options.groups.seed = 5;
    options.map_path = "training.map";
    static const RobotModel model;
    return RunSyntheticExpert(model, map, options).labels;
  }();
  return labels;
}

// Small options so that a fit takes milliseconds.
BoostedRankerOptions SmallOptions() {
  BoostedRankerOptions o;
  o.trees = 60;
  o.max_depth = 4;
  o.folds = 3;
  return o;
}

struct BoosterFree {
  void operator()(void* h) const { XGBoosterFree(h); }
};
struct MatrixFree {
  void operator()(void* h) const { XGDMatrixFree(h); }
};

// XGBoost's own predictions (XGBoosterPredict, output margin off: rank:pairwise has no
// transform) of `rows` (row-major, float32) with the model it saved in `model_json`.
std::vector<float> XgboostPredict(const std::string& model_json, const std::vector<float>& rows,
                                  int features) {
  BoosterHandle booster = nullptr;
  EXPECT_EQ(XGBoosterCreate(nullptr, 0, &booster), 0) << XGBGetLastError();
  const std::unique_ptr<void, BoosterFree> owner(booster);
  EXPECT_EQ(XGBoosterLoadModelFromBuffer(booster, model_json.data(), model_json.size()), 0)
      << XGBGetLastError();
  EXPECT_EQ(XGBoosterSetParam(booster, "nthread", "1"), 0);
  DMatrixHandle matrix = nullptr;
  const bst_ulong n = rows.size() / static_cast<std::size_t>(features);
  EXPECT_EQ(XGDMatrixCreateFromMat(rows.data(), n, static_cast<bst_ulong>(features), std::nanf(""),
                                   &matrix),
            0)
      << XGBGetLastError();
  const std::unique_ptr<void, MatrixFree> matrix_owner(matrix);
  bst_ulong length = 0;
  const float* out = nullptr;
  EXPECT_EQ(XGBoosterPredict(booster, matrix, 0, 0, 0, &length, &out), 0) << XGBGetLastError();
  return std::vector<float>(out, out + length);
}

// Our scores and XGBoost's of every row of `xs` for the model of `fit`: equal bit for bit.
void ExpectSameScoresAsXgboost(const BoostedFit& fit, const std::vector<Eigen::VectorXd>& xs) {
  const int m = fit.ensemble.feature_count;
  std::vector<float> rows;
  for (const auto& x : xs) {
    for (int k = 0; k < m; ++k) rows.push_back(static_cast<float>(x(k)));
  }
  const std::vector<float> reference = XgboostPredict(fit.xgboost_model, rows, m);
  ASSERT_EQ(reference.size(), xs.size());
  int exact = 0;
  double worst = 0.0;
  for (std::size_t r = 0; r < xs.size(); ++r) {
    const double ours = fit.ensemble.Evaluate(xs[r]);
    const double diff = std::abs(ours - static_cast<double>(reference[r]));
    worst = std::max(worst, diff);
    exact += diff == 0.0 ? 1 : 0;
    EXPECT_NEAR(ours, reference[r], 1e-6) << "row " << r;
  }
  EXPECT_EQ(exact, static_cast<int>(xs.size())) << "worst difference " << worst;
}

TEST(BoostedRanker, EvaluateEqualsXgboostPredictOnTrainedModels) {
  const std::vector<LabelGroup> groups = GroupsOfLeg(ExpertLabels(), Leg::kLF);
  for (const int depth : {2, 6}) {
    BoostedRankerOptions options = SmallOptions();
    options.max_depth = depth;
    const BoostedFit fit = FitBoostedRanker(groups, options);
    ASSERT_EQ(fit.ensemble.trees.size(), static_cast<std::size_t>(options.trees));
    EXPECT_LE(fit.ensemble.depth(), depth);
    std::vector<Eigen::VectorXd> xs;
    for (const auto& g : groups) xs.insert(xs.end(), g.features.begin(), g.features.end());
    // Feature vectors on the thresholds themselves: x == threshold must go right in both.
    const Eigen::VectorXd base = groups.front().features[0];
    for (const Tree& tree : fit.ensemble.trees) {
      for (const TreeNode& node : tree.nodes) {
        if (node.is_leaf()) continue;
        Eigen::VectorXd x = base;
        x(node.feature) = static_cast<double>(node.threshold);
        xs.push_back(x);
        x(node.feature) = static_cast<double>(std::nextafter(node.threshold, -INFINITY));
        xs.push_back(x);
      }
    }
    // Missing values take each node's default direction in both.
    Eigen::VectorXd missing = base;
    missing.setConstant(std::nan(""));
    xs.push_back(missing);
    ExpectSameScoresAsXgboost(fit, xs);
  }
}

TEST(BoostedRanker, LearnsAKnownOrderWithTheRightSign) {
  // Groups ordered by a known linear cost (lower = better): the ranker must rank them the same
  // way, i.e. give the better candidate the higher score and so the lower cost.
  const auto groups = MakeGroups(300, Leg::kRB, TrueWeights(), 0.0, 3);
  BoostedRankerOptions options = SmallOptions();
  options.trees = 150;
  const BoostedFit fit = FitBoostedRanker(groups, options);
  const PairwiseCounts train = EvaluatePairwiseForLeg(groups, Leg::kRB, fit.ensemble);
  EXPECT_EQ(train.pairs, 6 * 300);
  EXPECT_GT(*train.accuracy(), 0.9);
  // The same through CostWeights (cost = -score) and EvaluatePairwise.
  PerLeg<TreeEnsemble> trees(fit.ensemble);
  const CostWeights weights = CostWeights::Boosted(FeatureSet::Paper(), trees);
  const PairwiseReport report = EvaluatePairwise(groups, weights);
  EXPECT_EQ(report.ForLeg(Leg::kRB).correct, train.correct);
  const auto& best = groups.front().features[static_cast<std::size_t>(groups.front().order[0])];
  EXPECT_EQ(weights.Cost(Leg::kRB, best), -fit.ensemble.Evaluate(best));
}

TEST(BoostedRanker, SameLabelsGiveTheSameModelBytes) {
  const std::vector<LabelGroup> groups = GroupsOfLeg(ExpertLabels(), Leg::kRF);
  const BoostedFit a = FitBoostedRanker(groups, SmallOptions());
  const BoostedFit b = FitBoostedRanker(groups, SmallOptions());
  EXPECT_EQ(a.xgboost_model, b.xgboost_model);
  EXPECT_EQ(a.ensemble, b.ensemble);
  EXPECT_EQ(a.importance, b.importance);
  const CostWeights wa =
      CostWeights::Boosted(FeatureSet::Extended(), PerLeg<TreeEnsemble>(a.ensemble));
  const CostWeights wb =
      CostWeights::Boosted(FeatureSet::Extended(), PerLeg<TreeEnsemble>(b.ensemble));
  EXPECT_EQ(WeightsToText(wa), WeightsToText(wb));
  // A trained model survives the weights file bit for bit.
  const CostWeights back = ParseWeights(WeightsToText(wa), "trained");
  EXPECT_EQ(*back.boosted, *wa.boosted);
}

// The expert's rules compare two candidates with tolerances, which no cost of one candidate
// reproduces (docs/LEARNING.md, "The boosted ranker"): the ranker orders held-out groups about
// as well as the linear SVM, not far better. Checked: well above chance and not worse than the
// SVM by more than the folds' spread.
TEST(BoostedRanker, CrossValidationOnTheExpertsLabelsMatchesTheLinearSvm) {
  const std::vector<LabelGroup> groups = GroupsOfLeg(ExpertLabels(), Leg::kLB);
  BoostedRankerOptions options = SmallOptions();
  options.trees = 300;
  options.max_depth = 2;
  testing::ProgressRecorder progress;
  options.progress = progress.Callback();
  const BoostedLegResult r = TrainLegBoosted(ExpertLabels(), Leg::kLB, options, "labels");
  EXPECT_EQ(r.groups, static_cast<int>(groups.size()));
  ASSERT_EQ(r.cv.fold_accuracy.size(), 3U);
  RankingSvmOptions svm;
  svm.folds = 3;
  svm.c_grid = {1.0, 100.0};
  const LegTrainingResult linear = TrainLegWeights(ExpertLabels(), Leg::kLB, svm, "labels");
  EXPECT_GT(r.cv.mean_accuracy, 0.8);
  EXPECT_GT(r.cv.mean_accuracy, linear.cv_accuracy - 0.02)
      << "boosted " << r.cv.mean_accuracy << " linear " << linear.cv_accuracy;
  EXPECT_GE(r.train.accuracy().value_or(0.0), r.cv.mean_accuracy);
  // Importance: one per feature, normalised, and the report names them.
  ASSERT_EQ(r.fit.importance.size(), static_cast<std::size_t>(FeatureSet::Extended().size()));
  double sum = 0.0;
  for (double g : r.fit.importance) {
    EXPECT_GE(g, 0.0);
    sum += g;
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  const nlohmann::ordered_json j = BoostedLegResultToJson(r);
  EXPECT_EQ(j.at("importance").size(), r.fit.importance.size());
  EXPECT_TRUE(j.at("importance").contains("slope_2cm"));
  EXPECT_EQ(j.at("trees"), 300);
  // Progress: one item per fold and the final fit.
  progress.ExpectCountsUpTo("training LB", 4);
}

TEST(BoostedRanker, BadOptionsAndTooFewGroupsAreErrors) {
  const auto groups = MakeGroups(12, Leg::kLF, TrueWeights(), 0.0, 3);
  auto expect_usage = [&](const std::function<void(BoostedRankerOptions&)>& edit,
                          const std::string& part) {
    BoostedRankerOptions o = SmallOptions();
    edit(o);
    try {
      TrainLegBoosted(groups, Leg::kLF, o, "labels");
      ADD_FAILURE() << "no UsageError for " << part;
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expect_usage([](BoostedRankerOptions& o) { o.trees = 0; }, "--trees");
  expect_usage([](BoostedRankerOptions& o) { o.trees = 2001; }, "--trees");
  expect_usage([](BoostedRankerOptions& o) { o.max_depth = 13; }, "--depth");
  expect_usage([](BoostedRankerOptions& o) { o.eta = 0.0; }, "--eta");
  expect_usage([](BoostedRankerOptions& o) { o.eta = std::nan(""); }, "--eta");
  expect_usage([](BoostedRankerOptions& o) { o.min_child_weight = -1.0; }, "--min-child-weight");
  expect_usage([](BoostedRankerOptions& o) { o.lambda = -1.0; }, "--lambda");
  expect_usage([](BoostedRankerOptions& o) { o.folds = 1; }, "--folds");
  BoostedRankerOptions o = SmallOptions();
  o.min_groups = 20;
  try {
    TrainLegBoosted(groups, Leg::kLF, o, "few.jsonl");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'few.jsonl' has 12 groups for leg LF"), std::string::npos)
        << e.what();
  }
}

TEST(BoostedRanker, ConverterRefusesAForeignModel) {
  EXPECT_THROW(internal::EnsembleFromXgboostJson("{", 11, nullptr), InputError);
  EXPECT_THROW(internal::EnsembleFromXgboostJson("{\"learner\":{}}", 11, nullptr), InputError);
}

}  // namespace
}  // namespace foothold
